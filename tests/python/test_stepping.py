"""Communication steps through the FMI boundary: variable steps, stop time, step-size independence."""

import math

import numpy as np
import pytest

from asst_fmu import INT_OUTPUTS, REAL_OUTPUTS
from asst_oracle import SCENARIOS, paper_start_values

PI = math.pi
COARSE = 1e-2


def staircase(t):
    """The paper's loads, but held over each 10 ms (they change only at communication points)."""
    tk = math.floor(t / COARSE + 1e-9) * COARSE
    s = math.sin(2 * PI * tk)
    return {"Phi_t": (PI * t, PI, 0.0), "U_t": (0.0, 0.0, 0.0), "W_b": (1e4 * (8 + s), 0.0, 0.0),
            "T_b": (1e3 * (8 + s), 0.0, 0.0)}


def run(model, times, inputs, orders, record_at=None, name="asst", stop=None):
    """Steps one instance through the communication points `times`; outputs where asked."""
    inst = model.instance(name)
    try:
        inst.start(paper_start_values(SCENARIOS["figure7"]), times[0], stop, inputs(times[0]))
        rec = {}
        for i in range(len(times) - 1):
            t, t1 = times[i], times[i + 1]
            inst.set_inputs(inputs(t), orders)
            inst.step(t, t1 - t)
            if record_at is None or (i + 1) in record_at:
                rec[i + 1] = inst.outputs()
        return rec
    finally:
        inst.free()


def assert_same(a, b, label, rel=1e-9):
    """Equal within rel of each signal's range, states and counters exactly."""
    keys = sorted(a)
    assert keys == sorted(b)
    for name in REAL_OUTPUTS:
        x = np.array([a[k][name] for k in keys])
        y = np.array([b[k][name] for k in keys])
        scale = max(np.ptp(x), np.max(np.abs(x)) * 1e-3, 1e-300)
        worst = np.max(np.abs(x - y)) / scale
        assert worst <= rel, f"{label}: {name} differs by {worst:.2e} of its range"
    for name in INT_OUTPUTS:
        x = [a[k][name] for k in keys]
        y = [b[k][name] for k in keys]
        assert x == y, f"{label}: {name} differs"


@pytest.mark.parametrize("orders", [0, 1])
def test_step_size_independence_through_the_fmi_boundary(model, orders):
    t_end = 5.0
    n_fine, n_coarse = int(round(t_end / 1e-4)), int(round(t_end / COARSE))
    fine = [i * 1e-4 for i in range(n_fine + 1)]
    coarse = [i * COARSE for i in range(n_coarse + 1)]
    ratio = n_fine // n_coarse
    a = run(model, fine, staircase, orders, record_at={k * ratio for k in range(1, n_coarse + 1)})
    b = run(model, coarse, staircase, orders)
    a = {k // ratio: v for k, v in a.items()}
    # The scenario is not trivial: the tool switches many times over the 5 s.
    assert b[n_coarse]["n_activations"] >= 3 and b[n_coarse]["n_returns"] >= 3
    assert_same(a, b, f"1e-4 against 1e-2 (input derivatives up to order {orders})")


def test_variable_steps_end_exactly_at_the_stop_time(model):
    """Random step sizes from 1e-5 s to 1e-2 s, with the staircase loads (they change on the
    10 ms grid, which every partition contains), the last step ending exactly at the stop time:
    the same values on the 10 ms grid as 10 ms steps."""
    rng = np.random.default_rng(20240611)
    t_end = 5.0
    n = int(round(t_end / COARSE))
    times = [0.0]
    grid = {}
    for k in range(1, n + 1):
        cell_end = k * COARSE
        # Random cuts inside the cell; the cell end itself is a communication point.
        cuts = np.sort(rng.uniform(times[-1], cell_end, size=int(rng.integers(0, 6))))
        times.extend(float(c) for c in cuts if times[-1] < c < cell_end)
        times.append(cell_end)
        grid[len(times) - 1] = k
    assert times[-1] == t_end
    steps = np.diff(times)
    assert steps.min() > 0 and steps.max() <= COARSE + 1e-12 and np.ptp(steps) > 5e-3
    var = run(model, times, staircase, 1, record_at=set(grid), stop=t_end)
    coarse = run(model, [k * COARSE for k in range(n + 1)], staircase, 1, stop=t_end)
    a = {grid[i]: v for i, v in var.items()}
    assert sorted(a) == sorted(coarse) and max(a) == n
    assert_same(a, coarse, "random steps against 10 ms steps", rel=1e-9)


def test_fmpy_output_interval_not_dividing_the_stop_time(model):
    """FMPy shortens the last step to reach the stop time exactly (variable step size)."""
    from fmpy import simulate_fmu

    sc = SCENARIOS["figure7"]
    res = simulate_fmu(
        model.unzipdir,
        stop_time=1.0,
        output_interval=7e-4,
        start_values=paper_start_values(sc),
        output=["dPhi", "state"],
        timeout=120,
    )
    assert res["time"][-1] == 1.0
    steps = np.diff(res["time"])
    assert steps[-1] < 7e-4 - 1e-9 and np.all(steps > 0)
