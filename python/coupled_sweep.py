"""Sweeps of the coupled drilling system: DrillString.fmu -> ASST.fmu -> BitRock.fmu
under the master of python/drilling_system.py (FMPy, Gauss-Seidel with input derivatives), one
case of its CASES varied point by point, with the stick-slip measures of `drilling_system.metrics`.

The points are those of `asst design` (the same grid and random designs as `asst sweep`, point i
from i alone). A NAME is `string.X`, `tool.X` or `rock.X` for a parameter X of that FMU, or a field
of the case: `omega_td`, `omega0`, `t_end`, `h`. The chunks run on Dask as those of
`asst_sweep.sweep` do, and merge into OUT/coupled.csv (with OUT/coupled.json, the plan).

    python -m asst_sweep --coupled pendulum --out DIR --local 2 \\
        --grid tool.P=2e4:8e4:7 --grid omega_td=1:3:5 [--set t_end=30]

Each run goes through the real FMUs and a real importer, so a point's row is what an FMI user
coupling these FMUs sees; it costs seconds (FMPy's calls dominate), not the milliseconds of
`asst sweep`. The workers need FMPy, numpy and the FMUs at `fmu_dir`.
"""

from __future__ import annotations

import difflib
import json
import math
import pathlib
import subprocess
import sys
from dataclasses import replace

import dask_chunks
import drilling_system as ds
from dask_chunks import SweepError

CASE_FIELDS = ("omega_td", "omega0", "t_end", "h")
METRICS = ("stick_fraction", "peak_bit_over_top", "TOB_swing", "T_drive_swing", "time_activated", "max_stroke")


def parameters(fmu_dir: pathlib.Path) -> dict:
    """The parameters of each component's FMU: {component: {name: (is Integer, min, max)}}."""
    from fmpy import read_model_description

    out = {}
    for c, f in ds.COMPONENTS.items():
        path = pathlib.Path(fmu_dir) / f
        if not path.is_file():
            raise SweepError(f"{path} is missing: build the FMUs with scripts/build-fmu.sh (or give --fmu-dir)")
        md = read_model_description(str(path))
        bound = lambda x: float(x) if x not in (None, "") else None  # noqa: E731
        out[c] = {
            v.name: (v.type == "Integer", bound(v.min), bound(v.max))
            for v in md.modelVariables
            if v.causality == "parameter"
        }
    return out


def check_case_field(name: str, v: float, where: str):
    """A case field's value: finite, and t_end and h > 0."""
    if not math.isfinite(v) or (name in ("t_end", "h") and v <= 0):
        allowed = "a finite number > 0" if name in ("t_end", "h") else "a finite number"
        raise SweepError(f"{where}{name} = {v!r} is invalid: allowed {allowed}")


def with_values(case: ds.Case, names, values) -> ds.Case:
    """The case with the named values set."""
    parts = {"string": dict(case.string), "tool": dict(case.tool), "rock": dict(case.rock)}
    fields = {}
    for name, v in zip(names, values):
        if name in CASE_FIELDS:
            fields[name] = v
        else:
            c, x = name.split(".", 1)
            parts[c][x] = v
    return replace(case, **parts, **fields)


def check(names, rows, fixed, known: dict, case: ds.Case | None = None):
    """Every name is a component's parameter or a case field; every value one its FMU declares
    (an Integer parameter an integer, within its min and max) or a case field takes (t_end and h
    > 0, the step within the run): all before any run starts."""
    everything = [*CASE_FIELDS, *(f"{c}.{x}" for c, xs in known.items() for x in xs)]

    def declared(name: str):
        if name in CASE_FIELDS:
            return None
        c, _, x = name.partition(".")
        if x not in known.get(c, {}):
            same = [n for n in everything if n.lower() == name.lower()]
            guess = same or (difflib.get_close_matches(name, everything, n=1, cutoff=0.8) if len(x) > 2 else [])
            hint = f": did you mean '{guess[0]}'?" if guess else (
                f": allowed {', '.join(CASE_FIELDS)} or string.X, tool.X, rock.X for a parameter X of "
                "DrillString.fmu, ASST.fmu, BitRock.fmu"
            )
            raise SweepError(f"unknown name '{name}'{hint}")
        return known[c][x]

    def value(name: str, kind, v: float, where: str):
        if kind is None:
            check_case_field(name, v, where)
            return
        is_int, lo, hi = kind
        if not math.isfinite(v):
            raise SweepError(f"{where}{name} = {v!r} is invalid: allowed a finite number")
        if is_int and v != int(v):
            raise SweepError(f"{where}{name} = {v!r} is an Integer parameter and takes an integer (use a grid)")
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            span = f"[{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}]"
            raise SweepError(f"{where}{name} = {v!r} is invalid: {name} takes values in {span}")

    kinds = [declared(name) for name in names]
    for name, v in fixed.items():
        value(name, declared(name), v, "--set ")
    for i, values in rows:
        for name, kind, v in zip(names, kinds, values):
            value(name, kind, v, f"point {i}: ")
        if case is not None:
            run = with_values(case, [*fixed, *names], [*fixed.values(), *values])
            if run.h > run.t_end:
                raise SweepError(f"point {i}: the step h = {run.h!r} s is longer than the run, t_end = {run.t_end!r} s")


