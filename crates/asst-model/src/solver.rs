//! Exact advance of the tool over an interval, with every switch of Table 1 located inside it.
//!
//! Between events the activated tool is the linear oscillator of Eq (9) in x = dPhi:
//!
//! ```text
//! M_eq x'' + c x' + k x = F(tau),   F = T_e - T_a,   c = D_b alpha r_i,   k = K_b alpha r_i
//! ```
//!
//! and the forcing is a quadratic plus harmonic terms (see [`Forcing`]). Its solution is the sum of
//! a particular solution, found by undetermined coefficients, and the free response
//! e^{-sigma s} (y0 C(s) + w S(s)), so x, x', x'' and x''' are known in closed form at any instant.
//! Events are the roots of F (activation), x' (turn) and x (return). Each is bracketed on a grid
//! of cells much shorter than every period involved, with a check of the derivative's sign so that
//! a pair of roots cannot hide inside a cell, and refined by safeguarded Newton iteration to
//! rounding level. The trajectory restarts from the event in the new state, inside the interval.

use std::cell::OnceCell;

use super::dynamics::{self, Forcing, MAX_HARMONICS};
use super::inputs::{Harmonic, Inputs, Signal, SinCosMemo};
use super::params::{Derived, ParamError, Params};
use super::state::{Event, EventCounts, EventKind, ToolState};

/// Cells per shortest period used to bracket roots.
const CELLS_PER_PERIOD: f64 = 16.0;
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

/// The particular solution of Eq (9) for a [`Forcing`]: q0 + q1 tau + q2 tau^2 / 2 plus one
/// term per harmonic of the forcing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Particular {
    q: [f64; 3],
    /// Non-resonant terms A cos + B sin, or (resonance, c = 0 and omega = omega_n) tau (A cos + B sin).
    terms: [(Harmonic, bool); MAX_HARMONICS],
    /// The frequency response used for each term, by frequency.
    gains: [(f64, Gain); MAX_HARMONICS],
    n: usize,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Gain {
    Regular { re: f64, im: f64 },
    Resonant { inv_2mw: f64 },
}

impl Default for Gain {
    fn default() -> Self {
        Gain::Regular { re: 0.0, im: 0.0 }
    }
}

impl Particular {
    /// The particular solution for `f`. The frequency responses of `previous` are reused for the
    /// harmonics whose frequency has not changed, which is every step of a steady loading.
    #[cfg(test)]
    fn new(d: &Derived, f: &Forcing, previous: &Particular) -> Self {
        let mut p = *previous;
        p.update(d, f);
        p
    }

    /// Becomes the particular solution for `f`, in place (no struct built and copied each step),
    /// keeping the frequency responses of the harmonics whose frequency has not changed.
    fn update(&mut self, d: &Derived, f: &Forcing) {
        let (m, c, k) = (d.M_eq, d.c, d.k);
        let [f0, f1, f2] = f.poly;
        let q2 = f2 / k;
        let q1 = (f1 - c * q2) / k;
        let q0 = (f0 - m * q2 - c * q1) / k;
        self.q = [q0, q1, q2];
        let previous_n = self.n;
        for (i, h) in f.harmonics().iter().enumerate() {
            let w = h.omega;
            let gain = match self.gains[i] {
                (omega, g) if i < previous_n && omega == w => g,
                _ => Self::gain(d, w),
            };
            self.gains[i] = (w, gain);
            self.terms[i] = match gain {
                // A cos + B sin with (k - m w^2) A + c w B = a and (k - m w^2) B - c w A = b.
                Gain::Regular { re, im } => (
                    Harmonic {
                        omega: w,
                        a: re * h.a - im * h.b,
                        b: re * h.b + im * h.a,
                    },
                    false,
                ),
                // Undamped resonance: x_p = tau (A cos + B sin) with 2 m w (B cos - A sin) = a cos + b sin.
                Gain::Resonant { inv_2mw } => (
                    Harmonic {
                        omega: w,
                        a: -h.b * inv_2mw,
                        b: h.a * inv_2mw,
                    },
                    true,
                ),
            };
        }
        self.n = f.harmonics().len();
    }

