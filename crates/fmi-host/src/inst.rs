//! One instance of the FMU under test with its callbacks and log recorder: the calls a host makes
//! on it, each timed against the FMU's limit.

use crate::c_api::{CO_SIMULATION, CallbackFunctions, Component, Fns, OK, Status};
use crate::fmu::Fmu;
use crate::log::{self, LogLine, Recorder};
use std::ffi::{CString, c_int};

/// The communication step of the cases.
pub const DT: f64 = 1e-3;

pub struct Inst {
    pub fmu: &'static Fmu,
    pub c: Component,
    pub rec: Box<Recorder>,
    pub cb: Box<CallbackFunctions>,
    pub name: CString,
    freed: bool,
}

// SAFETY: an FMI instance may be used from another thread as long as calls on it are serialized;
// an Inst is used by one thread at a time.
unsafe impl Send for Inst {}

impl Fmu {
    /// An instance (`None` if fmi2Instantiate returns NULL) with its own recorder.
    pub fn try_inst(&'static self, name: &str, logging_on: bool) -> Option<Inst> {
        let rec = Recorder::new();
        let cb = log::callbacks(&rec);
        let name = CString::new(name).unwrap();
        let resources = CString::new(format!("file://{}/fmu/resources", self.target.manifest_dir)).unwrap();
        let guid = self.guid.as_ptr();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            (self.f.instantiate)(
                name.as_ptr(),
                CO_SIMULATION,
                guid,
                resources.as_ptr(),
                &*cb,
                0,
                logging_on as c_int,
            )
        };
        let inst = Inst {
            fmu: self,
            c,
            rec,
            cb,
            name,
            freed: c.is_null(),
        };
        (!c.is_null()).then_some(inst)
    }

    /// An instance with debug logging off: errors must be logged all the same (FMI 2.0 s.2.1.3),
    /// and nothing else may be.
    pub fn inst(&'static self, name: &str) -> Inst {
        self.try_inst(name, false).expect("fmi2Instantiate returned NULL")
    }

    /// Instantiated, set up from t = 0, `params` set in initialization mode, initialized.
    pub fn initialized(&'static self, name: &str, stop: Option<f64>, params: &[(&str, f64)]) -> Inst {
        let i = self.inst(name);
        assert_eq!(i.setup(0.0, stop), OK);
        assert_eq!(i.enter_init(), OK);
        for (p, v) in params {
            assert_eq!(i.set(p, *v), OK, "{name}: {p} = {v}: {:?}", i.log());
        }
        assert_eq!(i.exit_init(), OK, "{name}: {:?}", i.log());
        i
    }
}

impl Inst {
    pub fn log(&self) -> Vec<LogLine> {
        self.rec.lines.lock().unwrap().clone()
    }
    pub fn take_log(&self) -> Vec<LogLine> {
        self.rec.take()
    }
    /// The log lines with status fmi2Warning or worse.
    pub fn take_problems(&self) -> Vec<LogLine> {
        self.take_log().into_iter().filter(|l| l.status != OK).collect()
    }

