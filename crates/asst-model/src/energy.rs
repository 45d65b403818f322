//! Energy accounting (docs/physics.md, "Energy"): the work the top and the bit do on the tool and
//! where it goes, integrated over the run when the parameter `energy` is 1.
//!
//! Newton for the lower part (Eqs 6, 7) with the constraint of Eq (1) gives, at every instant,
//!
//! ```text
//! P_top + P_bit + P_g = d/dt (E_kin + E_spring) + P_friction + P_damper
//! P_top = T_top Phi_t' + F_top U_t'           (the top section on the tool)
//! P_bit = -(T_b Phi_b' + W_b U_b')            (the rock on the bit)
//! P_g   = M_b g U_b'
//! E_kin = I_b Phi_b'^2 / 2 + M_b U_b'^2 / 2,  E_spring = P dU + K_b dU^2 / 2
//! P_friction = (T_top - alpha L) dPhi',       P_damper = D_b dU'^2
//! ```
//!
//! with L = P + K_b dU + D_b dU' + M_b g - W_b - M_b U_b'' the axial load on the spline. Sliding
//! with T_top = r L, the spline dissipates (r - alpha) L dPhi': the screw model's r_c > alpha
//! while the torque drives it and r_e < alpha while the load does make this >= 0; the paper's
//! r_i < alpha in compression makes it negative there (friction that does work). A stop that
//! changes dPhi' from v to v' takes (I_b + M_b alpha^2) (v^2 - v'^2) / 2 (the lower part's
//! kinetic energy relative to the top, the top's velocity continuous) and the top does the work
//! of its impulse, -(I_b Phi_t' + M_b alpha U_t') (v' - v).
//!
//! The powers are integrated by 8-point Gauss-Legendre quadrature on pieces of at most one
//! root-search cell (1/16 of the shortest period in play) between events, where the motion is
//! analytic: the rule errs by less than (pi/16)^16 / 16! relative, far below rounding. A piece
//! short against the motion, 2 omega_max h <= 0.1 (a step of a driving loop), takes 4 points: the
//! n-point rule errs by (n!)^4 / ((2n + 1) ((2n)!)^3) (omega h)^(2n) relative, 5.6e-10 (0.1)^8 =
//! 5.6e-18 for n = 4 (the powers are products of two motions, hence the 2 omega_max).

use crate::inputs::Signal;
use crate::segment::Segment;
use crate::tool::Tool;

/// The energy tallies since the start \[J\].
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Energy {
    /// Work of the top section on the tool.
    pub W_top: f64,
    /// Work of the rock's loads on the bit (negative while drilling).
    pub W_bit: f64,
    /// Work of gravity on the lower part.
    pub W_g: f64,
    /// Energy dissipated by the spline's friction.
    pub D_friction: f64,
    /// Energy dissipated by the axial damper D_b.
    pub D_damper: f64,
    /// Energy taken by the impacts at the stops.
    pub D_impact: f64,
    /// E_kin + E_spring at the start.
    pub E_start: f64,
}

/// The nodes and weights on [0, 1] of the N-point Gauss-Legendre rule whose nodes on [-1, 1] are
/// +-x[i] with weights w[i] (H = N / 2 of each).
const fn on_unit<const H: usize, const N: usize>(x: [f64; H], w: [f64; H]) -> [(f64, f64); N] {
    let mut out = [(0.0, 0.0); N];
    let mut i = 0;
    while i < H {
        out[2 * i] = (0.5 - 0.5 * x[i], 0.5 * w[i]);
        out[2 * i + 1] = (0.5 + 0.5 * x[i], 0.5 * w[i]);
        i += 1;
    }
    out
}

/// Nodes and weights of 8-point Gauss-Legendre quadrature on [0, 1].
const GL8: [(f64, f64); 8] = on_unit(
    [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ],
    [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ],
);

/// Nodes and weights of 4-point Gauss-Legendre quadrature on [0, 1].
const GL4: [(f64, f64); 4] = on_unit(
    [0.339_981_043_584_856_3, 0.861_136_311_594_052_6],
    [0.652_145_154_862_546_1, 0.347_854_845_137_453_9],
);

/// The largest 2 omega_max h for which a piece takes [`GL4`] (see the module documentation).
const GL4_REACH: f64 = 0.1;

