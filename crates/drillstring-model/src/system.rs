//! The string as two chains (torsional, axial) of lumped inertias joined by springs and dampers,
//! coupled only through the tool's interface inertia at the lower end; the right-hand side of
//! its first-order system and the state-space matrices A(J), B.
//!
//! Each chain's node 0 is the top: imposed (its position is a state integrated from the input
//! speed, `top_mode` / `hook_mode` 0) or free (driven by T_td or -F_hook). Its last node is the
//! string's lower end, on which the tool acts with -T_top0, -F_top0 and its interface inertia J.
//!
//! The state x (its propagated part, [`Layout::n_ode`] values) is, in this order:
//! torsional angles of the free nodes (top first), their speeds, the imposed top angle phi_td
//! (the integral of omega_td; kept, unused, in torque mode); axial positions of the free nodes,
//! their velocities, the hook position U_hook (the integral of v_hook). The inputs u are
//! [omega_td, T_td, T_top0, v_hook, F_hook, F_top0, 1 (gravity)].

use crate::params::{Config, Model, ParamError, Params};
use nalgebra::{DMatrix, SymmetricEigen};

/// Input indices in the input vector u.
pub const OMEGA_TD: usize = 0;
pub const T_TD: usize = 1;
pub const T_TOP0: usize = 2;
pub const V_HOOK: usize = 3;
pub const F_HOOK: usize = 4;
pub const F_TOP0: usize = 5;
pub const GRAVITY: usize = 6;
/// The number of inputs (gravity counted).
pub const N_INPUTS: usize = 7;
/// The inputs of the torsional and of the axial subsystem.
pub const TORSION_INPUTS: [usize; 3] = [OMEGA_TD, T_TD, T_TOP0];
pub const AXIAL_INPUTS: [usize; 4] = [V_HOOK, F_HOOK, F_TOP0, GRAVITY];

/// A chain of lumped inertias (masses), node 0 on top.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// The inertia (torsion, kg m^2) or mass (axial, kg) of each node.
    pub m: Vec<f64>,
    /// Spring i joins node i to node i + 1.
    pub k: Vec<f64>,
    /// Damper i joins node i to node i + 1.
    pub c: Vec<f64>,
    /// Viscous damping of each node to ground (c_r on top, the mud's share of each node).
    pub c_ground: Vec<f64>,
    /// Node 0 moves as imposed (speed mode) rather than freely.
    pub top_imposed: bool,
}

impl Chain {
    /// The first free node.
    pub fn first_free(&self) -> usize {
        usize::from(self.top_imposed)
    }

    /// The number of free nodes (degrees of freedom).
    pub fn n_free(&self) -> usize {
        self.m.len() - self.first_free()
    }

    /// The forces on the nodes (all of them; an imposed node's is what its springs and dampers
    /// exert on it) for node positions `x` and velocities `v`, without the external loads.
    pub fn internal_forces(&self, x: &[f64], v: &[f64]) -> Vec<f64> {
        let mut f: Vec<f64> = (0..self.m.len()).map(|i| -self.c_ground[i] * v[i]).collect();
        for j in 0..self.k.len() {
            let s = self.k[j] * (x[j + 1] - x[j]) + self.c[j] * (v[j + 1] - v[j]);
            f[j] += s;
            f[j + 1] -= s;
        }
        f
    }

    /// The undamped eigen-frequencies [rad/s] of the free nodes with an imposed top held fixed
    /// (or a free top, if the chain's top is free), bottom free, ascending.
    pub fn natural_frequencies(&self) -> Vec<f64> {
        let o = self.first_free();
        let n = self.n_free();
        // K_ff scaled by M^(-1/2) on both sides: symmetric.
        let mut a = DMatrix::<f64>::zeros(n, n);
        for j in 0..self.k.len() {
            for (p, q) in [(j, j), (j + 1, j + 1), (j, j + 1), (j + 1, j)] {
                if p >= o && q >= o {
                    let s = if p == q { 1.0 } else { -1.0 };
                    a[(p - o, q - o)] += s * self.k[j] / (self.m[p] * self.m[q]).sqrt();
                }
            }
        }
        let mut w: Vec<f64> = SymmetricEigen::new(a)
            .eigenvalues
            .iter()
            .map(|l| l.max(0.0).sqrt())
            .collect();
        w.sort_by(f64::total_cmp);
        w
    }
}

