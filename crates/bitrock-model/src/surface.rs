//! The rock surface of law 1, indexed by the bit's cumulative angle: the history that replaces
//! the state-dependent delay of Richard, Germay & Detournay (J. Sound Vib. 305, 2007).
//!
//! RGD write the depth of cut per revolution as d(t) = n [U(t) - U(t - t_n)] with the delay t_n
//! defined by Phi(t) - Phi(t - t_n) = 2 pi / n: the blade now at angle Phi cuts the rock left by
//! the previous blade when it was at Phi - 2 pi / n. Indexed by angle instead of time (as the
//! depth-of-cut transport of Aarsnes' `waveStep_transportBRI.m` and NORCE's `DepthOfCut`), no
//! delay equation is solved: d = n [U - S(Phi - 2 pi / n)], S the surface at the angle.
//!
//! * S is piecewise linear between the points (Phi_k, S_k) stored at the accepted communication
//!   points, strictly increasing in Phi, the last one at the largest angle reached, Phi_max.
//! * Below the first point, S is the helix of depth of cut d0 per revolution through it: at the
//!   start (the first point is the bit's start position) the initial rock surface.
//! * Beyond Phi_max (the step being taken), the surface is the chord from the last point to the
//!   bit: if the bit has turned more than a blade pitch since the last point, the rock its
//!   previous blade left was cut in this very step (exact for linear motion).
//! * The recorded surface at a new angle is the deeper of the bit and the rock it passed over,
//!   max(U, S(Phi - 2 pi / n)): off bottom the bit cuts nothing and the rock keeps its profile.
//! * Backward rotation and standstill (Phi <= Phi_max) cut no rock: the surface is the profile at
//!   the maximum angle reached, and d is measured against the rock ahead of the cutters at
//!   Phi_max, d = n [U - S(max(Phi, Phi_max) - 2 pi / n)]: continuous in Phi and unchanged by
//!   the backward angle (the bit behaves axially as when it stopped at Phi_max).
//! * Bounded: only the points after Phi_max - 2 pi / n and one at or before it are kept (no query
//!   reaches further back), and a point closer than 2 pi / n / [`RESOLUTION`] in angle to its
//!   predecessor is moved forward instead of a new one added: at most [`MAX_POINTS`] points.

use std::collections::VecDeque;
use std::f64::consts::PI;

/// Segments per blade pitch 2 pi / n below which new points are merged.
pub const RESOLUTION: usize = 1024;
/// The largest number of stored points.
pub const MAX_POINTS: usize = RESOLUTION + 2;

/// The rock surface S(Phi) [m, positive down] against the bit's cumulative angle \[rad\].
#[derive(Clone, Debug, PartialEq)]
pub struct Surface {
    points: VecDeque<(f64, f64)>,
    /// Blade pitch 2 pi / n \[rad\].
    pitch: f64,
    /// Number of blades n.
    n: f64,
    /// Depth of cut per revolution of the helix below the first point \[m\].
    d0: f64,
}

impl Surface {
    /// The initial surface: the helix of depth of cut d0 per revolution ending at (Phi_0, U_0).
    pub fn new(n_blades: f64, d0: f64, Phi_0: f64, U_0: f64) -> Self {
        Self {
            points: VecDeque::from([(Phi_0, U_0)]),
            pitch: 2.0 * PI / n_blades,
            n: n_blades,
            d0,
        }
    }

    /// The surface from stored points; refuses non-finite, unsorted, unpruned or too many points.
    pub fn from_points(n_blades: f64, d0: f64, points: &[(f64, f64)]) -> Result<Self, String> {
        if points.is_empty() {
            return Err("the rock surface history is empty (law 1 needs at least the start point)".into());
        }
        if points.len() > MAX_POINTS {
            return Err(format!(
                "the rock surface history has {} points, more than {MAX_POINTS}",
                points.len()
            ));
        }
        for (k, &(phi, u)) in points.iter().enumerate() {
            if !(phi.is_finite() && u.is_finite()) {
                return Err(format!("rock surface point {k} = ({phi}, {u}) is not finite"));
            }
            if k > 0 && phi <= points[k - 1].0 {
                return Err(format!(
                    "rock surface point {k} has angle {phi} rad, not above the previous {} rad (unsorted)",
                    points[k - 1].0
                ));
            }
        }
        let min_width = 2.0 * PI / n_blades / RESOLUTION as f64;
        for k in 1..points.len().saturating_sub(1) {
            if points[k].0 - points[k - 1].0 < min_width {
                return Err(format!(
                    "rock surface points {} and {k} are closer than 2 pi / n / {RESOLUTION} = {min_width} rad in angle \
                     (only the last segment may be)",
                    k - 1
                ));
            }
        }
        let s = Self {
            points: points.iter().copied().collect(),
            pitch: 2.0 * PI / n_blades,
            n: n_blades,
            d0,
        };
        if points.len() >= 2 && points[1].0 <= s.phi_max() - s.pitch {
            return Err(format!(
                "the rock surface history spans more than one blade pitch 2 pi / n = {} rad before its last angle \
                 {} rad (not pruned)",
                s.pitch,
                s.phi_max()
            ));
        }
        Ok(s)
    }

