"""Runs a scenario of the paper through ASST.fmu and writes OUT/<name>_fmu.csv and OUT/<name>_fmu.png.

The host is FMPy's FMU2Slave: at every communication point it sets the four inputs with their
exact first and second derivatives (the FMU extrapolates them quadratically over the step). The
plot draws the exact solution of the model library (`asst run`, $ASST_BIN or target/*/asst) over
the FMU's run, with their difference.
"""

import argparse
import os
import pathlib
import subprocess
import tempfile
import time

from asst_fmu import INT_OUTPUTS, REAL_OUTPUTS, Model, drive, read_csv, write_csv
from asst_oracle import SCENARIOS, Derived
from asst_plot import differences, plot_run
from console import say, tell

ROOT = pathlib.Path(__file__).resolve().parents[1]


def asst_binary() -> str | None:
    """$ASST_BIN, else the release build of this tree, else the debug one."""
    if os.environ.get("ASST_BIN"):
        return os.environ["ASST_BIN"]
    for profile in ("release", "debug"):
        path = ROOT / "target" / profile / "asst"
        if path.is_file():
            return str(path)
    return None


def exact_run(name: str, dt: float, t_end: float | None) -> dict:
    """The columns of `asst run NAME --dt DT [--t-end T] --no-plots`."""
    asst = asst_binary()
    if asst is None:
        raise SystemExit("error: no asst binary for the exact solution: build it (cargo build -p asst-cli) or set ASST_BIN")
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [asst, "run", name, "--out", tmp, "--dt", repr(dt), "--no-plots"]
        if t_end is not None:
            cmd += ["--t-end", repr(t_end)]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            raise SystemExit(done.stderr.strip() or f"error: {' '.join(cmd)} failed")
        return read_csv(pathlib.Path(tmp) / f"{name}.csv")


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("scenario", choices=sorted(SCENARIOS))
    ap.add_argument("--fmu", default="fmu/ASST.fmu")
    ap.add_argument("--out", default="out")
    ap.add_argument("--dt", type=float, default=1e-3)
    ap.add_argument("--t-end", type=float, default=None)
    args = ap.parse_args()
    sc = SCENARIOS[args.scenario]
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with Model(args.fmu) as model:
        inst = model.instance(args.scenario)
        t0 = time.perf_counter()
        try:
            res = drive(inst, sc, args.dt, args.t_end)
        finally:
            inst.free()
        wall = time.perf_counter() - t0
    res["Phi_t"] = sc.loading.Omega_t * res["time"]
    exact = exact_run(args.scenario, args.dt, args.t_end)
    csv_path = out / f"{args.scenario}_fmu.csv"
    write_csv(csv_path, res, ["time", "Phi_t"] + list(REAL_OUTPUTS) + list(INT_OUTPUTS))
    png_path = out / f"{args.scenario}_fmu.png"
    T_a = Derived.of(sc.params).T_a
    worst = {k: v[0].max() for k, v in differences(res, exact).items()}
    plot_run(res, png_path, f"{args.scenario} through ASST.fmu (FMPy host, step {args.dt} s, exact input derivatives), "
             "with the exact solution of asst run", T_a, exact=exact)
    n = len(res["time"]) - 1
    say(f"{n} steps in {wall:.3f} s; events: {res['n_activations'][-1]} activations, "
        f"{res['n_turns'][-1]} turns, {res['n_returns'][-1]} returns")
    say("largest |FMU - exact|: " + ", ".join(f"{k} {v:.1e}" for k, v in worst.items()))
    say(f"wrote {csv_path} and {png_path}")


if __name__ == "__main__":
    main()
