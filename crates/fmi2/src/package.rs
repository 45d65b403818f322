//! Writing a `.fmu` archive (feature `package`), the same way for every FMU of the workspace and
//! either standard: modelDescription.xml, one binary per platform (FMI 2.0's
//! `binaries/linux64/<modelIdentifier>.so`, `binaries/win64/<modelIdentifier>.dll`, ...; FMI 3.0's
//! platform tuples `binaries/x86_64-linux/...`, section 2.5.1.4) and `documentation/`.

use crate::variables::ModelInfo;
use crate::xml::esc;
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

/// A platform of the archive's `binaries/` folder: its directory, the file name extension of its
/// library and the object format the library must have.
pub struct Platform {
    pub dir: &'static str,
    pub extension: &'static str,
    format: Format,
}

impl Platform {
    const fn new(dir: &'static str, extension: &'static str, format: Format) -> Self {
        Self { dir, extension, format }
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Format {
    ElfX86_64,
    ElfAarch64,
    PeX86_64,
    /// A Mach-O dylib, thin or universal (one binary for x86_64 and arm64).
    MachO,
}

impl Format {
    fn name(self) -> &'static str {
        match self {
            Format::ElfX86_64 => "an x86-64 ELF",
            Format::ElfAarch64 => "an AArch64 ELF",
            Format::PeX86_64 => "an x86-64 PE",
            Format::MachO => "a Mach-O",
        }
    }
}

/// The platforms an archive can carry: the FMI 2.0 standard's names, and `aarch64-linux`, FMI 3.0's
/// name for a platform FMI 2.0 does not name.
pub const PLATFORMS: [Platform; 4] = [
    Platform::new("linux64", "so", Format::ElfX86_64),
    Platform::new("win64", "dll", Format::PeX86_64),
    Platform::new("darwin64", "dylib", Format::MachO),
    Platform::new("aarch64-linux", "so", Format::ElfAarch64),
];

/// The platforms of an FMI 3.0 archive, by the platform tuples of FMI 3.0 (section 2.5.1.4):
/// a universal macOS dylib serves both darwin tuples.
pub const FMI3_PLATFORMS: [Platform; 5] = [
    Platform::new("x86_64-linux", "so", Format::ElfX86_64),
    Platform::new("x86_64-windows", "dll", Format::PeX86_64),
    Platform::new("x86_64-darwin", "dylib", Format::MachO),
    Platform::new("aarch64-darwin", "dylib", Format::MachO),
    Platform::new("aarch64-linux", "so", Format::ElfAarch64),
];

/// The platform named `dir` (`linux64`, `win64`, `darwin64`, `aarch64-linux`).
pub fn platform(dir: &str) -> Option<&'static Platform> {
    PLATFORMS.iter().find(|p| p.dir == dir)
}

/// The standard an archive is written for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    /// Its name in a page ("FMI 2.0").
    pub fn title(self) -> &'static str {
        match self {
            Version::Fmi2 => "FMI 2.0",
            Version::Fmi3 => "FMI 3.0",
        }
    }

    /// The platforms of `name` in this standard's archive: an FMI 2.0 name stands for the FMI 3.0
    /// tuples of the same platform (darwin64, a universal dylib, for both of macOS's) in an
    /// FMI 3.0 archive, so that one list of libraries serves both.
    pub fn platforms(self, name: &str) -> Vec<&'static Platform> {
        let tuples: &[&str] = match (self, name) {
            (Version::Fmi2, _) => return platform(name).into_iter().collect(),
            (Version::Fmi3, "linux64") => &["x86_64-linux"],
            (Version::Fmi3, "win64") => &["x86_64-windows"],
            (Version::Fmi3, "darwin64") => &["x86_64-darwin", "aarch64-darwin"],
            (Version::Fmi3, n) => return FMI3_PLATFORMS.iter().filter(|p| p.dir == n).collect(),
        };
        FMI3_PLATFORMS.iter().filter(|p| tuples.contains(&p.dir)).collect()
    }
}

