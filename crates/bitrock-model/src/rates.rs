//! The time derivatives of the loads of [`BitRock::loads`] along a motion of the bit: the chain
//! rule through the partial derivatives of each law, with the explicit time of law 0's rock
//! surface (it moves down at rop).

use crate::{Bit, BitRock, karnopp, rgd, sign};

/// The rates [per second] of the loads and of dT_b/domega ([`BitRock::dT_b_domega`]) at an
/// instant, for a bit moving at a given rate.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoadRates {
    /// dW_b/dt [N/s].
    pub W_b: f64,
    /// dT_b/dt [N m/s].
    pub T_b: f64,
    /// dd/dt, the depth of cut per revolution [m/s] (0 for law 0).
    pub d: f64,
    /// d/dt dT_b/domega [N m/rad].
    pub dT_b_domega: f64,
    /// The bit's motion's rates the loads' rates are along [rad/s, rad/s^2, m/s, m/s^2].
    pub bit: Bit,
}

/// The side of omega = 0 the bit is on just after now: the sign of omega, or of its rate at 0.
fn side(omega: f64, omega_rate: f64) -> f64 {
    let towards = if omega != 0.0 { omega } else { omega_rate };
    if towards > 0.0 {
        1.0
    } else if towards < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[allow(non_snake_case)]
impl BitRock {
    /// The rates of the loads at time t for the bit at `bit` moving at `rate` (its fields the
    /// time derivatives of those of `bit`: Phi', omega', U', v'), just after t (where a law has
    /// a kink, the side the motion goes to). Pure, as [`BitRock::loads`].
    ///
    /// Law 0: W_b = max(0, c) with the contact force c = W_ob + k_rock (U - U_0 - rop (t - t_0)) +
    /// c_rock (v - rop), so W_b' = k_rock (U' - rop) + c_rock v' in contact; T_b = c_b omega + W_b
    /// R_b mu_b s gives T_b' = dT_b/domega omega' + dT_b/dW_b W_b', and dT_b/domega = c_b + W_b
    /// [`karnopp::friction_slope`] the rate friction_slope W_b' + d^2T_b/domega^2 omega'. Law 1,
    /// on bottom (d > 0; off bottom every load is 0, and at d = 0 the wear flat's contact jumps):
    /// d' from the rock surface ([`crate::Surface::depth_rate`]), W_b' = a zeta epsilon d',
    /// T_b = (T_c + T_f) s with T_c' = a^2 epsilon d' / 2, and dT_b/domega = (T_c + T_f) s'.
    pub fn rates(&self, t: f64, bit: &Bit, rate: &Bit) -> LoadRates {
        let p = self.params();
        let e = p.omega_eps;
        match self.surface() {
            None => {
                let c = karnopp::contact_force(p, self.t0, self.U_0, t, bit);
                let c_rate = p.k_rock * (rate.U - p.rop) + p.c_rock * rate.v;
                let W_b = c.max(0.0);
                let W_rate = if c > 0.0 || (c == 0.0 && c_rate > 0.0) {
                    c_rate
                } else {
                    0.0
                };
                let sigma = side(bit.omega, rate.omega);
                LoadRates {
                    bit: *rate,
                    W_b: W_rate,
                    T_b: karnopp::dT_b_domega(p, W_b, bit.omega) * rate.omega
                        + karnopp::dT_b_dW_b(p, bit.omega) * W_rate,
                    d: 0.0,
                    dT_b_domega: karnopp::friction_slope(p, bit.omega) * W_rate
                        + karnopp::ddT_b_domega2(p, W_b, bit.omega, sigma) * rate.omega,
                }
            }
            Some(surface) => {
                let (d, _) = surface.depth(bit.Phi, bit.U);
                let d_rate = surface.depth_rate(bit.Phi, bit.U, rate.Phi, rate.U);
                if d <= 0.0 {
                    return LoadRates {
                        d: d_rate,
                        bit: *rate,
                        ..LoadRates::default()
                    };
                }
                let (_, T_c) = rgd::cutting(p, d);
                let (_, T_f) = rgd::wear_flat(p, d);
                let T_c_rate = 0.5 * p.a * p.a * p.epsilon * d_rate;
                let (s, ds, dds) = (sign::s(bit.omega, e), sign::ds(bit.omega, e), sign::dds(bit.omega, e));
                LoadRates {
                    bit: *rate,
                    W_b: p.a * p.zeta * p.epsilon * d_rate,
                    T_b: T_c_rate * s + (T_c + T_f) * ds * rate.omega,
                    d: d_rate,
                    dT_b_domega: T_c_rate * ds + (T_c + T_f) * dds * rate.omega,
                }
            }
        }
    }
}
