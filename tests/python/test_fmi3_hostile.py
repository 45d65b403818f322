"""A hostile FMI 3.0 host for the three shipped archives of fmu/fmi3/ (docs/fmi3.md): the release
binaries loaded with ctypes, the C types written from fmi3FunctionTypes.h, the variables read
from each archive's own modelDescription.xml. Every bad call gets fmi3Error and exactly one log
line at fmi3Error in logStatusError that names the function first (and the variable and value
where there is one), the instance is terminated afterwards, and nothing crashes."""

import ctypes as C
import math
import shutil

import pytest
from fmpy import read_model_description
from test_fmi3 import NAMES, TIME_VR, archive

OK, ERROR = 0, 3
I = C.c_void_p
B = C.c_uint8
VR = C.c_uint32
LOG = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)


class Lib:
    """An FMU's binary and the FMI 3.0 signatures of the functions the host calls."""

    SIGNATURES = {
        "fmi3InstantiateCoSimulation": (I, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, B, B, C.POINTER(VR), C.c_size_t,
                                            C.c_void_p, LOG, C.c_void_p]),
        "fmi3InstantiateModelExchange": (I, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, C.c_void_p, LOG]),
        "fmi3FreeInstance": (None, [I]),
        "fmi3EnterInitializationMode": (C.c_int, [I, B, C.c_double, C.c_double, B, C.c_double]),
        "fmi3ExitInitializationMode": (C.c_int, [I]),
        "fmi3EnterEventMode": (C.c_int, [I]),
        "fmi3EnterStepMode": (C.c_int, [I]),
        "fmi3Terminate": (C.c_int, [I]),
        "fmi3Reset": (C.c_int, [I]),
        "fmi3SetDebugLogging": (C.c_int, [I, B, C.c_size_t, C.POINTER(C.c_char_p)]),
        "fmi3GetFloat64": (C.c_int, [I, C.POINTER(VR), C.c_size_t, C.POINTER(C.c_double), C.c_size_t]),
        "fmi3SetFloat64": (C.c_int, [I, C.POINTER(VR), C.c_size_t, C.POINTER(C.c_double), C.c_size_t]),
        "fmi3GetInt32": (C.c_int, [I, C.POINTER(VR), C.c_size_t, C.POINTER(C.c_int32), C.c_size_t]),
        "fmi3SetInt32": (C.c_int, [I, C.POINTER(VR), C.c_size_t, C.POINTER(C.c_int32), C.c_size_t]),
        "fmi3GetBoolean": (C.c_int, [I, C.POINTER(VR), C.c_size_t, C.POINTER(B), C.c_size_t]),
        "fmi3GetOutputDerivatives": (C.c_int, [I, C.POINTER(VR), C.c_size_t, C.POINTER(C.c_int32),
                                               C.POINTER(C.c_double), C.c_size_t]),
        "fmi3DoStep": (C.c_int, [I, C.c_double, C.c_double, B, C.POINTER(B), C.POINTER(B), C.POINTER(B),
                                 C.POINTER(C.c_double)]),
        "fmi3UpdateDiscreteStates": (C.c_int, [I] + [C.POINTER(B)] * 5 + [C.POINTER(C.c_double)]),
        "fmi3GetFMUState": (C.c_int, [I, C.POINTER(C.c_void_p)]),
        "fmi3SetFMUState": (C.c_int, [I, C.c_void_p]),
        "fmi3DeserializeFMUState": (C.c_int, [I, C.c_char_p, C.c_size_t, C.POINTER(C.c_void_p)]),
        "fmi3SetTime": (C.c_int, [I, C.c_double]),
        "fmi3GetNumberOfContinuousStates": (C.c_int, [I, C.POINTER(C.c_size_t)]),
        "fmi3EnterConfigurationMode": (C.c_int, [I]),
        "fmi3EvaluateDiscreteStates": (C.c_int, [I]),
        "fmi3ActivateModelPartition": (C.c_int, [I, VR, C.c_double]),
    }

    def __init__(self, so):
        self.dll = C.CDLL(str(so))
        for name, (res, args) in self.SIGNATURES.items():
            f = getattr(self.dll, name)
            f.restype, f.argtypes = res, args
            setattr(self, name, f)


def arr(ctype, values):
    return (ctype * max(1, len(values)))(*values)


