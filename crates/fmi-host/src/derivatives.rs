//! What an FMU that declares canInterpolateInputs and maxOutputDerivativeOrder = 1 promises a
//! master, for any FMU of the workspace driven along a smooth motion of its inputs:
//!
//! * every Real input takes an order-1 derivative (FMI 2.0 has no per-variable limit);
//! * every Real output gives its order-1 derivative, the rate of the output along the inputs'
//!   motion: against the finite difference of the outputs over a short step, the inputs set
//!   again at its end (an output whose description says it is constant between communication
//!   points must give 0);
//! * a step as short as the rounding of a master's summed time (OMSimulator sums 10 000 steps of
//!   1 ms to 10 - 1.03e-13 s and takes the rest as a last step) moves the outputs by their rates
//!   over it and by what rounding the inputs can do, nothing more.

use crate::c_api::OK;
use crate::case::snapshot;
use crate::description::Var;
use crate::fmu::Fmu;
use crate::inst::{DT, Inst};
use crate::log::assert_no_violations;
use std::ffi::{c_int, c_void};

/// An input moving as value + rate t + curvature t^2 / 2.
#[derive(Clone, Copy, Debug)]
pub struct Motion {
    pub name: &'static str,
    pub value: f64,
    pub rate: f64,
    pub curvature: f64,
}

impl Motion {
    pub const fn new(name: &'static str, value: f64, rate: f64, curvature: f64) -> Self {
        Self {
            name,
            value,
            rate,
            curvature,
        }
    }

    /// The value and its first and second derivatives at t.
    pub fn at(&self, t: f64) -> [f64; 3] {
        [
            self.value + t * (self.rate + t * self.curvature / 2.0),
            self.rate + t * self.curvature,
            self.curvature,
        ]
    }
}

/// A drive of an FMU: the parameters set in initialization mode, the motion of every Real input
/// (an input it does not name holds its start value, with zero derivatives), and the orders of
/// the input derivatives passed with the values (0: values only). The inputs named in `unset`
/// are never set (an input whose setting means something beyond its value, as a correction of
/// the last step that only a coupled partner can give consistently).
pub struct Drive<'a> {
    pub params: &'a [(&'a str, f64)],
    pub motion: &'a [Motion],
    pub orders: c_int,
    pub unset: &'a [&'a str],
}

/// The phrase of an output's description that says it is constant between communication points
/// (its derivative is 0 there, and a step redefines it).
pub const CONSTANT_BETWEEN_POINTS: &str = "Constant between communication points";

