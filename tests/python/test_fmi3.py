"""The FMI 3.0 archives of fmu/fmi3/ through FMPy (docs/fmi3.md): `fmpy validate` finds nothing,
FMPy simulates each (with early return and event mode too), Figure 7 through the FMI 3.0 ASST is
the FMI 2.0 one with the same inputs, each early return at h = 0.1 s is an event of `asst run`'s
exact solution, and the coupled system of fmu/fmi3/DrillingSystem.ssp is the FMI 2.0 run."""

import json
import pathlib
import shutil
import subprocess
import sys
import zipfile
from dataclasses import replace

import numpy as np
import pytest
from conftest import ROOT, asst_cli
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

import drilling_system as ds
from asst_fmu import INPUTS, INT_OUTPUTS, REAL_OUTPUTS
from asst_oracle import SCENARIOS, Loading, paper_start_values

BIN = pathlib.Path(sys.executable).parent
FMI3 = ROOT / "fmu" / "fmi3"
NAMES = ["ASST", "DrillString", "BitRock"]
TIME_VR = 999999


def archive(name: str) -> pathlib.Path:
    path = FMI3 / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with scripts/build-fmu.sh")
    return path


@pytest.fixture(scope="module")
def unzipped(tmp_path_factory):
    """name -> (model description, folder) of each FMI 3.0 archive and, under name + "2", of its
    FMI 2.0 twin of fmu/."""
    out = {}
    for name in NAMES:
        for key, path in ((name, archive(name)), (name + "2", ROOT / "fmu" / f"{name}.fmu")):
            d = tmp_path_factory.mktemp(key)
            shutil.unpack_archive(str(path), str(d), "zip")
            out[key] = (read_model_description(str(path)), str(d))
    return out


@pytest.mark.parametrize("name", NAMES)
def test_fmpy_validate_reports_no_problems(name):
    from fmpy.validation import validate_fmu

    path = archive(name)
    assert validate_fmu(str(path)) == []
    cli = subprocess.run([BIN / "fmpy", "validate", str(path)], capture_output=True, text=True, timeout=120)
    assert "No problems found." in cli.stdout, cli.stdout + cli.stderr


@pytest.mark.parametrize("name", NAMES)
def test_fmutool_finds_the_archives_compliant_with_fmi3(name):
    """fmu-manipulation-toolbox's checker, a second reading of the standard's schema and rules."""
    r = subprocess.run([BIN / "fmutool", "-input", str(archive(name)), "-check"], capture_output=True, text=True,
                       timeout=300)
    out = r.stdout + r.stderr
    # fmutool's exit code is its error count.
    assert r.returncode == 0, out
    assert "compliant with FMI-3.0" in out and "No semantic error against the FMI-3 standard" in out, out


@pytest.mark.parametrize("name", NAMES)
def test_the_description_serves_the_same_table_as_fmi2(name, unzipped):
    """The same variables (name, value reference, causality, variability, start, unit) plus the
    independent time; the same binary under the FMI 3.0 platform tuple; the FMI 3.0 capabilities."""
    md3, d3 = unzipped[name]
    md2, d2 = unzipped[name + "2"]
    assert md3.fmiVersion == "3.0" and md2.fmiVersion == "2.0"
    types = {"Real": "Float64", "Integer": "Int32"}
    two = {v.name: (v.valueReference, v.causality, v.variability, types[v.type], v.start, v.unit) for v in md2.modelVariables}
    three = {v.name: (v.valueReference, v.causality, v.variability, v.type, v.start, v.unit) for v in md3.modelVariables}
    assert three.pop("time") == (TIME_VR, "independent", "continuous", "Float64", None, None)
    assert three == two
    assert [u.variable.name for u in md3.outputs] == [u.variable.name for u in md2.outputs]
    for u3, u2 in zip(md3.outputs, md2.outputs):
        assert [d.name for d in u3.dependencies] == [d.name for d in u2.dependencies]
    assert {u.variable.name for u in md3.initialUnknowns} == {u.variable.name for u in md2.initialUnknowns}
    cs = md3.coSimulation
    # (FMPy reads canGetAndSetFMUState and canSerializeFMUState into its FMI 2.0 attribute names.)
    assert cs.hasEventMode and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.mightReturnEarlyFromDoStep == (name == "ASST")
    assert not cs.providesIntermediateUpdate and cs.maxOutputDerivativeOrder == md2.coSimulation.maxOutputDerivativeOrder
    so3 = pathlib.Path(d3) / "binaries" / "x86_64-linux" / f"{name}.so"
    so2 = pathlib.Path(d2) / "binaries" / "linux64" / f"{name}.so"
    assert so3.read_bytes() == so2.read_bytes(), "one binary for both standards"


