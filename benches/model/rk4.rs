//! The fixed-step RK4 baselines of the model bench (Section 4's method, with and without located
//! switches) and the independent reference integrator: Eq (16) written here, independently of
//! the model crate.

use super::*;

/// How a fixed-step RK4 run finds its switches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Locate {
    /// The paper's method: the state is checked once per step, at its end; a switch happens at a
    /// step boundary.
    StepEnd,
    /// The sign change of the event function inside a step is located by linear interpolation
    /// between the step's ends; the step is re-integrated to that instant and restarted there.
    Linear,
    /// As `Linear`, but the instant is the root of the event function along the RK4 sub-step
    /// itself (bisection to adjacent floats, each trial a fresh RK4 sub-step from the step start):
    /// event times as accurate as RK4's local error. Used as the independent reference.
    Root,
}

impl Locate {
    pub(crate) fn name(self) -> &'static str {
        match self {
            Self::StepEnd => "RK4, check per step (paper)",
            Self::Linear => "RK4, linear event interp.",
            Self::Root => "RK4, root on sub-step (ref.)",
        }
    }
}

/// Eq (16) under the loading of Section 4, with the constants of Eqs (8), (9) and (13) computed
/// here from Table 2 (not taken from the model crate).
///
/// With Phi_t = Omega_t t, U_t = V_t t, W_b = W_0 + W_1 sin(w t), T_b = T_0 + T_1 sin(w t):
/// T_e = r_i W_b + T_b (Eq 11; the top accelerations vanish) and, while activated,
/// Phi_b'' = Phi_t'' - (T_e - T_i) / M_eq with T_i = T_a + D_b alpha r_i dPhi_dot + K_b alpha r_i dPhi
/// (Eqs 12, 16). Non-activated, Phi_b = Phi_t (Eq 15).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rk4 {
    h: f64,
    locate: Locate,
    /// Integrate the relative coordinate (Eq 14: x = dPhi, x' = dPhi_dot) instead of the bottom's
    /// (Phi_b, omega_b) of Eq (16): the same equation, without the rounding of Phi_b ~ 15 rad.
    relative: bool,
    m_eq: f64,
    c: f64,
    k: f64,
    t_a: f64,
    /// T_e = te0 + te1 sin(w t).
    te0: f64,
    te1: f64,
    w: f64,
    omega_t: f64,
}

pub(crate) type State = [f64; 2];

impl Rk4 {
    pub(crate) fn new(p: &Params, loading: &HarmonicLoading, h: f64, locate: Locate, relative: bool) -> Self {
        let alpha = p.r_s * p.theta.tan();
        let r_i = p.r_s * (p.theta - p.mu.atan()).tan();
        Self {
            h,
            locate,
            relative,
            m_eq: p.M_b * alpha * r_i + p.I_b,
            c: p.D_b * alpha * r_i,
            k: p.K_b * alpha * r_i,
            t_a: r_i * (p.P + p.M_b * p.g),
            te0: r_i * loading.W_0 + loading.T_0,
            te1: r_i * loading.W_1 + loading.T_1,
            w: loading.omega,
            omega_t: loading.Omega_t,
        }
    }

    #[inline]
    pub(crate) fn te(&self, t: f64) -> f64 {
        self.te0 + self.te1 * (self.w * t).sin()
    }

    /// (dPhi, dPhi_dot) of a state at t.
    #[inline]
    pub(crate) fn rel(&self, t: f64, y: &State) -> (f64, f64) {
        if self.relative {
            (y[0], y[1])
        } else {
            (self.omega_t * t - y[0], self.omega_t - y[1])
        }
    }

    /// The state at rest (non-activated) at t.
    #[inline]
    pub(crate) fn rest(&self, t: f64) -> State {
        if self.relative {
            [0.0, 0.0]
        } else {
            [self.omega_t * t, self.omega_t]
        }
    }

    #[inline]
    pub(crate) fn f(&self, t: f64, y: &State, te: f64) -> State {
        let (x, v) = self.rel(t, y);
        let xdd = (te - self.t_a - self.c * v - self.k * x) / self.m_eq;
        // Phi_t'' = 0 for the paper's loading, so Phi_b'' = -dPhi''.
        if self.relative { [y[1], xdd] } else { [y[1], -xdd] }
    }