    /// The oscillator's response to a harmonic of frequency w: 1 / (k - m w^2 + i c w).
    fn gain(d: &Derived, w: f64) -> Gain {
        let (m, c, k) = (d.M_eq, d.c, d.k);
        let kk = k - m * w * w;
        let cc = c * w;
        let det = kk * kk + cc * cc;
        if det > (1e-12 * k) * (1e-12 * k) {
            Gain::Regular {
                re: kk / det,
                im: cc / det,
            }
        } else {
            Gain::Resonant {
                inv_2mw: 1.0 / (2.0 * m * w),
            }
        }
    }

    /// x_p, x_p', x_p'', x_p''' at tau.
    #[inline]
    #[cfg(test)]
    fn eval(&self, tau: f64) -> [f64; 4] {
        self.eval_with(tau, &SinCosMemo::default())
    }

    /// As [`Particular::eval`], with sines and cosines taken from (and kept in) `memo`.
    #[inline(always)]
    fn eval_with(&self, tau: f64, memo: &SinCosMemo) -> [f64; 4] {
        let [q0, q1, q2] = self.q;
        let mut out = [q0 + tau * (q1 + 0.5 * tau * q2), q1 + tau * q2, q2, 0.0];
        for (h, resonant) in &self.terms[..self.n] {
            let s = h.eval_with(tau, memo);
            if *resonant {
                out[0] += tau * s[0];
                out[1] += s[0] + tau * s[1];
                out[2] += 2.0 * s[1] + tau * s[2];
                out[3] += 3.0 * s[2] + tau * s[3];
            } else {
                for i in 0..4 {
                    out[i] += s[i];
                }
            }
        }
        out
    }
}

/// The free response e^{-sigma s} (y0 C(s) + w S(s)), where C and S solve u'' = -lambda u with
/// C(0) = 1, C'(0) = 0, S(0) = 0, S'(0) = 1 and lambda = k/m - sigma^2 (cos and sin for the
/// under-damped tool, 1 and s when critically damped, cosh and sinh when over-damped).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Free {
    sigma: f64,
    lambda: f64,
    /// sqrt(|lambda|).
    root: f64,
}

impl Free {
    fn new(d: &Derived) -> Self {
        let sigma = d.c / (2.0 * d.M_eq);
        let lambda = d.k / d.M_eq - sigma * sigma;
        Self {
            sigma,
            lambda,
            root: lambda.abs().sqrt(),
        }
    }

    /// (e^{-sigma s} C(s), e^{-sigma s} S(s)), without overflow in the over-damped case.
    #[inline]
    #[cfg(test)]
    fn basis(&self, s: f64) -> (f64, f64) {
        self.basis_with(s, &SinCosMemo::default())
    }

    /// As [`Free::basis`], with sin and cos taken from (and kept in) `memo`.
    #[inline(always)]
    fn basis_with(&self, s: f64, memo: &SinCosMemo) -> (f64, f64) {
        if self.lambda > 0.0 {
            let e = if self.sigma == 0.0 {
                1.0
            } else {
                (-self.sigma * s).exp()
            };
            let (sn, cs) = memo.sin_cos(self.root * s);
            (e * cs, e * sn / self.root)
        } else if self.lambda < 0.0 {
            let bs = self.root * s;
            if bs.abs() < 1.0 {
                // Near critical damping: sinh keeps its digits where the exponentials would cancel.
                let e = (-self.sigma * s).exp();
                return (e * bs.cosh(), e * bs.sinh() / self.root);
            }
            let p = ((self.root - self.sigma) * s).exp();
            let q = (-(self.root + self.sigma) * s).exp();
            (0.5 * (p + q), 0.5 * (p - q) / self.root)
        } else {
            let e = (-self.sigma * s).exp();
            (e, e * s)
        }
    }

