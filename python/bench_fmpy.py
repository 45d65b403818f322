"""FMPy end to end: Figure 7, 5 s at 1 ms, wall time and the share of it spent inside the FMU.

Runs fmpy.simulate_fmu on fmu/ASST.fmu with the paper's loading as an input table (sampled every
1 ms, with and without set_input_derivatives). Every fmi2 call goes through a timing wrapper
around FMPy's ctypes function objects, so the time inside the FMU is measured per function; the
cost of a ctypes call itself (argument conversion, the timer) is measured on fmi2GetTypesPlatform,
which does nothing, and subtracted for the "net" figures.

usage: .venv/bin/python python/bench_fmpy.py [--fmu fmu/ASST.fmu] [--repeat 5] [--write docs/benchmarks.md]
"""

from __future__ import annotations

import argparse
import collections
import datetime
import os
import pathlib
import platform
import statistics
import time

import fmpy.simulation as sim
import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from asst_oracle import SCENARIOS, paper_start_values
from docs_section import write_section
from unpacked import Unpacked

H = 1e-3
OUTPUTS = ["Phi_b", "U_b", "omega_b", "v_b", "dPhi", "dU", "T_e", "T_i", "state"]


class Input(sim.Input):
    """FMPy 0.3.32's Input with a derivative buffer of one slot per continuous input."""

    def __init__(self, fmu, modelDescription, signals, set_input_derivatives=False):
        super().__init__(fmu, modelDescription, signals, set_input_derivatives)
        if signals is not None:
            self.continuous = [
                c._replace(derivatives=(type(c.derivatives)._type_ * len(c.vrs))()) for c in self.continuous
            ]


sim.Input = Input


class Timed:
    """Stands in for a ctypes function object in FMPy's table and times each call."""

    def __init__(self, name, f, acc, count):
        self.name, self.f, self.acc, self.count = name, f, acc, count
        self.argnames, self.argtypes, self.restype = f.argnames, f.argtypes, f.restype

    def __call__(self, *args):
        t0 = time.perf_counter_ns()
        r = self.f(*args)
        self.acc[self.name] += time.perf_counter_ns() - t0
        self.count[self.name] += 1
        return r


def table(sc):
    n = int(round(sc.t_end / H))
    t = np.arange(-1, n + 1) * H  # one row before the start: FMPy's first row gets no derivative
    v = sc.loading.values(t)
    tab = np.zeros(len(t), dtype=[("time", np.float64)] + [(k, np.float64) for k in v])
    tab["time"] = t
    for k in v:
        tab[k] = v[k]
    return tab


def one_run(md, unzipdir, sc, tab, derivatives, timed):
    acc, count = collections.Counter(), collections.Counter()
    fmu = FMU2Slave(
        guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bench"
    )
    if timed:
        for name, f in list(fmu._functions.items()):
            fmu._functions[name] = Timed(name, f, acc, count)
    t0 = time.perf_counter()
    fmu.instantiate()
    res = simulate_fmu(
        unzipdir,
        stop_time=sc.t_end,
        output_interval=H,
        start_values=paper_start_values(sc),
        input=tab,
        output=OUTPUTS,
        set_input_derivatives=derivatives,
        fmu_instance=fmu,
        model_description=md,
        timeout=600,
        terminate=True,
    )
    wall = time.perf_counter() - t0
    assert res["time"][-1] == sc.t_end, "truncated run"
    fmu.freeInstance()
    return wall, acc, count


def call_overhead_ns(md, unzipdir):
    """ns per timed ctypes call of a function that does nothing (fmi2GetTypesPlatform), and of
    fmi2GetReal for no variable (ctypes' conversion of four arguments, the FMU's entry checks)."""
    import ctypes

    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier)
    fmu.instantiate()
    acc, count = collections.Counter(), collections.Counter()
    f = Timed("p", fmu._functions["fmi2GetTypesPlatform"], acc, count)
    g = Timed("g", fmu._functions["fmi2GetReal"], acc, count)
    vr, val = (ctypes.c_uint32 * 1)(0), (ctypes.c_double * 1)()
    for _ in range(20000):
        f()
        g(fmu.component, vr, 0, val)
    fmu.freeInstance()
    return acc["p"] / count["p"], acc["g"] / count["g"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu", default="fmu/ASST.fmu")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--write", help="write the results into this markdown file")
    args = ap.parse_args()
    md = read_model_description(args.fmu)
    with Unpacked([args.fmu], prefix="bench-fmpy-") as files:
        bench(args, md, files[0])


