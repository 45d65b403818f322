//! The input model over a communication step (DESIGN section 4, docs/fmu.md, docs/coupling.md):
//! what the tool sees of the master's inputs between two communication points.
//!
//! * W_b and T_b are quadratics in the time since the step start, from their values and the input
//!   derivatives of orders 1 and 2 that the master set for this step (held without them); with
//!   the rock's slopes (inputs dW_b_dPhi ... dT_b_dv, held over the step) a load is its value
//!   plus its slopes times the change of the lower part's motion, which the model integrates with
//!   the relative motion (`asst_model::rock`). A stated derivative of a load with a slope that is
//!   not 0 is then ignored: a master states it along the bit's motion (BitRock's output
//!   derivative is the chain rule through the same slopes), which the slopes carry already;
//! * the top (Phi_t, U_t) starts the step at the value the master set, with the velocity the
//!   FMU's own top had at the end of the previous step (the top of a drill string has inertia: its
//!   velocity is continuous), and with a constant acceleration a' = a + (w - w_own) / h_prev that
//!   makes it reach, at the end of a step as long as the last, the velocity w + a h of the
//!   master's model. w and a are the velocity and acceleration the master stated (order-1 and
//!   order-2 input derivatives). Without a stated velocity, w is the mean velocity over the last
//!   step (first divided difference of the samples); without a stated acceleration, a = 0, and
//!   a' = (w_k - w_(k-1)) / h is the rate of the velocities over the last step (for values only,
//!   the second divided difference of the samples). A mismatch between the master's velocity and
//!   the FMU's is thus a correction spread over the step (a C1 top motion), never an event or an
//!   impulse. Over the first step (no own velocity yet) the top starts with w: the stated
//!   velocity, or omega_t_start and v_t_start.
//!
//! Why not the slope and curvature of the quadratic through three samples for values only, or the
//! rate of the stated velocities when only those are stated: second order for a smooth top, but
//! they extrapolate. In closed loop the momentum a stop passes up makes the element above jump in
//! velocity, the extrapolation counts the jump twice, and the tool re-activates at once: 117
//! activations in 5 s at 1 ms instead of 11 for values only, growing as 1/h, and 16 instead of 11
//! with velocities only (docs/coupling.md). The rate over the last step does not extrapolate.

use super::{Split, ToolFmu};
use crate::table::{INPUTS, same};
use asst_model::{Inputs, Signal, Slopes, Tool};
use fmi2::clock::time_tolerance;

/// The positions of the inputs in the table's [`INPUTS`], their indices in the adapter's arrays.
pub(super) const PHI_T: usize = 0;
pub(super) const U_T: usize = 1;
pub(super) const W_B: usize = 2;
pub(super) const T_B: usize = 3;
/// The first of the rock's slopes: dW_b/d(Phi_b, omega_b, U_b, v_b), then dT_b/d(...).
pub(super) const SLOPES: usize = 4;
/// The first of the rock's point: the lower part's (Phi_b, omega_b, U_b, v_b) the slopes are of.
pub(super) const POINT: usize = 12;
const _: () = assert!(
    same(INPUTS[PHI_T].name, "Phi_t")
        && same(INPUTS[U_T].name, "U_t")
        && same(INPUTS[W_B].name, "W_b")
        && same(INPUTS[T_B].name, "T_b")
        && same(INPUTS[SLOPES].name, "dW_b_dPhi")
        && same(INPUTS[SLOPES + 3].name, "dW_b_dv")
        && same(INPUTS[SLOPES + 4].name, "dT_b_dPhi")
        && same(INPUTS[SLOPES + 7].name, "dT_b_dv")
        && same(INPUTS[POINT].name, "Phi_b_rock")
        && same(INPUTS[POINT + 3].name, "v_b_rock")
        && INPUTS.len() == POINT + 4,
    "the input indices follow the table"
);

/// The top at the start of a step: the time and the values of Phi_t and U_t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Sample {
    pub t: f64,
    pub value: [f64; 2],
}

/// A master's velocity within this fraction of the top's last jump of the velocity before it
/// is one that has not taken the jump yet (its other differences from the FMU's are extrapolation
/// errors of order h^2 times the jerk, far smaller than a stop's jump at any usable step).
const LAG_TOLERANCE: f64 = 0.1;

/// The rounding floor of a difference of values of size `scale`: a smaller difference is rounding
/// in them, not motion (4 ulps).
fn rounding_floor(scale: f64) -> f64 {
    4.0 * f64::EPSILON * scale
}

impl ToolFmu {
    /// The top's motion over the step starting at t for input `i` (Phi_t or U_t); `own` is the
    /// velocity of the FMU's top at t (the end of the previous step), `None` before the first step.
    fn top_signal(&self, i: usize, t: f64, own: Option<f64>, start: f64, a: f64) -> Signal {
        let p = self.u[i];
        match (own, self.prev.filter(|s| s.t < t)) {
            // The master's velocity is reached at the end of a step as long as the last one.
            (Some(w_own), Some(s1)) => {
                let correction = self.top_mismatch(i, t, w_own) / (t - s1.t);
                Signal::quadratic(p, w_own, a + correction)
            }
            _ => Signal::quadratic(p, self.top_velocity(i, t, start), a),
        }
    }

