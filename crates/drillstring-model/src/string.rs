//! The drill string: its state, its start in a steady state, its exact step and its outputs.

use crate::params::{ParamError, Params};
use crate::propagate::Cache;
use crate::system::{F_TOP0, N_INPUTS, System, T_TOP0};
use crate::{End, Inputs, Interface, Linear};

/// A drill string (one of the three models of [`crate`]) and its state.
///
/// The state ([`DrillString::state`]) is the propagated state of [`crate::system`] (free
/// torsional angles, their speeds, phi_td; free axial positions, their velocities, U_hook)
/// followed by one held value: the imposed top-drive speed at the end of the last step (the
/// value of omega_td at the start), which [`DrillString::top_drive_speed`] returns in speed mode.
#[derive(Clone, Debug)]
pub struct DrillString {
    sys: System,
    x: Vec<f64>,
    cache: Cache,
    /// Room for a step's intermediate vectors and for the state before it, reused.
    scratch: Vec<f64>,
    backup: Vec<f64>,
}

/// What [`DrillString::step_with`] added to the tool's loads over a step: the rates [N m/s,
/// N/s] of T_top0 and F_top0 that the interface damping and stiffness gave them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Implicit {
    pub rates: [f64; 2],
}

/// The input values (at the step's start) and rates, in the order of [`crate::system`].
fn vectors(u: &Inputs) -> ([f64; N_INPUTS], [f64; N_INPUTS]) {
    let l = [
        u.omega_td,
        u.T_td,
        u.T_top0,
        u.v_hook,
        u.F_hook,
        u.F_top0,
        Linear::constant(1.0),
    ];
    (l.map(|v| v.value), l.map(|v| v.rate))
}

/// The first non-finite input value or rate, by name.
fn non_finite(u: &Inputs) -> Option<(&'static str, f64)> {
    let named = [
        ("omega_td", u.omega_td),
        ("T_td", u.T_td),
        ("v_hook", u.v_hook),
        ("F_hook", u.F_hook),
        ("T_top0", u.T_top0),
        ("F_top0", u.F_top0),
    ];
    for (name, l) in named {
        if !l.value.is_finite() {
            return Some((name, l.value));
        }
        if !l.rate.is_finite() {
            return Some((name, l.rate));
        }
    }
    None
}

#[allow(non_snake_case)]
impl DrillString {
    /// Validates `p` (the [`ParamError`] names the parameter and its value) and the interface
    /// inertia `u.J` (an error named `J_tt`, `J_tu`, `J_ut` or `J_uu`), and starts in the steady
    /// state of the inputs `u` taken constant (their values; rates ignored):
    ///
    /// * torsion: every free node turns at `omega0` (in speed mode take omega0 = omega_td); the top node's angle (phi_td in speed mode,
    ///   the top inertia's in torque mode) is 0 and each spring below is wound up by the torque
    ///   it carries down, T_top0 plus omega0 times the ground damping (mud) of the nodes below
    ///   it, so the nodes below lag. This is an equilibrium of every node but the top one; in
    ///   torque mode the top one is in equilibrium too when T_td = T_top0 + omega0 (c_r + mud).
    /// * axial: every free node moves at `u.v_hook.value`; the hook is at `U_hook0` and each
    ///   spring below is stretched by the force it carries, the weight (m g) of the nodes below
    ///   less their mud drag less F_top0. With `hook_mode` 1 the positions are the same (as if
    ///   the hook were at U_hook0; models 0, 1: m_a at U_hook0 + (m_a g - F_top0) / k_a), an
    ///   equilibrium when F_hook = the total weight - mud drag - F_top0; take v_hook = 0 for a
    ///   static start.
    pub fn new(p: &Params, u: &Inputs, omega0: f64) -> Result<Self, ParamError> {
        let sys = System::new(p, false)?;
        sys.check_mass(&u.J).map_err(|e| e.into_param_error())?;
        if let Some((name, v)) = non_finite(u) {
            return Err(ParamError::new(name, v, "a finite input"));
        }
        if !omega0.is_finite() {
            return Err(ParamError::new("omega0", omega0, "a finite speed"));
        }
        // The node positions of the chains with the top and the hook imposed.
        let held = System::new(p, true)?;
        let t = &held.torsion;
        let mut angle = vec![0.0; t.m.len()];
        for j in 0..t.k.len() {
            let torque = u.T_top0.value + omega0 * t.c_ground[j + 1..].iter().sum::<f64>();
            angle[j + 1] = angle[j] - torque / t.k[j];
        }
        let a = &held.axial;
        let v = u.v_hook.value;
        let mut position = vec![p.U_hook0; a.m.len()];
        for j in 0..a.k.len() {
            let below: f64 = (j + 1..a.m.len()).map(|i| a.m[i] * p.g - a.c_ground[i] * v).sum();
            position[j + 1] = position[j] + (below - u.F_top0.value) / a.k[j];
        }
        let l = sys.layout;
        let mut x = vec![0.0; l.n_ode() + 1];
        for i in 0..l.nt {
            x[l.angle(i)] = angle[angle.len() - l.nt + i];
            x[l.speed(i)] = omega0;
        }
        for i in 0..l.na {
            x[l.position(i)] = position[position.len() - l.na + i];
            x[l.velocity(i)] = v;
        }
        x[l.phi_td()] = 0.0;
        x[l.u_hook()] = p.U_hook0;
        x[l.n_ode()] = u.omega_td.value;
        Ok(Self {
            sys,
            x,
            cache: Cache::default(),
            scratch: Vec::new(),
            backup: Vec::new(),
        })
    }

