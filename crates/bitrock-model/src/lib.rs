//! The bit-rock interaction below the anti stick-slip tool: pure physics, no FFI, no FMI words.
//!
//! Inputs: the bit's motion [`Bit`] (angle Phi, speed omega, axial position U positive downward,
//! velocity v). Outputs: the loads the rock exerts on the bit, [`Loads`]: the weight on bit W_b
//! (pushing the bit up) and the torque on bit T_b (resisting forward rotation). The law is
//! evaluated at instants ([`BitRock::loads`], pure) and keeps a state only where the physics needs
//! history ([`BitRock::accept`] at the communication points).
//!
//! * [`params`]: every parameter declared once, validation, [`ParamError`].
//! * [`sign`]: the regularized sign s(omega) = tanh(omega / omega_eps) of both laws.
//! * [`karnopp`]: law 0, Karnopp/Stribeck bit friction of Navarro-López & Cortés (J. Sound Vib.
//!   307, 2007) under a weight on bit from an axial rock spring and damper.
//! * [`rgd`]: law 1, cutting + wear flat of Richard, Germay & Detournay (J. Sound Vib. 305, 2007).
//! * [`surface`]: law 1's rock surface, the bit's axial-position history indexed by bit angle.
//! * [`rates`]: the time derivatives of the loads along a motion of the bit ([`LoadRates`]).
//! * this file: [`BitRock`], the state and its serialization, and [`min_omega_eps`], the
//!   stability limit of the regularization against the communication step.
#![forbid(unsafe_code)]
#![allow(non_snake_case)]

pub mod karnopp;
pub mod params;
pub mod rates;
pub mod rgd;
pub mod sign;
pub mod surface;

pub use params::{Law, PARAMETERS, ParamError, Parameter, Params};
pub use rates::LoadRates;
pub use surface::Surface;

/// The bit's motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bit {
    /// Angle \[rad\], cumulative (not wrapped).
    pub Phi: f64,
    /// Angular speed [rad/s].
    pub omega: f64,
    /// Axial position \[m\], positive downward.
    pub U: f64,
    /// Axial velocity [m/s], positive downward.
    pub v: f64,
}

/// The loads of the rock on the bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Loads {
    /// Weight on bit \[N\], pushing the bit up.
    pub W_b: f64,
    /// Torque on bit [N m], resisting forward rotation.
    pub T_b: f64,
    /// Depth of cut per revolution \[m\] (law 1; 0 for law 0). Signed: negative off bottom, where
    /// the bit is -d / n above the rock the previous blade left.
    pub d: f64,
}

/// The partial derivatives of the loads with respect to the bit's motion (Phi, omega, U, v), at
/// fixed state: the loads near the bit's motion as a linear law, which a model of the bit's
/// motion can integrate implicitly over a step (the ASST's slope inputs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derivatives {
    /// dW_b/dPhi [N/rad] (law 1: the depth of cut grows as the bit turns ahead of the surface).
    pub dW_b_dPhi: f64,
    /// dW_b/domega [N s/rad]: 0 for both laws.
    pub dW_b_domega: f64,
    /// dW_b/dU [N/m].
    pub dW_b_dU: f64,
    /// dW_b/dv [N s/m].
    pub dW_b_dv: f64,
    /// dT_b/dPhi [N m/rad].
    pub dT_b_dPhi: f64,
    /// dT_b/domega [N m s/rad].
    pub dT_b_domega: f64,
    /// dT_b/dU \[N\].
    pub dT_b_dU: f64,
    /// dT_b/dv [N s].
    pub dT_b_dv: f64,
}

/// The number of scalars of [`BitRock::parts`]: t_0, Phi_0, U_0.
pub const N_SCALARS: usize = 3;

/// The bit-rock interaction and its state: the start (t_0, Phi_0, U_0; law 0's rock spring is
/// measured from it) and, for law 1, the rock surface.
#[derive(Clone, Debug)]
pub struct BitRock {
    p: Params,
    law: Law,
    t0: f64,
    Phi_0: f64,
    U_0: f64,
    /// Law 1 only.
    surface: Option<Surface>,
}

