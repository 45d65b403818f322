//! The input model over a communication step (DESIGN section 4, docs/fmu.md, docs/coupling.md):
//! what the tool sees of the master's inputs between two communication points.
//!
//! * W_b and T_b are quadratics in the time since the step start, from their values and the input
//!   derivatives of orders 1 and 2 that the master set for this step (held without them);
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

use super::ToolFmu;
use crate::table::{INPUTS, same};
use asst_model::{Inputs, Signal, Tool};
use fmi2::clock::time_tolerance;

/// The positions of the inputs in the table's [`INPUTS`], their indices in the adapter's arrays.
pub(super) const PHI_T: usize = 0;
pub(super) const U_T: usize = 1;
pub(super) const W_B: usize = 2;
pub(super) const T_B: usize = 3;
const _: () = assert!(
    same(INPUTS[PHI_T].name, "Phi_t")
        && same(INPUTS[U_T].name, "U_t")
        && same(INPUTS[W_B].name, "W_b")
        && same(INPUTS[T_B].name, "T_b"),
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
    fn top_signal(&self, i: usize, t: f64, own: Option<f64>, start: f64) -> Signal {
        let j = if i == PHI_T { 0 } else { 1 };
        let p = self.u[i];
        let s1 = self.prev.filter(|s| s.t < t);
        let stated = self.du[i][0];
        // Without a stated velocity: the mean velocity over the last step (first divided
        // difference). Over the first step: the start parameter.
        let w = stated.unwrap_or_else(|| s1.map_or(start, |s1| (p - s1.value[j]) / (t - s1.t)));
        // Without a stated acceleration: none beyond the correction below, which then carries the
        // rate of the velocities, one step late (see the module documentation).
        let a = self.du[i][1].unwrap_or(0.0);
        match (own, s1) {
            // The master's velocity is reached at the end of a step as long as the last one; a
            // mismatch within the rounding of what it was computed from is none.
            (Some(w_own), Some(s1)) => {
                let dt = t - s1.t;
                // A stated velocity rounds as a velocity, an estimated one as its samples over dt.
                let floor = if stated.is_some() {
                    rounding_floor(w.abs())
                } else {
                    rounding_floor(p.abs().max(s1.value[j].abs())) / dt
                };
                let mut mismatch = w - w_own;
                // After the top's speed jumped at a stop (against a top of finite inertia) a
                // master that has not yet taken the stop's momentum states the top as it was
                // before the jump (a Jacobi master, one that corrects its body one step late):
                // the FMU keeps its top's speed for that step rather than pull it back now and
                // push it on at the next one (a pair of spurious loads of I_b jump / h).
                let jump = self.jump[j];
                if jump != 0.0 && (mismatch + jump).abs() <= LAG_TOLERANCE * jump.abs() {
                    mismatch += jump;
                }
                let correction = if mismatch.abs() <= floor { 0.0 } else { mismatch / dt };
                Signal::quadratic(p, w_own, a + correction)
            }
            _ => Signal::quadratic(p, w, a),
        }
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

    /// The inputs over the step starting at t, after a step that left the tool `end` (`None`
    /// before the first step).
    pub(super) fn signals(&self, t: f64, end: Option<&Tool>) -> Inputs {
        let own = end.map(|tool| tool.top_velocity());
        let load = |i: usize| Signal::quadratic(self.u[i], self.du[i][0].unwrap_or(0.0), self.du[i][1].unwrap_or(0.0));
        Inputs {
            Phi_t: self.top_signal(PHI_T, t, own.map(|o| o[0]), self.omega_t_start),
            U_t: self.top_signal(U_T, t, own.map(|o| o[1]), self.v_t_start),
            W_b: load(W_B),
            T_b: load(T_B),
        }
    }
}
