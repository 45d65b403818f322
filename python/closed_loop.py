"""A reference closed-loop master for ASST.fmu (docs/coupling.md).

The BHA element right above the tool is a lumped torsional and axial body: a torsional spring and
damper from a top drive turning at an imposed speed, an axial spring and damper from a hook that
moves down at the rate of penetration, and its own weight. Below the tool a bit-rock law gives the
weight and torque on bit from the bit's motion: a rock spring and damper under the bit, and the
Stribeck friction of python/stribeck.py (Python's one copy of the bit law) regularised over `eps`
at zero speed. The master steps with a fixed communication step, explicitly:

1. read the bit's motion from the FMU (outputs after the last step) and evaluate the bit-rock law;
2. set Phi_t, U_t (the element's position) and W_b, T_b;
3. read T_top0, F_top0 and the interface inertia J (with the new inputs in force) and solve
   (m + J) a = S - F0 for the element's accelerations (S: the string's torque and force on it);
4. pass the element's velocity and acceleration as input derivatives (or nothing: values only);
5. fmi2DoStep; read T_top_mean, F_top_mean: the momentum the tool passed up over the step;
6. advance the element: (m + J) dv = h (S - F_mean + J a), x += h v.

`coupling="textbook"` instead takes the accelerations from T_top and F_top as read after the last
step and advances the element with them by the trapezoidal rule (Heun): the coupling that diverges
above a light element.

It is the master of tests/importer/closed_loop.rs on purpose, written apart for FMPy users (it
shares no code with the Rust one): the reference an FMPy user copies, the convergence table of
docs/coupling.md, and, through tests/python/test_closed_loop.py, what that page says checked with a
real Python importer.

Run `python python/closed_loop.py --help`; `python python/closed_loop.py table` prints the
convergence table of docs/coupling.md.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass, replace

import numpy as np

import stribeck
from asst_fmu import Model
from asst_oracle import TABLE2

M_B = TABLE2["M_b"]
I_B = TABLE2["I_b"]
G = 9.81


@dataclass(frozen=True)
class Drill:
    """The string above the tool and the rock below it (defaults: a 30 t element, 1.5 rad/s)."""

    m: float = 3e4  # mass of the BHA element above the tool [kg]
    omega_td: float = 1.5  # top-drive speed [rad/s]
    k_t: float = 861.5336  # torsional spring from the top drive [N m/rad]
    c_t: float = 172.3067  # and its damper [N m s/rad]
    k_a: float = 1e6  # axial spring from the hook [N/m]
    c_a: float = 2e4  # and its damper [N s/m]
    rop: float = 5e-3  # rate of penetration: hook and rock surface move down at it [m/s]
    k_r: float = 5e7  # rock spring under the bit [N/m]
    c_r: float = 1e5  # rock damper [N s/m]
    w_0: float = 1e5  # weight on bit at the start (static equilibrium) [N]
    r_b: float = 0.155575  # bit radius [m]
    mu_c: float = 0.5
    mu_s: float = 0.8
    gamma: float = 0.9
    v_f: float = 1.0  # [rad/s]
    eps: float = 0.5  # regularisation of the friction at zero speed [rad/s]

    @property
    def j(self) -> float:
        """The element's inertia, in proportion to its mass (411 kg m^2 for 5 t)."""
        return (471.9698 - 60.8) * self.m / 5e3

    @property
    def u_h0(self) -> float:
        """Hook position at t = 0 so that the string holds the weight less W_0 (bit at U_b = W_0 / k_r)."""
        return self.w_0 / self.k_r - ((self.m + M_B) * G - self.w_0) / self.k_a

    def bit_rock(self, t, u_b, v_b, omega_b):
        """W_b and T_b for the bit at (U_b, v_b, omega_b)."""
        w_b = max(0.0, self.k_r * (u_b - self.rop * t) + self.c_r * (v_b - self.rop))
        return w_b, stribeck.torque(omega_b, w_b, self.r_b, self.mu_c, self.mu_s, self.gamma, self.v_f, self.eps)

    def string_loads(self, t, x):
        """Torque and force of the string on the element at x = (phi, w, u, v), its weight included."""
        phi, w, u, v = x
        s_t = self.k_t * (self.omega_td * t - phi) + self.c_t * (self.omega_td - w)
        s_a = self.m * G + self.k_a * (self.u_h0 + self.rop * t - u) + self.c_a * (self.rop - v)
        return s_t, s_a


