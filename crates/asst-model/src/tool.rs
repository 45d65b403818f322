//! The event driver: [`Tool`] advances the anti stick-slip tool over an interval exactly, with
//! every switch of Table 1 located inside it.
//!
//! Events are the roots of F = T_e - T_a (activation), of x' = dPhi_dot (turn) and of x = dPhi
//! (return), searched by [`crate::roots`] on a grid of cells much shorter than every period
//! involved, on the closed form of [`crate::oscillator`] through [`crate::segment`]. The
//! trajectory restarts from each event in the new state, inside the interval.

use crate::dynamics::{self, Forcing};
use crate::inputs::{Inputs, Signal, SinCosMemo};
use crate::oscillator::{Free, Particular};
use crate::params::{Derived, ParamError, Params};
use crate::roots::{Search, first_root, refine, sign_after};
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
    /// The longest interval one advance takes at this cell size [s].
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
    pub counts: EventCounts,
}

/// The anti stick-slip tool: parameters, the current inputs and the relative motion.
#[derive(Clone, Debug)]
pub struct Tool {
    pub(crate) p: Params,
    pub(crate) d: Derived,
    pub(crate) free: Free,
    /// Current time [s].
    pub(crate) t: f64,
    /// Anchor time of `inputs`, `forcing` and `part` (tau = t - t_in).
    pub(crate) t_in: f64,
    pub(crate) inputs: Inputs,
    pub(crate) forcing: Forcing,
    pub(crate) part: Particular,
    /// Grid cell for bracketing roots [s].
    pub(crate) cell: f64,
    /// The fastest rate of the motion and the forcing [rad/s].
    pub(crate) omega_max: f64,
    pub(crate) active: bool,
    /// dPhi [rad].
    pub(crate) x: f64,
    /// dPhi_dot [rad/s].
    pub(crate) v: f64,
    pub(crate) counts: EventCounts,
    pub(crate) events: Vec<Event>,
    /// sin_cos of the forcing's phase and of the free response's phase (pure caches).
    pub(crate) trig: SinCosMemo,
    pub(crate) trig_free: SinCosMemo,
}

/// An input's value, rate and second derivative at tau. Just after set_inputs the time is the
/// anchor: the signal is its own coefficients there.
#[inline]
pub(crate) fn signal_at(s: &Signal, tau: f64) -> [f64; 3] {
    if tau == 0.0 {
        let h = s.harmonic.eval(0.0);
        [s.c[0] + h[0], s.c[1] + h[1], s.c[2] + h[2]]
    } else {
        s.eval(tau)
    }
}