    /// One classical RK4 step of length h from (t, y), given T_e(t); returns y(t + h), T_e(t + h).
    #[inline]
    pub(crate) fn step(&self, t: f64, y: &State, h: f64, te_t: f64) -> (State, f64) {
        let te_m = self.te(t + 0.5 * h);
        let te_e = self.te(t + h);
        let k1 = self.f(t, y, te_t);
        let y2 = [y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]];
        let k2 = self.f(t + 0.5 * h, &y2, te_m);
        let y3 = [y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]];
        let k3 = self.f(t + 0.5 * h, &y3, te_m);
        let y4 = [y[0] + h * k3[0], y[1] + h * k3[1]];
        let k4 = self.f(t + h, &y4, te_e);
        (
            [
                y[0] + h / 6.0 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]),
                y[1] + h / 6.0 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]),
            ],
            te_e,
        )
    }

    /// The first float in (a, b] where g <= 0, given g(a) > 0 >= g(b).
    pub(crate) fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
        loop {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                return b;
            }
            if g(m) > 0.0 { a = m } else { b = m }
        }
    }

    /// Runs to n_out DT_OUT, recording Phi_b at every output time and the events.
    pub(crate) fn run(&self, n_out: usize, trace: &mut Trace) {
        trace.clear();
        let per_out = (DT_OUT / self.h).round() as usize;
        assert!(per_out >= 1 && (per_out as f64 * self.h - DT_OUT).abs() < 1e-12 * DT_OUT);
        let mut sim = Sim {
            active: false,
            dir: 1.0,
            y: self.rest(0.0),
            te: self.te(0.0),
        };
        let mut countdown = per_out;
        for n in 0..n_out * per_out {
            let t0 = n as f64 * self.h;
            let t1 = (n + 1) as f64 * self.h;
            match self.locate {
                Locate::StepEnd => self.step_end(&mut sim, t0, t1, &mut trace.events),
                Locate::Linear | Locate::Root => self.step_inside(&mut sim, t0, t1, &mut trace.events),
            }
            countdown -= 1;
            if countdown == 0 {
                countdown = per_out;
                let x = if sim.active { self.rel(t1, &sim.y).0 } else { 0.0 };
                trace.phi_b.push(self.omega_t * t1 - x);
            }
        }
    }

    pub(crate) fn activate(&self, sim: &mut Sim, t: f64, events: &mut Vec<(f64, Class)>) {
        sim.active = true;
        sim.dir = 1.0;
        sim.y = self.rest(t);
        events.push((t, Class::Activation));
    }

    /// The paper's method: one RK4 step, then the state is checked at the step's end.
    #[inline]
    pub(crate) fn step_end(&self, sim: &mut Sim, t0: f64, t1: f64, events: &mut Vec<(f64, Class)>) {
        if !sim.active && sim.te > self.t_a {
            self.activate(sim, t0, events);
        }
        if !sim.active {
            sim.te = self.te(t1);
            return;
        }
        let (y, te) = self.step(t0, &sim.y, t1 - t0, sim.te);
        sim.y = y;
        sim.te = te;
        let (x, v) = self.rel(t1, &sim.y);
        if x <= 0.0 {
            events.push((t1, Class::Return));
            sim.active = false;
            sim.y = self.rest(t1);
            if te > self.t_a {
                self.activate(sim, t1, events);
            }
        } else if sim.dir * v < 0.0 {
            events.push((t1, Class::Turn));
            sim.dir = -sim.dir;
        }
    }

    /// Events located inside the step (linear interpolation or root), restarted there.
    pub(crate) fn step_inside(&self, sim: &mut Sim, t0: f64, t1: f64, events: &mut Vec<(f64, Class)>) {
        let mut t = t0;
        let mut guard = 0;
        while t < t1 {
            guard += 1;
            assert!(guard < 1000, "RK4 baseline stuck at t = {t}");
            if !sim.active {
                if sim.te > self.t_a {
                    self.activate(sim, t, events);
                    continue;
                }
                let te1 = self.te(t1);
                if te1 > self.t_a {
                    let (g0, g1) = (self.t_a - sim.te, self.t_a - te1);
                    let ts = match self.locate {
                        Locate::Root => Self::bisect(|s| self.t_a - self.te(s), t, t1),
                        _ => (t + (t1 - t) * g0 / (g0 - g1)).clamp(t, t1),
                    };
                    t = ts;
                    sim.te = self.te(ts);
                    self.activate(sim, ts, events);
                } else {
                    t = t1;
                    sim.te = te1;
                }
                continue;
            }
            let h = t1 - t;
            let (y1, te1) = self.step(t, &sim.y, h, sim.te);
            let (x0, v0) = self.rel(t, &sim.y);
            let (x1, v1) = self.rel(t1, &y1);
            let turn = sim.dir * v1 < 0.0;
            let ret = x1 < 0.0;
            if !turn && !ret {
                sim.y = y1;
                sim.te = te1;
                t = t1;
                continue;
            }
            let (y_start, te_start, dir) = (sim.y, sim.te, sim.dir);
            let along = |s: f64| self.rel(s, &self.step(t, &y_start, s - t, te_start).0);
            let t_turn = if !turn {
                f64::INFINITY
            } else if dir * v0 <= 0.0 {
                t
            } else if self.locate == Locate::Root {
                Self::bisect(|s| dir * along(s).1, t, t1)
            } else {
                (t + h * v0 / (v0 - v1)).clamp(t, t1)
            };
            let t_ret = if !ret {
                f64::INFINITY
            } else if x0 <= 0.0 {
                t
            } else if self.locate == Locate::Root {
                Self::bisect(|s| along(s).0, t, t1)
            } else {
                (t + h * x0 / (x0 - x1)).clamp(t, t1)
            };
            let ts = t_turn.min(t_ret);
            if ts > t {
                let (y, te) = self.step(t, &sim.y, ts - t, sim.te);
                sim.y = y;
                sim.te = te;
            }
            t = ts;
            if t_turn <= t_ret {
                events.push((ts, Class::Turn));
                sim.dir = -sim.dir;
            } else {
                events.push((ts, Class::Return));
                sim.active = false;
                sim.y = self.rest(ts);
                if sim.te > self.t_a {
                    self.activate(sim, ts, events);
                }
            }
        }
    }
}

/// The running state of an RK4 baseline.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sim {
    active: bool,
    /// +1 compressing, -1 expanding.
    dir: f64,
    y: State,
    /// T_e at the current time.
    te: f64,
}