    /// The velocity of the top the master states for the step from t for input `i` (Phi_t or
    /// U_t), or without a stated one the mean velocity over the last step (first divided
    /// difference); over the first step the start parameter.
    fn top_velocity(&self, i: usize, t: f64, start: f64) -> f64 {
        let j = if i == PHI_T { 0 } else { 1 };
        let s1 = self.prev.filter(|s| s.t < t);
        self.du[i][0].unwrap_or_else(|| s1.map_or(start, |s1| (self.u[i] - s1.value[j]) / (t - s1.t)))
    }

    /// How far the master's top velocity for the step from t is from the FMU's own, `own`, for
    /// input `i`: what the step corrects over its length (0 before the first step, and for a
    /// mismatch within the rounding of what it was computed from).
    pub(super) fn top_mismatch(&self, i: usize, t: f64, own: f64) -> f64 {
        let j = if i == PHI_T { 0 } else { 1 };
        let Some(s1) = self.prev.filter(|s| s.t < t) else {
            return 0.0;
        };
        let p = self.u[i];
        let stated = self.du[i][0];
        let w = self.top_velocity(i, t, 0.0);
        let dt = t - s1.t;
        // A stated velocity rounds as a velocity, an estimated one as its samples over dt.
        let floor = if stated.is_some() {
            rounding_floor(w.abs())
        } else {
            rounding_floor(p.abs().max(s1.value[j].abs())) / dt
        };
        let mut mismatch = w - own;
        // After the top's speed jumped at a stop (against a top of finite inertia) a master that
        // has not yet taken the stop's momentum states the top as it was before the jump (a
        // Jacobi master, one that corrects its body one step late): the FMU keeps its top's speed
        // for that step rather than pull it back now and push it on at the next one (a pair of
        // spurious loads of I_b jump / h).
        let jump = self.jump[j];
        if jump != 0.0 && (mismatch + jump).abs() <= LAG_TOLERANCE * jump.abs() {
            mismatch += jump;
        }
        if mismatch.abs() <= floor { 0.0 } else { mismatch }
    }

    /// The sample of the top that the estimates of the step from t_end start from, after a step
    /// from t: the top at t, unless the step was shorter than the rounding a master's time
    /// carries ([`time_tolerance`]: OMSimulator sums 10 000 steps of 1 ms to 10 - 1.03e-13 s and
    /// takes the rest as a last step). A divided difference over such a step is rounding, and a
    /// mismatch divided by it no acceleration (docs/coupling.md, "Steps shorter than the rounding
    /// of the time"): the sample before it stays, and the next estimates span both steps.
    pub(super) fn next_sample(&self, t: f64, t_end: f64) -> Option<Sample> {
        if t_end - t < time_tolerance(t_end) {
            return self.prev;
        }
        Some(Sample {
            t,
            value: [self.u[PHI_T], self.u[U_T]],
        })
    }

    /// The top's accelerations [Phi_t'', U_t''] for the step from t after a step that left the
    /// tool `end`: the master's, or without them none beyond the velocity correction, which then
    /// carries the rate of the velocities, one step late (see the module documentation).
    ///
    /// A master that advances a body of inertia I_t and mass M_t (the tool's parameters, the
    /// string's lowest element) with the tool's split loads, taken about the tool's top motion
    /// with the interface damping (DrillString's inputs T_top0 ... C_uu, omega_tool, v_tool),
    /// computed the accelerations it states with the loads it read at the last step's start;
    /// against that body the tool puts its own loads now in their place, and the rock's damping
    /// over the step, as the body takes it implicitly (docs/coupling.md, "The rock's slopes"):
    ///
    /// ```text
    /// (M + J + h C / 2) a = (M + J_read) a_stated + F_read - F_now,
    /// F = [T_top0, F_top0] + C (w - top)
    /// ```
    ///
    /// M = diag(I_t, M_t), J the interface inertia, C the interface damping and `top` the tool's
    /// top velocities, read at the last step's start and now, w the velocities the master states
    /// now, h the last step's length. Without stated velocities and accelerations, without I_t
    /// and M_t, before a second step, or with the loads, J and C as read, the master's
    /// accelerations are taken as stated.
    pub(super) fn top_accelerations(&self, t: f64, end: Option<&Tool>) -> [f64; 2] {
        let stated = [self.du[PHI_T][1], self.du[U_T][1]];
        let plain = stated.map(|a| a.unwrap_or(0.0));
        let w = [self.du[PHI_T][0], self.du[U_T][0]];
        let (Some(tool), Some(read), Some(s1), [Some(a_t), Some(a_u)], [Some(w_t), Some(w_u)]) =
            (end, self.split_read, self.prev.filter(|s| s.t < t), stated, w)
        else {
            return plain;
        };
        let p = tool.params();
        if p.I_t == 0.0 || p.M_t == 0.0 {
            return plain;
        }
        let now = self.split_now(tool);
        if now == read {
            return plain;
        }
        let at = |s: &Split| {
            let row = |r: usize| s.C[2 * r] * (w_t - s.top[0]) + s.C[2 * r + 1] * (w_u - s.top[1]);
            [s.loads[0] + row(0), s.loads[1] + row(1)]
        };
        let (f_read, f_now) = (at(&read), at(&now));
        let h = t - s1.t;
        let mass = |j: &[f64; 4]| [p.I_t + j[0], j[1], j[2], p.M_t + j[3]];
        let old = mass(&read.J);
        let rhs = [
            old[0] * a_t + old[1] * a_u + f_read[0] - f_now[0],
            old[2] * a_t + old[3] * a_u + f_read[1] - f_now[1],
        ];
        let new = mass(&now.J);
        let m: [f64; 4] = std::array::from_fn(|k| new[k] + 0.5 * h * now.C[k]);
        let det = m[0] * m[3] - m[1] * m[2];
        let a = [
            (rhs[0] * m[3] - m[1] * rhs[1]) / det,
            (m[0] * rhs[1] - m[2] * rhs[0]) / det,
        ];
        if a.iter().all(|v| v.is_finite()) { a } else { plain }
    }

