//! The event driver: [`Tool`] advances the anti stick-slip tool over an interval exactly, with
//! every switch of Table 1 located inside it.
//!
//! Events are the roots of F = T_e - T_a (activation), of x' = dPhi_dot (turn) and of x = dPhi
//! (return, stroke end), and with the screw model of the stick band's edges and of the load on
//! the spline (flank), searched by [`crate::roots`] on a grid of cells much shorter than every
//! period involved, on the closed form of [`crate::oscillator`] through [`crate::segment`]. The
//! trajectory restarts from each event in the new state, inside the interval
//! ([`crate::advance`]; the stops and their bounces in [`crate::stops`]).

use crate::dynamics::{self, Forcing, interface_inertia};
use crate::energy::Energy;
use crate::inputs::{Inputs, Signal, SinCosMemo};
use crate::law::Law;
use crate::oscillator::{Free, Particular};
use crate::params::{Derived, ParamError, Params};
use crate::rock::{Relative, Slopes};
use crate::roots::sign_after;
use crate::state::{Event, EventCounts, EventKind, ToolState};

/// Cells per shortest period used to bracket roots.
pub(crate) const CELLS_PER_PERIOD: f64 = 16.0;
/// A guard against a trajectory that switches without end (it cannot with positive masses and
/// stiffness, but no input may make the solver spin): the most segments (stretches between two
/// events) one advance may take.
pub const MAX_EVENTS_PER_ADVANCE: usize = 10_000;
/// The most root-search cells one advance may span, h / cell, checked before any work: a longer
/// interval is refused ([`SolveError::StepTooLong`]). With 16 cells per shortest period this is
/// 16 384 periods of the fastest motion in play (a step of 1 s at the highest natural frequency
/// the parameters may give, `MAX_OMEGA_N`; some 16 000 s with Table 2).
pub const MAX_CELLS_PER_ADVANCE: f64 = 262_144.0;
/// The most evaluations of the closed form (the forcing, or x and its derivatives) one advance may
/// make, in the cell scans and the refinement of its events together: the bound on the work of one
/// call whatever the inputs (docs/fmu.md). A scan costs one or two evaluations per cell, an event
/// at most a few hundred, so a step within [`MAX_CELLS_PER_ADVANCE`] exceeds it only with
/// thousands of events; past it the advance stops with [`SolveError::TooMuchWork`].
pub const MAX_EVALUATIONS_PER_ADVANCE: u64 = 1 << 20;

/// Relative size below which a stated jump of the top velocity is rounding, not an impulse
/// (see [`Tool::set_inputs`]).
pub const IMPULSE_THRESHOLD: f64 = 1e-9;

/// Why an advance was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    /// h was not a finite positive number.
    BadStep(f64),
    /// The inputs held a NaN or an infinity.
    NonFiniteInputs,
    /// The solution left the range of f64 (absurd inputs over a long interval).
    NonFiniteState { t: f64 },
    /// More than [`MAX_EVENTS_PER_ADVANCE`] events in one advance.
    TooManyEvents { t: f64 },
    /// The interval spans more than [`MAX_CELLS_PER_ADVANCE`] root-search cells of `cell` s.
    StepTooLong { h: f64, cell: f64 },
    /// More than [`MAX_EVALUATIONS_PER_ADVANCE`] evaluations, stopped at t.
    TooMuchWork { t: f64, events: usize },
}

