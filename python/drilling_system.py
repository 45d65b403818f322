"""The coupled drilling system: top drive -> DrillString.fmu -> ASST.fmu -> BitRock.fmu.

The system is declared once here (components, connections, the cases' parameters) and run by two
masters:

* `run_fmpy`: a master of this file over FMPy's FMU2Slave. `scheme="jacobi"` is the fixed-step
  algorithm of libcosim (every FMU steps from the inputs it was given at the last communication
  point, then all outputs are passed on, values only), so that the two masters can be compared;
  `scheme="gauss-seidel"` passes the string's end to the tool with its velocity and acceleration
  as input derivatives, then the bit's motion to the rock, the rock's loads to the tool and the
  tool's split loads (T_top0, F_top0, J) to the string, at every communication point, before any
  FMU steps. `"gauss-seidel-values"` and `"gauss-seidel-extrapolation"` are OMSimulator's
  fixed-step master without and with `--inputExtrapolation=true`: the same order, every output
  passed on as read, without or with its order-1 derivative; with it, each step is predicted
  first from saved FMU states and the inputs' divided differences over the prediction are their
  derivatives over the step (docs/importers.md).
* `run_libcosim`: libcosim (libcosimpy) loading fmu/DrillingSystem.ssp, which `python/ssp.py`
  writes from the same declarations.

Both start from the same consistent initial state (`initial_values`): the whole string turning
at omega0 (default 0: from rest, the bit stuck) and wound up to carry the bit's torque at that
speed, the rock's loads those of the bit at its start, while the top drive turns at omega_td
from t = 0. The tool starts at rest (non-activated).

Run `python python/drilling_system.py --help`; the README's coupled-system command runs both
masters on the 2-DOF string and writes CSV and plots under out/drilling/.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import math
import pathlib
import sys
import time
from dataclasses import dataclass, field, replace

import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

import fmi3_slave
import unpacked

ROOT = pathlib.Path(__file__).resolve().parents[1]

# The components and their FMUs (fmu/ of the repository; resources/ of the SSP).
COMPONENTS = {"string": "DrillString.fmu", "tool": "ASST.fmu", "rock": "BitRock.fmu"}

# The rock's slopes, BitRock's outputs and ASST's inputs of the same names: the partial
# derivatives of W_b and T_b with respect to the bit's angle, speed, axial position and velocity.
# Each linear law travels with the motion it is about, so that a master that passes a value a
# step late (Jacobi) moves it to the receiver's motion instead of holding it.
ROCK_SLOPES = [f"d{load}_d{var}" for load in ("W_b", "T_b") for var in ("Phi", "omega", "U", "v")]
# The bit's motion the rock's loads and slopes are of: BitRock's outputs and ASST's inputs.
ROCK_POINT = [(f"{q}_eval", f"{q}_b_rock") for q in ("Phi", "omega", "U", "v")]
# The tool's interface damping and stiffness and the share of its means they carried, ASST's
# outputs and DrillString's inputs of the same names.
INTERFACE = [f"{m}_{ij}" for m in ("C", "K") for ij in ("tt", "tu", "ut", "uu")] + ["T_slopes_mean", "F_slopes_mean"]
# The tool's top motion its split loads are of: ASST's outputs and DrillString's inputs.
TOOL_TOP = [(f"{q}_top", f"{q}_tool") for q in ("Phi", "omega", "U", "v")]

# (from component, output, to component, input): the string's end is the tool's top, the tool
# passes its loads up in split form (and their means over the last step, which make the momentum
# exchanged exact), the bit's motion goes to the rock and its loads come back.
CONNECTIONS = [
    ("string", "Phi_end", "tool", "Phi_t"),
    ("string", "U_end", "tool", "U_t"),
    ("tool", "T_top0", "string", "T_top0"),
    ("tool", "F_top0", "string", "F_top0"),
    ("tool", "J_tt", "string", "J_tt"),
    ("tool", "J_tu", "string", "J_tu"),
    ("tool", "J_ut", "string", "J_ut"),
    ("tool", "J_uu", "string", "J_uu"),
    ("tool", "T_top_mean", "string", "T_top_mean"),
    ("tool", "F_top_mean", "string", "F_top_mean"),
    ("tool", "T_stops_mean", "string", "T_stops_mean"),
    ("tool", "F_stops_mean", "string", "F_stops_mean"),
    ("tool", "Phi_b", "rock", "Phi_bit"),
    ("tool", "omega_b", "rock", "omega_bit"),
    ("tool", "U_b", "rock", "U_bit"),
    ("tool", "v_b", "rock", "v_bit"),
    ("rock", "W_b", "tool", "W_b"),
    ("rock", "T_b", "tool", "T_b"),
    # The rock's slopes: its loads as a linear law about the bit's motion (and that motion),
    # which the tool integrates over the step with its relative motion; while the tool moves as
    # one body it passes them up as its interface damping and stiffness (about its top's motion),
    # which the string takes implicitly, and says which share of its means they carried
    # (docs/coupling.md, "The rock's slopes").
    *[("rock", name, "tool", name) for name in ROCK_SLOPES],
    *[("rock", out, "tool", inp) for out, inp in ROCK_POINT],
    *[("tool", name, "string", name) for name in INTERFACE],
    *[("tool", out, "string", inp) for out, inp in TOOL_TOP],
]

# Outputs that are time derivatives of other outputs of the same component: (component, output,
# derivative of). A Gauss-Seidel master passes them along a connection of the output they derive
# into an FMU that takes input derivatives: the string's end with its velocity and acceleration
# to the tool's top. The SSP carries them as a vendor annotation (python/ssp.py), which
# `asst couple` reads.
DERIVATIVES = [
    ("string", "omega_end", "Phi_end"),
    ("string", "alpha_end", "omega_end"),
    ("string", "v_end", "U_end"),
    ("string", "a_end", "v_end"),
]

# The ASST's BHA below the tool (Table 2): the pendulum's J_b is the string's lowest element and
# the tool's I_b together, so that the chain has the inertia of the published pendulum.
I_B = 60.8


@dataclass(frozen=True)
class Case:
    """One coupled system: the parameters of each component and the top drive's speed."""

    name: str
    string: dict
    tool: dict
    rock: dict
    omega_td: float = 2.0  # top-drive speed [rad/s]
    omega0: float = 0.0  # speed of the whole string at the start: 0, from rest with the bit stuck
    t_end: float = 60.0
    h: float = 1e-3
    # Inputs held at a value by the case, by component (the top-drive torque in torque mode).
    inputs: dict = field(default_factory=dict)


