//! The ASST's part of a serialized FMU state (the layer writes the frame around it): the
//! parameters, the inputs as set, the sample history, the means over the last step, what the
//! adapter holds ([`Held`], as four flags and up to two tools) and each tool's [`Memory`].
//! Little-endian, versioned; every value read back is checked, and a state this adapter could
//! not have written is refused with the field and its value.

use super::input::Sample;
use super::{Held, MAX_MAGNITUDE, Split, ToolFmu, checked_derived, param_error};
use asst_model::{Energy, EventCounts, Inputs, Memory, Params, Signal, Slopes, Tool};
use fmi2::{FmuModel, StateReader, StateWriter};

/// Layout version (2: the previous sample without impulse flags, and the means over the last
/// step; 3: the tool's hold and law, the counts of the new events and the energy tallies; 4: the
/// top's inertia I_t and mass M_t among the parameters, the stops' shares of the means, the top's
/// jump over the last step; 5: the rock's slopes and their point among the inputs, the slopes in
/// each tool's memory and their shares of the means, the split loads read at the last step's
/// start).
const STATE_VERSION: u32 = 5;

fn write_signal(w: &mut StateWriter, s: &Signal) {
    for v in s.c {
        w.f64(v);
    }
    w.f64(s.harmonic.omega);
    w.f64(s.harmonic.a);
    w.f64(s.harmonic.b);
}

fn read_signal(r: &mut StateReader<'_>) -> Result<Signal, String> {
    let mut s = Signal::ZERO;
    for v in &mut s.c {
        *v = r.finite()?;
    }
    s.harmonic.omega = r.finite()?;
    s.harmonic.a = r.finite()?;
    s.harmonic.b = r.finite()?;
    // The FMU's inputs are quadratics over a step: it never holds a harmonic term.
    if !s.harmonic.is_zero() || s.harmonic.omega != 0.0 {
        return Err("FMU state holds a harmonic input term, which this FMU never creates".into());
    }
    Ok(s)
}

fn write_memory(w: &mut StateWriter, m: &Memory) {
    w.f64(m.t);
    w.f64(m.t_in);
    for s in [&m.inputs.Phi_t, &m.inputs.U_t, &m.inputs.W_b, &m.inputs.T_b] {
        write_signal(w, s);
    }
    w.bool(m.active);
    w.f64(m.x);
    w.f64(m.v);
    w.u64(m.counts.activations);
    w.u64(m.counts.turns);
    w.u64(m.counts.returns);
    w.u64(m.counts.reactivations);
    w.bool(m.held);
    w.f64(m.gap);
    w.bool(m.law_c);
    for n in [
        m.counts.sticks,
        m.counts.slips,
        m.counts.flanks,
        m.counts.stroke_ends,
        m.counts.bounces,
    ] {
        w.u64(n);
    }
    let e = &m.energy;
    for v in [e.W_top, e.W_bit, e.W_g, e.D_friction, e.D_damper, e.D_impact, e.E_start] {
        w.f64(v);
    }
    for v in m.slopes.W_b.iter().chain(&m.slopes.T_b).chain(&m.rock_anchor) {
        w.f64(*v);
    }
}

fn read_memory(r: &mut StateReader<'_>) -> Result<Memory, String> {
    let t = r.finite()?;
    let t_in = r.finite()?;
    let inputs = Inputs {
        Phi_t: read_signal(r)?,
        U_t: read_signal(r)?,
        W_b: read_signal(r)?,
        T_b: read_signal(r)?,
    };
    let active = r.bool()?;
    let x = r.finite()?;
    let v = r.finite()?;
    let (activations, turns, returns, reactivations) = (r.u64()?, r.u64()?, r.u64()?, r.u64()?);
    let held = r.bool()?;
    let gap = r.f64()?;
    let law_c = r.bool()?;
    let counts = EventCounts {
        activations,
        turns,
        returns,
        reactivations,
        sticks: r.u64()?,
        slips: r.u64()?,
        flanks: r.u64()?,
        stroke_ends: r.u64()?,
        bounces: r.u64()?,
    };
    let energy = Energy {
        W_top: r.finite()?,
        W_bit: r.finite()?,
        W_g: r.finite()?,
        D_friction: r.finite()?,
        D_damper: r.finite()?,
        D_impact: r.finite()?,
        E_start: r.finite()?,
    };
    let mut slopes = Slopes::ZERO;
    for v in slopes.W_b.iter_mut().chain(&mut slopes.T_b) {
        *v = r.finite()?;
        if v.abs() > MAX_MAGNITUDE {
            return Err(format!(
                "FMU state: a slope of the rock's loads of absurd magnitude {v:e}"
            ));
        }
    }
    let rock_anchor = [r.finite()?, r.finite()?];
    if t < t_in {
        return Err("FMU state: tool time before its input anchor".into());
    }
    if held && !(active && x > 0.0 && v == 0.0) {
        return Err(format!(
            "FMU state: a held tool must be activated with dPhi > 0 and dPhi_dot = 0 (active = {active}, dPhi = {x}, dPhi_dot = {v})"
        ));
    }
    Ok(Memory {
        t,
        t_in,
        inputs,
        active,
        x,
        v,
        held,
        gap,
        law_c,
        counts,
        energy,
        slopes,
        rock_anchor,
    })
}

