//! An independent reference solver of the extended ASST model (screw friction, sticking, a finite
//! stroke, restitution at both stops), written only for the tests. It uses no part of the model
//! crate: its constants come from [`ScrewParams`], a plain struct of numbers, so that it compiles
//! whatever fields `asst_model::Params` has.
//!
//! # The dynamics (x = dPhi = Phi_t - Phi_b, v = x')
//!
//! The top turns at a constant speed (Phi_t'' = U_t'' = 0), W_b = W0 + W1 sin(w t),
//! T_b = T0 + T1 sin(w t). With alpha = r_s tan(theta), phi = atan(mu):
//!
//! ```text
//! T0(t)      = T_b(t)                                          torque the spline passes if x'' = 0
//! L0(t,x,v)  = P + K_b alpha x + D_b alpha v + M_b g - W_b(t)  axial load on it if x'' = 0
//! G_r        = T0 - r L0,   M_r = I_b + r M_b alpha,   sliding under law r:  M_r x'' = G_r
//! N(t,x,v)   = I_b L0 + M_b alpha T0                           flank indicator
//! ```
//!
//! with r_c = r_s tan(theta + phi), r_e = r_s tan(theta - phi) for the screw model
//! (`screw = true`, friction_model 1) and r_c = r_e = r_s tan(theta - phi) for the paper's
//! (friction_model 0). M_r x'' = G_r is Eq (9) of the paper with r_i replaced by r.
//!
//! # Switching rules (implemented here on their own)
//!
//! - Sliding law: r_c if sign(v) sign(N) > 0, else r_e (sign(v) is the direction of motion, sign(N)
//!   its sign just after the current instant). A root of N while sliding is a `Flank` event (screw
//!   model only: under the paper's model both laws are the same and no flank is recorded).
//! - Held states (rest at x = 0; stick at 0 < x < x_max; riding the end stop at x = x_max), with
//!   Gmin, Gmax the smaller and larger of G_c, G_e at (t, x, 0): compression starts when Gmin > 0
//!   (not at x = x_max) under the argmin law, expansion when Gmax < 0 (not at x = 0) under the
//!   argmax law. Level-triggered: tested "just after" the instant (the first non-zero of the value
//!   and its time derivatives), also at t = 0. The event is `Activation` from rest, `Reactivation`
//!   from a rest that began at the same instant (a return), `Slip` from a stick or a ride.
//!   If the law so chosen disagrees with the sliding law (possible only with L0 < 0 or T0 < 0 at
//!   the onset, never under the loadings of the tests) the sliding law wins at once with a `Flank`
//!   event at the same instant; [`ScrewReference::onset_conflicts`] counts such cases.
//! - Turn: v reaches 0 with x > 0. Screw model: the held test at (t, x, 0): Gmin <= 0 <= Gmax is a
//!   `Stick`; otherwise a `Turn` into the direction (and law) of the held test. Paper model: always
//!   a `Turn` (the new direction is the sign of G just after the instant; a zero G reverses).
//! - Return: x reaches 0 with v < 0: v -> -e_return v. e_return = 0: `Return` to rest, then the held
//!   test (`Reactivation` at once if Gmin > 0 just after). e_return > 0: `Bounce` into compression.
//! - Stroke end: x reaches x_max = stroke / alpha with v > 0 (stroke = 0: no end stop): `StrokeEnd`,
//!   v -> -e_stroke v; e_stroke = 0: the tool rides the stop (held at x_max) until Gmax < 0.
//! - Zeno: after each bounce (at either stop) the next flight is predicted as a uniformly
//!   decelerated one: away from the stop with the acceleration a_away of the law in force at the
//!   impact, back with a_back of the held test's law at the stop, flight time
//!   tau = |v0| (1/|a_away| + 1/sqrt(|a_away a_back|)) and ratio of successive flights
//!   q = e sqrt(|a_back| / |a_away|) (q = e for the paper's model). When the predicted remaining
//!   tail tau / (1 - q) is below [`ZENO_TAIL`] = 1e-13 s, the tool is put on the stop at the
//!   accumulation point t + tau / (1 - q) with a `Return` (return stop, then rest and the held
//!   test) or a `StrokeEnd` (end stop, then riding it) recorded with v = 0. Accuracy of that point:
//!   the neglected spring, damping and load variation change the flight accelerations by a relative
//!   O(k x / G + w tau) < 1e-6 over a tail of < 1e-13 s, i.e. < 1e-19 s, far below the rounding of
//!   t itself (2e-16 s at t ~ 1 s); the error of the accumulation point is that of the last
//!   simulated bounce time (event location, ~1e-15 s). Measured in `crates/asst-model/tests/model/screw_reference.rs`:
//!   within 1e-17 s of the sum of the exact chain of harmonic flights (constant loads, either
//!   stop), and under the paper's loading the same to 7e-16 s whether the sequence is cut at a
//!   predicted tail of 1e-9, 1e-11, 1e-13 or 1e-15 s.
//!
//! # Method
//!
//! Adaptive Taylor-series integration of the sliding law in force, order [`ORDER`]: at each step
//! start the coefficients a_n = x^(n)(t)/n! follow from M_r x'' = G_r differentiated n times,
//! a_{n+2} = (f_n - c (n+1) a_{n+1} - k a_n) / (M_r (n+1)(n+2)), c = r D_b alpha, k = r K_b alpha,
//! f_n = (T1 + r W1) w^n sin^(n)(w t) / n! (n >= 1), and a_2 = G_r(t, x, v) / (2 M_r) directly. The
//! step follows the Jorba-Zou rule on the last two coefficients (local error < [`TOL`] rad) capped
//! at h w_max <= 1. The Taylor polynomial is the dense output; the event functions (v for a turn, x
//! for a return, x - x_max for the end stop, and N, whose Taylor coefficients follow from those of
//! x and of the loads) are bracketed on a grid of [`SAMPLES`] cells per step with a guard for an
//! interior extremum in a cell, and refined by bisection to the last bit of the step variable.
//! Held phases are solved on their own: with x fixed each G_r is A + B sin(w t), whose sign
//! changes are bracketed on a grid of 64 cells per loading period (with the same extremum guard)
//! and bisected to the last bit of t; "both G > 0" (or "both < 0") is found by alternating between
//! the two laws until both hold just after the same instant.
//!
//! The deflection is kept as x = org + y with org the stop the tool last left (0 or x_max) and the
//! Taylor series taken in y: the flights of a bounce sequence at the end stop are 1e-20 rad and
//! less, far below the rounding of x_max itself (3e-17 rad at 0.25 rad), and keep their full
//! relative precision that way (in absolute x they lose it: a first version drifted by 1.6e-9 s
//! over 12 bounces).
//!
//! Accuracy measured by `crates/asst-model/tests/model/screw_reference.rs` against closed forms: trajectories within
//! 3e-15 (relative to the amplitude) of the harmonic solutions; turns, sticks and stroke-end
//! impacts within 1.3e-15 s; each bounce of 17- to 38-bounce Zeno sequences and their
//! accumulation points within 1e-17 s; activations and slips under the paper's loading within
//! 4.4e-16 s of the asin closed form; |N| at the flanks below 6e-16 of its terms.

