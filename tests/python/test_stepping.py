"""Communication steps through the FMI boundary: variable steps, stop time, step-size independence."""

import math

import numpy as np
import pytest

from asst_fmu import INT_OUTPUTS, REAL_OUTPUTS, SCENARIOS, paper_start_values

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
    """Random step sizes, times accumulated in floating point, the last step cut to the stop time."""
    rng = np.random.default_rng(20240611)
    t_end = 5.0
    times = [0.0]
    while t_end - times[-1] > 2e-2:
        times.append(times[-1] + float(rng.uniform(1e-5, 2e-2)))
    times.append(t_end)
    assert times[-1] == t_end
    const = lambda t: {"Phi_t": (PI * t, PI, 0.0), "U_t": (0.0, 0.0, 0.0), "W_b": (9e4, 0.0, 0.0),
                       "T_b": (9e3, 0.0, 0.0)}  # noqa: E731
    var = run(model, times, const, 1, record_at={len(times) - 1}, stop=t_end)
    fixed_times = [i * 1e-3 for i in range(5001)]
    fixed = run(model, fixed_times, const, 1, record_at={5000}, stop=t_end)
    assert fixed_times[-1] == t_end
    assert_same({0: var[len(times) - 1]}, {0: fixed[5000]}, "random steps against 1 ms", rel=1e-9)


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
