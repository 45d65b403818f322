//! A small closed-loop master for the tests: a lumped BHA element above the tool, on a
//! torsional spring from an imposed top-drive speed and an axial spring from a hook moving down at
//! the rate of penetration, and a bit-rock law below (a rock spring under the bit, Stribeck
//! friction regularised at zero speed). It drives the packaged FMU through the `fmi` crate
//! (`fmu_host`) with a fixed communication step, explicitly: the BHA is advanced from what
//! the FMU gave back, the FMU from what the BHA stated. `python/closed_loop.py` is the same master
//! for FMPy users.

#![allow(dead_code)]

use crate::fmu_host::{Fmu, Host, OK, vr};

/// The drill string above the tool and the rock below it (the 2-DOF pendulum's string and bit
/// friction of Navarro-Lopez & Suarez, research/drillstring.md s.2.2, with the tool's lower part
/// as the bit's inertia; an axial string and rock spring sized for W_b of some 100 kN, where the
/// tool activates: T_e = r_i W_b + T_b of 13 to 18 kN m against T_a = 11.5 kN m).
#[derive(Clone, Copy, Debug)]
pub struct Drill {
    /// The BHA element right above the tool: inertia [kg m^2] and mass [kg].
    pub j: f64,
    pub m: f64,
    /// Torsional spring and damper from the top drive, which turns at `omega_td` [rad/s].
    pub k_t: f64,
    pub c_t: f64,
    pub omega_td: f64,
    /// Axial spring and damper from the hook, which moves down at `rop` from `u_h0` \[m\].
    pub k_a: f64,
    pub c_a: f64,
    pub rop: f64,
    pub u_h0: f64,
    /// The rock under the bit: W_b = max(0, k_r (U_b - rop t) + c_r (v_b - rop)) [N/m, N s/m].
    pub k_r: f64,
    pub c_r: f64,
    /// Bit friction T_b = W_b R_b mu(omega_b), mu = (mu_c + (mu_s - mu_c) e^{-gamma |w| / v_f})
    /// tanh(w / eps).
    pub r_b: f64,
    pub mu_c: f64,
    pub mu_s: f64,
    pub gamma: f64,
    pub v_f: f64,
    pub eps: f64,
    pub g: f64,
}

/// Table 2's lower part: M_b [kg].
const M_B: f64 = 1.11e4;
/// The weight on bit the loop starts from \[N\].
pub const W_0: f64 = 1e5;

impl Drill {
    /// The BHA element `m` kg (inertia in proportion to the pendulum's 471.97 - 60.8 kg m^2 for 5 t)
    /// over the tool, top drive at `omega_td`, starting in axial equilibrium with W_b = W_0.
    pub fn new(m: f64, omega_td: f64) -> Drill {
        let (k_a, k_r, w0, g) = (1e6, 5e7, W_0, 9.81);
        // Static: k_a (u - u_h) = (m + M_b) g - W_b and W_b = k_r U_b with U_b = u at rest.
        let u0 = w0 / k_r;
        Drill {
            j: (471.9698 - 60.8) * m / 5e3,
            m,
            k_t: 861.5336,
            c_t: 172.3067,
            omega_td,
            k_a,
            c_a: 2e4,
            rop: 5e-3,
            u_h0: u0 - ((m + M_B) * g - w0) / k_a,
            k_r,
            c_r: 1e5,
            r_b: 0.155575,
            mu_c: 0.5,
            mu_s: 0.8,
            gamma: 0.9,
            v_f: 1.0,
            // Regularised over 0.5 rad/s: the slope of the law at rest, W_b R_b mu_s / eps =
            // 2.5e4 N m s/rad, against I_b = 60.8 kg m^2 gives a time constant of 2.4 ms, twice the
            // longest step the tests take (the law is held over a step, an explicit coupling).
            eps: 0.5,
            g,
        }
    }

    /// W_b and T_b for the bit at (U_b, v_b, omega_b) at time t.
    pub fn bit_rock(&self, t: f64, u_b: f64, v_b: f64, omega_b: f64) -> (f64, f64) {
        let w_b = (self.k_r * (u_b - self.rop * t) + self.c_r * (v_b - self.rop)).max(0.0);
        let mu = (self.mu_c + (self.mu_s - self.mu_c) * (-self.gamma * omega_b.abs() / self.v_f).exp())
            * (omega_b / self.eps).tanh();
        (w_b, w_b * self.r_b * mu)
    }