# The 2-DOF pendulum of Navarro-Lopez & Suarez (speed-driven, top_mode 0) over the Karnopp bit at
# W_ob = 50 kN with a stiff rock under it; the hook holds the string still (v_hook = 0). The bit
# friction is regularized over omega_eps = 0.05 rad/s: twice the smallest value for which the
# explicit loop is free of chatter at h = 1 ms (docs/coupling.md).
PENDULUM = dict(model=0, top_mode=0, hook_mode=0, J_b=471.9698 - I_B)
KARNOPP = dict(law=0, W_ob=5e4, k_rock=5e7, c_rock=1e5, rop=0.0, omega_eps=0.05)
# The tool with a pre-load that lets it activate during the bit's breakaway: T_a = r_i (P + M_b g)
# = 8.2 kN m lies between the sliding torque T_e (about 7.1 kN m at 2 rad/s) and the breakaway
# torque (8.98 kN m at mu_sb), see docs/coupling.md. The rigid baseline: a pre-load it never beats.
TOOL = dict(P=4e4)
# 1000 m of 5 in drill pipe above 200 m of collars in 20 elements (the DrillString defaults of model 2).
DISTRIBUTED = dict(model=2, top_mode=0, hook_mode=0, N=20)
RIGID = dict(P=1e9)

CASES = {
    "pendulum": Case("pendulum", PENDULUM, TOOL, KARNOPP),
    "pendulum-rigid": Case("pendulum-rigid", PENDULUM, RIGID, KARNOPP),
    # The distributed string's lowest element (a third of 200 m of collars at N = 20) is light: the
    # explicit loop needs h = 0.25 ms to converge (docs/coupling.md).
    "distributed": Case("distributed", DISTRIBUTED, TOOL, KARNOPP, h=2.5e-4),
    "distributed-rigid": Case("distributed-rigid", DISTRIBUTED, RIGID, KARNOPP, h=2.5e-4),
}

