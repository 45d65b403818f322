"""The paper's scenarios through the FMU against the model library's exact solution.

The bounds are derived in docs/accuracy.md from the input error of each input model
(python/asst_accuracy.py): they are not fitted to the results.
"""

import math

import numpy as np
import pytest

from asst_accuracy import BoundInapplicable, bounds
from asst_fmu import drive
from asst_oracle import SCENARIOS, Derived, paper_start_values

H = 1e-3
NAMES = ["figure7", "figure8a", "figure8c", "figure9"]
# The (scenario, input model) runs the error bound covers only in part (see `compare`).
PARTIAL = {("figure9", "hold")}
OUT_REAL = ["Phi_b", "U_b", "omega_b", "v_b", "dPhi", "dU", "T_e", "T_i"]
OUT_INT = ["state", "n_activations", "n_turns", "n_returns"]


def fmpy_run(model, sc, derivatives, monkeypatch):
    """fmpy.simulate_fmu with an input table sampled from the loading at every 1 ms."""
    import fmpy.simulation as sim
    from fmpy import simulate_fmu

    class Input(sim.Input):
        # FMPy 0.3.32 allocates a derivative buffer of fixed length 9 (DESIGN.md section 5):
        # give it one slot per continuous input.
        def __init__(self, fmu, modelDescription, signals, set_input_derivatives=False):
            super().__init__(fmu, modelDescription, signals, set_input_derivatives)
            if signals is not None:
                self.continuous = [
                    c._replace(derivatives=(type(c.derivatives)._type_ * len(c.vrs))()) for c in self.continuous
                ]

    monkeypatch.setattr(sim, "Input", Input)
    n = int(round(sc.t_end / H))
    # FMPy passes a zero derivative at the first row: start the table one row before t = 0.
    t = np.arange(-1, n + 1) * H
    v = sc.loading.values(t)
    table = np.zeros(len(t), dtype=[("time", np.float64)] + [(k, np.float64) for k in v])
    table["time"] = t
    for k in v:
        table[k] = v[k]
    res = simulate_fmu(
        model.unzipdir,
        fmi_type="CoSimulation",
        start_time=0.0,
        stop_time=sc.t_end,
        output_interval=H,
        start_values=paper_start_values(sc),
        input=table,
        output=OUT_REAL + OUT_INT,
        set_input_derivatives=derivatives,
        timeout=300,
    )
    # A timeout returns a truncated result silently: the run must reach the stop time.
    assert res["time"][-1] == pytest.approx(sc.t_end, abs=1e-12)
    assert len(res) == n + 1
    return {k: np.asarray(res[k]) for k in res.dtype.names}


def assert_same_event_counts(res, events):
    kinds = [e["kind"] for e in events]
    got = (int(res["n_activations"][-1]), int(res["n_turns"][-1]), int(res["n_returns"][-1]))
    want = (kinds.count("activation") + kinds.count("reactivation"), kinds.count("turn"), kinds.count("return"))
    assert got == want, f"(activations, turns, returns) at the end: {got}, exact {want}"


