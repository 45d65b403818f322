//! DrillString as an FMI 2.0 Co-Simulation model: [`StringFmu`], the [`FmuModel`] on the model's
//! [`DrillString`], dispatching on the variable table of [`crate::table`], and its part of a
//! serialized FMU state.
//!
//! The input model over a step: every input is linear in time, from its value and, where the
//! master sets one, its first derivative (held constant without it); the interface inertia J is
//! constant over the step. Before the first step the string is made (on the first read or step)
//! in the steady state of the inputs as set; a set before the first step makes it again.
//!
//! The momentum exchanged with the tool: over a step the string gives the tool T_top0 + J alpha
//! (and F_top0 + J a), so it passes it h mean(T_top0) + J \[omega_end\] (and likewise axially).
//! The tool took what it reports as h T_top_mean, its stops' impulses included. When the master
//! sets T_top_mean or F_top_mean after a step, the difference is given back to the string's lower
//! end as an impulse at the start of the next step ([`DrillString::apply_impulse`]), shared with
//! the tool through M + J, so that no momentum is lost between the two (the split form
//! alone misses the stops'). The tool's share J \[jump\] counts as given to it over that next step,
//! in which the tool follows the jump: a correction is not corrected again.
//!
//! The tool's interface damping and stiffness (inputs C_tt ... K_uu: the rock's slopes while the
//! tool moves as one body) are taken implicitly over the step ([`DrillString::step_with`]): the
//! string gives the tool's loads the rates that make their damping match the end's motion at the
//! step's end. That part the string gives itself and does not count as given to the tool when
//! the master sets T_slopes_mean and F_slopes_mean, the share of the tool's means that the same
//! damping and stiffness carried along the tool's own top: the correction then compares what is
//! left on both sides (without them it counts it as given, momentum-exact but explicit in the
//! damping). A stated rate of T_top0 or F_top0 is ignored while its row of C and K is not 0: the
//! tool states it along its top's motion, through the same slopes.

use crate::table::{INPUTS, MODEL_INFO, REAL_OUTPUTS, vr};
use drillstring_model::system::{N_INPUTS, System};
use drillstring_model::{DrillString, Inputs, Interface, Linear, Params};
use fmi2::variables::{ModelInfo, Variable};
use fmi2::{FmuModel, StateReader, StateWriter, Taken};
use std::fmt;

mod layout;

/// Inputs and parameters beyond this magnitude are refused as absurd.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// The number of inputs whose first derivative shapes them over a step: all but the interface
/// inertia and the means (whose derivatives are accepted and ignored).
const WITH_RATE: usize = 6;
/// The positions of T_top_mean and F_top_mean in [`INPUTS`].
const MEANS: [usize; 2] = [10, 11];
/// The positions of T_stops_mean and F_stops_mean in [`INPUTS`].
const STOPS: [usize; 2] = [12, 13];
/// The position of C_tt in [`INPUTS`] (C_tt, C_tu, C_ut, C_uu, K_tt, K_tu, K_ut, K_uu follow).
const INTERFACE: usize = 14;
/// The positions of T_slopes_mean and F_slopes_mean in [`INPUTS`].
const SLOPES: [usize; 2] = [22, 23];
/// The position of Phi_tool in [`INPUTS`] (omega_tool, U_tool, v_tool follow).
const TOOL: usize = 24;
const _: () = assert!(
    fmi2::variables::same(INPUTS[INTERFACE].name, "C_tt")
        && fmi2::variables::same(INPUTS[INTERFACE + 7].name, "K_uu")
        && fmi2::variables::same(INPUTS[SLOPES[0]].name, "T_slopes_mean")
        && fmi2::variables::same(INPUTS[STOPS[1]].name, "F_stops_mean")
        && fmi2::variables::same(INPUTS[TOOL].name, "Phi_tool")
        && fmi2::variables::same(INPUTS[TOOL + 3].name, "v_tool")
        && INPUTS.len() == TOOL + 4,
    "the input positions follow the table"
);