# The order in which OMSimulator (acb56d9) passes the connections on, from its dependency graph
# (a topological order of ModelStructure's direct dependencies; read from a build that prints it):
# the outputs without dependencies first, then the string's end to the tool, which moves the bit,
# whose motion moves the rock's loads, which move the tool's split loads. With values only any
# topological order passes the same values; an output's derivative may depend on input
# derivatives set before it is read (omega_b's on the stated motion of the top), so with
# derivatives the order is OMSimulator's own.
# The connections of the rock's slopes and the tool's interface (not in the build that printed the
# order) are placed as its rule places them: the slopes' shares of the means, without
# dependencies, with the other means; the rock's slopes, which depend on the bit's motion as T_b
# does, after the loads; the interface damping and stiffness, which depend on the slopes, with
# the split loads.
OMSIMULATOR_ORDER = [
    ("tool", "v_b"), ("tool", "omega_b"), ("tool", "v_top"), ("tool", "omega_top"), ("tool", "F_slopes_mean"),
    ("tool", "T_slopes_mean"), ("tool", "F_stops_mean"), ("tool", "T_stops_mean"), ("tool", "F_top_mean"),
    ("tool", "T_top_mean"), ("string", "U_end"), ("string", "Phi_end"), ("tool", "U_top"), ("tool", "Phi_top"),
    ("tool", "U_b"), ("tool", "Phi_b"), ("rock", "v_eval"), ("rock", "omega_eval"), ("rock", "U_eval"),
    ("rock", "Phi_eval"), ("rock", "T_b"), ("rock", "W_b"), *[("rock", name) for name in reversed(ROCK_SLOPES)],
    ("tool", "J_uu"), ("tool", "J_ut"), ("tool", "J_tu"), ("tool", "J_tt"),
    *[("tool", name) for name in reversed(INTERFACE[:8])],
    ("tool", "F_top0"), ("tool", "T_top0"),
]

INTEGER_PARAMETERS = {"model", "top_mode", "hook_mode", "N", "law", "n_blades", "state"}

# What a run records at each communication point: (component, variable, column).
RECORD = [
    ("string", "omega_drive", "omega_td"),
    ("string", "T_drive", "T_drive"),
    ("string", "omega_end", "omega_top"),
    ("tool", "omega_b", "omega_bit"),
    ("tool", "dU", "stroke"),
    ("tool", "state", "state"),
    ("tool", "T_top", "T_top"),
    ("rock", "W_b", "WOB"),
    ("rock", "T_b", "TOB"),
]


class Unpacked:
    """The FMUs of COMPONENTS, unpacked once into one temporary folder (removed at the end of the
    `with` block, also when a run fails or is interrupted) and read: `files[c]` is (model
    description, folder) of component c. The masters' instances are made from it."""

    def __init__(self, fmu_dir: pathlib.Path):
        paths = [fmu_dir / f for f in COMPONENTS.values()]
        self.mds = [read_model_description(str(f)) for f in paths]
        self.files = unpacked.Unpacked(paths, prefix="drilling-system-")

    def __getitem__(self, comp: str):
        k = list(COMPONENTS).index(comp)
        return self.mds[k], self.files[k]

    def __enter__(self) -> "Unpacked":
        return self

    def __exit__(self, *exc):
        self.files.close()


# The types of Real and Integer variables in FMI 2.0 and FMI 3.0.
REAL, INTEGER = ("Real", "Float64"), ("Integer", "Int32")


class Component:
    """One FMU instance with name-based access, made from an unpacked FMU (model description,
    folder), FMI 2.0 or FMI 3.0."""

    def __init__(self, unpacked_fmu, name: str):
        self.md, self.unzip = unpacked_fmu
        self.vars = {v.name: v for v in self.md.modelVariables}
        # The FMI 3.0 FMUs of fmu/fmi3 behind FMU2Slave's calls (python/fmi3_slave.py).
        self.fmu = fmi3_slave.slave(self.md, self.unzip, name, FMU2Slave)
        self.fmu.instantiate()

    def vr(self, name: str) -> int:
        return self.vars[name].valueReference

    def set(self, values: dict):
        reals = [(self.vr(n), float(v)) for n, v in values.items() if self.vars[n].type in REAL]
        ints = [(self.vr(n), int(v)) for n, v in values.items() if self.vars[n].type in INTEGER]
        if reals:
            self.fmu.setReal([r for r, _ in reals], [v for _, v in reals])
        if ints:
            self.fmu.setInteger([r for r, _ in ints], [v for _, v in ints])

    def get(self, names) -> list:
        out = []
        for n in names:
            v = self.vars[n]
            out.append(self.fmu.getInteger([v.valueReference])[0] if v.type in INTEGER
                       else self.fmu.getReal([v.valueReference])[0])
        return out

    def free(self):
        try:
            self.fmu.terminate()
        finally:
            self.fmu.freeInstance()


