//! Bounded work: the largest string, model 2 with N = 200, the top in torque and the hook in load
//! mode (806 states), with a coupling interface inertia (J_tu != 0: one ~820 x 820 matrix
//! exponential of the input-augmented system per new step length or J), co-simulates, and the
//! steps whose exponential would need more squarings than the adapter's budget are refused with
//! one line that says the longest step that would do (`bound_work` in
//! crates/drillstring/src/adapter.rs). The host's hang guard (`Settings::call_time_limit`) holds every call;
//! the times are figures, printed with `--nocapture`, not asserted. A test binary of its own, so
//! that the printed times are not those of calls competing with the other tests.
//!
//! Measured on the 2-core test machine (debug build, alone): a new exponential of the coupled
//! N = 200 string takes 0.6-0.8 s, a cached step 0.3 ms, the uncoupled string's 0.14 s.

use fmi_host::*;

fmi_host::fmu_under_test!();
use std::time::Instant;

/// The tests of this binary run one at a time: each is timed.
static ALONE: std::sync::Mutex<()> = std::sync::Mutex::new(());

const LARGEST: [(&str, f64); 4] = [("model", 2.0), ("N", 200.0), ("top_mode", 1.0), ("hook_mode", 1.0)];
const J: [&str; 4] = ["J_tt", "J_tu", "J_ut", "J_uu"];
type Params = &'static [(&'static str, f64)];

/// The largest string, initialized with the interface inertia `j`.
fn largest(id: &str, j: [f64; 4], extra: &[(&'static str, f64)]) -> Inst {
    let mut p: Vec<(&str, f64)> = LARGEST.to_vec();
    p.extend(J.into_iter().zip(j));
    p.extend(extra);
    fmu().initialized(id, None, &p)
}

fn timed_step(i: &Inst, t: f64, h: f64, what: &str) -> Status {
    let s = Instant::now();
    let rc = i.do_step(t, h);
    eprintln!("{what}: fmi2DoStep(h = {h:e}) {} in {:?}", status_name(rc), s.elapsed());
    rc
}

/// A co-simulation of the largest string: steps of 1 ms, new step lengths and a new J (each a new
/// exponential), the output derivatives, the state serialized and restored (the restored string
/// computes its exponential again).
#[test]
fn a_co_simulation_of_the_largest_string() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    let md = &fmu().md;
    for coupled in [true, false] {
        let j = if coupled {
            [50.0, 2.0, 2.0, 1000.0]
        } else {
            [50.0, 0.0, 0.0, 1000.0]
        };
        let what = format!("N = 200, coupled {coupled}");
        let i = largest(&what, j, &[]);
        let mut t = 0.0;
        for (k, h) in [DT, DT, 2e-3, 5e-4, DT].into_iter().enumerate() {
            if k == 3 {
                assert_eq!(i.set("J_tt", 60.0), OK);
            }
            assert_eq!(timed_step(&i, t, h, &what), OK, "{:?}", i.log());
            t += h;
        }
        let (rc, y) = i.outputs();
        assert!(rc == OK && y.iter().all(|v| v.is_finite()), "{y:?}");
        let vrs: Vec<u32> = md.by("Real", "output").iter().map(|v| v.vr).take(4).collect();
        let (orders, mut out) = (vec![1; vrs.len()], vec![0.0; vrs.len()]);
        // SAFETY: arrays of vrs.len() elements.
        let rc = i.call("fmi2GetRealOutputDerivatives", |f, c| unsafe {
            (f.get_real_output_derivatives)(c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), out.as_mut_ptr())
        });
        assert_eq!(rc, OK);
        let mut st = snapshot(&i);
        let (mut n, mut back) = (0usize, std::ptr::null_mut());
        // SAFETY: the instance's own state, a buffer of its size, valid out pointers.
        unsafe {
            assert_eq!(i.call("size", |f, c| (f.serialized_fmu_state_size)(c, st, &mut n)), OK);
            let mut buf = vec![0u8; n];
            assert_eq!(
                i.call("serialize", |f, c| (f.serialize_fmu_state)(c, st, buf.as_mut_ptr(), n)),
                OK
            );
            let rc = i.call("deserialize", |f, c| {
                (f.de_serialize_fmu_state)(c, buf.as_ptr(), n, &mut back)
            });
            assert_eq!(rc, OK);
            assert_eq!(i.call("fmi2SetFMUstate", |f, c| (f.set_fmu_state)(c, back)), OK);
            assert_eq!((fmu().f.free_fmu_state)(i.c, &mut st), OK);
        }
        assert_eq!(timed_step(&i, t, DT, &format!("{what}, restored")), OK, "{:?}", i.log());
    }
    let (took, what) = slowest_call();
    eprintln!("the slowest FMI call: {what}, {took:?}");
    assert_no_violations();
}

