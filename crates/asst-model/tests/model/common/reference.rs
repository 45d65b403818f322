//! A second, independent solver of the ASST, written only for the tests.
//!
//! Method: an adaptive high-order Taylor-series integrator of Eq (9) in x = dPhi,
//!
//! ```text
//! M_eq x'' + c x' + k x = F(t) = T_e(t) - T_a,     c = D_b alpha r_i,  k = K_b alpha r_i,
//! ```
//!
//! with T_e of Eq (11) for the paper's loading (Section 4.1). At each step start the Taylor
//! coefficients a_n = x^(n)(t)/n! follow from Eq (9) differentiated n times,
//! a_{n+2} = (f_n - c (n+1) a_{n+1} - k a_n) / (M_eq (n+1)(n+2)), with f_n = F^(n)(t)/n! taken
//! from the closed-form derivatives of sin (sin^(n)(u) = sin(u + n pi/2)). The step size follows
//! the Jorba-Zou rule from the last two coefficients (local error below `TOL`), capped so that
//! h omega_max <= 1. The Taylor polynomial of the step is its dense output; events are roots of
//! that polynomial (x' for a turn, x for a return) or of F itself (activation), bracketed on a
//! grid of `SAMPLES` points per step, with a guard for a pair of roots inside one cell (an interior
//! extremum of the event function), and refined by bisection to the last bit.
//!
//! Switching rules (DESIGN s.2), implemented here on their own:
//! - non-activated (x = x' = 0, Eq 15) while T_e <= T_a; activation is level-triggered: the tool
//!   activates as soon as F > 0 just after the current instant (also at t = 0);
//! - a turn is a sign change of x' with x > 0;
//! - a return is x reaching 0 while x' < 0: plastic stop (x' = 0), then a re-activation at the same
//!   instant when F > 0 just after it.
//!
//! Nothing here calls the model's solver: only the hand-computed constants of `super::Hand`.

use super::Hand;
use std::f64::consts::PI;

/// Taylor order.
const ORDER: usize = 32;
/// Local truncation error bound per step \[rad\].
const TOL: f64 = 1e-19;
/// Samples per step to bracket event roots.
const SAMPLES: usize = 24;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Activation,
    Turn,
    Return,
    Reactivation,
}

/// Table 1 states.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum St {
    NonActivated,
    Compression,
    Expansion,
}

#[derive(Clone, Copy, Debug)]
pub struct RefEvent {
    pub t: f64,
    pub kind: Kind,
    /// dPhi at the event.
    pub x: f64,
    /// dPhi_dot just before the event.
    pub v: f64,
}

/// x and x' at one output time.
#[derive(Clone, Copy, Debug)]
pub struct RefSample {
    pub t: f64,
    pub x: f64,
    pub v: f64,
    pub active: bool,
}

/// A loading with T_e = e0 + e1 sin(omega t) (the paper's: W_b and T_b constant plus one sine,
/// top at constant speeds so that U_t'' = Phi_t'' = 0).
#[derive(Clone, Copy, Debug)]
pub struct RefLoading {
    pub e0: f64,
    pub e1: f64,
    pub omega: f64,
}

impl RefLoading {
    /// The paper's loading: T_e = r_i W_b + T_b (Eq 11) with W_b = 1e4 (8 + sin 2 pi t),
    /// T_b = 1e3 (8 + sin 2 pi t).
    pub fn paper(h: &Hand) -> Self {
        Self {
            e0: h.r_i * 8e4 + 8e3,
            e1: h.r_i * 1e4 + 1e3,
            omega: 2.0 * PI,
        }
    }

    /// f_n = F^(n)(t) / n!, n = 0..N.
    fn taylor(&self, h: &Hand, t: f64, out: &mut [f64]) {
        let mut scale = 1.0; // omega^n / n!
        for (n, o) in out.iter_mut().enumerate() {
            if n > 0 {
                scale *= self.omega / n as f64;
            }
            // sin^(n)(u) = sin(u + n pi/2), taken by quadrant so that no rounding of n pi/2 enters.
            let u = self.omega * t;
            let s = match n % 4 {
                0 => u.sin(),
                1 => u.cos(),
                2 => -u.sin(),
                _ => -u.cos(),
            };
            *o = self.e1 * scale * s;
        }
        // The same expression as `f`, so that the level test and the motion agree on the sign of F.
        out[0] = self.f(h, t).0;
    }