/// The object format of a library from its header, if it is that of one of the [`PLATFORMS`].
fn format_of(bytes: &[u8]) -> Option<Format> {
    let u16_le = |at: usize| bytes.get(at..at + 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
    let u32_le = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    match bytes.get(..4)? {
        // ELF, 64-bit, little-endian; e_machine 62 (x86-64) or 183 (AArch64).
        [0x7f, b'E', b'L', b'F'] if bytes.get(4..6)? == [2, 1] => match u16_le(18)? {
            62 => Some(Format::ElfX86_64),
            183 => Some(Format::ElfAarch64),
            _ => None,
        },
        // MS-DOS stub, then at e_lfanew the PE signature and the machine 0x8664 (x86-64).
        [b'M', b'Z', ..] => {
            let pe = u32_le(0x3c)? as usize;
            (bytes.get(pe..pe + 4)? == b"PE\0\0" && u16_le(pe + 4)? == 0x8664).then_some(Format::PeX86_64)
        }
        // A universal binary (big-endian magic) or a 64-bit little-endian Mach-O.
        [0xca, 0xfe, 0xba, 0xbe] | [0xcf, 0xfa, 0xed, 0xfe] => Some(Format::MachO),
        _ => None,
    }
}

/// One platform's library in an archive.
pub struct Binary<'a> {
    pub platform: &'static Platform,
    /// The cdylib, which must have been built from the same table: it holds the GUID.
    pub bytes: &'a [u8],
}

/// What goes into one archive.
pub struct Fmu<'a> {
    pub info: &'a ModelInfo,
    /// The text of modelDescription.xml, with `guid` in it.
    pub model_description: &'a str,
    pub guid: &'a str,
    /// One library per platform, at least one.
    pub binaries: &'a [Binary<'a>],
    /// The documentation directory; without an index.html in it, [`minimal_index`] is shipped.
    pub documentation: Option<&'a Path>,
    /// The standard of `model_description`.
    pub version: Version,
}

/// An HTML page listing the variables of `info`: name, causality, unit and description.
pub fn minimal_index(info: &ModelInfo, version: Version) -> String {
    let mut rows = String::new();
    for v in info.variables {
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.causality.xml(),
            v.unit,
            esc(v.description)
        ));
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name} FMU</title></head><body>\n\
         <h1>{name}, {version} Co-Simulation</h1>\n<p>{description}</p>\n\
         <table border=\"1\"><tr><th>name</th><th>causality</th><th>unit</th><th>description</th></tr>\n{rows}</table>\n\
         </body></html>\n",
        name = esc(info.model_name),
        description = esc(info.description),
        version = version.title(),
    )
}

fn files_under(dir: &Path, prefix: &str, out: &mut Vec<(String, PathBuf)>) -> std::io::Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = format!("{prefix}{}", e.file_name().to_string_lossy());
        if e.file_type()?.is_dir() {
            files_under(&e.path(), &format!("{name}/"), out)?;
        } else {
            out.push((name, e.path()));
        }
    }
    Ok(())
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

/// Refuses a set of binaries that is empty, names a platform twice, or holds a library that is
/// not of its platform's format or lacks the GUID.
fn check_binaries(fmu: &Fmu<'_>) -> Result<(), String> {
    if fmu.binaries.is_empty() {
        return Err("no binary to ship".into());
    }
    for (i, b) in fmu.binaries.iter().enumerate() {
        let dir = b.platform.dir;
        if fmu.binaries[..i].iter().any(|o| o.platform.dir == dir) {
            return Err(format!("two binaries for {dir}"));
        }
        if format_of(b.bytes) != Some(b.platform.format) {
            return Err(format!("the {dir} binary is not {} library", b.platform.format.name()));
        }
        if !contains(b.bytes, fmu.guid.as_bytes()) {
            return Err(format!(
                "the {dir} binary does not contain the GUID {} of this modelDescription.xml: built from other sources?",
                fmu.guid
            ));
        }
    }
    Ok(())
}

