"""The Figure 7 style plot of a run: rotations, axial motion, torques, phase portrait, state."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STATE_NAMES = ["non-activated", "compression", "transient eq.", "expansion"]


def plot_run(res: dict, path, title: str, T_a: float | None = None, Omega_t: float = math.pi):
    """res: arrays 'time', 'Phi_b', 'U_b', 'dPhi', 'omega_b', 'T_e', 'T_i', 'state' (and 'Phi_t')."""
    t = np.asarray(res["time"])
    fig, ax = plt.subplots(3, 2, figsize=(11, 9.5), constrained_layout=True)
    phi_t = np.asarray(res["Phi_t"]) if "Phi_t" in res else Omega_t * t
    a = ax[0, 0]
    a.plot(t, phi_t, label="top $\\Phi_t$")
    a.plot(t, res["Phi_b"], label="bottom $\\Phi_b$")
    a.set(xlabel="t [s]", ylabel="rotation [rad]", title="rotations")
    a.legend()
    a = ax[0, 1]
    a.plot(t, 1e3 * np.asarray(res["U_b"]), color="C2")
    a.set(xlabel="t [s]", ylabel="$U_b$ [mm] (positive down)", title="bottom axial displacement ($U_t$ = 0)")
    a.invert_yaxis()
    a = ax[1, 0]
    a.plot(t, 1e-3 * np.asarray(res["T_e"]), label="$T_e$ external")
    a.plot(t, 1e-3 * np.asarray(res["T_i"]), label="$T_i$ internal")
    if T_a is not None:
        a.axhline(1e-3 * T_a, color="k", ls="--", lw=1, label="$T_a$ activation")
    a.set(xlabel="t [s]", ylabel="torque [kN m]", title="torques (Eqs 11-13)")
    a.legend(fontsize=8)
    a = ax[1, 1]
    a.plot(t, res["dPhi"], color="C3")
    a.set(xlabel="t [s]", ylabel="$\\Delta\\Phi = \\Phi_t - \\Phi_b$ [rad]", title="relative rotation")
    a = ax[2, 0]
    dphi_dot = Omega_t - np.asarray(res["omega_b"])
    state = np.asarray(res["state"]).astype(int)
    for code, name in enumerate(STATE_NAMES):
        m = state == code
        if m.any():
            a.scatter(np.asarray(res["dPhi"])[m], dphi_dot[m], s=2, label=name)
    a.set(xlabel="$\\Delta\\Phi$ [rad]", ylabel="$\\Delta\\dot\\Phi$ [rad/s]", title="phase portrait")
    a.legend(fontsize=8, markerscale=4)
    a = ax[2, 1]
    a.step(t, state, where="post", color="k", lw=1)
    a.set_yticks(range(4), [f"{i} {n}" for i, n in enumerate(STATE_NAMES)])
    a.set(xlabel="t [s]", title="state output")
    fig.suptitle(title)
    fig.savefig(path, dpi=90, metadata={"Software": None})
    plt.close(fig)