def figure7_inputs(t_end=5.0):
    """FMPy's input signal of Figure 7 at 10 ms, for simulate_fmu."""
    t = np.arange(0.0, t_end + 1e-9, 0.01)
    v = Loading().values(t)
    sig = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in INPUTS])
    sig["time"] = t
    for n in INPUTS:
        sig[n] = v[n]
    return sig


@pytest.mark.parametrize("early_return, event_mode", [(False, False), (True, False), (True, True)])
def test_fmpy_simulates_the_asst(early_return, event_mode):
    sc = SCENARIOS["figure7"]
    res = simulate_fmu(str(archive("ASST")), stop_time=5.0, output_interval=0.1, start_values=paper_start_values(sc),
                       input=figure7_inputs(), output=["dPhi", "state", "n_activations", "n_turns", "n_returns"],
                       early_return_allowed=early_return, use_event_mode=event_mode, timeout=120)
    assert res["time"][-1] == pytest.approx(5.0, abs=1e-12)
    assert all(np.isfinite(res["dPhi"])) and res["n_turns"][-1] >= 4 and res["n_returns"][-1] >= 4
    if early_return:
        # FMPy records at the early returns too: points between its 0.1 s grid.
        off_grid = [t for t in res["time"] if abs(t / 0.1 - round(t / 0.1)) > 1e-6]
        assert len(off_grid) >= 8, res["time"]


@pytest.mark.parametrize("name", ["DrillString", "BitRock"])
def test_fmpy_simulates_the_companions_as_their_fmi2_twins(name):
    kw = dict(stop_time=2.0, output_interval=1e-3, fmi_call_logger=None)
    r3 = simulate_fmu(str(archive(name)), early_return_allowed=True, use_event_mode=True, **kw)
    r2 = simulate_fmu(str(ROOT / "fmu" / f"{name}.fmu"), **kw)
    assert r3.dtype.names == r2.dtype.names
    for col in r2.dtype.names:
        assert np.array_equal(r3[col], r2[col]), col


