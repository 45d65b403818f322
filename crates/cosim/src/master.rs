//! The two fixed-step algorithms over a [`System`]: Gauss-Seidel (the default) and Jacobi.
//!
//! Both start the same way: every component instantiated, its start values set (the SSP's
//! parameter set, then the user's settings), and the connections passed in initialization mode,
//! in the SSP's order, until a pass changes no input (the consistent start of the system).
//!
//! * **Gauss-Seidel.** At each communication point, before any FMU steps, the connections are
//!   passed in the order their direct dependencies (ModelStructure/Outputs) demand: an output is
//!   read only after every connected input it depends on has been set at this point, so the
//!   outputs with direct feedthrough (the tool's loads, which follow the rock's) are current. An
//!   algebraic loop is broken at the first of its connections in the SSP's order, together with
//!   the other connections between the same two components: they pass the source's output as its
//!   inputs stand. Along a connection whose output has declared derivatives (the SSP's
//!   annotation) into an FMU that interpolates inputs, the derivatives are passed as input
//!   derivatives of orders 1, 2, ... (fmi2SetRealInputDerivatives). Then every FMU steps.
//! * **Jacobi** (libcosim's fixed-step algorithm): every FMU steps from the inputs it holds; then
//!   every output is read, and only then passed on, values only.
//!
//! The observer sees the recorded variables at every communication point, t0 + k h: for
//! Gauss-Seidel after the exchange at that point, for Jacobi after the step that ends there (and
//! at t0 after initialization), as libcosim's observers see it.

use crate::description::Type;
use crate::ffi::{FmiError, Instance};
use crate::ssp::Value;
use crate::system::{Link, Setting, System};

/// The algorithm of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    GaussSeidel,
    Jacobi,
}

impl Algorithm {
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "gauss-seidel" => Some(Self::GaussSeidel),
            "jacobi" => Some(Self::Jacobi),
            _ => None,
        }
    }
}

/// A variable to record: (component, variable position).
pub type Probe = (usize, usize);

/// What a run is asked.
#[derive(Clone, Debug)]
pub struct Experiment<'a> {
    pub t_end: f64,
    pub h: f64,
    pub algorithm: Algorithm,
    pub settings: &'a [Setting],
    /// The variables the observer sees, in this order.
    pub record: &'a [Probe],
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The communication point where it stopped (the start of the failed step), `None` before
    /// the first step.
    pub time: Option<f64>,
    pub message: String,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.time {
            Some(t) => write!(f, "at t = {t} s: {}", self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

/// The number of steps of h that make t_end, or why there is none.
pub fn steps(t_end: f64, h: f64) -> Result<u64, String> {
    if !(h.is_finite() && h > 0.0) {
        return Err(format!("the step h = {h} must be a positive number"));
    }
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(format!("the end time {t_end} must be a positive number"));
    }
    let n = (t_end / h).round();
    if n < 1.0 || (n * h - t_end).abs() > 1e-9 * t_end || n > 1e12 {
        return Err(format!(
            "the end time {t_end} s is not a whole number of steps of {h} s"
        ));
    }
    Ok(n as u64)
}

/// One exchange between two components: values read with one call and set with one call, then
/// the derivatives order by order.
struct Transfer {
    src: usize,
    dst: usize,
    ty: Type,
    /// The source's value references: the outputs, then the derivatives order by order.
    get: Vec<u32>,
    /// The destination's value references of the values.
    set: Vec<u32>,
    /// Per order 1, 2, ...: (the destination's vrs, the positions in `get` of their values).
    orders: Vec<(Vec<u32>, Vec<usize>)>,
    /// Scratch for the values read (Real; Integer and Boolean as i32).
    reals: Vec<f64>,
    ints: Vec<i32>,
    order_values: Vec<f64>,
    order_codes: Vec<i32>,
}

impl Transfer {
    fn new(system: &System, links: &[&Link], derivatives: bool) -> Self {
        let (src, dst, ty) = (links[0].src, links[0].dst, links[0].ty);
        let vr = |c: usize, v: usize| system.components[c].description().variables[v].vr;
        let mut get: Vec<u32> = links.iter().map(|l| vr(src, l.out)).collect();
        let set = links.iter().map(|l| vr(dst, l.inp)).collect();
        let mut orders = Vec::new();
        let interpolates = system.components[dst].description().can_interpolate_inputs;
        if derivatives && interpolates && ty == Type::Real {
            let deepest = links.iter().map(|l| l.derivatives.len()).max().unwrap_or(0);
            for k in 0..deepest {
                let (mut vrs, mut at) = (Vec::new(), Vec::new());
                for l in links.iter().filter(|l| l.derivatives.len() > k) {
                    vrs.push(vr(dst, l.inp));
                    at.push(get.len());
                    get.push(vr(src, l.derivatives[k]));
                }
                orders.push((vrs, at));
            }
        }
        let n = get.len();
        Self {
            src,
            dst,
            ty,
            get,
            set,
            orders,
            reals: vec![0.0; n],
            ints: vec![0; n],
            order_values: Vec::new(),
            order_codes: Vec::new(),
        }
    }

    /// Reads the source's values into the scratch.
    fn read(&mut self, from: &mut Instance) -> Result<(), FmiError> {
        match self.ty {
            Type::Real => from.get_real(&self.get, &mut self.reals),
            Type::Integer => from.get_integer(&self.get, &mut self.ints),
            _ => from.get_boolean(&self.get, &mut self.ints),
        }
    }

    /// Sets what `read` took; `changed` says whether a value differs from the last written.
    fn write(&mut self, to: &mut Instance) -> Result<(), FmiError> {
        let n = self.set.len();
        match self.ty {
            Type::Real => to.set_real(&self.set, &self.reals[..n])?,
            Type::Integer => to.set_integer(&self.set, &self.ints[..n])?,
            _ => to.set_boolean(&self.set, &self.ints[..n])?,
        }
        for (k, (vrs, at)) in self.orders.iter().enumerate() {
            self.order_values.clear();
            self.order_values.extend(at.iter().map(|&i| self.reals[i]));
            self.order_codes.clear();
            self.order_codes.resize(vrs.len(), k as i32 + 1);
            to.set_real_input_derivatives(vrs, &self.order_codes, &self.order_values)?;
        }
        Ok(())
    }

    /// The values read, as bits, to tell whether a pass changed anything.
    fn bits(&self) -> impl Iterator<Item = u64> + '_ {
        let n = self.set.len();
        let reals = self.reals[..n].iter().map(|v| v.to_bits());
        let ints = self.ints[..n].iter().map(|&v| v as u64);
        reals.chain(ints)
    }
}

