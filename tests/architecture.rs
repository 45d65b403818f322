//! ARCHITECTURE.md against the tree: the crates it names are the workspace's members with the
//! dependencies it allows, every source file is listed in it and exists, each file refers only to
//! the modules and crates its row allows, every `unsafe` is in the FFI files of the layers and in
//! test code (the tests and the hostile host's crate) with its reason, the layer, the master and
//! the host have no word of drilling, and no source file outside the tests is over 600 lines.

use std::collections::BTreeSet;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
fn read(rel: &str) -> String {
    std::fs::read_to_string(Path::new(ROOT).join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The backticked names of a table cell ("—" for none).
fn names(cell: &str) -> BTreeSet<String> {
    cell.split('`').skip(1).step_by(2).map(str::to_string).collect()
}

/// The rows of the tables of ARCHITECTURE.md under the heading that starts with `heading`.
fn rows(doc: &str, heading: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in doc.lines() {
        if line.starts_with('#') {
            inside = line.trim_start_matches('#').trim().starts_with(heading);
            continue;
        }
        if inside && line.starts_with('|') && !line.starts_with("| ---") {
            let cells: Vec<String> = line
                .trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_string())
                .collect();
            if !["crate", "file"].contains(&cells[0].as_str()) {
                out.push(cells);
            }
        }
    }
    out
}

/// The files under `dir` (relative to the root) ending in `.rs`, recursively.
fn rust_files(dir: &str, out: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(Path::new(ROOT).join(dir)) else {
        return;
    };
    for e in entries.flatten() {
        let rel = format!("{dir}/{}", e.file_name().to_string_lossy());
        if e.path().is_dir() {
            rust_files(&rel, out);
        } else if rel.ends_with(".rs") {
            out.push(rel);
        }
    }
}

/// The text of a Rust file without its comments (line comments and doc comments).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) if !l[..i].contains('"') => &l[..i],
            _ => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The names that follow `prefix` in `code` (`crate::x` gives x).
fn after(code: &str, prefix: &str) -> BTreeSet<String> {
    code.match_indices(prefix)
        .filter(|(i, _)| {
            let before = code[..*i].chars().next_back();
            !before.is_some_and(|c| c.is_alphanumeric() || c == '_')
        })
        .map(|(i, _)| {
            code[i + prefix.len()..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect()
        })
        .filter(|s: &String| !s.is_empty())
        .collect()
}

/// The package names of the `[dependencies]` section of a Cargo.toml.
fn dependencies(manifest: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut inside = false;
    for line in manifest.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            inside = line == "[dependencies]";
        } else if inside
            && !line.starts_with('#')
            && let Some((name, _)) = line.split_once('=')
        {
            out.insert(name.trim().to_string());
        }
    }
    out
}

#[test]
fn the_crates_are_the_workspace_members_with_the_dependencies_allowed() {
    let doc = read("ARCHITECTURE.md");
    let crates = rows(&doc, "The crates");
    let manifest = read("Cargo.toml");
    let list = manifest.split_once("members = [").expect("members").1;
    let members = names(&list[..list.find(']').expect("]")].replace('"', "`"));
    let dirs: BTreeSet<String> = crates
        .iter()
        .map(|r| names(&r[1]).into_iter().next().unwrap())
        .collect();
    let named_members: BTreeSet<String> = dirs.iter().filter(|d| *d != ".").cloned().collect();
    assert_eq!(members, named_members, "workspace members against ARCHITECTURE.md");
    for row in &crates {
        let name = names(&row[0]).into_iter().next().unwrap();
        let dir = names(&row[1]).into_iter().next().unwrap();
        let manifest = read(&format!("{dir}/Cargo.toml"));
        assert!(
            manifest.contains(&format!("name = \"{name}\"")),
            "{dir}/Cargo.toml is not {name}"
        );
        assert_eq!(dependencies(&manifest), names(&row[3]), "the dependencies of {name}");
    }
}

