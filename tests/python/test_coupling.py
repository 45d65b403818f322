"""The coupled system top drive -> DrillString -> ASST -> BitRock against closed forms, the
literature and a second method (docs/coupling.md, "Checks"):

* the switch of steady sliding at Omega_H (the rigid tool, the 2-DOF pendulum driven at speed),
  with the growth and decay rates of the linearised bit dynamics on either side;
* a torque-driven steady state against its algebraic equilibrium;
* the 4-DOF model's stick-slip at its source's weight and torque, and steady rotation above it;
* the chain through a rigid tool against the pendulum with the bit law inlined, integrated by an
  independent fine RK4 here;
* libcosim (loading fmu/DrillingSystem.ssp) against the master of python/ over the same
  connections and algorithm.

The runs use the packaged FMUs of fmu/ (scripts/build-fmu.sh)."""

import math
from dataclasses import replace

import numpy as np
import pytest

import drilling_system as ds
import stribeck

# The bit law of Navarro-Lopez & Cortes (the BitRock defaults, law 0).
W_OB, R_B, MU_C, MU_S, GAMMA, V_F, C_B = 5e4, 0.155575, 0.5, 0.8, 0.9, 1.0, 50.0
# The 2-DOF pendulum (DrillString defaults, model 0): J_b is shared by the string's lowest
# element and the tool's I_b (python/drilling_system.py).
J_B, K_T, C_T, C_R, J_R = 471.9698, 861.5336, 172.3067, 425.0, 2122.0
EPS = 0.05  # the regularization of the bit friction at zero speed used here [rad/s]

RIGID = ds.CASES["pendulum-rigid"]


def rigid(**kw) -> ds.Case:
    case = replace(RIGID, rock=dict(RIGID.rock, omega_eps=EPS))
    return replace(case, **kw)


def bit_torque(w, W=W_OB):
    """T_b of the Karnopp/Stribeck law with the tanh regularization, c_b included (python/stribeck.py,
    written apart from BitRock.fmu's Rust law)."""
    return stribeck.torque(w, W, R_B, MU_C, MU_S, GAMMA, V_F, EPS, C_B)


def omega_h(W=W_OB):
    """Steady sliding loses stability below Omega_H (docs/coupling.md)."""
    return (V_F / GAMMA) * math.log(GAMMA * W * R_B * (MU_S - MU_C) / (V_F * (C_T + C_B)))


def envelope_rate(t, d, after: float) -> float:
    """The slope of log |d| over its peaks after `after` seconds."""
    a = np.abs(d)
    k = [i for i in range(1, len(a) - 1) if a[i] >= a[i - 1] and a[i] > a[i + 1]]
    t, a = t[k], a[k]
    keep = t > after
    return float(np.polyfit(t[keep], np.log(a[keep]), 1)[0])


def test_omega_h_is_where_steady_sliding_switches_stability():
    assert omega_h() == pytest.approx(2.495, abs=1e-3)
    for omega in (omega_h() - 0.3, omega_h() + 0.3):
        # The linearised bit: J w'' + (c_t + c_b + dT_f/dw) w' + k_t w = 0 about steady sliding.
        slope = -W_OB * R_B * (MU_S - MU_C) * GAMMA / V_F * math.exp(-GAMMA * omega / V_F)
        sigma = -(C_T + C_B + slope) / (2 * J_B)
        r = ds.run_fmpy(rigid(omega_td=omega, omega0=omega + 0.01, t_end=20.0))
        measured = envelope_rate(r["time"], r["omega_bit"] - omega, after=2.0)
        assert np.sign(measured) == np.sign(sigma) == (1 if omega < omega_h() else -1)
        # Measured: 2e-4 relative on either side; the regularization and the coupling stay far below.
        assert measured == pytest.approx(sigma, rel=0.005), (omega, measured, sigma)


def equilibrium(t_m: float, W: float) -> float:
    """The speed of steady rotation under the motor torque t_m: t_m = c_r w + T_b(w), by bisection."""
    lo, hi = 0.5, 30.0
    for _ in range(80):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if C_R * mid + bit_torque(mid, W) < t_m else (lo, mid)
    return (lo + hi) / 2


