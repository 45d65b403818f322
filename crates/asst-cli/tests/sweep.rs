//! `asst sweep` and `asst map` as a user runs them: the built binary, temporary
//! directories. The file a sweep writes is the same whatever the threads, the chunks and the
//! interruptions; every bad option is refused by name before anything is written.

use std::fs;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn asst(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_asst"))
        .args(args)
        .output()
        .expect("the asst binary runs")
}

fn sweep(dir: &Path, design: &[&str]) -> Output {
    let mut args = vec!["sweep", "--out", dir.to_str().unwrap(), "--t-end", "1"];
    args.extend_from_slice(design);
    asst(&args)
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The two files are the same, byte for byte; else the first line that differs.
fn same_file(a: &Path, b: &Path) {
    let (x, y) = (fs::read_to_string(a).unwrap(), fs::read_to_string(b).unwrap());
    if let Some((k, (l, m))) = x.lines().zip(y.lines()).enumerate().find(|(_, (l, m))| l != m) {
        panic!(
            "{} and {} differ at line {}:\n{l}\n{m}",
            a.display(),
            b.display(),
            k + 1
        );
    }
    assert_eq!(x.len(), y.len(), "{} and {} differ in length", a.display(), b.display());
}

const GRID: [&str; 4] = ["--grid", "P=2e4:1.5e5:5", "--grid", "K_b=9.5e5:9.5e6:4:log"];
const RANDOM: [&str; 8] = [
    "--random",
    "mu=0.1:0.3",
    "--random",
    "D_b=1e2:1e5:log",
    "--samples",
    "9",
    "--seed",
    "3",
];

#[test]
fn the_file_is_the_same_on_one_thread_and_on_two_and_in_chunks() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, design) in [("grid", &GRID[..]), ("random", &RANDOM[..])] {
        let one = tmp.path().join(format!("{name}-1"));
        let two = tmp.path().join(format!("{name}-2"));
        ok(&sweep(&one, &[design, &["--threads", "1"]].concat()));
        ok(&sweep(&two, &[design, &["--threads", "2"]].concat()));
        let csv = fs::read_to_string(one.join("sweep.csv")).unwrap();
        same_file(&one.join("sweep.csv"), &two.join("sweep.csv"));
        assert_eq!(
            fs::read(one.join("sweep.json")).unwrap(),
            fs::read(two.join("sweep.json")).unwrap()
        );
        let rows: Vec<&str> = csv.lines().skip(1).collect();
        assert!(rows.iter().all(|r| r.ends_with(",ok")), "{name}");
        for (k, r) in rows.iter().enumerate() {
            assert!(r.starts_with(&format!("{k},")), "{name}: row {k} is {r}");
        }
        // Two chunks, concatenated, are the whole.
        let n = rows.len();
        let mut joined = String::new();
        for (k, range) in [format!("0:{}", n / 3), format!("{}:{n}", n / 3)].iter().enumerate() {
            let dir = tmp.path().join(format!("{name}-chunk{k}"));
            ok(&sweep(&dir, &[design, &["--indices", range]].concat()));
            let part = fs::read_to_string(dir.join("sweep.csv")).unwrap();
            let mut lines = part.lines();
            let header = lines.next().unwrap();
            if k == 0 {
                joined.push_str(header);
                joined.push('\n');
            }
            for l in lines {
                joined.push_str(l);
                joined.push('\n');
            }
        }
        assert!(joined == csv, "{name}: the chunks differ from the whole");
    }
}

/// The grid values and the draws land in the runs: the swept columns hold them, and a run of
/// `asst run --set` at one of the points measures the same.
#[test]
fn the_points_are_the_design_and_a_point_is_its_run() {
    let tmp = tempfile::tempdir().unwrap();
    ok(&sweep(tmp.path(), &GRID));
    let csv = fs::read_to_string(tmp.path().join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(&header[..3], ["index", "P", "K_b"]);
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .skip(1)
                .take(header.len() - 3)
                .map(|v| v.parse().unwrap())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 20);
    assert_eq!((rows[0][0], rows[0][1]), (2e4, 9.5e5));
    assert_eq!((rows[19][0], rows[19][1]), (1.5e5, 9.5e6));
    assert_eq!(rows[4][0], 5.25e4);
    assert!((rows[1][1] / (9.5e5 * 10f64.powf(1.0 / 3.0)) - 1.0).abs() < 1e-14);
    // Point 6 is P = 5.25e4, K_b = 9.5e5 * 10^(2/3); its max_stroke against `asst run`'s dU.
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap() - 1;
    let (p, k) = (rows[6][0], rows[6][1]);
    let run = tmp.path().join("run");
    let (p_arg, k_arg) = (format!("P={p:e}"), format!("K_b={k:e}"));
    ok(&asst(&[
        "run",
        "figure7",
        "--out",
        run.to_str().unwrap(),
        "--t-end",
        "1",
        "--dt",
        "1e-5",
        "--no-plots",
        "--set",
        &p_arg,
        "--set",
        &k_arg,
    ]));
    let history = fs::read_to_string(run.join("figure7.csv")).unwrap();
    let names: Vec<&str> = history.lines().next().unwrap().split(',').collect();
    let du = names.iter().position(|n| *n == "dU").unwrap();
    let sampled = history
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(du).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    let stroke = rows[6][col("max_stroke")];
    assert!(
        stroke >= sampled && stroke < sampled * (1.0 + 1e-6),
        "{stroke} vs {sampled}"
    );
}