#[test]
fn every_source_file_is_listed_and_uses_only_what_its_row_allows() {
    let doc = read("ARCHITECTURE.md");
    // The module tables sit under the headings that start with a crate name in backticks.
    let listed: Vec<Vec<String>> = rows(&doc, "`");
    let crates = rows(&doc, "The crates");
    // The workspace crates as a source file names them, and their source directories.
    let workspace_crates: Vec<String> = crates
        .iter()
        .map(|r| names(&r[0]).into_iter().next().unwrap().replace('-', "_"))
        .collect();
    let mut files = Vec::new();
    for row in &crates {
        let dir = names(&row[1]).into_iter().next().unwrap();
        let dir = dir.trim_start_matches('.').trim_start_matches('/');
        let prefix = if dir.is_empty() {
            String::new()
        } else {
            format!("{dir}/")
        };
        rust_files(&format!("{prefix}src"), &mut files);
        if Path::new(ROOT).join(format!("{prefix}build.rs")).is_file() {
            files.push(format!("{prefix}build.rs"));
        }
    }
    let paths: BTreeSet<String> = listed
        .iter()
        .map(|r| names(&r[0]).into_iter().next().unwrap())
        .collect();
    let on_disk: BTreeSet<String> = files.into_iter().collect();
    assert_eq!(paths, on_disk, "the files of ARCHITECTURE.md against the tree");
    for row in &listed {
        let path = names(&row[0]).into_iter().next().unwrap();
        let allowed = names(&row[2]);
        let code = code(&read(&path));
        let mut used = after(&code, "crate::");
        used.extend(after(&code, "$crate::"));
        for krate in &workspace_crates {
            if !after(&code, &format!("{krate}::")).is_empty() || code.contains(&format!("use {krate};")) {
                used.insert(krate.to_string());
            }
        }
        let own = match path.strip_prefix("crates/") {
            Some(rest) => rest.split('/').next().map(|c| c.replace('-', "_")),
            None => Some("asst".to_string()),
        };
        // Modules and macros; the types and functions of the crate's front are everyone's.
        used.retain(|u| Some(u) != own.as_ref() && u.starts_with(|c: char| c.is_lowercase() || c == '_'));
        let extra: Vec<_> = used.difference(&allowed).collect();
        assert!(extra.is_empty(), "{path} uses {extra:?}, which its row does not allow");
    }
}

#[test]
fn unsafe_is_only_in_the_layers_ffi_files_each_with_its_reason() {
    let mut files = Vec::new();
    for dir in ["src", "crates"] {
        rust_files(dir, &mut files);
    }
    // The FMU's side of the C API, and the importer's side in the co-simulation master.
    let ffi = [
        "crates/fmi2/src/ffi.rs",
        "crates/fmi2/src/exports.rs",
        "crates/fmi3/src/ffi.rs",
        "crates/fmi3/src/exports.rs",
        "crates/cosim/src/ffi.rs",
    ];
    for f in &files {
        let text = read(f);
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in code(&text).lines().enumerate() {
            // `#![forbid(unsafe_code)]` says there is none.
            if !line.replace("unsafe_code", "").contains("unsafe") {
                continue;
            }
            // Test code: the tests, and the hostile host's crate, an importer's side of the C API
            // that only the tests use (a dev-dependency of the FMU crates), whose every call into
            // the FMU is unsafe by nature.
            let is_test = f.contains("/tests/") || f.starts_with("crates/fmi-host/src/");
            assert!(
                ffi.contains(&f.as_str()) || is_test,
                "{f}:{}: unsafe outside the FFI files",
                i + 1
            );
            if line.contains("unsafe {") && !line.contains("macro") {
                let above = lines[i.saturating_sub(4)..=i].join("\n");
                assert!(
                    above.contains("SAFETY"),
                    "{f}:{}: an unsafe block without its SAFETY reason",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn the_layer_the_master_and_the_host_have_no_word_of_drilling() {
    let mut files = Vec::new();
    for layer in ["fmi2", "fmi3"] {
        rust_files(&format!("crates/{layer}/src"), &mut files);
        files.push(format!("crates/{layer}/Cargo.toml"));
    }
    let mut master = Vec::new();
    rust_files("crates/cosim/src", &mut master);
    master.push("crates/cosim/Cargo.toml".into());
    // The hostile host drives any FMU by its XML alone.
    rust_files("crates/fmi-host/src", &mut master);
    master.push("crates/fmi-host/Cargo.toml".into());
    for f in files.into_iter().chain(master) {
        let text = read(&f).to_lowercase();
        // The master may say the project's name: its SSP annotation's type is org.asst-fmu.cosim.
        let name = if f.starts_with("crates/cosim") { "drill" } else { "asst" };
        for word in [
            "drill",
            name,
            "spline",
            "stick-slip",
            "bit-rock",
            "phi_",
            "w_b",
            "t_b",
            "torque",
        ] {
            let starts_a_word = text.match_indices(word).any(|(i, _)| {
                !text[..i]
                    .chars()
                    .next_back()
                    .is_some_and(|c| c.is_alphanumeric() || c == '_')
            });
            assert!(!starts_a_word, "{f} says {word:?}");
        }
    }
}

#[test]
fn no_source_file_outside_the_tests_is_over_600_lines() {
    let mut files = Vec::new();
    for dir in ["src", "crates", "benches", "fuzz/src", "fuzz/fuzz_targets"] {
        rust_files(dir, &mut files);
    }
    files.push("build.rs".into());
    let long: Vec<(String, usize)> = files
        .into_iter()
        .filter(|f| !f.contains("/tests/"))
        .map(|f| {
            let n = read(&f).lines().count();
            (f, n)
        })
        .filter(|(_, n)| *n > 600)
        .collect();
    assert!(long.is_empty(), "{long:?}");
}