impl SolveError {
    /// The longest interval one advance takes at this cell size \[s\].
    pub fn longest_step(cell: f64) -> f64 {
        MAX_CELLS_PER_ADVANCE * cell
    }
}

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::BadStep(h) => write!(f, "step size h = {h} is not a finite positive number"),
            Self::NonFiniteInputs => write!(f, "the inputs hold a NaN or an infinity"),
            Self::NonFiniteState { t } => write!(f, "the solution is no longer finite at t = {t} s"),
            Self::TooManyEvents { t } => write!(
                f,
                "more than {MAX_EVENTS_PER_ADVANCE} events in one step, at t = {t} s: take shorter steps"
            ),
            Self::StepTooLong { h, cell } => write!(
                f,
                "a step of {h:e} s spans {:.0} root-search cells of {cell:e} s (1/16 of the shortest \
                 period in play), more than the {MAX_CELLS_PER_ADVANCE} one step may take: use steps \
                 of at most {:e} s",
                h / cell,
                Self::longest_step(*cell)
            ),
            Self::TooMuchWork { t, events } => write!(
                f,
                "the step needs more than {MAX_EVALUATIONS_PER_ADVANCE} evaluations of the solution \
                 ({events} events before t = {t} s): take shorter steps"
            ),
        }
    }
}

impl std::error::Error for SolveError {}

/// The restorable memory of a [`Tool`]: plain values, enough to continue identically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Memory {
    pub t: f64,
    pub t_in: f64,
    pub inputs: Inputs,
    pub active: bool,
    pub x: f64,
    pub v: f64,
    /// Held at a fixed dPhi > 0 with dPhi' = 0: a stick of the screw model, or riding the end stop.
    pub held: bool,
    /// x_max - dPhi, carried exactly (infinite for an unlimited stroke).
    pub gap: f64,
    /// The compression law (r_c) in force rather than the expansion law (r_e); the screw model's.
    pub law_c: bool,
    pub counts: EventCounts,
    pub energy: Energy,
    /// The rock's slopes as given with the inputs ([`Tool::set_inputs_with`]); `inputs.W_b` and
    /// `inputs.T_b` are then the loads' free parts ([`crate::rock`]), and `rock_anchor` the
    /// relative motion [dPhi, dPhi'] where they were given.
    pub slopes: Slopes,
    pub rock_anchor: [f64; 2],
}

/// What the stops' impacts did over an interval: the momentum the lower part took at them,
/// [angular (N m s), axial (N s)] (I_b and M_b times its speeds' jumps), the impulsive part of
/// what the tool passes up; and the jumps of the top's speeds against a top of finite inertia
/// (src/stops.rs), [rad/s, m/s], which a master that keeps the momentum gives its body too.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stops {
    pub momentum: [f64; 2],
    pub top_jump: [f64; 2],
}

/// The anti stick-slip tool: parameters, the current inputs and the relative motion.
#[derive(Clone, Debug)]
pub struct Tool {
    pub(crate) p: Params,
    pub(crate) d: Derived,
    pub(crate) free: Free,
    /// Current time \[s\].
    pub(crate) t: f64,
    /// Anchor time of `inputs`, `forcing` and `part` (tau = t - t_in).
    pub(crate) t_in: f64,
    pub(crate) inputs: Inputs,
    pub(crate) forcing: Forcing,
    pub(crate) part: Particular,
    /// Grid cell for bracketing roots \[s\].
    pub(crate) cell: f64,
    /// The fastest rate of the motion and the forcing [rad/s].
    pub(crate) omega_max: f64,
    /// The interface inertia while sliding under the law in force ([`crate::interface_inertia`]).
    pub(crate) j_slide: [f64; 4],
    pub(crate) active: bool,
    /// dPhi \[rad\].
    pub(crate) x: f64,
    /// dPhi_dot [rad/s].
    pub(crate) v: f64,
    /// Held with dPhi_dot = 0 at dPhi > 0 (a stick, or riding the end stop): `active` too.
    pub(crate) held: bool,
    /// The gap to the end stop x_max - dPhi \[rad\], carried as its own number: near the stop x is
    /// large and the bounces on it small, below ulp(x), so x alone could not place them.
    pub(crate) gap: f64,
    /// The law in force is the compression law r_c (the screw model; see [`crate::law`]).
    pub(crate) law_c: bool,
    /// The other law: the screw model's, boxed; none with the paper's, whose two laws are one
    /// (so that a copy of the tool, which the FMU makes for a read, stays small).
    pub(crate) alt: Option<Box<Law>>,
    pub(crate) counts: EventCounts,
    pub(crate) events: Vec<Event>,
    pub(crate) energy: Energy,
    /// What the stops' impacts did since the last [`Tool::take_stops`].
    pub(crate) stops: Stops,
    /// The rock's slopes as given, and the share linear in the relative motion the tool
    /// integrates ([`Slopes::relative_share`]); `rock_on` when any slope is not 0. `inputs.W_b` and
    /// `inputs.T_b` hold the loads' free parts (the loads with the relative motion held at 0).
    pub(crate) slopes: Slopes,
    pub(crate) rel: Relative,
    pub(crate) rock_on: bool,
    /// The relative motion [dPhi, dPhi'] where the loads' law was given (the inputs' anchor):
    /// the loads are their free parts less the relative share of the motion since then.
    pub(crate) rock_anchor: [f64; 2],
    /// int W_b dt and int T_b dt since the last [`Tool::take_load_integrals`] (with slopes only).
    pub(crate) load_integrals: [f64; 2],
    /// sin_cos of the forcing's phase and of the free response's phase (pure caches).
    pub(crate) trig: SinCosMemo,
    pub(crate) trig_free: SinCosMemo,
    /// The short ways of `advance_to` for quiet steps are taken (always, but in the test that
    /// checks them against the full search), and how many steps took them there.
    #[cfg(test)]
    pub(crate) quiet_paths: (bool, u64),
}