impl Tool {
    /// A tool at rest (non-activated) at time `t0`, under `inputs` anchored at `t0`. If T_e > T_a
    /// already, it activates at once (level-triggered activation).
    pub fn new(p: Params, t0: f64, inputs: Inputs) -> Result<Self, ParamError> {
        let d = p.validate()?;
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
            active: false,
            x: 0.0,
            v: 0.0,
            counts: EventCounts::default(),
            events: Vec::new(),
            trig: SinCosMemo::default(),
            trig_free: SinCosMemo::default(),
        };
        tool.load_inputs(inputs);
        tool.trigger_at_rest(false);
        Ok(tool)
    }

    /// Restores a tool from its [`Memory`].
    pub fn restore(p: Params, m: &Memory) -> Result<Self, ParamError> {
        let mut tool = Self::new(p, m.t_in, m.inputs)?;
        tool.events.clear();
        tool.t = m.t;
        tool.active = m.active;
        tool.x = m.x;
        tool.v = m.v;
        tool.counts = m.counts;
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
            counts: self.counts,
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

    /// The events since the last drain, in time order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    pub fn drain_events(&mut self) -> std::vec::Drain<'_, Event> {
        self.events.drain(..)
    }

    /// The inputs currently in force, anchored at the current time.
    pub fn inputs_now(&self) -> Inputs {
        self.inputs.shifted(self.t - self.t_in)
    }

    fn load_inputs(&mut self, inputs: Inputs) {
        self.t_in = self.t;
        self.inputs = inputs;
        let previous_n = self.forcing.n_harmonics;
        let previous_omegas = self.forcing.harmonics.map(|h| h.omega);
        self.forcing.rebuild(&self.p, &self.d, &inputs);
        let forcing = &self.forcing;
        let same_frequencies = forcing.n_harmonics == previous_n
            && forcing
                .harmonics()
                .iter()
                .zip(&previous_omegas)
                .all(|(a, &w)| a.omega == w);
        if !same_frequencies || self.cell == 0.0 {
            self.cell = self.free.period(&self.d).min(forcing.shortest_period()) / CELLS_PER_PERIOD;
            let fastest_forcing = forcing.harmonics().iter().map(|h| h.omega.abs()).fold(0.0, f64::max);
            self.omega_max = (self.free.sigma + self.free.root)
                .max(self.d.omega_n)
                .max(fastest_forcing);
        }
        self.part.update(&self.d, &self.forcing);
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
    pub fn set_inputs(&mut self, inputs: Inputs, impulse: bool) -> Result<(), SolveError> {
        if !inputs.is_finite() {
            return Err(SolveError::NonFiniteInputs);
        }
        let old = if impulse { self.inputs_now() } else { inputs };
        self.load_inputs(inputs);
        if impulse {
            let (omega_t, v_t) = (inputs.Phi_t.eval(0.0)[1], inputs.U_t.eval(0.0)[1]);
            let d_omega = omega_t - old.Phi_t.eval(0.0)[1];
            let d_vel = v_t - old.U_t.eval(0.0)[1];
            let dv = (self.p.I_b * d_omega + self.d.r_i * self.p.M_b * d_vel) / self.d.M_eq;
            let speed = 1.0 + omega_t.abs() + v_t.abs() / self.d.alpha;
            if dv.abs() > IMPULSE_THRESHOLD * speed {
                self.apply_relative_velocity_jump(dv);
            }
        }
        if !self.active {
            self.trigger_at_rest(false);
        }
        Ok(())
    }

    fn push(&mut self, t: f64, kind: EventKind, from: ToolState, to: ToolState, dphi_dot: f64) {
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
            }
            return;
        }
        let before = self.v;
        self.v += dv;
        if self.x <= 0.0 && self.v < 0.0 {
            self.return_to_rest(t, before);
        } else if before * self.v < 0.0 {
            let (from, to) = if before > 0.0 {
                (ToolState::Compression, ToolState::Expansion)
            } else {
                (ToolState::Expansion, ToolState::Compression)
            };
            self.push(t, EventKind::Turn, from, to, before);
        }
    }

    fn return_to_rest(&mut self, t: f64, dphi_dot: f64) {
        self.x = 0.0;
        self.push(
            t,
            EventKind::Return,
            ToolState::Expansion,
            ToolState::NonActivated,
            dphi_dot,
        );
        self.x = 0.0;
        self.v = 0.0;
        self.active = false;
        self.trigger_at_rest(true);
    }

    /// Level-triggered activation at the current instant: T_e > T_a just after it.
    fn trigger_at_rest(&mut self, after_return: bool) {
        let f = self.forcing.eval(self.t - self.t_in);
        if sign_after(&f) > 0.0 {
            self.active = true;
            self.x = 0.0;
            self.v = 0.0;
            let kind = if after_return {
                EventKind::Reactivation
            } else {
                EventKind::Activation
            };
            self.push(self.t, kind, ToolState::NonActivated, ToolState::Compression, 0.0);
        }
    }

    /// Advances the tool by h: [`Tool::advance_to`] `(t + h)`.
    pub fn advance(&mut self, h: f64) -> Result<(), SolveError> {
        self.advance_to(self.t + h)
    }

    /// Advances the tool to `t_end` under the inputs in force (extrapolated from their anchor),
    /// locating and carrying out every event inside the interval. The time afterwards is exactly
    /// `t_end`: a caller that keeps time as t0 + n h accumulates no rounding here.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), SolveError> {
        let h = t_end - self.t;
        if !(h.is_finite() && h > 0.0) {
            return Err(SolveError::BadStep(h));
        }
        let cell = self.cell;
        if h / cell > MAX_CELLS_PER_ADVANCE {
            return Err(SolveError::StepTooLong { h, cell });
        }
        let tau_end = t_end - self.t_in;
        let mut tau = self.t - self.t_in;
        let mut n_events = 0usize;
        // Evaluations so far (the bound on the work of this call).
        let work = std::cell::Cell::new(0u64);
        while tau < tau_end {
            n_events += 1;
            if n_events > MAX_EVENTS_PER_ADVANCE {
                return Err(SolveError::TooManyEvents { t: self.t });
            }
            if work.get() > MAX_EVALUATIONS_PER_ADVANCE {
                return Err(SolveError::TooMuchWork {
                    t: self.t,
                    events: n_events - 1,
                });
            }
            if !self.active {
                // Non-activated (Eq 15): wait for T_e > T_a.
                let (forcing, trig) = (&self.forcing, &self.trig);
                let g = |s: f64| {
                    work.set(work.get() + 1);
                    let [f, df, ddf] = forcing.eval_with(s, trig);
                    [f, df, ddf, 0.0]
                };
                let at_lo = g(tau);
                let found = if sign_after(&at_lo[..3]) > 0.0 {
                    // Already above T_a (a restored or hand-made state): level-triggered, now.
                    Search::Root(tau)
                } else {
                    first_root(g, 0, -1.0, tau, tau_end, cell, at_lo)
                };
                match found {
                    Search::Root(ta) => {
                        tau = ta;
                        self.t = self.t_in + ta;
                        self.active = true;
                        self.x = 0.0;
                        self.v = 0.0;
                        self.push(
                            self.t,
                            EventKind::Activation,
                            ToolState::NonActivated,
                            ToolState::Compression,
                            0.0,
                        );
                    }
                    Search::Clear(_) => break,
                }
                continue;
            }
            // Activated (Eq 16): look for the next turn, and for a return before it.
            let seg = self.segment(tau);
            // x, dPhi_dot, and from Eq (14) and its derivative the relative acceleration and jerk,
            // evaluated directly so that rounding in the closed form cannot flip their signs.
            let [f, df, _] = self.forcing.eval(tau);
            let acc = dynamics::dPhi_ddot(&self.d, f, self.x, self.v);
            let jerk = dynamics::dPhi_ddot(&self.d, df, self.v, acc);
            let start = [self.x, self.v, acc, jerk];
            let sgn = match sign_after(&start[1..]) {
                0.0 => 1.0,
                s => s,
            };
            if sgn < 0.0 && self.x <= 0.0 {
                self.return_to_rest(self.t, self.v);
                continue;
            }
            let g = |s: f64| {
                work.set(work.get() + 1);
                self.eval_segment(&seg, s)
            };
            let (stop, turn, at) = match first_root(g, 1, sgn, tau, tau_end, cell, start) {
                Search::Root(tt) => (tt, true, g(tt)),
                Search::Clear(at) => (tau_end, false, at),
            };
            if sgn < 0.0 && turn && at[0].abs() <= seg.grazing() {
                // The expansion ends with dPhi_dot = 0 at dPhi = 0 within [`GRAZING`] (dPhi is at
                // its minimum there): a grazing return. dPhi has a double root, which only the
                // simple root of dPhi_dot locates well.
                tau = stop;
                self.t = self.t_in + stop;
                self.return_to_rest(self.t, at[1]);
                continue;
            }
            if sgn < 0.0 && at[0] <= 0.0 {
                // dPhi reaches 0 before the turn: x is monotone here, so one bracket holds the root.
                let tr = refine(
                    |s| {
                        let r = g(s);
                        (r[0], r[1])
                    },
                    tau,
                    stop,
                );
                let v_stop = g(tr)[1];
                tau = tr;
                self.t = self.t_in + tr;
                self.return_to_rest(self.t, v_stop);
                continue;
            }
            tau = stop;
            self.x = at[0];
            self.v = at[1];
            if !(self.x.is_finite() && self.v.is_finite()) {
                return Err(SolveError::NonFiniteState { t: self.t_in + tau });
            }
            if turn {
                self.t = self.t_in + stop;
                self.v = 0.0;
                let (from, to) = if sgn > 0.0 {
                    (ToolState::Compression, ToolState::Expansion)
                } else {
                    (ToolState::Expansion, ToolState::Compression)
                };
                self.push(self.t, EventKind::Turn, from, to, 0.0);
            }
        }
        self.t = t_end;
        if self.active && !(self.x.is_finite() && self.v.is_finite()) {
            return Err(SolveError::NonFiniteState { t: t_end });
        }
        Ok(())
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