    /// The string's torque and force on the BHA element at (phi, w, u, v): top-drive spring and
    /// damper, hook spring and damper, and the element's weight.
    pub fn string_loads(&self, t: f64, [phi, w, u, v]: [f64; 4]) -> (f64, f64) {
        let s_t = self.k_t * (self.omega_td * t - phi) + self.c_t * (self.omega_td - w);
        let s_a = self.m * self.g + self.k_a * (self.u_h0 + self.rop * t - u) + self.c_a * (self.rop - v);
        (s_t, s_a)
    }
}

/// What the master passes for the top's motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pass {
    /// Values only (FMPy's default): the FMU estimates velocity and acceleration.
    Values,
    /// Values and the BHA's velocity (order-1 input derivatives), as FMPy's
    /// `set_input_derivatives=True` does.
    Velocities,
    /// Values, and the BHA's velocity and acceleration as input derivatives of orders 1 and 2.
    Derivatives,
}

/// How the master uses what the FMU passes up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Couple {
    /// The textbook explicit coupling: the BHA's acceleration from T_top and F_top as read, and
    /// its velocity advanced by the trapezoidal rule (Heun: the mean of the accelerations at both
    /// ends of the step), so that the velocity it states next differs from the FMU's own
    /// extrapolation by O(h^2), as any master's own scheme does.
    Textbook,
    /// The interface inertia added to the BHA's own for its acceleration, (m + J) a = S - F0
    /// (S the string's loads, F0 = T_top0, F_top0), and its velocity advanced with the momentum
    /// the tool passed up, (m + J) dv = h (S - F_mean + J a) (F_mean = T_top_mean, F_top_mean):
    /// stable for any element mass, and what the tool passed beyond J a (a stop's impulse) is
    /// shared between the element and the tool's inertia J, which the FMU's next step hands back.
    Inertia,
    /// As `Inertia` for the acceleration, the velocity with the momentum passed up alone,
    /// m dv = h (S - F_mean): the momentum of element and tool together is exact to rounding,
    /// but a mismatch then grows by -J/m a step, stable only for m > J (a heavy element).
    Momentum,
}

/// A closed-loop run, sampled at every communication point.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// The bit's angular velocity at each communication point.
    pub omega_b: Vec<f64>,
    /// n_activations, n_turns, n_returns at the end.
    pub counts: [i32; 3],
    /// Sum over the steps of h T_top_mean and h F_top_mean, of h T_top (as read at the step's
    /// start), of h T_b and h W_b (as passed; held over each step), of h S_t and h S_a (the
    /// string's loads on the BHA as used).
    pub sum_t_top_mean: f64,
    pub sum_f_top_mean: f64,
    pub sum_t_top: f64,
    pub sum_t_b: f64,
    pub sum_w_b: f64,
    pub sum_s_t: f64,
    pub sum_s_a: f64,
    /// Angular and axial momentum of BHA element and lower part, at the start and the end.
    pub l0: [f64; 2],
    pub l1: [f64; 2],
    /// The lower part's angular and axial velocity at the start and the end.
    pub bit0: [f64; 2],
    pub bit1: [f64; 2],
}