class Host:
    """One FMU: its library, its variables, and fresh instances that record their log lines."""

    def __init__(self, name, folder):
        self.md = read_model_description(str(archive(name)))
        self.lib = Lib(folder / "binaries" / "x86_64-linux" / f"{name}.so")
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.lines = []
        self.log = LOG(lambda env, status, cat, msg: self.lines.append((status, cat.decode(), msg.decode())))

    def instance(self, event_mode=False, early_return=False):
        c = self.lib.fmi3InstantiateCoSimulation(b"hostile", self.md.guid.encode(), None, 0, 0, event_mode, early_return,
                                                 None, 0, None, self.log, None)
        assert c
        return c

    def started(self, **kw):
        c = self.instance(**kw)
        assert self.lib.fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 1, 10.0) == OK
        assert self.lib.fmi3ExitInitializationMode(c) == OK
        if kw.get("event_mode"):
            assert self.lib.fmi3EnterStepMode(c) == OK
        return c

    def refused(self, c, call, function, *says):
        """`call(c)` returns fmi3Error with one line naming `function` first and holding `says`;
        the instance is terminated after it (a legal step call is refused)."""
        self.lines.clear()
        assert call(c) == ERROR, function
        assert len(self.lines) == 1, (function, self.lines)
        status, category, text = self.lines[0]
        assert (status, category) == (ERROR, "logStatusError"), text
        assert text.startswith(function + ": "), text
        for s in says:
            assert s in text, (text, s)
        self.lines.clear()
        assert self.lib.fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0) == ERROR
        assert "in state Terminated" in self.lines[0][2], self.lines
        self.lib.fmi3FreeInstance(c)


@pytest.fixture(scope="module", params=NAMES)
def host(request, tmp_path_factory):
    folder = tmp_path_factory.mktemp(f"hostile-{request.param}")
    shutil.unpack_archive(str(archive(request.param)), str(folder), "zip")
    return Host(request.param, folder)


def test_bad_values_of_every_settable_variable(host):
    """NaN and infinities into every Real input and parameter, values outside the declared range,
    fixed parameters after initialization, outputs, calculated parameters, time."""
    lib = host.lib
    for v in host.md.modelVariables:
        vr = arr(VR, [v.valueReference])
        if v.type != "Float64":
            continue
        for bad, shown in ((math.nan, "NaN"), (math.inf, "inf"), (-math.inf, "-inf")):
            if v.causality in ("input", "parameter"):
                host.refused(host.instance(), lambda c: lib.fmi3SetFloat64(c, vr, 1, arr(C.c_double, [bad]), 1),
                             "fmi3SetFloat64", f"{v.name} = {shown}")
        for limit, step in ((v.min, -1.0), (v.max, 1.0)):
            if limit is not None and v.causality in ("input", "parameter"):
                out = float(limit) + step * max(1.0, abs(float(limit)))
                host.refused(host.instance(), lambda c: lib.fmi3SetFloat64(c, vr, 1, arr(C.c_double, [out]), 1),
                             "fmi3SetFloat64", v.name, "outside")
        if v.causality in ("output", "calculatedParameter", "independent"):
            host.refused(host.instance(), lambda c: lib.fmi3SetFloat64(c, vr, 1, arr(C.c_double, [1.0]), 1),
                         "fmi3SetFloat64", v.name)
        if v.causality == "parameter" and v.variability == "fixed":
            host.refused(host.started(), lambda c: lib.fmi3SetFloat64(c, vr, 1, arr(C.c_double, [float(v.start)]), 1),
                         "fmi3SetFloat64", v.name, "cannot be set in state StepMode")


def test_bad_references_types_counts_and_pointers(host):
    lib = host.lib
    known = {v.valueReference: v for v in host.md.modelVariables}
    unknown = max(r for r in known if r != TIME_VR) + 1
    real = next(v for v in host.md.modelVariables if v.type == "Float64" and v.causality == "output")
    out = arr(C.c_double, [0.0, 0.0])
    host.refused(host.instance(), lambda c: lib.fmi3GetFloat64(c, arr(VR, [unknown]), 1, out, 1), "fmi3GetFloat64",
                 f"unknown value reference {unknown}")
    host.refused(host.instance(), lambda c: lib.fmi3GetInt32(c, arr(VR, [real.valueReference]), 1, arr(C.c_int32, [0]), 1),
                 "fmi3GetInt32", real.name, "Float64")
    host.refused(host.instance(), lambda c: lib.fmi3GetBoolean(c, arr(VR, [TIME_VR]), 1, arr(B, [0]), 1), "fmi3GetBoolean",
                 "time")
    host.refused(host.instance(), lambda c: lib.fmi3GetFloat64(c, arr(VR, [real.valueReference]), 1, out, 2),
                 "fmi3GetFloat64", "nValues = 2")
    host.refused(host.instance(), lambda c: lib.fmi3GetFloat64(c, None, 1, out, 1), "fmi3GetFloat64", "NULL")
    host.refused(host.started(), lambda c: lib.fmi3GetOutputDerivatives(c, arr(VR, [real.valueReference]), 1,
                                                                       arr(C.c_int32, [9]), out, 1),
                 "fmi3GetOutputDerivatives", real.name, "order 9")