@contextlib.contextmanager
def instances(files: Unpacked):
    """An instance of every component, {component: Component}, all freed at the end of the block:
    terminated and freed, or, when the block fails or is interrupted, freed only (an instance left
    in initialization mode or in the error state refuses fmi2Terminate, which would hide why)."""
    comps = {}
    try:
        for c in COMPONENTS:
            comps[c] = Component(files[c], c)
        yield comps
    except BaseException:
        for comp in comps.values():
            comp.fmu.freeInstance()
        raise
    with contextlib.ExitStack() as stack:
        for comp in comps.values():
            stack.callback(comp.free)


def start_parameters(case: Case) -> dict:
    """The parameters each component gets, the top drive's speed included."""
    return {
        "string": dict(case.string, omega0=case.omega0),
        "tool": dict(case.tool, omega_t_start=case.omega0),
        "rock": dict(case.rock),
    }


# Passes over the connections in initialization mode before the start is declared inconsistent.
START_PASSES = 100


def initial_values(case: Case, fmu_dir: pathlib.Path = ROOT / "fmu", files: Unpacked | None = None) -> dict:
    """The parameters and the consistent initial inputs of every component: the fixed point of the
    connections at the start, found in initialization mode by passing them in their order until a
    pass changes nothing (a few passes: the loads do not depend on the angles at the start), as
    the master of `asst couple` (crates/cosim) does. With `files`, the FMUs it unpacked."""
    if files is None:
        with Unpacked(fmu_dir) as files:
            return initial_values(case, fmu_dir, files)
    params = start_parameters(case)
    with instances(files) as comps:
        inputs = {"string": {"omega_td": case.omega_td}, "tool": {}, "rock": {"omega_bit": case.omega0}}
        for c, values in case.inputs.items():
            inputs[c].update(values)
        for c, comp in comps.items():
            comp.fmu.setupExperiment(startTime=0.0)
            comp.fmu.enterInitializationMode()
            comp.set(params[c])
            comp.set(inputs[c])
        # The tool's stops resolve their impacts against the string's lowest element (unless the
        # case says otherwise): its inertia and mass are the tool's I_t and M_t.
        for top, low in (("I_t", "I_low"), ("M_t", "M_low")):
            if top not in params["tool"]:
                params["tool"][top] = comps["string"].get([low])[0]
                comps["tool"].set({top: params["tool"][top]})
        last = None
        for _ in range(START_PASSES):
            now = []
            for src, out, dst, inp in CONNECTIONS:
                value = comps[src].get([out])[0]
                inputs[dst][inp] = value
                comps[dst].set({inp: value})
                now.append(value)
            if now == last:
                break
            last = now
        else:
            raise RuntimeError(f"no consistent start after {START_PASSES} passes in initialization mode")
        for comp in comps.values():
            comp.fmu.exitInitializationMode()
        return {c: dict(params[c], **inputs[c]) for c in COMPONENTS}


def run_fmpy(case: Case, scheme: str = "gauss-seidel", fmu_dir: pathlib.Path = ROOT / "fmu", progress=None) -> dict:
    """One run with this file's master; returns arrays over the communication points. The FMUs are
    unpacked once for the run and removed after it, also when it fails or is interrupted.
    `progress(k)`, if given, is told each communication point k reached."""
    with Unpacked(fmu_dir) as files:
        return master(case, scheme, files, initial_values(case, fmu_dir, files), progress)