def compare(res, ref, events, sc, mode, counts=True):
    t = res["time"]
    assert len(ref["time"]) == len(t)
    assert np.allclose(ref["time"], t, rtol=0, atol=1e-12)
    strict = mode != "hold"
    try:
        b = bounds(sc, H, mode, events, t, ref["dPhi"], strict=strict)
    except BoundInapplicable as e:
        pytest.fail(f"the derivation does not apply: {e}")
    d = Derived.of(sc.params)
    # Every run is bounded to its end but one: under sample and hold (strict=False) the derivation
    # stops at the first rest during which the exact T_e comes within dF of T_a, where the held
    # loads may or may not activate the tool, so that no bound holds beyond (docs/accuracy.md).
    # Of the paper's scenarios only Figure 9 has such a rest (from 0.617 s, dF = 9.7 N m): it is
    # compared up to there, the first 12 % of the run, and the reason is checked here.
    covered = t <= b.valid_until
    if (sc.name, mode) in PARTIAL:
        assert "F comes within dF of T_a" in b.reason, b.reason
        # The first rest after valid_until: the samples at rest up to the first gap.
        idx = np.flatnonzero((t > b.valid_until) & (ref["state"].astype(int) == 0))
        gaps = np.flatnonzero(np.diff(idx) > 1)
        rest = idx[: gaps[0] + 1] if len(gaps) else idx
        F_rest = sc.loading.forcing(t[rest], d, sc.params)
        assert len(rest) and (F_rest > -b.dF).any(), "the rest the derivation stops at stays clear of T_a"
    else:
        assert math.isinf(b.valid_until), f"{sc.name} {mode} bounded only up to {b.valid_until} s: {b.reason}"

    def rounding(name):
        return 1e-9 * (np.ptp(ref[name]) + 1.0)

    report = {}

    def check(name, err, bound, mask=None):
        m = covered.copy() if mask is None else mask & covered
        excess = np.abs(err)[m] - (bound[m] if np.ndim(bound) else bound) - rounding(name)
        worst = int(np.argmax(excess)) if m.any() else 0
        ratio = np.max(np.abs(err)[m] / ((bound[m] if np.ndim(bound) else bound) + rounding(name)))
        report[name] = float(ratio)
        assert not (excess > 0).any(), (
            f"{name}: error {np.abs(err)[m][worst]:.3e} above bound at t = {t[m][worst]}"
            f" (bound {np.broadcast_to(bound, t.shape)[m][worst]:.3e})"
        )

    outside = ~b.window
    check("dPhi", res["dPhi"] - ref["dPhi"], b.E_x)
    check("Phi_b", res["Phi_b"] - ref["Phi_b"], b.E_x)
    check("dU", res["dU"] - ref["dU"], d.alpha * b.E_x)
    check("U_b", res["U_b"] - ref["U_b"], d.alpha * b.E_x)
    check("T_e", res["T_e"] - ref["T_e"], b.dF)
    check("omega_b", res["omega_b"] - ref["omega_b"], b.E_v, outside)
    check("v_b", res["v_b"] - ref["v_b"], d.alpha * b.E_v, outside)
    check("T_i", res["T_i"] - ref["T_i"], d.k * b.E_x + d.c * b.E_v + b.dF, outside)

    # The state is determined where the exact solution is clear of the error bounds: at rest
    # with F < -dF, or moving with |dPhi_dot| > E_v.
    dphi_dot = sc.loading.Omega_t - ref["omega_b"]
    F = sc.loading.forcing(t, d, sc.params)
    s = ref["state"].astype(int)
    clear = covered & outside & np.where(s == 0, F < -b.dF, (np.abs(dphi_dot) > b.E_v) & (ref["dPhi"] > b.E_x))
    bad = clear & (res["state"].astype(int) != s)
    assert not bad.any(), f"state differs at t = {t[bad][:5]}"
    if strict:
        assert clear.mean() > 0.9, "the bound leaves the state undetermined at most samples"
        if counts:
            # Every exact event has its counterpart in the FMU run (the windows pair them).
            assert_same_event_counts(res, events)
    print(
        f"\n{sc.name} {mode}: dF = {b.dF:.3e} N m, max E_x = {b.E_x[covered].max():.3e} rad,"
        f" covered to {b.valid_until} s, state compared at {clear.mean():.1%} of samples; error/bound:",
        report,
    )
    return b


@pytest.mark.parametrize("name", NAMES)
def test_fmpy_with_input_derivatives(model, exact, name, monkeypatch):
    """FMPy's set_input_derivatives=True: values and backward-difference slopes (linear model)."""
    sc = SCENARIOS[name]
    ref, events = exact(name, H)
    res = fmpy_run(model, sc, True, monkeypatch)
    b = compare(res, ref, events, sc, "linear")
    # The bound is informative: well below the signal it bounds.
    assert b.E_x.max() < 0.05 * np.ptp(ref["dPhi"])


@pytest.mark.parametrize("name", NAMES)
def test_fmpy_without_input_derivatives(model, exact, name, monkeypatch):
    """Values sampled at the step start and held over the step (sample and hold)."""
    sc = SCENARIOS[name]
    ref, events = exact(name, H)
    res = fmpy_run(model, sc, False, monkeypatch)
    compare(res, ref, events, sc, "hold")


@pytest.mark.parametrize("name", NAMES)
def test_exact_second_order_input_derivatives(model, exact, name):
    """A host that passes the exact first and second derivatives: quadratic input model."""
    sc = SCENARIOS[name]
    ref, events = exact(name, H)
    inst = model.instance(name)
    try:
        res = drive(inst, sc, H, orders=2)
    finally:
        inst.free()
    assert res["time"][-1] == pytest.approx(sc.t_end, abs=1e-12)
    b = compare(res, ref, events, sc, "quadratic")
    assert b.E_x.max() < 1e-3 * np.ptp(ref["dPhi"])
    assert math.isfinite(b.E_x.max())