/// The motion over a piece: sliding on a segment, or held at a fixed dPhi.
#[derive(Clone, Copy)]
pub(crate) enum Piece<'a> {
    Slide(&'a Segment),
    Held(f64),
}

impl Tool {
    /// E_kin + E_spring at the current time \[J\].
    pub fn stored_energy(&self) -> f64 {
        let tau = self.t - self.t_in;
        let [omega_t, v_t] = [self.inputs.Phi_t.eval(tau)[1], self.inputs.U_t.eval(tau)[1]];
        self.stored_energy_with(omega_t, v_t, self.x, self.v)
    }

    pub(crate) fn stored_energy_with(&self, omega_t: f64, v_t: f64, x: f64, v: f64) -> f64 {
        let (p, a) = (&self.p, self.d.alpha);
        let (omega_b, v_b) = (omega_t - v, v_t - a * v);
        let du = a * x;
        0.5 * p.I_b * omega_b * omega_b + 0.5 * p.M_b * v_b * v_b + p.P * du + 0.5 * p.K_b * du * du
    }

    /// The energy tallies since the start (zero unless `energy` = 1).
    pub fn energy(&self) -> Energy {
        self.energy
    }

    #[inline(always)]
    pub(crate) fn accounting(&self) -> bool {
        self.p.energy == 1.0
    }

    /// Starts the tallies: the stored energy now.
    pub(crate) fn start_energy(&mut self) {
        if self.accounting() {
            self.energy = Energy {
                E_start: self.stored_energy(),
                ..Energy::default()
            };
        }
    }

    /// A jump of the top's velocity (new inputs that correct it): the top does the work of the
    /// change of the kinetic energy it imposes.
    pub(crate) fn tally_top_jump(&mut self, stored_before: f64) {
        self.energy.W_top += self.stored_energy() - stored_before;
    }

    /// An impact that changes dPhi' from `v` to `v_after` at tau, the top's speeds jumping by
    /// `jump` ([`Tool::top_jump`], the top's velocities at tau still those before it).
    ///
    /// The stop's impulse acts on dPhi alone, so the momenta conjugate to the top's coordinates,
    /// I_t omega_t + I_b omega_b and M_t v_t + M_b v_b, are kept: the two bodies lose the kinetic
    /// energy of their relative motion, mu (v^2 - v_after^2) / 2 with the reduced inertia
    /// mu = I_t I_b / (I_t + I_b) + alpha^2 M_t M_b / (M_t + M_b) (I_b + alpha^2 M_b for a top
    /// of infinite inertia), and the top does the work it loses as kinetic energy,
    /// -(I_t omega_t d_omega + I_t d_omega^2 / 2) - (M_t v_t d_v + M_t d_v^2 / 2).
    pub(crate) fn tally_impact(&mut self, tau: f64, v: f64, v_after: f64, jump: [f64; 2]) {
        if !self.accounting() {
            return;
        }
        let (p, a) = (&self.p, self.d.alpha);
        let [omega_t, v_t] = [self.inputs.Phi_t.eval(tau)[1], self.inputs.U_t.eval(tau)[1]];
        if p.I_t == 0.0 && p.M_t == 0.0 {
            let m = p.I_b + p.M_b * a * a;
            self.energy.D_impact += 0.5 * m * (v * v - v_after * v_after);
            self.energy.W_top -= (p.I_b * omega_t + p.M_b * a * v_t) * (v_after - v);
            return;
        }
        let [mu_t, mu_u] = self.reduced_inertia();
        let dv = v_after - v;
        self.energy.D_impact += 0.5 * (mu_t + a * a * mu_u) * (v * v - v_after * v_after);
        self.energy.W_top -= mu_t * dv * (omega_t + 0.5 * jump[0]) + a * mu_u * dv * (v_t + 0.5 * jump[1]);
    }

    /// Integrates the powers over (tau_a, tau_b) of one piece of motion (nothing without
    /// accounting: the test is inlined into the solver, the work is not), and with the rock's
    /// slopes the loads ([`Tool::take_load_integrals`]).
    #[inline(always)]
    pub(crate) fn tally(&mut self, tau_a: f64, tau_b: f64, piece: Piece<'_>) {
        if self.rock_on && tau_b > tau_a {
            self.integrate_loads(tau_a, tau_b, piece);
        }
        if self.accounting() && tau_b > tau_a {
            self.integrate(tau_a, tau_b, piece);
        }
    }

