"""The plot of a run through the FMU (python/asst_plot.py, out/figure7_fmu.png): the exact solution
drawn over every history, the FMU's difference from it, and legends clear of the curves."""

import numpy as np
import pytest

from asst_plot import COMPARED, differences, figure_run


def run(offset: float) -> dict:
    t = np.arange(0, 5001) * 1e-3
    x = np.maximum(np.sin(2 * np.pi * t), 0.0)
    return {"time": t, "Phi_t": np.pi * t, "Phi_b": np.pi * t - x + offset, "U_b": -0.08 * x, "dPhi": x,
            "omega_b": np.pi - 2 * np.pi * np.cos(2 * np.pi * t) * (x > 0), "T_e": 1.2e4 + 1e3 * np.sin(2 * np.pi * t),
            "T_i": 1.15e4 + 4e3 * x + offset * 1e3, "state": (x > 0).astype(float)}


def test_the_difference_is_against_the_exact_run_sample_by_sample():
    fmu, exact = run(1e-9), run(0.0)
    d = differences(fmu, exact)
    assert d["Phi_b"][0].max() == pytest.approx(1e-9, rel=1e-6)
    assert d["T_i"][0].max() == pytest.approx(1e-6, rel=1e-6)
    assert d["U_b"][0].max() == 0.0
    with pytest.raises(ValueError):
        differences(fmu, dict(exact, time=exact["time"] + 1e-3))


def test_every_history_has_the_exact_run_over_it_and_the_legends_clear_the_curves():
    fig = figure_run(run(1e-9), "test", 1.15e4, exact=run(0.0))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    dashed = [ax for ax in fig.axes if any(line.get_label() == "exact (asst run)" for line in ax.get_lines())]
    assert len(dashed) == 4  # rotations, U_b, torques, state
    for ax in fig.axes:
        legend = ax.get_legend()
        assert legend is not None
        # Above its panel: the first T_i peak (t = 0.25 s, near the top of the panel) stays visible.
        assert legend.get_window_extent(renderer).y0 >= ax.get_window_extent(renderer).y1 - 1
    errors = [line.get_label() for ax in fig.axes for line in ax.get_lines() if "max" in line.get_label()]
    assert [e.split(" ")[0] for e in errors] == [name for name, _ in COMPARED]
    import matplotlib.pyplot as plt

    plt.close(fig)