def test_torque_driven_steady_state_is_the_algebraic_equilibrium():
    # Steady rotation: T_m = (c_r + c_b) w + W R_b mu_b(w), all inertias at the bit's speed.
    t_m = 6000.0
    w_eq = equilibrium(t_m, W_OB)
    assert w_eq == pytest.approx(4.345, abs=1e-3)  # the research note's 4.34
    case = rigid(string=dict(RIGID.string, top_mode=1), omega0=4.0, t_end=60.0, inputs={"string": {"T_td": t_m}})
    r = ds.run_fmpy(case)
    # Measured after 60 s: 1.5e-5 rad/s below it, still approaching.
    assert r["omega_bit"][-1] == pytest.approx(w_eq, abs=1e-4)
    assert r["omega_td"][-1] == pytest.approx(w_eq, abs=1e-4)


FOUR_DOF = dict(model=1, top_mode=1, hook_mode=0, J4=471.9698 - ds.I_B)
# Navarro-Lopez & Cortes's 4-DOF string (the DrillString defaults of model 1).
J4 = (930.0, 2782.25, 750.0, 471.9698)
K4 = (698.063, 1080.0, 907.48)
C4 = (139.6126, 190.0, 181.49)


def rk4(f, y, h: float, n: int, record):
    """n classical RK4 steps of y' = f(t, y) on lists of floats; record(i, y) after each."""
    t = 0.0
    for i in range(n):
        k1 = f(t, y)
        k2 = f(t + h / 2, [a + h / 2 * b for a, b in zip(y, k1)])
        k3 = f(t + h / 2, [a + h / 2 * b for a, b in zip(y, k2)])
        k4 = f(t + h, [a + h * b for a, b in zip(y, k3)])
        y = [a + h / 6 * (b + 2 * c + 2 * d + e) for a, b, c, d, e in zip(y, k1, k2, k3, k4)]
        t = (i + 1) * h
        record(i + 1, y)
    return y


def inlined_four_dof(t_m: float, W: float, t_end: float, h: float = 2.5e-4):
    """The 4-DOF string torque-driven at t_m with the bit law inlined on J4, from rest, by RK4:
    y = (phi1..phi4, w1..w4)."""

    def f(t, y):
        phi, w = y[:4], y[4:]
        s = [K4[i] * (phi[i] - phi[i + 1]) + C4[i] * (w[i] - w[i + 1]) for i in range(3)]
        acc = [
            (t_m - s[0] - C_R * w[0]) / J4[0],
            (s[0] - s[1]) / J4[1],
            (s[1] - s[2]) / J4[2],
            (s[2] - bit_torque(w[3], W)) / J4[3],
        ]
        return w + acc

    n = int(round(t_end / h))
    out = np.empty(n + 1)
    out[0] = 0.0

    def record(i, y):
        out[i] = y[7]

    rk4(f, [0.0] * 8, h, n, record)
    return np.arange(n + 1) * h, out


def stick_slip_period(t, w, threshold: float = 0.1) -> float:
    """The mean time between the starts of the stuck phases (|w| < threshold)."""
    stuck = np.abs(w) < threshold
    starts = np.flatnonzero(stuck[1:] & ~stuck[:-1])
    return float(np.mean(np.diff(t[starts])))


def test_four_dof_sticks_and_slips_at_its_source_case_and_rotates_steadily_above():
    # Navarro-Lopez & Cortes: W_ob = 97 347 N; stick-slip at T_m = 10 kN m, steady rotation at
    # 11 kN m (7.20 rad/s in the research note's simulation).
    W = 97347.0
    rock = dict(RIGID.rock, W_ob=W, omega_eps=EPS)
    slip = ds.run_fmpy(rigid(string=FOUR_DOF, rock=rock, omega0=0.0, t_end=80.0, inputs={"string": {"T_td": 1e4}}))
    k = len(slip["time"]) // 2
    t, w = slip["time"][k:], slip["omega_bit"][k:]
    assert w.min() < 0.05 and w.max() > 2.0 * w.mean(), (w.min(), w.max(), w.mean())
    # The same stick-slip as the string with the bit law inlined (RK4, a quarter of the step).
    t_ref, w_ref = inlined_four_dof(1e4, W, 80.0)
    kr = len(t_ref) // 2
    period, period_ref = stick_slip_period(t, w), stick_slip_period(t_ref[kr:], w_ref[kr:])
    # Measured: 7.4267 s against 7.4248 s, peaks 6.9655 and 6.9657 rad/s.
    assert period == pytest.approx(period_ref, rel=2e-3), (period, period_ref)
    assert w.max() == pytest.approx(w_ref[kr:].max(), rel=1e-3)
    # Above it the bit turns steadily at the algebraic equilibrium T_m = (c_r + c_b) w + W R_b mu_b(w).
    w_eq = equilibrium(1.1e4, W)
    assert w_eq == pytest.approx(7.20, abs=0.01)
    steady = ds.run_fmpy(rigid(string=FOUR_DOF, rock=rock, omega0=7.0, t_end=40.0, inputs={"string": {"T_td": 1.1e4}}))
    w = steady["omega_bit"]
    assert abs(w[-1] - w_eq) < 0.2 * abs(w[0] - w_eq), "it approaches the equilibrium"
    tail = w[-5000:]
    assert np.all(np.diff(tail) > 0) and tail[-1] < w_eq, "from below, monotonically, without stick-slip"


