"""`asst couple` and `asst sweep --ssp`: the project's master (crates/cosim) on fmu/DrillingSystem.ssp
against two others that run the same FMUs: the Python master of python/drilling_system.py, which
makes the same calls in the same order (so the same bits), and libcosim, which runs the SSP's
Jacobi algorithm in its own C++ (to 1e-9 of every column's range). Then the measures against
drilling_system.metrics, a coupled sweep against single runs, and every bad input."""

import csv
import os
import pathlib
import re
import subprocess
import zipfile
from dataclasses import replace

import numpy as np
import pytest

import drilling_system as ds
from conftest import ROOT, asst_cli

SSP = ROOT / "fmu" / "DrillingSystem.ssp"
T_END = 5.0
# run_fmpy's recorded columns and the SSP's outputs they are.
COLUMNS = {
    "omega_td": "string.omega_drive",
    "T_drive": "string.T_drive",
    "omega_top": "string.omega_end",
    "omega_bit": "tool.omega_b",
    "stroke": "tool.dU",
    "state": "tool.state",
    "T_top": "tool.T_top",
    "WOB": "rock.W_b",
    "TOB": "rock.T_b",
}


def asst(*args, check=True):
    r = subprocess.run(asst_cli() + [str(a) for a in args], cwd=ROOT, capture_output=True, text=True, timeout=900)
    if check and r.returncode != 0:
        pytest.fail(f"asst {' '.join(map(str, args))}: {r.stderr}")
    return r


def read_csv(path: pathlib.Path) -> dict:
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """asst couple's runs of the SSP, by algorithm: (columns, metrics)."""
    out = {}
    for master in ("gauss-seidel", "jacobi"):
        d = tmp_path_factory.mktemp(master)
        asst("couple", SSP, "--out", d, "--t-end", T_END, "--master", master, "--no-plots")
        out[master] = (read_csv(d / "coupled.csv"), read_csv(d / "metrics.csv"))
    return out


@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
def test_asst_couple_is_the_python_master_bit_for_bit(runs, master):
    cols, _ = runs[master]
    rec = ds.run_fmpy(replace(ds.CASES["pendulum"], t_end=T_END), master)
    assert np.array_equal(cols["time"], rec["time"])
    assert rec["state"].max() > 0, "the tool activates"
    for col, name in COLUMNS.items():
        assert np.array_equal(cols[name], rec[col]), f"{name}: largest difference {np.max(np.abs(cols[name] - rec[col]))}"