/// An input's value, rate and second derivative at tau. Just after set_inputs the time is the
/// anchor: the signal is its own coefficients there.
#[inline]
pub(crate) fn signal_at(s: &Signal, tau: f64) -> [f64; 3] {
    if tau == 0.0 {
        // The harmonic at its anchor, a cos 0 + b sin 0 and its derivatives (zeros for no term).
        let h = &s.harmonic;
        [s.c[0] + h.a, s.c[1] + h.omega * h.b, s.c[2] - h.omega * h.omega * h.a]
    } else {
        s.eval(tau)
    }
}

impl Tool {
    /// A tool at rest (non-activated) at time `t0`, under `inputs` anchored at `t0`. If T_e > T_a
    /// already, it activates at once (level-triggered activation).
    pub fn new(p: Params, t0: f64, inputs: Inputs) -> Result<Self, ParamError> {
        let paper = p.validate()?;
        // At rest and compressing the tool follows the compression law; the expansion law waits.
        let d = paper.law(&p, paper.r_c);
        let alt = paper.screw.then(|| Box::new(Law::new(paper.law(&p, paper.r_e))));
        let free = Free::new(&d);
        let mut tool = Tool {
            p,
            d,
            free,
            t: t0,
            t_in: t0,
            inputs,
            forcing: Forcing::default(),
            part: Particular::default(),
            cell: 0.0,
            omega_max: 0.0,
            j_slide: interface_inertia(&p, &d, true),
            active: false,
            x: 0.0,
            v: 0.0,
            held: false,
            gap: d.x_max,
            law_c: true,
            alt,
            counts: EventCounts::default(),
            events: Vec::new(),
            energy: Energy::default(),
            stops: Stops::default(),
            slopes: Slopes::ZERO,
            rel: Relative::default(),
            rock_on: false,
            rock_anchor: [0.0; 2],
            load_integrals: [0.0; 2],
            trig: SinCosMemo::default(),
            trig_free: SinCosMemo::default(),
            #[cfg(test)]
            quiet_paths: (true, 0),
        };
        tool.load_inputs(inputs);
        tool.start_energy();
        tool.trigger_at_rest(false);
        Ok(tool)
    }

    /// Restores a tool from its [`Memory`].
    pub fn restore(p: Params, m: &Memory) -> Result<Self, ParamError> {
        let mut tool = Self::new(p, m.t_in, m.inputs)?;
        // The inputs hold the loads' free parts already: the slopes change the oscillator only.
        if tool.use_slopes(m.slopes) {
            tool.rock_anchor = m.rock_anchor;
            tool.load_inputs(m.inputs);
        }
        tool.events.clear();
        tool.t = m.t;
        tool.active = m.active;
        tool.x = m.x;
        tool.v = m.v;
        tool.held = m.held && m.active;
        tool.gap = m.gap;
        tool.use_law(m.law_c || !tool.d.screw);
        tool.counts = m.counts;
        tool.energy = m.energy;
        Ok(tool)
    }