    /// The shortest time scale of the free response: its period, or 2 pi / omega_n when it does
    /// not oscillate.
    fn period(&self, d: &Derived) -> f64 {
        std::f64::consts::TAU / if self.lambda > 0.0 { self.root } else { d.omega_n }
    }
}

/// Derivatives of x kept at the start of a segment for its Taylor series.
const TAYLOR_TERMS: usize = 8;
/// The Taylor series serves while (tau - tau_s) * omega_max stays below this; its truncation error
/// there is below 1e-36 relative.
const TAYLOR_REACH: f64 = 1e-4;

/// An activated stretch: x(tau) = x_p(tau) + free response started at tau_s.
///
/// Near its start the closed form loses digits to cancellation (x_p and the free response are
/// each much larger than the motion since tau_s), which could fake a sign change of dPhi_dot just
/// after an event. There the segment uses its Taylor series instead, built from the exact
/// derivatives at tau_s by Eq (9) differentiated: x^(n+2) = (F^(n) - c x^(n+1) - k x^(n)) / M_eq.
#[derive(Clone, Debug)]
struct Segment {
    tau_s: f64,
    y0: f64,
    w: f64,
    x0: f64,
    v0: f64,
    /// The size of the terms the closed form adds up: the scale of the deflection.
    scale: f64,
    /// x^(n)(tau_s) / n!, computed the first time an evaluation falls within reach.
    taylor: OnceCell<[f64; TAYLOR_TERMS]>,
    reach: f64,
}

/// Everything about the tool's motion that the outputs need at one instant.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    pub t: f64,
    pub Phi_t: f64,
    pub U_t: f64,
    pub W_b: f64,
    pub T_b: f64,
    /// Rotation of the lower part Phi_b = Phi_t - dPhi [rad].
    pub Phi_b: f64,
    /// Axial displacement of the lower part U_b = U_t - dU [m], positive downwards.
    pub U_b: f64,
    /// Angular velocity of the lower part [rad/s].
    pub omega_b: f64,
    /// Axial velocity of the lower part [m/s], positive downwards.
    pub v_b: f64,
    pub dPhi: f64,
    pub dU: f64,
    pub dPhi_dot: f64,
    pub dU_dot: f64,
    /// Relative acceleration dPhi'' of Eq (14) [rad/s^2].
    pub dPhi_ddot: f64,
    /// External torque of Eq (11) [N m].
    pub T_e: f64,
    /// Internal torque of Eq (12) [N m].
    pub T_i: f64,
    /// Activation torque of Eq (13) [N m].
    pub T_a: f64,
    /// Torque the top section passes to the lower part through the spline, I_b Phi_b'' + T_b
    /// (Eq 7) [N m], positive in the sense of rotation. The lower part acts on the top with its
    /// opposite.
    pub T_top: f64,
    /// Axial force the top section passes to the lower part, M_b U_b'' - M_b g + W_b (Eq 6) [N],
    /// positive downwards. The lower part acts on the top with its opposite.
    pub F_top: f64,
    /// The part of T_top that does not depend on the top's accelerations:
    /// T_top = T_top0 + J_tt Phi_t'' + J_tu U_t'' in the state holding [N m].
    pub T_top0: f64,
    /// The part of F_top that does not depend on the top's accelerations:
    /// F_top = F_top0 + J_ut Phi_t'' + J_uu U_t'' [N].
    pub F_top0: f64,
    /// The interface inertia: how T_top and F_top depend on the top's angular and axial
    /// accelerations, [J_tt, J_tu, J_ut, J_uu] [kg m^2, kg m, kg m, kg] ([`interface_inertia`]).
    pub J: [f64; 4],
    /// dT_top/dt and dF_top/dt just after the current time, under the inputs in force [N m/s, N/s].
    pub T_top_rate: f64,
    pub F_top_rate: f64,
    pub state: ToolState,
}