    /// What a master reads now of the split loads, the interface inertia and damping and the
    /// tool's top velocities, with the inputs as set, for the tool in the state `end` left it
    /// (the loads as the rock gives them now, the top's velocity continuous).
    fn split_now(&self, end: &Tool) -> Split {
        let (p, d) = (end.params(), end.derived());
        let slopes = self.slopes();
        let (w_b, t_b) = (self.u[W_B], self.u[T_B]);
        let sliding = end.slides();
        let loads = if sliding {
            let o = end.outputs();
            let rest = asst_model::dynamics::dPhi_ddot_own(d, d.r_i * w_b + t_b - d.T_a, o.dPhi, o.dPhi_dot);
            [t_b - p.I_b * rest, w_b - p.M_b * p.g - p.M_b * d.alpha * rest]
        } else {
            [t_b, w_b - p.M_b * p.g]
        };
        let c = if sliding {
            [0.0; 4]
        } else {
            [slopes.T_b[1], slopes.T_b[3], slopes.W_b[1], slopes.W_b[3]]
        };
        Split {
            loads,
            J: asst_model::interface_inertia(p, d, sliding),
            C: c,
            top: end.top_velocity(),
        }
    }

    /// The rock's loads W_b and T_b as set, moved, with the slopes, from the lower part's motion
    /// the rock evaluated them at (the point, once the master sets it) to the lower part's
    /// at the step's start from t (after the step that left `end`): W_b + S_W . (q_b - q_point).
    /// Without a point, or before a step, the loads as set (the rock saw the tool's motion now).
    fn loads_at_tool(&self, end: Option<&Tool>, slopes: &Slopes) -> [f64; 2] {
        let given = [self.u[W_B], self.u[T_B]];
        let Some(tool) = end.filter(|_| self.rock_point_set && !slopes.is_zero()) else {
            return given;
        };
        let o = tool.outputs();
        let (x, v) = (o.dPhi, o.dPhi_dot);
        let a = tool.derived().alpha;
        let top = tool.top_velocity();
        // The lower part's motion as its outputs show it once the inputs are applied (Eq 1).
        let q = [self.u[PHI_T] - x, top[0] - v, self.u[U_T] - a * x, top[1] - a * v];
        let point = &self.u[POINT..POINT + 4];
        let moved = |s: &[f64; 4]| (0..4).map(|j| s[j] * (q[j] - point[j])).sum::<f64>();
        [given[0] + moved(&slopes.W_b), given[1] + moved(&slopes.T_b)]
    }

    /// The rock's slopes as set.
    pub(super) fn slopes(&self) -> Slopes {
        let s = &self.u[SLOPES..];
        Slopes {
            W_b: [s[0], s[1], s[2], s[3]],
            T_b: [s[4], s[5], s[6], s[7]],
        }
    }

    /// The inputs over the step starting at t, after a step that left the tool `end` (`None`
    /// before the first step).
    pub(super) fn signals(&self, t: f64, end: Option<&Tool>) -> Inputs {
        let own = end.map(|tool| tool.top_velocity());
        let slopes = self.slopes();
        let a = self.top_accelerations(t, end);
        let at_tool = self.loads_at_tool(end, &slopes);
        let load = |i: usize| {
            // With a slope the load's rates along the bit's motion are the slopes' (above).
            let row = if i == W_B { &slopes.W_b } else { &slopes.T_b };
            if row.iter().any(|&s| s != 0.0) {
                return Signal::constant(at_tool[i - W_B]);
            }
            Signal::quadratic(self.u[i], self.du[i][0].unwrap_or(0.0), self.du[i][1].unwrap_or(0.0))
        };
        Inputs {
            Phi_t: self.top_signal(PHI_T, t, own.map(|o| o[0]), self.omega_t_start, a[0]),
            U_t: self.top_signal(U_T, t, own.map(|o| o[1]), self.v_t_start, a[1]),
            W_b: load(W_B),
            T_b: load(T_B),
        }
    }
}
