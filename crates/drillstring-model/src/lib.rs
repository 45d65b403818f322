//! A linear torsional and axial drill string, driven at the top, whose lower end is the top of
//! the anti stick-slip tool. Pure physics: no FFI and no FMI words.
//!
//! Three models, chosen by the parameter `model`:
//! * 0: the 2-DOF torsional pendulum of Navarro-Lopez & Suarez, "Practical approach to modelling
//!   and controlling stick-slip oscillations in oilwell drillstrings", IEEE CCA 2004 (J_r, J_b,
//!   k_t, c_t, c_r);
//! * 1: the 4-DOF model of Navarro-Lopez & Cortes, "Avoiding harmful oscillations in a
//!   drillstring through dynamical analysis", J. Sound Vib. 307 (2007) 152-171 (J1..J4, k1..k3,
//!   c1..c3, c_r);
//! * 2: `N` lumped elements built from the geometry of drill pipe above drill collars, torsional
//!   and axial.
//!
//! Models 0 and 1 carry one axial mass m_a hanging from the hook through k_a, c_a (the `Drill`
//! of the project's `python/closed_loop.py`). The bit-rock law (c_b, friction) is not here.
//!
//! Modules: [`params`] (the parameters, declared once, and their validation); [`system`] (the
//! chains of inertias, springs and dampers, the mass matrix with the tool's interface inertia,
//! the state-space matrices); [`propagate`] (the exact propagation over a step: the matrix
//! exponential of the input-augmented system and its cache); [`string`] (the [`DrillString`]).
//!
//! Conventions: angles positive in the drilling direction; the axial coordinate U positive
//! downward, so gravity adds +m g on every element.

#![forbid(unsafe_code)]

pub mod params;
pub mod propagate;
pub mod string;
pub mod system;

pub use params::{PARAMETERS, ParamError, Parameter, Params};
pub use string::{DrillString, Implicit};

/// An input over a step: its value at the step's start and its first derivative (constant over
/// the step), u(t0 + s) = value + rate s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Linear {
    pub value: f64,
    pub rate: f64,
}

impl Linear {
    /// A constant input.
    pub const fn constant(value: f64) -> Self {
        Self { value, rate: 0.0 }
    }

    /// The value `s` after the step's start.
    pub fn at(&self, s: f64) -> f64 {
        self.value + self.rate * s
    }
}

/// The inputs of the string over a step.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// Top-drive speed [rad/s], imposed with `top_mode` 0 (speed).
    pub omega_td: Linear,
    /// Top-drive motor torque [N m], imposed with `top_mode` 1 (torque).
    pub T_td: Linear,
    /// Hook speed, downward [m/s], imposed with `hook_mode` 0 (speed).
    pub v_hook: Linear,
    /// Hook force, an upward pull on the top axial mass \[N\], with `hook_mode` 1 (load).
    pub F_hook: Linear,
    /// The tool's torque on the string's lower end at zero acceleration [N m]: it acts as
    /// -T_top0 on the lowest torsional element.
    pub T_top0: Linear,
    /// The tool's force on the string's lower end at zero acceleration \[N\], upward: it acts as
    /// -F_top0 (down-positive) on the lowest axial element.
    pub F_top0: Linear,
    /// The tool's interface inertia [J_tt, J_tu, J_ut, J_uu] (kg m^2, kg m, kg m, kg): the tool
    /// passes up T_top = T_top0 + J_tt alpha + J_tu a and F_top = F_top0 + J_ut alpha + J_uu a.
    /// Constant over a step.
    pub J: [f64; 4],
}

/// The tool's interface damping and stiffness over a step: how the loads it passes up follow the
/// lower end's speeds and positions through the rock below while the tool moves as one body
/// (ASST outputs C_tt ... K_uu): T_top = T_top0 + J_tt alpha + J_tu a + C_tt (omega - omega_0) +
/// C_tu (v - v_0) + K_tt (Phi - Phi_0) + K_tu (U - U_0), F_top likewise, the index 0 the step's
/// start. Taken implicitly over the step ([`DrillString::step_with`]).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Interface {
    /// [C_tt, C_tu, C_ut, C_uu] [N m s/rad, N s, N s/rad, N s/m].
    pub C: [f64; 4],
    /// [K_tt, K_tu, K_ut, K_uu] [N m/rad, N, N/rad, N/m].
    pub K: [f64; 4],
}

impl Interface {
    /// No damping and no stiffness: the split loads as given.
    pub const NONE: Self = Self {
        C: [0.0; 4],
        K: [0.0; 4],
    };

    /// Whether the torque's row (0) or the force's row (1) is all zero.
    pub fn row_is_zero(&self, row: usize) -> bool {
        let (c, k) = (&self.C[2 * row..2 * row + 2], &self.K[2 * row..2 * row + 2]);
        c.iter().chain(k).all(|&v| v == 0.0)
    }

    /// The rate of the torque's row (0) or the force's row (1) along the lower end moving at
    /// `end` now (its speeds and accelerations): C (alpha, a) + K (omega, v).
    pub fn rate(&self, row: usize, end: &End) -> f64 {
        let (c, k) = (&self.C[2 * row..2 * row + 2], &self.K[2 * row..2 * row + 2]);
        c[0] * end.alpha + c[1] * end.a + k[0] * end.omega + k[1] * end.v
    }

    pub fn is_finite(&self) -> bool {
        self.C.iter().chain(&self.K).all(|v| v.is_finite())
    }
}

/// The string's lower end (the top of the tool).
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct End {
    /// Angle \[rad\].
    pub Phi: f64,
    /// Angular speed [rad/s].
    pub omega: f64,
    /// Axial position, downward \[m\].
    pub U: f64,
    /// Axial velocity, downward [m/s].
    pub v: f64,
    /// Angular acceleration [rad/s^2].
    pub alpha: f64,
    /// Axial acceleration, downward [m/s^2].
    pub a: f64,
}
