"""An independent oracle of the paper's model: what the tests check ASST.fmu against.

Everything here is written in Python from the paper (and the parameter names of the agreed FMI interface), not from the
Rust code, and shares no code with it: the Table 2 parameters, the loading of Section 4 with its
exact derivatives, the scenarios of Figures 7 to 9 and the derived constants of Eqs (1), (4), (8),
(9) and (13) are recomputed here, so that the tests that use them (and python/asst_accuracy.py's
error bounds, built on them) check the FMU and the model library against a second, independent
reading of the paper. Keep it so: nothing here may call the FMU, the `asst` command line or a
module that does; the FMPy host that runs these scenarios through the FMU is python/asst_fmu.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

TABLE2 = dict(M_b=1.11e4, I_b=60.8, K_b=9.5e5, D_b=0.0, theta=math.pi / 4, P=1e5, r_s=0.081, mu=0.19, g=9.81)


@dataclass(frozen=True)
class Derived:
    """Eqs (1), (4), (8), (9), (13) of the paper, recomputed from the parameters."""

    alpha: float
    r_i: float
    M_eq: float
    c: float
    k: float
    T_a: float
    omega_n: float
    omega_d: float
    sigma: float

    @staticmethod
    def of(p: dict) -> "Derived":
        alpha = p["r_s"] * math.tan(p["theta"])
        r_i = p["r_s"] * math.tan(p["theta"] - math.atan(p["mu"]))
        m_eq = p["M_b"] * alpha * r_i + p["I_b"]
        c = p["D_b"] * alpha * r_i
        k = p["K_b"] * alpha * r_i
        t_a = r_i * (p["P"] + p["M_b"] * p["g"])
        omega_n = math.sqrt(k / m_eq)
        sigma = c / (2 * m_eq)
        omega_d = math.sqrt(omega_n**2 - sigma**2)
        return Derived(alpha, r_i, m_eq, c, k, t_a, omega_n, omega_d, sigma)


@dataclass(frozen=True)
class Loading:
    """Section 4.1: Phi_t = Omega_t t, U_t = V_t t, W_b = W_0 + W_1 sin(w t), T_b = T_0 + T_1 sin(w t)."""

    Omega_t: float = math.pi
    V_t: float = 0.0
    W_0: float = 8e4
    W_1: float = 1e4
    T_0: float = 8e3
    T_1: float = 1e3
    w: float = 2 * math.pi

    def derivatives(self, t: float) -> dict[str, tuple[float, float, float]]:
        """Value, first and second derivative of each input at t."""
        s, c = math.sin(self.w * t), math.cos(self.w * t)
        w = self.w
        return {
            "Phi_t": (self.Omega_t * t, self.Omega_t, 0.0),
            "U_t": (self.V_t * t, self.V_t, 0.0),
            "W_b": (self.W_0 + self.W_1 * s, self.W_1 * w * c, -self.W_1 * w * w * s),
            "T_b": (self.T_0 + self.T_1 * s, self.T_1 * w * c, -self.T_1 * w * w * s),
        }

    def values(self, t):
        """The four inputs at t (t may be an array)."""
        s = np.sin(self.w * np.asarray(t))
        return {
            "Phi_t": self.Omega_t * np.asarray(t),
            "U_t": self.V_t * np.asarray(t),
            "W_b": self.W_0 + self.W_1 * s,
            "T_b": self.T_0 + self.T_1 * s,
        }

    def forcing(self, t, d: Derived, p: dict):
        """F = T_e - T_a of Eq (11) and (13): r_i M_b U_t'' + I_b Phi_t'' + r_i W_b + T_b - T_a."""
        v = self.values(t)
        return d.r_i * v["W_b"] + v["T_b"] - d.T_a

    def forcing_rate(self, t, d: Derived):
        return (d.r_i * self.W_1 + self.T_1) * self.w * np.cos(self.w * np.asarray(t))


@dataclass(frozen=True)
class Scenario:
    name: str
    params: dict
    loading: Loading = field(default_factory=Loading)
    t_end: float = 5.0


# Section 4 of the paper: Figure 7 is Table 2, Figure 8 varies P, Figure 9 sets K_b = 9.5e6 N/m.
SCENARIOS = {
    "figure7": Scenario("figure7", dict(TABLE2)),
    "figure8a": Scenario("figure8a", dict(TABLE2, P=0.5e5)),
    "figure8b": Scenario("figure8b", dict(TABLE2, P=1e5)),
    "figure8c": Scenario("figure8c", dict(TABLE2, P=1.25e5)),
    "figure9": Scenario("figure9", dict(TABLE2, K_b=9.5e6)),
}


def paper_start_values(sc: Scenario) -> dict:
    """Table 2 parameters of the scenario, and the top velocities the loading starts with."""
    return dict(sc.params, omega_t_start=sc.loading.Omega_t, v_t_start=sc.loading.V_t)


def scenario_with(sc: Scenario, **params) -> Scenario:
    return replace(sc, params=dict(sc.params, **params))
