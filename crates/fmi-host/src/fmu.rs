//! The FMU under test: what the calling crate says of it at compile time (its package, the
//! modelDescription.xml its build script wrote), what it says of its own drive, and the binary
//! loaded with `libloading` exactly as a C importer loads it.

use crate::c_api::Fns;
use crate::description::ModelDescription;
use std::ffi::CString;
use std::path::PathBuf;
use std::time::Duration;

/// What only the calling crate knows, at its compile time: [`target!`](crate::target) fills it
/// with that crate's `env!`s.
#[derive(Clone, Copy, Debug)]
pub struct Target {
    /// CARGO_PKG_NAME: the cdylib is `lib<package>.so` (dashes as underscores).
    pub package: &'static str,
    /// The modelDescription.xml the crate's build script wrote to its OUT_DIR.
    pub model_description: &'static str,
    /// CARGO_MANIFEST_DIR: the crate's directory (its C test hosts, the resource location).
    pub manifest_dir: &'static str,
    /// CARGO_TARGET_TMPDIR: where the host writes its temporary files.
    pub tmp_dir: &'static str,
}

/// The Real inputs of the host's ordinary step at time t, by name; the inputs it leaves out hold
/// their start values.
pub type Inputs = fn(f64) -> Vec<(&'static str, f64)>;

/// What the FMU crate says of its FMU beyond its XML.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// The inputs of the host's ordinary step; `None`: every input at its start value.
    pub inputs: Option<Inputs>,
    /// The longest any one call may take; a slower call is a violation.
    pub call_time_limit: Duration,
}

impl Settings {
    /// Every input at its start value; a guard against a call that hangs, not a speed target
    /// (those are figures, printed by the tests with `--nocapture` and by the benchmarks): a
    /// loaded 2-core machine must not fail it.
    pub const DEFAULT: Settings = Settings {
        inputs: None,
        call_time_limit: Duration::from_secs(10),
    };
}

pub struct Fmu {
    _lib: libloading::Library,
    pub f: Fns,
    pub md: ModelDescription,
    pub guid: CString,
    pub target: Target,
    pub settings: Settings,
}

impl Fmu {
    /// Loads the target's binary: `HOSTILE_FMU_SO` if set (another build, e.g. the packaged
    /// release library), else the cdylib cargo built next to the test binary.
    pub fn load(target: Target, settings: Settings) -> Fmu {
        let md = ModelDescription::parse(target.model_description);
        let so = so_path(&target);
        // SAFETY: loading the FMU binary runs no constructor beyond the Rust runtime's.
        let lib = unsafe { libloading::Library::new(&so) }.unwrap_or_else(|e| panic!("load {}: {e}", so.display()));
        let f = Fns::load(&lib);
        let guid = CString::new(md.guid.clone()).unwrap();
        Fmu {
            _lib: lib,
            f,
            md,
            guid,
            target,
            settings,
        }
    }

    /// The binary loaded.
    pub fn so_path(&self) -> PathBuf {
        so_path(&self.target)
    }

    pub fn manifest_dir(&self) -> PathBuf {
        PathBuf::from(self.target.manifest_dir)
    }

    /// A path for a temporary file of this test process: `name` with the process id.
    pub fn tmp_file(&self, name: &str) -> PathBuf {
        PathBuf::from(self.target.tmp_dir).join(format!("{}-{name}-{}", self.target.package, std::process::id()))
    }

    /// The XML written to a file, for a C host.
    pub fn model_description_file(&self) -> PathBuf {
        let p = self.tmp_file("modelDescription.xml");
        std::fs::write(&p, self.target.model_description).unwrap();
        p
    }

    /// The host's ordinary inputs at t: every Real input's value reference and value.
    pub fn inputs_at(&self, t: f64) -> (Vec<u32>, Vec<f64>) {
        let given = self.settings.inputs.map(|f| f(t)).unwrap_or_default();
        for (name, _) in &given {
            assert_eq!(self.md.var(name).causality, "input", "{name} is not an input");
        }
        self.md
            .by("Real", "input")
            .iter()
            .map(|v| {
                let value = given.iter().find(|(n, _)| *n == v.name).map(|(_, x)| *x);
                (v.vr, value.unwrap_or(v.start.unwrap_or(0.0)))
            })
            .unzip()
    }
}

/// `HOSTILE_FMU_SO`, or the cdylib next to the running test binary (target/<profile>/deps/ or
/// target/<profile>/).
fn so_path(target: &Target) -> PathBuf {
    if let Ok(p) = std::env::var("HOSTILE_FMU_SO") {
        return PathBuf::from(p);
    }
    let file = format!("lib{}.so", target.package.replace('-', "_"));
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    let found = [deps, deps.parent().unwrap()]
        .into_iter()
        .map(|d| d.join(&file))
        .find(|p| p.exists());
    found.unwrap_or_else(|| panic!("{file} not found next to {}; run `cargo build` first", exe.display()))
}

/// The [`Target`] of the crate that expands it.
#[macro_export]
macro_rules! target {
    () => {
        $crate::Target {
            package: env!("CARGO_PKG_NAME"),
            model_description: include_str!(concat!(env!("OUT_DIR"), "/modelDescription.xml")),
            manifest_dir: env!("CARGO_MANIFEST_DIR"),
            tmp_dir: env!("CARGO_TARGET_TMPDIR"),
        }
    };
}

/// Defines `fn fmu() -> &'static fmi_host::Fmu` in the calling test crate: its package's FMU,
/// loaded once, with the settings given (`inputs: f`, `call_time_limit: d`; the others as in
/// [`Settings::DEFAULT`]). Every call of the host goes through the `Fmu` it returns.
#[macro_export]
macro_rules! fmu_under_test {
    ($($setting:ident: $value:expr),* $(,)?) => {
        /// The FMU under test: this package's cdylib and the modelDescription.xml its build
        /// script wrote, loaded once as a C importer loads them.
        pub fn fmu() -> &'static $crate::Fmu {
            static FMU: ::std::sync::OnceLock<$crate::Fmu> = ::std::sync::OnceLock::new();
            FMU.get_or_init(|| {
                #[allow(clippy::needless_update)]
                let settings = $crate::Settings { $($setting: $value,)* ..$crate::Settings::DEFAULT };
                $crate::Fmu::load($crate::target!(), settings)
            })
        }
    };
}