#[test]
fn an_interrupted_sweep_keeps_its_rows_and_the_same_command_resumes() {
    let tmp = tempfile::tempdir().unwrap();
    let (cut, whole) = (tmp.path().join("cut"), tmp.path().join("whole"));
    let design = ["--grid", "P=2e4:1.5e5:24", "--grid", "mu=0.1:0.3:25", "--threads", "1"];
    let child = Command::new(env!("CARGO_BIN_EXE_asst"))
        .args(["sweep", "--out", cut.to_str().unwrap(), "--t-end", "1"])
        .args(design)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the first batch on disk, then Ctrl-C.
    let partial = cut.join("sweep.partial.csv");
    let start = Instant::now();
    while fs::read_to_string(&partial).map_or(0, |s| s.lines().count()) < 2 {
        assert!(start.elapsed() < Duration::from_secs(120), "no rows after two minutes");
        std::thread::sleep(Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted") && stderr.contains("the same command resumes"),
        "{stderr}"
    );
    assert!(!cut.join("sweep.csv").exists());
    let kept = fs::read_to_string(&partial).unwrap().lines().count() - 1;
    assert!(kept > 0 && kept < 600, "{kept} rows kept");
    // A torn last line (as a kill between two writes leaves) is cut off, not read.
    let mut text = fs::read_to_string(&partial).unwrap();
    text.push_str("599,1e5,0.2,3");
    fs::write(&partial, text).unwrap();

    let resumed = sweep(&cut, &design);
    ok(&resumed);
    let told = String::from_utf8_lossy(&resumed.stderr);
    assert!(
        told.contains(&format!(
            "{} of 600 points are kept in sweep.partial.csv, {} to run",
            kept,
            600 - kept
        )),
        "{told}"
    );
    let said = String::from_utf8_lossy(&resumed.stdout);
    assert!(said.contains(&format!("600 points, {} run now", 600 - kept)), "{said}");
    ok(&sweep(&whole, &design));
    same_file(&cut.join("sweep.csv"), &whole.join("sweep.csv"));
    assert!(!partial.exists());
    // Done is done; another plan in the same place is refused.
    let again = sweep(&cut, &design);
    ok(&again);
    assert!(String::from_utf8_lossy(&again.stdout).contains("0 run now"));
    let other = sweep(&cut, &["--grid", "P=2e4:1.5e5:3"]);
    assert_eq!(other.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&other.stderr).contains("holds another sweep"));
}

#[test]
fn bad_designs_are_refused_by_name_before_anything_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("never");
    for (args, says) in [
        (vec!["--grid", "P=2e4:1e4:3"], "--grid P: LO = 20000 > HI = 10000"),
        (vec!["--grid", "X=1:2:3"], "unknown parameter 'X'"),
        (vec!["--grid", "P=1:2:zero"], "count N = 'zero'"),
        (vec!["--random", "mu=0.1:0.3"], "--random needs --samples"),
        (vec!["--grid", "K_b=0:1e6:3:log"], "K_b: a log axis needs LO > 0"),
        (vec!["--grid", "P=1e4:2e4:2", "--set", "P=3"], "P is given twice"),
        // Within the ranges of each parameter, a point the model refuses: named with its values.
        (
            vec!["--grid", "theta=0.5:2:4"],
            "point 3 (theta = 2e0): parameter theta = 2 is invalid",
        ),
        (
            vec!["--grid", "P=1e4:2e4:2", "--indices", "1:5"],
            "--indices '1:5' is invalid",
        ),
        (
            vec!["--grid", "P=1e4:2e4:2", "--map", "nothing"],
            "--map: unknown metric 'nothing'",
        ),
        (
            vec!["--grid", "K_B=1e5:1e6:2"],
            "unknown parameter 'K_B': did you mean 'K_b'?",
        ),
        (
            vec!["--grid", "P=1e5kN:2e5:2"],
            "LO '1e5kN' is not a number: values take no unit: P is in N, so 1e5kN is P=1e8",
        ),
        (
            vec!["--grid", "theta=0.1:1:4"],
            "; --skip-invalid runs the other points and records such points as invalid",
        ),
        (
            vec!["--grid", "theta=0.1:0.15:2", "--skip-invalid"],
            "every one of the 2 points is invalid",
        ),
        (vec!["--grid", "P=1e4:2e4:2", "--mark", "P=1,a"], "--mark"),
        (vec![], "at least one --grid or --random"),
    ] {
        let out = sweep(&dir, &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.starts_with("error: ") && stderr.contains(says),
            "{args:?}: {stderr}"
        );
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(!dir.exists(), "{args:?} wrote something");
    }
    // --dry-run prints the plan and writes nothing.
    let out = sweep(&dir, &[&GRID[..], &["--dry-run"]].concat());
    ok(&out);
    assert!(String::from_utf8_lossy(&out.stdout).contains("\"points\": 20,"));
    assert!(!dir.exists());
}