def libcosim_every_output(t_end: float, h: float) -> dict:
    """libcosim's own run of the SSP, every output of every component after each step."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(str(SSP), step_size=int(round(h * 1e9)))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer=observer)
    outputs = []
    for s in ex.slave_infos():
        for v in ex.slave_variables(s.index):
            if v.causality == 2 and v.type in (0, 1):  # output; Real, Integer
                outputs.append((s.index, f"{s.name.decode()}.{v.name.decode()}", v.reference, v.type))
    n = int(round(t_end / h))
    rec = {name: np.empty(n) for _, name, _, _ in outputs}
    for k in range(n):
        assert ex.step(), f"libcosim step {k} failed"
        for index, name, ref, ty in outputs:
            get = observer.last_real_values if ty == 0 else observer.last_integer_values
            rec[name][k] = get(index, [ref])[0]
    return rec


def test_jacobi_is_libcosims_run_of_the_same_ssp(runs):
    cols, _ = runs["jacobi"]
    lc = libcosim_every_output(T_END, 1e-3)
    names = [c for c in cols if c != "time"]
    assert set(names) <= set(lc), f"outputs libcosim lacks: {set(names) - set(lc)}"
    assert len(names) > 40, names
    worst = 0.0
    for name in names:
        ours, theirs = cols[name][1:], lc[name]
        scale = max(np.ptp(ours), np.max(np.abs(ours)) * 1e-12, 1e-300)
        err = np.max(np.abs(ours - theirs)) / scale
        worst = max(worst, err)
        assert err <= 1e-9, f"{name}: {err:.2e} of its range"
    print(f"largest difference: {worst:.1e} of a column's range")


def test_the_measures_are_drilling_system_metrics(runs):
    cols, metrics = runs["gauss-seidel"]
    rec = {col: cols[name] for col, name in COLUMNS.items()}
    rec["time"] = cols["time"]
    want = ds.metrics(rec)
    assert set(metrics) == set(want)
    for key, value in want.items():
        assert metrics[key][0] == pytest.approx(value, rel=1e-12, abs=1e-15), key


def test_a_coupled_sweep_row_is_asst_couple_at_that_point(tmp_path):
    t_end = 10.0
    asst("sweep", "--ssp", SSP, "--out", tmp_path / "s", "--grid", "tool.P=2e4:1e9:2", "--t-end", t_end)
    with open(tmp_path / "s" / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["ok", "ok"]
    for row in rows:
        d = tmp_path / f"P{row['tool.P']}"
        asst("couple", SSP, "--out", d, "--t-end", t_end, "--set", f"tool.P={row['tool.P']}", "--no-plots")
        single = read_csv(d / "metrics.csv")
        for key in single:
            assert float(row[key]) == single[key][0], (row["tool.P"], key)
    tool, rigid = rows
    assert float(tool["time_activated"]) > 0.05 and float(tool["max_stroke"]) > 1e-3, tool
    assert float(rigid["time_activated"]) == 0.0 and float(rigid["max_stroke"]) == 0.0, rigid


def test_a_point_an_fmu_refuses_is_its_row_and_the_sweep_says_so(tmp_path):
    r = asst("sweep", "--ssp", SSP, "--out", tmp_path, "--grid", "tool.P=-1:4e4:2", "--t-end", 1, check=False)
    assert r.returncode == 1, r.stderr
    with open(tmp_path / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows[0]["status"].startswith("error:") and "P = -1" in rows[0]["status"], rows[0]
    assert rows[1]["status"] == "ok"
    assert len(r.stderr.strip().splitlines()) == 1 and "1 of 2 points failed" in r.stderr, r.stderr


def ssp_without(tmp_path: pathlib.Path, member: str) -> pathlib.Path:
    out = tmp_path / "broken.ssp"
    with zipfile.ZipFile(SSP) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.infolist():
            if item.filename != member:
                dst.writestr(item, src.read(item.filename))
    return out


BAD = [
    (["couple", "nowhere.ssp"], "no such SSP"),
    (["couple", "GARBAGE"], "not an SSP archive"),
    (["couple", "NO_BITROCK"], "has no resources/BitRock.fmu"),
    (["couple", SSP, "--set", "tol.P=1"], "no component 'tol' (the system has string, tool, rock)"),
    (["couple", SSP, "--set", "tool.Q=1"], "tool has no variable Q (it takes M_b, I_b, K_b"),
    (["couple", SSP, "--set", "tool.P=-1"], "P = -1.0 is outside"),
    (["couple", SSP, "--set", "tool.W_b=1"], "fed by rock.W_b"),
    (["couple", SSP, "--set", "string.N=2.5"], "no Integer value"),
    (["couple", SSP, "--set", "tool.P=1e5kN"], "'1e5kN' is not a number: values take no unit: tool.P is in N, so 1e5kN is tool.P=1e8"),
    (["couple", SSP, "--set", "tool.K_B=1"], "--set tool.K_B: tool has no variable K_B: did you mean 'tool.K_b'?"),
    (["couple", SSP, "--t-end", "1", "--h", "0.3"], "not a whole number of steps"),
    (["couple", SSP, "--master", "newton"], "allowed gauss-seidel, jacobi"),
    # A loop far beyond its step limit: the loads diverge until an FMU refuses them, where the run
    # stops. (With the rock's slopes taken implicitly 50 ms runs the 20 s; 0.1 s stops at 0.8 s.)
    (["couple", SSP, "--t-end", "20", "--h", "0.1"], "at t = "),
    (["sweep", "--ssp", SSP, "--grid", "tool.Q=1:2:2"], "tool has no variable Q"),
    (["sweep", "--ssp", SSP, "--grid", "string.N=2:5:3"], "no Integer value"),
    (["sweep", "figure7", "--ssp", SSP, "--grid", "tool.P=1:2:2"], "give no scenario"),
]


@pytest.mark.parametrize("args,says", BAD, ids=[" ".join(map(str, a[1:]))[:40] for a, _ in BAD])
def test_every_bad_input_is_one_line_and_leaves_nothing(tmp_path, args, says):
    fix = {"GARBAGE": tmp_path / "garbage.ssp", "NO_BITROCK": None}
    (tmp_path / "garbage.ssp").write_text("not a zip")
    if "NO_BITROCK" in args:
        fix["NO_BITROCK"] = ssp_without(tmp_path, "resources/BitRock.fmu")
    args = [fix.get(a, a) if isinstance(a, str) else a for a in args]
    out = tmp_path / "out"
    r = asst(*args, "--out", out, check=False)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:"), r.stderr
    assert says in lines[0], lines[0]
    assert "Traceback" not in r.stderr and "panicked" not in r.stderr
    left = sorted(p.name for p in out.iterdir()) if out.exists() else []
    assert left == [], left


def test_a_run_in_a_log_prints_its_progress_and_a_closed_stdout_is_no_panic(tmp_path):
    env = dict(os.environ, ASST_PROGRESS="0.05")
    r = subprocess.run(asst_cli() + ["couple", str(SSP), "--out", str(tmp_path / "a"), "--t-end", "20", "--no-plots"],
                       capture_output=True, text=True, env=env, timeout=900)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    assert lines, "no progress in the log"
    for line in lines:
        assert re.fullmatch(r"couple: [\d.]+ of 20 s simulated \(\d+ %\), [\d.]+ s per s, .+ left", line), line
    # The reader of stdout gone: the run is done all the same, without a word about the pipe.
    p = subprocess.Popen(asst_cli() + ["couple", str(SSP), "--out", str(tmp_path / "b"), "--t-end", "1", "--no-plots"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    p.stdout.close()
    err = p.stderr.read()
    assert p.wait(timeout=900) == 0 and "panicked" not in err and "Broken pipe" not in err, err
    assert (tmp_path / "b" / "coupled.csv").is_file()


def test_the_plot_and_the_files_of_a_run(tmp_path):
    r = asst("couple", SSP, "--out", tmp_path, "--t-end", 2)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["coupled.csv", "coupled.png", "metrics.csv"]
    assert (tmp_path / "coupled.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    cols = read_csv(tmp_path / "coupled.csv")
    assert len(cols["time"]) == 2001 and cols["time"][-1] == 2.0
    assert "gauss-seidel" in r.stdout and "stick_fraction" in r.stdout
    assert all(np.all(np.isfinite(v)) for v in cols.values())