/// Groups consecutive links between the same two components into transfers.
fn transfers(system: &System, order: &[&Link], derivatives: bool) -> Vec<Transfer> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < order.len() {
        let l = order[i];
        let mut j = i + 1;
        while j < order.len() && order[j].src == l.src && order[j].dst == l.dst && order[j].ty == l.ty && l.src != l.dst
        {
            j += 1;
        }
        out.push(Transfer::new(system, &order[i..j], derivatives));
        i = j;
    }
    out
}

/// The Gauss-Seidel order of the links (see the module's comment): rounds of the links whose
/// dependencies are all passed, sorted by component pair; where none is ready, the first link
/// left in the SSP's order and the others left between its two components.
fn gauss_seidel_order(system: &System) -> Vec<&Link> {
    let links = &system.links;
    // needs[i]: the links whose destination input link i's source output (or its derivatives)
    // depends on directly.
    let needs: Vec<Vec<usize>> = links
        .iter()
        .map(|l| {
            let deps = &system.components[l.src].description().output_dependencies;
            let mut inputs: Vec<usize> = Vec::new();
            for &v in std::iter::once(&l.out).chain(&l.derivatives) {
                // An output ModelStructure does not list: taken to depend on every input.
                match &deps[v] {
                    Some(d) => inputs.extend(d),
                    None => inputs.extend(0..deps.len()),
                }
            }
            (0..links.len())
                .filter(|&m| links[m].dst == l.src && inputs.contains(&links[m].inp))
                .collect()
        })
        .collect();
    let mut done = vec![false; links.len()];
    let mut order = Vec::with_capacity(links.len());
    while order.len() < links.len() {
        let mut ready: Vec<usize> = (0..links.len())
            .filter(|&i| !done[i] && needs[i].iter().all(|&m| done[m] || m == i))
            .collect();
        if ready.is_empty() {
            let first = (0..links.len()).find(|&i| !done[i]).unwrap_or(0);
            let (s, d) = (links[first].src, links[first].dst);
            ready = (0..links.len())
                .filter(|&i| !done[i] && links[i].src == s && links[i].dst == d)
                .collect();
        }
        ready.sort_by_key(|&i| (links[i].src, links[i].dst, i));
        for i in ready {
            done[i] = true;
            order.push(&links[i]);
        }
    }
    order
}

