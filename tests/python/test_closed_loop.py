"""The reference closed-loop master of python/closed_loop.py through FMPy (docs/coupling.md).

The same master as tests/importer/closed_loop.rs (Rust), written independently for FMPy users: it must show
what docs/coupling.md says with a real importer.
"""

import math

import pytest

from closed_loop import Drill, mean_distance, run
from dataclasses import replace


def test_values_only_converges_to_the_run_with_derivatives(model):
    drill = Drill()
    ref = run(model, drill, 2.5e-5, 0.95, True, "inertia")
    d = {(h, der): mean_distance(run(model, drill, h, 0.95, der, "inertia"), ref)
         for h in (1e-3, 1e-4) for der in (True, False)}
    # First order or better, for both ways of passing the top's motion.
    for der in (True, False):
        assert d[(1e-4, der)] < d[(1e-3, der)] / 5, d
    # Values only costs little against derivatives.
    assert d[(1e-3, False)] < 2 * d[(1e-3, True)], d


def test_the_rigid_tool_never_activates_under_a_textbook_master(model):
    r = run(model, Drill(), 1e-3, 30.0, True, "textbook", {"P": 1e8})
    assert r["counts"] == (0, 0, 0)


def test_a_light_element_is_stable_with_the_interface_inertia_and_not_without(model):
    light = replace(Drill(), m=1e3)
    r = run(model, light, 1e-3, 5.0, True, "inertia")
    assert all(math.isfinite(w) for w in r["omega_b"]) and max(abs(r["omega_b"])) < 10 * light.omega_td
    with pytest.raises(Exception):
        run(model, light, 1e-3, 5.0, True, "textbook")


def test_the_means_carry_the_momentum_of_the_stops(model):
    """sum h T_top_mean = I_b (omega_b(T) - omega_b(0)) + sum h T_b, with stops in the run."""
    h, t_end = 1e-3, 10.0
    r = run(model, Drill(), h, t_end, True, "inertia")
    assert r["counts"][2] >= 3
    # T_top_mean at sample k is the mean over the step that ended there; T_b is held over a step.
    passed = h * r["T_top_mean"][1:].sum()
    balance = 60.8 * (r["omega_b"][-1] - r["omega_b"][0]) + h * r["T_b"][:-1].sum()
    assert passed == pytest.approx(balance, rel=1e-11, abs=1e-9 * h * abs(r["T_b"][:-1]).sum())