    /// F(t) = T_e(t) - T_a and F'(t).
    fn f(&self, h: &Hand, t: f64) -> (f64, f64) {
        let u = self.omega * t;
        (self.e0 + self.e1 * u.sin() - h.T_a, self.e1 * self.omega * u.cos())
    }
}

pub struct Reference {
    pub h: Hand,
    pub load: RefLoading,
    pub t: f64,
    pub x: f64,
    pub v: f64,
    pub active: bool,
    pub events: Vec<RefEvent>,
    pub samples: Vec<RefSample>,
    pub steps: usize,
}

fn poly(a: &[f64], s: f64) -> f64 {
    a.iter().rev().fold(0.0, |acc, &c| acc * s + c)
}

fn dpoly(a: &[f64], s: f64) -> f64 {
    let mut acc = 0.0;
    for n in (1..a.len()).rev() {
        acc = acc * s + n as f64 * a[n];
    }
    acc
}

fn ddpoly(a: &[f64], s: f64) -> f64 {
    let mut acc = 0.0;
    for n in (2..a.len()).rev() {
        acc = acc * s + (n * (n - 1)) as f64 * a[n];
    }
    acc
}

/// Sign of the first non-zero value.
fn first_sign(values: &[f64]) -> f64 {
    values.iter().find(|v| **v != 0.0).map_or(0.0, |v| v.signum())
}

/// Bisection for a root of g in [a, b] with g(a) > 0 >= g(b), to the last bit; returns the first
/// point where g <= 0.
fn bisect_down(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    loop {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            return b;
        }
        if g(m) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
}

