"""Sweeps of the coupled drilling system (issue 11): DrillString.fmu -> ASST.fmu -> BitRock.fmu
under the master of python/drilling_system.py (FMPy, Gauss-Seidel with input derivatives), one
case of its CASES varied point by point, with the stick-slip measures of `drilling_system.metrics`.

The points are those of `asst design` (the same grid and random designs as `asst sweep`, point i
from i alone). A NAME is `string.X`, `tool.X` or `rock.X` for a parameter X of that FMU, or a field
of the case: `omega_td`, `omega0`, `t_end`, `h`. The chunks run on Dask as those of
`asst_sweep.sweep` do, and merge into OUT/coupled.csv (with OUT/coupled.json, the plan).

    PYTHONPATH=python python -m asst_sweep --coupled pendulum --out DIR --local 2 \\
        --grid tool.P=2e4:8e4:7 --grid omega_td=1:3:5 [--set t_end=30]

Each run goes through the real FMUs and a real importer, so a point's row is what an FMI user
coupling these FMUs sees; it costs seconds (FMPy's calls dominate), not the milliseconds of
`asst sweep`. The workers need FMPy, numpy and the FMUs at `fmu_dir`.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
from dataclasses import replace

import asst_sweep
import drilling_system as ds
from asst_sweep import SweepError

CASE_FIELDS = ("omega_td", "omega0", "t_end", "h")
METRICS = ("stick_fraction", "peak_bit_over_top", "TOB_swing", "T_drive_swing", "time_activated", "max_stroke")


def parameters(fmu_dir: pathlib.Path) -> dict:
    """The parameter names of each component's FMU, and whether each is an Integer."""
    from fmpy import read_model_description

    out = {}
    for c, f in ds.COMPONENTS.items():
        md = read_model_description(str(fmu_dir / f))
        out[c] = {v.name: v.type == "Integer" for v in md.modelVariables if v.causality == "parameter"}
    return out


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


def check(names, rows, fixed, known: dict):
    """Every name is a component's parameter or a case field, and an Integer one gets integers."""

    def integer(name: str) -> bool:
        if name in CASE_FIELDS:
            return False
        c, _, x = name.partition(".")
        if x not in known.get(c, {}):
            raise SweepError(
                f"unknown name '{name}': allowed {', '.join(CASE_FIELDS)} or string.X, tool.X, rock.X for a parameter X of "
                "DrillString.fmu, ASST.fmu, BitRock.fmu"
            )
        return known[c][x]

    integers = [integer(name) for name in names]
    for name, v in fixed.items():
        if integer(name) and v != int(v):
            raise SweepError(f"--set {name} = {v}: an Integer parameter takes an integer")
    for i, values in rows:
        for name, is_int, v in zip(names, integers, values):
            if is_int and v != int(v):
                raise SweepError(f"point {i}: {name} = {v!r} is an Integer parameter and takes an integer (use a grid)")


def run_points(case: ds.Case, names, rows, fmu_dir: str) -> str:
    """Runs the points (index, values) and returns their CSV rows (with the header)."""
    lines = [",".join(["index", *names, *METRICS, "status"])]
    for i, values in rows:
        fields = [str(i), *(repr(float(v)) for v in values)]
        try:
            m = ds.metrics(ds.run_fmpy(with_values(case, names, values), "gauss-seidel", pathlib.Path(fmu_dir)))
            fields += [repr(m[k]) for k in METRICS] + ["ok"]
        except Exception as e:  # a point that fails is a row that says why; the sweep goes on
            text = str(e).replace('"', '""').replace("\n", " ")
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
    asst = asst or asst_sweep.default_asst()
    fmu_dir = pathlib.Path(fmu_dir).resolve()
    fixed = dict(fixed or {})
    names, rows = design(asst, design_args)
    check(names, rows, fixed, parameters(fmu_dir))
    case = with_values(ds.CASES[case_name], list(fixed), list(fixed.values()))
    manifest = json.dumps(
        {"asst_coupled_sweep": 1, "case": case_name, "set": fixed, "design": design_args, "points": len(rows)}, indent=2
    )
    # The workers get the master by value too: they need FMPy and numpy, not these files.
    cloudpickle.register_pickle_by_value(ds)
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    return asst_sweep.run_chunks(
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
    ap = argparse.ArgumentParser(prog="python -m asst_sweep --coupled CASE", allow_abbrev=False)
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
        try:
            fixed[name.strip()] = float(value)
        except ValueError:
            raise SweepError(f"--set '{text}' is not of the form NAME=VALUE with a number") from None
        if not eq:
            raise SweepError(f"--set '{text}' is not of the form NAME=VALUE")
    return args, fixed, a.fmu_dir