    /// Runs a call on the raw functions, timed.
    pub fn call<R>(&self, what: &str, body: impl FnOnce(&Fns, Component) -> R) -> R {
        let limit = self.fmu.settings.call_time_limit;
        log::timed(
            limit,
            || format!("{what} on {:?}", self.name),
            || body(&self.fmu.f, self.c),
        )
    }
    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        let (defined, stop) = (stop.is_some() as c_int, stop.unwrap_or(0.0));
        // SAFETY: a live instance.
        self.call("fmi2SetupExperiment", |f, c| unsafe {
            (f.setup_experiment)(c, 0, 0.0, start, defined, stop)
        })
    }
    pub fn enter_init(&self) -> Status {
        // SAFETY: a live instance.
        self.call("fmi2EnterInitializationMode", |f, c| unsafe {
            (f.enter_initialization_mode)(c)
        })
    }
    pub fn exit_init(&self) -> Status {
        // SAFETY: a live instance.
        self.call("fmi2ExitInitializationMode", |f, c| unsafe {
            (f.exit_initialization_mode)(c)
        })
    }
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: a live instance.
        self.call(&format!("fmi2DoStep({t:?}, {h:?})"), |f, c| unsafe {
            (f.do_step)(c, t, h, 1)
        })
    }
    pub fn terminate(&self) -> Status {
        // SAFETY: a live instance.
        self.call("fmi2Terminate", |f, c| unsafe { (f.terminate)(c) })
    }
    pub fn reset(&self) -> Status {
        // SAFETY: a live instance.
        self.call("fmi2Reset", |f, c| unsafe { (f.reset)(c) })
    }
    pub fn set_reals(&self, vrs: &[u32], vals: &[f64]) -> Status {
        assert_eq!(vrs.len(), vals.len());
        // SAFETY: arrays of vrs.len() elements.
        self.call("fmi2SetReal", |f, c| unsafe {
            (f.set_real)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
        })
    }
    pub fn set_integers(&self, vrs: &[u32], vals: &[c_int]) -> Status {
        assert_eq!(vrs.len(), vals.len());
        // SAFETY: arrays of vrs.len() elements.
        self.call("fmi2SetInteger", |f, c| unsafe {
            (f.set_integer)(c, vrs.as_ptr(), vrs.len(), vals.as_ptr())
        })
    }
    /// Sets the variable called `name` with fmi2SetReal or fmi2SetInteger, by its XML type.
    pub fn set(&self, name: &str, v: f64) -> Status {
        let var = self.fmu.md.var(name);
        match var.ty.as_str() {
            "Real" => self.set_reals(&[var.vr], &[v]),
            "Integer" => self.set_integers(&[var.vr], &[v as c_int]),
            t => panic!("{name} is of type {t}"),
        }
    }
    /// The function a set of `name` goes through.
    pub fn setter(&self, name: &str) -> &'static str {
        if self.fmu.md.var(name).ty == "Integer" {
            "fmi2SetInteger"
        } else {
            "fmi2SetReal"
        }
    }
    pub fn set_real(&self, name: &str, v: f64) -> Status {
        self.set_reals(&[self.fmu.md.vr(name)], &[v])
    }
    pub fn get_reals(&self, vrs: &[u32]) -> (Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = self.call("fmi2GetReal", |f, c| unsafe {
            (f.get_real)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        });
        (s, out)
    }
    pub fn get_real(&self, name: &str) -> f64 {
        let (s, v) = self.get_reals(&[self.fmu.md.vr(name)]);
        assert_eq!(s, OK, "fmi2GetReal({name}): {:?}", self.log());
        v[0]
    }
    pub fn get_integers(&self, vrs: &[u32]) -> (Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = self.call("fmi2GetInteger", |f, c| unsafe {
            (f.get_integer)(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        });
        (s, out)
    }
    /// Every Real output, from the XML.
    pub fn outputs(&self) -> (Status, Vec<f64>) {
        self.get_reals(&self.fmu.md.output_vrs().0)
    }
    /// Sets the host's ordinary inputs at t ([`Fmu::inputs_at`]), then steps from t by DT.
    pub fn step_from(&self, t: f64) -> Status {
        let (vrs, vals) = self.fmu.inputs_at(t);
        assert_eq!(self.set_reals(&vrs, &vals), OK, "{:?}", self.log());
        self.do_step(t, DT)
    }
    /// fmi2FreeInstance, once.
    pub fn free(&mut self) {
        if !self.freed {
            // SAFETY: a live instance, freed once.
            unsafe { (self.fmu.f.free_instance)(self.c) };
            self.freed = true;
        }
    }
    /// Marks the instance as freed by a call the test made itself.
    pub fn forget(&mut self) {
        self.freed = true;
    }
}

impl Drop for Inst {
    /// fmi2FreeInstance before the recorder goes (the fields drop after this).
    fn drop(&mut self) {
        self.free();
    }
}
