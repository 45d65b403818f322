//! Table 2 of the paper, its validation and the derived constants of Section 3.
//!
//! Each parameter is declared once, in [`param_table::parameters!`]'s invocation below: name (as in the paper),
//! unit, Table 2 value, range and description. The struct [`Params`], its name list, its getter
//! and setter by name, [`Params::table2`] and the declarations [`PARAMETERS`] (from which the
//! FMU's variable table takes its parameters) all come from it.

pub use param_table::Parameter;
use std::fmt;

/// The highest natural frequency sqrt(k / M_eq) of the activated tool accepted [rad/s] (Table 2:
/// 6.2 rad/s, Figure 9: 19.6 rad/s). The solver brackets events on cells of 1/16 of the free
/// period, so this bounds its work per simulated second (some 2.5e5 cells) for any parameters.
pub const MAX_OMEGA_N: f64 = 1e5;

param_table::parameters! {
    /// The physical parameters of the tool (Table 2) and gravity, named as in the paper.
    pub struct Params;
    M_b ["kg"] = 1.11e4, (Some(0.0), None), "Mass of the BHA below the tool M_b (Table 2), > 0";
    I_b ["kg.m2"] = 60.8, (Some(0.0), None), "Inertia of the BHA below the tool I_b (Table 2), > 0";
    K_b ["N/m"] = 9.5e5, (Some(0.0), None), "Axial spring stiffness K_b (Table 2), > 0";
    D_b ["N.s/m"] = 0.0, (Some(0.0), None), "Axial damping D_b (Table 2), >= 0";
    theta ["rad"] = std::f64::consts::FRAC_PI_4, (Some(0.0), Some(std::f64::consts::FRAC_PI_2)),
        "Lead angle of the helical spline theta (Table 2); atan(mu) < theta < pi/2 so that r_i > 0";
    P ["N"] = 1e5, (Some(0.0), None), "Static pre-load of the spring P (Eq 2, Table 2), >= 0";
    r_s ["m"] = 0.081, (Some(0.0), None), "Mean radius of the spline thread r_s (Table 2), > 0";
    mu [""] = 0.19, (Some(0.0), None), "Friction coefficient of the thread mu (Table 2), >= 0";
    g ["m/s2"] = 9.81, (Some(0.0), None), "Gravitational acceleration g, >= 0";
    friction_model [""] = 0.0, (Some(0.0), Some(1.0)),
        "Spline friction: 0 = the paper's (r_i = r_s tan(theta - atan(mu)) in compression and expansion, Eq 8), 1 = power screw (r_c = r_s tan(theta + atan(mu)) while the torque drives the spline, r_e = r_s tan(theta - atan(mu)) while the spring drives it back, and sticking in between; docs/physics.md)";
    stroke ["m"] = 0.0, (Some(0.0), None),
        "Stroke of the tool: the largest contraction dU before the spline meets its end stop [m]; 0 = unlimited (the paper)";
    e_stroke [""] = 0.0, (Some(0.0), Some(1.0)),
        "Coefficient of restitution at the end stop dU = stroke: 0 = plastic (the tool rides the stop), 1 = elastic";
    e_return [""] = 0.0, (Some(0.0), Some(1.0)),
        "Coefficient of restitution at the return stop dU = 0: 0 = plastic (the paper), 1 = elastic";
    energy [""] = 0.0, (Some(0.0), Some(1.0)),
        "Energy accounting: 1 = integrate the work of the top and the bit and the energy dissipated by the spline, the damper and the stops over the run (docs/physics.md); 0 = off (no cost)";
    I_t ["kg.m2"] = 0.0, (Some(0.0), None),
        "Inertia of the body that drives the top section (a drill string's lowest element), against which the stops resolve their impacts: the top's speed jumps with the lower part's [kg m2]; 0 = a top of infinite inertia, whose motion the inputs impose (the paper)";
    M_t ["kg"] = 0.0, (Some(0.0), None),
        "Mass of the body that drives the top section, against which the stops resolve their impacts axially [kg]; 0 = a top of infinite mass (the paper)";
}

impl Params {
    /// Table 2 of the paper, with g = 9.81 m/s^2.
    pub const fn table2() -> Self {
        Self::defaults()
    }
}

impl Default for Params {
    fn default() -> Self {
        Self::table2()
    }
}

/// A parameter set that has no physical meaning, with the parameter, its value and the allowed range.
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