/// Runs the loop for `t_end` s at step `h`; Err if a step is refused or the motion blows up.
pub fn run(
    fmu: &Fmu,
    params: &[(&str, f64)],
    drill: &Drill,
    pass: Pass,
    couple: Couple,
    h: f64,
    t_end: f64,
) -> Result<Trace, String> {
    let p = |name: &str, default: f64| params.iter().find(|(n, _)| *n == name).map_or(default, |x| x.1);
    let (i_b, m_b) = (p("I_b", 60.8), p("M_b", M_B));
    let host = Host::new(fmu, "closed-loop", false);
    // The BHA element and the lower part start together, at rest axially, turning with the drive,
    // the string wound up to the bit's torque.
    let u0 = drill.u_h0 + ((drill.m + m_b) * drill.g - W_0) / drill.k_a;
    let t_b_start = drill.bit_rock(0.0, u0, 0.0, drill.omega_td).1;
    let mut x = [-t_b_start / drill.k_t, drill.omega_td, u0, 0.0];
    let mut all = params.to_vec();
    all.extend([("omega_t_start", x[1]), ("v_t_start", x[3])]);
    let (w_b0, t_b0) = drill.bit_rock(0.0, u0, 0.0, x[1]);
    host.init(0.0, None, &all, &[x[0], x[2], w_b0, t_b0]);
    let names = [
        "omega_b",
        "Phi_b",
        "U_b",
        "v_b",
        "dPhi",
        "T_top",
        "F_top",
        "T_top0",
        "F_top0",
        "J_tt",
        "J_tu",
        "J_ut",
        "J_uu",
        "T_top_mean",
        "F_top_mean",
    ];
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let read = |host: &Host| -> [f64; 15] { host.get_real(&vrs).try_into().unwrap() };
    let mut tr = Trace::default();
    let n = (t_end / h).round() as usize;
    let mut o = read(&host);
    tr.l0 = [drill.j * x[1] + i_b * o[0], drill.m * x[3] + m_b * o[3]];
    tr.bit0 = [o[0], o[3]];
    let mut jq = [0.0; 4];
    for k in 0..n {
        let t = k as f64 * h;
        let (w_b, t_b) = drill.bit_rock(t, o[2], o[3], o[0]);
        tr.omega_b.push(o[0]);
        let (s_t, s_a) = drill.string_loads(t, x);
        let st = host.set_real(&[vr("Phi_t"), vr("U_t"), vr("W_b"), vr("T_b")], &[x[0], x[2], w_b, t_b]);
        if st != OK {
            return Err(format!("fmi2SetReal at t = {t}: {:?}", host.log.take()));
        }
        let (a_phi, a_u) = match couple {
            // The loads as read after the last step (before the new inputs), as a textbook master.
            Couple::Textbook => ((s_t - o[5]) / drill.j, (s_a - o[6]) / drill.m),
            Couple::Inertia | Couple::Momentum => {
                // (J_bha + J) a = S - (T_top0, F_top0), read with the new inputs in force.
                let q = read(&host);
                jq = [q[9], q[10], q[11], q[12]];
                let (a11, a12, a21, a22) = (drill.j + q[9], q[10], q[11], drill.m + q[12]);
                let (r1, r2) = (s_t - q[7], s_a - q[8]);
                let det = a11 * a22 - a12 * a21;
                ((r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det)
            }
        };
        if pass != Pass::Values {
            let orders = if pass == Pass::Derivatives { 2 } else { 1 };
            for (order, d) in [(1, [x[1], x[3]]), (2, [a_phi, a_u])].into_iter().take(orders) {
                assert_eq!(host.set_top_derivatives(order, d), OK);
            }
        }
        if host.do_step(t, h) != OK {
            return Err(format!("fmi2DoStep at t = {t}: {:?}", host.log.take()));
        }
        let prev = o;
        o = read(&host);
        tr.sum_t_top_mean += h * o[13];
        tr.sum_f_top_mean += h * o[14];
        tr.sum_t_top += h * prev[5];
        tr.sum_t_b += h * t_b;
        tr.sum_w_b += h * w_b;
        tr.sum_s_t += h * s_t;
        tr.sum_s_a += h * s_a;
        // Semi-implicit Euler for the BHA element.
        let (dw, dv) = match couple {
            Couple::Textbook => {
                // Heun: the accelerations at the end, from the predicted state and the loads read.
                let x_end = [x[0] + h * x[1], x[1] + h * a_phi, x[2] + h * x[3], x[3] + h * a_u];
                let (s_t1, s_a1) = drill.string_loads(t + h, x_end);
                let (a_phi1, a_u1) = ((s_t1 - o[5]) / drill.j, (s_a1 - o[6]) / drill.m);
                (h * (a_phi + a_phi1) / 2.0, h * (a_u + a_u1) / 2.0)
            }
            Couple::Momentum => (h * (s_t - o[13]) / drill.j, h * (s_a - o[14]) / drill.m),
            Couple::Inertia => {
                // (m + J) dv = h (S - F_mean + J a), the 2 x 2 system of torsion and axial.
                let r1 = h * (s_t - o[13] + jq[0] * a_phi + jq[1] * a_u);
                let r2 = h * (s_a - o[14] + jq[2] * a_phi + jq[3] * a_u);
                let (a11, a12, a21, a22) = (drill.j + jq[0], jq[1], jq[2], drill.m + jq[3]);
                let det = a11 * a22 - a12 * a21;
                ((r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det)
            }
        };
        x[1] += dw;
        x[3] += dv;
        x[0] += h * x[1];
        x[2] += h * x[3];
        if !x.iter().chain(o.iter()).all(|v| v.is_finite() && v.abs() < 1e9) {
            return Err(format!("the loop diverged at t = {t}: BHA {x:?}"));
        }
    }
    tr.l1 = [drill.j * x[1] + i_b * o[0], drill.m * x[3] + m_b * o[3]];
    tr.bit1 = [o[0], o[3]];
    let c = host.get_integer(&[vr("n_activations"), vr("n_turns"), vr("n_returns")]);
    tr.counts = [c[0], c[1], c[2]];
    Ok(tr)
}