def master(case: Case, scheme: str, files: Unpacked, start: dict, progress=None) -> dict:
    """The master of `run_fmpy` on the unpacked FMUs, from the initial values `start`."""
    n = int(round(case.t_end / case.h))
    rec = {col: np.empty(n + 1) for _, _, col in RECORD}
    rec["time"] = np.arange(n + 1) * case.h
    with instances(files) as comps:
        for c, comp in comps.items():
            comp.fmu.setupExperiment(startTime=0.0, stopTime=case.t_end)
            comp.fmu.enterInitializationMode()
            comp.set(start[c])
            comp.fmu.exitInitializationMode()
        string, tool = comps["string"], comps["tool"]

        def record(k):
            for src, var, col in RECORD:
                rec[col][k] = comps[src].get([var])[0]

        top = [tool.vr("Phi_t"), tool.vr("U_t")]

        def pass_on(connection, derivatives: bool):
            src, out, dst, inp = connection
            comps[dst].set({inp: comps[src].get([out])[0]})
            if derivatives:
                d = comps[src].fmu.getRealOutputDerivatives([comps[src].vr(out)], [1])
                comps[dst].fmu.setRealInputDerivatives([comps[dst].vr(inp)], [1], d)

        by_output = {(src, out): (src, out, dst, inp) for src, out, dst, inp in CONNECTIONS}
        in_order = [by_output[o] for o in OMSIMULATOR_ORDER]

        # OMSimulator keeps its time as a sum of steps and steps by the difference of two sums
        # (the FMUs keep t0 + k h, within their tolerance of it); its predictor divides by it.
        summed = scheme.startswith("gauss-seidel-")
        t_sum = 0.0
        for k in range(n + 1):
            if progress is not None:
                progress(k)
            t, h = (t_sum, (t_sum + case.h) - t_sum) if summed else (k * case.h, case.h)
            t_sum += case.h
            if scheme == "gauss-seidel":
                # The stops' impulses of the last step first: the string's end takes them at
                # once (its speeds jump as the tool's top did), and its motion then goes to the
                # tool with its velocity and acceleration.
                for src, out, dst, inp in CONNECTIONS:
                    if out in ("T_stops_mean", "F_stops_mean"):
                        comps[dst].set({inp: comps[src].get([out])[0]})
                phi, w, alpha, u, v, a = string.get(["Phi_end", "omega_end", "alpha_end", "U_end", "v_end", "a_end"])
                tool.set({"Phi_t": phi, "U_t": u})
                tool.fmu.setRealInputDerivatives(top, [1, 1], [w, v])
                tool.fmu.setRealInputDerivatives(top, [2, 2], [alpha, a])
                # Then the bit's motion to the rock, its loads to the tool, the tool's loads up.
                for pair in (("tool", "rock"), ("rock", "tool"), ("tool", "string")):
                    for connection in CONNECTIONS:
                        if connection[0::2] == pair and connection[1] not in ("T_stops_mean", "F_stops_mean"):
                            pass_on(connection, False)
                record(k)
            elif scheme in ("gauss-seidel-values", "gauss-seidel-extrapolation"):
                # OMSimulator's fixed-step master: the connections in the order of their
                # dependencies, each output passed on as read, without or with its derivative.
                for connection in in_order:
                    pass_on(connection, scheme == "gauss-seidel-extrapolation")
                record(k)
            elif k == 0:
                record(0)
            if k == n:
                break
            if scheme == "gauss-seidel-extrapolation":
                # OMSimulator's predictor: a step from saved states, the inputs it leads to, the
                # states restored and each input's derivative set to its divided difference.
                inputs = [(comps[dst], comps[dst].vr(inp)) for _, _, dst, inp in in_order]
                saved = {c: comp.fmu.getFMUstate() for c, comp in comps.items()}
                before = [comp.fmu.getReal([vr])[0] for comp, vr in inputs]
                for comp in comps.values():
                    comp.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                for connection in in_order:
                    pass_on(connection, True)
                after = [comp.fmu.getReal([vr])[0] for comp, vr in inputs]
                for c, comp in comps.items():
                    comp.fmu.setFMUstate(saved[c])
                    comp.fmu.freeFMUstate(saved[c])
                for (comp, vr), a, b in zip(inputs, after, before):
                    comp.fmu.setRealInputDerivatives([vr], [1], [(a - b) / h])
            for comp in comps.values():
                comp.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            if scheme == "jacobi":
                # As libcosim: the outputs are read (and observed) after the step, then passed on.
                record(k + 1)
                values = [(dst, inp, comps[src].get([out])[0]) for src, out, dst, inp in CONNECTIONS]
                for dst, inp, value in values:
                    comps[dst].set({inp: value})
    return rec