fn real_outputs(fmu: &'static Fmu) -> Vec<&'static Var> {
    fmu.md.by("Real", "output")
}

impl Drive<'_> {
    /// Every Real input's value and derivatives at t, in the XML's order.
    fn inputs_at(&self, fmu: &Fmu, t: f64) -> Vec<(u32, [f64; 3])> {
        let md = &fmu.md;
        md.by("Real", "input")
            .iter()
            .filter(|v| !self.unset.contains(&v.name.as_str()))
            .map(|v| {
                let m = self.motion.iter().find(|m| m.name == v.name);
                let start = v.start.unwrap_or(0.0);
                (v.vr, m.map_or([start, 0.0, 0.0], |m| m.at(t)))
            })
            .collect()
    }

    /// Sets the inputs at t: values, then the derivatives of orders 1 to `orders`; `bump` moves
    /// the value of input k by that many ulps.
    pub fn set_inputs(&self, i: &Inst, t: f64, bump: Option<(usize, i32)>) {
        let inputs = self.inputs_at(i.fmu, t);
        let vrs: Vec<u32> = inputs.iter().map(|(vr, _)| *vr).collect();
        let mut values: Vec<f64> = inputs.iter().map(|(_, d)| d[0]).collect();
        if let Some((k, ulps)) = bump {
            for _ in 0..ulps {
                values[k] = values[k].next_up();
            }
        }
        assert_eq!(i.set_reals(&vrs, &values), OK, "inputs at {t}: {:?}", i.log());
        for order in 1..=self.orders {
            let orders = vec![order; vrs.len()];
            let d: Vec<f64> = inputs.iter().map(|(_, d)| d[order as usize]).collect();
            // SAFETY: arrays of vrs.len() elements.
            let rc = i.call("fmi2SetRealInputDerivatives", |f, c| unsafe {
                (f.set_real_input_derivatives)(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), d.as_ptr())
            });
            assert_eq!(rc, OK, "input derivatives of order {order} at {t}: {:?}", i.log());
        }
    }

    /// An instance initialized with the parameters and the inputs at t = 0 (no stop time).
    pub fn start(&self, fmu: &'static Fmu, name: &str) -> Inst {
        let i = fmu.inst(name);
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        for (p, v) in self.params {
            assert_eq!(i.set(p, *v), OK, "{p} = {v}: {:?}", i.log());
        }
        let inputs = self.inputs_at(fmu, 0.0);
        let (vrs, values): (Vec<u32>, Vec<f64>) = inputs.iter().map(|(vr, d)| (*vr, d[0])).unzip();
        assert_eq!(i.set_reals(&vrs, &values), OK, "{:?}", i.log());
        assert_eq!(i.exit_init(), OK, "{:?}", i.log());
        i
    }

    /// Steps of DT from t = 0 to n DT, the inputs set at each point.
    pub fn run(&self, i: &Inst, n: usize) {
        for k in 0..n {
            let t = k as f64 * DT;
            self.set_inputs(i, t, None);
            assert_eq!(i.do_step(t, DT), OK, "step at {t}: {:?}", i.log());
        }
    }
}

fn outputs(i: &Inst) -> Vec<f64> {
    let (s, y) = i.outputs();
    assert_eq!(s, OK, "{:?}", i.log());
    y
}

fn restore(i: &Inst, s: *mut c_void) {
    // SAFETY: a state of this instance, not freed.
    let rc = i.call("fmi2SetFMUstate", |f, c| unsafe { (f.set_fmu_state)(c, s) });
    assert_eq!(rc, OK, "{:?}", i.log());
}

fn free_state(i: &Inst, mut s: *mut c_void) {
    // SAFETY: a state of this instance, freed once.
    let rc = i.call("fmi2FreeFMUstate", |f, c| unsafe { (f.free_fmu_state)(c, &mut s) });
    assert_eq!(rc, OK);
}

/// Every Real input takes an order-1 derivative in every state a master sets one (initialization
/// mode and after a step), with no error and no warning logged; and the step after it succeeds.
pub fn every_real_input_takes_a_first_derivative(fmu: &'static Fmu) {
    for v in fmu.md.by("Real", "input") {
        let i = fmu.try_inst("d1", true).expect("instantiate");
        assert_eq!(i.setup(0.0, None), OK);
        assert_eq!(i.enter_init(), OK);
        let set = |value: f64| {
            // SAFETY: one-element arrays.
            i.call("fmi2SetRealInputDerivatives", |f, c| unsafe {
                (f.set_real_input_derivatives)(c, &v.vr, 1, &1, &value)
            })
        };
        assert_eq!(set(0.0), OK, "{} in initialization mode: {:?}", v.name, i.log());
        assert_eq!(i.exit_init(), OK, "{:?}", i.log());
        assert_eq!(i.step_from(0.0), OK, "{:?}", i.log());
        assert_eq!(set(0.25), OK, "{} after a step: {:?}", v.name, i.log());
        assert_eq!(i.do_step(DT, DT), OK, "{:?}", i.log());
        let bad: Vec<_> = i.log().into_iter().filter(|l| l.status != OK).collect();
        assert!(bad.is_empty(), "{}: {bad:?}", v.name);
    }
    assert_no_violations();
}

