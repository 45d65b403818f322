//! package-fmu with a binary per platform: each library lands at its platform's place in the
//! archive, unchanged; a bare `--binary PATH` is linux64; and it refuses a library of another
//! platform's format, one without the GUID, a platform named twice and an unknown platform.

use crate::fmu_host;
use std::io::Read;
use std::path::{Path, PathBuf};

/// A directory of its own for each test under cargo's CARGO_TARGET_TMPDIR.
fn workdir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("package-{name}-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("doc")).unwrap();
    dir
}

/// Headers of the other platforms' libraries, each followed by the GUID (the packager reads no
/// further than the header and the GUID): a PE image for x86-64, a universal Mach-O, and the
/// x86-64 ELF of this build with its machine set to AArch64 (183).
fn fake_pe(guid: &[u8]) -> Vec<u8> {
    let mut b = vec![0u8; 0x40];
    b[..2].copy_from_slice(b"MZ");
    b[0x3c] = 0x40;
    b.extend_from_slice(b"PE\0\0");
    b.extend_from_slice(&0x8664u16.to_le_bytes());
    b.extend_from_slice(guid);
    b
}

fn fake_macho(guid: &[u8]) -> Vec<u8> {
    let mut b = vec![0xca, 0xfe, 0xba, 0xbe, 0, 0, 0, 2];
    b.extend_from_slice(guid);
    b
}

fn fake_aarch64(elf: &[u8]) -> Vec<u8> {
    let mut b = elf.to_vec();
    b[18..20].copy_from_slice(&183u16.to_le_bytes());
    b
}

/// Runs package-fmu with `args` into `dir/ASST.fmu`: its exit status and its stderr.
fn package(dir: &Path, args: &[String]) -> (bool, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_package-fmu"))
        .args(args)
        .arg("--out")
        .arg(dir.join("ASST.fmu"))
        .arg("--doc")
        .arg(dir.join("doc"))
        .output()
        .expect("run package-fmu");
    (out.status.success(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path.display().to_string()
}

/// The archive's entries and their bytes.
fn entries(fmu: &Path) -> Vec<(String, Vec<u8>)> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    (0..zip.len())
        .map(|i| {
            let mut f = zip.by_index(i).unwrap();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            (f.name().to_string(), bytes)
        })
        .collect()
}

fn binaries(fmu: &Path) -> Vec<(String, Vec<u8>)> {
    entries(fmu)
        .into_iter()
        .filter(|(n, _)| n.starts_with("binaries/"))
        .collect()
}

#[test]
fn each_platforms_library_is_shipped_unchanged_at_its_place() {
    let dir = workdir("all");
    let guid = asst::GUID.as_bytes();
    let elf = std::fs::read(fmu_host::cdylib_path()).unwrap();
    let libraries = [
        ("linux64", "binaries/linux64/ASST.so", elf.clone()),
        ("win64", "binaries/win64/ASST.dll", fake_pe(guid)),
        ("darwin64", "binaries/darwin64/ASST.dylib", fake_macho(guid)),
        ("aarch64-linux", "binaries/aarch64-linux/ASST.so", fake_aarch64(&elf)),
    ];
    let mut args = Vec::new();
    for (platform, _, bytes) in &libraries {
        args.push("--binary".to_string());
        args.push(format!("{platform}={}", write(&dir, platform, bytes)));
    }
    let (ok, err) = package(&dir, &args);
    assert!(ok, "{err}");
    let want: Vec<(String, Vec<u8>)> = libraries
        .into_iter()
        .map(|(_, name, b)| (name.to_string(), b))
        .collect();
    assert_eq!(binaries(&dir.join("ASST.fmu")), want);
    let names: Vec<String> = entries(&dir.join("ASST.fmu")).into_iter().map(|(n, _)| n).collect();
    assert_eq!(names[0], "modelDescription.xml");
    assert!(names.contains(&"documentation/index.html".to_string()), "{names:?}");
}

#[test]
fn a_bare_binary_path_is_the_linux64_library() {
    let dir = workdir("bare");
    let so = fmu_host::cdylib_path();
    let (ok, err) = package(&dir, &["--binary".into(), so.display().to_string()]);
    assert!(ok, "{err}");
    let shipped = binaries(&dir.join("ASST.fmu"));
    assert_eq!(
        shipped,
        vec![("binaries/linux64/ASST.so".to_string(), std::fs::read(so).unwrap())]
    );
}

#[test]
fn a_library_of_another_format_or_without_the_guid_or_twice_or_for_no_known_platform_is_refused() {
    let dir = workdir("refused");
    let guid = asst::GUID.as_bytes();
    let elf = fmu_host::cdylib_path().display().to_string();
    let pe = write(&dir, "pe", &fake_pe(guid));
    let pe_without_guid = write(
        &dir,
        "pe-without-guid",
        &fake_pe(b"{00000000-0000-0000-0000-000000000000}"),
    );
    let cases: [(Vec<String>, &str); 6] = [
        (
            vec![format!("win64={elf}")],
            "the win64 binary is not an x86-64 PE library",
        ),
        (
            vec![format!("linux64={pe}")],
            "the linux64 binary is not an x86-64 ELF library",
        ),
        (
            vec![format!("aarch64-linux={elf}")],
            "the aarch64-linux binary is not an AArch64 ELF library",
        ),
        (
            vec![format!("win64={pe_without_guid}")],
            "the win64 binary does not contain the GUID",
        ),
        (vec![elf.clone(), format!("linux64={elf}")], "two binaries for linux64"),
        (vec![format!("darwin={pe}")], "unknown platform darwin"),
    ];
    for (binaries, message) in cases {
        let args: Vec<String> = binaries
            .iter()
            .flat_map(|b| ["--binary".to_string(), b.clone()])
            .collect();
        let (ok, err) = package(&dir, &args);
        assert!(!ok && err.contains(message), "{args:?}: {err}");
    }
}