    pub fn memory(&self) -> Memory {
        Memory {
            t: self.t,
            t_in: self.t_in,
            inputs: self.inputs,
            active: self.active,
            x: self.x,
            v: self.v,
            held: self.held,
            gap: self.gap,
            law_c: self.law_c,
            counts: self.counts,
            energy: self.energy,
            slopes: self.slopes,
            rock_anchor: self.rock_anchor,
        }
    }

    pub fn params(&self) -> &Params {
        &self.p
    }

    pub fn derived(&self) -> &Derived {
        &self.d
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn counts(&self) -> EventCounts {
        self.counts
    }

    /// What the stops' impacts did since the last call, and forgets it.
    pub fn take_stops(&mut self) -> Stops {
        std::mem::take(&mut self.stops)
    }

    /// The events since the last drain, in time order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    pub fn drain_events(&mut self) -> std::vec::Drain<'_, Event> {
        self.events.drain(..)
    }

    /// The inputs currently in force, anchored at the current time (with slopes, W_b and T_b
    /// are the loads' free parts: [`Outputs`](crate::Outputs) has the loads).
    pub fn inputs_now(&self) -> Inputs {
        if self.t == self.t_in {
            // Anchored now already (as just after set_inputs): the inputs as given.
            return self.inputs;
        }
        self.inputs.shifted(self.t - self.t_in)
    }

    /// One input in force, anchored at the current time (of [`Tool::inputs_now`], the one `pick`
    /// takes).
    pub fn input_now(&self, pick: impl Fn(&Inputs) -> &Signal) -> Signal {
        let s = pick(&self.inputs);
        if self.t == self.t_in {
            return *s;
        }
        s.shifted(self.t - self.t_in)
    }

    fn load_inputs(&mut self, inputs: Inputs) {
        self.t_in = self.t;
        self.inputs = inputs;
        let previous_n = self.forcing.n_harmonics;
        let previous_omegas = self.forcing.harmonics.map(|h| h.omega);
        self.forcing.rebuild(&self.p, &self.d, &inputs);
        if self.rock_on {
            self.forcing.poly[0] += self.anchor_share(&self.d);
        }
        let forcing = &self.forcing;
        let same_frequencies = forcing.n_harmonics == previous_n
            && forcing
                .harmonics()
                .iter()
                .zip(&previous_omegas)
                .all(|(a, &w)| a.omega == w);
        if !same_frequencies || self.cell == 0.0 {
            let mut period = self.free.period().min(forcing.shortest_period());
            let fastest_forcing = forcing.harmonics().iter().map(|h| h.omega.abs()).fold(0.0, f64::max);
            self.omega_max = self.free.fastest().max(self.free.omega_0).max(fastest_forcing);
            if let Some(alt) = self.alt.as_deref() {
                // Cells and rates that serve both laws.
                let other = &alt.free;
                period = period.min(other.period());
                self.omega_max = self.omega_max.max(other.fastest()).max(other.omega_0);
            }
            self.cell = period / CELLS_PER_PERIOD;
        }
        self.part.update(&self.d, &self.forcing);
        if let Some(mut alt) = self.alt.take() {
            alt.forcing.rebuild(&self.p, &alt.d, &inputs);
            if self.rock_on {
                alt.forcing.poly[0] += self.anchor_share(&alt.d);
            }
            alt.part.update(&alt.d, &alt.forcing);
            self.alt = Some(alt);
        }
    }

