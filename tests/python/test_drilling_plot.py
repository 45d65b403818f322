"""The coupled system's figure (python/drilling_system.py, out/drilling/*.png) read as an engineer
reads it: four runs that can be told apart, a legend clear of every curve, a zoom on one
stick-slip cycle, the measures and the settings on the figure. Synthetic runs whose breakaways are
known in closed form stand in for the coupled runs (no FMU is needed)."""

import numpy as np
import pytest

import drilling_system as ds

PERIOD = 5.0  # of the synthetic stick-slip [s]


def synthetic(shift: float, t_end: float = 60.0, h: float = 1e-2) -> dict:
    """A bit stuck for the first 40 % of each period and slipping as a half sine after: it breaks
    away at t = shift + k PERIOD + 0.4 PERIOD, exactly."""
    t = np.arange(int(round(t_end / h)) + 1) * h
    phase = np.mod(t - shift, PERIOD) / PERIOD
    w = np.where(phase > 0.4, 5.0 * np.sin(np.pi * (phase - 0.4) / 0.6), 0.0)
    return {"time": t, "omega_td": np.full_like(t, 2.0), "omega_bit": w, "TOB": 4e3 + 1e3 * np.cos(w),
            "WOB": np.full_like(t, 5e4), "stroke": 1e-3 * w, "state": (w > 1).astype(float), "T_drive": 5e3 + 1e2 * w}


@pytest.fixture(scope="module")
def drawn():
    runs = {"pendulum (fmpy)": synthetic(0.0), "pendulum (libcosim)": synthetic(0.05),
            "pendulum-rigid (fmpy)": synthetic(1.0), "pendulum-rigid (libcosim)": synthetic(1.05)}
    measures = {n: ds.metrics(r) for n, r in runs.items()}
    fig = ds.figure(runs, "pendulum: test", ds.settings_text(ds.CASES["pendulum"]), measures)
    fig.canvas.draw()
    yield fig, runs, measures
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_the_four_runs_are_told_apart_and_the_legend_hides_no_curve(drawn):
    fig, runs, _ = drawn
    ax = fig.axes[0]
    looks = {}
    for line in ax.get_lines():
        if line.get_label() in runs:
            looks[line.get_label()] = (line.get_color(), str(line.get_linestyle()), line.get_linewidth())
    assert len(set(looks.values())) == 4, looks
    # The tool and the rigid tool differ in colour; the two masters of a case in width.
    assert looks["pendulum (fmpy)"][0] == looks["pendulum (libcosim)"][0] != looks["pendulum-rigid (fmpy)"][0]
    assert looks["pendulum (fmpy)"][2] > looks["pendulum (libcosim)"][2]
    assert looks["pendulum-rigid (libcosim)"][1] != looks["pendulum (libcosim)"][1]
    renderer = fig.canvas.get_renderer()
    legend = fig.legends[0].get_window_extent(renderer)
    for a in fig.axes:
        assert not legend.overlaps(a.get_window_extent(renderer)), a.get_ylabel()
    assert sorted(t.get_text() for t in fig.legends[0].get_texts()) == sorted([*runs, "top drive"])


def test_the_zoom_is_one_stick_slip_cycle_near_the_end(drawn):
    fig, _, _ = drawn
    # The first run's bit speed rises through 5 % of the top drive's (0.1 of its 5 rad/s peak) at
    # 0.4 PERIOD + 0.6 PERIOD asin(0.02) / pi after the start of each period: the last two such
    # breakaways before 60 s are in the periods from 50 and 55 s, padded by an eighth of a cycle.
    rise = 0.4 * PERIOD + 0.6 * PERIOD * np.arcsin(0.1 / 5.0) / np.pi
    a, b = 10 * PERIOD + rise, 11 * PERIOD + rise
    pad = PERIOD / 8
    zoom = [ax for ax in fig.axes if ax.get_xlim()[0] > 30]
    assert len(zoom) == len(ds.PANELS)
    for ax in zoom:
        lo, hi = ax.get_xlim()
        # To one sample of 0.01 s.
        assert abs(lo - (a - pad)) <= 0.011 and abs(hi - (b + pad)) <= 0.011, (lo, hi)


def test_the_measures_and_the_settings_are_on_the_figure(drawn):
    fig, _, measures = drawn
    texts = [t.get_text() for t in fig.texts]
    assert any("tool: P = 40000" in t and "W_ob = 50000" in t for t in texts), texts
    cells = [c.get_text().get_text() for ax in fig.axes for tb in ax.tables for c in tb.get_celld().values()]
    for name, m in measures.items():
        assert name in cells
        for v in m.values():
            assert f"{v:.4g}" in cells