fn write_tool(w: &mut StateWriter, tool: Option<&Tool>) {
    w.bool(tool.is_some());
    if let Some(t) = tool {
        write_memory(w, &t.memory());
    }
}

fn read_tool(r: &mut StateReader<'_>, p: Params) -> Result<Option<Box<Tool>>, String> {
    if !r.bool()? {
        return Ok(None);
    }
    let m = read_memory(r)?;
    // The deflection within the stops, and the gap to the end stop carried with it: x_max - dPhi
    // to the rounding of dPhi (infinite for an unlimited stroke).
    let x_max = checked_derived(&p)?.x_max;
    let gap_ok = if x_max.is_finite() {
        m.gap.is_finite() && (0.0..=x_max).contains(&m.gap) && (m.gap - (x_max - m.x)).abs() <= 1e-9 * x_max
    } else {
        m.gap == f64::INFINITY
    };
    if !(m.x >= 0.0 && m.x <= x_max * (1.0 + 1e-12) && gap_ok) {
        return Err(format!(
            "FMU state: dPhi = {} and the gap to the end stop {} do not fit the stroke (dPhi in [0, {x_max}], gap = {x_max} - dPhi)",
            m.x, m.gap
        ));
    }
    Tool::restore(p, &m).map(|t| Some(Box::new(t))).map_err(param_error)
}

/// What the adapter holds as the flags of the layout: stepped at least once, inputs applied to
/// the tool, something set since they were, an input set since the last step; then the tool and
/// the tool as the step left it, where the inputs are applied to a copy.
fn flags(held: &Held) -> ([bool; 4], Option<&Tool>, Option<&Tool>) {
    match held {
        Held::Unmade => ([false, false, true, false], None, None),
        Held::Made { tool } => ([false, true, false, false], Some(tool), None),
        Held::Stepped { tool } => ([true, false, false, false], Some(tool), None),
        Held::Set { end } => ([true, false, true, true], Some(end), None),
        Held::Applied { end, tool } => ([true, true, false, true], Some(tool), Some(end)),
    }
}

/// The held tool from the flags, the tool and its saved start; `None` when they contradict.
fn held(flags: [bool; 4], tool: Option<Box<Tool>>, base: Option<Box<Tool>>) -> Option<Held> {
    let [started, applied, stale, _] = flags;
    Some(match (started, tool) {
        (false, Some(tool)) if applied && !stale => Held::Made { tool },
        (false, _) => Held::Unmade,
        (true, None) => return None,
        (true, Some(tool)) => match (applied, stale, base) {
            (false, false, _) => Held::Stepped { tool },
            (false, true, _) => Held::Set { end: tool },
            (true, false, Some(end)) => Held::Applied { end, tool },
            // Inputs applied without a saved start: a step that failed part-way (the instance is
            // in error); reads show the tool as it is.
            (true, false, None) => Held::Applied {
                end: tool.clone(),
                tool,
            },
            (true, true, end) => Held::Set {
                end: end.unwrap_or(tool),
            },
        },
    })
}

