//! [`Tool::advance_to`]: the motion over an interval, event by event. Each pass takes one stretch
//! in one mode: at rest or held (a stick, or riding the end stop), waiting for the torque to leave
//! the band that holds the tool; or sliding under one law, waiting for a turn, a stop or a change
//! of flank. Every event is located inside the interval and the motion restarts from it.

use crate::dynamics;
use crate::energy::Piece;
use crate::law::own_is_lower;
use crate::roots::{Search, first_root, refine, sign_after};
use crate::state::{EventKind, ToolState};
use crate::tool::{MAX_CELLS_PER_ADVANCE, MAX_EVALUATIONS_PER_ADVANCE, MAX_EVENTS_PER_ADVANCE, SolveError, Tool};
use std::cell::Cell;

/// What ends a slide.
enum SlideEnd {
    /// dPhi_dot reaches 0 at tau with the motion `at` there.
    Turn(f64, [f64; 4]),
    /// dPhi reaches 0 (expanding) or the end stop (compressing) at tau, at speed v.
    Stop(f64, f64),
    /// The end of the interval, with the motion there.
    Clear([f64; 4]),
}

impl Tool {
    /// Advances the tool by h: [`Tool::advance_to`] `(t + h)`.
    pub fn advance(&mut self, h: f64) -> Result<(), SolveError> {
        self.advance_to(self.t + h)
    }