/// The bound on the work of one step: no call may run for seconds. The exact step takes the
/// matrix exponential of the input-augmented matrix M = [[A, B, 0], [0, 0, I], [0, 0, 0]] h by
/// scaling and squaring (nalgebra): some [`BASE_PRODUCTS`] products of M's size for the Pade
/// approximant and the norm estimates, plus one squaring per doubling of ||M||_1 beyond 4.25. The
/// budget, in products of an 820-square matrix (model 2 with N = 200 and a coupling interface
/// inertia, 806 states): 46, under 1 s in the debug test build, which leaves that string 20
/// squarings, steps up to ~1.2 s with the default geometry; smaller strings get more. The cost
/// of a product is not bounded: a heavily damped string's squarings run through subnormal
/// numbers, several times slower (crates/drillstring/tests/bounded_work.rs).
const WORK_BUDGET: f64 = 46.0 * 820.0 * 820.0 * 820.0;
const BASE_PRODUCTS: f64 = 26.0;
/// The most squarings, whatever the size (||M||_1 <= 4.25 2^96 ~ 3e29): beyond ||M||_1 ~ 1e30
/// nalgebra's norm estimates of the powers of M (up to M^10) overflow and its squaring count
/// becomes an infinite log2 cast to u64, a step that never ends (reached with model 2 and
/// rho = 1e-100, for instance).
const MAX_SQUARINGS: f64 = 96.0;

/// What the string gave the tool over the last step: its length, the momentum of the split
/// loads h mean(T_top0) + J \[omega_end\] (angular) and likewise axially (T_top0 carried to the
/// lower end's motion by the interface), what that carrying added to it, h times the shift, and
/// what the interface added over the step, h^2 r / 2 for the rates r of
/// [`DrillString::step_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
struct Given {
    h: f64,
    momentum: [f64; 2],
    shift: [f64; 2],
    implicit: [f64; 2],
}

/// The DrillString FMU model.
#[derive(Clone, Debug)]
pub struct StringFmu {
    params: Params,
    omega0: f64,
    t0: f64,
    /// The inputs as last set, in the order of [`INPUTS`].
    u: [f64; INPUTS.len()],
    /// The first derivatives set for the next step.
    du: [Option<f64>; WITH_RATE],
    /// The string at the current communication point (`None` before the first read or step, and
    /// after a set before the first step).
    string: Option<DrillString>,
    /// Whether a step was taken.
    started: bool,
    /// The momentum given to the tool over the last step, until a mean is set for it.
    given: Option<Given>,
    /// Whether T_top_mean or F_top_mean was set since the last step.
    means_set: bool,
    /// Whether T_slopes_mean or F_slopes_mean was set since the last step.
    slopes_set: bool,
    /// Whether the master sets the tool's top motion (Phi_tool ... v_tool): once set, it is used.
    tool_set: bool,
    /// The impulse of the tool's stops over the last step that the lowest element took at this
    /// communication point: -h [T_stops_mean, F_stops_mean] (a set replaces it).
    stops_taken: [f64; 2],
    t: f64,
    /// max(||A(J)||_1, ||B||_1, 1) of the string's state space for the last few J (by their bits):
    /// the step's bound on its work ([`WORK_BUDGET`]).
    norms: Vec<([u64; 4], f64)>,
    /// What reads show: every Real output for the string and the inputs as they are, computed
    /// once for both (`None` after anything changed them). A master reads the end's motion and
    /// its loads several times per communication point.
    view: Option<[f64; REAL_OUTPUTS.len()]>,
}

fn unknown(var: &Variable) -> String {
    format!("{} is not handled by this model", var.name)
}

fn input_index(var: &Variable) -> Option<usize> {
    INPUTS.iter().position(|v| v.vr == var.vr)
}