/// Where the free nodes' values and the imposed coordinates sit in the state vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Free torsional and axial nodes.
    pub nt: usize,
    pub na: usize,
}

impl Layout {
    /// Torsional angles at `0..nt`, speeds at `nt..2 nt`, phi_td at `2 nt`.
    pub fn angle(&self, i: usize) -> usize {
        i
    }
    pub fn speed(&self, i: usize) -> usize {
        self.nt + i
    }
    pub fn phi_td(&self) -> usize {
        2 * self.nt
    }
    /// The size of the torsional block; the axial block follows it.
    pub fn n_torsion(&self) -> usize {
        2 * self.nt + 1
    }
    pub fn position(&self, i: usize) -> usize {
        self.n_torsion() + i
    }
    pub fn velocity(&self, i: usize) -> usize {
        self.n_torsion() + self.na + i
    }
    pub fn u_hook(&self) -> usize {
        self.n_torsion() + 2 * self.na
    }
    /// The number of propagated state variables.
    pub fn n_ode(&self) -> usize {
        2 * (self.nt + self.na) + 2
    }
}

/// The interface inertia J = [J_tt, J_tu, J_ut, J_uu] added to the lowest element's mass matrix
/// fails: the input's name, its value and what is allowed.
#[derive(Clone, Debug, PartialEq)]
pub struct MassError {
    pub name: &'static str,
    pub value: f64,
    pub allowed: String,
}

impl MassError {
    pub fn message(&self) -> String {
        format!(
            "input {} = {} is invalid: allowed {}",
            self.name, self.value, self.allowed
        )
    }

    pub fn into_param_error(self) -> ParamError {
        ParamError::new(self.name, self.value, self.allowed)
    }
}

/// The string's two chains and gravity.
#[derive(Clone, Debug, PartialEq)]
pub struct System {
    pub config: Config,
    pub torsion: Chain,
    pub axial: Chain,
    /// Gravity [m/s^2].
    pub g: f64,
    pub layout: Layout,
}

/// Polar moment of area and area of a tube.
fn tube(od: f64, id: f64) -> (f64, f64) {
    let ip = std::f64::consts::PI / 32.0 * (od.powi(4) - id.powi(4));
    let a = std::f64::consts::PI / 4.0 * (od * od - id * id);
    (ip, a)
}

impl System {
    /// The chains of the parameters `p` (validated here), with the top and the hook in the modes
    /// of `p`, or both imposed when `held` (for the natural frequencies).
    pub fn new(p: &Params, held: bool) -> Result<Self, ParamError> {
        let mut config = p.validate()?;
        if held {
            config.top_speed = true;
            config.hook_speed = true;
        }
        let (mut torsion, mut axial) = match config.model {
            Model::TwoDof => (
                Chain {
                    m: vec![p.J_r, p.J_b],
                    k: vec![p.k_t],
                    c: vec![p.c_t],
                    c_ground: vec![p.c_r, 0.0],
                    top_imposed: true,
                },
                lumped_axial(p),
            ),
            Model::FourDof => (
                Chain {
                    m: vec![p.J1, p.J2, p.J3, p.J4],
                    k: vec![p.k1, p.k2, p.k3],
                    c: vec![p.c1, p.c2, p.c3],
                    c_ground: vec![p.c_r, 0.0, 0.0, 0.0],
                    top_imposed: true,
                },
                lumped_axial(p),
            ),
            Model::Distributed => distributed(p, &config)?,
        };
        torsion.top_imposed = config.top_speed;
        if !config.hook_speed {
            axial.top_imposed = false;
            if config.model != Model::Distributed {
                // The hook's force acts on m_a itself: k_a, c_a carry it unchanged.
                axial = Chain {
                    m: vec![p.m_a],
                    k: vec![],
                    c: vec![],
                    c_ground: vec![0.0],
                    top_imposed: false,
                };
            }
        }
        let layout = Layout {
            nt: torsion.n_free(),
            na: axial.n_free(),
        };
        Ok(Self {
            config,
            torsion,
            axial,
            g: p.g,
            layout,
        })
    }