/// The interface inertia [J_tt, J_tu, J_ut, J_uu] of the tool seen from its top: the loads it
/// passes up grow by J times the top's accelerations (Phi_t'', U_t'').
///
/// At rest (Eq 15) the lower part moves with the top: T_top = I_b Phi_t'' + T_b and
/// F_top = M_b U_t'' - M_b g + W_b, so J = diag(I_b, M_b). Activated, Eq (14) gives
/// dPhi'' = (r_i M_b U_t'' + I_b Phi_t'' + ...) / M_eq, and with Phi_b'' = Phi_t'' - dPhi'' and
/// U_b'' = U_t'' - alpha dPhi'' in Eqs (7) and (6):
///
/// ```text
/// J_tt = I_b (1 - I_b / M_eq) = I_b M_b alpha r_i / M_eq     J_tu = -I_b r_i M_b / M_eq
/// J_ut = -M_b alpha I_b / M_eq                              J_uu = M_b (1 - alpha r_i M_b / M_eq) = M_b I_b / M_eq
/// ```
///
/// J_tu and J_ut differ (by r_i / alpha) because the spline's friction makes the constraint
/// non-ideal: the matrix is not symmetric.
pub fn interface_inertia(p: &Params, d: &Derived, active: bool) -> [f64; 4] {
    if !active {
        return [p.I_b, 0.0, 0.0, p.M_b];
    }
    let (i_b, m_b) = (p.I_b, p.M_b);
    [
        i_b * (m_b * d.alpha * d.r_i) / d.M_eq,
        -i_b * d.r_i * m_b / d.M_eq,
        -m_b * d.alpha * i_b / d.M_eq,
        m_b * i_b / d.M_eq,
    ]
}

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
    p: Params,
    d: Derived,
    free: Free,
    /// Current time [s].
    t: f64,
    /// Anchor time of `inputs`, `forcing` and `part` (tau = t - t_in).
    t_in: f64,
    inputs: Inputs,
    forcing: Forcing,
    part: Particular,
    /// Grid cell for bracketing roots [s].
    cell: f64,
    /// The fastest rate of the motion and the forcing [rad/s].
    omega_max: f64,
    active: bool,
    /// dPhi [rad].
    x: f64,
    /// dPhi_dot [rad/s].
    v: f64,
    counts: EventCounts,
    events: Vec<Event>,
    /// sin_cos of the forcing's phase and of the free response's phase (pure caches).
    trig: SinCosMemo,
    trig_free: SinCosMemo,
}

/// An input's value, rate and second derivative at tau. Just after set_inputs the time is the
/// anchor: the signal is its own coefficients there.
#[inline]
fn signal_at(s: &Signal, tau: f64) -> [f64; 3] {
    if tau == 0.0 {
        let h = s.harmonic.eval(0.0);
        [s.c[0] + h[0], s.c[1] + h[1], s.c[2] + h[2]]
    } else {
        s.eval(tau)
    }
}

#[inline]
fn sign_after(values: &[f64]) -> f64 {
    for &v in values {
        if v > 0.0 {
            return 1.0;
        }
        if v < 0.0 {
            return -1.0;
        }
    }
    0.0
}

/// Safeguarded Newton iteration for the root of f in (lo, hi], with f > 0 just after lo and
/// f(hi) <= 0 (after normalisation); `f` gives (f, f'). The result is the first representable
/// point found where f <= 0, so the event has happened there and the new state is consistent.
fn refine(f: impl Fn(f64) -> (f64, f64), mut lo: f64, mut hi: f64) -> f64 {
    let tol = 4.0 * f64::EPSILON * lo.abs().max(hi.abs()).max(1.0);
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let (fx, dfx) = f(x);
        if fx > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= tol {
            return hi;
        }
        let newton = x - fx / dfx;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= tol {
            x = next;
            break;
        }
        x = next;
    }
    // Newton has converged from one side: step to the side where the event has happened.
    let mut step = tol;
    while x < hi {
        if f(x).0 <= 0.0 {
            return x;
        }
        x = (x + step).min(hi);
        step *= 2.0;
    }
    hi
}