/// The position of the Real output with value reference `vr` in [`REAL_OUTPUTS`] (sorted and
/// without gaps).
fn output_index(vr: u32) -> Option<usize> {
    let k = vr.checked_sub(REAL_OUTPUTS[0].var.vr)? as usize;
    REAL_OUTPUTS.get(k).filter(|r| r.var.vr == vr).map(|_| k)
}

impl StringFmu {
    /// The inputs over the next step.
    fn inputs(&self) -> Inputs {
        let lin = |i: usize| Linear {
            value: self.u[i],
            rate: self.du[i].unwrap_or(0.0),
        };
        Inputs {
            omega_td: lin(0),
            T_td: lin(1),
            v_hook: lin(2),
            F_hook: lin(3),
            T_top0: lin(4),
            F_top0: lin(5),
            J: [self.u[6], self.u[7], self.u[8], self.u[9]],
        }
    }

    /// The tool's interface damping and stiffness as set.
    fn interface(&self) -> Interface {
        let c = &self.u[INTERFACE..INTERFACE + 8];
        Interface {
            C: [c[0], c[1], c[2], c[3]],
            K: [c[4], c[5], c[6], c[7]],
        }
    }

    /// The inputs over the next step with the interface in force: the stated rate of a split
    /// load whose row of the interface is not 0 ignored (the interface carries it).
    fn inputs_with(&self, interface: &Interface) -> Inputs {
        let mut u = self.inputs();
        if !interface.row_is_zero(0) {
            u.T_top0.rate = 0.0;
        }
        if !interface.row_is_zero(1) {
            u.F_top0.rate = 0.0;
        }
        u
    }

    /// [`StringFmu::inputs_with`] with the split loads carried to the lower end's motion now
    /// ([`StringFmu::shift`]): the loads the end's accelerations and rates are of.
    fn inputs_shifted(&self, interface: &Interface) -> Inputs {
        let mut u = self.inputs_with(interface);
        if let Some(s) = self.string.as_ref() {
            let shift = self.shift(s, interface);
            u.T_top0.value += shift[0];
            u.F_top0.value += shift[1];
        }
        u
    }

    /// What the interface damping and stiffness carry the tool's split loads by, from the tool's
    /// top motion they are of (where the master set it since the last step) to the lower end's
    /// now: C (omega_end - omega_tool, v_end - v_tool) + K (Phi_end - Phi_tool, U_end - U_tool),
    /// per row; none without them or before the string is made.
    fn shift(&self, s: &DrillString, interface: &Interface) -> [f64; 2] {
        if !self.tool_set || *interface == Interface::NONE {
            return [0.0; 2];
        }
        let e = s.end(&self.inputs());
        let tool = &self.u[TOOL..TOOL + 4];
        let d = [e.omega - tool[1], e.v - tool[3], e.Phi - tool[0], e.U - tool[2]];
        let row = |r: usize| {
            let (c, k) = (&interface.C[2 * r..2 * r + 2], &interface.K[2 * r..2 * r + 2]);
            c[0] * d[0] + c[1] * d[1] + k[0] * d[2] + k[1] * d[3]
        };
        [row(0), row(1)]
    }

    /// The string now, made in the steady state of the inputs before the first step.
    fn string(&mut self) -> Result<&mut DrillString, String> {
        if self.string.is_none() {
            let s = DrillString::new(&self.params, &self.inputs(), self.omega0).map_err(|e| e.to_string())?;
            self.string = Some(s);
        }
        self.string
            .as_mut()
            .ok_or_else(|| "no string (inconsistent adapter state)".into())
    }

    /// Every Real output now ([`StringFmu::view`]).
    fn view(&mut self) -> Result<&[f64; REAL_OUTPUTS.len()], String> {
        if self.view.is_none() {
            self.string()?;
            let u = self.inputs_shifted(&self.interface());
            let s = self.string()?;
            let end = s.end(&u);
            let mut out = [0.0; REAL_OUTPUTS.len()];
            for (o, r) in out.iter_mut().zip(&REAL_OUTPUTS) {
                *o = (r.get)(s, &end, &u);
            }
            self.view = Some(out);
        }
        self.view
            .as_ref()
            .ok_or_else(|| "no outputs (inconsistent adapter state)".into())
    }

