//! BitRock as an FMI 2.0 Co-Simulation model: [`RockFmu`], the [`FmuModel`] on the model's
//! [`BitRock`], dispatching on the variable table of [`crate::table`], and its part of a
//! serialized FMU state.
//!
//! The law is evaluated at instants: the outputs are the loads for the bit's motion as set, at
//! the current time. A step from t accepts the bit's motion set at t into the law's history (the
//! rock surface the cutting law remembers) and moves the time to the end of the step. Before the
//! first step the law is made (on the first read or step) with the bit where the inputs put it.
//!
//! The input derivatives (order 1, for the next step, as the other FMUs take them) say how the
//! bit moves: the outputs' derivatives are the loads' rates along that motion by the chain rule
//! ([`BitRock::rates`]), an input without a derivative held (rate 0).

use crate::table::{INPUTS, MODEL_INFO, REAL_OUTPUTS};
use bitrock_model::{Bit, BitRock, Params};
use fmi2::variables::{ModelInfo, Variable};
use fmi2::{FmuModel, StateReader, StateWriter, Taken};
use std::fmt;

/// Inputs and parameters beyond this magnitude are refused as absurd.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// Layout version of the serialized state (2: the input derivatives).
const STATE_VERSION: u32 = 2;

/// The most history points a serialized state may hold (the law prunes to one blade pass).
const MAX_HISTORY: u64 = 1 << 24;

/// The BitRock FMU model.
#[derive(Clone, Debug)]
pub struct RockFmu {
    params: Params,
    t0: f64,
    /// The bit's motion as last set: Phi_bit, omega_bit, U_bit, v_bit.
    u: [f64; INPUTS.len()],
    /// The first derivatives set for the next step.
    du: [Option<f64>; INPUTS.len()],
    /// The law now (`None` before the first read or step, and after a set before it).
    rock: Option<BitRock>,
    started: bool,
    t: f64,
    /// What reads show: every Real output for the law and the bit's motion as they are, computed
    /// once for both (`None` after anything changed them).
    view: Option<[f64; REAL_OUTPUTS.len()]>,
}

fn unknown(var: &Variable) -> String {
    format!("{} is not handled by this model", var.name)
}

/// The position of the Real output with value reference `vr` in [`REAL_OUTPUTS`] (sorted and
/// without gaps).
fn output_index(vr: u32) -> Option<usize> {
    let k = vr.checked_sub(REAL_OUTPUTS[0].var.vr)? as usize;
    REAL_OUTPUTS.get(k).filter(|r| r.var.vr == vr).map(|_| k)
}

impl RockFmu {
    fn bit(&self) -> Bit {
        Bit {
            Phi: self.u[0],
            omega: self.u[1],
            U: self.u[2],
            v: self.u[3],
        }
    }

    /// Every Real output now ([`RockFmu::view`]).
    fn view(&mut self) -> Result<&[f64; REAL_OUTPUTS.len()], String> {
        if self.view.is_none() {
            let (t, bit) = (self.t, self.bit());
            let rock = self.rock()?;
            let loads = rock.loads(t, &bit);
            let mut out = [0.0; REAL_OUTPUTS.len()];
            for (o, r) in out.iter_mut().zip(&REAL_OUTPUTS) {
                *o = (r.get)(rock, t, &bit, &loads);
            }
            self.view = Some(out);
        }
        self.view
            .as_ref()
            .ok_or_else(|| "no outputs (inconsistent adapter state)".into())
    }

    /// The bit's motion as the input derivatives give it (0 where none is set).
    fn bit_rate(&self) -> Bit {
        let r = self.du.map(|d| d.unwrap_or(0.0));
        Bit {
            Phi: r[0],
            omega: r[1],
            U: r[2],
            v: r[3],
        }
    }

    fn rock(&mut self) -> Result<&mut BitRock, String> {
        if self.rock.is_none() {
            let r = BitRock::new(&self.params, self.t0, self.bit()).map_err(|e| e.to_string())?;
            self.rock = Some(r);
        }
        self.rock
            .as_mut()
            .ok_or_else(|| "no law (inconsistent adapter state)".into())
    }
}

