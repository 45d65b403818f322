//! The FMU-state calls of an instance (fmi2GetFMUstate and the five after it, FMI 3.0's
//! fmi3GetFMUState and the five after it): the checks of each, over the snapshots and bytes that
//! `fmu_state` keeps in the frame of the instance's standard.

use super::{Fail, Instance};
use crate::fmu_state::{Snapshot, deserialize, serialize};
use crate::lifecycle::LifeState;
use crate::model::FmuModel;

impl<M: FmuModel> Instance<M> {
    /// Checks that `f` may be called now and that the model declares the capability it needs.
    fn allow_state(&mut self, f: &str, serialize: bool) -> Result<(), Fail> {
        self.allow(f, self.std.allowed.fmu_state)?;
        let caps = M::INFO.capabilities;
        if !caps.get_and_set_state || (serialize && !caps.serialize_state) {
            let what = self.std.state_capabilities[serialize as usize];
            return Err(self.fail(f, format_args!("not provided ({what} = false)")));
        }
        Ok(())
    }

    fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            life: self.life,
            clock: self.clock,
            model: self.model.clone(),
        }
    }

    /// A handle that is not one of this instance's FMU states: logged, error state.
    fn unknown_state(&mut self, f: &str, handle: usize) -> Fail {
        self.fail(
            f,
            format_args!("FMU state {handle:#x} was not created by this instance, or has been freed"),
        )
    }

    /// Fails unless `handle` is one of this instance's FMU states.
    fn known_state(&mut self, f: &str, handle: usize) -> Result<(), Fail> {
        match self.states.get(handle) {
            Some(_) => Ok(()),
            None => Err(self.unknown_state(f, handle)),
        }
    }

    /// A snapshot of the instance (fmi2GetFMUstate): a new state for `None` (NULL on input), else
    /// the given one updated.
    pub fn take_state(&mut self, f: &str, existing: Option<usize>) -> Result<usize, Fail> {
        self.allow_state(f, false)?;
        if let Some(h) = existing {
            self.known_state(f, h)?;
        }
        let snap = self.snapshot();
        Ok(self.states.store(existing, snap))
    }

    /// The lifecycle state that the FMU state `handle` holds, if it is one of this instance's.
    pub fn state_life(&self, handle: usize) -> Option<LifeState> {
        self.states.get(handle).map(|s| s.life)
    }

    /// Restores the FMU state `handle` (fmi2SetFMUstate).
    pub fn restore_state(&mut self, f: &str, handle: usize) -> Result<(), Fail> {
        self.allow_state(f, false)?;
        let Some(snap) = self.states.get(handle).cloned() else {
            return Err(self.unknown_state(f, handle));
        };
        self.life = snap.life;
        self.clock = snap.clock;
        self.model = snap.model;
        Ok(())
    }

    /// Frees the FMU state `handle` (fmi2FreeFMUstate); `None` (NULL) frees nothing.
    pub fn drop_state(&mut self, f: &str, handle: Option<usize>) -> Result<(), Fail> {
        self.allow_state(f, false)?;
        let Some(h) = handle else { return Ok(()) };
        self.known_state(f, h)?;
        self.states.remove(h);
        Ok(())
    }

    /// The length of the serialized FMU state `handle` (fmi2SerializedFMUstateSize).
    pub fn state_size(&mut self, f: &str, handle: usize) -> Result<usize, Fail> {
        self.allow_state(f, true)?;
        let (frame, id) = (&self.std.frame, self.id);
        match self.states.get(handle) {
            Some(snap) => Ok(serialize(frame, id, snap).len()),
            None => Err(self.unknown_state(f, handle)),
        }
    }

    /// The FMU state `handle` serialized into `out`, which must have its length
    /// (fmi2SerializeFMUstate).
    pub fn state_bytes(&mut self, f: &str, handle: usize, out: Option<&mut [u8]>) -> Result<(), Fail> {
        self.allow_state(f, true)?;
        let (frame, id) = (&self.std.frame, self.id);
        let Some(bytes) = self.states.get(handle).map(|s| serialize(frame, id, s)) else {
            return Err(self.unknown_state(f, handle));
        };
        match out {
            Some(out) if out.len() == bytes.len() => {
                out.copy_from_slice(&bytes);
                Ok(())
            }
            Some(out) => {
                let n = out.len();
                Err(self.fail(f, format_args!("size = {n}, the state needs {} bytes", bytes.len())))
            }
            None => Err(self.fail(f, "serializedState is NULL")),
        }
    }

    /// An FMU state from bytes (fmi2DeSerializeFMUstate), into a new state (`None`) or over an
    /// existing one.
    pub fn state_from_bytes(&mut self, f: &str, bytes: Option<&[u8]>, existing: Option<usize>) -> Result<usize, Fail> {
        self.allow_state(f, true)?;
        let Some(bytes) = bytes else {
            return Err(self.fail(f, "serializedState is NULL"));
        };
        if let Some(h) = existing {
            self.known_state(f, h)?;
        }
        match deserialize::<M>(&self.std.frame, self.id, self.std.state_name, bytes) {
            Ok(snap) => Ok(self.states.store(existing, snap)),
            Err(m) => Err(self.fail(f, m)),
        }
    }
}
