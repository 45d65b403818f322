//! Deterministic replay of the committed fuzz seeds (fuzz/seeds/<target>/*) through the same
//! interpreter and oracles as the libFuzzer targets (fuzz/src/interp.rs), on stable Rust, plus a
//! few hundred pseudo-random inputs from a fixed seed. The nightly fuzzing itself:
//! docs/fuzzing.md.
extern crate asst;

#[path = "../fuzz/src/interp.rs"]
mod interp;

use std::path::PathBuf;
use std::sync::OnceLock;

struct Logger {
    _lib: libloading::Library,
    f: interp::LoggerFn,
}

fn logger() -> interp::LoggerFn {
    static L: OnceLock<Logger> = OnceLock::new();
    L.get_or_init(|| {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("fuzz_logger-{}.so", std::process::id()));
        let st = std::process::Command::new("gcc")
            .args(["-shared", "-fPIC", "-O1", "-Wall", "-Werror"])
            .arg(root.join("fuzz/src/logger.c"))
            .arg("-o")
            .arg(&out)
            .status()
            .expect("gcc");
        assert!(st.success());
        // SAFETY: our own C file; fuzz_logger has the fmi2CallbackLogger signature.
        unsafe {
            let lib = libloading::Library::new(&out).unwrap();
            let f = *lib.get::<interp::LoggerFn>(b"fuzz_logger\0").unwrap();
            let _ = std::fs::remove_file(&out);
            Logger { _lib: lib, f }
        }
    })
    .f
}

fn md() -> String {
    asst::MODEL_DESCRIPTION.to_string()
}

fn seeds(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds")
        .join(target);
    let mut v: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let b = std::fs::read(&p).unwrap();
            (p, b)
        })
        .collect();
    v.sort();
    v
}

fn replay(target: &str, run: impl Fn(&[u8])) -> usize {
    let files = seeds(target);
    assert!(!files.is_empty(), "no seeds for {target}");
    for (p, b) in &files {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(b)));
        assert!(r.is_ok(), "seed {} of {target} fails the oracles", p.display());
    }
    files.len()
}

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

#[test]
fn api_sequence_seeds_and_random_inputs() {
    let (log, md) = (logger(), md());
    let n = replay("api_sequence", |b| interp::Interp::new(log, &md).run(b));
    let mut rng = Rng(0x0123_4567_89AB_CDEF);
    let mut calls = 0;
    for _ in 0..300 {
        let len = (rng.next() % 600) as usize;
        let b: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        let mut it = interp::Interp::new(log, &md);
        it.run(&b);
        calls += it.calls;
    }
    eprintln!("api_sequence: {n} seeds replayed, 300 random inputs ({calls} calls)");
}

#[test]
fn deserialize_state_seeds() {
    let (log, md) = (logger(), md());
    let n = replay("deserialize_state", |b| interp::deserialize_target(log, &md, b));
    eprintln!("deserialize_state: {n} seeds replayed");
}