#[test]
fn a_map_is_drawn_for_a_grid_a_random_design_and_one_axis() {
    let tmp = tempfile::tempdir().unwrap();
    let (grid, random, line) = (tmp.path().join("g"), tmp.path().join("r"), tmp.path().join("l"));
    ok(&sweep(
        &grid,
        &[
            &GRID[..],
            &["--map", "max_stroke", "--mark", "P=5e4,1e5", "--mark", "K_b=9.5e5"],
        ]
        .concat(),
    ));
    ok(&sweep(&random, &RANDOM));
    ok(&sweep(&line, &["--grid", "P=2e4:1.5e5:5"]));
    assert!(
        fs::read(grid.join("map_max_stroke.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    for (dir, metric) in [(&random, "D_total"), (&line, "t_activated")] {
        ok(&asst(&["map", dir.to_str().unwrap(), "--metric", metric]));
        assert!(
            fs::read(dir.join(format!("map_{metric}.png")))
                .unwrap()
                .starts_with(b"\x89PNG")
        );
    }
    // A metric the sweep has not: the same refusal and exit status as `sweep --map nothing`.
    for (args, says) in [
        (
            vec!["--metric", "nothing"],
            "--metric: unknown metric 'nothing' (known: activations,",
        ),
        (
            vec!["--metric", "max_strok"],
            "--metric: unknown metric 'max_strok': did you mean 'max_stroke'?",
        ),
        (
            vec!["--metric", "max_stroke", "--x", "mu"],
            "--x: 'mu' is not a swept parameter",
        ),
    ] {
        let out = asst(&[&["map", grid.to_str().unwrap()][..], &args].concat());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.starts_with(&format!("error: {says}")), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
    }
}

/// The edge of "never activates" on a P axis is the quasi-static threshold, by hand: at rest the
/// tool activates when T_b > r_i (P + M_b g - W_b) (Eq 13 with T_e = T_b, the top not
/// accelerating); the loading of Section 4.1 peaks in phase at T_0 + T_1 = 9e3 N m and
/// W_0 + W_1 = 9e4 N, so the threshold is P* = 9e3 / r_i + 9e4 - M_b g, whatever K_b.
#[test]
fn the_edge_of_activation_is_the_quasi_static_threshold() {
    let r_i: f64 = 0.081 * (1.0 - 0.19) / (1.0 + 0.19);
    let threshold = 9e3 / r_i + 9e4 - 1.11e4 * 9.81;
    assert!((threshold - 144_346.3).abs() < 0.1, "{threshold}");
    let tmp = tempfile::tempdir().unwrap();
    ok(&sweep(
        tmp.path(),
        &["--grid", "P=1.4e5:1.48e5:17", "--grid", "K_b=9.5e5:9.5e6:2:log"],
    ));
    let csv = fs::read_to_string(tmp.path().join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (p, activations) = (col("P"), col("activations"));
    for row in csv.lines().skip(1) {
        let f: Vec<&str> = row.split(',').collect();
        let (p, n): (f64, u64) = (f[p].parse().unwrap(), f[activations].parse().unwrap());
        // The grid steps by 500 N; the nearest point is 154 N above the threshold.
        assert_eq!(n > 0, p < threshold, "P = {p}: {n} activations");
    }
}

/// `asst design` prints the points `asst sweep` runs: the same index and swept columns, whatever
/// the names (the coupled system's `tool.P` included); a bad name is refused.
#[test]
fn a_design_lists_the_points_a_sweep_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let design = [
        "--grid",
        "P=2e4:1.5e5:3",
        "--random",
        "mu=0.1:0.3",
        "--samples",
        "4",
        "--seed",
        "9",
    ];
    ok(&sweep(tmp.path(), &design));
    let csv = fs::read_to_string(tmp.path().join("sweep.csv")).unwrap();
    let swept: Vec<String> = csv
        .lines()
        .map(|l| l.split(',').take(3).collect::<Vec<_>>().join(","))
        .collect();
    let out = asst(&[&["design"][..], &design].concat());
    ok(&out);
    let printed: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(printed, swept);
    let renamed = asst(&["design", "--grid", "tool.P=2e4:1.5e5:3", "--indices", "1:3"]);
    ok(&renamed);
    assert_eq!(
        String::from_utf8_lossy(&renamed.stdout),
        "index,tool.P\n1,8.5e4\n2,1.5e5\n"
    );
    let bad = asst(&["design", "--grid", "to ol=1:2:2"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("'to ol' is not a name"));
}