class Run:
    """One instance of an unpacked FMU, FMI 2.0 or 3.0, driven by one master loop: the same calls
    for both (values only: FMI 3.0 Co-Simulation has no input derivatives)."""

    def __init__(self, md, folder, early_return=False, event_mode=False):
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.three = md.fmiVersion == "3.0"
        cls = FMU3Slave if self.three else FMU2Slave
        self.fmu = cls(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                       instanceName="run")
        if self.three:
            self.fmu.instantiate(eventModeUsed=event_mode, earlyReturnAllowed=early_return)
        else:
            self.fmu.instantiate()
        self.event_mode = event_mode

    def start(self, params, stop):
        names = list(params)
        vrs, values = [self.vr[n] for n in names], [float(params[n]) for n in names]
        if self.three:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
            self.fmu.setFloat64(vrs, values)
            self.fmu.exitInitializationMode()
            if self.event_mode:
                assert self.fmu.updateDiscreteStates()[:5] == (False, False, False, False, False)
                self.fmu.enterStepMode()
        else:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            self.fmu.enterInitializationMode()
            self.fmu.setReal(vrs, values)
            self.fmu.exitInitializationMode()

    def set(self, values: dict):
        vrs, v = [self.vr[n] for n in values], [float(x) for x in values.values()]
        (self.fmu.setFloat64 if self.three else self.fmu.setReal)(vrs, v)

    def reals(self, names):
        return (self.fmu.getFloat64 if self.three else self.fmu.getReal)([self.vr[n] for n in names])

    def ints(self, names):
        return (self.fmu.getInt32 if self.three else self.fmu.getInteger)([self.vr[n] for n in names])

    def step(self, t, h):
        """(earlyReturn, eventHandlingNeeded, lastSuccessfulTime) of the step."""
        if not self.three:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            return False, False, t + h
        event, terminate, early, last = self.fmu.doStep(t, h)
        assert not terminate
        return early, event, last

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def test_figure7_through_fmi3_equals_fmi2_with_the_same_inputs(unzipped):
    sc = SCENARIOS["figure7"]
    h, n = 1e-3, 5000
    runs = [Run(*unzipped["ASST"]), Run(*unzipped["ASST2"])]
    for r in runs:
        r.start(paper_start_values(sc), 5.0)
    worst = 0.0
    for k in range(n):
        t = k * h
        u = {name: d[0] for name, d in sc.loading.derivatives(t).items()}
        outs = []
        for r in runs:
            r.set(u)
            assert r.step(t, h)[0] is False
            outs.append((r.reals(REAL_OUTPUTS), r.ints(INT_OUTPUTS)))
        (a, ia), (b, ib) = outs
        assert ia == ib, t
        worst = max(worst, max(abs(x - y) / max(1.0, abs(y)) for x, y in zip(a, b)))
    for r in runs:
        r.free()
    assert worst <= 1e-12
    assert worst == 0.0, "the same binary, the same step: bit for bit"


@pytest.fixture(scope="module")
def held(tmp_path_factory):
    """`asst run figure7` with the loads held at their means (W_1 = T_1 = 0): the exact solution
    of the inputs an FMU that holds its loads over a step sees exactly; its events JSON."""
    out = tmp_path_factory.mktemp("held")
    cmd = asst_cli() + ["run", "figure7", "--out", str(out), "--set", "W_1=0", "--set", "T_1=0", "--no-plots"]
    subprocess.run(cmd, check=True, cwd=ROOT, timeout=600)
    return json.loads((out / "figure7_events.json").read_text())


@pytest.mark.parametrize("event_mode", [False, True])
def test_each_early_return_is_an_event_of_asst_runs_exact_solution(unzipped, held, event_mode):
    """h = 0.1 s, early return allowed: every fmi3DoStep that ends early ends at an event of the
    exact solution to 1e-12 s, and every event instant of the 5 s is one. In event mode the master
    enters it at each, and the state it reads there is the event's."""
    sc = SCENARIOS["figure7"]
    loading = replace(sc.loading, W_1=0.0, T_1=0.0)
    instants = sorted({e["t"] for e in held if 0.0 < e["t"] < 5.0})
    assert len(instants) >= 8, held
    r = Run(*unzipped["ASST"], early_return=True, event_mode=event_mode)
    r.start(paper_start_values(sc), 5.0)
    h, t, k, returns = 0.1, 0.0, 0, []
    while k < 50:
        nxt = (k + 1) * h
        r.set({name: d[0] for name, d in loading.derivatives(t).items()})
        early, event, last = r.step(t, nxt - t)
        assert event == (early and event_mode)
        if early:
            if event_mode:
                r.fmu.enterEventMode()
            returns.append((last, r.ints(["state"])[0]))
            if event_mode:
                assert r.fmu.updateDiscreteStates()[:5] == (False, False, False, False, False)
                r.fmu.enterStepMode()
            t = last
        else:
            t, k = nxt, k + 1
    assert r.reals(["time"])[0] == 5.0
    r.free()
    assert len(returns) == len(instants), (returns, instants)
    for (got, state), want in zip(returns, instants):
        assert abs(got - want) <= 1e-12, (got, want)
        last_event = [e for e in held if e["t"] == want][-1]
        assert state == last_event["to"], (got, last_event)


