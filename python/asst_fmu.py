"""The FMPy host of ASST.fmu: a small FMI 2.0 co-simulation host on top of FMPy's FMU2Slave.

`Model` unpacks the FMU once, `Instance` gives name-based access to the agreed variables, `drive`
runs a scenario of the paper (python/asst_oracle.py, the independent oracle) through an instance
at a fixed communication step with the inputs' exact derivatives. The tests and the tools that run
the ASST through FMPy (run_scenario, closed_loop, bench_worst_step) use this host.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

from asst_oracle import Scenario, paper_start_values
from unpacked import Unpacked

INPUTS = ("Phi_t", "U_t", "W_b", "T_b")
REAL_OUTPUTS = ("Phi_b", "U_b", "omega_b", "v_b", "dPhi", "dU", "T_e", "T_i", "T_top", "F_top")
INT_OUTPUTS = ("state", "n_activations", "n_turns", "n_returns")
PARAMETERS = ("M_b", "I_b", "K_b", "D_b", "theta", "P", "r_s", "mu", "g", "omega_t_start", "v_t_start")
CALCULATED = ("alpha", "r_i", "M_eq", "T_a")

# State codes of the `state` output (Table 1 of the paper).
NON_ACTIVATED, COMPRESSION, TRANSIENT_EQUILIBRIUM, EXPANSION = 0, 1, 2, 3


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
