"""The cost of a coupled step under the project's master (crates/cosim, `asst couple`) against the
FMUs' own work and against libcosim's own C++ loop on the same SSP. scripts/bench-couple.sh builds
the FMUs and the bench binary and runs this; it prints a Markdown table (docs/benchmarks.md).

* Instructions (callgrind, repeatable on a noisy machine): the bench binary run 1 and 3 times over
  2 s at 1 ms; (3 runs - 1 run) / (2 x 2000) is one communication step with loading and start-up
  cancelled. Inside it, the inclusive cost of the calls into each FMU's exported functions, from
  the call sites in the callgrind file: fmi2DoStep is the FMU's own step; get, set and
  derivatives are the FMI traffic; the rest is the master's own work. The FMUs' host steps (each
  FMU's inputs set once, its step, its outputs read once, as scripts/bench-step.sh counts the
  ASST's) are Jacobi's FMU calls, which are exactly that.
* CPU time of the pendulum, 20 s at 1 ms: the bench binary run 1 and 1 + k times, the difference
  over k (loading excluded), against libcosim's `simulate_until` over the same 20 s
  (time.process_time, all of libcosim's threads), alternated, min and median of the rounds.
"""

from __future__ import annotations

import argparse
import collections
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def callgrind(cmd: list[str]) -> tuple[int, collections.Counter]:
    """Total instructions and the inclusive cost of the calls into fmi2* functions by (library,
    function)."""
    with tempfile.NamedTemporaryFile(suffix=".cg") as f:
        r = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={f.name}", *cmd],
                           capture_output=True, text=True, timeout=1800)
        if r.returncode != 0:
            sys.exit(f"callgrind failed: {r.stderr[-2000:]}")
        total = int(re.search(r"Collected : (\d+)", r.stderr).group(1))
        return total, calls(f.name)


def calls(path: str) -> collections.Counter:
    """The cost lines that follow each `calls=` line whose callee (cfn) is an exported fmi2 function, by
    the callee's object (cob, else the caller's ob) and name; callgrind compresses names to
    "(id) name" on first use and "(id)" after."""
    names: dict[str, dict[str, str]] = {"ob": {}, "fn": {}}

    def name(kind: str, text: str) -> str:
        m = re.match(r"\((\d+)\)(?: (.*))?", text)
        if not m:
            return text
        if m.group(2) is not None:
            names[kind][m.group(1)] = m.group(2)
        return names[kind].get(m.group(1), m.group(1))

    out: collections.Counter = collections.Counter()
    ob = cob = cfn = None
    pending = False
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if pending:
                pending = False
                parts = line.split()
                if len(parts) >= 2 and cfn and re.match(r"fmi2[A-Z]", cfn):
                    out[((cob or ob).rsplit("/", 1)[-1], cfn)] += int(parts[1])
                cob = None
            elif line.startswith("ob="):
                ob, cob = name("ob", line[3:]), None
            elif line.startswith("cob="):
                cob = name("ob", line[4:])
            elif line.startswith("fn="):
                name("fn", line[3:])
                cob = None
            elif line.startswith("cfn="):
                cfn = name("fn", line[4:])
            elif line.startswith("calls="):
                pending = True
    return out


def per_step(bench: str, ssp: str, algorithm: str, seconds: float = 2.0, h: float = 1e-3):
    steps = round(seconds / h)
    cmd = [bench, ssp, str(seconds), str(h), algorithm, "--runs"]
    one, c1 = callgrind(cmd + ["1"])
    three, c3 = callgrind(cmd + ["3"])
    split = {k: (c3[k] - c1[k]) / (2 * steps) for k in set(c1) | set(c3)}
    return (three - one) / (2 * steps), split


def child_cpu(cmd: list[str]) -> float:
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, capture_output=True, timeout=600)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def libcosim_cpu(ssp: str, t_end: float, h: float) -> float:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(ssp, step_size=int(round(h * 1e9)))
    start = time.process_time()
    ok = ex.simulate_until(int(round(t_end * 1e9)))
    cpu = time.process_time() - start
    if not ok:
        sys.exit("libcosim's simulate_until failed")
    return cpu


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", required=True, help="the cosim bench binary (benches/master.rs)")
    ap.add_argument("--ssp", required=True)
    ap.add_argument("--rounds", type=int, default=5)
    a = ap.parse_args(argv)

    runs = {algorithm: per_step(a.bench, a.ssp, algorithm) for algorithm in ("gauss-seidel", "jacobi")}
    # An FMU's host step: its inputs set once, one fmi2DoStep, its outputs read once (what
    # scripts/bench-step.sh counts for the ASST alone): exactly what Jacobi makes of each FMU.
    fmus = sum(runs["jacobi"][1].values())
    print("| per communication step | instructions | of which the FMUs' fmi2DoStep | their get/set calls | the master's own | / the FMUs' host steps |")
    print("| --- | --- | --- | --- | --- | --- |")
    print(f"| the three FMUs' host steps (inputs set once, fmi2DoStep, outputs read once) | {fmus:.0f} | | | | 1 |")
    for algorithm, (total, split) in runs.items():
        do_step = sum(v for (lib, fn), v in split.items() if fn == "fmi2DoStep")
        traffic = sum(v for (lib, fn), v in split.items() if fn != "fmi2DoStep")
        own = total - do_step - traffic
        print(f"| coupled step, {algorithm} | {total:.0f} | {do_step:.0f} | {traffic:.0f} | {own:.0f} | {total / fmus:.2f} |")
    print()
    for algorithm, (_, split) in runs.items():
        parts = [f"{lib} {fn} {v:.0f}" for (lib, fn), v in sorted(split.items(), key=lambda kv: -kv[1]) if v >= 1]
        print(f"{algorithm}, per step: " + "; ".join(parts))
    print()

    t_end, h, k = 20.0, 1e-3, 4
    ours, theirs = [], []
    for _ in range(a.rounds):
        one = child_cpu([a.bench, a.ssp, str(t_end), str(h), "gauss-seidel", "--runs", "1"])
        more = child_cpu([a.bench, a.ssp, str(t_end), str(h), "gauss-seidel", "--runs", str(1 + k)])
        ours.append((more - one) / k)
        theirs.append(libcosim_cpu(a.ssp, t_end, h))

    def stats(v):
        return f"{1e3 * min(v):.1f} / {1e3 * statistics.median(v):.1f}"

    print(f"| pendulum, {t_end:g} s at {h:g} s, CPU [ms], min / median of {a.rounds} | |")
    print("| --- | --- |")
    print(f"| asst couple's master (gauss-seidel), loading excluded | {stats(ours)} |")
    print(f"| libcosim's simulate_until (fixed-step, values only), loading excluded | {stats(theirs)} |")
    print(f"| ratio libcosim / ours (medians) | {statistics.median(theirs) / statistics.median(ours):.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
