"""The Figure 7 style plot of a run through the FMU: rotations, axial motion, torques, the phase
portrait and the state, each with the exact solution of the model library (`asst run`) drawn over
it, and the FMU's difference from it: the one comparison that shows the FMU's accuracy."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STATE_NAMES = ["non-activated", "compression", "transient eq.", "expansion"]
EXACT = dict(color="black", lw=0.9, ls=(0, (4, 3)))
# The signals whose difference from the exact solution is drawn, with their units.
COMPARED = [("Phi_b", "rad"), ("U_b", "m"), ("T_i", "N m"), ("T_e", "N m")]


def above(ax, **kw):
    """A legend above the panel, clear of its curves."""
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2, frameon=False, fontsize=8.5, borderaxespad=0.2,
              **kw)


def differences(res: dict, exact: dict) -> dict:
    """max |FMU - exact| of each signal of COMPARED at the common samples, and the signal's range."""
    n = min(len(res["time"]), len(exact["time"]))
    if not np.allclose(res["time"][:n], exact["time"][:n], rtol=0, atol=1e-9):
        raise ValueError("the FMU's run and the exact solution are not sampled at the same times")
    out = {}
    for name, _ in COMPARED:
        a, b = np.asarray(res[name][:n], float), np.asarray(exact[name][:n], float)
        out[name] = (np.abs(a - b), float(np.ptp(b)) or 1.0)
    return out


def plot_run(res: dict, path, title: str, T_a: float | None = None, Omega_t: float = math.pi, exact: dict | None = None):
    """Writes `figure_run` to `path` (PNG)."""
    fig = figure_run(res, title, T_a, Omega_t, exact)
    fig.savefig(path, dpi=90, metadata={"Software": None})
    plt.close(fig)


def figure_run(res: dict, title: str, T_a: float | None = None, Omega_t: float = math.pi, exact: dict | None = None):
    """res: arrays 'time', 'Phi_b', 'U_b', 'dPhi', 'omega_b', 'T_e', 'T_i', 'state' (and 'Phi_t');
    exact: the same columns of `asst run` (its CSV), drawn dashed over the FMU's. The figure."""
    t = np.asarray(res["time"])
    fig, ax = plt.subplots(3, 2, figsize=(12, 11.5))
    fig.subplots_adjust(left=0.08, right=0.97, top=0.92, bottom=0.05, hspace=0.62, wspace=0.3)
    phi_t = np.asarray(res["Phi_t"]) if "Phi_t" in res else Omega_t * t
    te = np.asarray(exact["time"]) if exact is not None else None

    def over(a, col, scale=1.0):
        if exact is not None:
            a.plot(te, scale * np.asarray(exact[col]), label="exact (asst run)" if col in ("Phi_b", "U_b", "T_i") else None,
                   **EXACT)

    a = ax[0, 0]
    a.plot(t, phi_t, color="C3", label="top $\\Phi_t$")
    a.plot(t, res["Phi_b"], color="C0", label="bottom $\\Phi_b$ (FMU)")
    over(a, "Phi_b")
    a.set(xlabel="t [s]", ylabel="rotation [rad]")
    above(a)
    a = ax[0, 1]
    a.plot(t, 1e3 * np.asarray(res["U_b"]), color="C2", label="$U_b$ (FMU)")
    over(a, "U_b", 1e3)
    a.set(xlabel="t [s]", ylabel="$U_b$ [mm] (positive down; $U_t$ = 0)")
    a.invert_yaxis()
    above(a)
    a = ax[1, 0]
    a.plot(t, 1e-3 * np.asarray(res["T_e"]), color="C0", label="$T_e$ external")
    a.plot(t, 1e-3 * np.asarray(res["T_i"]), color="C1", label="$T_i$ internal")
    over(a, "T_e", 1e-3)
    over(a, "T_i", 1e-3)
    if T_a is not None:
        a.axhline(1e-3 * T_a, color="k", ls=":", lw=1, label="$T_a$ activation")
    a.set(xlabel="t [s]", ylabel="torque [kN m] (Eqs 11-13)")
    above(a)
    a = ax[1, 1]
    if exact is not None:
        d = differences(res, exact)
        for (name, unit), colour in zip(COMPARED, ("C0", "C2", "C1", "C4")):
            err, span = d[name]
            a.semilogy(t[: len(err)], np.maximum(err / span, 1e-17), color=colour, lw=0.8,
                       label=f"{name} (max {err.max():.1e} {unit})")
        a.set(xlabel="t [s]", ylabel="|FMU - exact| / range of the signal", ylim=(1e-17, 1.0))
        above(a)
    else:
        a.plot(t, res["dPhi"], color="C3")
        a.set(xlabel="t [s]", ylabel="$\\Delta\\Phi = \\Phi_t - \\Phi_b$ [rad]")
    a = ax[2, 0]
    dphi_dot = Omega_t - np.asarray(res["omega_b"])
    state = np.asarray(res["state"]).astype(int)
    for code, name in enumerate(STATE_NAMES):
        m = state == code
        if m.any():
            a.scatter(np.asarray(res["dPhi"])[m], dphi_dot[m], s=2, label=name)
    a.set(xlabel="$\\Delta\\Phi$ [rad]", ylabel="$\\Delta\\dot\\Phi$ [rad/s] (phase portrait)")
    above(a, markerscale=4)
    a = ax[2, 1]
    a.step(t, state, where="post", color="C0", lw=1.6, label="state (FMU)")
    if exact is not None:
        a.step(te, exact["state"], where="post", label="exact (asst run)", **EXACT)
    a.set_yticks(range(4), [f"{i} {n}" for i, n in enumerate(STATE_NAMES)])
    a.set(xlabel="t [s]")
    above(a)
    fig.suptitle(title)
    return fig
