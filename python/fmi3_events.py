"""Where the FMI 3.0 ASST returns early, against the events of `asst run`'s exact solution
(docs/fmi3.md, "Measured"): FMPy's FMU3Slave on fmu/fmi3/ASST.fmu at a fixed communication step
(0.1 s by default), early return allowed, with and without event mode, inputs as values at the
communication points (FMI 3.0 Co-Simulation has no input derivatives); `asst run <scenario>`
writes the events, for the scenario itself (Figure 7 by default) and for its tool under the mean
loads (W_1 = T_1 = 0: the inputs a held load represents exactly). For each run it prints the number of the exact solution's event
instants inside the run, the early returns, the largest distance of a return from the nearest
exact event, and how many exact event instants have no return within 1e-12 s.

    .venv/bin/python python/fmi3_events.py                      # builds nothing: run build-fmu.sh first
    .venv/bin/python python/fmi3_events.py --h 0.05 --asst target/release/asst
    .venv/bin/python python/fmi3_events.py --scenario figure7 figure8a figure8c figure9
"""

from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time
from dataclasses import replace

from fmpy import read_model_description
from fmpy.fmi3 import FMU3Slave

from asst_oracle import SCENARIOS, paper_start_values
from unpacked import Unpacked

ROOT = pathlib.Path(__file__).resolve().parent.parent
TOL = 1e-12


def exact_events(asst: str, scenario: str, sets: list[str]) -> list[dict]:
    """The events JSON of `asst run <scenario>` with the given --set overrides."""
    with tempfile.TemporaryDirectory(prefix="asst-events-") as out:
        cmd = [asst, "run", scenario, "--out", out, "--no-plots"]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, capture_output=True, timeout=600)
        return json.loads((pathlib.Path(out) / f"{scenario}_events.json").read_text())


def early_returns(folder: str, md, sc, loading, h: float, t_end: float, event_mode: bool) -> list[float]:
    """lastSuccessfulTime of every fmi3DoStep that returned early, the master continuing from it
    to its next grid point k h; inputs set as values at every communication point."""
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="ASST", instanceName="events")
    fmu.instantiate(eventModeUsed=event_mode, earlyReturnAllowed=True)
    params = paper_start_values(sc)
    fmu.enterInitializationMode(startTime=0.0, stopTime=t_end)
    fmu.setFloat64([vr[n] for n in params], [float(x) for x in params.values()])
    fmu.exitInitializationMode()
    if event_mode:
        fmu.updateDiscreteStates()
        fmu.enterStepMode()
    t, k, n, returns = 0.0, 0, round(t_end / h), []
    while k < n:
        nxt = (k + 1) * h
        u = {name: d[0] for name, d in loading.derivatives(t).items()}
        fmu.setFloat64([vr[x] for x in u], list(u.values()))
        _event, _terminate, early, last = fmu.doStep(t, nxt - t)
        if early:
            if event_mode:
                fmu.enterEventMode()
                fmu.updateDiscreteStates()
                fmu.enterStepMode()
            returns.append(last)
            t = last
        else:
            t, k = nxt, k + 1
    fmu.terminate()
    fmu.freeInstance()
    return returns


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(ROOT / "fmu" / "fmi3" / "ASST.fmu"))
    ap.add_argument("--asst", default=str(ROOT / "target" / "release" / "asst"), help="the asst command line")
    ap.add_argument("--h", type=float, default=0.1, help="communication step [s]")
    ap.add_argument("--scenario", nargs="+", choices=sorted(SCENARIOS), default=["figure7"])
    args = ap.parse_args()
    md = read_model_description(args.fmu)
    cases = []
    for name in args.scenario:
        sc = SCENARIOS[name]
        cases += [
            (f"{name}, mean loads (W_1=T_1=0)", sc, replace(sc.loading, W_1=0.0, T_1=0.0), ["W_1=0", "T_1=0"]),
            (f"{name} (harmonic loads)", sc, sc.loading, []),
        ]
    print(f"h = {args.h} s, 5 s, FMPy FMU3Slave on {args.fmu}, exact events from {args.asst} run")
    print("case | event mode | exact event instants | early returns | max |return - nearest event| [s] | instants without a return within 1e-12 s")
    with Unpacked([args.fmu]) as up:
        for name, sc, case_loading, sets in cases:
            instants = sorted({e["t"] for e in exact_events(args.asst, sc.name, sets) if 0.0 < e["t"] < 5.0})
            for event_mode in (False, True):
                t0 = time.perf_counter()
                returns = early_returns(up[0], md, sc, case_loading, args.h, 5.0, event_mode)
                dt = time.perf_counter() - t0
                worst = max((min(abs(r - e) for e in instants) for r in returns), default=0.0)
                missed = sum(1 for e in instants if not any(abs(r - e) <= TOL for r in returns))
                print(f"{name} | {'yes' if event_mode else 'no'} | {len(instants)} | {len(returns)} | {worst:.3g} | {missed}  ({dt:.2f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
