//! An FMU archive opened for co-simulation: its modelDescription.xml parsed, the binary for this
//! platform unpacked and loaded. Instances are made from it as often as a study needs, on any
//! thread, without unpacking again.
//!
//! Nothing is left behind: the binary is unpacked into a temporary directory that is removed as
//! soon as the library is loaded (on Linux and macOS a loaded library needs no file), unless the
//! archive has resources/, which an FMU may read at any time; then the directory lives as long as
//! the [`Fmu`] and is removed when it is dropped.

use std::io::{Cursor, Read};

use crate::description::Description;
use crate::ffi::{FmiError, Instance, Library, file_uri};

/// The `binaries/` folder and the library's extension for this platform (FMI 2.0 section 2.4;
/// aarch64 Linux by the name FMI 3.0 and FMPy use).
pub const PLATFORM: (&str, &str) = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    ("linux64", "so")
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    ("aarch64-linux", "so")
} else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
    ("win64", "dll")
} else if cfg!(target_os = "macos") {
    ("darwin64", "dylib")
} else {
    ("unsupported-platform", "so")
};

/// A loaded FMU.
pub struct Fmu {
    pub description: Description,
    /// Declared before `dir`: the library is unloaded before its directory goes.
    library: Library,
    /// fmuResourceLocation: the unpacked resources/, or the (removed) unpacking directory.
    resources: String,
    _dir: Option<tempfile::TempDir>,
}

impl Fmu {
    /// Opens the archive `bytes` (named `what` in messages).
    pub fn open(what: &str, bytes: &[u8]) -> Result<Self, String> {
        let mut zip =
            zip::ZipArchive::new(Cursor::new(bytes)).map_err(|e| format!("{what}: not an FMU archive: {e}"))?;
        let xml = {
            let mut entry = zip
                .by_name("modelDescription.xml")
                .map_err(|_| format!("{what}: the archive has no modelDescription.xml"))?;
            let mut text = String::new();
            entry
                .read_to_string(&mut text)
                .map_err(|e| format!("{what}: modelDescription.xml: {e}"))?;
            text
        };
        let description = Description::parse(&xml).map_err(|e| format!("{what}: modelDescription.xml: {e}"))?;
        let (platform, ext) = PLATFORM;
        let binary = format!("binaries/{platform}/{}.{ext}", description.model_identifier);
        let dir = tempfile::Builder::new()
            .prefix("asst-cosim-")
            .tempdir()
            .map_err(|e| format!("{what}: cannot create a temporary directory: {e}"))?;
        let unpack = |zip: &mut zip::ZipArchive<Cursor<&[u8]>>, name: &str| -> Result<(), String> {
            let mut entry = zip.by_name(name).map_err(|_| {
                format!("{what}: the archive has no {name}: the FMU is not built for this platform ({platform})")
            })?;
            let path = dir.path().join(name);
            std::fs::create_dir_all(path.parent().unwrap_or(dir.path())).map_err(|e| format!("{what}: {e}"))?;
            let mut out = std::fs::File::create(&path).map_err(|e| format!("{what}: {}: {e}", path.display()))?;
            std::io::copy(&mut entry, &mut out).map_err(|e| format!("{what}: {}: {e}", path.display()))?;
            Ok(())
        };
        unpack(&mut zip, &binary)?;
        let resources: Vec<String> = zip
            .file_names()
            .filter(|n| n.starts_with("resources/") && !n.ends_with('/'))
            .map(str::to_string)
            .collect();
        for name in &resources {
            // A name that leaves the directory is refused by zip's own check of enclosed names.
            if zip.by_name(name).ok().and_then(|e| e.enclosed_name()).is_none() {
                return Err(format!("{what}: the archive's entry {name} is not a relative path"));
            }
            unpack(&mut zip, name)?;
        }
        std::fs::create_dir_all(dir.path().join("resources")).map_err(|e| format!("{what}: {e}"))?;
        let library = Library::load(&dir.path().join(&binary)).map_err(|e| format!("{what}: {e}"))?;
        let resources_uri = file_uri(&dir.path().join("resources"));
        // A loaded library needs no file on Unix; without resources nothing else is read later.
        let keep = !resources.is_empty() || !cfg!(unix);
        Ok(Self {
            description,
            library,
            resources: resources_uri,
            _dir: if keep {
                Some(dir)
            } else {
                let _ = dir.close();
                None
            },
        })
    }

    /// A new instance called `name`.
    pub fn instantiate(&self, name: &str) -> Result<Instance<'_>, FmiError> {
        Instance::new(&self.library, name, &self.description.guid, &self.resources)
    }
}