    /// Checks that the interface inertia keeps the mass matrix positive definite: both diagonal
    /// entries of the lowest element's 2x2 block positive, its determinant and that of its
    /// symmetric part positive (relative to the product of its diagonal, by more than 1e-12).
    #[allow(non_snake_case)]
    pub fn check_mass(&self, J: &[f64; 4]) -> Result<(), MassError> {
        let names = ["J_tt", "J_tu", "J_ut", "J_uu"];
        for (name, v) in names.iter().zip(J) {
            if !v.is_finite() {
                return Err(MassError {
                    name,
                    value: *v,
                    allowed: "a finite number".into(),
                });
            }
        }
        let (mt, ma) = (
            *self.torsion.m.last().unwrap_or(&0.0),
            *self.axial.m.last().unwrap_or(&0.0),
        );
        let (a, d) = (mt + J[0], ma + J[3]);
        if a.is_nan() || a <= 0.0 {
            return Err(MassError {
                name: "J_tt",
                value: J[0],
                allowed: format!("> -{mt} (the lowest torsional inertia)"),
            });
        }
        if d.is_nan() || d <= 0.0 {
            return Err(MassError {
                name: "J_uu",
                value: J[3],
                allowed: format!("> -{ma} (the lowest axial mass)"),
            });
        }
        // The kinetic energy v^T (M + J) v / 2 must be positive for every v: the symmetric part
        // of the block positive definite, a d > ((J_tu + J_ut) / 2)^2. The tool's J is not
        // symmetric (the spline's friction), but its symmetric part is (docs/coupling.md).
        let sym = (J[1] + J[2]) / 2.0;
        let det = (a * d - J[1] * J[2]).min(a * d - sym * sym);
        if det.is_nan() || det <= 1e-12 * a * d {
            return Err(MassError {
                name: if J[1].abs() >= J[2].abs() { "J_tu" } else { "J_ut" },
                value: if J[1].abs() >= J[2].abs() { J[1] } else { J[2] },
                allowed: format!(
                    "J_tu J_ut and ((J_tu + J_ut) / 2)^2 < (J_low + J_tt)(m_low + J_uu) = {} (here J_tu = {}, J_ut = {})",
                    a * d,
                    J[1],
                    J[2]
                ),
            });
        }
        Ok(())
    }

    /// The node positions and velocities of a chain from the state `x` and the input values `u`.
    fn nodes(&self, chain: &Chain, torsion: bool, x: &[f64], u: &[f64; N_INPUTS]) -> (Vec<f64>, Vec<f64>) {
        let l = &self.layout;
        let (pos, vel): (Vec<f64>, Vec<f64>) = if torsion {
            (
                (0..l.nt).map(|i| x[l.angle(i)]).collect(),
                (0..l.nt).map(|i| x[l.speed(i)]).collect(),
            )
        } else {
            (
                (0..l.na).map(|i| x[l.position(i)]).collect(),
                (0..l.na).map(|i| x[l.velocity(i)]).collect(),
            )
        };
        if chain.top_imposed {
            let (s, sd) = if torsion {
                (x[l.phi_td()], u[OMEGA_TD])
            } else {
                (x[l.u_hook()], u[V_HOOK])
            };
            ([vec![s], pos].concat(), [vec![sd], vel].concat())
        } else {
            (pos, vel)
        }
    }

