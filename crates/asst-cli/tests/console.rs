//! What an engineer sees of the `asst` command line around its results: progress in a log, one
//! line for every bad situation (a closed pipe included), the points a sweep skips, the plots of
//! several runs and of the energy balance.

use std::fs;
use std::io::Read;
use std::process::{Command, Output, Stdio};

fn asst_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_asst"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("the asst binary runs")
}

fn asst(args: &[&str]) -> Output {
    asst_env(args, &[])
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A reader that goes away: stdout closed before `asst` writes. Every command ends as it would
/// have, without a panic or a word about the pipe.
#[test]
fn a_closed_stdout_is_no_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    for args in [
        vec!["list"],
        vec![
            "run",
            "figure7",
            "--t-end",
            "0.5",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ],
        vec!["design", "--grid", "P=1:2:2000"],
        vec!["--help"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_asst"))
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let mut stderr = String::new();
        child.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
        let status = child.wait().unwrap();
        assert!(status.success(), "{args:?}: {status}: {stderr}");
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
    // The run did its work though no one read what it said.
    assert!(out.join("figure7.csv").is_file());
    // A stdout that fails otherwise (a full disk) is one line and exit 1.
    if let Ok(full) = fs::OpenOptions::new().write(true).open("/dev/full") {
        let o = Command::new(env!("CARGO_BIN_EXE_asst"))
            .arg("list")
            .stdout(full)
            .output()
            .unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(
            err.starts_with("error: cannot write to stdout: ") && err.lines().count() == 1,
            "{err}"
        );
    }
}

#[test]
fn a_mistyped_name_or_a_value_with_a_unit_says_what_was_meant() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    for (set, says) in [
        ("K_B=1", "unknown parameter 'K_B': did you mean 'K_b'?"),
        ("thta=1", "unknown parameter 'thta': did you mean 'theta'?"),
        (
            "P=1e5kN",
            "value '1e5kN' of P is not a number: values take no unit: P is in N, so 1e5kN is P=1e8",
        ),
        ("stroke=80mm", "stroke is in m, so 80mm is stroke=8e-2"),
        // Far from every name: the list of names.
        ("stiffness=1", "unknown parameter 'stiffness' (known: M_b, I_b, K_b,"),
    ] {
        let o = asst(&["run", "figure7", "--out", out.to_str().unwrap(), "--set", set]);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{set}: {err}");
        assert!(err.contains(says) && err.lines().count() == 1, "{set}: {err}");
    }
    assert!(!out.exists());
}

/// Off a terminal a sweep says how far it got, with the rate and the time left, every
/// ASST_PROGRESS seconds; ASST_PROGRESS=0 says nothing until the end.
#[test]
fn a_sweep_in_a_log_prints_its_progress() {
    let tmp = tempfile::tempdir().unwrap();
    let design = ["--t-end", "1", "--grid", "P=2e4:1.5e5:150", "--threads", "1"];
    let run = |dir: &str, every: &str| {
        let out = tmp.path().join(dir);
        let o = asst_env(
            &[&["sweep", "--out", out.to_str().unwrap()][..], &design].concat(),
            &[("ASST_PROGRESS", every)],
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        text(&o.stderr)
    };
    let logged = run("a", "0.02");
    let lines: Vec<&str> = logged.lines().collect();
    assert!(!lines.is_empty(), "no progress in the log");
    let mut last = 0;
    for line in &lines {
        // sweep: 37 of 150 points (25 %), 123 points/s, 1 s left
        let rest = line.strip_prefix("sweep: ").unwrap_or_else(|| panic!("{line}"));
        let (done, rest) = rest.split_once(" of 150 points (").unwrap_or_else(|| panic!("{line}"));
        let done: u64 = done.parse().unwrap();
        let (percent, rest) = rest.split_once(" %), ").unwrap();
        assert_eq!(
            percent.parse::<u64>().unwrap(),
            (100.0 * done as f64 / 150.0).round() as u64,
            "{line}"
        );
        let (rate, left) = rest.split_once(" points/s, ").unwrap();
        assert!(rate.parse::<f64>().unwrap() > 0.0, "{line}");
        assert!(left.ends_with(" left"), "{line}");
        assert!(done >= last && done <= 150, "{line}");
        last = done;
    }
    assert_eq!(run("b", "0"), "");
}

/// A theta grid across the edge of its domain: without --skip-invalid the sweep is refused
/// (sweep.rs checks it); with it the points inside are run and the others recorded as invalid,
/// by hand: theta must lie in (atan(mu), pi/2) with mu = 0.19 (atan 0.19 = 0.18776).
#[test]
fn points_outside_the_domain_are_skipped_when_asked_and_said_so() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("theta");
    let o = asst(&[
        "sweep",
        "--out",
        out.to_str().unwrap(),
        "--t-end",
        "0.5",
        "--grid",
        "theta=0.05:1.6:32",
        "--skip-invalid",
        "--map",
        "max_stroke",
    ]);
    let (said, err) = (text(&o.stdout), text(&o.stderr));
    assert!(o.status.success(), "{err}");
    let csv = fs::read_to_string(out.join("sweep.csv")).unwrap();
    let (mut invalid, mut ran) = (0, 0);
    for line in csv.lines().skip(1) {
        let theta: f64 = line.split(',').nth(1).unwrap().parse().unwrap();
        let inside = theta > 0.19f64.atan() && theta < std::f64::consts::FRAC_PI_2;
        if inside {
            assert!(line.ends_with(",ok"), "{line}");
            ran += 1;
        } else {
            assert!(line.contains(",\"invalid: parameter theta = "), "{line}");
            invalid += 1;
        }
    }
    // 0.05 + k 0.05: k = 0, 1, 2 lie below 0.18776 and k = 31 (1.6) above pi/2.
    assert_eq!((invalid, ran), (4, 28));
    assert!(
        err.contains("4 of 32 points lie outside the parameters' domain: not run"),
        "{err}"
    );
    assert!(
        said.contains("wrote") && out.join("map_max_stroke.png").is_file(),
        "{said}"
    );
    assert!(
        fs::read_to_string(out.join("sweep.json"))
            .unwrap()
            .contains("\"skip_invalid\": true")
    );
}

#[test]
fn several_scenarios_are_drawn_together_and_the_energy_balance_with_its_tallies() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let o = asst(&[
        "run",
        "figure8",
        "--out",
        out.to_str().unwrap(),
        "--t-end",
        "1",
        "--dt",
        "1e-2",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    for name in ["figure8a", "figure8b", "figure8c"] {
        assert!(out.join(format!("{name}.csv")).is_file() && out.join(format!("{name}.png")).is_file());
    }
    assert!(fs::read(out.join("figure8.png")).unwrap().starts_with(b"\x89PNG"));
    assert!(!out.join("figure8a_energy.png").exists());
    let o = asst(&[
        "run",
        "figure7",
        "figure9",
        "--out",
        out.to_str().unwrap(),
        "--t-end",
        "1",
        "--set",
        "energy=1",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(out.join("figure7+figure9.png").is_file());
    assert!(
        fs::read(out.join("figure9_energy.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    // A bad name among several: nothing run, nothing written.
    let fresh = tmp.path().join("f");
    let o = asst(&["run", "figure7", "figure10", "--out", fresh.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("unknown scenario 'figure10'") && !fresh.exists());
}