    /// Advances the state exactly by `h` > 0 with the inputs `u`, linear over the step (J
    /// constant). Err names the input and its value: a non-finite input, a J that makes the
    /// mass matrix singular or indefinite, a non-finite h or result.
    pub fn step(&mut self, u: &Inputs, h: f64) -> Result<(), String> {
        self.step_with(u, &Interface::NONE, h).map(|_| ())
    }

    /// As [`DrillString::step`], with the tool's interface damping and stiffness taken
    /// implicitly over the step: the tool's loads grow by the rates r = (C [omega, v] + K [Phi,
    /// U]) / h over it, the bracket the lower end's changes over the step itself, so that the
    /// damping force matches the end's motion at the step's end (a linear profile of the force,
    /// like the trapezoidal rule: A-stable, second order in the interface's own terms).
    /// The string is linear, so the end's changes are linear in r through the columns of the
    /// propagator for the rates of T_top0 and F_top0: a 2x2 solve, no new matrix exponential.
    /// Returns what was added ([`Implicit`]); with [`Interface::NONE`] this is `step`.
    pub fn step_with(&mut self, u: &Inputs, interface: &Interface, h: f64) -> Result<Implicit, String> {
        if !interface.is_finite() {
            return Err(format!(
                "the interface damping and stiffness {interface:?} are invalid: allowed finite values"
            ));
        }
        if *interface == Interface::NONE {
            self.propagate(u, h)?;
            return Ok(Implicit::default());
        }
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("step size h = {h} is invalid: allowed a finite h > 0"));
        }
        self.sys.check_mass(&u.J).map_err(|e| e.message())?;
        let prop = self.cache.get(&self.sys, &u.J, h);
        let l = self.sys.layout;
        let n = l.n_ode();
        let (it, ia) = (l.nt - 1, l.na - 1);
        // The lower end's speed, velocity, angle and position in a propagated state.
        let end = |x: &[f64]| [x[l.speed(it)], x[l.velocity(ia)], x[l.angle(it)], x[l.position(ia)]];
        // Its changes over the step under the inputs as they are, and per unit rate of T_top0
        // and of F_top0 (Gamma1 of the propagator applied to the unit rates, from rest).
        let (u0, u1) = vectors(u);
        let mut scratch = std::mem::take(&mut self.scratch);
        let mut x = self.x[..n].to_vec();
        prop.apply(&mut x, &u0, &u1, &mut scratch);
        let (e0, e1) = (end(&self.x), end(&x));
        let mut response = |input: usize| {
            let mut rate = [0.0; N_INPUTS];
            rate[input] = 1.0;
            let mut z = vec![0.0; n];
            prop.apply(&mut z, &[0.0; N_INPUTS], &rate, &mut scratch);
            end(&z)
        };
        let (gt, gf) = (response(T_TOP0), response(F_TOP0));
        self.scratch = scratch;
        // h r_i = C_i . (d_omega, d_v) + K_i . (d_Phi, d_U) with d = e1 - e0 + gt r_T + gf r_F:
        // (h I - S G) r = S (e1 - e0), S the rows of C and K on d, G the responses.
        let on = |i: usize, d: &[f64; 4]| {
            let (c, k) = (&interface.C[2 * i..2 * i + 2], &interface.K[2 * i..2 * i + 2]);
            c[0] * d[0] + c[1] * d[1] + k[0] * d[2] + k[1] * d[3]
        };
        let d = [e1[0] - e0[0], e1[1] - e0[1], e1[2] - e0[2], e1[3] - e0[3]];
        let (a11, a12, a21, a22) = (h - on(0, &gt), -on(0, &gf), -on(1, &gt), h - on(1, &gf));
        let (b1, b2) = (on(0, &d), on(1, &d));
        let det = a11 * a22 - a12 * a21;
        let rates = [(b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det];
        if !(rates[0].is_finite() && rates[1].is_finite()) {
            return Err(format!(
                "the interface damping and stiffness {interface:?} give no finite load over the step h = {h}"
            ));
        }
        let mut v = *u;
        v.T_top0.rate += rates[0];
        v.F_top0.rate += rates[1];
        self.propagate(&v, h)?;
        Ok(Implicit { rates })
    }

    /// The exact step under `u` (see [`DrillString::step`]), the state put back if it fails.
    fn propagate(&mut self, u: &Inputs, h: f64) -> Result<(), String> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("step size h = {h} is invalid: allowed a finite h > 0"));
        }
        if let Some((name, v)) = non_finite(u) {
            return Err(format!(
                "input {name} = {v} is invalid: allowed a finite value and rate"
            ));
        }
        self.sys.check_mass(&u.J).map_err(|e| e.message())?;
        let prop = self.cache.get(&self.sys, &u.J, h);
        let (u0, u1) = vectors(u);
        let n = self.sys.layout.n_ode();
        // The state before, put back if the step fails: a failed step changes nothing.
        let mut backup = std::mem::take(&mut self.backup);
        backup.clear();
        backup.extend_from_slice(&self.x[..n]);
        prop.apply(&mut self.x[..n], &u0, &u1, &mut self.scratch);
        let bad = self.x[..n].iter().position(|v| !v.is_finite());
        if let Some(i) = bad {
            let e = format!(
                "the state became non-finite (variable {i} = {}) over the step h = {h}",
                self.x[i]
            );
            self.x[..n].copy_from_slice(&backup);
            self.backup = backup;
            return Err(e);
        }
        self.backup = backup;
        self.x[n] = u.omega_td.at(h);
        Ok(())
    }

    /// Gives the lower end the angular and axial momentum `impulse` [N m s, N s] at once, shared
    /// with the tool below it through the interface inertia `J`: the lowest element's speed and
    /// velocity jump by (M + J)^-1 impulse, M the element's inertia and mass. A master's
    /// correction of the momentum the tool passed up over the last step beyond what the string
    /// was given (see the FMU's T_top_mean input).
    pub fn apply_impulse(&mut self, impulse: [f64; 2], J: &[f64; 4]) -> Result<(), String> {
        self.sys.check_mass(J).map_err(|e| e.message())?;
        let l = self.sys.layout;
        let m_t = self.sys.torsion.m[self.sys.torsion.m.len() - 1] + J[0];
        let m_a = self.sys.axial.m[self.sys.axial.m.len() - 1] + J[3];
        let det = m_t * m_a - J[1] * J[2];
        let dw = (impulse[0] * m_a - J[1] * impulse[1]) / det;
        let dv = (m_t * impulse[1] - J[2] * impulse[0]) / det;
        if !(dw.is_finite() && dv.is_finite()) {
            return Err(format!(
                "the impulse ({:e} N m s, {:e} N s) gives a non-finite jump",
                impulse[0], impulse[1]
            ));
        }
        self.x[l.speed(l.nt - 1)] += dw;
        self.x[l.velocity(l.na - 1)] += dv;
        Ok(())
    }

    /// The lower end now, its accelerations from the input values `u` now (the rates do not
    /// enter). `u.J` is not checked here (see [`DrillString::step`]).
    pub fn end(&self, u: &Inputs) -> End {
        let l = self.sys.layout;
        let (u0, _) = vectors(u);
        let (alpha, a) = self.sys.low_accelerations(&u.J, &self.x, &u0);
        End {
            Phi: self.x[l.angle(l.nt - 1)],
            omega: self.x[l.speed(l.nt - 1)],
            U: self.x[l.position(l.na - 1)],
            v: self.x[l.velocity(l.na - 1)],
            alpha,
            a,
        }
    }

    /// The time derivative of the state now, [x', rates of the inputs] under the inputs `u`
    /// (values and rates): the string is linear, so the rate of anything linear in (x, u) is the
    /// same function of (x', u'), gravity (a constant input) with rate 0.
    fn derivative(&self, u: &Inputs) -> (Vec<f64>, [f64; N_INPUTS]) {
        let (u0, u1) = vectors(u);
        (self.sys.rhs(&u.J, &self.x, &u0), u1)
    }

    /// The rates of the lower end's motion now under the inputs `u` (values and rates, J held):
    /// an [`End`] whose fields are the derivatives of those of [`DrillString::end`]: omega,
    /// alpha, v, a and the jerks alpha' and a' (the accelerations of the state's derivative
    /// under the inputs' rates).
    pub fn end_rate(&self, u: &Inputs) -> End {
        let l = self.sys.layout;
        let end = self.end(u);
        let (dx, du) = self.derivative(u);
        let (jt, ja) = self.sys.accelerations(&u.J, &dx, &du);
        End {
            Phi: end.omega,
            omega: end.alpha,
            U: end.v,
            v: end.a,
            alpha: jt[l.nt - 1],
            a: ja[l.na - 1],
        }
    }

    /// The rate of [`DrillString::top_drive_torque`] now: T_td' (torque mode), or the rate of
    /// the forces of the spring and damper below the top (speed mode; omega_td is linear over a
    /// step, so its own rate is constant).
    pub fn top_drive_torque_rate(&self, u: &Inputs) -> f64 {
        if !self.sys.torsion.top_imposed {
            return u.T_td.rate;
        }
        let (dx, du) = self.derivative(u);
        -self.sys.node_forces(&dx, &du).0[0]
    }

    /// The top drive's speed under the inputs `u` now: the imposed omega_td as set (speed mode:
    /// the speed the next step starts from, which the torque the drive delivers and the loads
    /// below follow at once), or the top inertia's speed (torque mode).
    pub fn top_drive_speed_with(&self, u: &Inputs) -> f64 {
        if self.sys.torsion.top_imposed {
            u.omega_td.value
        } else {
            self.x[self.sys.layout.speed(0)]
        }
    }

    /// The rate of [`DrillString::top_drive_speed_with`] now: omega_td' (speed mode), or the top
    /// inertia's acceleration (torque mode).
    pub fn top_drive_speed_rate(&self, u: &Inputs) -> f64 {
        if self.sys.torsion.top_imposed {
            return u.omega_td.rate;
        }
        let (u0, _) = vectors(u);
        self.sys.accelerations(&u.J, &self.x, &u0).0[0]
    }

    /// The rate of [`DrillString::hook_load`] now: F_hook' (load mode), or the rate of the
    /// forces below the hook (speed mode; v_hook is linear over a step).
    pub fn hook_load_rate(&self, u: &Inputs) -> f64 {
        if !self.sys.axial.top_imposed {
            return u.F_hook.rate;
        }
        let (dx, du) = self.derivative(u);
        self.sys.node_forces(&dx, &du).1[0]
    }

    /// The torque the top drive delivers now. Torque mode: T_td. Speed mode: what it takes to
    /// move the top inertia (J_r, J1, or J_td + the top node's share of the first element) as
    /// imposed: J_top d(omega_td)/dt + c_r omega_td + the torque of the spring and damper
    /// below it (k_t, c_t; k1, c1; the first element's). Model 0, speed mode: J_r and c_r enter
    /// only here.
    pub fn top_drive_torque(&self, u: &Inputs) -> f64 {
        let t = &self.sys.torsion;
        if !t.top_imposed {
            return u.T_td.value;
        }
        let (u0, _) = vectors(u);
        t.m[0] * u.omega_td.rate - self.sys.node_force(true, 0, &self.x, &u0)
    }

    /// The top drive's speed now: the imposed omega_td (speed mode, its value at the end of the
    /// last step), or the top inertia's speed (torque mode).
    pub fn top_drive_speed(&self) -> f64 {
        if self.sys.torsion.top_imposed {
            self.x[self.sys.layout.n_ode()]
        } else {
            self.x[self.sys.layout.speed(0)]
        }
    }

    /// The top drive's angle now: phi_td, the integral of omega_td (speed mode), or the top
    /// inertia's angle (torque mode).
    pub fn top_drive_angle(&self) -> f64 {
        let l = self.sys.layout;
        if self.sys.torsion.top_imposed {
            self.x[l.phi_td()]
        } else {
            self.x[l.angle(0)]
        }
    }

    /// The hook's position now (down-positive): U_hook0 plus the integral of v_hook (in load mode
    /// too, where it is only that integral).
    pub fn hook_position(&self) -> f64 {
        self.x[self.sys.layout.u_hook()]
    }

    /// The force in the hook now (positive pulling up). Load mode: F_hook. Speed mode: what
    /// holds the string's top: the spring and damper below the hook (k_a, c_a; model 2: the
    /// first element's) and, model 2, the weight of the top node's share of the first element
    /// less its inertia times d(v_hook)/dt.
    pub fn hook_load(&self, u: &Inputs) -> f64 {
        let a = &self.sys.axial;
        if !a.top_imposed {
            return u.F_hook.value;
        }
        let (u0, _) = vectors(u);
        a.m[0] * (self.sys.g - u.v_hook.rate) + self.sys.node_force(false, 0, &self.x, &u0)
    }

    /// The state (see [`DrillString`]): its length is fixed by the parameters.
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// Puts back a state this string had ([`DrillString::state`]): what a failed step undoes.
    /// A state of another length is ignored.
    pub fn restore(&mut self, x: &[f64]) {
        if x.len() == self.x.len() {
            self.x.copy_from_slice(x);
        }
    }

    /// Rebuilds a string from the parameters and a state from [`DrillString::state`], refusing
    /// invalid parameters, a state of the wrong length or non-finite values.
    pub fn with_state(p: &Params, x: &[f64]) -> Result<Self, String> {
        let sys = System::new(p, false).map_err(|e| e.to_string())?;
        let n = sys.layout.n_ode() + 1;
        if x.len() != n {
            return Err(format!(
                "a state of {} values is invalid: these parameters need {n}",
                x.len()
            ));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(format!(
                "state variable {i} = {} is invalid: allowed a finite value",
                x[i]
            ));
        }
        Ok(Self {
            sys,
            x: x.to_vec(),
            cache: Cache::default(),
            scratch: Vec::new(),
            backup: Vec::new(),
        })
    }

    /// Eigen-frequencies [rad/s] of the free torsional and axial string with the top (and the
    /// hook) held fixed and the bottom free, undamped, without the tool's inertia, ascending.
    /// Empty for invalid parameters.
    pub fn natural_frequencies(p: &Params) -> (Vec<f64>, Vec<f64>) {
        match System::new(p, true) {
            Ok(s) => (s.torsion.natural_frequencies(), s.axial.natural_frequencies()),
            Err(_) => (vec![], vec![]),
        }
    }

    /// The chains and the state layout.
    pub fn system(&self) -> &System {
        &self.sys
    }

    /// The number of propagators computed so far (the rest came from the cache).
    pub fn propagators_computed(&self) -> usize {
        self.cache.computed
    }
}