/// The running instances of a system.
struct Running<'s> {
    system: &'s System,
    instances: Vec<Instance<'s>>,
}

impl<'s> Running<'s> {
    fn fail(&self, c: usize, time: Option<f64>, e: FmiError) -> Failure {
        Failure {
            time,
            message: format!("{}: {e}", self.system.components[c].name),
        }
    }

    /// Passes `t`'s values from source to destination.
    fn pass(&mut self, t: &mut Transfer, time: Option<f64>) -> Result<(), Failure> {
        t.read(&mut self.instances[t.src])
            .map_err(|e| self.fail(t.src, time, e))?;
        t.write(&mut self.instances[t.dst])
            .map_err(|e| self.fail(t.dst, time, e))
    }
}

/// Instantiates every component and brings the system to its consistent start.
fn start<'s>(system: &'s System, ex: &Experiment) -> Result<Running<'s>, Failure> {
    let at_start = |c: usize, e: FmiError| Failure {
        time: None,
        message: format!("{}: {e}", system.components[c].name),
    };
    let mut instances = Vec::with_capacity(system.components.len());
    for (c, comp) in system.components.iter().enumerate() {
        let mut inst = comp.fmu.instantiate(&comp.name).map_err(|e| at_start(c, e))?;
        inst.setup_experiment(system.start_time, Some(system.start_time + ex.t_end))
            .map_err(|e| at_start(c, e))?;
        inst.enter_initialization_mode().map_err(|e| at_start(c, e))?;
        // The SSP's values, then the settings, later ones winning.
        let mut values: Vec<(usize, Value)> = comp.start.clone();
        for s in ex.settings.iter().filter(|s| s.component == c) {
            values.retain(|(v, _)| *v != s.var);
            values.push((s.var, s.value));
        }
        let d = comp.description();
        for (v, value) in values {
            let vr = [d.variables[v].vr];
            let r = match value {
                Value::Real(x) => inst.set_real(&vr, &[x]),
                Value::Integer(n) => inst.set_integer(&vr, &[n]),
                Value::Boolean(b) => inst.set_boolean(&vr, &[b as i32]),
            };
            r.map_err(|e| Failure {
                time: None,
                message: format!("{}.{} = {}: {e}", comp.name, d.variables[v].name, show(value)),
            })?;
        }
        instances.push(inst);
    }
    let mut run = Running { system, instances };
    // The consistent start: passes in the SSP's order until nothing changes.
    let order: Vec<&Link> = system.links.iter().collect();
    let mut passes = transfers(system, &order, false);
    let mut last: Option<Vec<u64>> = None;
    const PASSES: usize = 100;
    for _ in 0..PASSES {
        let mut now = Vec::new();
        for t in &mut passes {
            run.pass(t, None)?;
            now.extend(t.bits());
        }
        if last.as_ref() == Some(&now) {
            last = None;
            break;
        }
        last = Some(now);
    }
    if last.is_some() && !system.links.is_empty() {
        return Err(Failure {
            time: None,
            message: format!(
                "no consistent start: the connections still change their values after {PASSES} passes in initialization mode"
            ),
        });
    }
    for (c, inst) in run.instances.iter_mut().enumerate() {
        inst.exit_initialization_mode().map_err(|e| at_start(c, e))?;
    }
    Ok(run)
}

fn show(v: Value) -> String {
    match v {
        Value::Real(x) => format!("{x}"),
        Value::Integer(n) => n.to_string(),
        Value::Boolean(b) => b.to_string(),
    }
}

/// Reads the recorded variables of one component with one call per type.
struct Recorder {
    /// Per component: (Real vrs, their columns), (Integer/Boolean vrs, columns, is Boolean).
    reals: Vec<(usize, Vec<u32>, Vec<usize>)>,
    ints: Vec<(usize, Vec<u32>, Vec<usize>, bool)>,
    row: Vec<f64>,
    scratch_r: Vec<f64>,
    scratch_i: Vec<i32>,
}