#![allow(dead_code, non_snake_case)]

use std::f64::consts::PI;

/// Taylor order.
pub const ORDER: usize = 32;
/// Local truncation error bound per step \[rad\].
pub const TOL: f64 = 1e-19;
/// Cells per step to bracket event roots.
pub const SAMPLES: usize = 24;
/// Cells per loading period to bracket the sign changes of G in a held phase.
pub const HELD_CELLS_PER_PERIOD: f64 = 64.0;
/// A Zeno sequence of bounces is summed up when its predicted remaining duration is below this \[s\].
pub const ZENO_TAIL: f64 = 1e-13;

/// The constants of the model as plain numbers (the fields of `asst_model::Params` of the same
/// names; `screw` is friction_model 1, `stroke` \[m\] with 0 = unlimited).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScrewParams {
    pub M_b: f64,
    pub I_b: f64,
    pub K_b: f64,
    pub D_b: f64,
    pub theta: f64,
    pub P: f64,
    pub r_s: f64,
    pub mu: f64,
    pub g: f64,
    pub screw: bool,
    pub stroke: f64,
    pub e_stroke: f64,
    pub e_return: f64,
}

impl ScrewParams {
    /// Table 2 of the paper written out by hand (g = 9.81), the screw model, no end stop, plastic
    /// return stop.
    pub fn table2_screw() -> Self {
        Self {
            M_b: 1.11e4,
            I_b: 60.8,
            K_b: 9.5e5,
            D_b: 0.0,
            theta: PI / 4.0,
            P: 1e5,
            r_s: 0.081,
            mu: 0.19,
            g: 9.81,
            screw: true,
            stroke: 0.0,
            e_stroke: 0.0,
            e_return: 0.0,
        }
    }
}

/// W_b = W0 + W1 sin(w t), T_b = T0 + T1 sin(w t); the top at a constant speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScrewLoading {
    pub W0: f64,
    pub W1: f64,
    pub T0: f64,
    pub T1: f64,
    pub w: f64,
}

impl ScrewLoading {
    /// Section 4.1: W_b = 1e4 (8 + sin 2 pi t), T_b = 1e3 (8 + sin 2 pi t).
    pub fn paper() -> Self {
        Self {
            W0: 8e4,
            W1: 1e4,
            T0: 8e3,
            T1: 1e3,
            w: 2.0 * PI,
        }
    }

