"""Error bounds of an FMU run against the exact solution, derived in docs/accuracy.md.

The FMU solves its own input model exactly: over a communication step it sees each input as
the polynomial its master gave it (a value, with or without input derivatives). The only error
of a run against the exact solution of the paper's loading is therefore the response of the
tool to the input error e(t) = (FMU's input model) - (true input). This module bounds it:

1. per input, |e| <= delta over every step (the extrapolation remainder of the input model);
2. through Eq (11), |T_e error| <= dF = r_i dW_b + dT_b (+ I_b dPhi_t'' + r_i M_b dU_t'', zero here);
3. through the linear oscillator of Eq (9) from rest, |dx| <= G dF tau and |dx'| <= G1 dF tau
   over an active phase of length tau, with G = 1 / (M_eq omega_d), G1 = omega_n / (M_eq omega_d),
   the bounds of the impulse response and of its derivative;
4. at an activation (both runs start from rest), at a return (plastic stop: both runs are at rest
   afterwards) and at a reactivation, the errors restart from what the event-time shift explains.
Samples within an event's time-shift window are excluded from comparisons of quantities that
jump there (state, omega_b, T_i): they are reported as `window`.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

from asst_oracle import Derived, Loading, Scenario


def input_error(loading: Loading, h: float, mode: str) -> tuple[float, float]:
    """Bound of |input model - true input| over one step of length h, for W_b and T_b.

    Phi_t and U_t are linear in time: every mode below represents them exactly.
    - "quadratic": value, first and second derivative at the step start (Taylor remainder,
      |f'''| h^3 / 6 with |f'''| <= A w^3);
    - "linear": value and the backward difference slope (v_i - v_{i-1}) / h (FMPy's
      set_input_derivatives=True): |f''| (tau^2 + h tau) / 2 <= A w^2 h^2;
    - "hold": value held over the step (sample and hold): |f'| h <= A w h.
    """
    w = loading.w
    factor = {"quadratic": (w * h) ** 3 / 6, "linear": (w * h) ** 2, "hold": w * h}[mode]
    return loading.W_1 * factor, loading.T_1 * factor


@dataclass
class Bounds:
    dF: float  # bound of the T_e error [N m]
    E_x: np.ndarray  # bound of |dPhi error| at each sample [rad]
    E_v: np.ndarray  # bound of |dPhi_dot error| at each sample [rad/s]
    window: np.ndarray  # samples inside an event-time window (bool)
    windows: list  # (t_lo, t_hi, kind, N inside)
    valid_until: float  # the derivation covers the run up to this time (inf: all of it)
    reason: str  # why it stops there


class BoundInapplicable(AssertionError):
    """An assumption of the derivation does not hold for this run (the bound says nothing)."""


def load_events(path) -> list[dict]:
    with open(path) as f:
        ev = json.load(f)
    for e in ev:
        e["kind"] = str(e["kind"]).lower()
    return sorted(ev, key=lambda e: e["t"])


def _crossing(f, t0: float, direction: float, level: float, limit: float, step: float = 1e-5) -> float:
    """First t from t0 in `direction` where |f(t)| > level, to 1e-13 s; `limit` if none within it."""
    t = t0
    while abs(t - t0) < limit:
        t1 = t + direction * step
        if abs(float(f(t1))) > level:
            a, b = t, t1
            while abs(b - a) > 1e-13:
                m = 0.5 * (a + b)
                if abs(float(f(m))) > level:
                    b = m
                else:
                    a = m
            return b
        t = t1
    return t0 + direction * limit


class _Walk:
    """Walks the exact events in time order and builds the bound of docs/accuracy.md, section 3."""

    def __init__(self, sc: Scenario, h: float, mode: str, times: np.ndarray, dphi):
        p = sc.params
        self.d = d = Derived.of(p)
        loading = sc.loading
        dW, dT = input_error(loading, h, mode)
        self.dF = d.r_i * dW + dT
        self.w_n = d.omega_n
        # dN/dt <= |dF| / (M_eq omega_n) for the energy norm N = sqrt(dx^2 + (dx'/omega_n)^2).
        self.growth = self.dF / (d.M_eq * d.omega_n)
        B = d.r_i * loading.W_1 + loading.T_1
        self.Fmax = abs(float(loading.forcing(0.0, d, p))) + B  # F = C + B sin(w t)
        self.dFmax = B * loading.w  # >= |F'|
        self.F = lambda t: loading.forcing(t, d, p)
        self.times, self.dphi = times, dphi
        self.t_end = float(times[-1])
        self.phases = []  # (t0, t1, N0): active, N(t) = N0 + growth (t - t0)
        self.windows = []  # (lo, hi, kind, N inside)
        self.rests = []  # (t0, t1): both runs certainly at rest
        self.phase = None  # (t0, N0)
        self.rest_from = 0.0
        self.pending = None  # the last return: (t_r, lo, hi, N_r, v_r, linear)
        self.events = []

    def N_at(self, t):
        t0, n0 = self.phase
        return n0 + self.growth * (t - t0)

    def check_rest(self, r0, r1):
        """Both runs rest only where the perturbed forcing stays below T_a: F < -dF."""
        ts = np.arange(r0, min(r1, self.t_end), 1e-5)
        if len(ts) and float(np.max(self.F(ts))) > -self.dF:
            raise BoundInapplicable(f"rest from {r0:.6f} s: F comes within dF of T_a")

    def activation(self, t, e):
        d, dF, F = self.d, self.dF, self.F
        if self.phase is not None:
            raise BoundInapplicable(f"activation at {t} while active")
        if t == 0.0 and float(F(0.0)) > dF:
            lo = hi = 0.0  # both runs activate at once at the start
        else:
            lo = _crossing(F, t, -1.0, dF, 0.05)
            hi = _crossing(F, t, +1.0, dF, 0.05)
            if hi - lo >= 0.1 - 1e-9:
                raise BoundInapplicable(f"activation at {t}: |F| <= dF over 0.1 s")
        self.check_rest(self.rest_from, lo)
        self.rests.append((self.rest_from, lo))
        w = hi - lo
        # The early run has moved from rest under |F~| <= 2 dF for at most w.
        N0 = 2 * dF * w**2 / (2 * d.M_eq) + 2 * dF * w / (d.M_eq * self.w_n)
        if w > 0:
            self.windows.append((lo, hi, "activation", N0))
        self.phase = (hi, N0)

    def turn(self, t, e):
        if self.phase is None:
            raise BoundInapplicable(f"turn at {t} while at rest")

    def ret(self, t, e, reactivates):
        d, dF, F, w_n = self.d, self.dF, self.F, self.w_n
        if self.phase is None:
            raise BoundInapplicable(f"return at {t} while at rest")
        v_r = abs(float(e["dPhi_dot"]))
        N_r = self.N_at(t)
        dt = 2 * N_r / v_r if v_r > 0 else math.inf
        # |x''| over the window, from Eq (9) with |x| <= v_r dt + N_r and |x'| <= 2 v_r.
        a_r = (abs(float(F(t))) + self.dFmax * dt + d.k * (v_r * dt + N_r) + d.c * 2 * v_r) / d.M_eq
        linear = a_r * dt < v_r / 2 and w_n * N_r < v_r / 2
        if linear:
            lo, hi = t - dt, t + dt
        else:
            # Where the exact deflection is within 2 N of the stop, around t_r.
            if self.dphi is None:
                raise BoundInapplicable(f"return at {t}: too slow to linearize and no deflection given")
            times = self.times
            near = self.dphi <= 2 * N_r
            j = min(int(np.searchsorted(times, t)), len(times) - 1)
            a = j
            while a > 0 and near[a - 1]:
                a -= 1
            lo = times[max(a - 1, 0)]
            hi = t
        self.phases.append((self.phase[0], lo, self.phase[1]))
        self.phase = None
        self.pending = (t, lo, hi, N_r, v_r, linear)
        if not reactivates:
            if linear:
                # One run may still approach the stop from below N_r, the other rests.
                self.windows.append((lo, hi, "return", N_r + self.growth * (hi - lo)))
            else:
                # The late run (|x~| <= N_r, |x~'| <= v_r + omega_n N_r at t_r) swings about a static
                # deflection below 0 (F~ < 0, checked) and stops within one period; until then
                # x~ <= x~(t_r) + |x~'(t_r)| / omega_n + 2 (drift of F / k over the period).
                period = 2 * math.pi / w_n
                hi = t + period
                N_win = 2 * N_r + v_r / w_n + 2 * self.dFmax * period / d.k + self.growth * (hi - lo)
                self.windows.append((lo, hi, "return", N_win))
            self.rest_from = lo

    def reactivation(self, t, e):
        d, dF, w_n = self.d, self.dF, self.w_n
        if self.pending is None or self.phase is not None:
            raise BoundInapplicable(f"reactivation at {t} without a return")
        t_r, lo, hi, N_r, v_r, linear = self.pending
        if linear:
            w = hi - lo
            Fr = abs(float(self.F(t_r))) + dF + self.dFmax * w
            # Both runs restart from rest at most w apart: the early one is ahead by the response
            # to |F~| <= Fr over w.
            N0 = Fr * w**2 / (2 * d.M_eq) + Fr * w / (d.M_eq * w_n)
            N_win = N_r + self.growth * w + N0
        else:
            # Both runs remain solutions of the linear Eq (9) except at their stops, where each
            # loses its speed (at most v_r + |x''| w + omega_n N_r): N jumps by at most 2 jump / omega_n.
            hi = t + (t - lo)
            w = hi - lo
            jump = v_r + (self.Fmax + dF) / d.M_eq * w + w_n * N_r
            N0 = N_r + self.growth * w + 2 * jump / w_n
            N_win = N0
        self.windows.append((lo, hi, "return", N_win))
        self.phase = (hi, N0)


def bounds(sc: Scenario, h: float, mode: str, events: list[dict], times: np.ndarray,
           dphi: np.ndarray | None = None, strict: bool = True) -> Bounds:
    """E_x, E_v at each sample time and the event windows (docs/accuracy.md, section 3).

    dphi, the exact deflection at `times`, sizes the windows of returns too slow to linearize.
    With strict=False, a run where an assumption of the derivation fails at some event is
    bounded up to the event before it (valid_until) instead of raising BoundInapplicable.
    """
    wk = _Walk(sc, h, mode, times, dphi)
    valid_until, reason = math.inf, ""
    last = 0.0
    for i, e in enumerate(events):
        t, kind = float(e["t"]), e["kind"]
        try:
            if kind == "activation":
                wk.activation(t, e)
            elif kind == "turn":
                wk.turn(t, e)
            elif kind == "return":
                nxt = events[i + 1] if i + 1 < len(events) else None
                re = nxt is not None and nxt["kind"] == "reactivation" and abs(float(nxt["t"]) - t) <= 1e-9
                wk.ret(t, e, re)
            elif kind == "reactivation":
                wk.reactivation(t, e)
            else:
                raise ValueError(f"unknown event kind {kind}")
        except BoundInapplicable as ex:
            if strict:
                raise
            valid_until, reason = last, str(ex)
            break
        last = t
    else:
        try:
            if wk.phase is not None:
                wk.phases.append((wk.phase[0], math.inf, wk.phase[1]))
            else:
                wk.check_rest(wk.rest_from, math.inf)
        except BoundInapplicable as ex:
            if strict:
                raise
            valid_until, reason = wk.rest_from, str(ex)
    if valid_until < math.inf and wk.phase is not None:
        wk.phases.append((wk.phase[0], math.inf, wk.phase[1]))

    N = np.zeros_like(times)
    for t0, t1, n0 in wk.phases:
        m = (times >= t0) & (times <= t1)
        N[m] = np.maximum(N[m], n0 + wk.growth * (times[m] - t0))
    win = np.zeros(times.shape, bool)
    for lo, hi, kind, n_in in wk.windows:
        m = (times >= lo) & (times <= hi)
        win |= m
        N[m] = np.maximum(N[m], n_in)
    return Bounds(wk.dF, N, wk.w_n * N, win, wk.windows, valid_until, reason)
