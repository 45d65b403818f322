//! The FMU-state calls of an instance (fmi2GetFMUstate and the five after it): the checks of
//! each, over the snapshots and bytes that `fmu_state` keeps.

use super::{Fail, Instance};
use crate::fmu_state::{Snapshot, deserialize, serialize};
use crate::lifecycle::allowed;
use crate::model::FmuModel;

impl<M: FmuModel> Instance<M> {
    /// Checks that `f` may be called now and that the model declares the capability it needs.
    fn allow_state(&mut self, f: &str, serialize: bool) -> Result<(), Fail> {
        self.allow(f, allowed::FMU_STATE)?;
        let caps = M::INFO.capabilities;
        if !caps.get_and_set_state || (serialize && !caps.serialize_state) {
            let what = if serialize {
                "canSerializeFMUstate"
            } else {
                "canGetAndSetFMUstate"
            };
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

    /// fmi2GetFMUstate: a new state for `None` (NULL on input), else the given one updated.
    pub fn get_fmu_state(&mut self, existing: Option<usize>) -> Result<usize, Fail> {
        const F: &str = "fmi2GetFMUstate";
        self.allow_state(F, false)?;
        if let Some(h) = existing {
            self.known_state(F, h)?;
        }
        let snap = self.snapshot();
        Ok(self.states.store(existing, snap))
    }

    pub fn set_fmu_state(&mut self, handle: usize) -> Result<(), Fail> {
        const F: &str = "fmi2SetFMUstate";
        self.allow_state(F, false)?;
        let Some(snap) = self.states.get(handle).cloned() else {
            return Err(self.unknown_state(F, handle));
        };
        self.life = snap.life;
        self.clock = snap.clock;
        self.model = snap.model;
        Ok(())
    }

    pub fn free_fmu_state(&mut self, handle: Option<usize>) -> Result<(), Fail> {
        const F: &str = "fmi2FreeFMUstate";
        self.allow_state(F, false)?;
        let Some(h) = handle else { return Ok(()) };
        self.known_state(F, h)?;
        self.states.remove(h);
        Ok(())
    }

    pub fn serialized_size(&mut self, handle: usize) -> Result<usize, Fail> {
        const F: &str = "fmi2SerializedFMUstateSize";
        self.allow_state(F, true)?;
        match self.states.get(handle) {
            Some(snap) => Ok(serialize(snap).len()),
            None => Err(self.unknown_state(F, handle)),
        }
    }

    pub fn serialize_fmu_state(&mut self, handle: usize, out: Option<&mut [u8]>) -> Result<(), Fail> {
        const F: &str = "fmi2SerializeFMUstate";
        self.allow_state(F, true)?;
        let Some(bytes) = self.states.get(handle).map(serialize) else {
            return Err(self.unknown_state(F, handle));
        };
        match out {
            Some(out) if out.len() == bytes.len() => {
                out.copy_from_slice(&bytes);
                Ok(())
            }
            Some(out) => {
                let n = out.len();
                Err(self.fail(F, format_args!("size = {n}, the state needs {} bytes", bytes.len())))
            }
            None => Err(self.fail(F, "serializedState is NULL")),
        }
    }

    /// fmi2DeSerializeFMUstate into a new state (`None`) or over an existing one.
    pub fn deserialize_fmu_state(&mut self, bytes: Option<&[u8]>, existing: Option<usize>) -> Result<usize, Fail> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.allow_state(F, true)?;
        let Some(bytes) = bytes else {
            return Err(self.fail(F, "serializedState is NULL"));
        };
        if let Some(h) = existing {
            self.known_state(F, h)?;
        }
        match deserialize::<M>(bytes) {
            Ok(snap) => Ok(self.states.store(existing, snap)),
            Err(m) => Err(self.fail(F, m)),
        }
    }
}
