//! The `asst` command line, run as a user runs it: the built binary, a temporary output directory.
//!
//! The CSV is checked against the paper's closed forms that hold exactly whatever the solver
//! does: the loading of Section 4.1, Eq (1), Eq (11) with zero top accelerations, Eq (12) with
//! D_b = 0, Eq (13) from Table 2 by hand, and Eq (15) in the non-activated state. Events are
//! checked against the switching rules of Section 3.2.

use std::f64::consts::PI;
use std::path::Path;
use std::process::{Command, Output};

const HEADER: &str = "time,Phi_t,U_t,W_b,T_b,Phi_b,U_b,omega_b,v_b,dPhi,dU,T_e,T_i,T_a,state";

fn asst(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_asst"))
        .args(args)
        .output()
        .expect("the asst binary runs")
}

/// Table 2 by hand: tan(pi/4 - atan(mu)) = (1 - mu) / (1 + mu), tan(pi/4) = 1.
struct Table2;
impl Table2 {
    const M_B: f64 = 1.11e4;
    const K_B: f64 = 9.5e5;
    const P: f64 = 1e5;
    const R_S: f64 = 0.081;
    const MU: f64 = 0.19;
    const G: f64 = 9.81;
    fn r_i() -> f64 {
        Self::R_S * (1.0 - Self::MU) / (1.0 + Self::MU)
    }
    fn alpha() -> f64 {
        Self::R_S
    }
}

/// Agreement to within a few units of rounding of the larger magnitude involved.
fn close(a: f64, b: f64, scale: f64, ulps: f64) -> bool {
    (a - b).abs() <= ulps * f64::EPSILON * scale.abs().max(a.abs()).max(b.abs())
}

struct Csv {
    header: String,
    /// Raw fields, for the format checks.
    text: Vec<Vec<String>>,
    /// Parsed floats (all columns but state) and the state.
    rows: Vec<([f64; 14], i64)>,
}

fn read_csv(path: &Path) -> Csv {
    let body = std::fs::read_to_string(path).expect("CSV written");
    let mut lines = body.lines();
    let header = lines.next().unwrap_or_default().to_string();
    let mut text = vec![];
    let mut rows = vec![];
    for line in lines {
        let fields: Vec<String> = line.split(',').map(str::to_string).collect();
        assert_eq!(fields.len(), 15, "row {line}");
        let mut v = [0.0; 14];
        for (k, f) in fields[..14].iter().enumerate() {
            v[k] = f
                .parse()
                .unwrap_or_else(|_| panic!("field {f} of row {line} is a number"));
        }
        let state: i64 = fields[14].parse().expect("state is an integer");
        rows.push((v, state));
        text.push(fields);
    }
    Csv { header, text, rows }
}

/// Exactly 17 significant digits in scientific notation: [-]d.dddddddddddddddde[-]x.
fn is_17_digits(f: &str) -> bool {
    let m = f.strip_prefix('-').unwrap_or(f);
    let Some((mant, exp)) = m.split_once('e') else {
        return false;
    };
    let digits: String = mant.chars().filter(|c| *c != '.').collect();
    mant.as_bytes().get(1) == Some(&b'.')
        && digits.len() == 17
        && digits.chars().all(|c| c.is_ascii_digit())
        && exp.trim_start_matches('-').parse::<u32>().is_ok()
}

fn files_in(dir: &Path) -> Vec<String> {
    match std::fs::read_dir(dir) {
        Ok(rd) => rd
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect(),
        Err(_) => vec![],
    }
}