impl BitRock {
    /// Validates p (ParamError naming the parameter and value) and starts with the bit at `bit` at
    /// time t0. A non-finite t0, Phi or U is refused under the name `t0`, `Phi` or `U`.
    pub fn new(p: &Params, t0: f64, bit: Bit) -> Result<Self, ParamError> {
        let law = p.validate()?;
        for (name, value) in [("t0", t0), ("Phi", bit.Phi), ("U", bit.U)] {
            if !value.is_finite() {
                return Err(ParamError {
                    name,
                    value,
                    allowed: "a finite start value".into(),
                });
            }
        }
        let surface = (law == Law::Rgd).then(|| Surface::new(p.n_blades, p.d0, bit.Phi, bit.U));
        Ok(Self {
            p: *p,
            law,
            t0,
            Phi_0: bit.Phi,
            U_0: bit.U,
            surface,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.p
    }

    /// The law in use.
    pub fn law(&self) -> Law {
        self.law
    }

    /// Law 1's rock surface (None for law 0).
    pub fn surface(&self) -> Option<&Surface> {
        self.surface.as_ref()
    }

    /// The loads for the bit at `bit` at time t (pure: no change of state).
    pub fn loads(&self, t: f64, bit: &Bit) -> Loads {
        let p = &self.p;
        match &self.surface {
            None => {
                let W_b = karnopp::W_b(p, self.t0, self.U_0, t, bit);
                Loads {
                    W_b,
                    T_b: karnopp::T_b(p, W_b, bit.omega),
                    d: 0.0,
                }
            }
            Some(surface) => {
                let (d, _) = surface.depth(bit.Phi, bit.U);
                let (W_b, T_b) = rgd::loads(p, d, bit.omega);
                Loads { W_b, T_b, d }
            }
        }
    }

    /// The partial derivatives of the loads at `bit` at time t. At the contact switch (law 0:
    /// W_b = 0; law 1: d = 0, where W_f jumps) the values are those off bottom (zero). Law 1's
    /// angle derivatives are those of the bit turning ahead ([`Surface::depth_slopes`]).
    pub fn derivatives(&self, t: f64, bit: &Bit) -> Derivatives {
        let p = &self.p;
        match &self.surface {
            None => {
                let on = karnopp::contact_force(p, self.t0, self.U_0, t, bit) > 0.0;
                let (dW_b_dU, dW_b_dv) = if on { (p.k_rock, p.c_rock) } else { (0.0, 0.0) };
                let W_b = karnopp::W_b(p, self.t0, self.U_0, t, bit);
                let dT_dW = karnopp::dT_b_dW_b(p, bit.omega);
                Derivatives {
                    dW_b_dPhi: 0.0,
                    dW_b_domega: 0.0,
                    dW_b_dU,
                    dW_b_dv,
                    dT_b_dPhi: 0.0,
                    dT_b_domega: karnopp::dT_b_domega(p, W_b, bit.omega),
                    dT_b_dU: dT_dW * dW_b_dU,
                    dT_b_dv: dT_dW * dW_b_dv,
                }
            }
            Some(surface) => {
                let (d, _) = surface.depth(bit.Phi, bit.U);
                let (dd_dPhi, dd_dU) = surface.depth_slopes(bit.Phi, bit.U);
                let on = d > 0.0;
                let s = sign::s(bit.omega, p.omega_eps);
                // W_c = a zeta epsilon d and T_c = a^2 epsilon d s / 2 follow the depth of cut;
                // the wear flat's contact is constant on bottom.
                let (w, t) = (p.a * p.zeta * p.epsilon, 0.5 * p.a * p.a * p.epsilon * s);
                let on_bottom = |x: f64| if on { x } else { 0.0 };
                Derivatives {
                    dW_b_dPhi: on_bottom(w * dd_dPhi),
                    dW_b_domega: 0.0,
                    dW_b_dU: on_bottom(w * dd_dU),
                    dW_b_dv: 0.0,
                    dT_b_dPhi: on_bottom(t * dd_dPhi),
                    dT_b_domega: rgd::dT_b_domega(p, d, bit.omega),
                    dT_b_dU: on_bottom(t * dd_dU),
                    dT_b_dv: 0.0,
                }
            }
        }
    }

    /// dT_b/domega at the bit's motion [N m s/rad].
    pub fn dT_b_domega(&self, t: f64, bit: &Bit) -> f64 {
        self.derivatives(t, bit).dT_b_domega
    }

    /// dW_b/dU at the bit's motion [N/m].
    pub fn dW_b_dU(&self, t: f64, bit: &Bit) -> f64 {
        self.derivatives(t, bit).dW_b_dU
    }

    /// dW_b/dv at the bit's motion [N s/m].
    pub fn dW_b_dv(&self, t: f64, bit: &Bit) -> f64 {
        self.derivatives(t, bit).dW_b_dv
    }

    /// Accepts the bit's motion at communication point t (after a step): the RGD rock surface
    /// grows where the bit turned beyond the largest angle reached (see [`surface`]); law 0 keeps
    /// no history. A non-finite motion is ignored.
    pub fn accept(&mut self, t: f64, bit: &Bit) {
        let _ = t;
        if let Some(surface) = &mut self.surface {
            surface.accept(bit.Phi, bit.U);
        }
    }

    /// The state for serialization: scalars [t_0, Phi_0, U_0] + the rock surface points (Phi_k,
    /// S_k) (empty for law 0).
    pub fn parts(&self) -> (Vec<f64>, Vec<(f64, f64)>) {
        let history = self.surface.as_ref().map(|s| s.points().collect()).unwrap_or_default();
        (vec![self.t0, self.Phi_0, self.U_0], history)
    }

    /// The state back from [`BitRock::parts`] under the parameters p. Refuses invalid parameters,
    /// a wrong number of scalars, non-finite values, a history for law 0, and for law 1 an empty,
    /// unsorted, unpruned or oversized history, with a message.
    pub fn from_parts(p: &Params, scalars: &[f64], history: &[(f64, f64)]) -> Result<Self, String> {
        let law = p.validate().map_err(|e| e.to_string())?;
        let &[t0, Phi_0, U_0] = scalars else {
            return Err(format!(
                "{} scalars given, {N_SCALARS} expected (t_0, Phi_0, U_0)",
                scalars.len()
            ));
        };
        for (name, v) in [("t_0", t0), ("Phi_0", Phi_0), ("U_0", U_0)] {
            if !v.is_finite() {
                return Err(format!("scalar {name} = {v} is not finite"));
            }
        }
        let surface = match law {
            Law::Karnopp if history.is_empty() => None,
            Law::Karnopp => return Err(format!("law 0 keeps no history, {} points given", history.len())),
            Law::Rgd => Some(Surface::from_points(p.n_blades, p.d0, history)?),
        };
        Ok(Self {
            p: *p,
            law,
            t0,
            Phi_0,
            U_0,
            surface,
        })
    }
}

/// The smallest omega_eps for which the explicit coupling of the law to an inertia is stable,
/// under a weight on bit W_b \[N\], for an inertia [kg m^2] and a communication step h \[s\].
///
/// Near omega = 0 the regularized law is a viscous damper of slope c_eq = dT_b/domega(0), the
/// steepest of the law (the Stribeck decay only lowers it elsewhere): law 0
/// c_eq = c_b + W_b R_b mu_sb / omega_eps, law 1 c_eq = (T_c + T_f) / omega_eps with the torque
/// amplitude of the weight W_b ([`rgd::torque_at_weight`]). The inertia, driven over a step by
/// the torque of its start (explicit, zero-order-hold coupling), follows
/// omega_{k+1} = (1 - h c_eq / I) omega_k, stable for h c_eq / I < 2:
/// law 0 omega_eps > h W_b R_b mu_sb / (2 I - h c_b) (infinite if 2 I <= h c_b),
/// law 1 omega_eps > h (T_c + T_f) / (2 I).
pub fn min_omega_eps(p: &Params, W_b: f64, inertia: f64, h: f64) -> f64 {
    let W_b = W_b.max(0.0);
    match p.law() {
        Law::Karnopp => {
            let room = 2.0 * inertia - h * p.c_b;
            if room <= 0.0 {
                f64::INFINITY
            } else {
                h * W_b * p.R_b * p.mu_sb / room
            }
        }
        Law::Rgd => h * rgd::torque_at_weight(p, W_b) / (2.0 * inertia),
    }
}