    /// The stored points (Phi_k, S_k).
    pub fn points(&self) -> impl ExactSizeIterator<Item = (f64, f64)> + '_ {
        self.points.iter().copied()
    }

    /// The number of stored points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always false: the surface holds at least one point.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The largest angle reached, Phi_max \[rad\].
    pub fn phi_max(&self) -> f64 {
        self.last().0
    }

    fn last(&self) -> (f64, f64) {
        *self.points.back().expect("the surface holds at least one point")
    }

    /// S(phi) for phi <= Phi_max: the helix of pitch d0 below the first point, linear between
    /// points.
    pub fn at(&self, phi: f64) -> f64 {
        let (phi_1, s_1) = self.points[0];
        if phi <= phi_1 {
            return s_1 - self.d0 * (phi_1 - phi) / (2.0 * PI);
        }
        if phi >= self.phi_max() {
            return self.last().1;
        }
        let k = self
            .points
            .partition_point(|&(p, _)| p < phi)
            .min(self.points.len() - 1);
        let (p1, s1) = self.points[k];
        let (p0, s0) = self.points[k - 1];
        s0 + (s1 - s0) * (phi - p0) / (p1 - p0)
    }

    /// The depth of cut per revolution d = n [U - S(max(Phi, Phi_max) - 2 pi / n)] \[m\] and its
    /// derivative dd/dU, for the bit at angle Phi and position U (the chord to the bit beyond
    /// Phi_max).
    pub fn depth(&self, Phi: f64, U: f64) -> (f64, f64) {
        let (phi_max, s_last) = self.last();
        let q = Phi.max(phi_max) - self.pitch;
        if q <= phi_max {
            (self.n * (U - self.at(q)), self.n)
        } else {
            // Turned more than a blade pitch since the last point: the previous blade passed q
            // during this step, on the chord from the last point to the bit.
            let dd_dU = 2.0 * PI / (Phi - phi_max);
            ((U - s_last) * dd_dU, dd_dU)
        }
    }

    /// The slope dS/dphi of the surface at phi <= Phi_max, on the side of increasing phi (the
    /// segment that starts at a point): d0 / (2 pi) on the helix below the first point, 0 at and
    /// beyond Phi_max (the surface is flat there, [`Surface::at`]).
    pub fn slope(&self, phi: f64) -> f64 {
        let (phi_1, _) = self.points[0];
        if phi < phi_1 {
            return self.d0 / (2.0 * PI);
        }
        if phi >= self.phi_max() {
            return 0.0;
        }
        let k = self.points.partition_point(|&(p, _)| p <= phi);
        let (p1, s1) = self.points[k];
        let (p0, s0) = self.points[k - 1];
        (s1 - s0) / (p1 - p0)
    }

    /// The rate of the depth of cut [`Surface::depth`] of a bit at (Phi, U) moving at (Phi',
    /// U'), just after now: dd/dt = dd/dU U' + dd/dPhi Phi'. Turning ahead of Phi_max (or from
    /// it, Phi' > 0) the blade meets the rock at q = Phi - 2 pi / n, dd/dPhi = -n S'(q); on the
    /// chord (q beyond Phi_max), d = 2 pi (U - S_last) / (Phi - Phi_max) and dd/dPhi = -d /
    /// (Phi - Phi_max); behind Phi_max (backward or standing) the depth is measured at Phi_max
    /// and does not change with Phi.
    pub fn depth_rate(&self, Phi: f64, U: f64, Phi_dot: f64, U_dot: f64) -> f64 {
        let ahead = Phi > self.phi_max() || (Phi == self.phi_max() && Phi_dot > 0.0);
        let (dd_dPhi, dd_dU) = self.slopes_on(Phi, U, ahead);
        dd_dU * U_dot + dd_dPhi * Phi_dot
    }

    /// The partial derivatives (dd/dPhi, dd/dU) of the depth of cut at the bit's position, for a
    /// bit turning ahead (at Phi = Phi_max the forward side, where the rate of [`Surface::depth_rate`]
    /// would take it): behind the largest angle reached the depth does not change with Phi.
    pub fn depth_slopes(&self, Phi: f64, U: f64) -> (f64, f64) {
        self.slopes_on(Phi, U, Phi >= self.phi_max())
    }

    /// (dd/dPhi, dd/dU) on the side `ahead` (the bit at or beyond Phi_max, moving forward) or
    /// behind it.
    fn slopes_on(&self, Phi: f64, U: f64, ahead: bool) -> (f64, f64) {
        let phi_max = self.phi_max();
        let (d, dd_dU) = self.depth(Phi, U);
        let dd_dPhi = if !ahead {
            0.0
        } else if Phi.max(phi_max) - self.pitch <= phi_max {
            -self.n * self.slope(Phi - self.pitch)
        } else {
            -d / (Phi - phi_max)
        };
        (dd_dPhi, dd_dU)
    }

    /// Records the bit at an accepted communication point: beyond Phi_max the surface grows by the
    /// rock the bit left (the deeper of the bit and the rock it passed over); otherwise nothing
    /// changes. Then prunes.
    pub fn accept(&mut self, Phi: f64, U: f64) {
        let phi_max = self.phi_max();
        if !(Phi.is_finite() && U.is_finite()) || Phi <= phi_max {
            return;
        }
        let q = Phi - self.pitch;
        let S = if q <= phi_max { U.max(self.at(q)) } else { U };
        let n = self.points.len();
        if n >= 2 && self.points[n - 1].0 - self.points[n - 2].0 < 2.0 * PI / self.n / RESOLUTION as f64 {
            self.points[n - 1] = (Phi, S);
        } else {
            self.points.push_back((Phi, S));
        }
        let keep_from = Phi - self.pitch;
        while self.points.len() >= 2 && self.points[1].0 <= keep_from {
            self.points.pop_front();
        }
    }
}
