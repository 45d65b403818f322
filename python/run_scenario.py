"""Runs a scenario of the paper through ASST.fmu and writes OUT/<name>_fmu.csv and OUT/<name>_fmu.png.

The host is FMPy's FMU2Slave: at every communication point it sets the four inputs with their
exact first and second derivatives (the FMU extrapolates them quadratically over the step).
"""

import argparse
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

from asst_fmu import INT_OUTPUTS, REAL_OUTPUTS, SCENARIOS, Derived, Model, drive, write_csv  # noqa: E402
from asst_plot import plot_run  # noqa: E402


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
    csv_path = out / f"{args.scenario}_fmu.csv"
    write_csv(csv_path, res, ["time", "Phi_t"] + list(REAL_OUTPUTS) + list(INT_OUTPUTS))
    png_path = out / f"{args.scenario}_fmu.png"
    T_a = Derived.of(sc.params).T_a
    plot_run(res, png_path, f"{args.scenario} through ASST.fmu (FMPy host, step {args.dt} s)", T_a)
    n = len(res["time"]) - 1
    print(f"{n} steps in {wall:.3f} s; events: {res['n_activations'][-1]} activations, "
          f"{res['n_turns'][-1]} turns, {res['n_returns'][-1]} returns")
    print(f"wrote {csv_path} and {png_path}")


if __name__ == "__main__":
    main()