    /// New inputs from the current time on, anchored at it.
    ///
    /// With `impulse`, a jump of the top velocities against the inputs in force is a kinematic
    /// impulse: Eq (9) integrated over the jump gives
    /// M_eq d(dPhi_dot) = I_b dOmega_t + r_i M_b dV_t. Without it, the relative motion is kept and
    /// only the top's kinematics change (a corrected estimate of the top velocity, not an event).
    ///
    /// A jump of d(dPhi_dot) within [`IMPULSE_THRESHOLD`] of the top's speed
    /// (1 rad/s + |Omega_t| + |V_t| / alpha) is rounding in the caller's derivatives (finite
    /// differences of a sampled signal jitter by an ulp over h), not an impact: it is taken as a
    /// correction. Otherwise every such jitter at rest would activate the tool for an instant.
    // Inline: the caller's inputs (192 bytes) are then not copied twice.
    #[inline]
    pub fn set_inputs(&mut self, inputs: Inputs, impulse: bool) -> Result<(), SolveError> {
        self.set_inputs_with(inputs, Slopes::ZERO, impulse)
    }

    /// New inputs from the current time on, as [`Tool::set_inputs`], with the rock's loads a
    /// linear law of the bit's motion about its motion now: W_b(tau) = inputs.W_b(tau) +
    /// slopes.W_b . (q_b(tau) - q_b(now)), q_b = (Phi_b, omega_b, U_b, v_b), T_b likewise,
    /// integrated implicitly (exactly) with the relative motion (module [`crate::rock`]).
    /// `Slopes::ZERO` gives the loads as the inputs hold them.
    #[inline]
    pub fn set_inputs_with(&mut self, inputs: Inputs, slopes: Slopes, impulse: bool) -> Result<(), SolveError> {
        if !(inputs.is_finite() && slopes.is_finite()) {
            return Err(SolveError::NonFiniteInputs);
        }
        // The top's velocities before: all an impulse needs of the old inputs.
        let old = if impulse { self.top_velocity() } else { [0.0; 2] };
        let stored = if self.accounting() { self.stored_energy() } else { 0.0 };
        self.use_slopes(slopes);
        let inputs = if self.rock_on {
            // The loads' free parts, about the relative motion now (at rest none).
            self.rock_anchor = if self.active { [self.x, self.v] } else { [0.0; 2] };
            let u = &inputs;
            let (w_b, t_b) = self
                .slopes
                .free_loads(&u.W_b, &u.T_b, &u.Phi_t, &u.U_t)
                .ok_or(SolveError::NonFiniteInputs)?;
            Inputs {
                W_b: w_b,
                T_b: t_b,
                ..inputs
            }
        } else {
            inputs
        };
        if !inputs.is_finite() {
            return Err(SolveError::NonFiniteInputs);
        }
        self.load_inputs(inputs);
        if impulse {
            let (omega_t, v_t) = (inputs.Phi_t.eval(0.0)[1], inputs.U_t.eval(0.0)[1]);
            let d_omega = omega_t - old[0];
            let d_vel = v_t - old[1];
            let dv = (self.p.I_b * d_omega + self.d.r_i * self.p.M_b * d_vel) / self.d.M_eq;
            let speed = 1.0 + omega_t.abs() + v_t.abs() / self.d.alpha;
            if dv.abs() > IMPULSE_THRESHOLD * speed {
                self.apply_relative_velocity_jump(dv);
            }
        }
        if !self.active {
            self.trigger_at_rest(false);
        }
        if self.accounting() {
            self.tally_top_jump(stored);
        }
        Ok(())
    }

    /// The top's speeds jump by `jump` at tau (an impact against a top of finite inertia): the
    /// inputs Phi_t and U_t over the rest of the interval get the linear term jump (tau' - tau).
    /// Only speeds change: the accelerations, so the forcing of Eq (9), do not, but for the
    /// rock's slopes: the loads' free parts follow the top's motion, W_b by dW_b/domega_b
    /// jump_omega + dW_b/dv_b jump_v at once and by the angle and position slopes times
    /// jump (tau' - tau) after it, T_b likewise.
    pub(crate) fn jump_top(&mut self, tau: f64, jump: [f64; 2]) {
        for (signal, j) in [(&mut self.inputs.Phi_t, jump[0]), (&mut self.inputs.U_t, jump[1])] {
            signal.c[0] -= j * tau;
            signal.c[1] += j;
        }
        if self.rock_on {
            self.loads_follow_top_jump(tau, jump);
        }
    }

