//! A native host that loads target/release/libasst.so (build it first:
//! `cargo build --release --lib`) and runs the Figure 7 scenario at 1 ms, printing the median
//! nanoseconds per fmi2DoStep alone, and per full step (four fmi2SetReal, fmi2DoStep, the ten
//! Real and four Integer outputs read).
//!
//! `cargo bench --bench fmu_step` (or pass the path of another build as the first argument).
//! With `--runs N` it only runs the full host step, N times the 5000 steps of Figure 7 with no
//! clock read, for an instruction count: scripts/bench-step.sh takes
//! (`--runs 3` - `--runs 1`) / 10000 under callgrind. With `--blocks N` it times N runs of the
//! full host step as blocks (one clock read per 5000 steps) and prints the median ns per step.

use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::time::Instant;

type Component = *mut c_void;
type Status = c_int;

#[repr(C)]
struct Callbacks {
    logger: Option<unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...)>,
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    env: *mut c_void,
}

unsafe extern "C" fn quiet(
    _: *mut c_void,
    _: *const c_char,
    _: Status,
    _: *const c_char,
    _: *const c_char,
    _: *const c_char,
) {
}

type Logger6 = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, *const c_char);
type LoggerV = unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

fn vr(name: &str) -> c_uint {
    asst::VARIABLES.iter().find(|v| v.name == name).unwrap().vr
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn main() {
    let path = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/target/release/libasst.so").to_string());
    // SAFETY: loading our own FMU library; its initialisers are Rust's.
    let lib = unsafe { libloading::Library::new(&path) }.expect("load the FMU library");
    macro_rules! sym {
        ($name:literal, $ty:ty) => {
            // SAFETY: the symbol has the FMI 2.0 signature written here.
            *unsafe { lib.get::<$ty>($name) }.expect("symbol")
        };
    }
    let instantiate = sym!(
        b"fmi2Instantiate",
        unsafe extern "C" fn(
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const Callbacks,
            c_int,
            c_int,
        ) -> Component
    );
    let setup = sym!(
        b"fmi2SetupExperiment",
        unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status
    );
    let enter = sym!(
        b"fmi2EnterInitializationMode",
        unsafe extern "C" fn(Component) -> Status
    );
    let exit = sym!(b"fmi2ExitInitializationMode", unsafe extern "C" fn(Component) -> Status);
    let set_real = sym!(
        b"fmi2SetReal",
        unsafe extern "C" fn(Component, *const c_uint, usize, *const f64) -> Status
    );
    let get_real = sym!(
        b"fmi2GetReal",
        unsafe extern "C" fn(Component, *const c_uint, usize, *mut f64) -> Status
    );
    let get_int = sym!(
        b"fmi2GetInteger",
        unsafe extern "C" fn(Component, *const c_uint, usize, *mut c_int) -> Status
    );
    let do_step = sym!(
        b"fmi2DoStep",
        unsafe extern "C" fn(Component, f64, f64, c_int) -> Status
    );
    let free = sym!(b"fmi2FreeInstance", unsafe extern "C" fn(Component));

    let cb = Callbacks {
        // SAFETY: x86-64 System V passes the variadic string argument like the sixth one.
        logger: Some(unsafe { std::mem::transmute::<Logger6, LoggerV>(quiet as Logger6) }),
        allocate: std::ptr::null(),
        free: std::ptr::null(),
        step_finished: std::ptr::null(),
        env: std::ptr::null_mut(),
    };
    let guid = CString::new(asst::GUID).unwrap();
    let sc = asst_model::scenario("figure7").unwrap();
    let loading = asst_model::HarmonicLoading::paper();
    let inputs = ["Phi_t", "U_t", "W_b", "T_b"].map(vr);
    let reals = [
        "Phi_b", "U_b", "omega_b", "v_b", "dPhi", "dU", "T_e", "T_i", "T_top", "F_top",
    ]
    .map(vr);
    let ints = ["state", "n_activations", "n_turns", "n_returns"].map(vr);
    let dt = 1e-3;
    let n = (sc.t_end / dt).round() as usize;
    let sample = |t: f64| {
        use asst_model::Loading;
        let i = loading.inputs_at(t);
        [
            i.Phi_t.eval(0.0)[0],
            i.U_t.eval(0.0)[0],
            i.W_b.eval(0.0)[0],
            i.T_b.eval(0.0)[0],
        ]
    };
    // An instance through initialization, the top turning at pi rad/s from the start.
    // SAFETY: FMI 2.0 calling sequence on our own instance.
    let open = || unsafe {
        let c = instantiate(c"bench".as_ptr(), 1, guid.as_ptr(), std::ptr::null(), &cb, 0, 0);
        assert!(!c.is_null());
        setup(c, 0, 0.0, 0.0, 1, sc.t_end);
        enter(c);
        let omega = [vr("omega_t_start")];
        set_real(c, omega.as_ptr(), 1, &std::f64::consts::PI);
        exit(c);
        c
    };
    // The value of option `name` (`--runs N`, `--blocks N`).
    let option = |name: &str| -> Option<usize> {
        let args: Vec<String> = std::env::args().collect();
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .and_then(|r| r.parse().ok())
    };
    // One run of the full host step over the samples, one clock read for the whole; its seconds.
    let host_run = |samples: &[[f64; 4]]| {
        // SAFETY: FMI 2.0 calling sequence on our own instance.
        unsafe {
            let c = open();
            let (mut out, mut iout) = ([0.0; 10], [0; 4]);
            let t0 = Instant::now();
            for (i, s) in samples.iter().enumerate() {
                for k in 0..4 {
                    set_real(c, &inputs[k], 1, &s[k]);
                }
                assert_eq!(do_step(c, i as f64 * dt, dt, 1), 0);
                get_real(c, reals.as_ptr(), 10, out.as_mut_ptr());
                get_int(c, ints.as_ptr(), 4, iout.as_mut_ptr());
            }
            let seconds = t0.elapsed().as_secs_f64();
            std::hint::black_box((&out, &iout));
            free(c);
            seconds
        }
    };
    let samples: Vec<[f64; 4]> = (0..n).map(|i| sample(i as f64 * dt)).collect();
    if let Some(runs) = option("--runs") {
        for _ in 0..runs {
            host_run(&samples);
        }
        println!("{runs} runs of {n} host steps");
        return;
    }
    if let Some(blocks) = option("--blocks") {
        // The full host step timed by blocks of 5000 steps: the median block, in ns per step
        // (scripts/bench-step.sh interleaves rounds of these).
        let per_step: Vec<f64> = (0..blocks).map(|_| host_run(&samples) * 1e9 / n as f64).collect();
        println!(
            "host step by blocks: {:.1} ns per step (median of {blocks} blocks of {n} steps)",
            median(per_step)
        );
        return;
    }
    let mut step_only = Vec::new();
    let mut full = Vec::new();
    for rep in 0..5 {
        for with_io in [false, true] {
            // SAFETY: FMI 2.0 calling sequence on our own instance.
            unsafe {
                let c = open();
                let mut out = [0.0; 10];
                let mut iout = [0; 4];
                let samples: Vec<[f64; 4]> = (0..n).map(|i| sample(i as f64 * dt)).collect();
                let mut times = Vec::with_capacity(n);
                let mut parts = [Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n)];
                for (i, s) in samples.iter().enumerate() {
                    let t = i as f64 * dt;
                    let t0 = Instant::now();
                    if with_io {
                        for k in 0..4 {
                            set_real(c, &inputs[k], 1, &s[k]);
                        }
                    }
                    let t1 = Instant::now();
                    let st = do_step(c, t, dt, 1);
                    let t2 = Instant::now();
                    if with_io {
                        get_real(c, reals.as_ptr(), 10, out.as_mut_ptr());
                        get_int(c, ints.as_ptr(), 4, iout.as_mut_ptr());
                    }
                    let t3 = Instant::now();
                    times.push((t3 - t0).as_nanos() as f64);
                    parts[0].push((t1 - t0).as_nanos() as f64);
                    parts[1].push((t2 - t1).as_nanos() as f64);
                    parts[2].push((t3 - t2).as_nanos() as f64);
                    assert_eq!(st, 0);
                }
                if with_io && rep == 4 {
                    let [a, b, c] = parts;
                    println!(
                        "  (last run: sets {:.0} ns, step {:.0} ns, reads {:.0} ns)",
                        median(a),
                        median(b),
                        median(c)
                    );
                }
                std::hint::black_box(&out);
                free(c);
                if rep > 0 {
                    if with_io {
                        full.push(median(times))
                    } else {
                        step_only.push(median(times))
                    }
                }
            }
        }
    }
    // The model library alone, driven like the FMU drives it (velocity estimated from samples).
    let mut model_only = Vec::new();
    for _ in 0..4 {
        use asst_model::{Inputs, Signal, Tool};
        let q = |s: [f64; 4], v: f64| Inputs {
            Phi_t: Signal::quadratic(s[0], v, 0.0),
            U_t: Signal::quadratic(s[1], 0.0, 0.0),
            W_b: Signal::constant(s[2]),
            T_b: Signal::constant(s[3]),
        };
        let samples: Vec<[f64; 4]> = (0..=n).map(|i| sample(i as f64 * dt)).collect();
        let mut tool = Tool::new(sc.params, 0.0, q(samples[0], std::f64::consts::PI)).unwrap();
        let mut times = Vec::with_capacity(n);
        for i in 0..n {
            let t0 = Instant::now();
            if i > 0 {
                let v = (samples[i][0] - samples[i - 1][0]) / dt;
                tool.set_inputs(q(samples[i], v), false).unwrap();
            }
            tool.advance_to((i + 1) as f64 * dt).unwrap();
            std::hint::black_box(tool.outputs());
            times.push(t0.elapsed().as_nanos() as f64);
        }
        model_only.push(median(times));
    }
    println!("FMU: {path}");
    println!("figure7, {n} steps of 1 ms, median over the steps, median of 4 runs:");
    println!(
        "  fmi2DoStep alone (inputs held):              {:8.0} ns",
        median(step_only)
    );
    println!("  4 x fmi2SetReal + fmi2DoStep + 14 outputs:   {:8.0} ns", median(full));
    println!(
        "  for scale, the model library alone (set_inputs + advance_to + outputs): {:.0} ns",
        median(model_only)
    );
}
