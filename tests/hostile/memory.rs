//! 10 000 instantiate/step/free cycles through the C API leave the resident set size where it
//! was, measured in a process of its own (the test runs itself again, alone: other tests running
//! in parallel threads would move the RSS); valgrind memcheck of a whole simulation by the native
//! C host (scripts/valgrind.sh does the same for any binary).

use crate::robust::c_host;
use crate::{fmu, input_vrs, paper_inputs};
use fmi_host::{DT, OK, assert_no_violations, snapshot};
use std::process::Command;

fn rss_pages() -> i64 {
    let s = std::fs::read_to_string("/proc/self/statm").unwrap();
    s.split_whitespace().nth(1).unwrap().parse().unwrap()
}

fn cycle(k: usize) {
    let i = fmu().initialized(&format!("cycle-{k}"), None, &[]);
    let vrs = input_vrs();
    let (reals, ints) = fmu().md.output_vrs();
    for s in 0..10 {
        let t = s as f64 * DT;
        assert_eq!(i.set_reals(&vrs, &paper_inputs(t)), OK);
        assert_eq!(i.do_step(t, DT), OK);
        assert_eq!(i.get_reals(&reals).0, OK);
        assert_eq!(i.get_integers(&ints).0, OK);
    }
    let mut st = snapshot(&i);
    let mut n = 0;
    // SAFETY: the instance's own state, a buffer of its size.
    unsafe {
        assert_eq!((fmu().f.serialized_fmu_state_size)(i.c, st, &mut n), OK);
        let mut buf = vec![0u8; n];
        assert_eq!((fmu().f.serialize_fmu_state)(i.c, st, buf.as_mut_ptr(), n), OK);
        assert_eq!((fmu().f.free_fmu_state)(i.c, &mut st), OK);
    }
    assert_eq!(i.terminate(), OK);
}

/// Set in the process that measures the RSS.
const ALONE: &str = "ASST_MEMORY_TEST_ALONE";

/// 10 000 cycles: after a warm-up of 1 000 the RSS may not grow by more than 64 pages (256 KiB,
/// allocator noise); a leak of even 32 bytes per cycle would show as 70 pages.
#[test]
fn ten_thousand_instantiate_step_free_cycles_do_not_grow() {
    if std::env::var_os(ALONE).is_none() {
        let name = "memory::ten_thousand_instantiate_step_free_cycles_do_not_grow";
        let out = Command::new(std::env::current_exe().unwrap())
            .args([name, "--exact", "--test-threads=1", "--nocapture"])
            .env(ALONE, "1")
            .output()
            .unwrap();
        let (stdout, stderr) = (
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr),
        );
        eprintln!("{stderr}");
        assert!(out.status.success(), "the test alone: {stdout}{stderr}");
        assert!(stdout.contains("1 passed"), "the test alone ran: {stdout}");
        return;
    }
    for k in 0..1000 {
        cycle(k);
    }
    let before = rss_pages();
    for k in 1000..10_000 {
        cycle(k);
    }
    let after = rss_pages();
    eprintln!(
        "RSS over 9000 cycles after warm-up: {before} -> {after} pages ({} pages)",
        after - before
    );
    assert!(
        after - before <= 64,
        "RSS grew by {} pages over 9000 cycles",
        after - before
    );
    assert_no_violations();
}

/// Valgrind memcheck of the native C host (tests/host/host.c) running the whole Figure 7
/// simulation through the C API (5000 steps, FMU state round trip, reset, free): no invalid
/// access, no leak ("definitely", "indirectly" or "possibly" lost). About 20 s.
/// scripts/valgrind.sh does the same for any binary, e.g. the packaged release build.
#[test]
fn valgrind_memcheck_of_a_full_simulation() {
    let host = c_host("valgrind-host", &["-O1", "-g"]);
    let xml = fmu().model_description_file();
    let out = Command::new("valgrind")
        .args([
            "--tool=memcheck",
            "--error-exitcode=99",
            "--leak-check=full",
            "--show-leak-kinds=definite,indirect,possible",
            "--errors-for-leak-kinds=definite,indirect,possible",
            "-q",
        ])
        .arg(&host)
        .arg(fmu().so_path())
        .arg(&xml)
        .arg("simulate")
        .output()
        .expect("valgrind must be installed (apt-get install valgrind)");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    eprintln!("{stdout}{stderr}");
    let _ = std::fs::remove_file(&host);
    assert!(
        out.status.success(),
        "valgrind reports errors or leaks (exit {:?})",
        out.status.code()
    );
    assert!(stdout.contains("steps=5000") && stdout.contains("non_finite=0"));
    assert!(!stderr.contains("=="), "valgrind said something: {stderr}");
}