/// What a root search found.
enum Search {
    /// The first root.
    Root(f64),
    /// No root up to `hi`; the values of `g` there, to continue from.
    Clear([f64; 4]),
}

/// The first tau in (lo, hi] where sgn g[idx] reaches <= 0, given it is > 0 just after lo. `g`
/// gives a function and its derivatives: g[idx], g[idx + 1], g[idx + 2] are the function, its
/// slope and its curvature; `at_lo` is g(lo). Cells of length `cell`: a sign change at their ends
/// is a root, and so is a minimum inside a cell (slope from - to +) where the function is <= 0,
/// which catches a pair of close roots between two samples.
fn first_root(
    g: impl Fn(f64) -> [f64; 4],
    idx: usize,
    sgn: f64,
    lo: f64,
    hi: f64,
    cell: f64,
    at_lo: [f64; 4],
) -> Search {
    let n = |r: [f64; 4], i: usize| sgn * r[idx + i];
    let value = |s: f64| {
        let r = g(s);
        (n(r, 0), n(r, 1))
    };
    let slope = |s: f64| {
        let r = g(s);
        (-n(r, 1), -n(r, 2))
    };
    let mut a = lo;
    let mut ga = at_lo;
    loop {
        let b = if hi - a > 1.5 * cell { a + cell } else { hi };
        let gb = g(b);
        if n(gb, 0) <= 0.0 {
            return Search::Root(refine(value, a, b));
        }
        if n(ga, 1) < 0.0 && n(gb, 1) > 0.0 {
            let m = refine(slope, a, b);
            if value(m).0 <= 0.0 {
                return Search::Root(refine(value, a, m));
            }
        }
        if b >= hi {
            return Search::Clear(gb);
        }
        a = b;
        ga = gb;
    }
}

/// An expansion that turns back within this fraction of the segment's deflection scale from
/// dPhi = 0 touches the stop: a grazing return. The fraction is far above the closed form's
/// rounding and above the drift of restarting it every step (1e-17 of the scale per step), and
/// far below any motion of meaning (1e-9 of 0.4 rad is 3e-11 m of axial travel), so the events do
/// not depend on how time is cut.
const GRAZING: f64 = 1e-9;