    pub(crate) fn push(&mut self, t: f64, kind: EventKind, from: ToolState, to: ToolState, dphi_dot: f64) {
        self.counts.record(kind);
        self.events.push(Event {
            t,
            kind,
            from,
            to,
            dPhi: self.x,
            dPhi_dot: dphi_dot,
        });
    }

    fn apply_relative_velocity_jump(&mut self, dv: f64) {
        let t = self.t;
        let tau = t - self.t_in;
        if !self.active {
            if dv > 0.0 {
                self.active = true;
                self.v = dv;
                self.push(
                    t,
                    EventKind::Activation,
                    ToolState::NonActivated,
                    ToolState::Compression,
                    0.0,
                );
                self.choose_law(tau);
            }
            return;
        }
        let before = self.v;
        let was_held = self.held;
        self.held = false;
        self.v += dv;
        if self.x <= 0.0 && self.v < 0.0 {
            self.return_stop(tau, tau, self.v);
            return;
        }
        if self.gap <= 0.0 && self.v > 0.0 {
            self.stroke_stop(tau, tau, self.v);
            return;
        }
        if was_held && self.v != 0.0 {
            let to = if self.v > 0.0 {
                ToolState::Compression
            } else {
                ToolState::Expansion
            };
            self.push(t, EventKind::Slip, ToolState::TransientEquilibrium, to, before);
        } else if before * self.v < 0.0 {
            let (from, to) = if before > 0.0 {
                (ToolState::Compression, ToolState::Expansion)
            } else {
                (ToolState::Expansion, ToolState::Compression)
            };
            self.push(t, EventKind::Turn, from, to, before);
        }
        self.held = was_held && self.v == 0.0;
        self.choose_law(tau);
    }

    /// The screw model's law for the slide now (its direction and the load's flank).
    fn choose_law(&mut self, tau: f64) {
        if self.d.screw && self.v != 0.0 {
            let n = self.flank_sign(tau, [self.x, self.v, 0.0, 0.0]);
            self.use_law(Tool::law_for(self.v.signum(), n));
        }
    }

    /// The state holding just after the current time (Table 1).
    pub fn state(&self) -> ToolState {
        if !self.active {
            return ToolState::NonActivated;
        }
        let tau = self.t - self.t_in;
        let f = self.forcing.eval_with(tau, &self.trig);
        let a = dynamics::dPhi_ddot(&self.d, f[0], self.x, self.v);
        self.state_with(a)
    }

    /// The state holding just after the current time, given dPhi'' now.
    pub(crate) fn state_with(&self, a: f64) -> ToolState {
        if !self.active {
            return ToolState::NonActivated;
        }
        if self.held {
            return ToolState::TransientEquilibrium;
        }
        match sign_after(&[self.v, a]) {
            s if s > 0.0 => ToolState::Compression,
            s if s < 0.0 => ToolState::Expansion,
            _ => ToolState::TransientEquilibrium,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::inputs::{Harmonic, Signal};

    #[test]
    fn shifted_signals_evaluate_as_the_original() {
        let s = Signal {
            c: [1.5, -0.25, 3.0],
            harmonic: Harmonic {
                omega: 7.0,
                a: 0.4,
                b: -1.2,
            },
        };
        for (tau0, ds) in [(0.3, 0.0), (0.3, 0.11), (2.0, 1.7)] {
            let a = s.eval(tau0 + ds);
            let b = s.shifted(tau0).eval(ds);
            for i in 0..3 {
                assert!((a[i] - b[i]).abs() < 1e-12 * (1.0 + a[i].abs()), "{tau0} {ds} {i}");
            }
        }
    }
}