/// Every Real output's order-1 derivative at t0 = n DT of `drive` against the finite difference
/// of the output over a step of `delta`: with `reset`, the inputs set again at its end along
/// their motion (the rate along the master's motion, for an FMU whose outputs follow the inputs
/// as set); without, the outputs the step leaves under the FMU's own input model over it. The
/// forward difference over delta errs by delta y'' / 2 (and that over 2 delta by twice
/// that): so |fd(delta) - y'| <= 2 |fd(2 delta) - fd(delta)|, plus the rounding of the two values
/// (8 ulps each) over delta. The outputs named in `still` stay constant in this drive; every other
/// must move (a rate that is not 0), so that the check says something of each. Returns the
/// names with the derivative and the difference, for a report.
pub fn output_derivatives_are_the_rates_along_the_inputs(
    fmu: &'static Fmu,
    drive: &Drive,
    n: usize,
    delta: f64,
    still: &[&str],
    reset: bool,
) -> Vec<(String, f64, f64)> {
    let outs = real_outputs(fmu);
    let i = drive.start(fmu, "rates");
    drive.run(&i, n);
    let t0 = n as f64 * DT;
    drive.set_inputs(&i, t0, None);
    let y0 = outputs(&i);
    let vrs: Vec<u32> = outs.iter().map(|v| v.vr).collect();
    let mut rate = vec![f64::NAN; vrs.len()];
    let orders = vec![1; vrs.len()];
    // SAFETY: arrays of vrs.len() elements.
    let rc = i.call("fmi2GetRealOutputDerivatives", |f, c| unsafe {
        (f.get_real_output_derivatives)(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), rate.as_mut_ptr())
    });
    assert_eq!(rc, OK, "{:?}", i.log());
    let s = snapshot(&i);
    let mut after = Vec::new();
    for k in [1.0, 2.0] {
        restore(&i, s);
        assert_eq!(i.do_step(t0, k * delta), OK, "{:?}", i.log());
        if reset {
            drive.set_inputs(&i, t0 + k * delta, None);
        }
        after.push(outputs(&i));
    }
    free_state(&i, s);
    let mut report = Vec::new();
    for (j, v) in outs.iter().enumerate() {
        let fd1 = (after[0][j] - y0[j]) / delta;
        let fd2 = (after[1][j] - y0[j]) / (2.0 * delta);
        report.push((v.name.clone(), rate[j], fd1));
        if v.description.contains(CONSTANT_BETWEEN_POINTS) {
            assert_eq!(rate[j], 0.0, "{}: constant between communication points", v.name);
            continue;
        }
        let rounding = 8.0 * f64::EPSILON * (y0[j].abs() + after[0][j].abs()) / delta;
        let tol = 2.0 * (fd2 - fd1).abs() + rounding;
        assert!(
            (fd1 - rate[j]).abs() <= tol,
            "{}: derivative {:e}, finite difference {fd1:e} (over 2 delta {fd2:e}), tolerance {tol:e}",
            v.name,
            rate[j]
        );
        if still.contains(&v.name.as_str()) {
            assert!(
                rate[j] == 0.0 && fd1 == 0.0,
                "{} moves in this drive: {} {fd1}",
                v.name,
                rate[j]
            );
        } else {
            assert!(
                rate[j] != 0.0,
                "{} does not move in this drive: the check says nothing of it",
                v.name
            );
        }
    }
    assert_no_violations();
    report
}