def run_libcosim(case: Case, ssp: pathlib.Path = ROOT / "fmu" / "DrillingSystem.ssp", progress=None) -> dict:
    """One run of the SSP in libcosim (fixed step), with the case's start values as overrides. The
    recorded variables are read from a time-series observer whose buffer holds every step of the
    run (libcosim's default keeps the last 10 000 only, silently); rec["step"] holds libcosim's own
    step numbers, 1 to n after the n steps."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)

    step_ns = int(round(case.h * 1e9))
    ex = CosimExecution.from_ssp_file(str(ssp), step_size=step_ns)
    idx = {s.name.decode(): s.index for s in ex.slave_infos()}
    variables = {c: {v.name.decode(): v for v in ex.slave_variables(idx[c])} for c in COMPONENTS}
    for c, values in initial_values(case, ssp.parent).items():
        for name, value in values.items():
            v = variables[c][name]
            if name in INTEGER_PARAMETERS:
                ex.integer_initial_value(idx[c], v.reference, int(value))
            else:
                ex.real_initial_value(idx[c], v.reference, float(value))
    n = int(round(case.t_end / case.h))
    # The samples of steps 0 (initialization) to n.
    observer = CosimObserver.create_time_series(buffer_size=n + 1)
    ex.add_observer(observer=observer)
    kinds = {}
    for c, var, col in RECORD:
        kinds[col] = CosimVariableType.INTEGER if var in INTEGER_PARAMETERS else CosimVariableType.REAL
        assert observer.start_time_series(idx[c], variables[c][var].reference, kinds[col]), (c, var)
    # In a hundred parts for `progress(k)` (fixed steps: the same run as one call of n steps).
    k = 0
    while k < n:
        part = min(max(n // 100, 1), n - k)
        assert ex.step(step_count=part), f"libcosim failed within steps {k + 1} to {k + part}"
        k += part
        if progress is not None:
            progress(k)
    rec = {"time": np.arange(n + 1) * case.h, "step": np.full(n + 1, math.nan)}
    for c, var, col in RECORD:
        # Every sample of steps 1 to n (libcosim_samples checks it); step 0's is not read.
        rec["step"][1:], values = libcosim_samples(observer, idx[c], variables[c][var].reference, kinds[col], n)
        rec[col] = np.concatenate([[math.nan], values])
    return rec


def libcosim_samples(observer, index: int, reference: int, kind, n: int):
    """The samples of steps 1 to n of one variable of a libcosim time-series observer, as (step
    numbers, values); an error if any is missing. Read from step 1: libcosimpy 0.0.6 trims the
    samples it returns by counting the step numbers that are 0, so a read from step 0 drops the
    last sample."""
    from libcosimpy.CosimEnums import CosimVariableType

    read = observer.time_series_integer_samples if kind == CosimVariableType.INTEGER else observer.time_series_real_samples
    _, steps, values = read(index, reference, from_step=1, sample_count=n)
    if list(steps) != list(range(1, n + 1)):
        raise RuntimeError(
            f"libcosim returned {len(steps)} samples of variable {reference} of slave {index} for {n} steps "
            f"(steps {steps[:1]}..{steps[-1:]}): its buffer is smaller than the run"
        )
    return np.asarray(steps, dtype=float), np.asarray(values, dtype=float)


def swing(x) -> float:
    """The range of x between its 1st and 99th percentiles: the impacts of the tool's stops make
    single-sample spikes, whose height depends on where a communication point falls."""
    lo, hi = np.percentile(x, [1, 99])
    return float(hi - lo)


def metrics(rec: dict, settle: float = 0.5) -> dict:
    """Stick-slip measures over the last (1 - settle) of the run: the stick fraction (bit speed
    below 5 % of the top drive's: the regularized friction lets a stuck bit creep at up to about
    omega_eps), peak bit speed over top-drive speed, the swings of TOB and of the top-drive torque
    (`swing`), the fraction of time the tool is activated and its largest stroke."""
    k = int(len(rec["time"]) * settle)
    w = rec["omega_bit"][k:]
    omega = float(np.mean(rec["omega_td"][k:]))
    state = rec["state"][k:]
    return {
        "stick_fraction": float(np.mean(np.abs(w) < 0.05 * omega)),
        "peak_bit_over_top": float(np.max(w) / omega),
        "TOB_swing": swing(rec["TOB"][k:]),
        "T_drive_swing": swing(rec["T_drive"][k:]),
        "time_activated": float(np.mean(state != 0)),
        "max_stroke": float(np.max(rec["stroke"][k:])),
    }


def write_csv(path: pathlib.Path, rec: dict):
    cols = ["time"] + [c for _, _, c in RECORD]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for j in range(len(rec["time"])):
            w.writerow([repr(float(rec[c][j])) for c in cols])


# How each run of the figure is drawn, by case and master: the tool blue, the rigid tool orange
# and dashed; FMPy's master a wide pale band, libcosim's a thin line on it, so that the two
# masters of a case show as one band where they agree and part visibly where they do not.
CASE_COLOURS = {"tool": "#1f5fbf", "rigid": "#d9730d"}
MASTER_STYLE = {"fmpy": dict(lw=4.0, alpha=0.35), "libcosim": dict(lw=1.0, alpha=1.0)}

PANELS = [("omega_bit", "bit speed [rad/s]", 1.0), ("TOB", "torque on bit [kN m]", 1e-3),
          ("WOB", "weight on bit [kN]", 1e-3), ("stroke", "tool stroke dU [mm]", 1e3),
          ("T_drive", "top-drive torque [kN m]", 1e-3), ("state", "tool state\n(C compression,\nTE transient eq.,\nE expansion)", 1.0)]
STATE_TICKS = ["0 rest", "1 C", "2 TE", "3 E"]


def style(name: str) -> dict:
    """The line style of run `name` ("pendulum-rigid (libcosim)")."""
    case, _, master = name.partition(" (")
    master = master.rstrip(")")
    kind = "rigid" if case.endswith("-rigid") else "tool"
    dashed = kind == "rigid" and master == "libcosim"
    return dict(color=CASE_COLOURS[kind], ls=(0, (5, 2)) if dashed else "-", **MASTER_STYLE.get(master, {}))


def cycle(rec: dict, settle: float = 0.5):
    """One stick-slip cycle near the end of a run: (t0, t1) between the last two breakaways of the
    bit (its speed rising through 5 % of the top drive's) after `settle` of the run, padded by an
    eighth; the last sixth of the run where there are fewer than two."""
    t, w, top = rec["time"], rec["omega_bit"], rec["omega_td"]
    k0 = int(len(t) * settle)
    slow = np.abs(w) < 0.05 * top
    rises = [k for k in range(max(k0, 1), len(t)) if slow[k - 1] and not slow[k]]
    if len(rises) >= 2 and rises[-1] - rises[-2] >= 10:
        a, b = t[rises[-2]], t[rises[-1]]
        pad = (b - a) / 8
        return max(a - pad, t[0]), min(b + pad, t[-1])
    return t[-1] - (t[-1] - t[0]) / 6, t[-1]


def figure(runs: dict, title: str, settings: str = "", measures: dict | None = None):
    """The figure of the runs {name: record}: each panel over the whole run (left) and over one
    stick-slip cycle of the first run near its end (right), the legend and the measures in the
    header, clear of the data. Returns the matplotlib figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(16, 14))
    grid = fig.add_gridspec(len(PANELS), 2, width_ratios=(3, 2), left=0.06, right=0.985, top=0.83, bottom=0.045,
                            hspace=0.34, wspace=0.16)
    first = next(iter(runs.values()))
    t0, t1 = cycle(first)
    whole = [fig.add_subplot(grid[k, 0]) for k in range(len(PANELS) - 1)]
    zoom = [fig.add_subplot(grid[k, 1]) for k in range(len(PANELS))]
    for k, (col, label, scale) in enumerate(PANELS):
        for ax, window in ([(whole[k], None)] if k < len(whole) else []) + [(zoom[k], (t0, t1))]:
            for name, rec in runs.items():
                t, y = rec["time"], np.asarray(rec[col], dtype=float) * scale
                if window is not None:
                    keep = (t >= window[0]) & (t <= window[1])
                    t, y = t[keep], y[keep]
                kw = style(name)
                if col == "state":
                    ax.step(t, y, where="post", label=name, **kw)
                else:
                    ax.plot(t, y, label=name, **kw)
            if col == "omega_bit":
                rec = first
                ax.plot(rec["time"], rec["omega_td"], color="black", lw=0.8, ls=(0, (2, 2)), label="top drive")
                if window is not None:
                    ax.set_xlim(*window)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            if window is not None:
                ax.set_xlim(*window)
            else:
                ax.set_xlim(first["time"][0], first["time"][-1])
    zoom[-1].set_yticks(range(4), STATE_TICKS)
    whole[-1].set_xlabel("time [s]")
    zoom[-1].set_xlabel("time [s]")
    whole[0].set_title("the whole run", fontsize=11)
    zoom[0].set_title(f"one stick-slip cycle of {next(iter(runs))} near the end: {t0:.2f} to {t1:.2f} s", fontsize=11)
    # The measures where the state panel of the whole run would be: a barcode at this scale.
    table = fig.add_subplot(grid[len(PANELS) - 1, 0])
    table.axis("off")
    if measures:
        keys = list(next(iter(measures.values())))
        rows = [[f"{measures[n][k]:.4g}" for k in keys] for n in measures]
        cells = table.table(cellText=rows, rowLabels=list(measures), colLabels=keys, cellLoc="center",
                            bbox=(0.25, 0.0, 0.75, 0.78))
        cells.auto_set_font_size(False)
        cells.set_fontsize(8)
        table.text(0.0, 0.95, "stick-slip measures over the second half (drilling_system.metrics):", fontsize=10,
                   transform=table.transAxes, va="top")
    fig.text(0.06, 0.975, title, fontsize=15, weight="bold", va="top")
    if settings:
        fig.text(0.06, 0.948, settings, fontsize=10, va="top", wrap=True)
    handles, labels = whole[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.52, 0.925), ncol=5, fontsize=10, frameon=True,
               title="case (master): the tool blue, the rigid tool orange; FMPy's master a wide pale band, "
                     "libcosim's a thin line on it", title_fontsize=9.5)
    return fig


