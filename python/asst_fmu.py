"""A small FMI 2.0 co-simulation host for ASST.fmu, on top of FMPy's FMU2Slave.

Everything here is written from the paper and the agreed FMI interface, not from the Rust
code: the Table 2 parameters, the loading of Section 4 with its exact derivatives, and the
derived constants of Eqs (1), (4), (8), (9) and (13) are recomputed in Python, so that the
tests that use them check the FMU against an independent reading of the paper.
"""

from __future__ import annotations

import csv
import math
import pathlib
from dataclasses import dataclass, field, replace

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from unpacked import Unpacked

INPUTS = ("Phi_t", "U_t", "W_b", "T_b")
REAL_OUTPUTS = ("Phi_b", "U_b", "omega_b", "v_b", "dPhi", "dU", "T_e", "T_i", "T_top", "F_top")
INT_OUTPUTS = ("state", "n_activations", "n_turns", "n_returns")
PARAMETERS = ("M_b", "I_b", "K_b", "D_b", "theta", "P", "r_s", "mu", "g", "omega_t_start", "v_t_start")
CALCULATED = ("alpha", "r_i", "M_eq", "T_a")

# State codes of the `state` output (Table 1 of the paper).
NON_ACTIVATED, COMPRESSION, TRANSIENT_EQUILIBRIUM, EXPANSION = 0, 1, 2, 3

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


class Model:
    """An extracted FMU and its model description, shared by the instances made from it. Without
    `unzipdir` it unpacks the FMU into a temporary folder of its own, removed by `close()` or at
    the end of a `with` block (and at the latest when the process exits)."""

    def __init__(self, fmu_path: str | pathlib.Path, unzipdir: str | pathlib.Path | None = None):
        self.path = str(fmu_path)
        self.md = read_model_description(self.path)
        self._unpacked = None if unzipdir is not None else Unpacked([self.path], prefix="asst-")
        self.unzipdir = str(unzipdir) if unzipdir is not None else self._unpacked[0]
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {name: v.valueReference for name, v in self.vars.items()}

    def close(self):
        """Removes the folder it unpacked the FMU into (none when given one); free the instances first."""
        if self._unpacked is not None:
            self._unpacked.close()

    def __enter__(self) -> "Model":
        return self

    def __exit__(self, *exc):
        self.close()

    def instance(self, name: str = "asst", logging: bool = False) -> "Instance":
        return Instance(self, name, logging)


class Instance:
    """One FMU instance with name-based access to the agreed variables."""

    def __init__(self, model: Model, name: str, logging: bool = False):
        self.model = model
        self.vr = model.vr
        self.fmu = FMU2Slave(
            guid=model.md.guid,
            unzipDirectory=model.unzipdir,
            modelIdentifier=model.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(loggingOn=logging)
        self._real_out = [self.vr[n] for n in REAL_OUTPUTS]
        self._int_out = [self.vr[n] for n in INT_OUTPUTS]
        self._inputs = [self.vr[n] for n in INPUTS]

    def start(self, params: dict, t0: float = 0.0, stop: float | None = None, inputs: dict | None = None):
        """setupExperiment, parameters and initial inputs in initialization mode, exit it."""
        self.fmu.setupExperiment(startTime=t0, stopTime=stop)
        self.fmu.enterInitializationMode()
        names = [n for n in params]
        self.fmu.setReal([self.vr[n] for n in names], [float(params[n]) for n in names])
        if inputs is not None:
            self.set_inputs(inputs)
        self.fmu.exitInitializationMode()

    def set_inputs(self, derivs: dict, orders: int = 0):
        """derivs: name -> (value, d1, d2). orders: how many input derivatives to pass (0, 1, 2)."""
        names = [n for n in INPUTS if n in derivs]
        vrs = [self.vr[n] for n in names]
        self.fmu.setReal(vrs, [float(derivs[n][0]) for n in names])
        for order in range(1, orders + 1):
            self.fmu.setRealInputDerivatives(vrs, [order] * len(vrs), [float(derivs[n][order]) for n in names])

    def step(self, t: float, h: float):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def outputs(self) -> dict:
        r = self.fmu.getReal(self._real_out)
        i = self.fmu.getInteger(self._int_out)
        return dict(zip(REAL_OUTPUTS, r)) | dict(zip(INT_OUTPUTS, i))

    def get(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def free(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()


def paper_start_values(sc: Scenario) -> dict:
    """Table 2 parameters of the scenario, and the top velocities the loading starts with."""
    return dict(sc.params, omega_t_start=sc.loading.Omega_t, v_t_start=sc.loading.V_t)


def drive(inst: Instance, sc: Scenario, dt: float, t_end: float | None = None, orders: int = 2, start=True):
    """Runs a scenario through an instance at a fixed communication step.

    orders = 2: at every communication point the inputs get their exact values and first and
    second derivatives (the FMU extrapolates them quadratically over the step); orders = 0: values
    only. Outputs are recorded at t0 and after each step, before the next inputs are set (as
    FMPy's recorder does). Returns a dict of arrays with 'time' and every output.
    """
    t_end = sc.t_end if t_end is None else t_end
    n = int(round(t_end / dt))
    if start:
        inst.start(paper_start_values(sc), 0.0, t_end, sc.loading.derivatives(0.0))
    rows = [inst.outputs()]
    times = [0.0]
    for i in range(n):
        t = i * dt
        inst.set_inputs(sc.loading.derivatives(t), orders)
        inst.step(t, dt)
        times.append((i + 1) * dt)
        rows.append(inst.outputs())
    out = {"time": np.array(times)}
    for k in rows[0]:
        out[k] = np.array([r[k] for r in rows])
    return out


def read_csv(path) -> dict:
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        data = np.array([[float(x) for x in row] for row in reader])
    return {h: data[:, j] for j, h in enumerate(header)}


def write_csv(path, result: dict, columns):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for j in range(len(result["time"])):
            w.writerow([repr(float(result[c][j])) if c not in INT_OUTPUTS else int(result[c][j]) for c in columns])


def scenario_with(sc: Scenario, **params) -> Scenario:
    return replace(sc, params=dict(sc.params, **params))