    /// The position and velocity of node `i` of a chain (as [`System::nodes`] gives them).
    fn node(&self, torsion: bool, i: usize, x: &[f64], u: &[f64; N_INPUTS]) -> (f64, f64) {
        let l = &self.layout;
        let chain = if torsion { &self.torsion } else { &self.axial };
        match (torsion, chain.top_imposed, i) {
            (true, true, 0) => (x[l.phi_td()], u[OMEGA_TD]),
            (false, true, 0) => (x[l.u_hook()], u[V_HOOK]),
            (true, imposed, i) => (
                x[l.angle(i - usize::from(imposed))],
                x[l.speed(i - usize::from(imposed))],
            ),
            (false, imposed, i) => (
                x[l.position(i - usize::from(imposed))],
                x[l.velocity(i - usize::from(imposed))],
            ),
        }
    }

    /// The force on node `i` of a chain (torsional or axial), external loads included, as
    /// [`System::node_forces`] computes it: the same operations in the same order, so the same
    /// bits, without the other nodes.
    pub fn node_force(&self, torsion: bool, i: usize, x: &[f64], u: &[f64; N_INPUTS]) -> f64 {
        let chain = if torsion { &self.torsion } else { &self.axial };
        let spring = |j: usize| {
            let ((xa, va), (xb, vb)) = (self.node(torsion, j, x, u), self.node(torsion, j + 1, x, u));
            chain.k[j] * (xb - xa) + chain.c[j] * (vb - va)
        };
        // internal_forces: -c_ground v, then + s_j on node j and - s_j on node j + 1, j ascending.
        let mut f = -chain.c_ground[i] * self.node(torsion, i, x, u).1;
        if i > 0 {
            f -= spring(i - 1);
        }
        if i < chain.k.len() {
            f += spring(i);
        }
        // The external loads in node_forces' order: the top's drive, the tool's load, gravity.
        if i == 0 && !chain.top_imposed {
            if torsion {
                f += u[T_TD];
            } else {
                f -= u[F_HOOK];
            }
        }
        if i == chain.m.len() - 1 {
            f -= u[if torsion { T_TOP0 } else { F_TOP0 }];
        }
        if !torsion && i >= chain.first_free() {
            f += chain.m[i] * self.g * u[GRAVITY];
        }
        f
    }

    /// The forces on the top node and on the lowest node of the torsional and the axial chain
    /// ([torsion top, torsion low, axial top, axial low]): [`System::node_forces`] at those
    /// nodes, bit for bit, without allocating (what the lower end and the top drive need).
    pub fn end_forces(&self, x: &[f64], u: &[f64; N_INPUTS]) -> [f64; 4] {
        let (lt, la) = (self.torsion.m.len() - 1, self.axial.m.len() - 1);
        [
            self.node_force(true, 0, x, u),
            self.node_force(true, lt, x, u),
            self.node_force(false, 0, x, u),
            self.node_force(false, la, x, u),
        ]
    }

    /// The accelerations of the lowest torsional and axial node (as [`System::accelerations`]
    /// gives them, bit for bit).
    #[allow(non_snake_case)]
    pub fn low_accelerations(&self, J: &[f64; 4], x: &[f64], u: &[f64; N_INPUTS]) -> (f64, f64) {
        let (lt, la) = (self.torsion.m.len() - 1, self.axial.m.len() - 1);
        let f = [
            0.0,
            self.node_force(true, lt, x, u),
            0.0,
            self.node_force(false, la, x, u),
        ];
        self.end_accelerations(J, &f)
    }

    /// The accelerations of the lowest torsional and axial node: [`System::accelerations`] at
    /// the lower end, bit for bit.
    #[allow(non_snake_case)]
    pub fn end_accelerations(&self, J: &[f64; 4], f: &[f64; 4]) -> (f64, f64) {
        let (nt, na) = (self.torsion.m.len(), self.axial.m.len());
        let (mt, ma) = (self.torsion.m[nt - 1] + J[0], self.axial.m[na - 1] + J[3]);
        let (rt, ra) = (f[1], f[3]);
        let det = mt * ma - J[1] * J[2];
        ((rt * ma - J[1] * ra) / det, (mt * ra - J[2] * rt) / det)
    }