    pub fn constant(W0: f64, T0: f64) -> Self {
        Self {
            W0,
            W1: 0.0,
            T0,
            T1: 0.0,
            w: 2.0 * PI,
        }
    }
}

/// Law indices.
pub const C: usize = 0;
pub const E: usize = 1;

/// Derived constants, computed from the formulas of the module doc.
#[derive(Clone, Copy, Debug)]
pub struct Derived {
    pub alpha: f64,
    pub phi: f64,
    /// Radius of each law: [r_c, r_e].
    pub r: [f64; 2],
    /// M_r = I_b + r M_b alpha.
    pub m: [f64; 2],
    /// r D_b alpha.
    pub c: [f64; 2],
    /// r K_b alpha.
    pub k: [f64; 2],
    /// stroke / alpha, +inf for stroke = 0.
    pub x_max: f64,
}

impl Derived {
    pub fn new(p: &ScrewParams) -> Self {
        let alpha = p.r_s * p.theta.tan();
        let phi = p.mu.atan();
        let r_e = p.r_s * (p.theta - phi).tan();
        let r_c = if p.screw { p.r_s * (p.theta + phi).tan() } else { r_e };
        let r = [r_c, r_e];
        Self {
            alpha,
            phi,
            r,
            m: r.map(|r| p.I_b + r * p.M_b * alpha),
            c: r.map(|r| r * p.D_b * alpha),
            k: r.map(|r| r * p.K_b * alpha),
            x_max: if p.stroke > 0.0 {
                p.stroke / alpha
            } else {
                f64::INFINITY
            },
        }
    }