impl Recorder {
    fn new(system: &System, probes: &[Probe]) -> Result<Self, Failure> {
        let mut reals: Vec<(usize, Vec<u32>, Vec<usize>)> = Vec::new();
        let mut ints: Vec<(usize, Vec<u32>, Vec<usize>, bool)> = Vec::new();
        for (col, &(c, v)) in probes.iter().enumerate() {
            let var = &system.components[c].description().variables[v];
            match var.ty {
                Type::Real => match reals.iter_mut().find(|r| r.0 == c) {
                    Some(r) => {
                        r.1.push(var.vr);
                        r.2.push(col);
                    }
                    None => reals.push((c, vec![var.vr], vec![col])),
                },
                Type::Integer | Type::Boolean | Type::Enumeration => {
                    let b = var.ty == Type::Boolean;
                    match ints.iter_mut().find(|r| r.0 == c && r.3 == b) {
                        Some(r) => {
                            r.1.push(var.vr);
                            r.2.push(col);
                        }
                        None => ints.push((c, vec![var.vr], vec![col], b)),
                    }
                }
                Type::String => {
                    return Err(Failure {
                        time: None,
                        message: format!("{} is a String: it cannot be recorded", system.label(c, v)),
                    });
                }
            }
        }
        let widest = probes.len();
        Ok(Self {
            reals,
            ints,
            row: vec![0.0; probes.len()],
            scratch_r: vec![0.0; widest],
            scratch_i: vec![0; widest],
        })
    }

    fn read(&mut self, run: &mut Running, time: f64) -> Result<&[f64], Failure> {
        for (c, vrs, cols) in &self.reals {
            let out = &mut self.scratch_r[..vrs.len()];
            run.instances[*c]
                .get_real(vrs, out)
                .map_err(|e| run.fail(*c, Some(time), e))?;
            for (&col, &v) in cols.iter().zip(out.iter()) {
                self.row[col] = v;
            }
        }
        for (c, vrs, cols, boolean) in &self.ints {
            let out = &mut self.scratch_i[..vrs.len()];
            let r = if *boolean {
                run.instances[*c].get_boolean(vrs, out)
            } else {
                run.instances[*c].get_integer(vrs, out)
            };
            r.map_err(|e| run.fail(*c, Some(time), e))?;
            for (&col, &v) in cols.iter().zip(out.iter()) {
                self.row[col] = f64::from(v);
            }
        }
        Ok(&self.row)
    }
}

/// Runs `ex` on `system`; `observe(t, values)` sees the recorded variables at every
/// communication point. A failed call stops the run: the failure says where and what the FMU
/// logged, and the observer has seen every point before it.
pub fn run(system: &System, ex: &Experiment, mut observe: impl FnMut(f64, &[f64])) -> Result<(), Failure> {
    let n = steps(ex.t_end, ex.h).map_err(|message| Failure { time: None, message })?;
    let mut recorder = Recorder::new(system, ex.record)?;
    let mut run = start(system, ex)?;
    let t0 = system.start_time;
    let time = |k: u64| t0 + k as f64 * ex.h;
    let step = |run: &mut Running, t: f64| -> Result<(), Failure> {
        for c in 0..run.instances.len() {
            run.instances[c].do_step(t, ex.h).map_err(|e| run.fail(c, Some(t), e))?;
        }
        Ok(())
    };
    match ex.algorithm {
        Algorithm::GaussSeidel => {
            let order = gauss_seidel_order(system);
            let mut plan = transfers(system, &order, true);
            for k in 0..=n {
                let t = time(k);
                for tr in &mut plan {
                    run.pass(tr, Some(t))?;
                }
                observe(t, recorder.read(&mut run, t)?);
                if k < n {
                    step(&mut run, t)?;
                }
            }
        }
        Algorithm::Jacobi => {
            let order: Vec<&Link> = system.links.iter().collect();
            let mut plan = transfers(system, &order, false);
            observe(t0, recorder.read(&mut run, t0)?);
            for k in 0..n {
                step(&mut run, time(k))?;
                let t = time(k + 1);
                observe(t, recorder.read(&mut run, t)?);
                for tr in &mut plan {
                    tr.read(&mut run.instances[tr.src])
                        .map_err(|e| run.fail(tr.src, Some(t), e))?;
                }
                for tr in &mut plan {
                    tr.write(&mut run.instances[tr.dst])
                        .map_err(|e| run.fail(tr.dst, Some(t), e))?;
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_count_whole_steps_only() {
        assert_eq!(steps(60.0, 1e-3), Ok(60000));
        assert_eq!(steps(5.0, 2.5e-4), Ok(20000));
        assert!(steps(1.0, 0.3).unwrap_err().contains("whole number"));
        assert!(steps(-1.0, 1e-3).unwrap_err().contains("positive"));
        assert!(steps(1.0, 0.0).unwrap_err().contains("positive"));
        assert!(steps(f64::NAN, 1e-3).is_err());
    }
}