/// Calls made slow on purpose: long steps of the largest string, and parameter sets that make its
/// matrix exponential need many squarings (tiny masses, huge damping): each step is done within
/// the limit or refused with one line that names fmi2DoStep and says what to do. Without the
/// adapter's bound (crates/drillstring/src/adapter.rs, `bound_work`) a step of 1e45 s took 4.5 s,
/// and rho = 1e-100 never ended (nalgebra's squaring count of an overflowing norm).
#[test]
fn calls_made_slow_on_purpose() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    let mut cat = Category::new(fmu(), "slow calls");
    let coupled = [50.0, 2.0, 2.0, 1000.0];
    // (what, parameters, h, whether the step must be taken)
    #[rustfmt::skip]
    let cases: [(&str, Params, f64, bool); 10] = [
        ("one step of 1 s", &[], 1.0, true),
        ("one step of 10 s", &[], 10.0, false),
        ("one step of 1e4 s", &[], 1e4, false),
        ("one step of 1e45 s", &[], 1e45, false),
        ("one step of 1e300 s", &[], 1e300, false),
        ("rho = 1e-100", &[("rho", 1e-100)], DT, false),
        ("rho = 1e-12", &[("rho", 1e-12)], DT, false),
        ("zeta_t = 1e11", &[("zeta_t", 1e11)], DT, false),
        ("c_mud_t = 1e11", &[("c_mud_t", 1e11)], DT, false),
        ("E = 1e12, L_collar = 1e-3", &[("E", 1e12), ("L_collar", 1e-3)], DT, false),
    ];
    for (id, extra, h, must_run) in cases {
        let i = largest(id, coupled, extra);
        let rc = timed_step(&i, 0.0, h, id);
        let log = i.take_log();
        if must_run {
            cat.check(id, rc, &[OK], &log, "fmi2DoStep", &[]);
        } else {
            cat.check(id, rc, &[ERROR], &log, "fmi2DoStep", &[w(&["steps of at most"])]);
        }
    }
    // Model 0 with a tiny inertia or mass: its small exponential may take many squarings.
    for (name, v) in [("J_b", 1e-300), ("m_a", 1e-300), ("k_t", 1e11)] {
        let id = format!("model 0, {name} = {v:e}");
        let i = fmu().initialized(&id, None, &[(name, v)]);
        let rc = timed_step(&i, 0.0, 1e4, &id);
        let log = i.take_log();
        cat.check(&id, rc, &[OK, ERROR], &log, "fmi2DoStep", &[]);
    }
    let (took, what) = slowest_call();
    eprintln!("the slowest FMI call: {what}, {took:?}");
    cat.finish();
}

/// Heavy axial damping of the largest string steps finitely. The work bound counts the
/// exponential's matrix products, not their cost, which depends on the values: a heavily damped
/// string's scaling and squaring runs through subnormal intermediates, several times slower
/// (measured, N = 200 coupled, h = 1 ms, debug test build, alone: zeta_a = 0.5 1.4 s, zeta_a = 1
/// 2.0 s, zeta_a = 10 2.1 s, c_mud_a = 1e9 2.1 s, against 0.62 s for zeta_a = 0.04; with the FPU's
/// flush-to-zero on, zeta_a = 1 takes 0.65 s). Not fixed: it needs flush-to-zero around the
/// exponential or flushing tiny entries between squarings, in drillstring-model's propagate.rs.
#[test]
fn heavy_damping_of_the_largest_string_steps_finitely() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    for (name, v) in [("zeta_a", 1.0), ("c_mud_a", 1e9)] {
        let id = format!("N = 200, coupled, {name} = {v:e}");
        let i = largest(&id, [50.0, 2.0, 2.0, 1000.0], &[(name, v)]);
        let s = Instant::now();
        // SAFETY: a live instance.
        let rc = unsafe { (fmu().f.do_step)(i.c, 0.0, DT, 1) };
        let took = s.elapsed();
        eprintln!("{id}: fmi2DoStep(h = 1e-3) {} in {took:?}", status_name(rc));
        assert_eq!(rc, OK, "{:?}", i.log());
        let (rc, y) = i.outputs();
        assert!(rc == OK && y.iter().all(|v| v.is_finite()), "{y:?}");
    }
    assert_no_violations();
}
