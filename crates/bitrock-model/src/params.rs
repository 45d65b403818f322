//! The parameters of both bit-rock laws, each declared once in [`param_table::parameters!`], and
//! their validation.
//!
//! Sources: law 0 is the bit friction of E.M. Navarro-López and D. Cortés, "Avoiding harmful
//! oscillations in a drillstring through dynamical analysis", J. Sound Vib. 307 (2007) 152-171
//! (their values: mu_cb, mu_sb, gamma_b, v_f, R_b, c_b); law 1 is the cutting and wear-flat law of
//! T. Richard, C. Germay and E. Detournay, "A simplified model to explore the root cause of
//! stick-slip vibrations in drilling systems with drag bits", J. Sound Vib. 305 (2007) 432-456,
//! with the dimensional set of U.J. Aarsnes (`ulfjakob/AxialTorsionalDrillString`,
//! `Coupled/parameters.m`).

pub use param_table::Parameter;
use std::f64::consts::PI;
use std::fmt;

/// The nominal rate of penetration V_0 = 30 m/h of the Aarsnes set [m/s].
pub const V_0: f64 = 30.0 / 3600.0;
/// The nominal top-drive speed Omega_0 = 30 rpm of the Aarsnes set [rad/s].
pub const OMEGA_0: f64 = 30.0 * 2.0 * PI / 60.0;
/// The largest number of blades accepted (the law needs 2 pi / n_blades well above rounding).
pub const MAX_BLADES: f64 = 1000.0;

param_table::parameters! {
    /// The parameters of the bit-rock interaction, named as in the sources. `law` selects the
    /// law: 0 Karnopp/Stribeck friction under a weight on bit (Navarro-López & Cortés 2007),
    /// 1 cutting + wear flat (Richard, Germay & Detournay 2007).
    pub struct Params;
    law [""] = 0.0, (Some(0.0), Some(1.0)),
        "Bit-rock law: 0 Karnopp/Stribeck friction (Navarro-Lopez & Cortes 2007), 1 cutting and wear flat (Richard, Germay & Detournay 2007)";
    c_b ["N.m.s/rad"] = 50.0, (Some(0.0), None), "Viscous damping of the bit c_b (law 0), >= 0";
    mu_cb [""] = 0.5, (Some(0.0), None), "Coulomb friction coefficient of the bit mu_cb (law 0), >= 0";
    mu_sb [""] = 0.8, (Some(0.0), None), "Static friction coefficient of the bit mu_sb (law 0), >= mu_cb";
    gamma_b [""] = 0.9, (Some(0.0), None), "Stribeck decay constant gamma_b (law 0), >= 0";
    v_f ["rad/s"] = 1.0, (Some(0.0), None), "Stribeck velocity v_f (law 0), > 0";
    R_b ["m"] = 0.155575, (Some(0.0), None), "Bit radius R_b (law 0, 12.25 in bit), > 0";
    W_ob ["N"] = 5e4, (Some(0.0), None), "Weight on bit W_ob at the start position (law 0), >= 0";
    k_rock ["N/m"] = 0.0, (Some(0.0), None), "Axial rock stiffness k_rock (law 0; 0: constant weight W_ob), >= 0";
    c_rock ["N.s/m"] = 0.0, (Some(0.0), None), "Axial rock damping c_rock (law 0; 0: no damping), >= 0";
    rop ["m/s"] = V_0, (Some(0.0), None), "Rate of penetration rop, the rock surface moving down (law 0), >= 0";
    omega_eps ["rad/s"] = 0.1, (Some(0.0), None),
        "Regularization speed of the sign: s(omega) = tanh(omega / omega_eps) (both laws), > 0";
    a ["m"] = 0.108, (Some(0.0), None), "Bit radius a (law 1), > 0";
    zeta [""] = 0.6, (Some(0.0), None), "Ratio of vertical to horizontal cutting force zeta (law 1), > 0";
    epsilon ["Pa"] = 60e6, (Some(0.0), None), "Intrinsic specific energy of the rock epsilon (law 1), >= 0";
    sigma ["Pa"] = 60e6, (Some(0.0), None), "Contact strength sigma (law 1), >= 0";
    l ["m"] = 11e-3, (Some(0.0), None), "Total wear-flat length l (law 1), >= 0";
    mu [""] = 0.6, (Some(0.0), None), "Friction coefficient of the wear flats mu (law 1), >= 0";
    gamma [""] = 1.0, (Some(0.0), None), "Bit constant gamma (law 1), >= 0";
    n_blades [""] = 4.0, (Some(1.0), Some(MAX_BLADES)), "Number of blades n (law 1), an integer >= 1";
    d0 ["m"] = 2.0 * PI * V_0 / OMEGA_0, (Some(0.0), None),
        "Depth of cut per revolution of the initial rock surface, a helix ending at the start position (law 1; default 2 pi V_0 / Omega_0 = 1/60 m), >= 0";
}