#[test]
fn figure7_csv_events_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = asst(&["run", "figure7", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    let mut files = files_in(&out);
    files.sort();
    assert_eq!(files, ["figure7.csv", "figure7.png", "figure7_events.json"]);

    let csv = read_csv(&out.join("figure7.csv"));
    assert_eq!(csv.header, HEADER);
    // 0 to 5 s every 1 ms, both ends included.
    assert_eq!(csv.rows.len(), 5001);
    for fields in &csv.text {
        for f in &fields[..14] {
            assert!(is_17_digits(f), "{f} has not 17 significant digits");
            let v: f64 = f.parse().unwrap();
            assert_eq!(format!("{v:.16e}"), *f, "{f} does not round-trip");
        }
    }

    let (r_i, alpha) = (Table2::r_i(), Table2::alpha());
    let t_a = r_i * (Table2::P + Table2::M_B * Table2::G);
    let mut seen = [false; 4];
    for (i, (v, state)) in csv.rows.iter().enumerate() {
        let [
            t,
            phi_t,
            u_t,
            w_b,
            t_b,
            phi_b,
            u_b,
            _omega_b,
            _v_b,
            dphi,
            du,
            t_e,
            t_i,
            t_a_csv,
        ] = *v;
        // Time kept as i * dt, never accumulated.
        assert_eq!(t, i as f64 * 1e-3);
        assert!((0..=3).contains(state), "state {state}");
        seen[*state as usize] = true;
        // The loading of Section 4.1: Phi_t = pi t, U_t = 0, W_b = 1e4 (8 + sin 2 pi t),
        // T_b = 1e3 (8 + sin 2 pi t).
        assert!(close(phi_t, PI * t, 1.0, 8.0), "Phi_t at {t}: {phi_t}");
        assert_eq!(u_t, 0.0);
        assert!(close(w_b, 1e4 * (8.0 + (2.0 * PI * t).sin()), 1e4, 32.0), "W_b at {t}");
        assert!(close(t_b, 1e3 * (8.0 + (2.0 * PI * t).sin()), 1e3, 32.0), "T_b at {t}");
        // Eq (13) from Table 2 by hand.
        assert!(close(t_a_csv, t_a, t_a, 8.0), "T_a = {t_a_csv}, by hand {t_a}");
        // Eq (11) with zero top accelerations.
        assert!(
            close(t_e, r_i * w_b + t_b, t_a, 16.0),
            "T_e at {t}: {t_e} vs {}",
            r_i * w_b + t_b
        );
        // Eq (12) with D_b = 0, and Eq (1).
        assert!(
            close(t_i, t_a + Table2::K_B * alpha * r_i * dphi, t_a, 16.0),
            "T_i at {t}"
        );
        assert!(close(du, alpha * dphi, 0.0, 4.0), "dU at {t}");
        assert!(dphi >= 0.0, "dPhi = {dphi} < 0 at {t}");
        // Eq (15): at rest the bottom moves with the top.
        if *state == 0 {
            assert_eq!(phi_b, phi_t, "Phi_b at {t}");
            assert_eq!(u_b, u_t, "U_b at {t}");
            assert_eq!(dphi, 0.0);
        }
        // Below the activation torque the tool cannot be at rest with T_e > T_a (level-triggered
        // activation, Section 3.2).
        if *state == 0 {
            assert!(t_e <= t_a * (1.0 + 1e-12), "at rest with T_e = {t_e} > T_a at {t}");
        }
    }
    // Compression, expansion and rest all show in the sampled states (a turn is an instant).
    assert!(seen[0] && seen[1] && seen[3], "states seen {seen:?}");

    let json = std::fs::read_to_string(out.join("figure7_events.json")).unwrap();
    let events: serde_json::Value = serde_json::from_str(&json).expect("events JSON parses");
    let events = events.as_array().expect("a JSON list");
    assert!(!events.is_empty());
    // Floats in the shortest text that reads back the same f64.
    for key in ["\"t\": ", "\"dPhi\": ", "\"dPhi_dot\": "] {
        for (at, _) in json.match_indices(key) {
            let rest = &json[at + key.len()..];
            let text = &rest[..rest.find([',', '}']).unwrap()];
            let v: f64 = text.parse().unwrap_or_else(|_| panic!("{key}{text} is a number"));
            assert_eq!(
                format!("{v:e}"),
                text,
                "{key}{text} is not the shortest round-trip form"
            );
        }
    }
    let mut last = 0.0;
    let mut kinds_per_period = vec![vec![]; 5];
    for e in events {
        let t = e["t"].as_f64().expect("t");
        let kind = e["kind"].as_str().expect("kind");
        let (from, to) = (e["from"].as_i64().unwrap(), e["to"].as_i64().unwrap());
        let (dphi, dphi_dot) = (e["dPhi"].as_f64().unwrap(), e["dPhi_dot"].as_f64().unwrap());
        assert!((0.0..=5.0).contains(&t), "event time {t}");
        assert!(t >= last, "events out of order at {t}");
        last = t;
        // Section 3.2: activation and re-activation from rest into compression, a turn between
        // compression and expansion with dPhi > 0 and dPhi_dot = 0, a return from expansion to
        // rest at dPhi = 0.
        match kind {
            "activation" | "reactivation" => {
                assert_eq!((from, to), (0, 1), "{e}");
                assert_eq!(dphi, 0.0);
            }
            "turn" => {
                assert!((from, to) == (1, 3) || (from, to) == (3, 1), "{e}");
                assert!(dphi > 0.0 && dphi_dot == 0.0, "{e}");
            }
            "return" => {
                assert_eq!((from, to), (3, 0), "{e}");
                assert!(dphi == 0.0 && dphi_dot < 0.0, "{e}");
            }
            other => panic!("unknown event kind {other}"),
        }
        kinds_per_period[(t as usize).min(4)].push(kind.to_string());
    }
    // Figure 7 is periodic (period 1 s of the loading) and goes through activation, turn and
    // return in each period (Section 4.1).
    for (k, kinds) in kinds_per_period.iter().enumerate() {
        for want in ["activation", "turn", "return"] {
            assert!(kinds.iter().any(|x| x == want), "no {want} in [{k}, {}) s", k + 1);
        }
    }

    let png = std::fs::read(out.join("figure7.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

#[test]
fn overrides_reach_parameters_and_loading() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path();
    // Constant forcing below T_a (W_1 = T_1 = 0, r_i W_0 + T_0 = 8.41e3 N m < T_a = 8.76e3 N m
    // with P = 0.5e5 N):
    // the tool never activates (Section 3.2), and Eq (15) holds throughout.
    let o = asst(&[
        "run",
        "figure7",
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
        "--t-end",
        "1",
        "--dt",
        "0.01",
        "--set",
        "W_1=0",
        "--set",
        "T_1=0",
        "--set",
        "T_0=4e3",
        "--set",
        "P=0.5e5",
    ]);
    assert!(o.status.success(), "stderr: {}", String::from_utf8_lossy(&o.stderr));
    let mut files = files_in(out);
    files.sort();
    assert_eq!(files, ["figure7.csv", "figure7_events.json"]);
    let csv = read_csv(&out.join("figure7.csv"));
    assert_eq!(csv.rows.len(), 101);
    let r_i = Table2::r_i();
    let t_a = r_i * (0.5e5 + Table2::M_B * Table2::G);
    for (v, state) in &csv.rows {
        assert_eq!(*state, 0);
        assert_eq!(v[3], 8e4);
        assert_eq!(v[4], 4e3);
        assert!(close(v[13], t_a, t_a, 8.0), "T_a = {}, by hand {t_a}", v[13]);
        assert_eq!(v[5], v[1]);
    }
    let json = std::fs::read_to_string(out.join("figure7_events.json")).unwrap();
    let events: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(events.as_array().map(Vec::len), Some(0));
}

#[test]
fn every_scenario_runs_and_plots() {
    for name in ["figure7", "figure8a", "figure8b", "figure8c", "figure9"] {
        let dir = tempfile::tempdir().unwrap();
        let o = asst(&[
            "run",
            name,
            "--out",
            dir.path().to_str().unwrap(),
            "--t-end",
            "1",
            "--dt",
            "0.005",
        ]);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        let csv = read_csv(&dir.path().join(format!("{name}.csv")));
        assert_eq!(csv.rows.len(), 201, "{name}");
        let png = std::fs::read(dir.path().join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}");
        assert!(png.len() < 300_000, "{name}.png is {} bytes", png.len());
    }
}

#[test]
fn list_names_every_scenario() {
    let o = asst(&["list"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for name in ["figure7", "figure8a", "figure8b", "figure8c", "figure9"] {
        assert!(text.contains(name), "{name} missing from:\n{text}");
    }
}

#[test]
fn bad_arguments_give_one_line_and_no_files() {
    let cases: &[(&[&str], &str)] = &[
        (&["run", "figure10"], "figure10"),
        (&["run", "figure7", "--set", "X=1"], "X"),
        (&["run", "figure7", "--set", "M_b=abc"], "abc"),
        (&["run", "figure7", "--set", "M_b"], "M_b"),
        (&["run", "figure7", "--set", "M_b=-1"], "M_b"),
        (&["run", "figure7", "--set", "theta=2"], "theta"),
        (&["run", "figure7", "--set", "P=NaN"], "NaN"),
        (&["run", "figure7", "--set", "omega=inf"], "omega"),
        (&["run", "figure7", "--set", "K_b=0"], "K_b"),
        (&["run", "figure7", "--dt", "0"], "--dt"),
        (&["run", "figure7", "--dt=-1e-3"], "--dt"),
        (&["run", "figure7", "--dt", "-1e-3"], "--dt"),
        (&["run", "figure7", "--dt", "NaN"], "--dt"),
        (&["run", "figure7", "--dt", "abc"], "--dt"),
        (&["run", "figure7", "--t-end", "0"], "--t-end"),
        (&["run", "figure7", "--t-end", "inf"], "--t-end"),
        (&["run", "figure7", "--dt", "1e-12"], "dt"),
        (&["run", "figure7", "--bogus"], "--bogus"),
    ];
    for (args, culprit) in cases {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        let mut all: Vec<&str> = args.to_vec();
        all.extend(["--out", out.to_str().unwrap()]);
        let o = asst(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: stderr is not one line:\n{err}"
        );
        assert!(err.contains(culprit), "{args:?}: stderr does not name {culprit}: {err}");
        assert!(!err.contains('\x1b'), "{args:?}: escape codes in {err:?}");
        assert!(
            files_in(dir.path()).is_empty(),
            "{args:?} left {:?}",
            files_in(dir.path())
        );
        // An existing, empty output directory stays empty.
        std::fs::create_dir(&out).unwrap();
        let o = asst(&all);
        assert!(!o.status.success());
        assert!(files_in(&out).is_empty(), "{args:?} wrote {:?}", files_in(&out));
    }
    // A missing --out is one line too, naming the option.
    let o = asst(&["run", "figure7"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("--out"), "{err}");
}

/// The pixels of a PNG: width, height and the decoded image (the compressed bytes depend on the
/// deflate backend a build links, not on the picture).
fn pixels(png_bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(png_bytes))
        .read_info()
        .expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("one frame");
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// docs/figure7.png (the README's figure, and the one the FMU's documentation page embeds at
/// packaging) is the picture `asst run figure7` draws today, pixel for pixel, and small.
#[test]
fn readme_figure_is_the_plot_of_asst_run() {
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/figure7.png");
    let committed = std::fs::read(&committed).expect("docs/figure7.png is committed");
    assert!(
        committed.len() < 300_000,
        "docs/figure7.png is {} bytes",
        committed.len()
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = asst(&["run", "figure7", "--out", out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let drawn = std::fs::read(dir.path().join("figure7.png")).unwrap();
    assert!(
        pixels(&drawn) == pixels(&committed),
        "docs/figure7.png is not the picture of `asst run figure7`: copy the new plot over it"
    );
}