    fn after_set(&mut self) {
        self.view = None;
        if !self.started {
            self.string = None;
            self.norms.clear();
        }
    }

    /// Refuses a step of `s` over `h` with the interface inertia `J` whose matrix exponential
    /// would exceed the bound on the work of a call ([`WORK_BUDGET`], [`MAX_SQUARINGS`]).
    #[allow(non_snake_case)]
    fn bound_work(&mut self, s: &DrillString, J: &[f64; 4], h: f64) -> Result<(), String> {
        s.system().check_mass(J).map_err(|e| e.message())?;
        let key = J.map(f64::to_bits);
        let norm = match self.norms.iter().find(|(k, _)| *k == key) {
            Some(&(_, norm)) => norm,
            None => {
                let (a, b) = s.system().state_space(J);
                let finite = a.iter().chain(b.iter()).all(|x| x.is_finite());
                let norm = if finite {
                    a.one_norm().max(b.one_norm()).max(1.0)
                } else {
                    f64::INFINITY
                };
                if self.norms.len() == 4 {
                    self.norms.remove(0);
                }
                self.norms.push((key, norm));
                norm
            }
        };
        let n = s.state().len() - 1 + 2 * N_INPUTS;
        let squarings = (WORK_BUDGET / (n as f64).powi(3) - BASE_PRODUCTS)
            .clamp(0.0, MAX_SQUARINGS)
            .floor();
        let most = 4.25 * squarings.exp2();
        if h * norm <= most {
            return Ok(());
        }
        Err(format!(
            "a step of h = {h:e} s is beyond the bound on the work of one call: its matrix exponential \
             ({n} x {n}, ||[A B] h||_1 = {:e}) would take more than {squarings} squarings; take steps of at most {:e} s",
            h * norm,
            most / norm
        ))
    }

    /// The lowest element takes the opposite of the tool's stops' impulses over the last step at
    /// once and alone (the tool's top took it at the impacts, resolved against this element):
    /// what it took before at this point is replaced. Nothing before the first step (there is
    /// no last step).
    fn take_stops(&mut self) -> Result<(), String> {
        let (Some(g), Some(s)) = (self.given, self.string.as_mut()) else {
            return Ok(());
        };
        let impulse = [-g.h * self.u[STOPS[0]], -g.h * self.u[STOPS[1]]];
        let more = [impulse[0] - self.stops_taken[0], impulse[1] - self.stops_taken[1]];
        s.apply_impulse(more, &[0.0; 4])?;
        self.stops_taken = impulse;
        self.view = None;
        Ok(())
    }

