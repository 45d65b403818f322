//! FMU states: the snapshots an instance holds by handle (fmi2GetFMUstate, fmi2SetFMUstate,
//! fmi2FreeFMUstate and FMI 3.0's fmi3GetFMUState, ...) and their byte format
//! (fmi2SerializeFMUstate, fmi2DeSerializeFMUstate, fmi3SerializeFMUState, ...): the standard's
//! magic and format version ([`Frame`]), the hash of the GUID or instantiation token, the total
//! length, the lifecycle state and the clock, the model's own versioned section, and a checksum.
//! Every read checks lengths; a state this layer could not have written is refused with the field
//! and its value.

use crate::bytes::{StateReader, StateWriter};
use crate::clock::Clock;
use crate::lifecycle::LifeState;
use crate::model::FmuModel;
use crate::xml::fnv1a64;
use std::collections::HashMap;

/// What sets the serialized FMU states of one standard apart: the magic bytes, the version of the
/// layout, and the lifecycle states (bit masks of [`LifeState::bit`]) that are the standard's
/// (`known`) and that a state may hold (`held`).
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    pub magic: &'static [u8; 8],
    pub version: u32,
    pub known: u16,
    pub held: u16,
}

/// An FMU state (fmi2GetFMUstate): everything needed to continue identically.
#[derive(Clone)]
pub(crate) struct Snapshot<M> {
    pub(crate) life: LifeState,
    pub(crate) clock: Clock,
    pub(crate) model: M,
}

/// The FMU states an instance handed out, by the handle the importer holds: the address of the
/// box, stable while it lives here. A handle not in the map is not ours, or freed.
pub(crate) struct States<M> {
    map: HashMap<usize, Box<Snapshot<M>>>,
}

impl<M> States<M> {
    pub(crate) fn new() -> Self {
        Self { map: HashMap::new() }
    }

    /// Stores `snap` over the state `handle` if it is one of ours, else as a new one.
    pub(crate) fn store(&mut self, handle: Option<usize>, snap: Snapshot<M>) -> usize {
        if let Some(h) = handle
            && let Some(slot) = self.map.get_mut(&h)
        {
            **slot = snap;
            return h;
        }
        let b = Box::new(snap);
        let h = &*b as *const Snapshot<M> as usize;
        self.map.insert(h, b);
        h
    }

    pub(crate) fn get(&self, handle: usize) -> Option<&Snapshot<M>> {
        self.map.get(&handle).map(|b| &**b)
    }

    pub(crate) fn remove(&mut self, handle: usize) {
        self.map.remove(&handle);
    }
}

/// The bytes of an FMU state in `frame` (fmi2SerializeFMUstate), for the FMU of GUID or
/// instantiation token `id`.
pub(crate) fn serialize<M: FmuModel>(frame: &Frame, id: &str, snap: &Snapshot<M>) -> Vec<u8> {
    let mut w = StateWriter::default();
    w.bytes(frame.magic);
    w.u32(frame.version);
    w.u64(fnv1a64(id.as_bytes(), 0));
    w.u64(0); // total length, patched below
    w.u8(snap.life as u8);
    let c = &snap.clock;
    w.bool(c.stop.is_some());
    w.f64(c.start);
    w.f64(c.stop.unwrap_or(0.0));
    w.f64(c.now);
    w.f64(c.anchor);
    w.f64(c.h);
    w.u64(c.n);
    let at = w.buf.len();
    w.u64(0); // model length, patched below
    snap.model.write_state(&mut w);
    let model_len = (w.buf.len() - at - 8) as u64;
    w.buf[at..at + 8].copy_from_slice(&model_len.to_le_bytes());
    let total = (w.buf.len() + 8) as u64;
    w.buf[20..28].copy_from_slice(&total.to_le_bytes());
    let sum = fnv1a64(&w.buf, 0);
    w.u64(sum);
    w.buf
}

/// The FMU state of bytes that [`serialize`] could have written in `frame`; anything else is an
/// error naming the field and its value. `name` names the lifecycle states; `id` as for
/// [`serialize`].
pub(crate) fn deserialize<M: FmuModel>(
    frame: &Frame,
    id: &str,
    name: fn(LifeState) -> &'static str,
    bytes: &[u8],
) -> Result<Snapshot<M>, String> {
    if bytes.len() < 36 {
        return Err(format!("{} bytes are too few for an FMU state", bytes.len()));
    }
    let mut r = StateReader::new(bytes);
    if r.take(8)? != frame.magic {
        return Err("not an FMU state of this layer (wrong magic bytes)".into());
    }
    let version = r.u32()?;
    if version != frame.version {
        return Err(format!(
            "FMU state format version {version}, this binary reads {}",
            frame.version
        ));
    }
    if r.u64()? != fnv1a64(id.as_bytes(), 0) {
        return Err("FMU state of another FMU or version (GUID hash differs)".into());
    }
    let total = r.u64()?;
    if total != bytes.len() as u64 {
        return Err(format!("FMU state says {total} bytes, {} given", bytes.len()));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    if fnv1a64(body, 0).to_le_bytes() != sum {
        return Err("FMU state checksum mismatch (corrupted bytes)".into());
    }
    let life = LifeState::from_u8(r.u8()?)
        .filter(|l| frame.known & l.bit() != 0)
        .ok_or("invalid lifecycle state")?;
    if frame.held & life.bit() == 0 {
        return Err(format!("an FMU state cannot hold lifecycle state {}", name(life)));
    }
    let stop_defined = r.bool()?;
    let start = r.f64()?;
    let stop = r.f64()?;
    let clock = Clock {
        start,
        stop: stop_defined.then_some(stop),
        now: r.f64()?,
        anchor: r.f64()?,
        h: r.f64()?,
        n: r.u64()?,
    };
    if ![clock.start, stop, clock.now, clock.anchor, clock.h]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err("FMU state holds a non-finite time".into());
    }
    let model_len = r.u64()?;
    let model_end = bytes.len() - 8;
    if r.pos > model_end || model_len != (model_end - r.pos) as u64 {
        return Err("FMU state model section has the wrong length".into());
    }
    clock.check()?;
    if matches!(life, LifeState::Instantiated | LifeState::InitializationMode) && clock.n != 0 {
        return Err(format!("FMU state: {} steps taken in state {}", clock.n, name(life)));
    }
    let mut mr = StateReader::new(&bytes[r.pos..model_end]);
    let model = M::read_state(&mut mr)?;
    mr.finish()?;
    if let Some(t) = model.time()
        && t != clock.now
    {
        return Err(format!(
            "FMU state: the model is at t = {t:?}, its clock at t = {:?}",
            clock.now
        ));
    }
    Ok(Snapshot { life, clock, model })
}
