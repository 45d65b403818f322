//! One activated stretch of the motion between two events: the closed form of
//! [`crate::oscillator`] restarted at the stretch's start, and near that start its Taylor series.

use crate::dynamics;
use crate::tool::Tool;
use std::cell::OnceCell;

/// Derivatives of x kept at the start of a segment for its Taylor series.
pub(crate) const TAYLOR_TERMS: usize = 8;
/// The Taylor series serves while (tau - tau_s) * omega_max stays below this; its truncation error
/// there, (1e-2)^8 / 8! = 2.5e-21 of the motion's scale, is far below the closed form's rounding
/// (some 1e-16 of the scale), so the series is the more exact of the two within reach: it places a
/// small motion (short flights between bounces, small swings at a stop) to its own rounding.
const TAYLOR_REACH: f64 = 1e-2;

/// An activated stretch: x(tau) = x_p(tau) + free response started at tau_s.
///
/// Near its start the closed form loses digits to cancellation (x_p and the free response are
/// each much larger than the motion since tau_s), which could fake a sign change of dPhi_dot just
/// after an event. There the segment uses its Taylor series instead, built from the exact
/// derivatives at tau_s by Eq (9) differentiated: x^(n+2) = (F^(n) - c x^(n+1) - k x^(n)) / M_eq.
#[derive(Clone, Debug)]
pub(crate) struct Segment {
    pub(crate) tau_s: f64,
    pub(crate) x0: f64,
    pub(crate) v0: f64,
    /// The constants of the closed form; computed the first time they are needed (a stretch
    /// shorter than the Taylor reach, every quiet step of a short communication step, never needs
    /// them).
    pub(crate) closed: OnceCell<Closed>,
    /// The Taylor coefficients of x, x^(n)(tau_s) / n!; computed the first time an evaluation
    /// falls within reach.
    pub(crate) taylor: OnceCell<[f64; TAYLOR_TERMS]>,
    pub(crate) reach: f64,
}

/// The closed form of a segment: x = x_p + e^{-sigma s} (y0 C(s) + w S(s)).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Closed {
    pub(crate) y0: f64,
    pub(crate) w: f64,
    /// The size of the terms the closed form adds up: the scale of the deflection.
    pub(crate) scale: f64,
}

/// An expansion that turns back within this fraction of the segment's deflection scale from
/// dPhi = 0 touches the stop: a grazing return. The fraction is far above the closed form's
/// rounding and above the drift of restarting it every step (1e-17 of the scale per step), and
/// far below any motion of meaning (1e-9 of 0.4 rad is 3e-11 m of axial travel), so the events do
/// not depend on how time is cut.
const GRAZING: f64 = 1e-9;

impl Tool {
    /// x, x', x'', x''' of a segment at tau.
    #[inline(always)]
    pub(crate) fn eval_segment(&self, seg: &Segment, tau: f64) -> [f64; 4] {
        self.eval_segment_from(seg, tau, 0)
    }

    /// The displacement since the start x - x(tau_s), then x', x'', x''' of a segment at tau,
    /// without the rounding of adding the start: near the end stop, where x is large and the
    /// bounces small, ulp(x) would otherwise limit the location of the impacts.
    pub(crate) fn eval_displacement(&self, seg: &Segment, tau: f64) -> [f64; 4] {
        if tau - seg.tau_s < seg.reach {
            return self.eval_segment_from(seg, tau, 1);
        }
        let mut r = self.eval_segment_from(seg, tau, 0);
        r[0] -= seg.x0;
        r
    }