/// Writes the archive to `out` (its directory created if missing). Entries are deflated with a
/// fixed timestamp, so the same inputs give the same bytes. Refuses a binary without the GUID or
/// not of its platform's format.
pub fn write(fmu: &Fmu<'_>, out: &Path) -> Result<(), String> {
    check_binaries(fmu)?;
    let mut docs = Vec::new();
    if let Some(dir) = fmu.documentation {
        files_under(dir, "documentation/", &mut docs).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    }
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(|e| format!("cannot create {}: {e}", parent.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    let err = |e: zip::result::ZipError| e.to_string();
    let io = |e: std::io::Error| e.to_string();
    zip.start_file("modelDescription.xml", opts).map_err(err)?;
    zip.write_all(fmu.model_description.as_bytes()).map_err(io)?;
    for b in fmu.binaries {
        let name = format!(
            "binaries/{}/{}.{}",
            b.platform.dir, fmu.info.model_identifier, b.platform.extension
        );
        zip.start_file(name, opts.unix_permissions(0o755)).map_err(err)?;
        zip.write_all(b.bytes).map_err(io)?;
    }
    if docs.iter().any(|(n, _)| n == "documentation/index.html") {
        for (name, path) in &docs {
            let bytes = std::fs::read(path).map_err(io)?;
            zip.start_file(name.as_str(), opts).map_err(err)?;
            zip.write_all(&bytes).map_err(io)?;
        }
    } else {
        zip.start_file("documentation/index.html", opts).map_err(err)?;
        zip.write_all(minimal_index(fmu.info, fmu.version).as_bytes())
            .map_err(io)?;
    }
    zip.finish().map_err(err)?;
    Ok(())
}

/// One modelDescription.xml of a model and the GUID or instantiation token in it.
pub struct Description<'a> {
    pub version: Version,
    pub text: &'a str,
    pub guid: &'a str,
}

/// What a model crate's `package-fmu` binary knows of itself, for [`command_line`].
pub struct Packager<'a> {
    pub info: &'a ModelInfo,
    /// Its FMI 2.0 description, and its FMI 3.0 one if it has one (written with `--fmi3`).
    pub fmi2: Description<'a>,
    pub fmi3: Option<Description<'a>>,
    /// The workspace root (where `target/` and `fmu/` are).
    pub root: &'a Path,
    /// The cargo package of the cdylib, built with `cargo build --release -p <package> --lib`.
    pub package: &'a str,
    /// The file name of the release cdylib under `target/release/` (`libasst.so`).
    pub library: &'a str,
    /// The documentation directory relative to the root, used when it holds an index.html (in
    /// the FMI 2.0 archive; the FMI 3.0 one gets [`minimal_index`]).
    pub documentation: Option<&'a str>,
}