    /// Natural angular frequency of a law [rad/s].
    pub fn omega_n(&self, law: usize) -> f64 {
        (self.k[law] / self.m[law]).sqrt()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RefKind {
    Activation,
    Turn,
    Return,
    Reactivation,
    Stick,
    Slip,
    Flank,
    StrokeEnd,
    Bounce,
}

/// Table 1 state codes.
pub const REST: u8 = 0;
pub const COMPRESSION: u8 = 1;
pub const HELD: u8 = 2;
pub const EXPANSION: u8 = 3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefEvent {
    pub t: f64,
    pub kind: RefKind,
    pub from: u8,
    pub to: u8,
    /// dPhi at the event.
    pub x: f64,
    /// dPhi_dot just before the event (0 at a turn, a stick, a slip, an activation, and at the
    /// end of a Zeno sequence).
    pub v: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSample {
    pub t: f64,
    pub x: f64,
    pub v: f64,
    pub state: u8,
}

/// One summed-up Zeno sequence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Zeno {
    /// Time of the last simulated bounce \[s\].
    pub t_last: f64,
    /// The accumulation point \[s\].
    pub t_inf: f64,
    pub q: f64,
    /// Bounces simulated in this sequence.
    pub bounces: usize,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mode {
    Rest,
    Held,
    Compression,
    Expansion,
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

/// Sign of the first non-zero value (0 if all are 0).
fn first_sign(values: &[f64]) -> f64 {
    values.iter().find(|v| **v != 0.0).map_or(0.0, |v| v.signum())
}

/// Bisection for a root of g in [a, b] with g > 0 at (or just after) a and g(b) <= 0, to the
/// last bit; returns the first point found where g <= 0.
fn bisect_down(g: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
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

/// First s in (lo, hi] where g(s) <= 0, given g > 0 just after lo; dg is g'. Cells of `n`
/// samples, with an interior minimum of g inside a cell (dg from - to +) checked as well.
fn first_down(g: &impl Fn(f64) -> f64, dg: &impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> Option<f64> {
    let mut a = lo;
    let mut da = dg(lo);
    for i in 1..=n {
        let b = if i == n {
            hi
        } else {
            lo + (hi - lo) * i as f64 / n as f64
        };
        if b <= a {
            continue;
        }
        if g(b) <= 0.0 {
            return Some(bisect_down(g, a, b));
        }
        let db = dg(b);
        if da < 0.0 && db > 0.0 {
            let m = bisect_down(&|s| -dg(s), a, b);
            if g(m) <= 0.0 {
                return Some(bisect_down(g, a, m));
            }
        }
        a = b;
        da = db;
    }
    None
}

/// s^(n)(u) w^n / n! for n = 0..out.len(), s = sin, u = w t.
fn sin_taylor(w: f64, t: f64, out: &mut [f64]) {
    let (s, c) = (w * t).sin_cos();
    let mut scale = 1.0;
    for (n, o) in out.iter_mut().enumerate() {
        if n > 0 {
            scale *= w / n as f64;
        }
        *o = scale
            * match n % 4 {
                0 => s,
                1 => c,
                2 => -s,
                _ => -c,
            };
    }
}

pub struct ScrewReference {
    pub p: ScrewParams,
    pub load: ScrewLoading,
    pub d: Derived,
    pub t: f64,
    /// x = org + y: the deflection is kept relative to the stop it last left (0 or x_max), so that
    /// the tiny flights of a bounce sequence at the end stop keep their relative precision.
    org: f64,
    y: f64,
    pub v: f64,
    mode: Mode,
    law: usize,
    pub events: Vec<RefEvent>,
    pub samples: Vec<RefSample>,
    pub zeno: Vec<Zeno>,
    pub steps: usize,
    pub onset_conflicts: usize,
    /// The Zeno threshold in force \[s\] ([`ZENO_TAIL`] unless a test changes it).
    pub zeno_threshold: f64,
    /// Bounces since the last impact-free motion (the current bounce sequence).
    bounce_run: usize,
    /// Sign of N fixed by the last flank event at the current instant (0: none).
    n_sign_after_flank: f64,
}

impl ScrewReference {
    /// The tool at rest at t = 0.
    pub fn new(p: ScrewParams, load: ScrewLoading) -> Self {
        Self {
            d: Derived::new(&p),
            p,
            load,
            t: 0.0,
            org: 0.0,
            y: 0.0,
            v: 0.0,
            mode: Mode::Rest,
            law: C,
            events: Vec::new(),
            samples: Vec::new(),
            zeno: Vec::new(),
            steps: 0,
            onset_conflicts: 0,
            zeno_threshold: ZENO_TAIL,
            bounce_run: 0,
            n_sign_after_flank: 0.0,
        }
    }

    /// The tool in a given state at t = 0: x0 in [0, x_max]; v0 > 0 compression, v0 < 0 (x0 > 0)
    /// expansion, v0 = 0 held (rest at x0 = 0). No event is recorded for the initial state.
    pub fn with_initial(p: ScrewParams, load: ScrewLoading, x0: f64, v0: f64) -> Self {
        let mut r = Self::new(p, load);
        assert!(x0 >= 0.0 && x0 <= r.d.x_max, "x0 = {x0} outside [0, x_max]");
        r.y = x0;
        r.v = v0;
        if v0 > 0.0 {
            assert!(x0 < r.d.x_max);
            r.mode = Mode::Compression;
            r.law = r.sliding_law(1.0, r.n_sign_now(r.t, x0, v0));
        } else if v0 < 0.0 {
            assert!(x0 > 0.0);
            r.mode = Mode::Expansion;
            r.law = r.sliding_law(-1.0, r.n_sign_now(r.t, x0, v0));
        } else {
            r.mode = if x0 == 0.0 { Mode::Rest } else { Mode::Held };
        }
        r
    }

    /// The deflection x = dPhi now.
    pub fn x(&self) -> f64 {
        self.org + self.y
    }

    // ----- the model's functions -----

    pub fn t_b(&self, t: f64) -> f64 {
        self.load.T0 + self.load.T1 * (self.load.w * t).sin()
    }

    pub fn w_b(&self, t: f64) -> f64 {
        self.load.W0 + self.load.W1 * (self.load.w * t).sin()
    }

    /// L0(t, x, v).
    pub fn l0(&self, t: f64, x: f64, v: f64) -> f64 {
        let p = &self.p;
        p.P + p.K_b * self.d.alpha * x + p.D_b * self.d.alpha * v + p.M_b * p.g - self.w_b(t)
    }

    /// G_r(t, x, v) = T0 - r L0.
    pub fn drive(&self, law: usize, t: f64, x: f64, v: f64) -> f64 {
        self.t_b(t) - self.d.r[law] * self.l0(t, x, v)
    }

    /// N(t, x, v) = I_b L0 + M_b alpha T0.
    pub fn n_ind(&self, t: f64, x: f64, v: f64) -> f64 {
        self.p.I_b * self.l0(t, x, v) + self.p.M_b * self.d.alpha * self.t_b(t)
    }

    /// Amplitude of the sine in G_r.
    fn drive_amp(&self, law: usize) -> f64 {
        self.load.T1 + self.d.r[law] * self.load.W1
    }

    /// Sign of N just after t when moving with (x, v) (value, then the rates of the loads' part).
    fn n_sign_now(&self, t: f64, x: f64, v: f64) -> f64 {
        let n0 = self.n_ind(t, x, v);
        if n0 != 0.0 {
            return n0.signum();
        }
        let p = &self.p;
        let mut st = [0.0; 4];
        sin_taylor(self.load.w, t, &mut st);
        let b = p.M_b * self.d.alpha * self.load.T1 - p.I_b * self.load.W1;
        first_sign(&[p.I_b * p.K_b * self.d.alpha * v + b * st[1], b * st[2], b * st[3]])
    }

    /// The sliding law for direction `sgn` under a spline load of sign `n_sign`.
    fn sliding_law(&self, sgn: f64, n_sign: f64) -> usize {
        if sgn * n_sign > 0.0 { C } else { E }
    }

    fn omega_max(&self) -> f64 {
        let mut w = self.load.w;
        for law in [C, E] {
            w = w.max(self.d.omega_n(law)).max(self.d.c[law] / self.d.m[law]);
        }
        w
    }

    fn state_code(&self) -> u8 {
        match self.mode {
            Mode::Rest => REST,
            Mode::Held => HELD,
            Mode::Compression => COMPRESSION,
            Mode::Expansion => EXPANSION,
        }
    }

    /// The state of Table 1 now.
    pub fn state(&self) -> u8 {
        self.state_code()
    }

    fn push(&mut self, kind: RefKind, from: u8, to: u8, x: f64, v: f64) {
        self.events.push(RefEvent {
            t: self.t,
            kind,
            from,
            to,
            x,
            v,
        });
    }

    // ----- held phases -----

    /// G_r at (t, x, 0) and its sign just after t.
    fn held_sign_after(&self, law: usize, t: f64, x: f64) -> f64 {
        let g = self.drive(law, t, x, 0.0);
        if g != 0.0 {
            return g.signum();
        }
        let mut st = [0.0; 4];
        sin_taylor(self.load.w, t, &mut st);
        let b = self.drive_amp(law);
        first_sign(&[b * st[1], b * st[2], b * st[3]])
    }

    /// First time tau >= t (up to t_end) where s G_law(tau, x, 0) > 0 just after tau.
    fn next_signed(&self, s: f64, law: usize, x: f64, t: f64, t_end: f64) -> Option<f64> {
        if s * self.held_sign_after(law, t, x) > 0.0 {
            return Some(t);
        }
        let b = self.drive_amp(law);
        if b == 0.0 || self.load.w == 0.0 || t >= t_end {
            return None;
        }
        // h = -s G > 0 just after t (or = 0 there, then it is tested from the next cell on).
        let h = |tau: f64| -s * self.drive(law, tau, x, 0.0);
        let w = self.load.w;
        let dh = |tau: f64| -s * b * w * (w * tau).cos();
        let cell = 2.0 * PI / w / HELD_CELLS_PER_PERIOD;
        let mut lo = t;
        while lo < t_end {
            let n = ((t_end - lo) / cell).ceil().max(1.0) as usize;
            let found = first_down(&h, &dh, lo, t_end, n)?;
            if s * self.held_sign_after(law, found, x) > 0.0 {
                return Some(found);
            }
            // A tangency: G touched 0 and went back; search on after it.
            assert!(found > lo, "no progress in the held search at {lo}");
            lo = found;
        }
        None
    }

    /// First time >= t (up to t_end) at which both s G_c > 0 and s G_e > 0 just after it.
    fn first_both(&self, s: f64, x: f64, t_end: f64) -> Option<f64> {
        let mut t = self.t;
        for _ in 0..10_000 {
            let mut next = t;
            let mut ok = true;
            for law in [C, E] {
                if s * self.held_sign_after(law, t, x) <= 0.0 {
                    ok = false;
                    next = next.max(self.next_signed(s, law, x, t, t_end)?);
                }
            }
            if ok {
                return Some(t);
            }
            assert!(next > t, "held search does not progress at {t}");
            t = next;
        }
        panic!("held search: no convergence from {}", self.t);
    }

    /// The law and direction of the held test at (t, x, 0), or None for held (Gmin <= 0 <= Gmax).
    fn held_test(&self, t: f64, x: f64) -> Option<(f64, usize)> {
        let (gc, ge) = (self.drive(C, t, x, 0.0), self.drive(E, t, x, 0.0));
        if gc.min(ge) > 0.0 {
            Some((1.0, if gc <= ge { C } else { E }))
        } else if gc.max(ge) < 0.0 {
            Some((-1.0, if gc >= ge { C } else { E }))
        } else {
            None
        }
    }

    fn held_phase(&mut self, t_end: f64, out_times: &[f64], next_out: &mut usize) {
        let x = self.x();
        let allow_c = x < self.d.x_max;
        let allow_e = x > 0.0;
        let tc = if allow_c { self.first_both(1.0, x, t_end) } else { None };
        let te = if allow_e { self.first_both(-1.0, x, t_end) } else { None };
        let slip = match (tc, te) {
            (Some(a), Some(b)) => Some(if a <= b { (a, 1.0) } else { (b, -1.0) }),
            (Some(a), None) => Some((a, 1.0)),
            (None, Some(b)) => Some((b, -1.0)),
            (None, None) => None,
        };
        let t_stop = slip.map_or(t_end, |s| s.0);
        let code = self.state_code();
        while *next_out < out_times.len() && out_times[*next_out] <= t_stop {
            self.samples.push(RefSample {
                t: out_times[*next_out],
                x,
                v: 0.0,
                state: code,
            });
            *next_out += 1;
        }
        self.t = t_stop;
        let Some((ts, sgn)) = slip else { return };
        // The law of the held test just after ts: argmin (compression) or argmax (expansion) of
        // G at ts; at a tie, the one that keeps the sign longer is irrelevant (both equal).
        let (gc, ge) = (self.drive(C, ts, x, 0.0), self.drive(E, ts, x, 0.0));
        let law = if sgn > 0.0 {
            if gc <= ge { C } else { E }
        } else if gc >= ge {
            C
        } else {
            E
        };
        let kind = match self.mode {
            Mode::Rest => {
                if self
                    .events
                    .last()
                    .is_some_and(|e| e.t == ts && e.kind == RefKind::Return)
                {
                    RefKind::Reactivation
                } else {
                    RefKind::Activation
                }
            }
            _ => RefKind::Slip,
        };
        let to = if sgn > 0.0 { COMPRESSION } else { EXPANSION };
        self.push(kind, code, to, x, 0.0);
        self.start_sliding(sgn, law);
    }

    /// Enters a sliding mode in direction sgn with the onset law `law`, then applies the sliding
    /// law (a flank at once if the two disagree).
    fn start_sliding(&mut self, sgn: f64, law: usize) {
        self.mode = if sgn > 0.0 { Mode::Compression } else { Mode::Expansion };
        self.law = law;
        self.n_sign_after_flank = 0.0;
        if !self.p.screw {
            return;
        }
        let a = self.taylor();
        let ns = self.n_sign_of(&a);
        let rule = self.sliding_law(sgn, ns);
        // Equal drives (equal radii, or L0 = 0): both laws are the argmin/argmax, take the rule's.
        if rule != law && self.drive(C, self.t, self.x(), self.v) == self.drive(E, self.t, self.x(), self.v) {
            self.law = rule;
        } else if rule != law {
            self.onset_conflicts += 1;
            self.law = rule;
            let code = self.state_code();
            self.push(RefKind::Flank, code, code, self.x(), self.v);
            self.n_sign_after_flank = ns;
        }
    }

    // ----- sliding -----

    /// Taylor coefficients of x at the current (t, x, v) under the law in force.
    fn taylor(&self) -> [f64; ORDER + 1] {
        let law = self.law;
        let (m, c, k) = (self.d.m[law], self.d.c[law], self.d.k[law]);
        let mut st = [0.0; ORDER + 1];
        sin_taylor(self.load.w, self.t, &mut st);
        let b = self.drive_amp(law);
        let mut a = [0.0; ORDER + 1];
        a[0] = self.y;
        a[1] = self.v;
        a[2] = self.drive(law, self.t, self.x(), self.v) / (2.0 * m);
        for n in 1..ORDER - 1 {
            a[n + 2] = (b * st[n] - c * (n + 1) as f64 * a[n + 1] - k * a[n]) / (m * ((n + 1) * (n + 2)) as f64);
        }
        a
    }

    /// Taylor coefficients of N along the polynomial a from the current instant.
    fn n_coeffs(&self, a: &[f64; ORDER + 1]) -> [f64; ORDER + 1] {
        let p = &self.p;
        let al = self.d.alpha;
        let mut st = [0.0; ORDER + 1];
        sin_taylor(self.load.w, self.t, &mut st);
        let b = p.M_b * al * self.load.T1 - p.I_b * self.load.W1;
        let mut n = [0.0; ORDER + 1];
        n[0] = self.n_ind(self.t, self.x(), self.v);
        for kk in 1..=ORDER {
            let next = if kk < ORDER { a[kk + 1] } else { 0.0 };
            n[kk] = p.I_b * p.K_b * al * a[kk] + p.I_b * p.D_b * al * (kk + 1) as f64 * next + b * st[kk];
        }
        n
    }

    fn n_sign_of(&self, a: &[f64; ORDER + 1]) -> f64 {
        first_sign(&self.n_coeffs(a)[..6])
    }

    fn slide_step(&mut self, t_end: f64, out_times: &[f64], next_out: &mut usize) {
        let sgn = if self.mode == Mode::Compression { 1.0 } else { -1.0 };
        // The origin of y: the nearer stop.
        let x_now = self.x();
        let org = if self.d.x_max.is_finite() && x_now > 0.5 * self.d.x_max {
            self.d.x_max
        } else {
            0.0
        };
        if org != self.org {
            self.y = x_now - org;
            self.org = org;
        }
        let a = self.taylor();
        let mut hs = 1.0 / self.omega_max();
        for j in [ORDER - 1, ORDER] {
            if a[j] != 0.0 {
                hs = hs.min((TOL / a[j].abs()).powf(1.0 / j as f64));
            }
        }
        let last = hs >= t_end - self.t;
        let hs = hs.min(t_end - self.t);
        // Candidate events: (s, priority, kind).
        let mut best: Option<(f64, u8)> = None;
        let mut consider = |s: Option<f64>, id: u8| {
            if let Some(s) = s
                && best.is_none_or(|(b, _)| s < b)
            {
                best = Some((s, id));
            }
        };
        let av = &a;
        // 0: an impact (return or stroke end); 1: a turn; 2: a flank. Listed in priority order:
        // at equal s the first one found wins.
        if sgn < 0.0 {
            consider(
                first_down(&|s| org + poly(av, s), &|s| dpoly(av, s), 0.0, hs, SAMPLES),
                0,
            );
        } else if self.d.x_max.is_finite() {
            let room = self.d.x_max - org;
            consider(
                first_down(&|s| room - poly(av, s), &|s| -dpoly(av, s), 0.0, hs, SAMPLES),
                0,
            );
        }
        consider(
            first_down(&|s| sgn * dpoly(av, s), &|s| sgn * ddpoly(av, s), 0.0, hs, SAMPLES),
            1,
        );
        let mut n_sign = 0.0;
        if self.p.screw {
            let nc = self.n_coeffs(&a);
            n_sign = if self.n_sign_after_flank != 0.0 {
                self.n_sign_after_flank
            } else {
                first_sign(&nc[..6])
            };
            if n_sign != 0.0 {
                let nr = &nc;
                consider(
                    first_down(&|s| n_sign * poly(nr, s), &|s| n_sign * dpoly(nr, s), 0.0, hs, SAMPLES),
                    2,
                );
            }
        }
        let t0 = self.t;
        let (s_end, event) = match best {
            Some((s, id)) => (s, Some(id)),
            None => (hs, None),
        };
        let t_new = if event.is_none() && last { t_end } else { t0 + s_end };
        let code = self.state_code();
        while *next_out < out_times.len() && out_times[*next_out] <= t_new {
            let s = out_times[*next_out] - t0;
            self.samples.push(RefSample {
                t: out_times[*next_out],
                x: org + poly(av, s),
                v: dpoly(av, s),
                state: code,
            });
            *next_out += 1;
        }
        let (y_new, v_new) = (poly(av, s_end), dpoly(av, s_end));
        self.t = t_new;
        self.n_sign_after_flank = 0.0;
        match event {
            None => {
                self.y = y_new;
                self.v = v_new;
            }
            Some(0) if sgn < 0.0 => self.impact_return(v_new),
            Some(0) => self.impact_stroke(v_new),
            Some(1) => {
                self.y = y_new;
                self.v = 0.0;
                self.turn(sgn, code);
            }
            Some(_) => {
                self.y = y_new;
                self.v = v_new;
                let x_new = self.x();
                let new_sign = -n_sign;
                let law = self.sliding_law(sgn, new_sign);
                self.law = law;
                self.n_sign_after_flank = new_sign;
                self.push(RefKind::Flank, code, code, x_new, v_new);
            }
        }
    }

    fn turn(&mut self, sgn: f64, code: u8) {
        let (t, x) = (self.t, self.x());
        if self.p.screw {
            match self.held_test(t, x) {
                None => {
                    self.mode = Mode::Held;
                    self.push(RefKind::Stick, code, HELD, x, 0.0);
                    self.bounce_run = 0;
                }
                Some((dir, law)) => {
                    let to = if dir > 0.0 { COMPRESSION } else { EXPANSION };
                    self.push(RefKind::Turn, code, to, x, 0.0);
                    self.start_sliding(dir, law);
                }
            }
        } else {
            let s = self.held_sign_after(C, t, x);
            let dir = if s != 0.0 { s } else { -sgn };
            let to = if dir > 0.0 { COMPRESSION } else { EXPANSION };
            self.push(RefKind::Turn, code, to, x, 0.0);
            self.start_sliding(dir, C);
        }
    }

    /// x reached 0 with speed v_before < 0.
    fn impact_return(&mut self, v_before: f64) {
        self.org = 0.0;
        self.y = 0.0;
        let e = self.p.e_return;
        if e == 0.0 {
            self.v = 0.0;
            self.mode = Mode::Rest;
            self.bounce_run = 0;
            self.push(RefKind::Return, EXPANSION, REST, 0.0, v_before);
            return;
        }
        let v0 = -e * v_before;
        self.v = v0;
        self.push(RefKind::Bounce, EXPANSION, COMPRESSION, 0.0, v_before);
        self.bounce_run += 1;
        let ns = self.n_sign_now(self.t, 0.0, v0);
        let law = self.sliding_law(1.0, ns);
        self.mode = Mode::Compression;
        self.law = law;
        self.n_sign_after_flank = 0.0;
        if let Some((tail, q)) = self.zeno_tail(1.0, v0, e)
            && tail < self.zeno_threshold
        {
            self.zeno_end(tail, q, Mode::Rest);
            self.push(RefKind::Return, COMPRESSION, REST, 0.0, 0.0);
        }
    }

    /// A bounce sequence whose remaining flights sum to `tail` (ratio `q`): the time jumps to its
    /// accumulation point, where the tool comes to rest in `mode`.
    fn zeno_end(&mut self, tail: f64, q: f64, mode: Mode) {
        let t_last = self.t;
        self.t = t_last + tail;
        self.zeno.push(Zeno {
            t_last,
            t_inf: self.t,
            q,
            bounces: self.bounce_run,
        });
        self.bounce_run = 0;
        self.v = 0.0;
        self.mode = mode;
    }

    /// x reached x_max with speed v_before > 0.
    fn impact_stroke(&mut self, v_before: f64) {
        let xm = self.d.x_max;
        self.org = xm;
        self.y = 0.0;
        let e = self.p.e_stroke;
        if e == 0.0 {
            self.v = 0.0;
            self.mode = Mode::Held;
            self.bounce_run = 0;
            self.push(RefKind::StrokeEnd, COMPRESSION, HELD, xm, v_before);
            return;
        }
        let v0 = -e * v_before;
        self.v = v0;
        self.push(RefKind::StrokeEnd, COMPRESSION, EXPANSION, xm, v_before);
        self.bounce_run += 1;
        let ns = self.n_sign_now(self.t, xm, v0);
        self.law = self.sliding_law(-1.0, ns);
        self.mode = Mode::Expansion;
        self.n_sign_after_flank = 0.0;
        if let Some((tail, q)) = self.zeno_tail(-1.0, v0, e)
            && tail < self.zeno_threshold
        {
            self.zeno_end(tail, q, Mode::Held);
            self.push(RefKind::StrokeEnd, EXPANSION, HELD, xm, 0.0);
        }
    }

    /// The predicted remaining duration of a bounce sequence just after a bounce that left the
    /// stop at x with speed v0 in direction `away`, and the flight ratio q; None if the motion
    /// does not come back (no deceleration, a stick at the top, or q >= 1).
    fn zeno_tail(&self, away: f64, v0: f64, e: f64) -> Option<(f64, f64)> {
        let (t, x) = (self.t, self.x());
        let a_away = self.drive(self.law, t, x, v0) / self.d.m[self.law];
        if away * a_away >= 0.0 {
            return None;
        }
        // The back flight: the direction of the held test at the stop, under the sliding law
        // (which is the held test's law unless the onset conflicts, see the module doc).
        let (dir, law_back) = if self.p.screw {
            let (dir, _) = self.held_test(t, x)?;
            (dir, self.sliding_law(dir, self.n_sign_now(t, x, 0.0)))
        } else {
            (-away, C)
        };
        if dir != -away {
            return None;
        }
        let a_back = self.drive(law_back, t, x, 0.0) / self.d.m[law_back];
        if away * a_back >= 0.0 {
            return None;
        }
        let q = e * (a_back.abs() / a_away.abs()).sqrt();
        if q >= 1.0 {
            return None;
        }
        let tau = v0.abs() * (1.0 / a_away.abs() + 1.0 / (a_away.abs() * a_back.abs()).sqrt());
        Some((tau / (1.0 - q), q))
    }

    /// Runs from the current time to t_end, recording x, v and the state at each of `out_times`
    /// (sorted, within (t, t_end]).
    pub fn run(&mut self, t_end: f64, out_times: &[f64]) {
        let mut next_out = 0;
        while next_out < out_times.len() && out_times[next_out] <= self.t {
            next_out += 1;
        }
        while self.t < t_end {
            self.steps += 1;
            assert!(
                self.steps < 5_000_000,
                "screw reference does not progress at t = {}: mode {:?} x {:e} v {:e} last {:?}",
                self.t,
                self.mode,
                self.x(),
                self.v,
                self.events.last()
            );
            match self.mode {
                Mode::Rest | Mode::Held => self.held_phase(t_end, out_times, &mut next_out),
                Mode::Compression | Mode::Expansion => self.slide_step(t_end, out_times, &mut next_out),
            }
        }
        // Events at t_end itself (a held test due exactly then) are left to a later run.
        while next_out < out_times.len() {
            self.samples.push(RefSample {
                t: out_times[next_out],
                x: self.x(),
                v: self.v,
                state: self.state_code(),
            });
            next_out += 1;
        }
    }

    /// Counts of each event kind.
    pub fn count(&self, kind: RefKind) -> usize {
        self.events.iter().filter(|e| e.kind == kind).count()
    }
}