    /// Adds int W_b and int T_b over one piece of motion to the tallies of the loads: the free
    /// parts' integrals less k int (x - x(0)) + c int (x' - x'(0)) ([`crate::rock`]). Sliding, int x follows from
    /// Eq (9) integrated over the piece, M_eq [x'] + c_eq [x] + k_eq int x = int F, exact (x is
    /// continuous, x' too inside a piece; k_eq > 0).
    #[inline(never)]
    fn integrate_loads(&mut self, tau_a: f64, tau_b: f64, piece: Piece<'_>) {
        let (int_x, dx) = match piece {
            Piece::Held(x) => (x * (tau_b - tau_a), 0.0),
            Piece::Slide(seg) => {
                let (a, b) = (self.eval_segment(seg, tau_a), self.eval_segment(seg, tau_b));
                let d = &self.d;
                let int_f = self.forcing.integral(tau_a, tau_b);
                let dx = b[0] - a[0];
                ((int_f - d.M_eq * (b[1] - a[1]) - d.c_eq * dx) / d.k_eq, dx)
            }
        };
        let [x0, v0] = self.rock_anchor;
        let span = tau_b - tau_a;
        for (i, s) in [self.inputs.W_b, self.inputs.T_b].iter().enumerate() {
            let relative = self.rel.k[i] * (int_x - x0 * span) + self.rel.c[i] * (dx - v0 * span);
            self.load_integrals[i] += s.integral(tau_a, tau_b) - relative;
        }
    }

    #[inline(never)]
    fn integrate(&mut self, tau_a: f64, tau_b: f64, piece: Piece<'_>) {
        let n = ((tau_b - tau_a) / self.cell).ceil().max(1.0);
        let h = (tau_b - tau_a) / n;
        let rule: &[(f64, f64)] = if 2.0 * self.omega_max * h <= GL4_REACH {
            &GL4
        } else {
            &GL8
        };
        let mut sum = [0.0; 6];
        for i in 0..n as usize {
            let a = tau_a + i as f64 * h;
            for &(s, w) in rule {
                let tau = a + s * h;
                let x = match piece {
                    Piece::Slide(seg) => self.eval_segment(seg, tau),
                    Piece::Held(x) => [x, 0.0, 0.0, 0.0],
                };
                for (acc, p) in sum.iter_mut().zip(self.powers(tau, x)) {
                    *acc += w * h * p;
                }
            }
        }
        let e = &mut self.energy;
        e.W_top += sum[0];
        e.W_bit += sum[1];
        e.W_g += sum[2];
        e.D_friction += sum[3];
        e.D_damper += sum[4];
    }

    /// [P_top, P_bit, P_g, P_friction, P_damper] at tau for the motion x = [dPhi, dPhi', dPhi'', _].
    pub(crate) fn powers(&self, tau: f64, x: [f64; 4]) -> [f64; 5] {
        let (p, a) = (&self.p, self.d.alpha);
        let at = |s: &Signal| s.eval_with(tau, &self.trig);
        let ([_, omega_t, acc_t], [_, v_t, a_t]) = (at(&self.inputs.Phi_t), at(&self.inputs.U_t));
        let (w_b, t_b) = self.loads_at(tau, x);
        let (w_b, t_b) = (w_b[0], t_b[0]);
        let [dphi, v, acc, _] = x;
        let (omega_b, v_b) = (omega_t - v, v_t - a * v);
        let (ddphi_b, ddu_b) = (acc_t - acc, a_t - a * acc);
        // Eqs (7) and (6): the loads the top passes down.
        let t_top = p.I_b * ddphi_b + t_b;
        let f_top = p.M_b * ddu_b - p.M_b * p.g + w_b;
        let load = p.P + p.K_b * a * dphi + p.D_b * a * v + p.M_b * p.g - w_b - p.M_b * ddu_b;
        let du_dot = a * v;
        [
            t_top * omega_t + f_top * v_t,
            -(t_b * omega_b + w_b * v_b),
            p.M_b * p.g * v_b,
            (t_top - a * load) * v,
            p.D_b * du_dot * du_dot,
        ]
    }
}
