//! An FMI 2.0 host for the integration tests: the packaged FMU is unzipped and its XML parsed by
//! the `fmi` crate, and the shared library is called through the raw C bindings it loads
//! (`Fmi2Binding`, libloading), like any importer does.

#![allow(dead_code)]

use fmi::fmi2::binding as b;
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use std::ffi::{CStr, CString, c_char, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub const OK: u32 = b::fmi2Status_fmi2OK;
pub const ERROR: u32 = b::fmi2Status_fmi2Error;

/// The cdylib of this very build next to this test binary (target/<profile>/libasst.so).
///
/// `cargo test` builds the library as an rlib for the tests but does not refresh the cdylib, so
/// it is built here, once per test binary, with the profile of the running tests: an importer test
/// must never load a stale library.
pub fn cdylib_path() -> PathBuf {
    static SO: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    SO.get_or_init(|| {
        let exe = std::env::current_exe().expect("test executable");
        let dir = exe.parent().and_then(|d| d.parent()).expect("target/<profile>");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut cmd = std::process::Command::new(cargo);
        cmd.args(["build", "--lib", "--quiet", "--manifest-path"])
            .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"));
        if dir.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("run cargo build --lib");
        assert!(status.success(), "cargo build --lib failed");
        let so = dir.join("libasst.so");
        assert!(so.is_file(), "{} not built", so.display());
        so
    })
    .clone()
}

/// Packages the cdylib into `dir/ASST.fmu` with the package-fmu binary.
pub fn package(dir: &Path) -> PathBuf {
    let out = dir.join("ASST.fmu");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_package-fmu"))
        .arg("--binary")
        .arg(cdylib_path())
        .arg("--out")
        .arg(&out)
        .status()
        .expect("run package-fmu");
    assert!(status.success(), "package-fmu failed");
    out
}

/// A packaged and imported FMU: the unzipped archive, the parsed XML and the loaded library.
pub struct Fmu {
    pub import: Fmi2Import,
    pub binding: b::Fmi2Binding,
}

/// The archive, packaged once per test binary (under cargo's CARGO_TARGET_TMPDIR).
pub fn packaged() -> &'static Path {
    static FMU: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    FMU.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("fmu-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        package(&dir)
    })
}

pub fn load() -> Fmu {
    let path = packaged();
    let import: Fmi2Import = fmi::import::from_path(path).expect("import the FMU with the fmi crate");
    let binding = import.binding("ASST").expect("load binaries/linux64/ASST.so");
    Fmu { import, binding }
}

/// The value reference of a variable of the table.
pub fn vr(name: &str) -> u32 {
    asst::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// Log lines received: (status, category, message).
#[derive(Default)]
pub struct Log {
    pub lines: Mutex<Vec<(u32, String, String)>>,
}

impl Log {
    pub fn take(&self) -> Vec<(u32, String, String)> {
        std::mem::take(&mut *self.lines.lock().unwrap())
    }
}

/// The logger, declared with the one variadic argument the FMU passes (format "%s" and a
/// string). On x86-64 System V a variadic call passes its integer arguments in the same
/// registers as a non-variadic one, so this reads the text correctly.
unsafe extern "C" fn logger(
    env: *mut c_void,
    _name: *const c_char,
    status: u32,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    // SAFETY: env is the &Log given to fmi2Instantiate; the strings are the FMU's valid C strings.
    unsafe {
        let log = &*(env as *const Log);
        let fmt = CStr::from_ptr(format).to_string_lossy();
        assert_eq!(fmt, "%s", "the FMU must pass its message as %s");
        assert!(!category.is_null(), "NULL category");
        let cat = CStr::from_ptr(category).to_string_lossy().into_owned();
        let msg = CStr::from_ptr(text).to_string_lossy().into_owned();
        log.lines.lock().unwrap().push((status, cat, msg));
    }
}

type Logger6 = unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, *const c_char);
type LoggerVariadic = unsafe extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, ...);

/// One instance of the FMU.
pub struct Host<'a> {
    pub b: &'a b::Fmi2Binding,
    pub c: b::fmi2Component,
    pub log: Box<Log>,
    _callbacks: Box<b::fmi2CallbackFunctions>,
}

impl<'a> Host<'a> {
    pub fn new(fmu: &'a Fmu, name: &str, logging_on: bool) -> Self {
        Self::with_guid(fmu, name, &fmu.import.model_description().guid, logging_on).expect("fmi2Instantiate")
    }