    /// Advances the tool to `t_end` under the inputs in force (extrapolated from their anchor),
    /// locating and carrying out every event inside the interval. The time afterwards is exactly
    /// `t_end`: a caller that keeps time as t0 + n h accumulates no rounding here.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), SolveError> {
        self.advance_until(t_end, false).map(|_| ())
    }

    /// As [`Tool::advance_to`], but stops at the first event after the current time if one comes
    /// before `t_end`, and returns its time: the tool is there, with the event (and any other at
    /// the same instant) carried out. `None`: no event came, the tool is at `t_end`. An event at
    /// the current time itself (an activation the inputs just set cause at once) does not stop it.
    pub fn advance_to_event(&mut self, t_end: f64) -> Result<Option<f64>, SolveError> {
        self.advance_until(t_end, true)
    }

    /// The driver of both: with `stop`, the first pass that carries out an event after the start
    /// ends the advance there.
    fn advance_until(&mut self, t_end: f64, stop: bool) -> Result<Option<f64>, SolveError> {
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
        let start = self.t;
        let mut n_events = 0usize;
        // Evaluations so far (the bound on the work of this call).
        let work = Cell::new(0u64);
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
            let seen = self.events.len();
            let next = if !self.active || self.held {
                if self.quiet(|tool| tool.quiet_rest(tau, tau_end)) {
                    Some(tau_end)
                } else {
                    self.hold(tau, tau_end, &work)
                }
            } else if self.quiet(|tool| tool.quiet_slide(tau, tau_end)) {
                Some(tau_end)
            } else {
                self.slide(tau, tau_end, &work)?
            };
            match next {
                Some(t) => tau = t,
                None => break,
            }
            if stop && start < self.t && self.t < t_end && self.events[seen..].iter().any(|e| e.t > start) {
                if self.active && !(self.x.is_finite() && self.v.is_finite()) {
                    return Err(SolveError::NonFiniteState { t: self.t });
                }
                return Ok(Some(self.t));
            }
        }
        self.t = t_end;
        if self.active && !(self.x.is_finite() && self.v.is_finite()) {
            return Err(SolveError::NonFiniteState { t: t_end });
        }
        Ok(None)
    }

    /// At rest (Eq 15) or held at dPhi = x with dPhi' = 0: waits for the drives of the two laws
    /// (G_r = T0 - r L0, [`Tool::drives_held`]) to leave the band min G <= 0 <= max G. The tool
    /// compresses when min G > 0 (not at the end stop) and expands when max G < 0 (not at rest).
    /// With the paper's model the two drives are one, F = T_e - T_a at rest. Returns the time of the
    /// exit, or `None` when the tool stays held to the end of the interval.
    fn hold(&mut self, tau: f64, tau_end: f64, work: &Cell<u64>) -> Option<f64> {
        let x = if self.active { self.x } else { 0.0 };
        let can_compress = !self.active || self.gap > 0.0;
        let can_expand = self.active;
        // (min G, max G) at s, each as [G, G', G'', 0], and whether the minimum is the law in force.
        let band = |s: f64| {
            work.set(work.get() + 1);
            let (own, alt) = self.drives_held(s, x);
            let own_lower = own_is_lower(&own, &alt);
            let q = |g: [f64; 3]| [g[0], g[1], g[2], 0.0];
            if own_lower {
                (q(own), q(alt), true)
            } else {
                (q(alt), q(own), false)
            }
        };
        let (lo, hi, _) = band(tau);
        let mut exit: Option<(f64, bool)> = None;
        if can_compress {
            let found = if sign_after(&lo[..3]) > 0.0 {
                Search::Root(tau)
            } else {
                first_root(|s| band(s).0, 0, -1.0, tau, tau_end, self.cell, lo)
            };
            if let Search::Root(tc) = found {
                exit = Some((tc, true));
            }
        }
        if can_expand {
            let until = exit.map_or(tau_end, |(tc, _)| tc);
            let found = if sign_after(&hi[..3]) < 0.0 {
                Search::Root(tau)
            } else {
                first_root(|s| band(s).1, 0, 1.0, tau, until, self.cell, hi)
            };
            if let Search::Root(te) = found
                && exit.is_none_or(|(tc, _)| te < tc)
            {
                exit = Some((te, false));
            }
        }
        let Some((t_exit, compress)) = exit else {
            self.tally(tau, tau_end, Piece::Held(x));
            return None;
        };
        // The law of the slide: the one whose drive crossed zero. A drive that only touches zero
        // and turns back holds the tool, and the search goes on past it. One that reaches zero and
        // stays there to the second order (a load balanced exactly, as at an end stop where the
        // spring's force equals the load) holds it to the end of the step: leaving would chatter
        // between sliding and stopping without time passing.
        let (lo, hi, own_lower) = band(t_exit);
        let edge = if compress {
            sign_after(&lo[..3])
        } else {
            -sign_after(&hi[..3])
        };
        if edge == 0.0 {
            self.tally(tau, tau_end, Piece::Held(x));
            return None;
        }
        if edge < 0.0 {
            self.tally(tau, t_exit, Piece::Held(x));
            return Some(t_exit);
        }
        self.tally(tau, t_exit, Piece::Held(x));
        self.t = self.t_in + t_exit;
        self.use_law_of_drive(compress, own_lower);
        let (kind, from) = if self.active {
            (EventKind::Slip, ToolState::TransientEquilibrium)
        } else {
            (EventKind::Activation, ToolState::NonActivated)
        };
        let to = if compress {
            ToolState::Compression
        } else {
            ToolState::Expansion
        };
        if !self.active {
            self.gap = self.d.x_max;
        }
        self.active = true;
        self.held = false;
        self.x = x;
        self.v = 0.0;
        self.push(self.t, kind, from, to, 0.0);
        Some(t_exit)
    }

    /// Tries a short way for a quiet step (in the test of the short ways, only when they are on,
    /// and counted).
    #[inline(always)]
    fn quiet(&mut self, way: impl FnOnce(&mut Self) -> bool) -> bool {
        #[cfg(test)]
        {
            if !self.quiet_paths.0 {
                return false;
            }
            let taken = way(self);
            self.quiet_paths.1 += u64::from(taken);
            taken
        }
        #[cfg(not(test))]
        way(self)
    }

    /// The steps at rest under the paper's law over at most one search cell (where
    /// [`first_root`] samples the end only) with F = T_e - T_a below zero at both ends and no
    /// maximum inside that could reach zero (F' not turning from rising to falling): the tool
    /// stays at rest. The evaluations [`Tool::hold`] makes for such a step, so the same decision,
    /// without the band of the screw model's two laws; anything else is left to `hold` (false).
    fn quiet_rest(&mut self, tau: f64, tau_end: f64) -> bool {
        if self.active || self.d.screw || tau_end - tau > 1.5 * self.cell {
            return false;
        }
        // With one law the band is the one drive G = F - k 0.
        let (g, _) = self.drives_held(tau, 0.0);
        if sign_after(&g) > 0.0 {
            return false;
        }
        let (g_end, _) = self.drives_held(tau_end, 0.0);
        if g_end[0] >= 0.0 || (g[1] > 0.0 && g_end[1] < 0.0) {
            return false;
        }
        self.tally(tau, tau_end, Piece::Held(0.0));
        true
    }

    /// Most steps: sliding under the paper's law over at most one search cell (where
    /// [`first_root`] samples the end only), dPhi_dot keeping its sign to the end with no dip
    /// towards zero inside (dPhi'' not turning from against the motion to with it) and no stop
    /// reached. Takes such a stretch with the evaluations [`Tool::slide`] makes for it, so with
    /// the same numbers, without the search's machinery; anything else is left to `slide` (false).
    fn quiet_slide(&mut self, tau: f64, tau_end: f64) -> bool {
        if self.d.screw || tau_end - tau > 1.5 * self.cell {
            return false;
        }
        // Within the Taylor reach the series' derivatives at the start are those slide_start
        // computes (the same forcing terms, added in the same order): computed once.
        let (start, sgn, seg) = if tau_end - tau < self.taylor_reach() {
            let d = self.derivatives_at(tau, self.x, self.v);
            let start = [d[0], d[1], d[2], d[3]];
            (start, direction(&start), self.segment_from(tau, d))
        } else {
            let (start, sgn) = self.slide_start(tau);
            (start, sgn, self.segment(tau))
        };
        if (sgn < 0.0 && self.x <= 0.0) || (sgn > 0.0 && self.gap <= 0.0) {
            return false;
        }
        let at = self.eval_segment(&seg, tau_end);
        let turns = sgn * at[1] <= 0.0 || (sgn * start[2] < 0.0 && sgn * at[2] > 0.0);
        if turns || (sgn < 0.0 && at[0] <= 0.0) {
            return false;
        }
        let gap = if self.gap.is_finite() {
            self.gap - self.eval_displacement(&seg, tau_end)[0]
        } else {
            f64::INFINITY
        };
        if (sgn > 0.0 && gap <= 0.0) || !(at[0].is_finite() && at[1].is_finite()) {
            return false;
        }
        self.tally(tau, tau_end, Piece::Slide(&seg));
        self.x = at[0];
        self.v = at[1];
        self.gap = gap;
        true
    }

    /// Activated and sliding (Eq 16) under the law in force: looks for the next turn, and before
    /// it for a stop and (the screw model) a change of flank.
    fn slide(&mut self, tau: f64, tau_end: f64, work: &Cell<u64>) -> Result<Option<f64>, SolveError> {
        let (mut start, mut sgn) = self.slide_start(tau);
        if self.d.screw {
            // The law must be the one of the load's flank: L = N / (I_b + r M_b alpha) while
            // sliding. At a crossing out of a held state it is by construction; after a level-
            // triggered start (new inputs, t = 0, an impulse) T0 = r L0 need not hold, and only
            // the sign of N decides.
            let law_c = Tool::law_for(sgn, self.flank_sign(tau, start));
            if law_c != self.law_c {
                self.use_law(law_c);
                (start, sgn) = self.slide_start(tau);
            }
        }
        let seg = self.segment(tau);
        if sgn < 0.0 && self.x <= 0.0 {
            return Ok(Some(self.return_stop(tau, tau_end, self.v)));
        }
        if sgn > 0.0 && self.gap <= 0.0 {
            return Ok(Some(self.stroke_stop(tau, tau_end, self.v)));
        }
        let gap0 = self.gap;
        let stroke = gap0.is_finite();
        let g = |s: f64| {
            work.set(work.get() + 1);
            self.eval_segment(&seg, s)
        };
        let (stop, turn, at) = match first_root(g, 1, sgn, tau, tau_end, self.cell, start) {
            Search::Root(tt) => (tt, true, g(tt)),
            Search::Clear(at) => (tau_end, false, at),
        };
        // x is monotone up to `stop`, so one bracket holds a root of x or of x - x_max, searched
        // on the displacement since the start from the distance to go (exact near the stop a
        // slide leaves from).
        let x0 = self.x;
        let x_root = |to_go: f64| {
            refine(
                |s| {
                    work.set(work.get() + 1);
                    let r = self.eval_displacement(&seg, s);
                    (sgn * (to_go - r[0]), -sgn * r[1])
                },
                tau,
                stop,
            )
        };
        // The gap to the end stop at tau, from the displacement.
        let gap_at = |s: f64| {
            if stroke {
                gap0 - self.eval_displacement(&seg, s)[0]
            } else {
                f64::INFINITY
            }
        };
        let end = if sgn < 0.0 && turn && at[0].abs() <= self.grazing(&seg) {
            // The expansion ends with dPhi_dot = 0 at dPhi = 0 within [`GRAZING`] (dPhi is at its
            // minimum there): a grazing return. dPhi has a double root, which only the simple
            // root of dPhi_dot locates well.
            SlideEnd::Stop(stop, at[1])
        } else if sgn < 0.0 && at[0] <= 0.0 {
            let tr = x_root(-x0);
            SlideEnd::Stop(tr, g(tr)[1])
        } else if sgn > 0.0 && gap_at(stop) <= 0.0 {
            let ts = x_root(gap0);
            SlideEnd::Stop(ts, g(ts)[1])
        } else if turn {
            SlideEnd::Turn(stop, at)
        } else {
            SlideEnd::Clear(at)
        };
        if self.d.screw {
            // A change of flank before the end found: the law changes, the motion goes on.
            let until = match end {
                SlideEnd::Turn(t, _) | SlideEnd::Stop(t, _) => t,
                SlideEnd::Clear(_) => tau_end,
            };
            let n_sgn = self.flank_sign(tau, start);
            let n = |s: f64| self.flank_indicator(s, g(s));
            if let Search::Root(tf) = first_root(n, 0, n_sgn, tau, until, self.cell, n(tau))
                && tf < until
            {
                let (at, gap) = (g(tf), gap_at(tf));
                self.tally(tau, tf, Piece::Slide(&seg));
                self.t = self.t_in + tf;
                self.x = at[0];
                self.v = at[1];
                self.gap = gap;
                self.use_law(!self.law_c);
                let state = if sgn > 0.0 {
                    ToolState::Compression
                } else {
                    ToolState::Expansion
                };
                self.push(self.t, EventKind::Flank, state, state, self.v);
                return Ok(Some(tf));
            }
        }
        match end {
            SlideEnd::Stop(ts, v) => {
                self.tally(tau, ts, Piece::Slide(&seg));
                self.t = self.t_in + ts;
                Ok(Some(if sgn < 0.0 {
                    self.return_stop(ts, tau_end, v)
                } else {
                    self.stroke_stop(ts, tau_end, v)
                }))
            }
            SlideEnd::Clear(at) => {
                let gap = gap_at(tau_end);
                self.tally(tau, tau_end, Piece::Slide(&seg));
                self.x = at[0];
                self.v = at[1];
                self.gap = gap;
                if !(self.x.is_finite() && self.v.is_finite()) {
                    return Err(SolveError::NonFiniteState { t: self.t_in + tau_end });
                }
                Ok(Some(tau_end))
            }
            SlideEnd::Turn(tt, at) => {
                let gap = gap_at(tt);
                self.tally(tau, tt, Piece::Slide(&seg));
                self.t = self.t_in + tt;
                self.x = at[0];
                self.gap = gap;
                self.v = 0.0;
                if !self.x.is_finite() {
                    return Err(SolveError::NonFiniteState { t: self.t });
                }
                self.turn(tt, sgn);
                Ok(Some(tt))
            }
        }
    }

    /// x, dPhi_dot, and from Eq (14) and its derivative the relative acceleration and jerk under
    /// the law in force, evaluated directly so that rounding in the closed form cannot flip their
    /// signs; and the direction of the motion just after tau (+1 when undecided).
    fn slide_start(&self, tau: f64) -> ([f64; 4], f64) {
        let [f, df, _] = self.forcing.eval(tau);
        let acc = dynamics::dPhi_ddot(&self.d, f, self.x, self.v);
        let jerk = dynamics::dPhi_ddot(&self.d, df, self.v, acc);
        let start = [self.x, self.v, acc, jerk];
        (start, direction(&start))
    }

    /// dPhi_dot = 0 at dPhi > 0 after a slide in direction `sgn`: the tool reverses, or with the
    /// screw model sticks when the torque lies in the band between the two laws (min G <= 0 <= max G).
    fn turn(&mut self, tau: f64, sgn: f64) {
        let from = if sgn > 0.0 {
            ToolState::Compression
        } else {
            ToolState::Expansion
        };
        if !self.d.screw {
            let to = if sgn > 0.0 {
                ToolState::Expansion
            } else {
                ToolState::Compression
            };
            self.push(self.t, EventKind::Turn, from, to, 0.0);
            return;
        }
        let (own, alt) = self.drives_held(tau, self.x);
        let (s_own, s_alt) = (sign_after(&own), sign_after(&alt));
        if s_own > 0.0 && s_alt > 0.0 || s_own < 0.0 && s_alt < 0.0 {
            // Out of the band: the slide reverses, into compression under the law of the lower
            // drive, into expansion under that of the higher (as from a stick).
            let compress = s_own > 0.0;
            self.use_law_of_drive(compress, own_is_lower(&own, &alt));
            let to = if compress {
                ToolState::Compression
            } else {
                ToolState::Expansion
            };
            self.push(self.t, EventKind::Turn, from, to, 0.0);
        } else {
            self.held = true;
            self.push(self.t, EventKind::Stick, from, ToolState::TransientEquilibrium, 0.0);
        }
    }
}

