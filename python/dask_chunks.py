"""The chunked run on Dask shared by the sweeps of python/asst_sweep.py (`asst sweep`'s design)
and python/coupled_sweep.py (the coupled system's cases): a design's point indices split into
chunks, each chunk a task on a worker, kept in OUT/chunks/ as it arrives (a rerun sends only the
missing ones), merged into OUT/STEM.csv with every index checked present once; and what both
drivers refuse with (`SweepError`, one line) and run with (`default_asst`). The imports run one
way: asst_sweep -> coupled_sweep -> dask_chunks and asst_sweep -> dask_chunks.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


class SweepError(RuntimeError):
    """`asst sweep` refused the design, or a chunk failed; the message is asst's own. `code` is
    the exit status: 2 for a refused input, 1 for a failure while running."""

    def __init__(self, message: str, code: int = 2):
        super().__init__(message)
        self.code = code


class OneLineParser(argparse.ArgumentParser):
    """argparse that refuses in one line (its own error prints the usage first) by raising."""

    def error(self, message):
        raise SweepError(f"{message} (see --help)")


def default_asst() -> str:
    """$ASST_BIN, else the release build of this tree, else the debug one."""
    if os.environ.get("ASST_BIN"):
        path = os.environ["ASST_BIN"]
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise SweepError(f"ASST_BIN={path} is no executable: build asst (cargo build --release -p asst-cli)")
        return path
    for profile in ("release", "debug"):
        path = ROOT / "target" / profile / "asst"
        if path.is_file():
            return str(path)
    raise SweepError("no asst binary: build it (cargo build --release -p asst-cli) or set ASST_BIN")


def _write(path: pathlib.Path, text: str):
    tmp = path.with_name(f".tmp-{os.getpid()}-{path.name}")
    tmp.write_text(text)
    tmp.replace(path)


def run_chunks(out: pathlib.Path, stem: str, manifest: str, points: int, chunk: int, client, task, on_chunk=None):
    """The chunked run behind `asst_sweep.sweep` and `coupled_sweep.sweep`: OUT/STEM.json
    holds the plan (`manifest`); `task(a, b)` gives the function and arguments that return the CSV
    text of points a..b; each chunk is kept in OUT/chunks/ as it arrives, a rerun sends only the
    missing ones, and the merge into OUT/STEM.csv checks every index is there once."""
    import cloudpickle
    from distributed import Client, as_completed

    import console

    if chunk < 1:
        raise SweepError(f"chunk = {chunk} is invalid: allowed an integer >= 1")
    final, kept, plan_file = out / f"{stem}.csv", out / "chunks", out / f"{stem}.json"
    if check_out(out, stem, manifest):
        return final
    own = not isinstance(client, Client)
    if own:
        client = connect(client)  # before anything is written
    out.mkdir(parents=True, exist_ok=True)
    _write(plan_file, manifest)
    kept.mkdir(exist_ok=True)
    ranges = chunk_ranges(points, chunk)
    name = lambda r: kept / f"{r[0]}-{r[1]}.csv"  # noqa: E731
    missing = [r for r in ranges if not name(r).exists()]
    if len(missing) < len(ranges):
        reused = sum(b - a for a, b in ranges if (a, b) not in missing)
        say_progress(
            f"resuming {out}: {len(ranges) - len(missing)} of {len(ranges)} chunks ({reused} of {points} points) "
            f"are kept in {kept}, {len(missing)} to run"
        )
    try:
        # The workers get this module by value: they need `distributed`, not this file.
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
        tag = hashlib.sha256(manifest.encode()).hexdigest()[:16]
        futures = [
            client.submit(*task(a, b), key=f"asst-{stem}-{tag}-{a}-{b}", pure=False) for a, b in missing
        ]
        by_key = {f.key: r for f, r in zip(futures, missing)}
        done = len(ranges) - len(missing)
        progress = console.Progress(stem, len(missing), unit="chunks")
        for future in as_completed(futures):
            r = by_key[future.key]
            if not name(r).exists():  # kept once, whatever happens to the worker afterwards
                _write(name(r), future.result())
                done += 1
                progress.update(done - (len(ranges) - len(missing)))
            future.release()
            if on_chunk:
                on_chunk(done, len(ranges))
        progress.finish()
    finally:
        if own:
            client.close()
    merge(kept, ranges, final, points)
    for r in ranges:
        name(r).unlink()
    kept.rmdir()
    return final


def chunk_ranges(points: int, chunk: int):
    """The chunks of a design: (first, end) index ranges."""
    return [(a, min(a + chunk, points)) for a in range(0, points, chunk)]


def check_out(out: pathlib.Path, stem: str, manifest: str) -> bool:
    """Whether OUT holds this sweep finished already; refuses an OUT that holds another."""
    final, kept, plan_file = out / f"{stem}.csv", out / "chunks", out / f"{stem}.json"
    if out.exists() and not out.is_dir():
        raise SweepError(f"--out {out} exists and is not a directory")
    if plan_file.exists():
        if plan_file.read_text() != manifest:
            raise SweepError(f"{out} holds another sweep (its {plan_file.name} differs): choose another out or remove it")
        return final.exists()
    if final.exists() or kept.exists():
        raise SweepError(f"{out} holds sweep results without their {plan_file.name}: choose another out or remove them")
    return False


def say_progress(text: str):
    """A line of the driver on stderr."""
    import console

    console.tell(text)


# How long to wait for a scheduler to answer [s].
CONNECT_TIMEOUT = 10


def connect(address: str):
    """A client of the scheduler at `address`, or why none answers, in one line."""
    from distributed import Client

    try:
        return Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as e:
        why = str(e).split("\n")[0] or type(e).__name__
        raise SweepError(
            f"no Dask scheduler answers at {address} within {CONNECT_TIMEOUT} s ({why}): start one (dask scheduler) "
            "or check --scheduler"
        ) from None


def merge(kept: pathlib.Path, ranges, final: pathlib.Path, points: int):
    """Concatenates the chunks in index order into `final`, checking that every index 0..points
    is there exactly once."""
    header, rows = None, []
    for a, b in ranges:
        lines = (kept / f"{a}-{b}.csv").read_text().splitlines()
        if header is None:
            header = lines[0]
        elif lines[0] != header:
            raise SweepError(f"chunk {a}:{b} has another header")
        indices = [int(line.split(",", 1)[0]) for line in lines[1:]]
        if indices != list(range(a, b)):
            raise SweepError(f"chunk {a}:{b} holds the indices {indices[:3]}... instead of {a}..{b - 1}")
        rows.extend(lines[1:])
    if len(rows) != points:
        raise SweepError(f"{len(rows)} rows merged for {points} points")
    _write(final, "\n".join([header, *rows]) + "\n")


def failures(path: pathlib.Path):
    """The rows of a merged sweep: (count, failed rows, invalid rows); a row's status is its last
    column, ok, "error: ..." or "invalid: ...", the index its first."""
    lines = path.read_text().splitlines()[1:]
    bad = [line for line in lines if not line.endswith(",ok")]
    invalid = [line for line in bad if ',"invalid: ' in line]
    return len(lines), [line for line in bad if line not in invalid], invalid