def inlined_pendulum(omega: float, t_end: float, h: float = 1e-4):
    """The 2-DOF pendulum driven at omega with the bit law inlined: one inertia J_b on k_t, c_t
    from the top drive, from rest with the string unwound, by RK4."""

    def f(t, y):
        phi, w = y
        return [w, (K_T * (omega * t - phi) + C_T * (omega - w) - bit_torque(w, W_OB)) / J_B]

    n = int(round(t_end / h))
    out = np.empty(n + 1)
    out[0] = 0.0

    def record(i, y):
        out[i] = y[1]

    rk4(f, [0.0, 0.0], h, n, record)
    return np.arange(n + 1) * h, out


def test_chain_through_a_rigid_tool_is_the_pendulum_with_the_bit_law_inlined():
    t_end = 12.0
    t_ref, w_ref = inlined_pendulum(2.0, t_end)
    errors = []
    for h in (1e-3, 5e-4):
        r = ds.run_fmpy(rigid(h=h, t_end=t_end))
        w = r["omega_bit"]
        ref = np.interp(r["time"], t_ref, w_ref)
        errors.append(float(np.max(np.abs(w - ref))))
        assert r["state"].max() == 0, "the rigid tool never activates"
    # With the rock's slopes bound (docs/coupling.md, "The rock's slopes") the bit law is its
    # tangent over each step, taken implicitly: the coupling is second order in the communication
    # step (measured 8.7e-5 and 2.3e-5 rad/s at 1 and 0.5 ms, 0.004 % of the top speed at 1 ms;
    # the law held over the step was first order, 0.008 and 0.004 rad/s).
    assert errors[0] < 0.0005 * 2.0, errors
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.15), errors


def test_libcosim_and_the_python_master_agree():
    case = replace(ds.CASES["pendulum"], t_end=8.0, rock=dict(ds.CASES["pendulum"].rock, omega_eps=EPS))
    a = ds.run_libcosim(case)
    b = ds.run_fmpy(case, "jacobi")
    assert a["state"][1:].max() > 0, "the tool activates in this case"
    for col in ("omega_bit", "omega_top", "stroke", "TOB", "WOB", "T_drive"):
        scale = np.ptp(b[col])
        assert np.max(np.abs(a[col][1:] - b[col][1:])) <= 1e-9 * scale, col