    /// Steps `next` over `h` with the inputs `u` (the momentum correction at its start, the
    /// bound on the work, the exact step, the outputs checked) and says what it gave the tool.
    fn step_string(&mut self, next: &mut DrillString, u: &Inputs, h: f64) -> Result<Given, String> {
        // The end's speeds before the impulse: the tool's share J [jump] of it is momentum the
        // string gives the tool, which the tool takes over this step as it follows the jump.
        let start = next.end(u);
        if let (Some(g), true) = (self.given, self.means_set) {
            // The momentum the tool took beyond what the string gave it, taken from the string
            // and the tool together (M + J); of the stops' share, the lowest element took its
            // part already (take_stops). What the interface carried the string gave itself and
            // the tool reports as its slopes' share: neither counts, or, without that share,
            // both do.
            let mut taken = [g.h * self.u[MEANS[0]], g.h * self.u[MEANS[1]]];
            let mut given = g.momentum;
            for k in 0..2 {
                if self.slopes_set {
                    taken[k] -= g.h * self.u[SLOPES[k]];
                    given[k] -= g.shift[k];
                } else {
                    given[k] += g.implicit[k];
                }
            }
            let impulse = [
                given[0] - taken[0] - self.stops_taken[0],
                given[1] - taken[1] - self.stops_taken[1],
            ];
            next.apply_impulse(impulse, &u.J)?;
        }
        // The split loads carried to the lower end's motion as the step starts.
        let interface = self.interface();
        let shift = self.shift(next, &interface);
        let mut v = *u;
        v.T_top0.value += shift[0];
        v.F_top0.value += shift[1];
        let u = &v;
        self.bound_work(next, &u.J, h)?;
        let implicit = next.step_with(u, &interface, h)?;
        let end = next.end(u);
        let mean = |l: &Linear| l.value + l.rate * h / 2.0;
        let [j_tt, j_tu, j_ut, j_uu] = u.J;
        let (dw, dv) = (end.omega - start.omega, end.v - start.v);
        let given = Given {
            h,
            momentum: [
                h * mean(&u.T_top0) + j_tt * dw + j_tu * dv,
                h * mean(&u.F_top0) + j_ut * dw + j_uu * dv,
            ],
            shift: shift.map(|s| h * s),
            implicit: implicit.rates.map(|r| h * h * r / 2.0),
        };
        if let Some(r) = REAL_OUTPUTS.iter().find(|r| !(r.get)(next, &end, u).is_finite()) {
            return Err(format!(
                "output {} is not finite after the step: the inputs {:?} are beyond what the model can represent",
                r.var.name, self.u
            ));
        }
        Ok(given)
    }
}

impl FmuModel for StringFmu {
    const INFO: &'static ModelInfo = &MODEL_INFO;
    const GUID: &'static str = crate::GUID;
    const TOKEN: &'static str = crate::TOKEN;

    fn new() -> Self {
        let mut u = [0.0; INPUTS.len()];
        for (x, v) in u.iter_mut().zip(&INPUTS) {
            *x = v.start.unwrap_or(0.0);
        }
        Self {
            params: Params::defaults(),
            omega0: crate::table::OMEGA0.start.unwrap_or(0.0),
            t0: 0.0,
            u,
            du: [None; WITH_RATE],
            string: None,
            started: false,
            given: None,
            means_set: false,
            slopes_set: false,
            tool_set: false,
            stops_taken: [0.0; 2],
            t: 0.0,
            norms: Vec::new(),
            view: None,
        }
    }

    fn setup(&mut self, t0: f64) {
        self.t0 = t0;
        self.t = t0;
        self.view = None;
    }

    fn set_real(&mut self, var: &Variable, value: f64) -> Result<(), String> {
        if value.abs() > MAX_MAGNITUDE {
            return Err(format!("absurd magnitude (|value| > {MAX_MAGNITUDE:e})"));
        }
        if let Some(i) = input_index(var) {
            let was = self.u[i];
            self.u[i] = value;
            self.means_set |= MEANS.contains(&i);
            self.slopes_set |= SLOPES.contains(&i);
            self.tool_set |= i >= TOOL;
            if STOPS.contains(&i)
                && let Err(e) = self.take_stops()
            {
                self.u[i] = was;
                return Err(e);
            }
        } else if var.vr == vr::OMEGA0 {
            self.omega0 = value;
        } else {
            self.params.set(var.name, value).ok_or_else(|| unknown(var))?;
        }
        self.after_set();
        Ok(())
    }

    fn set_integer(&mut self, var: &Variable, value: i32) -> Result<(), String> {
        self.params
            .set(var.name, f64::from(value))
            .ok_or_else(|| unknown(var))?;
        self.after_set();
        Ok(())
    }