    /// The forces on all nodes of both chains, external loads included (on free nodes only).
    pub fn node_forces(&self, x: &[f64], u: &[f64; N_INPUTS]) -> (Vec<f64>, Vec<f64>) {
        let (xt, vt) = self.nodes(&self.torsion, true, x, u);
        let (xa, va) = self.nodes(&self.axial, false, x, u);
        let mut ft = self.torsion.internal_forces(&xt, &vt);
        let mut fa = self.axial.internal_forces(&xa, &va);
        if !self.torsion.top_imposed {
            ft[0] += u[T_TD];
        }
        if !self.axial.top_imposed {
            fa[0] -= u[F_HOOK];
        }
        *ft.last_mut().expect("a node") -= u[T_TOP0];
        *fa.last_mut().expect("a node") -= u[F_TOP0];
        for (f, m) in fa.iter_mut().zip(&self.axial.m).skip(self.axial.first_free()) {
            *f += m * self.g * u[GRAVITY];
        }
        (ft, fa)
    }

    /// The accelerations of the free torsional and axial nodes (top first) for the state `x`
    /// and the input values `u`, with the interface inertia J (not checked: NaN or infinite
    /// for a singular mass matrix).
    #[allow(non_snake_case)]
    pub fn accelerations(&self, J: &[f64; 4], x: &[f64], u: &[f64; N_INPUTS]) -> (Vec<f64>, Vec<f64>) {
        let (ft, fa) = self.node_forces(x, u);
        let (ot, oa) = (self.torsion.first_free(), self.axial.first_free());
        let mut at: Vec<f64> = (ot..ft.len()).map(|i| ft[i] / self.torsion.m[i]).collect();
        let mut aa: Vec<f64> = (oa..fa.len()).map(|i| fa[i] / self.axial.m[i]).collect();
        let (mt, ma) = (self.torsion.m[ft.len() - 1] + J[0], self.axial.m[fa.len() - 1] + J[3]);
        let (rt, ra) = (ft[ft.len() - 1], fa[fa.len() - 1]);
        let det = mt * ma - J[1] * J[2];
        *at.last_mut().expect("a free node") = (rt * ma - J[1] * ra) / det;
        *aa.last_mut().expect("a free node") = (mt * ra - J[2] * rt) / det;
        (at, aa)
    }

    /// The derivative of the propagated state `x` for the input values `u`.
    #[allow(non_snake_case)]
    pub fn rhs(&self, J: &[f64; 4], x: &[f64], u: &[f64; N_INPUTS]) -> Vec<f64> {
        let l = &self.layout;
        let (at, aa) = self.accelerations(J, x, u);
        let mut dx = vec![0.0; l.n_ode()];
        for i in 0..l.nt {
            dx[l.angle(i)] = x[l.speed(i)];
            dx[l.speed(i)] = at[i];
        }
        dx[l.phi_td()] = u[OMEGA_TD];
        for i in 0..l.na {
            dx[l.position(i)] = x[l.velocity(i)];
            dx[l.velocity(i)] = aa[i];
        }
        dx[l.u_hook()] = u[V_HOOK];
        dx
    }

    /// The matrices of x' = A x + B u, column by column from [`System::rhs`] (which is linear).
    #[allow(non_snake_case)]
    pub fn state_space(&self, J: &[f64; 4]) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.layout.n_ode();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, N_INPUTS);
        let zero_u = [0.0; N_INPUTS];
        let mut e = vec![0.0; n];
        for j in 0..n {
            e[j] = 1.0;
            a.set_column(j, &nalgebra::DVector::from_vec(self.rhs(J, &e, &zero_u)));
            e[j] = 0.0;
        }
        for k in 0..N_INPUTS {
            let mut u = zero_u;
            u[k] = 1.0;
            b.set_column(k, &nalgebra::DVector::from_vec(self.rhs(J, &e, &u)));
        }
        (a, b)
    }
}