/// The direction of the motion just after a start [x, x', x'', x'''] (+1 when undecided).
fn direction(start: &[f64; 4]) -> f64 {
    match sign_after(&start[1..]) {
        0.0 => 1.0,
        s => s,
    }
}

#[cfg(test)]
mod tests {
    use crate::{Loading, Tool, drive, scenario};

    /// The short ways of quiet steps give bit for bit what the full search gives, over the
    /// scenarios of Section 4, a damped tool, an end stop, the screw model and the energy
    /// accounting, at three steps; and they take most steps (the test is not empty).
    #[test]
    fn quiet_steps_give_what_the_full_search_gives() {
        let cases: [(&str, &[(&str, f64)]); 8] = [
            ("figure7", &[]),
            ("figure8a", &[]),
            ("figure8c", &[]),
            ("figure9", &[]),
            ("figure7", &[("D_b", 2e4)]),
            ("figure7", &[("stroke", 2e-3), ("e_stroke", 0.5)]),
            ("figure7", &[("friction_model", 1.0)]),
            ("figure8b", &[("energy", 1.0)]),
        ];
        for (name, sets) in cases {
            let mut s = scenario(name).unwrap();
            for &(k, v) in sets {
                s.params.set(k, v).unwrap();
            }
            for dt in [1e-3, 7e-4, 1e-2] {
                let n = (s.t_end / dt).round() as u64;
                let run = |quiet: bool| {
                    let mut tool = Tool::new(s.params, 0.0, s.loading.inputs_at(0.0)).unwrap();
                    tool.quiet_paths.0 = quiet;
                    let mut rows = Vec::new();
                    drive(&mut tool, &s.loading, dt, n, |tool| rows.push(tool.outputs())).unwrap();
                    (rows, tool.events().to_vec(), tool.quiet_paths.1)
                };
                let (short, short_events, taken) = run(true);
                let (full, full_events, _) = run(false);
                let case = format!("{name} {sets:?} dt = {dt}");
                // Compared as their round-trip text, so that even the sign of a zero counts.
                assert_eq!(
                    format!("{short_events:?}"),
                    format!("{full_events:?}"),
                    "{case}: events"
                );
                for (i, (a, b)) in short.iter().zip(&full).enumerate() {
                    assert_eq!(format!("{a:?}"), format!("{b:?}"), "{case}: outputs at step {}", i + 1);
                }
                if !sets.iter().any(|&(k, _)| k == "friction_model") {
                    assert!(taken > n / 2, "{case}: the short ways took {taken} of {n} steps");
                }
            }
        }
    }
}
