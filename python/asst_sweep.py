"""Sweeps beyond one machine: the design of `asst sweep`, split into chunks of point
indices, each chunk run on a Dask distributed worker by the same `asst sweep` code
(`asst sweep ... --indices A:B --threads 1`), and merged into DIR/sweep.csv and DIR/sweep.json,
byte for byte the files a local `asst sweep` writes.

    python -m asst_sweep [figure7] --out DIR --scheduler tcp://HOST:8786 \\
        --grid P=2e4:1.5e5:64 --grid K_b=9.5e5:9.5e6:64:log [--chunk 512] [--asst PATH]

and the same as a function: `sweep(["--grid", "P=2e4:1.5e5:64", ...], out, client)`.

* The plan is checked first, locally (`asst sweep --dry-run`): a bad design is refused by name
  before any chunk is sent.
* Each finished chunk is kept in DIR/chunks/ at once, so a rerun with the same arguments and
  output sends only the chunks still missing.
* A worker lost mid-run: the scheduler reruns its chunks elsewhere. A chunk is a pure function
  of its range, keyed by it, and kept once, so nothing is counted twice; the merge checks that
  every index is present exactly once.
* The workers need Python with `distributed` and the `asst` binary at the path `--asst` gives
  (a shared file system, or the same install on every node); this module is shipped to them by
  value, so they need no copy of it.
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

from dask_chunks import OneLineParser, SweepError, check_out, chunk_ranges, default_asst, failures, run_chunks


def plan(asst: str, args: list[str]) -> str:
    """The plan (sweep.json) of the design, checked whole by `asst sweep --dry-run`."""
    if any(a == "--indices" or a.startswith("--indices=") for a in args):
        raise SweepError("--indices is the entry point's own: it splits the whole design into chunks")
    if any(a in ("--out", "--threads", "--map") or a.startswith(("--out=", "--threads=", "--map=")) for a in args):
        raise SweepError("pass --out as `out`; --threads and --map do not apply to a distributed sweep")
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run(
            [asst, "sweep", *args, "--out", str(pathlib.Path(tmp) / "plan"), "--dry-run"],
            capture_output=True,
            text=True,
        )
    if done.returncode != 0:
        raise SweepError(done.stderr.strip())
    return done.stdout


def run_chunk(asst: str, args: list[str], first: int, end: int) -> str:
    """Runs points first <= i < end with `asst sweep` on one thread; the text of their sweep.csv.
    The run is in a session of its own: a Ctrl-C at the terminal stops the driver, which keeps
    what has come back, not the chunks in flight, whose words would name a folder gone since."""
    with tempfile.TemporaryDirectory(prefix="asst-sweep-") as tmp:
        out = pathlib.Path(tmp) / "chunk"
        done = subprocess.run(
            [asst, "sweep", *args, "--out", str(out), "--indices", f"{first}:{end}", "--threads", "1"],
            capture_output=True,
            text=True,
            start_new_session=True,
            env=dict(os.environ, ASST_PROGRESS="0"),
        )
        # Exit 1 with a sweep.csv: some points failed, and their rows say why (the merge counts them).
        if done.returncode != 0 and not (done.returncode == 1 and (out / "sweep.csv").is_file()):
            said = done.stderr.strip().replace(str(out), "its folder") or f"exit status {done.returncode}"
            raise SweepError(f"chunk {first}:{end}: {said}", 1)
        return (out / "sweep.csv").read_text()


def sweep(args: list[str], out, client, chunk: int = 512, asst: str | None = None, on_chunk=None) -> pathlib.Path:
    """Runs the design of `asst sweep ARGS` on the Dask `client` (a `distributed.Client`, or a
    scheduler address) in chunks of `chunk` points; writes OUT/sweep.csv and OUT/sweep.json.
    `on_chunk(done, total)` is called after each chunk is kept. Returns OUT/sweep.csv."""
    import cloudpickle

    asst = asst or default_asst()
    manifest = plan(asst, args)
    points = json.loads(manifest)["points"]
    # The workers get this module by value: they need `distributed`, not this file.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    return run_chunks(
        pathlib.Path(out), "sweep", manifest, points, chunk, client, lambda a, b: (run_chunk, asst, args, a, b), on_chunk
    )


def main(argv=None) -> int:
    import console

    parser = OneLineParser(
        prog="python -m asst_sweep",
        allow_abbrev=False,
        description="asst sweep on a Dask cluster: every other argument is asst sweep's (see asst sweep --help); "
        "with --coupled CASE, a sweep of the coupled system (python/coupled_sweep.py)",
    )
    parser.add_argument("--out", required=True, type=pathlib.Path, help="output directory")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://10.0.0.1:8786")
    where.add_argument("--local", type=int, metavar="N", help="start a LocalCluster of N single-thread workers")
    parser.add_argument("--chunk", type=int, help="points per chunk (default 512; 4 with --coupled)")
    parser.add_argument("--asst", help="path of the asst binary on the workers (default $ASST_BIN or target/*/asst)")
    parser.add_argument("--coupled", metavar="CASE", help="sweep this case of python/drilling_system.py")
    start = time.perf_counter()
    stem, out, points, chunk = "sweep", None, 0, 1
    try:
        ours, rest = parser.parse_known_args(argv)
        out = ours.out
        if ours.local is not None and ours.local < 1:
            raise SweepError(f"--local {ours.local} is invalid: allowed a number of workers >= 1")
        if ours.chunk is not None and ours.chunk < 1:
            raise SweepError(f"--chunk {ours.chunk} is invalid: allowed a number of points >= 1")
        if ours.scheduler is not None and not ours.scheduler.strip():
            raise SweepError("--scheduler is empty: give the scheduler's address, e.g. tcp://10.0.0.1:8786")
        asst = ours.asst or default_asst()
        # Everything is checked before a cluster starts: the design, every point, the output.
        if ours.coupled:
            import coupled_sweep

            design_args, fixed, fmu_dir = coupled_sweep.parse(rest)
            if ours.coupled not in coupled_sweep.ds.CASES:
                known = ", ".join(sorted(coupled_sweep.ds.CASES))
                raise SweepError(f"--coupled: unknown case '{ours.coupled}' (known: {known})")
            names, rows = coupled_sweep.design(asst, design_args)
            coupled_sweep.check(
                names, rows, fixed, coupled_sweep.parameters(pathlib.Path(fmu_dir)), coupled_sweep.ds.CASES[ours.coupled]
            )
            stem, points, chunk = "coupled", len(rows), ours.chunk or 4

            def run(client, on_chunk):
                return coupled_sweep.sweep(
                    ours.coupled, design_args, ours.out, client, fixed, chunk, asst, fmu_dir, on_chunk
                )
        else:
            manifest = plan(asst, rest)
            check_out(ours.out, "sweep", manifest)
            points, chunk = json.loads(manifest)["points"], ours.chunk or 512

            def run(client, on_chunk):
                return sweep(rest, ours.out, client, chunk, asst, on_chunk)

        if ours.local is not None:
            import logging
            import signal

            from distributed import LocalCluster

            # The workers start with Ctrl-C ignored (Python keeps a SIGINT it finds ignored), so
            # that a Ctrl-C at the terminal stops the driver alone, which then shuts them down.
            previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
            try:
                cluster = LocalCluster(
                    n_workers=ours.local, threads_per_worker=1, dashboard_address=":0",
                    # The workers say nothing: a chunk that fails comes back to the driver, which says it.
                    silence_logs=logging.CRITICAL + 1,
                )
            finally:
                signal.signal(signal.SIGINT, previous)
            with cluster:
                try:
                    path = run(cluster.scheduler_address, None)
                except KeyboardInterrupt:
                    # The cluster's shutdown, with the client gone, has nothing to say.
                    logging.getLogger("distributed").setLevel(logging.CRITICAL + 1)
                    raise
        else:
            path = run(ours.scheduler, None)
    except SweepError as e:
        message = str(e)
        console.tell(message if message.startswith("error:") else f"error: {message}")
        return e.code
    except KeyboardInterrupt:
        kept = out / "chunks" if out is not None else None
        if kept is not None and kept.is_dir():
            n = len(list(kept.glob("*.csv")))
            total = len(chunk_ranges(points, chunk)) if points else "?"
            console.tell(f"interrupted: {n} of {total} chunks are kept in {kept}; the same command resumes")
        else:
            console.tell("interrupted before any chunk was kept")
        return 130
    count, failed, invalid = failures(path)
    console.say(f"sweep: {count} points in {time.perf_counter() - start:.2f} s on Dask; wrote {path}")
    if invalid:
        console.tell(f"{len(invalid)} of {count} points lie outside the parameters' domain: not run, their rows say why (status invalid)")
    if failed:
        first = failed[0]
        index, status = first.split(",", 1)[0], first.rsplit(',"', 1)[-1].rstrip('"').replace('""', '"')
        console.tell(f"error: {len(failed)} of {count} points failed (their rows say why); the first, point {index}: {status}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