/// The axial mass of models 0 and 1 hanging from the hook (imposed node 0, massless) through
/// k_a, c_a: the `Drill` of `python/closed_loop.py`.
fn lumped_axial(p: &Params) -> Chain {
    Chain {
        m: vec![0.0, p.m_a],
        k: vec![p.k_a],
        c: vec![p.c_a],
        c_ground: vec![0.0, 0.0],
        top_imposed: true,
    }
}

/// Model 2: N elements of drill pipe and collars, each element's inertia and mass split in
/// halves onto its two end nodes (the lumped-mass discretisation of the wave equation, second
/// order in 1/N), springs G Ip / L_e and E A / L_e, dampers beta k_e (stiffness-proportional,
/// beta = 2 zeta / omega_1 with omega_1 the first top-fixed undamped eigen-frequency), the mud's
/// damping per unit length lumped on the nodes in the same halves, c_r and J_td on the top node.
fn distributed(p: &Params, config: &Config) -> Result<(Chain, Chain), ParamError> {
    let (ip_p, a_p) = tube(p.OD_pipe, p.ID_pipe);
    let (ip_c, a_c) = tube(p.OD_collar, p.ID_collar);
    let magnitude = "a magnitude for which the elements' inertias, masses and stiffnesses are finite and positive";
    for (name, od, ip, a) in [("OD_pipe", p.OD_pipe, ip_p, a_p), ("OD_collar", p.OD_collar, ip_c, a_c)] {
        if !(ip.is_finite() && a.is_finite() && ip > 0.0 && a > 0.0) {
            return Err(ParamError::new(name, od, magnitude));
        }
    }
    let mut elements = Vec::new();
    for (n, len, ip, a) in [
        (config.n_pipe, p.L_pipe, ip_p, a_p),
        (config.n_collar, p.L_collar, ip_c, a_c),
    ] {
        for _ in 0..n {
            elements.push((len / n as f64, ip, a));
        }
    }
    let nodes = elements.len() + 1;
    let mut t = Chain {
        m: vec![0.0; nodes],
        k: vec![],
        c: vec![],
        c_ground: vec![0.0; nodes],
        top_imposed: true,
    };
    let mut ax = t.clone();
    for (e, &(le, ip, a)) in elements.iter().enumerate() {
        for node in [e, e + 1] {
            t.m[node] += 0.5 * p.rho * ip * le;
            ax.m[node] += 0.5 * p.rho * a * le;
            t.c_ground[node] += 0.5 * p.c_mud_t * le;
            ax.c_ground[node] += 0.5 * p.c_mud_a * le;
        }
        t.k.push(p.G * ip / le);
        ax.k.push(p.E * a / le);
    }
    t.m[0] += p.J_td;
    t.c_ground[0] += p.c_r;
    if !t.m.iter().chain(&ax.m).all(|m| m.is_finite() && *m > 0.0) {
        return Err(ParamError::new("rho", p.rho, magnitude));
    }
    if !t.k.iter().all(|k| k.is_finite() && *k > 0.0) {
        return Err(ParamError::new("G", p.G, magnitude));
    }
    if !ax.k.iter().all(|k| k.is_finite() && *k > 0.0) {
        return Err(ParamError::new("E", p.E, magnitude));
    }
    for (chain, zeta, name) in [(&mut t, p.zeta_t, "zeta_t"), (&mut ax, p.zeta_a, "zeta_a")] {
        let w1 = chain.natural_frequencies()[0];
        if !(w1 > 0.0 && w1.is_finite()) {
            return Err(ParamError::new("rho", p.rho, magnitude));
        }
        let beta = 2.0 * zeta / w1;
        chain.c = chain.k.iter().map(|k| beta * k).collect();
        if !chain.c.iter().all(|c| c.is_finite()) {
            return Err(ParamError::new(name, zeta, magnitude));
        }
    }
    Ok((t, ax))
}