/// A master's rounded time, as OMSimulator's: it sums n steps of DT (10 000 x 1 ms gives
/// 10 - 1.03e-13 s) while the FMU keeps n DT, then takes the rest r as a last step. Across that
/// step, the inputs set at both ends along their motion, an output moves by what the step's
/// physics and rounding make of it, no more:
///
/// * linearly in r: the change across a step of 2 r is twice that across r, to the rounding
///   below (an output that loses something the short step should not touch moves as much over
///   either step; one whose input model divides by the step, by half as much over 2 r);
/// * by at most its rate over the step (4 times the rate over the last regular step, an
///   independent estimate), plus |y| r / DT (an input model that estimates rates from the
///   samples by divided differences over its last step sees them change by r / DT relatively
///   when the span grows by r), plus the rounding.
///
/// The rounding is measured where nothing is short: of the inputs, the change that 4-ulp changes
/// of each input make at the last regular communication point, summed (4 ulps: the rounding
/// floor of a difference of two values); of the step itself (the state a step leaves carries
/// rounding, however short the step), twice the largest difference between the outputs after
/// steps of r and of 2 r, ..., 8 r under the FMU's own input model (no new inputs), less their
/// rates over the difference; and 8 ulps of the output. Outputs constant between communication
/// points are left out. Returns, per output, the change across the short step and its bound.
pub fn a_rounding_step_moves_the_outputs_by_their_rates_only(
    fmu: &'static Fmu,
    drive: &Drive,
    n: usize,
) -> Vec<(String, f64, f64)> {
    let outs = real_outputs(fmu);
    let i = drive.start(fmu, "rounding");
    let mut t = 0.0;
    let mut y0 = Vec::new();
    for k in 0..n {
        drive.set_inputs(&i, t, None);
        if k == n - 1 {
            y0 = outputs(&i);
        }
        assert_eq!(i.do_step(t, DT), OK, "step at {t}: {:?}", i.log());
        t += DT;
    }
    let rest = n as f64 * DT - t;
    assert!(rest > 0.0 && rest < 1e-12, "the sum of {n} steps of {DT} s is {t:?}");
    let unset = snapshot(&i);
    drive.set_inputs(&i, t, None);
    let y1 = outputs(&i);
    let rate: Vec<f64> = y1.iter().zip(&y0).map(|(a, b)| (a - b) / DT).collect();
    let mut inputs = vec![0.0; outs.len()];
    for k in 0..drive.inputs_at(fmu, t).len() {
        restore(&i, unset);
        drive.set_inputs(&i, t, Some((k, 4)));
        for (r, (a, b)) in inputs.iter_mut().zip(outputs(&i).iter().zip(&y1)) {
            *r += (a - b).abs();
        }
    }
    restore(&i, unset);
    drive.set_inputs(&i, t, None);
    let set = snapshot(&i);
    // After steps of k r: under the FMU's own input model (own), and with the inputs set at the
    // step's end (moved); k = 1 is the master's last step.
    let (mut own, mut moved) = (Vec::new(), Vec::new());
    for k in 1..=8 {
        let h = k as f64 * rest;
        restore(&i, set);
        assert_eq!(i.do_step(t, h), OK, "a step of {k} x {rest:e} s: {:?}", i.log());
        own.push(outputs(&i));
        if k <= 2 {
            drive.set_inputs(&i, t + h, None);
            moved.push(outputs(&i));
        }
    }
    free_state(&i, set);
    free_state(&i, unset);
    let mut report = Vec::new();
    for (j, v) in outs.iter().enumerate() {
        if v.description.contains(CONSTANT_BETWEEN_POINTS) {
            continue;
        }
        let change = [moved[0][j] - y1[j], moved[1][j] - y1[j]];
        let stepping = (2..=8)
            .map(|k| (own[k - 1][j] - own[0][j] - (k - 1) as f64 * rest * rate[j]).abs())
            .fold(0.0, f64::max);
        let ulps = 8.0 * f64::EPSILON * y1[j].abs().max(moved[0][j].abs()).max(moved[1][j].abs());
        let rounding = inputs[j] + 2.0 * stepping + ulps;
        let bound = (4.0 * rate[j].abs() + y1[j].abs() / DT) * rest + rounding;
        report.push((v.name.clone(), change[0], bound));
        let context = || {
            format!(
                "{}: moved by {:e} over a step of {rest:e} s ({:?} -> {:?}) and by {:e} over twice that; its rate over \
                 the last step {:e}, the rounding of the inputs {:e} and of the step {stepping:e}",
                v.name, change[0], y1[j], moved[0][j], change[1], rate[j], inputs[j]
            )
        };
        assert!(
            (change[1] - 2.0 * change[0]).abs() <= 3.0 * rounding,
            "not linear in the step: {}",
            context()
        );
        assert!(change[0].abs() <= bound, "beyond the bound {bound:e}: {}", context());
    }
    assert_no_violations();
    report
}