    fn set_input_derivative(&mut self, var: &Variable, order: i32, value: f64) -> Result<Taken, String> {
        let i = input_index(var).ok_or_else(|| unknown(var))?;
        if order != 1 {
            return Err(format!("derivative order {order} is not accepted (order 1)"));
        }
        if i >= WITH_RATE {
            // A master passes every output's derivative on (OMSimulator's input extrapolation):
            // the interface inertia is held over a step and the means correct the last one. Its
            // value is not looked at: OMSimulator's divided difference of a mean over a step of
            // 1e-13 s is 4.6e15 N/s, meaningless and harmless.
            return Ok(Taken::Ignored("the input is held constant over a step"));
        }
        if value.abs() > MAX_MAGNITUDE {
            return Err(format!("absurd magnitude (|value| > {MAX_MAGNITUDE:e})"));
        }
        self.du[i] = Some(value);
        // The top-drive torque follows the rate of omega_td.
        self.view = None;
        Ok(Taken::Used)
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.string().map(|_| ())
    }

    fn get_real(&mut self, var: &Variable) -> Result<f64, String> {
        if let Some(k) = output_index(var.vr) {
            return Ok(self.view()?[k]);
        }
        if let Some(i) = input_index(var) {
            return Ok(self.u[i]);
        }
        if var.vr == vr::OMEGA0 {
            return Ok(self.omega0);
        }
        if matches!(var.vr, vr::I_LOW | vr::M_LOW) {
            let sys = System::new(&self.params, false).map_err(|e| e.to_string())?;
            let last = |m: &[f64]| m.last().copied().unwrap_or(0.0);
            return Ok(if var.vr == vr::I_LOW {
                last(&sys.torsion.m)
            } else {
                last(&sys.axial.m)
            });
        }
        self.params.get(var.name).ok_or_else(|| unknown(var))
    }

    fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> bool {
        let Ok(view) = self.view() else { return false };
        for (&vr, slot) in vrs.iter().zip(out) {
            match output_index(vr).map(|k| view[k]) {
                Some(v) if v.is_finite() => *slot = v,
                _ => return false,
            }
        }
        true
    }

    fn get_integer(&mut self, var: &Variable) -> Result<i32, String> {
        // Only the Integer parameters, which hold integral values (the model validates them).
        let v = self.params.get(var.name).ok_or_else(|| unknown(var))?;
        Ok(v as i32)
    }

    fn output_derivative(&mut self, var: &Variable, _order: i32) -> Result<f64, String> {
        let out = REAL_OUTPUTS
            .iter()
            .find(|r| r.var.vr == var.vr)
            .ok_or_else(|| unknown(var))?;
        // The rates along the lower end's motion: the split loads' with the interface's.
        self.string()?;
        let interface = self.interface();
        let mut u = self.inputs_shifted(&interface);
        let s = self.string()?;
        let end = s.end(&u);
        u.T_top0.rate += interface.rate(0, &end);
        u.F_top0.rate += interface.rate(1, &end);
        Ok((out.rate)(s, &s.end_rate(&u), &u))
    }

    fn time(&self) -> Option<f64> {
        Some(self.t)
    }

    fn do_step(&mut self, t: f64, t_end: f64) -> Result<(), String> {
        // The split loads as set: step_string carries them to the lower end's motion.
        let u = self.inputs_with(&self.interface());
        self.string()?;
        let Some(mut next) = self.string.take() else {
            return Err("no string (inconsistent adapter state)".into());
        };
        // The string as it is: a step that fails leaves it so.
        let saved = next.state().to_vec();
        match self.step_string(&mut next, &u, t_end - t) {
            Ok(given) => {
                self.string = Some(next);
                self.started = true;
                self.given = Some(given);
                self.means_set = false;
                self.slopes_set = false;
                self.stops_taken = [0.0; 2];
                self.du = [None; WITH_RATE];
                self.t = t_end;
                self.view = None;
                Ok(())
            }
            Err(e) => {
                next.restore(&saved);
                self.string = Some(next);
                Err(e)
            }
        }
    }

    fn drain_events(&mut self, _sink: &mut dyn FnMut(&dyn fmt::Display)) {
        // A linear string has no events.
    }

    fn write_state(&self, w: &mut StateWriter) {
        layout::write(self, w);
    }

    fn read_state(r: &mut StateReader<'_>) -> Result<Self, String> {
        layout::read(r)
    }
}
