"""The README's FMPy example as it stands there: the ```python blocks of its section "Using the
FMU", run in order in one namespace from the repository's root, each printing what the ```text
block after it says. The printed figures are checked against the exact solution too: T_e's peak
and the stroke of Figure 7 from `asst run figure7` (without omega_t_start, the start-up of the
top over the first step adds I_b pi / h to T_e)."""

import contextlib
import io
import math
import os
import re
import subprocess

import pytest

from asst_fmu import read_csv
from asst_oracle import TABLE2, Derived
from conftest import ROOT, asst_cli


def section(text: str, heading: str) -> str:
    start = text.index(f"\n## {heading}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end]


def blocks(text: str):
    """(code, expected output) of each ```python block, with the ```text block after it."""
    found = re.findall(r"```(python|text)\n(.*?)```", text, flags=re.S)
    out = []
    for kind, body in found:
        if kind == "python":
            out.append([body, None])
        else:
            assert out and out[-1][1] is None, "a text block follows a python block"
            out[-1][1] = body
    return out


def test_the_readme_example_runs_as_written_and_prints_what_it_says(tmp_path, monkeypatch):
    import fmpy.simulation

    # The example replaces FMPy's Input class: put it back after the test.
    monkeypatch.setattr(fmpy.simulation, "Input", fmpy.simulation.Input)
    readme = (ROOT / "README.md").read_text()
    examples = blocks(section(readme, "Using the FMU"))
    assert len(examples) == 3 and all(expected for _, expected in examples)
    namespace = {}
    printed = []
    here = os.getcwd()
    os.chdir(ROOT)
    try:
        for code, expected in examples:
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(code, "README.md", "exec"), namespace)
            assert out.getvalue() == expected, code
            printed.append(out.getvalue())
    finally:
        os.chdir(here)
    # The exact solution of Figure 7 (the model library, no FMU).

    subprocess.run(asst_cli() + ["run", "figure7", "--out", str(tmp_path)], check=True, timeout=600)
    exact = read_csv(tmp_path / "figure7.csv")
    peak, stroke = max(exact["T_e"]) / 1e3, 1e3 * max(exact["dU"])
    numbers = [tuple(map(float, re.findall(r"[\d.]+(?= kN m| mm)", p))) for p in printed]
    for k in (0, 2):
        assert numbers[k] == pytest.approx((peak, stroke), abs=0.006), (k, numbers[k], peak, stroke)
    # From rest the top's start-up over the first step of 1 ms adds I_b pi / h to T_e, which is
    # read at the end of that step: the loads r_i W_b + T_b have risen by at most their rate
    # (r_i 1e4 + 1e3) 2 pi times h by then (and the print rounds to 0.005 kN m).
    d = Derived.of(TABLE2)
    h = 1e-3
    rise = (d.r_i * 1e4 + 1e3) * 2 * math.pi * h / 1e3
    start = exact["T_e"][0] / 1e3 + TABLE2["I_b"] * math.pi / h / 1e3
    assert start - 0.005 <= numbers[1][0] <= start + rise + 0.005, (numbers[1], start, rise)