def bench(args, md, unzipdir: str):
    """The measurements of `main` on the FMU unpacked into `unzipdir`."""
    sc = SCENARIOS["figure7"]
    tab = table(sc)
    steps = int(round(sc.t_end / H))
    overhead, empty_get = call_overhead_ns(md, unzipdir)
    lines = []
    for derivatives in (True, False):
        label = "set_input_derivatives=True" if derivatives else "inputs held (no derivatives)"
        one_run(md, unzipdir, sc, tab, derivatives, False)  # warm-up
        plain = [one_run(md, unzipdir, sc, tab, derivatives, False)[0] for _ in range(args.repeat)]
        timed = [one_run(md, unzipdir, sc, tab, derivatives, True) for _ in range(args.repeat)]
        wall = statistics.median(plain)
        mid = sorted(timed, key=lambda x: x[0])[len(timed) // 2]
        twall, acc, count = mid
        inside = sum(acc.values()) * 1e-9
        calls = sum(count.values())
        net = max(inside - calls * overhead * 1e-9, 0.0)
        do_step = acc["fmi2DoStep"] / count["fmi2DoStep"]
        lines.append(
            f"| {label} | {wall * 1e3:.1f} ms | {wall / steps * 1e6:.1f} us | {calls / steps:.1f} | "
            f"{inside / twall * 100:.1f} % | {net / twall * 100:.2f} % | {do_step / 1e3:.2f} us |"
        )
        print(f"{label}: wall {wall * 1e3:.1f} ms for {steps} steps ({wall / steps * 1e6:.1f} us/step), "
              f"median of {args.repeat}")
        print(f"  fmi2 calls per step {calls / steps:.1f}; inside the FMU (timed run, wall {twall * 1e3:.1f} ms): "
              f"{inside * 1e3:.1f} ms = {inside / twall * 100:.1f} % gross, {net * 1e3:.2f} ms = "
              f"{net / twall * 100:.2f} % net of {overhead:.0f} ns ctypes+timer per call")
        print(f"  fmi2DoStep {do_step:.0f} ns per call gross; per function (ms): "
              + ", ".join(f"{k} {v * 1e-6:.1f}" for k, v in acc.most_common(6)))
    print(f"ctypes call + timer overhead: {overhead:.0f} ns per call; fmi2GetReal of no variable {empty_get:.0f} ns")
    if args.write:
        cpu = ""
        try:
            cpu = next(ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name"))
        except (OSError, StopIteration):
            pass
        section = "\n".join(
            [
                "## FMPy end to end (python/bench_fmpy.py)",
                "",
                f"Figure 7, 5 s at 1 ms ({steps} steps), `fmpy.simulate_fmu` with the loading as an input table, "
                f"median of {args.repeat} runs. Measured {datetime.date.today()} on {cpu or platform.machine()} "
                f"({os.cpu_count()} cores, shared; load average {os.getloadavg()[0]:.1f} at the end), "
                f"Python {platform.python_version()}, FMPy 0.3.32. "
                "'inside' is the time in fmi2 calls (ctypes call included), 'net' subtracts the cost of a "
                f"ctypes call measured on a function that does nothing ({overhead:.0f} ns).",
                "",
                "| input mode | wall time | per step | fmi2 calls per step | inside the FMU | net | fmi2DoStep |",
                "| --- | --- | --- | --- | --- | --- | --- |",
                *lines,
                "",
                f"For scale: fmi2GetReal for no variable costs {empty_get:.0f} ns per call here (ctypes converts four "
                "arguments, the FMU checks its state), so most of the time 'inside' is the price of crossing "
                "from Python into C, not the model; benches/fmu_step.rs measures the FMU natively.",
                "",
                "Wall-clock figures on a shared machine: a load average above the core count inflates all of "
                "them. The share inside the FMU is the figure to watch: FMPy's own Python work per step "
                "(input interpolation, ctypes arrays, the recorder) is the rest.",
                "",
                "Command: `.venv/bin/python python/bench_fmpy.py --write docs/benchmarks.md`",
                "",
            ]
        )
        path = pathlib.Path(args.write)
        write_section(path, "## FMPy end to end", section)
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
