"""Real importers accept the packaged FMU: FMPy's validator, fmu-manipulation-toolbox, libcosim."""

import pathlib
import subprocess
import sys

import pytest

from asst_fmu import INPUTS, INT_OUTPUTS
from asst_oracle import TABLE2

BIN = pathlib.Path(sys.executable).parent


def test_fmpy_validate_reports_no_problems(fmu_path):
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmu_path)) == []
    cli = subprocess.run([BIN / "fmpy", "validate", str(fmu_path)], capture_output=True, text=True, timeout=120)
    assert "No problems found." in cli.stdout, cli.stdout + cli.stderr


def test_fmutool_check_exits_zero(fmu_path):
    # fmutool's exit code is its error count.
    r = subprocess.run(
        [BIN / "fmutool", "-input", str(fmu_path), "-check"], capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, r.stdout + r.stderr


def test_model_description_capabilities(model):
    cs = model.md.coSimulation
    assert cs.modelIdentifier == "ASST"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canInterpolateInputs
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert cs.maxOutputDerivativeOrder == 1
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    de = model.md.defaultExperiment
    assert float(de.startTime) == 0.0 and float(de.stopTime) == 5.0 and float(de.stepSize) == 1e-3


def test_variables_as_agreed(model):
    v = model.vars
    for name in INPUTS:
        assert v[name].causality == "input" and v[name].type == "Real" and v[name].variability == "continuous"
    for name in ("Phi_b", "U_b", "omega_b", "v_b", "dPhi", "dU", "T_e", "T_i", "T_top", "F_top"):
        assert v[name].causality == "output" and v[name].type == "Real"
    for name in INT_OUTPUTS:
        assert v[name].causality == "output" and v[name].type == "Integer"
    for name in list(TABLE2) + ["omega_t_start", "v_t_start"]:
        assert v[name].causality == "parameter" and v[name].variability == "fixed", name
    for name in ("alpha", "r_i", "M_eq", "T_a"):
        assert v[name].causality == "calculatedParameter", name
    # Table 2 defaults as start values.
    for name, value in TABLE2.items():
        assert float(v[name].start) == pytest.approx(value, rel=1e-12), name


def test_libcosim_loads_sets_steps_and_reads_state_as_integer(fmu_path):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    step_ns = 1_000_000  # libcosim times are integer nanoseconds: 1 ms
    ex = CosimExecution.from_step_size(step_size=step_ns)
    slave = CosimLocalSlave(fmu_path=str(fmu_path.resolve()), instance_name="asst")
    idx = ex.add_local_slave(local_slave=slave)
    variables = {v.name.decode(): v for v in ex.slave_variables(idx)}
    assert CosimVariableType(variables["state"].type) == CosimVariableType.INTEGER
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer=observer)
    manipulator = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=manipulator)

    vr = {n: variables[n].reference for n in variables}
    # A top turning at pi rad/s and constant loads well above the activation torque
    # T_a = r_i (P + M_b g): the tool must activate and compress.
    ex.real_initial_value(idx, vr["omega_t_start"], 3.141592653589793)
    ex.real_initial_value(idx, vr["W_b"], 9e4)
    ex.real_initial_value(idx, vr["T_b"], 9e3)
    n = 200
    for i in range(n):
        t = i * 1e-3
        manipulator.slave_real_values(idx, [vr["Phi_t"], vr["W_b"], vr["T_b"]], [3.141592653589793 * t, 9e4, 9e3])
        assert ex.step()
    state = observer.last_integer_values(idx, [vr["state"]])
    acts = observer.last_integer_values(idx, [vr["n_activations"]])
    dphi = observer.last_real_values(idx, [vr["dPhi"]])
    assert all(isinstance(s, int) for s in state)
    assert state[0] in (0, 1, 2, 3)
    assert state[0] == 1, "constant T_e above T_a: compression after 0.2 s"
    assert acts[0] == 1
    assert dphi[0] > 0
    assert ex.status().current_time == n * step_ns