pub(super) fn write(m: &ToolFmu, w: &mut StateWriter) {
    w.u32(STATE_VERSION);
    for name in Params::NAMES {
        w.f64(m.params.get(name).unwrap_or(f64::NAN));
    }
    w.f64(m.omega_t_start);
    w.f64(m.v_t_start);
    w.f64(m.t0);
    for v in m.u {
        w.f64(v);
    }
    for d in m.du.iter().flatten() {
        w.bool(d.is_some());
        w.f64(d.unwrap_or(0.0));
    }
    w.bool(m.prev.is_some());
    let s = m.prev.unwrap_or(Sample {
        t: 0.0,
        value: [0.0; 2],
    });
    for v in [s.t, s.value[0], s.value[1]] {
        w.f64(v);
    }
    w.bool(m.means.is_some());
    for v in m.means.unwrap_or_default() {
        w.f64(v);
    }
    w.f64(m.jump[0]);
    w.f64(m.jump[1]);
    w.bool(m.split_read.is_some());
    let s = m.split_read.unwrap_or_default();
    for v in s.loads.iter().chain(&s.J).chain(&s.C).chain(&s.top) {
        w.f64(*v);
    }
    w.bool(m.rock_point_set);
    let (flags, tool, base) = flags(&m.held);
    for f in flags {
        w.bool(f);
    }
    write_tool(w, tool);
    write_tool(w, base);
}

pub(super) fn read(r: &mut StateReader<'_>) -> Result<ToolFmu, String> {
    r.version("ASST", STATE_VERSION)?;
    let mut m = <ToolFmu as FmuModel>::new();
    for name in Params::NAMES {
        // Any finite value may be held before initialization; validity is checked where used.
        m.params.set(name, r.finite()?);
    }
    m.omega_t_start = r.finite()?;
    m.v_t_start = r.finite()?;
    m.t0 = r.finite()?;
    for v in &mut m.u {
        *v = r.finite()?;
    }
    for d in m.du.iter_mut().flatten() {
        let set = r.bool()?;
        let v = r.finite()?;
        *d = set.then_some(v);
    }
    let has_prev = r.bool()?;
    let prev = Sample {
        t: r.finite()?,
        value: [r.finite()?, r.finite()?],
    };
    m.prev = has_prev.then_some(prev);
    let has_means = r.bool()?;
    let mut means = [0.0; 6];
    for v in &mut means {
        *v = r.finite()?;
    }
    m.means = has_means.then_some(means);
    m.jump = [r.finite()?, r.finite()?];
    let has_split = r.bool()?;
    let mut s = Split::default();
    for v in s.loads.iter_mut().chain(&mut s.J).chain(&mut s.C).chain(&mut s.top) {
        *v = r.finite()?;
    }
    m.split_read = has_split.then_some(s);
    m.rock_point_set = r.bool()?;
    let flags = [r.bool()?, r.bool()?, r.bool()?, r.bool()?];
    let tool = read_tool(r, m.params)?;
    let base = read_tool(r, m.params)?;
    let started = flags[0];
    if started && tool.is_none() {
        return Err("FMU state: stepped but holds no tool".into());
    }
    // What fmi2SetReal bounds, a restored state holds within the same bounds.
    let values = m.u.iter().chain(m.du.iter().flatten().flatten());
    if let Some(v) = values
        .chain([&m.omega_t_start, &m.v_t_start])
        .find(|v| v.abs() > MAX_MAGNITUDE)
    {
        return Err(format!(
            "FMU state holds an input or start value of absurd magnitude, {v:e}"
        ));
    }
    if let (Some(tool), Some(base)) = (&tool, &base)
        && base.time() != tool.time()
    {
        return Err(format!(
            "FMU state: the tool is at t = {:?}, its saved start at t = {:?}",
            tool.time(),
            base.time()
        ));
    }
    if tool.as_ref().is_some_and(|tool| !started && tool.time() != m.t0) {
        return Err(format!(
            "FMU state: a tool not yet stepped is not at the start time {:?}",
            m.t0
        ));
    }
    let now = match &tool {
        Some(tool) if started => tool.time(),
        _ => m.t0,
    };
    if let Some(s) = m.prev
        && s.t >= now
    {
        return Err(format!(
            "FMU state: the previous sample at t = {:?} is not before t = {now:?}",
            s.t
        ));
    }
    if tool.is_some() {
        checked_derived(&m.params)?;
    }
    m.held = held(flags, tool, base).ok_or("FMU state: stepped but holds no tool")?;
    Ok(m)
}
