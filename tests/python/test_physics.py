"""Beyond the paper through the packaged FMU, in closed loop (docs/physics.md): the
coupled system top drive -> DrillString -> ASST -> BitRock with the screw friction model and the
energy accounting set as an FMI master sets them (Integer parameters by fmi2SetInteger), and the
balance read back from the ASST's outputs at every communication point.

The closed-loop measurement of the issue is reproduced with the paper's model: its spline
friction does work (D_friction falls while the tool compresses); with the screw model it never
does, and in both the balance W_top + W_bit + W_g = dE_stored + D_friction + D_damper + D_impact
closes to rounding whatever the master passes."""

from dataclasses import replace

import numpy as np
import pytest

import drilling_system as ds

ENERGY = ["W_top", "W_bit", "W_g", "dE_stored", "D_friction", "D_damper", "D_impact"]


# The pendulum case's tool (P = 4e4 N) under the paper's model cycles; under the screw model it
# would never activate (r_c (P + M_b g - W_ob) = 11.8 kN m against a bit torque of about 6 kN m),
# so the screw runs take P = 0 and mu = 0.1 (threshold 5.8 kN m): it activates, sticks and slips.
TOOLS = {0: dict(friction_model=0, energy=1), 1: dict(P=0.0, mu=0.1, friction_model=1, energy=1)}


def closed_loop(monkeypatch, friction_model: int, t_end: float = 8.0) -> dict:
    monkeypatch.setattr(ds, "RECORD", ds.RECORD + [("tool", n, n) for n in ENERGY + ["n_sticks", "n_returns"]])
    base = ds.CASES["pendulum"]
    case = replace(base, tool=dict(base.tool, **TOOLS[friction_model]), t_end=t_end)
    return ds.run_fmpy(case)


def residual(r: dict) -> tuple[float, float]:
    res = r["W_top"] + r["W_bit"] + r["W_g"] - r["dE_stored"] - r["D_friction"] - r["D_damper"] - r["D_impact"]
    scale = max(np.max(np.abs(r[n])) for n in ENERGY)
    return float(np.max(np.abs(res)) / scale), float(scale)


@pytest.mark.parametrize("friction_model", [0, 1])
def test_the_balance_closes_in_closed_loop(monkeypatch, friction_model):
    r = closed_loop(monkeypatch, friction_model)
    worst, scale = residual(r)
    # Measured: below 1e-14 of the largest term (some 1e5 J) for both models.
    assert worst < 1e-12, (worst, scale)
    steps = np.diff(r["D_friction"])
    if friction_model == 1:
        assert steps.min() >= -1e-12 * scale, steps.min()
        assert r["D_friction"][-1] > 0
    else:
        # The paper's r_i < alpha: friction does work in compression, as the issue measured.
        assert steps.min() < -1e-6 * scale, steps.min()
        assert r["n_returns"][-1] > 0


def test_the_screw_model_sticks_in_the_loop(monkeypatch):
    r = closed_loop(monkeypatch, 1)
    held = r["state"] == 2
    # A lasting transient equilibrium, seen at communication points, and counted.
    assert held.sum() > 10 and r["n_sticks"][-1] >= 1
    # Held, the stroke does not move.
    k = np.flatnonzero(held[:-1] & held[1:])
    assert np.all(r["stroke"][k + 1] == r["stroke"][k])