/// First s in (lo, hi] where g(s) <= 0, given g > 0 just after lo; dg is g'. Cells of `n` samples,
/// with an interior minimum of g inside a cell (dg from - to +) checked as well.
fn first_down(g: &impl Fn(f64) -> f64, dg: &impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> Option<f64> {
    let mut a = lo;
    let mut da = dg(lo);
    for i in 1..=n {
        let b = if i == n {
            hi
        } else {
            lo + (hi - lo) * i as f64 / n as f64
        };
        if g(b) <= 0.0 {
            return Some(bisect_down(g, a, b));
        }
        let db = dg(b);
        if da < 0.0 && db > 0.0 {
            // g has a minimum inside (a, b): find it and look below zero there.
            let m = bisect_down(|s| -dg(s), a, b);
            if g(m) <= 0.0 {
                return Some(bisect_down(g, a, m));
            }
        }
        a = b;
        da = db;
    }
    None
}

impl Reference {
    pub fn new(h: Hand, load: RefLoading) -> Self {
        Self {
            h,
            load,
            t: 0.0,
            x: 0.0,
            v: 0.0,
            active: false,
            events: Vec::new(),
            samples: Vec::new(),
            steps: 0,
        }
    }

    fn omega_max(&self) -> f64 {
        let sigma = self.h.c / (2.0 * self.h.M_eq);
        self.h.omega_n.max(self.load.omega).max(2.0 * sigma)
    }

    /// Level-triggered activation at the current instant (F > 0 just after t).
    fn try_activate(&mut self, kind: Kind) {
        let (f, df) = self.load.f(&self.h, self.t);
        if first_sign(&[f, df]) > 0.0 {
            self.active = true;
            self.x = 0.0;
            self.v = 0.0;
            self.events.push(RefEvent {
                t: self.t,
                kind,
                x: 0.0,
                v: 0.0,
            });
        }
    }

    /// Runs from 0 to t_end, recording x, x' at each of `out_times` (sorted, in (0, t_end]).
    pub fn run(&mut self, t_end: f64, out_times: &[f64]) {
        let mut next_out = 0;
        self.try_activate(Kind::Activation);
        let h_cap = 1.0 / self.omega_max();
        let (m, c, k) = (self.h.M_eq, self.h.c, self.h.k);
        let mut a = [0.0; ORDER + 1];
        let mut f = [0.0; ORDER + 1];
        while self.t < t_end {
            self.steps += 1;
            assert!(
                self.steps < 1_000_000,
                "reference does not progress at t = {}: active {} x {:e} v {:e} F {:?} events {:?}",
                self.t,
                self.active,
                self.x,
                self.v,
                self.load.f(&self.h, self.t),
                self.events.last()
            );
            if !self.active {
                // Eq (15): rigid body until F > 0.
                let t0 = self.t;
                let t1 = (t0 + h_cap).min(t_end);
                let load = self.load;
                let hh = self.h;
                let g = |t: f64| -load.f(&hh, t).0;
                let dg = |t: f64| -load.f(&hh, t).1;
                let root = first_down(&g, &dg, t0, t1, SAMPLES);
                let t_next = root.unwrap_or(t1);
                while next_out < out_times.len() && out_times[next_out] <= t_next {
                    self.samples.push(RefSample {
                        t: out_times[next_out],
                        x: 0.0,
                        v: 0.0,
                        active: false,
                    });
                    next_out += 1;
                }
                self.t = t_next;
                if root.is_some() {
                    self.try_activate(Kind::Activation);
                    assert!(self.active, "reference: activation root without F > 0 at {}", self.t);
                }
                continue;
            }
            // Taylor coefficients of x at t from Eq (9).
            self.load.taylor(&self.h, self.t, &mut f);
            a[0] = self.x;
            a[1] = self.v;
            for n in 0..ORDER - 1 {
                a[n + 2] = (f[n] - c * (n + 1) as f64 * a[n + 1] - k * a[n]) / (m * ((n + 1) * (n + 2)) as f64);
            }
            // Jorba-Zou step size from the last two coefficients.
            let mut hs = h_cap;
            for j in [ORDER - 1, ORDER] {
                if a[j] != 0.0 {
                    hs = hs.min((TOL / a[j].abs()).powf(1.0 / j as f64));
                }
            }
            let hs = hs.min(t_end - self.t);
            // Direction of motion just after t: sign of x', else of x'', x'''.
            let sgn = match first_sign(&[a[1], a[2], a[3]]) {
                0.0 => 1.0,
                s => s,
            };
            if sgn < 0.0 && self.x <= 0.0 {
                self.plastic_return(self.v);
                continue;
            }
            let av = &a;
            let vel = |s: f64| sgn * dpoly(av, s);
            let acc = |s: f64| sgn * ddpoly(av, s);
            let turn = first_down(&vel, &acc, 0.0, hs, SAMPLES);
            let stop = turn.unwrap_or(hs);
            // A return before the turn: x from + to 0 while expanding.
            let ret = if sgn < 0.0 {
                let pos = |s: f64| poly(av, s);
                let dpos = |s: f64| dpoly(av, s);
                first_down(&pos, &dpos, 0.0, stop, SAMPLES)
            } else {
                None
            };
            let s_end = ret.unwrap_or(stop);
            let t_new = if s_end == hs && ret.is_none() && turn.is_none() {
                if hs == t_end - self.t { t_end } else { self.t + hs }
            } else {
                self.t + s_end
            };
            while next_out < out_times.len() && out_times[next_out] <= t_new {
                let s = out_times[next_out] - self.t;
                self.samples.push(RefSample {
                    t: out_times[next_out],
                    x: poly(av, s),
                    v: dpoly(av, s),
                    active: true,
                });
                next_out += 1;
            }
            let (x_new, v_new) = (poly(av, s_end), dpoly(av, s_end));
            self.t = t_new;
            if ret.is_some() {
                self.x = 0.0;
                self.plastic_return(v_new);
            } else if turn.is_some() {
                self.x = x_new;
                self.v = 0.0;
                self.events.push(RefEvent {
                    t: self.t,
                    kind: Kind::Turn,
                    x: x_new,
                    v: 0.0,
                });
            } else {
                self.x = x_new;
                self.v = v_new;
            }
        }
        while next_out < out_times.len() {
            self.samples.push(RefSample {
                t: out_times[next_out],
                x: self.x,
                v: self.v,
                active: self.active,
            });
            next_out += 1;
        }
    }

    fn plastic_return(&mut self, v_before: f64) {
        self.events.push(RefEvent {
            t: self.t,
            kind: Kind::Return,
            x: 0.0,
            v: v_before,
        });
        self.x = 0.0;
        self.v = 0.0;
        self.active = false;
        self.try_activate(Kind::Reactivation);
    }

    /// The state of Table 1 at the end of the run (after the current instant).
    pub fn state(&self) -> St {
        if !self.active {
            St::NonActivated
        } else if self.v >= 0.0 {
            St::Compression
        } else {
            St::Expansion
        }
    }
}
