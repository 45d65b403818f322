//! DrillString's part of a serialized FMU state (the layer writes the frame around it): the
//! parameters, the inputs and their rates, the momentum given to the tool over the last step and
//! what was set since, and the string's state. Little-endian, versioned; every value read back is
//! checked.

use super::{Given, MAX_MAGNITUDE, StringFmu};
use drillstring_model::{DrillString, Params};
use fmi2::{FmuModel, StateReader, StateWriter};

/// Layout version of the serialized state (2: the stops' impulse applied since the last step; 3:
/// the interface damping and stiffness among the inputs, their momentum over the last step, and
/// whether the slopes' shares of the means and the tool's top motion were set).
const STATE_VERSION: u32 = 3;

pub(super) fn write(m: &StringFmu, w: &mut StateWriter) {
    w.u32(STATE_VERSION);
    for name in Params::NAMES {
        w.f64(m.params.get(name).unwrap_or(f64::NAN));
    }
    w.f64(m.omega0);
    w.f64(m.t0);
    w.f64(m.t);
    for v in m.u {
        w.f64(v);
    }
    for d in m.du {
        w.bool(d.is_some());
        w.f64(d.unwrap_or(0.0));
    }
    w.bool(m.started);
    w.bool(m.means_set);
    w.bool(m.slopes_set);
    w.bool(m.tool_set);
    w.f64(m.stops_taken[0]);
    w.f64(m.stops_taken[1]);
    match m.given {
        Some(g) => {
            w.bool(true);
            w.f64(g.h);
            w.f64(g.momentum[0]);
            w.f64(g.momentum[1]);
            w.f64(g.shift[0]);
            w.f64(g.shift[1]);
            w.f64(g.implicit[0]);
            w.f64(g.implicit[1]);
        }
        None => w.bool(false),
    }
    match &m.string {
        Some(s) => {
            w.bool(true);
            w.u64(s.state().len() as u64);
            for &x in s.state() {
                w.f64(x);
            }
        }
        None => w.bool(false),
    }
}

pub(super) fn read(r: &mut StateReader<'_>) -> Result<StringFmu, String> {
    r.version("DrillString", STATE_VERSION)?;
    let mut fmu = <StringFmu as FmuModel>::new();
    for name in Params::NAMES {
        let v = r.finite()?;
        fmu.params.set(name, v);
    }
    fmu.params.validate().map_err(|e| format!("FMU state: {e}"))?;
    fmu.omega0 = r.finite()?;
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
        *d = set.then_some(v);
    }
    fmu.started = r.bool()?;
    fmu.means_set = r.bool()?;
    fmu.slopes_set = r.bool()?;
    fmu.tool_set = r.bool()?;
    fmu.stops_taken = [r.finite()?, r.finite()?];
    if r.bool()? {
        let h = r.finite()?;
        if h <= 0.0 {
            return Err(format!("FMU state: a last step of length {h}"));
        }
        fmu.given = Some(Given {
            h,
            momentum: [r.finite()?, r.finite()?],
            shift: [r.finite()?, r.finite()?],
            implicit: [r.finite()?, r.finite()?],
        });
    }
    if r.bool()? {
        let n = r.u64()?;
        if n > 1 << 16 {
            return Err(format!("FMU state: a string of {n} state variables"));
        }
        let mut x = Vec::with_capacity(n as usize);
        for _ in 0..n {
            x.push(r.finite()?);
        }
        fmu.string = Some(DrillString::with_state(&fmu.params, &x).map_err(|e| format!("FMU state: {e}"))?);
    } else if fmu.started {
        return Err("FMU state: stepped, but without a string".into());
    }
    Ok(fmu)
}
