"""Scale figures of the sweeps: runs per CPU-second of the ASST scenarios, the speed-up
from one thread to all cores, the Dask LocalCluster against the local run, and the overhead of one
chunk, so that a cluster can be sized for 1e6 or 1e8 runs.

usage: .venv/bin/python python/bench_sweep.py [--points 2000] [--write docs/benchmarks.md]

Needs the release binary (cargo build --release -p asst-cli) or ASST_BIN.
"""

from __future__ import annotations

import argparse
import datetime
import os
import pathlib
import resource
import shutil
import subprocess
import sys
import tempfile
import time

import asst_sweep
from docs_section import write_section

ROOT = pathlib.Path(__file__).resolve().parents[1]

# (row, scenario and fixed overrides): each swept over mu = 0.18-0.20 around Table 2's 0.19, so
# that every point keeps the scenario's character.
SCENARIOS = [
    ("Figure 7 (Table 2)", ["figure7"]),
    ("Figure 7, no energy accounting", ["figure7", "--set", "energy=0"]),
    ("Figure 8a (P = 0.5e5 N)", ["figure8a"]),
    ("Figure 9 (K_b = 9.5e6 N/m)", ["figure9"]),
    ("Figure 7, damped (D_b = 2e4 N s/m)", ["figure7", "--set", "D_b=2e4"]),
    ("Figure 7, screw friction model", ["figure7", "--set", "friction_model=1"]),
]


def cpu_of(cmd: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of a command and its children."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def local(asst: str, args: list[str], threads: int) -> tuple[float, float]:
    out = pathlib.Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    try:
        return cpu_of([asst, "sweep", *args, "--out", str(out / "s"), "--threads", str(threads)])
    finally:
        shutil.rmtree(out)


def on_dask(client, asst: str, args: list[str], chunk: int) -> float:
    out = pathlib.Path(tempfile.mkdtemp(prefix="bench-dask-"))
    try:
        start = time.perf_counter()
        asst_sweep.sweep(args, out / "s", client, chunk=chunk, asst=asst)
        return time.perf_counter() - start
    finally:
        shutil.rmtree(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--points", type=int, default=2000, help="points per measured sweep")
    ap.add_argument("--write", help="write the results into this markdown file")
    args = ap.parse_args(argv)
    asst = os.environ.get("ASST_BIN") or str(ROOT / "target" / "release" / "asst")
    n = args.points
    grid = ["--grid", f"mu=0.18:0.20:{n}"]

    rows = []
    for name, base in SCENARIOS:
        _, cpu = local(asst, base + grid, 1)
        rows.append(f"| {name} | {n / cpu:.0f} | {1e3 * cpu / n:.2f} |")
        print(rows[-1], flush=True)
    fig7 = ["figure7", *grid]
    t1, _ = local(asst, fig7, 1)
    cores = os.cpu_count() or 1
    tn, _ = local(asst, fig7, cores)
    print(f"1 thread {t1:.2f} s, {cores} threads {tn:.2f} s", flush=True)

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=cores, threads_per_worker=1, dashboard_address=":0") as cluster, Client(cluster) as c:
        on_dask(c, asst, ["figure7", "--grid", "mu=0.18:0.20:20"], 5)  # warm the workers
        big, small = max(1, n // (4 * cores)), max(1, n // 200)
        t_big = on_dask(c, asst, fig7, big)
        t_small = on_dask(c, asst, fig7, small)
    chunks_big, chunks_small = -(-n // big), -(-n // small)
    overhead = (t_small - t_big) * cores / (chunks_small - chunks_big)
    print(f"Dask chunk {big}: {t_big:.2f} s, chunk {small}: {t_small:.2f} s; {1e3 * overhead:.1f} ms per chunk")

    fig7_rate = float(rows[0].split("|")[2])
    if args.write:
        section = "\n".join(
            [
                "## Sweeps (python/bench_sweep.py)",
                "",
                f"`asst sweep` of {n} points (mu = 0.18-0.20, 5 s at 1 ms each, energy accounting on unless said), "
                f"release build, measured {datetime.date.today()} on {cores} shared cores (load average "
                f"{os.getloadavg()[0]:.1f} at the end). CPU time is user + system of the process.",
                "",
                "| scenario | runs per CPU-second | ms of CPU per run |",
                "| --- | --- | --- |",
                *rows,
                "",
                f"| the same Figure 7 sweep | wall time | speed-up over 1 thread | against the local run on {cores} threads |",
                "| --- | --- | --- | --- |",
                f"| local, 1 thread | {t1:.2f} s | 1.00 | |",
                f"| local, {cores} threads | {tn:.2f} s | {t1 / tn:.2f} | 1.00 |",
                f"| Dask LocalCluster, {cores} workers of 1 thread, chunks of {big} | {t_big:.2f} s | {t1 / t_big:.2f} | {t_big / tn:.2f}x the time |",
                f"| Dask LocalCluster, chunks of {small} | {t_small:.2f} s | {t1 / t_small:.2f} | {t_small / tn:.2f}x the time |",
                "",
                f"One chunk costs about {1e3 * overhead:.0f} ms of a worker beyond its runs (the scheduler's round "
                "trip, starting `asst`, its plan check and files), from the two chunk sizes: "
                "(wall(small) - wall(big)) x workers / (chunks(small) - chunks(big)). A chunk of "
                f"{100 * overhead:.0f} s of work or more keeps it below 1 %: {int(fig7_rate * 100 * overhead):d} "
                "points at the Figure 7 rate. The LocalCluster's time also holds the plan check and the "
                "merge; with chunks this large the last round leaves one worker idle.",
                "",
                "Sizing, at the Figure 7 rate: 1e6 runs are "
                f"{1e6 / fig7_rate / 3600:.1f} CPU-hours, 1e8 runs {1e8 / fig7_rate / 3600:.0f} CPU-hours "
                f"(a day on {1e8 / fig7_rate / 86400:.0f} cores).",
                "",
                "Command: `cargo build --release -p asst-cli && .venv/bin/python python/bench_sweep.py --write docs/benchmarks.md`",
                "",
            ]
        )
        path = pathlib.Path(args.write)
        write_section(path, "## Sweeps (python/bench_sweep.py)", section)
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
