"""The bit's Stribeck friction under a weight on bit: the one Python copy of the bit-rock law.

    T_b = c_b w + W_b R_b mu_b(|w|) tanh(w / eps),  mu_b(a) = mu_c + (mu_s - mu_c) exp(-gamma a / v_f)

the law of Navarro-Lopez & Cortes (2007) with the set-valued sign regularised over eps at zero
speed. BitRock.fmu's law 0 is this law (crates/bitrock-model/src/karnopp.rs); this copy is written
in Python from the paper and shares no code with the Rust one, so that where it is used as a
second method (tests/python/test_coupling.py, against BitRock.fmu) it checks the Rust law instead
of repeating it. python/closed_loop.py takes its rock from it too.

A float argument is computed with `math` (a master's step calls it once per step), an array with
numpy.
"""

from __future__ import annotations

import math

import numpy as np


def mu(w, mu_c: float, mu_s: float, gamma: float, v_f: float):
    """mu_b(|w|) = mu_c + (mu_s - mu_c) exp(-gamma |w| / v_f): the Stribeck decay from static to Coulomb."""
    if isinstance(w, (int, float)):
        return mu_c + (mu_s - mu_c) * math.exp(-gamma * abs(w) / v_f)
    return mu_c + (mu_s - mu_c) * np.exp(-gamma * np.abs(w) / v_f)


def torque(w, W, r_b: float, mu_c: float, mu_s: float, gamma: float, v_f: float, eps: float, c_b: float = 0.0):
    """T_b = c_b w + W R_b mu_b(|w|) tanh(w / eps) [N m] at the bit speed w [rad/s] under the
    weight on bit W [N]."""
    tanh = math.tanh if isinstance(w, (int, float)) else np.tanh
    return c_b * w + W * r_b * mu(w, mu_c, mu_s, gamma, v_f) * tanh(w / eps)