def test_bad_steps_states_and_calls_in_the_wrong_state(host):
    lib = host.lib
    f = [B(7) for _ in range(3)]
    t = C.c_double()
    step = lambda tc, h: lambda c: lib.fmi3DoStep(c, tc, h, 0, C.byref(f[0]), C.byref(f[1]), C.byref(f[2]), C.byref(t))  # noqa: E731
    host.refused(host.instance(), step(0.0, 1e-3), "fmi3DoStep", "Instantiated")
    host.refused(host.started(), step(1.0, 1e-3), "fmi3DoStep", "currentCommunicationPoint")
    host.refused(host.started(), step(0.0, -1e-3), "fmi3DoStep", "communicationStepSize")
    host.refused(host.started(), step(0.0, 20.0), "fmi3DoStep", "stop time")
    host.refused(host.started(), lambda c: lib.fmi3DoStep(c, 0.0, 1e-3, 0, None, None, None, None), "fmi3DoStep", "NULL")
    host.refused(host.started(), lambda c: lib.fmi3EnterEventMode(c), "fmi3EnterEventMode", "eventModeUsed = false")
    host.refused(host.started(), lambda c: lib.fmi3EnterStepMode(c), "fmi3EnterStepMode", "StepMode")
    flags = [B() for _ in range(5)]
    host.refused(host.started(), lambda c: lib.fmi3UpdateDiscreteStates(c, *[C.byref(x) for x in flags], C.byref(t)),
                 "fmi3UpdateDiscreteStates", "StepMode")
    host.refused(host.instance(), lambda c: lib.fmi3SetFMUState(c, 0x1234), "fmi3SetFMUState", "0x1234")
    s = C.c_void_p()
    for junk in (b"", b"FMI3STAT" + bytes(40), b"FMI2STAT" + bytes(64)):
        host.refused(host.instance(), lambda c: lib.fmi3DeserializeFMUState(c, junk, len(junk), C.byref(s)),
                     "fmi3DeserializeFMUState")
    cats = (C.c_char_p * 1)(b"logNothing")
    host.refused(host.instance(), lambda c: lib.fmi3SetDebugLogging(c, 1, 1, cats), "fmi3SetDebugLogging", "logNothing")
    n = C.c_size_t()
    for call, function, why in [
        (lambda c: lib.fmi3SetTime(c, 1.0), "fmi3SetTime", "Model Exchange only"),
        (lambda c: lib.fmi3GetNumberOfContinuousStates(c, C.byref(n)), "fmi3GetNumberOfContinuousStates", "Model Exchange"),
        (lambda c: lib.fmi3EnterConfigurationMode(c), "fmi3EnterConfigurationMode", "structural"),
        (lambda c: lib.fmi3EvaluateDiscreteStates(c), "fmi3EvaluateDiscreteStates", "providesEvaluateDiscreteStates"),
        (lambda c: lib.fmi3ActivateModelPartition(c, 0, 0.0), "fmi3ActivateModelPartition", "Scheduled Execution"),
    ]:
        host.refused(host.instance(), call, function, why)


def test_bad_instantiations_and_null_instances(host):
    lib = host.lib
    token = host.md.guid.encode()
    for name, tok, n_required, says in [
        (b"x", b"{wrong}", 0, "instantiationToken"),
        (b"x", None, 0, "instantiationToken is NULL"),
        (None, token, 0, "instanceName is NULL"),
        (b"   ", token, 0, "blank"),
        (b"x", token, 1, "requiredIntermediateVariables"),
    ]:
        host.lines.clear()
        c = lib.fmi3InstantiateCoSimulation(name, tok, None, 0, 0, 1, 1, arr(VR, [0]), n_required, None, host.log, None)
        assert not c
        assert len(host.lines) == 1 and host.lines[0][0] == ERROR and says in host.lines[0][2], host.lines
    host.lines.clear()
    assert not lib.fmi3InstantiateModelExchange(b"x", token, None, 0, 0, None, host.log)
    assert len(host.lines) == 1 and "only Co-Simulation" in host.lines[0][2]
    host.lines.clear()
    v = arr(C.c_double, [0.0])
    assert lib.fmi3GetFloat64(None, arr(VR, [0]), 1, v, 1) == ERROR
    assert lib.fmi3ExitInitializationMode(None) == ERROR
    assert lib.fmi3Reset(None) == ERROR
    lib.fmi3FreeInstance(None)
    assert host.lines == []


def test_after_an_error_the_instance_reads_restores_and_resets(host):
    """Terminated after fmi3Error (section 2.3.1): reads still answer, an FMU state taken before
    restores the run, fmi3Reset starts it anew."""
    lib = host.lib
    c = host.started()
    state = C.c_void_p()
    assert lib.fmi3GetFMUState(c, C.byref(state)) == OK
    f = [B() for _ in range(3)]
    t = C.c_double()
    assert lib.fmi3DoStep(c, 0.0, 1e-3, 0, C.byref(f[0]), C.byref(f[1]), C.byref(f[2]), C.byref(t)) == OK
    assert lib.fmi3DoStep(c, 0.5, 1e-3, 0, C.byref(f[0]), C.byref(f[1]), C.byref(f[2]), C.byref(t)) == ERROR
    now = arr(C.c_double, [0.0])
    assert lib.fmi3GetFloat64(c, arr(VR, [TIME_VR]), 1, now, 1) == OK and now[0] == 1e-3
    assert lib.fmi3SetFMUState(c, state) == OK
    assert lib.fmi3DoStep(c, 0.0, 1e-3, 0, C.byref(f[0]), C.byref(f[1]), C.byref(f[2]), C.byref(t)) == OK
    assert lib.fmi3Reset(c) == OK
    assert lib.fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0) == OK
    lib.fmi3FreeInstance(c)