OUT = ("omega_b", "Phi_b", "U_b", "v_b", "dPhi", "T_top", "F_top", "T_top0", "F_top0", "J_tt", "J_tu", "J_ut", "J_uu",
       "T_top_mean", "F_top_mean")


def solve2(a11, a12, a21, a22, r1, r2):
    det = a11 * a22 - a12 * a21
    return (r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det


def run(model: Model, drill: Drill, h: float, t_end: float, derivatives: bool | int = True, coupling: str = "inertia",
        params: dict | None = None) -> dict:
    """One closed-loop run; returns arrays over the communication points and the event counts.

    derivatives: True (or 2) passes the element's velocity and acceleration, 1 its velocity only,
    False (or 0) values only."""
    orders = 2 if derivatives is True else int(derivatives)
    inst = model.instance("closed-loop")
    vr = inst.vr
    out_vrs = [vr[n] for n in OUT]
    x = [0.0, drill.omega_td, drill.u_h0 + ((drill.m + M_B) * G - drill.w_0) / drill.k_a, 0.0]
    x[0] = -drill.bit_rock(0.0, x[2], 0.0, x[1])[1] / drill.k_t  # the string wound up to the bit's torque
    w_b, t_b = drill.bit_rock(0.0, x[2], 0.0, x[1])
    start = dict(TABLE2, **(params or {}), omega_t_start=x[1], v_t_start=x[3])
    inst.start(start, 0.0, None, {"Phi_t": (x[0],), "U_t": (x[2],), "W_b": (w_b,), "T_b": (t_b,)})
    fmu = inst.fmu
    o = dict(zip(OUT, fmu.getReal(out_vrs)))
    n = int(round(t_end / h))
    rec = {k: np.empty(n + 1) for k in ("time", "omega_b", "dPhi", "T_b", "W_b", "w", "T_top_mean")}
    top = [vr["Phi_t"], vr["U_t"]]
    for k in range(n):
        t = k * h
        w_b, t_b = drill.bit_rock(t, o["U_b"], o["v_b"], o["omega_b"])
        for name, v in (("time", t), ("omega_b", o["omega_b"]), ("dPhi", o["dPhi"]), ("T_b", t_b), ("W_b", w_b),
                        ("w", x[1]), ("T_top_mean", o["T_top_mean"])):
            rec[name][k] = v
        s_t, s_a = drill.string_loads(t, x)
        fmu.setReal([vr["Phi_t"], vr["U_t"], vr["W_b"], vr["T_b"]], [x[0], x[2], w_b, t_b])
        if coupling == "textbook":
            a = ((s_t - o["T_top"]) / drill.j, (s_a - o["F_top"]) / drill.m)
        else:
            q = dict(zip(OUT, fmu.getReal(out_vrs)))
            J = (q["J_tt"], q["J_tu"], q["J_ut"], q["J_uu"])
            a = solve2(drill.j + J[0], J[1], J[2], drill.m + J[3], s_t - q["T_top0"], s_a - q["F_top0"])
        if orders >= 1:
            fmu.setRealInputDerivatives(top, [1, 1], [x[1], x[3]])
        if orders >= 2:
            fmu.setRealInputDerivatives(top, [2, 2], list(a))
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        o = dict(zip(OUT, fmu.getReal(out_vrs)))
        if coupling == "textbook":
            # Heun: the mean of the accelerations at both ends (from the predicted state).
            s_t1, s_a1 = drill.string_loads(t + h, [x[0] + h * x[1], x[1] + h * a[0], x[2] + h * x[3], x[3] + h * a[1]])
            a1 = ((s_t1 - o["T_top"]) / drill.j, (s_a1 - o["F_top"]) / drill.m)
            dw, dv = h * (a[0] + a1[0]) / 2, h * (a[1] + a1[1]) / 2
        else:
            r1 = h * (s_t - o["T_top_mean"] + J[0] * a[0] + J[1] * a[1])
            r2 = h * (s_a - o["F_top_mean"] + J[2] * a[0] + J[3] * a[1])
            dw, dv = solve2(drill.j + J[0], J[1], J[2], drill.m + J[3], r1, r2)
        x[1] += dw
        x[3] += dv
        x[0] += h * x[1]
        x[2] += h * x[3]
        if not all(math.isfinite(v) and abs(v) < 1e9 for v in x):
            inst.free()
            raise RuntimeError(f"the loop diverged at t = {t}")
    t = n * h
    for name, v in (("time", t), ("omega_b", o["omega_b"]), ("dPhi", o["dPhi"]), ("T_b", math.nan), ("W_b", math.nan),
                    ("w", x[1]), ("T_top_mean", o["T_top_mean"])):
        rec[name][n] = v
    rec["counts"] = tuple(fmu.getInteger([vr["n_activations"], vr["n_turns"], vr["n_returns"]]))
    inst.free()
    return rec


def mean_distance(run_a: dict, run_b: dict) -> float:
    """Mean |omega_b_a - omega_b_b| at the communication points of the coarser run."""
    ta, tb = run_a["time"], run_b["time"]
    if len(ta) > len(tb):
        run_a, run_b, ta, tb = run_b, run_a, tb, ta
    per = round((len(tb) - 1) / (len(ta) - 1))
    return float(np.mean(np.abs(run_a["omega_b"] - run_b["omega_b"][::per])))


MODES = (("derivatives, inertia", True, "inertia"), ("values only, inertia", False, "inertia"),
         ("derivatives, textbook", True, "textbook"))


def table(model: Model, t_end: float = 0.95, steps=(1e-3, 1e-4, 1e-5), t_events: float = 5.0):
    """The convergence table of docs/coupling.md: each way of passing inputs and coupling against
    the finest run (derivatives and the inertia outputs at a quarter of the finest step), and the
    tool's event counts over `t_events` s."""
    drill = Drill()
    ref = run(model, drill, steps[-1] / 4, t_end, True, "inertia")
    head = " | ".join(name for name, _, _ in MODES)
    print(f"Mean |omega_b - reference| [rad/s] over 0..{t_end} s (reference: derivatives, inertia, "
          f"h = {steps[-1] / 4:g} s); (activations, turns, returns) over {t_events} s")
    print(f"| h [s] | {head} | events: {head} |")
    print("|---" * (1 + 2 * len(MODES)) + "|")
    rows = []
    for h in steps:
        dist = [mean_distance(run(model, drill, h, t_end, d, c), ref) for _, d, c in MODES]
        events = [run(model, drill, h, t_events, d, c)["counts"] for _, d, c in MODES]
        rows.append((h, dist, events))
        print(f"| {h:g} | " + " | ".join(f"{x:.2e}" for x in dist) + " | "
              + " | ".join(str(e) for e in events) + " |", flush=True)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=["run", "table"], help="one run, or the convergence table of docs/coupling.md")
    ap.add_argument("--fmu", default="fmu/ASST.fmu")
    ap.add_argument("--h", type=float, default=1e-3, help="communication step [s]")
    ap.add_argument("--t-end", type=float, default=20.0)
    ap.add_argument("--mass", type=float, default=3e4, help="mass of the BHA element above the tool [kg]")
    ap.add_argument("--omega", type=float, default=1.5, help="top-drive speed [rad/s]")
    ap.add_argument("--values-only", action="store_true", help="pass no input derivatives")
    ap.add_argument("--velocities-only", action="store_true", help="pass the velocities (order 1) only")
    ap.add_argument("--coupling", choices=["inertia", "textbook"], default="inertia")
    ap.add_argument("--P", type=float, default=None, help="pre-load of the tool [N] (1e8: a rigid tool)")
    a = ap.parse_args(argv)
    with Model(a.fmu) as model:
        if a.what == "table":
            table(model)
            return 0
        drill = replace(Drill(), m=a.mass, omega_td=a.omega)
        params = {} if a.P is None else {"P": a.P}
        orders = 0 if a.values_only else 1 if a.velocities_only else 2
        r = run(model, drill, a.h, a.t_end, orders, a.coupling, params)
    w = r["omega_b"]
    print(f"bit speed {w.min():.3f} .. {w.max():.3f} rad/s (drive {drill.omega_td}), "
          f"activations, turns, returns: {r['counts']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