def run_points(case: ds.Case, names, rows, fmu_dir: str) -> str:
    """Runs the points (index, values) and returns their CSV rows (with the header)."""
    lines = [",".join(["index", *names, *METRICS, "status"])]
    for i, values in rows:
        fields = [str(i), *(repr(float(v)) for v in values)]
        try:
            m = ds.metrics(ds.run_fmpy(with_values(case, names, values), "gauss-seidel", pathlib.Path(fmu_dir)))
            fields += [repr(m[k]) for k in METRICS] + ["ok"]
        except Exception as e:  # a point that fails is a row that says why; the sweep goes on
            text = (str(e) or type(e).__name__).replace('"', '""').replace("\n", " ")
            fields += [""] * len(METRICS) + [f'"error: {text}"']
        lines.append(",".join(fields))
    return "\n".join(lines) + "\n"


def design(asst: str, design_args: list[str]):
    """The points of `asst design DESIGN_ARGS`: the names and the (index, values) rows."""
    done = subprocess.run([asst, "design", *design_args], capture_output=True, text=True)
    if done.returncode != 0:
        raise SweepError(done.stderr.strip())
    lines = done.stdout.splitlines()
    names = lines[0].split(",")[1:]
    rows = [(int(p[0]), [float(v) for v in p[1:]]) for p in (line.split(",") for line in lines[1:])]
    return names, rows


def sweep(
    case_name: str,
    design_args: list[str],
    out,
    client,
    fixed: dict | None = None,
    chunk: int = 4,
    asst: str | None = None,
    fmu_dir=ds.ROOT / "fmu",
    on_chunk=None,
) -> pathlib.Path:
    """Runs case `case_name` of drilling_system.CASES over the design of `asst design
    DESIGN_ARGS` (with the `fixed` values for every point) on the Dask `client`, `chunk` points a
    task; writes OUT/coupled.csv and OUT/coupled.json and returns the CSV's path."""
    import cloudpickle

    if case_name not in ds.CASES:
        raise SweepError(f"unknown case '{case_name}' (known: {', '.join(sorted(ds.CASES))})")
    asst = asst or dask_chunks.default_asst()
    fmu_dir = pathlib.Path(fmu_dir).resolve()
    fixed = dict(fixed or {})
    names, rows = design(asst, design_args)
    check(names, rows, fixed, parameters(fmu_dir), ds.CASES[case_name])
    case = with_values(ds.CASES[case_name], list(fixed), list(fixed.values()))
    manifest = json.dumps(
        {"asst_coupled_sweep": 1, "case": case_name, "set": fixed, "design": design_args, "points": len(rows)}, indent=2
    )
    # The workers get the master by value too: they need FMPy and numpy, not these files.
    cloudpickle.register_pickle_by_value(ds)
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    return dask_chunks.run_chunks(
        pathlib.Path(out),
        "coupled",
        manifest + "\n",
        len(rows),
        chunk,
        client,
        lambda a, b: (run_points, case, names, rows[a:b], str(fmu_dir)),
        on_chunk,
    )


def parse(argv):
    """The coupled options of `python -m asst_sweep --coupled CASE`: the design's and `--set`."""
    ap = dask_chunks.OneLineParser(prog="python -m asst_sweep --coupled CASE", allow_abbrev=False)
    ap.add_argument("--grid", action="append", default=[])
    ap.add_argument("--random", action="append", default=[])
    ap.add_argument("--samples")
    ap.add_argument("--seed")
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    ap.add_argument("--fmu-dir", default=str(ds.ROOT / "fmu"))
    a = ap.parse_args(argv)
    args = [x for g in a.grid for x in ("--grid", g)] + [x for r in a.random for x in ("--random", r)]
    args += ["--samples", a.samples] if a.samples else []
    args += ["--seed", a.seed] if a.seed else []
    fixed = {}
    for text in a.set:
        name, eq, value = text.partition("=")
        if not eq:
            raise SweepError(f"--set '{text}' is not of the form NAME=VALUE")
        try:
            fixed[name.strip()] = float(value)
        except ValueError:
            raise SweepError(f"--set '{text}': '{value.strip()}' is not a number (values take no unit)") from None
    return args, fixed, a.fmu_dir