/// Constants derived from [`Params`] (Section 2 and Eqs 4, 8, 9, 13).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Derived {
    /// Constraint constant alpha = r_s tan(theta) [m/rad] (Eq 1, Table 2's 0.081 m).
    pub alpha: f64,
    /// Friction angle phi_mu = atan(mu) \[rad\] (Eq 4).
    pub phi_mu: f64,
    /// Effective radius of the internal constraint r_i = r_s tan(theta - phi_mu) \[m\] (Eq 8).
    pub r_i: f64,
    /// Equivalent inertia M_eq = M_b alpha r_i + I_b [kg m^2] (Eq 9).
    pub M_eq: f64,
    /// Rotational damping of Eq (9): D_b alpha r_i [N m s/rad].
    pub c: f64,
    /// Rotational stiffness of Eq (9): K_b alpha r_i [N m/rad].
    pub k: f64,
    /// The damping and stiffness the oscillator of Eq (9) integrates: c and k plus the share of
    /// the rock's loads linear in the relative motion (their slopes, [`crate::Slopes`]; none
    /// from the parameters alone, so c and k) [N m s/rad, N m/rad]. T_i of Eq (12) and the
    /// damper's dissipation keep the tool's own c and k.
    pub c_eq: f64,
    pub k_eq: f64,
    /// Activation torque T_a = r_i (P + M_b g) [N m] (Eq 13).
    pub T_a: f64,
    /// Undamped natural frequency of the activated tool sqrt(k / M_eq) [rad/s].
    pub omega_n: f64,
    /// Damping ratio c / (2 sqrt(k M_eq)) [-].
    pub zeta: f64,
    /// The spline's effective radius while the torque drives it (compression with the load on
    /// its usual flank) \[m\]: r_s tan(theta + phi_mu) with the screw model, r_i with the paper's.
    pub r_c: f64,
    /// The spline's effective radius while the spring drives it back \[m\]: r_s tan(theta - phi_mu)
    /// in both models (the paper's r_i).
    pub r_e: f64,
    /// The deflection at the end stop, stroke / alpha \[rad\] (infinite for an unlimited stroke).
    pub x_max: f64,
    /// The screw friction model (`friction_model` = 1): r_c and r_e differ, the tool can stick.
    pub screw: bool,
}

impl Derived {
    /// The constants of Eq (9) with the spline's effective radius `r` in place of r_i: the law of
    /// one sliding phase (r_c or r_e in the screw model; r_i, the constants themselves, in the
    /// paper's). alpha, phi_mu, r_c, r_e and x_max do not change.
    #[allow(non_snake_case)]
    pub fn law(&self, p: &Params, r: f64) -> Derived {
        let M_eq = p.M_b * self.alpha * r + p.I_b;
        let c = p.D_b * self.alpha * r;
        let k = p.K_b * self.alpha * r;
        Derived {
            r_i: r,
            M_eq,
            c,
            k,
            c_eq: c,
            k_eq: k,
            T_a: r * (p.P + p.M_b * p.g),
            omega_n: (k / M_eq).sqrt(),
            zeta: c / (2.0 * (k * M_eq).sqrt()),
            ..*self
        }
    }
}

