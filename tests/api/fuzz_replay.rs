//! Deterministic replay of the committed fuzz seeds (fuzz/seeds/<target>/*) through the same
//! interpreter and oracles as the libFuzzer targets (fuzz/src/interp.rs), on stable Rust, plus a
//! few hundred pseudo-random inputs from a fixed seed. The nightly fuzzing itself:
//! docs/fuzzing.md.
extern crate asst;

#[path = "../../fuzz/src/interp.rs"]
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

/// The longest a seed's run may take (the work of every call is bounded).
const TIME_LIMIT: std::time::Duration = std::time::Duration::from_secs(1);

fn replay(target: &str, run: impl Fn(&[u8])) -> usize {
    let files = seeds(target);
    assert!(!files.is_empty(), "no seeds for {target}");
    for (p, b) in &files {
        let start = std::time::Instant::now();
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run(b)));
        assert!(r.is_ok(), "seed {} of {target} fails the oracles", p.display());
        // Bounded work per call: a whole seed, all its calls, within a second even
        // in this debug build.
        let took = start.elapsed();
        assert!(took < TIME_LIMIT, "seed {} of {target} took {took:?}", p.display());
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

/// Writes real serialized FMU states (after 0, 1, 50 and 2000 steps of Figure 7, in
/// Initialization Mode, terminated, in error, with input derivatives set, with the rock's slopes
/// set from step 1200 on) into
/// fuzz/seeds/deserialize_state/, prefixed with the byte 1 (framing fixed up after mutation), as
/// starting points for the deserializer fuzzer. Run by hand:
/// `cargo test --test api -- --ignored write_deserialize_seeds`.
#[test]
#[ignore = "a tool: writes the deserializer seeds"]
fn write_deserialize_seeds() {
    use std::ffi::c_void;
    unsafe extern "C" {
        fn fmi2Instantiate(
            n: *const std::ffi::c_char,
            t: i32,
            g: *const std::ffi::c_char,
            r: *const std::ffi::c_char,
            cb: *const interp::Callbacks,
            v: i32,
            l: i32,
        ) -> *mut c_void;
        fn fmi2SetupExperiment(c: *mut c_void, a: i32, b: f64, s: f64, d: i32, e: f64) -> i32;
        fn fmi2EnterInitializationMode(c: *mut c_void) -> i32;
        fn fmi2ExitInitializationMode(c: *mut c_void) -> i32;
        fn fmi2SetReal(c: *mut c_void, vr: *const u32, n: usize, v: *const f64) -> i32;
        fn fmi2SetRealInputDerivatives(c: *mut c_void, vr: *const u32, n: usize, o: *const i32, v: *const f64) -> i32;
        fn fmi2DoStep(c: *mut c_void, t: f64, h: f64, p: i32) -> i32;
        fn fmi2Terminate(c: *mut c_void) -> i32;
        fn fmi2GetFMUstate(c: *mut c_void, s: *mut *mut c_void) -> i32;
        fn fmi2SerializedFMUstateSize(c: *mut c_void, s: *mut c_void, n: *mut usize) -> i32;
        fn fmi2SerializeFMUstate(c: *mut c_void, s: *mut c_void, b: *mut std::ffi::c_char, n: usize) -> i32;
        fn fmi2FreeInstance(c: *mut c_void);
    }
    let md = md();
    let (guid, _) = interp::model_description(&md);
    let guid = std::ffi::CString::new(guid).unwrap();
    let name = std::ffi::CString::new("seeds").unwrap();
    let mut counts = interp::Counts::default();
    let cb = interp::Callbacks {
        logger: Some(logger()),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: &mut counts as *mut interp::Counts as *mut c_void,
    };
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/deserialize_state");
    let save = |c: *mut c_void, tag: &str| unsafe {
        let mut s = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), 0);
        let mut n = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut n), 0);
        let mut b = vec![0u8; n + 1];
        b[0] = 1;
        assert_eq!(
            fmi2SerializeFMUstate(c, s, b[1..].as_mut_ptr() as *mut std::ffi::c_char, n),
            0
        );
        std::fs::write(dir.join(format!("state-{tag}")), b).unwrap();
    };
    let pi = std::f64::consts::PI;
    let inputs = |t: f64| {
        [
            pi * t,
            0.0,
            1e4 * (8.0 + (2.0 * pi * t).sin()),
            1e3 * (8.0 + (2.0 * pi * t).sin()),
        ]
    };
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        save(c, "instantiated");
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 5.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        save(c, "initialization-mode");
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        save(c, "step-0");
        let vrs = [0u32, 1, 2, 3];
        for i in 0..2000 {
            let t = i as f64 * 1e-3;
            assert_eq!(fmi2SetReal(c, vrs.as_ptr(), 4, inputs(t).as_ptr()), 0);
            if i == 1000 {
                let (o, d) = ([1, 1], [pi, 0.0]);
                assert_eq!(
                    fmi2SetRealInputDerivatives(c, vrs.as_ptr(), 2, o.as_ptr(), d.as_ptr()),
                    0
                );
                save(c, "derivatives-set");
            }
            if i == 1200 {
                // The rock's slopes from here on (a stiff, damped rock under the bit's friction):
                // the states after it hold them in the inputs and in the tools' memories.
                let (s, v) = ([402u32, 403, 405, 406], [5e7, 1e5, 1.2e4, 3.1e6]);
                assert_eq!(fmi2SetReal(c, s.as_ptr(), 4, v.as_ptr()), 0);
                save(c, "slopes-set");
            }
            assert_eq!(fmi2DoStep(c, t, 1e-3, 1), 0);
            if [0, 49, 700, 1999].contains(&i) {
                save(c, &format!("step-{}", i + 1));
            }
        }
        assert_eq!(fmi2Terminate(c), 0);
        save(c, "terminated");
        assert_ne!(fmi2DoStep(c, 2.0, 1e-3, 1), 0);
        save(c, "error");
        fmi2FreeInstance(c);
    }
}