def test_the_coupled_system_from_the_fmi3_ssp_equals_the_fmi2_run(tmp_path):
    """fmu/fmi3/DrillingSystem.ssp: the same SSD as fmu/DrillingSystem.ssp (connections, parameter
    sets found from the FMI 3.0 FMUs), and its three FMUs run by the project's master
    (python/drilling_system.py) give the FMI 2.0 run bit for bit, with values only (Gauss-Seidel
    as OMSimulator's, and Jacobi as libcosim's)."""
    ssds, dirs = [], []
    for k, ssp in enumerate([ROOT / "fmu" / "DrillingSystem.ssp", FMI3 / "DrillingSystem.ssp"]):
        if not ssp.is_file():
            pytest.fail(f"{ssp} is missing: build it with scripts/build-fmu.sh")
        with zipfile.ZipFile(ssp) as z:
            ssds.append(z.read("SystemStructure.ssd").decode())
            d = tmp_path / str(k)
            for f in ds.COMPONENTS.values():
                (d / f).parent.mkdir(parents=True, exist_ok=True)
                (d / f).write_bytes(z.read(f"resources/{f}"))
            dirs.append(d)
    assert ssds[0] == ssds[1]
    assert read_model_description(str(dirs[1] / "ASST.fmu")).fmiVersion == "3.0"
    case = replace(ds.CASES["pendulum"], t_end=6.0)
    for scheme in ("gauss-seidel-values", "jacobi"):
        two, three = (ds.run_fmpy(case, scheme, d) for d in dirs)
        assert sorted(two) == sorted(three)
        for col in two:
            assert np.array_equal(two[col], three[col]), (scheme, col)
        # The tool takes part: it activates during the bit's breakaway.
        assert np.any(three["state"] != 0), scheme


def test_the_fmi3_master_refuses_input_derivatives(unzipped):
    """python/fmi3_slave.py: FMI 3.0 Co-Simulation has no input derivatives, so the scheme that
    passes them cannot run the FMI 3.0 FMUs by mistake."""
    with pytest.raises(NotImplementedError, match="no input derivatives"):
        ds.run_fmpy(replace(ds.CASES["pendulum"], t_end=0.01), "gauss-seidel", FMI3)


def test_figure7_through_fmi3_keeps_the_error_bounds_of_values_only(unzipped, exact, monkeypatch):
    """What the input model of FMI 3.0 costs (docs/fmi3.md): FMPy's simulate_fmu on the FMI 3.0
    ASST with Figure 7's inputs at 1 ms, values only, against the exact solution within the bounds
    docs/accuracy.md derives for sample and hold (tests/python/test_accuracy.py's own check)."""
    from test_accuracy import H, compare, fmpy_run

    class Unzipped:
        unzipdir = unzipped["ASST"][1]

    sc = SCENARIOS["figure7"]
    ref, events = exact("figure7", H)
    res = fmpy_run(Unzipped, sc, False, monkeypatch)
    compare(res, ref, events, sc, "hold")


def test_the_measuring_script_shows_the_held_loads_events_and_figure7s_offsets():
    """python/fmi3_events.py, whose table docs/fmi3.md quotes, over the scenarios of Section 4:
    under the mean loads every exact event instant has its early return within 1e-12 s; on the
    harmonic loads, which the FMU sees as values at 0.1 s, none has (the input model is first
    order)."""
    scenarios = ["figure7", "figure8a", "figure8c", "figure9"]
    r = subprocess.run([sys.executable, str(ROOT / "python" / "fmi3_events.py"), "--asst", asst_cli()[0],
                        "--scenario", *scenarios], capture_output=True, text=True, timeout=600, check=True)
    rows = [line.split(" | ") for line in r.stdout.splitlines() if line.startswith("figure")]
    assert len(rows) == 4 * len(scenarios), r.stdout
    held = 0
    for case, _mode, instants, returns, worst, missed in rows:
        if "mean loads" in case:
            assert returns == instants and float(worst) <= 1e-12 and missed.split()[0] == "0", r.stdout
            held += int(instants)
        else:
            assert int(instants) > 0 and int(missed.split()[0]) == int(instants) and float(worst) > 1e-3, r.stdout
    # Not a vacuous check: dozens of instants (turns, returns, reactivations) in each mode.
    assert held >= 2 * 40, r.stdout