def test_the_activated_tool_converges_with_the_step_when_the_stops_momentum_reaches_the_string():
    # The tool activates at every breakaway and returns with plastic stops, resolved against the
    # string's lowest element (I_t, M_t); the string takes the stops' momentum at once
    # (T_stops_mean) and the rest of T_top_mean through DrillString's correction, and the rock's
    # slopes take the bit law implicitly over each step. The stick-slip measures at 1 ms and 0.5
    # ms agree, and the time activated at 1, 0.5 and 0.25 ms agrees to 0.1 % (with the law held
    # over the step it converged at first order from 2 % away).
    # (Run by the Rust master, which makes the Python master's calls bit for bit: test_couple.py.)
    import subprocess
    import tempfile

    from conftest import ROOT, asst_cli

    def measures(h):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run(asst_cli() + ["couple", str(ROOT / "fmu" / "DrillingSystem.ssp"), "--out", d,
                                         "--t-end", "30", "--h", repr(h), "--no-plots"],
                           check=True, capture_output=True, timeout=600)
            with open(f"{d}/metrics.csv") as f:
                names, values = (line.strip().split(",") for line in f)
            return dict(zip(names, map(float, values)))

    a, b, c = (measures(h) for h in (1e-3, 5e-4, 2.5e-4))
    assert a["time_activated"] > 0.1, a
    # Measured: time activated 0.225185 / 0.225192 / 0.225246 (without the slopes 0.2420 /
    # 0.2321 / 0.2267, and 0.2259 at 0.1 ms).
    for key, tol in (("stick_fraction", 0.002), ("peak_bit_over_top", 0.005)):
        assert abs(a[key] - b[key]) <= tol, (key, a[key], b[key])
    times = [m["time_activated"] for m in (a, b, c)]
    assert max(times) - min(times) <= 1e-3 * c["time_activated"], times
    assert a["TOB_swing"] == pytest.approx(b["TOB_swing"], rel=0.03)


def coupled_measures(h, master, t_end, *sets):
    """asst couple's stick-slip measures (metrics.csv) and the tool's activations of one run of
    fmu/DrillingSystem.ssp."""
    import subprocess
    import tempfile

    from conftest import ROOT, asst_cli

    with tempfile.TemporaryDirectory() as d:
        args = ["couple", str(ROOT / "fmu" / "DrillingSystem.ssp"), "--out", d, "--t-end", repr(t_end),
                "--h", repr(h), "--master", master, "--no-plots"]
        for s in sets:
            args += ["--set", s]
        subprocess.run(asst_cli() + args, check=True, capture_output=True, timeout=900)
        with open(f"{d}/metrics.csv") as f:
            names, values = (line.strip().split(",") for line in f)
        m = dict(zip(names, map(float, values)))
        with open(f"{d}/coupled.csv") as f:
            column = next(f).strip().split(",").index("tool.n_activations")
            for line in f:
                last = line
        m["activations"] = float(last.split(",")[column])
        return m


@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
@pytest.mark.parametrize("eps", [0.05, 0.01])
def test_with_the_rocks_slopes_a_sharp_bit_law_converges_at_1_ms(master, eps):
    # The rock's slopes bound (docs/coupling.md, "The rock's slopes"): the bit law is taken as its
    # linear law about the bit's motion over each step, implicitly in the tool and, while the tool
    # is one body, in the string. The stick fraction and the peak bit speed at 1 ms are those of
    # 0.1 ms to 1 %, under both masters, for the case's omega_eps and a five times sharper one
    # (without the slopes Jacobi at 0.01 rad/s is 2.8 % off the stick fraction over 60 s). The
    # activations do not converge yet with a sharp law (docs/coupling.md): not checked here.
    a, b = (coupled_measures(h, master, 20.0, f"rock.omega_eps={eps}") for h in (1e-3, 1e-4))
    assert b["activations"] > 5 and b["time_activated"] > 0.05, b
    for key in ("stick_fraction", "peak_bit_over_top"):
        assert abs(a[key] - b[key]) <= 0.01 * abs(b[key]), (key, a[key], b[key])


def test_omsimulators_master_with_input_extrapolation_runs_the_activated_tool():
    """OMSimulator's fixed-step master with `--inputExtrapolation=true` (the replica of
    python/drilling_system.py, which docs/importers.md shows equal to OMSimulator's own run bit for
    bit): every output's derivative read and set on the input it feeds, every step predicted from
    saved FMU states. Through the tool's activations and returns no FMU refuses a derivative (an
    FMI error raises), and the tool is activated as long as under the Gauss-Seidel master with
    derivatives: 4 s, measured 0.2214 against 0.2222 of the time (the tolerance of the
    convergence test above)."""
    case = replace(ds.CASES["pendulum"], t_end=4.0)
    a = ds.run_fmpy(case, "gauss-seidel-extrapolation")
    b = ds.run_fmpy(case, "gauss-seidel")
    assert a["state"].max() > 0 and np.all(np.isfinite(a["T_top"]))
    assert abs(np.mean(a["state"] != 0) - np.mean(b["state"] != 0)) <= 0.005