    pub fn with_guid(fmu: &'a Fmu, name: &str, guid: &str, logging_on: bool) -> Option<Self> {
        let log = Box::<Log>::default();
        // SAFETY: same size and calling convention on x86-64 System V (see `logger`).
        let lg: b::fmi2CallbackLogger =
            Some(unsafe { std::mem::transmute::<Logger6, LoggerVariadic>(logger as Logger6) });
        let callbacks = Box::new(b::fmi2CallbackFunctions {
            logger: lg,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmu.binding.fmi2Instantiate(
                name.as_ptr(),
                b::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                0,
                logging_on as i32,
            )
        };
        if c.is_null() {
            return None;
        }
        Some(Self {
            b: &fmu.binding,
            c,
            log,
            _callbacks: callbacks,
        })
    }

    /// Instantiated to stepComplete at t0 with `params` (name, value) set in initialization mode.
    pub fn init(&self, t0: f64, stop: Option<f64>, params: &[(&str, f64)], inputs: &[f64; 4]) {
        unsafe {
            assert_eq!(
                self.b
                    .fmi2SetupExperiment(self.c, 0, 0.0, t0, stop.is_some() as i32, stop.unwrap_or(0.0)),
                OK
            );
            assert_eq!(self.b.fmi2EnterInitializationMode(self.c), OK);
        }
        for (n, v) in params {
            let var = asst::VARIABLES.iter().find(|x| x.name == *n).unwrap();
            let status = if var.ty == fmi2::variables::VarType::Integer {
                let (r, i) = ([var.vr], [*v as i32]);
                unsafe { self.b.fmi2SetInteger(self.c, r.as_ptr(), 1, i.as_ptr()) }
            } else {
                self.set_real(&[var.vr], &[*v])
            };
            assert_eq!(status, OK, "{n}");
        }
        assert_eq!(self.set_inputs(inputs), OK);
        assert_eq!(unsafe { self.b.fmi2ExitInitializationMode(self.c) }, OK);
    }

    pub fn set_inputs(&self, v: &[f64; 4]) -> u32 {
        self.set_real(&INPUTS.map(vr), v)
    }

    pub fn set_real(&self, vrs: &[u32], v: &[f64]) -> u32 {
        assert_eq!(vrs.len(), v.len());
        unsafe { self.b.fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }

    pub fn get_real(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe { self.b.fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(s, OK, "fmi2GetReal: {:?}", self.log.take());
        v
    }

    pub fn get_integer(&self, vrs: &[u32]) -> Vec<i32> {
        let mut v = vec![-1; vrs.len()];
        let s = unsafe { self.b.fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(s, OK, "fmi2GetInteger: {:?}", self.log.take());
        v
    }

    pub fn set_derivatives(&self, order: i32, v: &[f64; 4]) -> u32 {
        let vrs = INPUTS.map(vr);
        let orders = [order; 4];
        unsafe {
            self.b
                .fmi2SetRealInputDerivatives(self.c, vrs.as_ptr(), 4, orders.as_ptr(), v.as_ptr())
        }
    }

    /// The `order`-th derivatives of the top's motion alone (Phi_t, U_t).
    pub fn set_top_derivatives(&self, order: i32, d: [f64; 2]) -> u32 {
        let vrs = [vr("Phi_t"), vr("U_t")];
        unsafe {
            self.b
                .fmi2SetRealInputDerivatives(self.c, vrs.as_ptr(), 2, [order; 2].as_ptr(), d.as_ptr())
        }
    }

    pub fn output_derivatives(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let orders = vec![1; vrs.len()];
        let s = unsafe {
            self.b
                .fmi2GetRealOutputDerivatives(self.c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), v.as_mut_ptr())
        };
        (s, v)
    }

    pub fn do_step(&self, t: f64, h: f64) -> u32 {
        unsafe { self.b.fmi2DoStep(self.c, t, h, 1) }
    }

    pub fn get_state(&self) -> b::fmi2FMUstate {
        let mut s: b::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { self.b.fmi2GetFMUstate(self.c, &mut s) }, OK);
        s
    }

    pub fn set_state(&self, s: b::fmi2FMUstate) -> u32 {
        unsafe { self.b.fmi2SetFMUstate(self.c, s) }
    }

    pub fn free_state(&self, mut s: b::fmi2FMUstate) -> u32 {
        unsafe { self.b.fmi2FreeFMUstate(self.c, &mut s) }
    }

    pub fn serialize(&self, s: b::fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(unsafe { self.b.fmi2SerializedFMUstateSize(self.c, s, &mut n) }, OK);
        let mut bytes = vec![0u8; n];
        assert_eq!(
            unsafe {
                self.b
                    .fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr() as *mut c_char, n)
            },
            OK
        );
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8]) -> (u32, b::fmi2FMUstate) {
        let mut s: b::fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe {
            self.b
                .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s)
        };
        (st, s)
    }

    pub fn reset(&self) -> u32 {
        unsafe { self.b.fmi2Reset(self.c) }
    }
}

impl Drop for Host<'_> {
    fn drop(&mut self) {
        unsafe { self.b.fmi2FreeInstance(self.c) }
    }
}

pub const INPUTS: [&str; 4] = ["Phi_t", "U_t", "W_b", "T_b"];
pub const REAL_OUTPUTS: [&str; 10] = [
    "Phi_b", "U_b", "omega_b", "v_b", "dPhi", "dU", "T_e", "T_i", "T_top", "F_top",
];
pub const INT_OUTPUTS: [&str; 4] = ["state", "n_activations", "n_turns", "n_returns"];