impl Default for Params {
    fn default() -> Self {
        Self::defaults()
    }
}

/// The law selected by [`Params::law`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Law {
    /// Karnopp/Stribeck bit friction under a rock-spring weight on bit (Navarro-López & Cortés).
    Karnopp,
    /// Cutting and wear-flat law of Richard, Germay & Detournay.
    Rgd,
}

/// A parameter set (or a start state) that has no physical meaning, with the parameter, its value
/// and the allowed range.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    pub name: &'static str,
    pub value: f64,
    pub allowed: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter {} = {} is invalid: allowed {}",
            self.name, self.value, self.allowed
        )
    }
}

impl std::error::Error for ParamError {}

fn err(name: &'static str, value: f64, allowed: &str) -> ParamError {
    ParamError {
        name,
        value,
        allowed: allowed.to_string(),
    }
}

impl Params {
    /// The law selected by `law` (valid parameters only; anything but 1 reads as law 0).
    pub fn law(&self) -> Law {
        if self.law == 1.0 { Law::Rgd } else { Law::Karnopp }
    }

    /// The number of blades n as an integer (valid parameters only).
    pub fn blades(&self) -> u32 {
        self.n_blades as u32
    }

    /// The blade pitch 2 pi / n \[rad\]: the angle between two blades.
    pub fn pitch(&self) -> f64 {
        2.0 * PI / self.n_blades
    }

    /// Checks that the set has physical meaning.
    ///
    /// Rejected: any non-finite value; `law` other than exactly 0 or 1; `n_blades` not an integer
    /// in [1, [`MAX_BLADES`]]; non-positive v_f, R_b, omega_eps, a, zeta; a negative value of any other
    /// parameter; mu_sb < mu_cb (a static coefficient below the Coulomb one, for which the
    /// stability limit of [`crate::min_omega_eps`] would not be the steepest slope); products of
    /// the laws that overflow.
    pub fn validate(&self) -> Result<Law, ParamError> {
        for name in Self::NAMES {
            let v = self.get(name).unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(err(name, v, "a finite number"));
            }
        }
        if self.law != 0.0 && self.law != 1.0 {
            return Err(err(
                "law",
                self.law,
                "exactly 0 (Karnopp/Stribeck) or 1 (Richard-Germay-Detournay)",
            ));
        }
        if !(self.n_blades >= 1.0 && self.n_blades <= MAX_BLADES && self.n_blades.fract() == 0.0) {
            return Err(err(
                "n_blades",
                self.n_blades,
                &format!("an integer in [1, {MAX_BLADES}]"),
            ));
        }
        for (name, v) in [
            ("v_f", self.v_f),
            ("R_b", self.R_b),
            ("omega_eps", self.omega_eps),
            ("a", self.a),
            ("zeta", self.zeta),
        ] {
            if v <= 0.0 {
                return Err(err(name, v, "> 0"));
            }
        }
        for name in Self::NAMES {
            let v = self.get(name).unwrap_or(f64::NAN);
            if v < 0.0 {
                return Err(err(name, v, ">= 0"));
            }
        }
        if self.mu_sb < self.mu_cb {
            return Err(err("mu_sb", self.mu_sb, &format!(">= mu_cb = {}", self.mu_cb)));
        }
        // Extreme but finite values can still overflow a product of a law: name the parameter
        // of the largest factor (a divisor counts by its inverse).
        let products: [&[(&'static str, bool)]; 6] = [
            &[("W_ob", false), ("R_b", false), ("mu_sb", false)],
            &[("c_b", false), ("omega_eps", true)],
            &[("W_ob", false), ("R_b", false), ("mu_sb", false), ("omega_eps", true)],
            &[("a", false), ("zeta", false), ("epsilon", false), ("n_blades", false)],
            &[
                ("a", false),
                ("a", false),
                ("epsilon", false),
                ("n_blades", false),
                ("omega_eps", true),
            ],
            &[
                ("a", false),
                ("a", false),
                ("l", false),
                ("sigma", false),
                ("mu", false),
                ("gamma", false),
                ("omega_eps", true),
            ],
        ];
        let factor = |&(name, inverse): &(&'static str, bool)| {
            let v = self.get(name).unwrap_or(f64::NAN);
            if inverse { 1.0 / v } else { v }
        };
        for factors in products {
            let product: f64 = factors.iter().map(factor).product();
            if !product.is_finite() {
                let &(name, _) = factors
                    .iter()
                    .max_by(|x, y| factor(x).total_cmp(&factor(y)))
                    .unwrap_or(&factors[0]);
                let value = self.get(name).unwrap_or(f64::NAN);
                return Err(err(name, value, "a magnitude for which the law's products stay finite"));
            }
        }
        Ok(self.law())
    }
}