impl FmuModel for RockFmu {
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
            t0: 0.0,
            u,
            du: [None; INPUTS.len()],
            rock: None,
            started: false,
            t: 0.0,
            view: None,
        }
    }

    fn setup(&mut self, t0: f64) {
        self.t0 = t0;
        self.t = t0;
        self.rock = None;
        self.view = None;
    }

    fn set_real(&mut self, var: &Variable, value: f64) -> Result<(), String> {
        if value.abs() > MAX_MAGNITUDE {
            return Err(format!("absurd magnitude (|value| > {MAX_MAGNITUDE:e})"));
        }
        if let Some(i) = INPUTS.iter().position(|v| v.vr == var.vr) {
            self.u[i] = value;
        } else {
            self.params.set(var.name, value).ok_or_else(|| unknown(var))?;
        }
        self.view = None;
        if !self.started {
            self.rock = None;
        }
        Ok(())
    }

    fn set_integer(&mut self, var: &Variable, value: i32) -> Result<(), String> {
        self.params
            .set(var.name, f64::from(value))
            .ok_or_else(|| unknown(var))?;
        self.view = None;
        if !self.started {
            self.rock = None;
        }
        Ok(())
    }

    fn set_input_derivative(&mut self, var: &Variable, _order: i32, value: f64) -> Result<Taken, String> {
        // The layer passes order 1 only (max_input_derivative_order).
        let i = INPUTS.iter().position(|v| v.vr == var.vr).ok_or_else(|| unknown(var))?;
        if value.abs() > MAX_MAGNITUDE {
            return Err(format!("absurd magnitude (|value| > {MAX_MAGNITUDE:e})"));
        }
        self.du[i] = Some(value);
        Ok(Taken::Used)
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.rock().map(|_| ())
    }

    fn get_real(&mut self, var: &Variable) -> Result<f64, String> {
        if let Some(k) = output_index(var.vr) {
            return Ok(self.view()?[k]);
        }
        if let Some(i) = INPUTS.iter().position(|v| v.vr == var.vr) {
            return Ok(self.u[i]);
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
        let v = self.params.get(var.name).ok_or_else(|| unknown(var))?;
        Ok(v as i32)
    }

    fn output_derivative(&mut self, var: &Variable, _order: i32) -> Result<f64, String> {
        // Order 1 only (max_output_derivative_order), of a Real output.
        let out = REAL_OUTPUTS
            .iter()
            .find(|r| r.var.vr == var.vr)
            .ok_or_else(|| unknown(var))?;
        let (t, bit, rate) = (self.t, self.bit(), self.bit_rate());
        Ok((out.rate)(&self.rock()?.rates(t, &bit, &rate)))
    }

    fn time(&self) -> Option<f64> {
        Some(self.t)
    }

    fn do_step(&mut self, t: f64, t_end: f64) -> Result<(), String> {
        let bit = self.bit();
        let mut next = self.rock()?.clone();
        next.accept(t, &bit);
        let loads = next.loads(t_end, &bit);
        if let Some(r) = REAL_OUTPUTS
            .iter()
            .find(|r| !(r.get)(&next, t_end, &bit, &loads).is_finite())
        {
            return Err(format!(
                "output {} is not finite after the step: the bit's motion {:?} is beyond what the law can represent",
                r.var.name, self.u
            ));
        }
        self.rock = Some(next);
        self.started = true;
        self.du = [None; INPUTS.len()];
        self.t = t_end;
        self.view = None;
        Ok(())
    }

    fn drain_events(&mut self, _sink: &mut dyn FnMut(&dyn fmt::Display)) {
        // The laws are regularized at zero speed: no events.
    }

    fn write_state(&self, w: &mut StateWriter) {
        w.u32(STATE_VERSION);
        for name in Params::NAMES {
            w.f64(self.params.get(name).unwrap_or(f64::NAN));
        }
        w.f64(self.t0);
        w.f64(self.t);
        for v in self.u {
            w.f64(v);
        }
        for d in self.du {
            w.bool(d.is_some());
            w.f64(d.unwrap_or(0.0));
        }
        w.bool(self.started);
        match &self.rock {
            Some(r) => {
                w.bool(true);
                let (scalars, history) = r.parts();
                w.u64(scalars.len() as u64);
                for x in scalars {
                    w.f64(x);
                }
                w.u64(history.len() as u64);
                for (phi, u) in history {
                    w.f64(phi);
                    w.f64(u);
                }
            }
            None => w.bool(false),
        }
    }

    fn read_state(r: &mut StateReader<'_>) -> Result<Self, String> {
        r.version("BitRock", STATE_VERSION)?;
        let mut fmu = Self::new();
        for name in Params::NAMES {
            let v = r.finite()?;
            fmu.params.set(name, v);
        }
        fmu.params.validate().map_err(|e| format!("FMU state: {e}"))?;
        fmu.t0 = r.finite()?;
        fmu.t = r.finite()?;
        for x in &mut fmu.u {
            *x = r.finite()?;
            if x.abs() > MAX_MAGNITUDE {
                return Err(format!("FMU state: an input of absurd magnitude {x:e}"));
            }
        }
        for d in &mut fmu.du {
            let set = r.bool()?;
            let v = r.finite()?;
            if v.abs() > MAX_MAGNITUDE {
                return Err(format!("FMU state: an input derivative of absurd magnitude {v:e}"));
            }
            *d = set.then_some(v);
        }
        fmu.started = r.bool()?;
        if r.bool()? {
            let n = r.u64()?;
            if n > 64 {
                return Err(format!("FMU state: {n} scalars of the law"));
            }
            let scalars = (0..n).map(|_| r.finite()).collect::<Result<Vec<_>, _>>()?;
            let m = r.u64()?;
            if m > MAX_HISTORY {
                return Err(format!("FMU state: a history of {m} points"));
            }
            let history = (0..m)
                .map(|_| Ok((r.finite()?, r.finite()?)))
                .collect::<Result<Vec<_>, String>>()?;
            let rock = BitRock::from_parts(&fmu.params, &scalars, &history).map_err(|e| format!("FMU state: {e}"))?;
            fmu.rock = Some(rock);
        } else if fmu.started {
            return Err("FMU state: stepped, but without a law".into());
        }
        Ok(fmu)
    }
}