impl Segment {
    /// How close to dPhi = 0 a turn from expansion counts as touching the stop [rad].
    fn grazing(&self) -> f64 {
        GRAZING * self.scale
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

    /// x, x', x'', x''' of a segment at tau.
    #[inline(always)]
    fn eval_segment(&self, seg: &Segment, tau: f64) -> [f64; 4] {
        let s = tau - seg.tau_s;
        if s < seg.reach {
            // Horner for x and its first three derivatives from the scaled Taylor coefficients.
            let c = seg.taylor.get_or_init(|| self.taylor(seg));
            let mut out = [0.0; 4];
            for (order, o) in out.iter_mut().enumerate() {
                let mut acc = 0.0;
                for n in (order..TAYLOR_TERMS).rev() {
                    let mut coef = c[n];
                    for j in 0..order {
                        coef *= (n - j) as f64;
                    }
                    acc = acc * s + coef;
                }
                *o = acc;
            }
            return out;
        }
        let (ec, es) = self.free.basis_with(s, &self.trig_free);
        let y = seg.y0 * ec + seg.w * es;
        let dy = seg.w * ec - self.free.lambda * seg.y0 * es - self.free.sigma * y;
        let m = self.d.M_eq;
        let ddy = -(self.d.c * dy + self.d.k * y) / m;
        let dddy = -(self.d.c * ddy + self.d.k * dy) / m;
        let p = self.part.eval_with(tau, &self.trig);
        [p[0] + y, p[1] + dy, p[2] + ddy, p[3] + dddy]
    }

    fn segment(&self, tau: f64) -> Segment {
        let p = self.part.eval_with(tau, &self.trig);
        let y0 = self.x - p[0];
        let w0 = self.v - p[1];
        Segment {
            tau_s: tau,
            x0: self.x,
            v0: self.v,
            y0,
            w: w0 + self.free.sigma * y0,
            scale: p[0].abs() + y0.abs() + (w0 + self.free.sigma * y0).abs() / self.d.omega_n,
            taylor: OnceCell::new(),
            reach: TAYLOR_REACH / self.omega_max,
        }
    }

    /// x^(n)(tau_s) / n! for a segment: x^(n+2) = (F^(n) - c x^(n+1) - k x^(n)) / M_eq.
    fn taylor(&self, seg: &Segment) -> [f64; TAYLOR_TERMS] {
        let (m, c, k) = (self.d.M_eq, self.d.c, self.d.k);
        let f = self.forcing.derivatives::<TAYLOR_TERMS>(seg.tau_s);
        let mut d = [0.0; TAYLOR_TERMS];
        d[0] = seg.x0;
        d[1] = seg.v0;
        for n in 0..TAYLOR_TERMS - 2 {
            d[n + 2] = (f[n] - c * d[n + 1] - k * d[n]) / m;
        }
        let mut fact = 1.0;
        for (n, dn) in d.iter_mut().enumerate() {
            if n > 1 {
                fact *= n as f64;
            }
            *dn /= fact;
        }
        d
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
            let (m, c, k) = (self.d.M_eq, self.d.c, self.d.k);
            let acc = (f - c * self.v - k * self.x) / m;
            let jerk = (df - c * acc - k * self.v) / m;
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
        let a = (f[0] - self.d.c * self.v - self.d.k * self.x) / self.d.M_eq;
        self.state_with(a)
    }

    /// The state holding just after the current time, given dPhi'' now.
    fn state_with(&self, a: f64) -> ToolState {
        if !self.active {
            return ToolState::NonActivated;
        }
        match sign_after(&[self.v, a]) {
            s if s > 0.0 => ToolState::Compression,
            s if s < 0.0 => ToolState::Expansion,
            _ => ToolState::TransientEquilibrium,
        }
    }

    /// The lower part's angular and axial velocity at the current time, [omega_b, v_b]: the
    /// values of [`Tool::outputs`], without building the rest.
    pub fn bit_velocity(&self) -> [f64; 2] {
        let tau = self.t - self.t_in;
        let omega_t = signal_at(&self.inputs.Phi_t, tau)[1];
        let v_t = signal_at(&self.inputs.U_t, tau)[1];
        [omega_t - self.v, v_t - self.d.alpha * self.v]
    }

    /// All outputs at the current time.
    #[allow(non_snake_case)]
    pub fn outputs(&self) -> Outputs {
        let tau = self.t - self.t_in;
        let signal = |s: &Signal| signal_at(s, tau);
        let [phi_t, omega_t, alpha_t] = signal(&self.inputs.Phi_t);
        let [u_t, v_t, a_t] = signal(&self.inputs.U_t);
        let [w_b, w_b_rate, _] = signal(&self.inputs.W_b);
        let [t_b, t_b_rate, _] = signal(&self.inputs.T_b);
        let [f, f_rate, _] = self.forcing.eval_with(tau, &self.trig);
        let d = &self.d;
        let p = &self.p;
        let (x, v) = (self.x, self.v);
        let (acc, jerk) = if self.active {
            // Eq (14) and its derivative.
            let acc = (f - d.c * v - d.k * x) / d.M_eq;
            (acc, (f_rate - d.c * acc - d.k * v) / d.M_eq)
        } else {
            (0.0, 0.0)
        };
        let J = interface_inertia(p, d, self.active);
        // The loads passed up without the top's accelerations: Eqs (7) and (6) with Eq (14), the
        // forcing taken without its acceleration terms r_i M_b U_t'' + I_b Phi_t'' (Eq 11).
        let (T_top0, F_top0) = if self.active {
            let rest = (d.r_i * w_b + t_b - d.T_a - d.c * v - d.k * x) / d.M_eq;
            (t_b - p.I_b * rest, w_b - p.M_b * p.g - p.M_b * d.alpha * rest)
        } else {
            (t_b, w_b - p.M_b * p.g)
        };
        Outputs {
            t: self.t,
            Phi_t: phi_t,
            U_t: u_t,
            W_b: w_b,
            T_b: t_b,
            Phi_b: phi_t - x,
            U_b: u_t - d.alpha * x,
            omega_b: omega_t - v,
            v_b: v_t - d.alpha * v,
            dPhi: x,
            dU: d.alpha * x,
            dPhi_dot: v,
            dU_dot: d.alpha * v,
            dPhi_ddot: acc,
            T_e: f + d.T_a,
            T_i: dynamics::T_i(d, x, v),
            T_a: d.T_a,
            T_top: self.p.I_b * (alpha_t - acc) + t_b,
            F_top: self.p.M_b * (a_t - d.alpha * acc) - self.p.M_b * self.p.g + w_b,
            T_top0,
            F_top0,
            J,
            // The inputs are at most quadratic plus harmonic terms; the top's third derivatives
            // enter through the harmonic part only.
            T_top_rate: p.I_b * (self.inputs.Phi_t.harmonic.eval(tau)[3] - jerk) + t_b_rate,
            F_top_rate: p.M_b * (self.inputs.U_t.harmonic.eval(tau)[3] - d.alpha * jerk) + w_b_rate,
            state: self.state_with(acc),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn derived(d_b: f64, k_b: f64) -> Derived {
        let mut p = Params::table2();
        p.D_b = d_b;
        p.K_b = k_b;
        p.validate().unwrap()
    }

    fn forcing(d: &Derived) -> Forcing {
        let mut f = Forcing {
            poly: [120.0, -35.0, 8.0],
            ..Default::default()
        };
        f.harmonics[0] = Harmonic {
            omega: 2.0 * std::f64::consts::PI,
            a: 300.0,
            b: -700.0,
        };
        f.harmonics[1] = Harmonic {
            omega: d.omega_n * 1.7,
            a: -50.0,
            b: 20.0,
        };
        f.n_harmonics = 2;
        f
    }

    /// The residual of Eq (9), M_eq x'' + c x' + k x - F, relative to the size of its terms.
    fn residual(d: &Derived, x: [f64; 4], f: f64) -> f64 {
        let terms = [d.M_eq * x[2], d.c * x[1], d.k * x[0], f];
        let scale = terms.iter().map(|t| t.abs()).fold(1e-300, f64::max);
        (terms[0] + terms[1] + terms[2] - terms[3]).abs() / scale
    }

    #[test]
    fn particular_solution_satisfies_eq_9() {
        // Undamped, lightly damped and over-damped (D_b large) tools.
        for d_b in [0.0, 2e4, 5e6] {
            let d = derived(d_b, 9.5e5);
            let f = forcing(&d);
            let p = Particular::new(&d, &f, &Particular::default());
            for tau in [0.0, 0.013, 0.37, 2.9] {
                let x = p.eval(tau);
                assert!(residual(&d, x, f.eval(tau)[0]) < 1e-12, "D_b {d_b} tau {tau}");
                // The third derivative agrees with the derivative of Eq (9): m x''' + c x'' + k x' = F'.
                let r = d.M_eq * x[3] + d.c * x[2] + d.k * x[1] - f.rate(tau);
                assert!(
                    r.abs() < 1e-9 * (d.k * x[1].abs() + f.rate(tau).abs() + 1.0),
                    "jerk D_b {d_b}"
                );
            }
        }
    }

    #[test]
    fn resonant_forcing_has_a_growing_particular_solution() {
        let d = derived(0.0, 9.5e5);
        let mut f = Forcing {
            poly: [0.0; 3],
            ..Default::default()
        };
        f.harmonics[0] = Harmonic {
            omega: d.omega_n,
            a: 10.0,
            b: 4.0,
        };
        f.n_harmonics = 1;
        let p = Particular::new(&d, &f, &Particular::default());
        assert!(p.terms[0].1, "exact resonance must take the secular form");
        for tau in [0.5, 3.0, 40.0] {
            assert!(residual(&d, p.eval(tau), f.eval(tau)[0]) < 1e-11);
        }
    }

    #[test]
    fn free_response_solves_the_homogeneous_equation_from_its_initial_values() {
        // Under-damped, critically damped (c^2 = 4 k m) and over-damped.
        let d0 = derived(0.0, 9.5e5);
        let critical = 2.0 * (d0.k * d0.M_eq).sqrt() / (d0.alpha * d0.r_i);
        for d_b in [0.0, 3e4, critical, 4.0 * critical] {
            let d = derived(d_b, 9.5e5);
            let free = Free::new(&d);
            let (y0, v0) = (0.3, -1.1);
            let w = v0 + free.sigma * y0;
            let y = |s: f64| {
                let (ec, es) = free.basis(s);
                y0 * ec + w * es
            };
            assert!((y(0.0) - y0).abs() < 1e-15);
            let hstep = 1e-5;
            for s in [0.0, 0.2, 1.3] {
                let (ym, yc, yp) = (y(s - hstep), y(s), y(s + hstep));
                let dy = (yp - ym) / (2.0 * hstep);
                let ddy = (yp - 2.0 * yc + ym) / (hstep * hstep);
                let scale = d.k * yc.abs() + d.M_eq * ddy.abs() + 1e-3;
                assert!(
                    (d.M_eq * ddy + d.c * dy + d.k * yc).abs() < 1e-4 * scale,
                    "D_b {d_b} s {s}"
                );
                if s == 0.0 {
                    // Central difference: truncation error h^2 y''' / 6, below 1e-7 for these rates.
                    assert!((dy - v0).abs() < 1e-6, "initial rate D_b {d_b}: {dy}");
                }
            }
        }
    }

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

    #[test]
    fn a_pair_of_close_roots_inside_one_cell_is_found() {
        // g = (tau - 0.5)^2 - 1e-8 dips below zero on (0.5 - 1e-4, 0.5 + 1e-4), far inside one cell.
        let g = |t: f64| [(t - 0.5) * (t - 0.5) - 1e-8, 2.0 * (t - 0.5), 2.0, 0.0];
        match first_root(g, 0, 1.0, 0.0, 1.0, 1.0, g(0.0)) {
            Search::Root(t) => assert!((t - (0.5 - 1e-4)).abs() < 1e-14, "root {t}"),
            Search::Clear(_) => panic!("the dip below zero was missed"),
        }
        // A tangency that stays positive is not a root.
        let g = |t: f64| [(t - 0.5) * (t - 0.5) + 1e-12, 2.0 * (t - 0.5), 2.0, 0.0];
        assert!(matches!(first_root(g, 0, 1.0, 0.0, 1.0, 1.0, g(0.0)), Search::Clear(_)));
    }

    #[test]
    fn taylor_start_and_closed_form_agree_where_they_meet() {
        let p = Params::table2();
        let loading = crate::HarmonicLoading::paper();
        use crate::Loading;
        let mut tool = Tool::new(p, 0.0, loading.inputs_at(0.0)).unwrap();
        tool.advance_to(0.3).unwrap();
        let tau = tool.t - tool.t_in;
        let seg = tool.segment(tau);
        let s = seg.reach;
        let taylor = tool.eval_segment(&seg, tau + s * (1.0 - 1e-9));
        let closed = tool.eval_segment(&seg, tau + s * (1.0 + 1e-9));
        for i in 0..3 {
            let scale = taylor[i].abs().max(1e-3);
            assert!(
                (taylor[i] - closed[i]).abs() < 1e-8 * scale,
                "derivative {i}: {taylor:?} vs {closed:?}"
            );
        }
    }
}