const USAGE: &str = "usage: package-fmu [--fmi3] [--binary [PLATFORM=]PATH]... [--out PATH] [--doc DIR]
  --fmi3         the FMI 3.0 archive (default fmu/fmi3/<modelIdentifier>.fmu) with the FMI 3.0
                 modelDescription.xml and the same binaries under the FMI 3.0 platform tuples
  --binary PLATFORM=PATH  the cdylib to ship for PLATFORM, one of linux64, win64, darwin64 (a
                 universal x86_64 + arm64 dylib) and aarch64-linux, as
                 binaries/PLATFORM/<modelIdentifier>.{so,dll,dylib} (with --fmi3 under the tuples
                 x86_64-linux, x86_64-windows, x86_64-darwin and aarch64-darwin, aarch64-linux, which
                 it also takes); repeat it for each platform
  --binary PATH  the same as --binary linux64=PATH (default: build the cdylib with `cargo build
                 --release -p <package> --lib` and ship target/release/<library> for linux64)
  --out PATH     the archive to write (default fmu/<modelIdentifier>.fmu)
  --doc DIR      the documentation directory (default: the model's, if it holds index.html)";

/// `package-fmu [--binary [PLATFORM=]PATH]... [--out PATH] [--doc DIR]`: writes the model's `.fmu`.
/// Without `--binary` it runs `cargo build --release -p <package> --lib` first (cargo does not
/// rebuild a cdylib for `cargo run --bin`). Every binary must be built from the same sources: it
/// has to contain the GUID of the XML. Returns the process exit code, the message printed.
pub fn command_line(p: &Packager<'_>, args: impl IntoIterator<Item = String>) -> i32 {
    match package(p, args) {
        Ok(msg) => {
            println!("{msg}");
            0
        }
        Err(e) => {
            eprintln!("package-fmu: {e}");
            1
        }
    }
}

/// The platforms and path of a `--binary` value: `PLATFORM=PATH`, or a bare path for linux64.
fn binary_arg(version: Version, value: &str) -> Result<(Vec<&'static Platform>, PathBuf), String> {
    let (name, path) = match value.split_once('=') {
        Some((name, path)) if !name.contains(['/', '\\']) => (name, path),
        _ => ("linux64", value),
    };
    match version.platforms(name) {
        p if p.is_empty() => Err(format!("unknown platform {name} in --binary {value}\n{USAGE}")),
        p => Ok((p, PathBuf::from(path))),
    }
}

fn package(p: &Packager<'_>, args: impl IntoIterator<Item = String>) -> Result<String, String> {
    let id = p.info.model_identifier;
    let mut args: Vec<String> = args.into_iter().collect();
    let description = match args.iter().position(|a| a == "--fmi3") {
        Some(i) => {
            args.remove(i);
            p.fmi3.as_ref().ok_or("this model has no FMI 3.0 description")?
        }
        None => &p.fmi2,
    };
    let version = description.version;
    let mut binaries = Vec::new();
    let mut out = p.root.join(match version {
        Version::Fmi2 => format!("fmu/{id}.fmu"),
        Version::Fmi3 => format!("fmu/fmi3/{id}.fmu"),
    });
    let mut doc = p
        .documentation
        .filter(|_| version == Version::Fmi2)
        .map(|d| p.root.join(d))
        .filter(|d| d.join("index.html").is_file());
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{a} needs a value\n{USAGE}"));
        match a.as_str() {
            "--binary" => binaries.push(binary_arg(version, &value()?)?),
            "--out" => out = PathBuf::from(value()?),
            "--doc" => doc = Some(PathBuf::from(value()?)),
            "-h" | "--help" => return Err(USAGE.to_string()),
            _ => return Err(format!("unknown argument {a}\n{USAGE}")),
        }
    }
    if binaries.is_empty() {
        build_release(p)?;
        let path = p.root.join("target/release").join(p.library);
        binaries.push((version.platforms("linux64"), path));
    }
    let bytes = binaries
        .iter()
        .map(|(_, path)| std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display())))
        .collect::<Result<Vec<_>, _>>()?;
    let shipped: Vec<Binary<'_>> = binaries
        .iter()
        .zip(&bytes)
        .flat_map(|((platforms, _), bytes)| platforms.iter().map(move |platform| Binary { platform, bytes }))
        .collect();
    let fmu = Fmu {
        info: p.info,
        model_description: description.text,
        guid: description.guid,
        binaries: &shipped,
        documentation: doc.as_deref(),
        version,
    };
    write(&fmu, &out)?;
    let list: Vec<String> = shipped
        .iter()
        .map(|b| b.platform.dir)
        .zip(binaries.iter().flat_map(|(ps, path)| ps.iter().map(move |_| path)))
        .map(|(dir, path)| format!("{dir} {}", path.display()))
        .collect();
    let what = match version {
        Version::Fmi2 => "GUID",
        Version::Fmi3 => "instantiationToken",
    };
    Ok(format!(
        "wrote {} ({what} {}, binaries: {})",
        out.display(),
        description.guid,
        list.join(", ")
    ))
}

/// `cargo build --release -p <package> --lib` in the workspace, so that the default binary is
/// current.
fn build_release(p: &Packager<'_>) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = std::process::Command::new(cargo)
        .args(["build", "--release", "--lib", "-p", p.package, "--manifest-path"])
        .arg(p.root.join("Cargo.toml"))
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(
            "cargo build --release -p {} --lib failed ({status})",
            p.package
        ))
    }
}