impl Params {
    /// Checks that the set has physical meaning and returns the derived constants.
    ///
    /// Rejected: any non-finite value; non-positive M_b, I_b, K_b, r_s; negative D_b, P, mu, g;
    /// theta outside (atan(mu), pi/2), where r_i = r_s tan(theta - phi_mu) would be <= 0 or alpha
    /// infinite; a natural frequency above [`MAX_OMEGA_N`].
    #[allow(non_snake_case)]
    pub fn validate(&self) -> Result<Derived, ParamError> {
        let err = |name: &'static str, value: f64, allowed: &str| ParamError {
            name,
            value,
            allowed: allowed.to_string(),
        };
        for name in Self::NAMES {
            let v = self.get(name).unwrap_or(f64::NAN);
            if !v.is_finite() {
                return Err(err(name, v, "a finite number"));
            }
        }
        for (name, v) in [
            ("M_b", self.M_b),
            ("I_b", self.I_b),
            ("K_b", self.K_b),
            ("r_s", self.r_s),
        ] {
            if v <= 0.0 {
                return Err(err(name, v, "> 0"));
            }
        }
        for (name, v) in [
            ("D_b", self.D_b),
            ("P", self.P),
            ("mu", self.mu),
            ("g", self.g),
            ("stroke", self.stroke),
            ("I_t", self.I_t),
            ("M_t", self.M_t),
        ] {
            if v < 0.0 {
                return Err(err(name, v, ">= 0"));
            }
        }
        for (name, v) in [("friction_model", self.friction_model), ("energy", self.energy)] {
            if v != 0.0 && v != 1.0 {
                return Err(err(name, v, "0 or 1"));
            }
        }
        for (name, v) in [("e_stroke", self.e_stroke), ("e_return", self.e_return)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(err(name, v, "in [0, 1]"));
            }
        }
        let screw = self.friction_model == 1.0;
        let phi_mu = self.mu.atan();
        if !(self.theta > phi_mu && self.theta < std::f64::consts::FRAC_PI_2) {
            return Err(err(
                "theta",
                self.theta,
                &format!("in (atan(mu), pi/2) = ({phi_mu}, {})", std::f64::consts::FRAC_PI_2),
            ));
        }
        if screw && self.theta + phi_mu >= std::f64::consts::FRAC_PI_2 {
            return Err(err(
                "theta",
                self.theta,
                &format!(
                    "below pi/2 - atan(mu) = {} with friction_model = 1, so that r_c = r_s tan(theta + atan(mu)) is finite",
                    std::f64::consts::FRAC_PI_2 - phi_mu
                ),
            ));
        }
        let alpha = self.r_s * self.theta.tan();
        let r_i = self.r_s * (self.theta - phi_mu).tan();
        let r_c = if screw {
            self.r_s * (self.theta + phi_mu).tan()
        } else {
            r_i
        };
        let x_max = if self.stroke > 0.0 {
            self.stroke / alpha
        } else {
            f64::INFINITY
        };
        let d = Derived {
            alpha,
            phi_mu,
            r_c,
            r_e: r_i,
            x_max,
            // With mu = 0 the two laws are one (r_c = r_e = alpha): the paper's model.
            screw: screw && r_c != r_i,
            ..Derived::default()
        }
        .law(self, r_i);
        if screw {
            // The compression law: its constants must be as sound as those of Eq (9).
            let c_law = d.law(self, r_c);
            if !(c_law.M_eq.is_finite() && c_law.k.is_finite() && c_law.c.is_finite() && c_law.T_a.is_finite()) {
                return Err(err(
                    "mu",
                    self.mu,
                    "a value for which r_c = r_s tan(theta + atan(mu)) gives finite constants",
                ));
            }
            if c_law.omega_n.is_nan() || c_law.omega_n > MAX_OMEGA_N {
                return Err(err(
                    "K_b",
                    self.K_b,
                    &format!(
                        "a value for which the natural frequency sqrt(K_b alpha r_c / (M_b alpha r_c + I_b)) stays <= {MAX_OMEGA_N:e} rad/s (here {:e} rad/s)",
                        c_law.omega_n
                    ),
                ));
            }
        }
        let (M_eq, c, k, T_a) = (d.M_eq, d.c, d.k, d.T_a);
        // Extreme but finite values can still overflow (or underflow) a product: name the
        // parameter whose term carries it.
        let magnitude = "a magnitude whose derived constants are finite and positive";
        let ar = alpha * r_i;
        if !(ar.is_finite() && ar > 0.0) {
            return Err(err("r_s", self.r_s, magnitude));
        }
        if !M_eq.is_finite() {
            let (name, v) = if self.M_b * ar >= self.I_b {
                ("M_b", self.M_b)
            } else {
                ("I_b", self.I_b)
            };
            return Err(err(name, v, magnitude));
        }
        if !(k.is_finite() && k > 0.0) {
            return Err(err("K_b", self.K_b, magnitude));
        }
        if !c.is_finite() {
            return Err(err("D_b", self.D_b, magnitude));
        }
        if !T_a.is_finite() {
            let (name, v) = if self.P >= self.M_b * self.g {
                ("P", self.P)
            } else {
                ("M_b", self.M_b)
            };
            return Err(err(name, v, magnitude));
        }
        if d.omega_n.is_nan() || d.omega_n > MAX_OMEGA_N {
            return Err(err(
                "K_b",
                self.K_b,
                &format!(
                    "a value for which the natural frequency sqrt(K_b alpha r_i / M_eq) stays <= {MAX_OMEGA_N:e} rad/s \
                     (here {:e} rad/s with M_b = {}, I_b = {})",
                    d.omega_n, self.M_b, self.I_b
                ),
            ));
        }
        Ok(d)
    }
}