    /// As [`Tool::eval_segment`]; the Taylor branch leaves out the first `skip` terms of x.
    #[inline(always)]
    fn eval_segment_from(&self, seg: &Segment, tau: f64, skip: usize) -> [f64; 4] {
        let s = tau - seg.tau_s;
        if s < seg.reach {
            // Horner's scheme for the polynomial and its first three derivatives at once: p_k
            // accumulates x^(k) / k!. The first `skip` coefficients count as zero.
            let a = seg.taylor.get_or_init(|| self.taylor(seg));
            let (mut p0, mut p1, mut p2, mut p3) = (a[TAYLOR_TERMS - 1], 0.0, 0.0, 0.0);
            for (n, &coef) in a.iter().enumerate().take(TAYLOR_TERMS - 1).rev() {
                p3 = p3 * s + p2;
                p2 = p2 * s + p1;
                p1 = p1 * s + p0;
                p0 = p0 * s + if n < skip { 0.0 } else { coef };
            }
            return [p0, p1, 2.0 * p2, 6.0 * p3];
        }
        let c = self.closed(seg);
        let (ec, es) = self.free.basis_with(s, &self.trig_free);
        let y = c.y0 * ec + c.w * es;
        let dy = c.w * ec - self.free.lambda * c.y0 * es - self.free.sigma * y;
        let m = self.d.M_eq;
        let ddy = -(self.d.c_eq * dy + self.d.k_eq * y) / m;
        let dddy = -(self.d.c_eq * ddy + self.d.k_eq * dy) / m;
        let p = self.part.eval_with(tau, &self.trig);
        [p[0] + y, p[1] + dy, p[2] + ddy, p[3] + dddy]
    }

    pub(crate) fn segment(&self, tau: f64) -> Segment {
        Segment {
            tau_s: tau,
            x0: self.x,
            v0: self.v,
            closed: OnceCell::new(),
            taylor: OnceCell::new(),
            reach: self.taylor_reach(),
        }
    }

    /// The closed form's constants of a segment, from the particular solution at its start.
    fn closed<'a>(&self, seg: &'a Segment) -> &'a Closed {
        seg.closed.get_or_init(|| {
            let p = self.part.eval_with(seg.tau_s, &self.trig);
            let y0 = seg.x0 - p[0];
            let w0 = seg.v0 - p[1];
            let w = w0 + self.free.sigma * y0;
            Closed {
                y0,
                w,
                scale: p[0].abs() + y0.abs() + w.abs() / self.free.omega_0,
            }
        })
    }

    /// How close to dPhi = 0 a turn from expansion counts as touching the stop \[rad\].
    pub(crate) fn grazing(&self, seg: &Segment) -> f64 {
        GRAZING * self.closed(seg).scale
    }

    /// The coefficients of [`Segment::taylor`], x^(n)(tau_s) / n!.
    fn taylor(&self, seg: &Segment) -> [f64; TAYLOR_TERMS] {
        taylor_coefficients(self.derivatives_at(seg.tau_s, seg.x0, seg.v0))
    }

    /// x and its derivatives x^(n) at tau from x = x0 and x' = v0 there, by
    /// x^(n+2) = (F^(n) - c x^(n+1) - k x^(n)) / M_eq (Eq 9 differentiated): the second is the
    /// relative acceleration of Eq (14) and the third its rate, as `slide_start` has them.
    pub(crate) fn derivatives_at(&self, tau: f64, x0: f64, v0: f64) -> [f64; TAYLOR_TERMS] {
        let f = self.forcing.derivatives_with::<TAYLOR_TERMS>(tau, &self.trig);
        let mut d = [0.0; TAYLOR_TERMS];
        d[0] = x0;
        d[1] = v0;
        for n in 0..TAYLOR_TERMS - 2 {
            d[n + 2] = dynamics::dPhi_ddot(&self.d, f[n], d[n], d[n + 1]);
        }
        d
    }

    /// A segment from tau whose Taylor coefficients come from the derivatives `d` of the current
    /// motion there ([`Tool::derivatives_at`]).
    pub(crate) fn segment_from(&self, tau: f64, d: [f64; TAYLOR_TERMS]) -> Segment {
        let seg = self.segment(tau);
        let _ = seg.taylor.set(taylor_coefficients(d));
        seg
    }

    /// The reach of a segment's Taylor series from its start \[s\].
    pub(crate) fn taylor_reach(&self) -> f64 {
        TAYLOR_REACH / self.omega_max
    }
}

/// x^(n) / n! from the derivatives x^(n).
fn taylor_coefficients(mut d: [f64; TAYLOR_TERMS]) -> [f64; TAYLOR_TERMS] {
    let mut fact = 1.0;
    for (n, dn) in d.iter_mut().enumerate() {
        if n > 1 {
            fact *= n as f64;
        }
        *dn /= fact;
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inputs::{HarmonicLoading, Loading};
    use crate::params::Params;

    #[test]
    fn taylor_start_and_closed_form_agree_where_they_meet() {
        let p = Params::table2();
        let loading = HarmonicLoading::paper();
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