def plot(path: pathlib.Path, runs: dict, title: str, settings: str = "", measures: dict | None = None):
    """Writes `figure` of the runs to `path` (PNG)."""
    import matplotlib.pyplot as plt

    fig = figure(runs, title, settings, measures)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def settings_text(case: Case) -> str:
    """The case's settings for the figure's header: the string, the tool, the rock, the drive."""
    def parts(d):
        return ", ".join(f"{k} = {v:g}" for k, v in d.items())

    return (f"top drive {case.omega_td} rad/s from rest, h = {case.h} s, {case.t_end} s; string: {parts(case.string)}; "
            f"tool: {parts(case.tool)} (rigid: P = {RIGID['P']:g} N, never activates); rock: {parts(case.rock)}")


def main(argv=None):
    import console

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", choices=sorted(CASES), default="pendulum")
    ap.add_argument("--t-end", type=float, default=None)
    ap.add_argument("--h", type=float, default=None, help="communication step [s]")
    ap.add_argument("--omega", type=float, default=None, help="top-drive speed [rad/s]")
    ap.add_argument("--out", default=str(ROOT / "out" / "drilling"))
    a = ap.parse_args(argv)
    for name, v in (("--t-end", a.t_end), ("--h", a.h)):
        if v is not None and not (math.isfinite(v) and v > 0):
            ap.error(f"{name} {v} is invalid: allowed a finite number > 0")
    if a.omega is not None and not math.isfinite(a.omega):
        ap.error(f"--omega {a.omega} is invalid: allowed a finite number")
    out = pathlib.Path(a.out)
    overrides = {k: v for k, v in (("t_end", a.t_end), ("h", a.h), ("omega_td", a.omega)) if v is not None}
    base = replace(CASES[a.case], **overrides)
    if base.h > base.t_end:
        ap.error(f"--h {base.h} is longer than the run, --t-end {base.t_end}")
    for f in COMPONENTS.values():
        if not (ROOT / "fmu" / f).is_file():
            console.tell(f"error: fmu/{f} is missing: build the FMUs with scripts/build-fmu.sh")
            return 2
    out.mkdir(parents=True, exist_ok=True)
    rigid = replace(CASES[a.case.replace("-rigid", "") + "-rigid"], **overrides)
    runs, measures = {}, {}
    n = int(round(base.t_end / base.h))
    try:
        for case in (base, rigid):
            for name, run in (("fmpy", lambda c, p: run_fmpy(c, "gauss-seidel", progress=p)),
                              ("libcosim", lambda c, p: run_libcosim(c, progress=p))):
                label = f"{case.name} ({name})"
                progress = console.Progress(label, n, h=case.h)
                started = time.perf_counter()
                rec = run(case, progress.update)
                progress.finish()
                runs[label] = rec
                write_csv(out / f"{case.name}-{name}.csv", rec)
                m = measures[label] = metrics(rec)
                console.say(f"{case.name:>18} {name:>8} ({time.perf_counter() - started:.0f} s): "
                            + ", ".join(f"{k} {v:.4g}" for k, v in m.items()))
    except KeyboardInterrupt:
        console.tell(f"interrupted: the runs finished so far are in {out}")
        return 130
    path = out / f"{base.name}.png"
    plot(path, runs, f"{base.name}: the tool against a rigid tool, in two masters", settings_text(base), measures)
    console.say(f"wrote CSV and {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
