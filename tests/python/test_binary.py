"""Checks of the shipped binary, binaries/linux64/ASST.so inside fmu/ASST.fmu (DESIGN.md pitfalls 1, 10),
which fmu/fmi3/ASST.fmu ships too: the 34 functions of FMI 2.0 and the 75 of FMI 3.0."""

import pathlib
import re
import subprocess

import pytest

# The FMI 2.0 common API (25 functions) and the co-simulation API (9 functions).
FMI2_FUNCTIONS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep",
    "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
}  # fmt: skip

# Every function of FMI 3.0's fmi3Functions.h (section 2.5: an FMU implements all of them), which
# the same binary exports for fmu/fmi3/ (docs/fmi3.md).
FMI3_FUNCTIONS = {
    "fmi3ActivateModelPartition", "fmi3CompletedIntegratorStep", "fmi3DeserializeFMUState",
    "fmi3DoStep", "fmi3EnterConfigurationMode", "fmi3EnterContinuousTimeMode", "fmi3EnterEventMode",
    "fmi3EnterInitializationMode", "fmi3EnterStepMode", "fmi3EvaluateDiscreteStates",
    "fmi3ExitConfigurationMode", "fmi3ExitInitializationMode", "fmi3FreeFMUState",
    "fmi3FreeInstance", "fmi3GetAdjointDerivative", "fmi3GetBinary", "fmi3GetBoolean",
    "fmi3GetClock", "fmi3GetContinuousStateDerivatives", "fmi3GetContinuousStates",
    "fmi3GetDirectionalDerivative", "fmi3GetEventIndicators", "fmi3GetFMUState", "fmi3GetFloat32",
    "fmi3GetFloat64", "fmi3GetInt16", "fmi3GetInt32", "fmi3GetInt64", "fmi3GetInt8",
    "fmi3GetIntervalDecimal", "fmi3GetIntervalFraction", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfContinuousStates", "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfVariableDependencies", "fmi3GetOutputDerivatives", "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction", "fmi3GetString", "fmi3GetUInt16", "fmi3GetUInt32", "fmi3GetUInt64",
    "fmi3GetUInt8", "fmi3GetVariableDependencies", "fmi3GetVersion", "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange", "fmi3InstantiateScheduledExecution", "fmi3Reset",
    "fmi3SerializeFMUState", "fmi3SerializedFMUStateSize", "fmi3SetBinary", "fmi3SetBoolean",
    "fmi3SetClock", "fmi3SetContinuousStates", "fmi3SetDebugLogging", "fmi3SetFMUState",
    "fmi3SetFloat32", "fmi3SetFloat64", "fmi3SetInt16", "fmi3SetInt32", "fmi3SetInt64",
    "fmi3SetInt8", "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction", "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction", "fmi3SetString", "fmi3SetTime", "fmi3SetUInt16", "fmi3SetUInt32",
    "fmi3SetUInt64", "fmi3SetUInt8", "fmi3Terminate", "fmi3UpdateDiscreteStates",
}  # fmt: skip
assert len(FMI3_FUNCTIONS) == 75
# What the one binary of each FMU exports: both standards' functions, nothing else.
EXPORTED = FMI2_FUNCTIONS | FMI3_FUNCTIONS

# glibc's own libraries and libgcc_s. Before glibc 2.34 the pthread and dl functions live in
# libpthread.so.0 and libdl.so.2, which every glibc system has: a binary for glibc 2.17 that uses
# threads or thread-locals needs them (they are empty stubs from 2.34 on).
ALLOWED_NEEDED = {
    "libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2",
    "libpthread.so.0", "libdl.so.2", "librt.so.1",
}  # fmt: skip
MAX_GLIBC = (2, 17)


@pytest.fixture(scope="module")
def so(model) -> pathlib.Path:
    path = pathlib.Path(model.unzipdir) / "binaries" / "linux64" / "ASST.so"
    assert path.is_file(), "binaries/linux64/ASST.so missing in the FMU"
    return path


def tool(*args) -> str:
    return subprocess.run(args, capture_output=True, text=True, check=True, timeout=60).stdout


def check_glibc_library(so, allowed_needed=ALLOWED_NEEDED):
    """The checks of a shipped ELF library in one: it defines exactly the 34 fmi2 and the 75 fmi3
    functions, needs no library outside `allowed_needed`, and no glibc symbol newer than MAX_GLIBC."""
    exported = {
        ln.split()[2].split("@")[0]
        for ln in tool("nm", "-D", "--defined-only", str(so)).splitlines()
        if len(ln.split()) >= 3 and ln.split()[1] == "T"
    }
    assert exported == EXPORTED, (sorted(EXPORTED - exported), sorted(exported - EXPORTED))
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", tool("readelf", "-d", str(so))))
    assert needed and needed <= allowed_needed, sorted(needed - allowed_needed)
    versions = {tuple(int(x) for x in m.groups() if x is not None)
                for m in re.finditer(r"GLIBC_(\d+)\.(\d+)(?:\.(\d+))?", tool("objdump", "-T", str(so)))}
    assert versions and all(v[:2] <= MAX_GLIBC for v in versions), sorted(versions)


def test_exactly_the_34_fmi2_and_75_fmi3_functions_are_exported(so):
    assert len(FMI2_FUNCTIONS) == 34
    exported = set()
    for line in tool("nm", "-D", "--defined-only", str(so)).splitlines():
        parts = line.split()
        if len(parts) >= 3:
            exported.add(parts[2].split("@")[0])
    assert exported == EXPORTED, (
        f"missing {sorted(EXPORTED - exported)}, extra {sorted(exported - EXPORTED)}"
    )
    functions = {
        ln.split()[2] for ln in tool("nm", "-D", "--defined-only", str(so)).splitlines() if ln.split()[1] == "T"
    }
    assert functions == EXPORTED


def test_only_glibc_and_libgcc_dynamic_dependencies(so):
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", tool("readelf", "-d", str(so))))
    assert needed, "readelf found no NEEDED entries: not a dynamic library?"
    assert needed <= ALLOWED_NEEDED, f"unexpected dependencies {sorted(needed - ALLOWED_NEEDED)}"
    assert "libc.so.6" in needed


def test_no_symbol_needs_a_glibc_newer_than_2_17(so):
    versions = set()
    for m in re.finditer(r"GLIBC_(\d+)\.(\d+)(?:\.(\d+))?", tool("objdump", "-T", str(so))):
        versions.add(tuple(int(x) for x in m.groups() if x is not None))
    assert versions, "objdump -T shows no versioned glibc symbol"
    too_new = sorted(v for v in versions if v[:2] > MAX_GLIBC)
    assert not too_new, f"symbols need GLIBC {too_new}"
    # Every symbol version the binary asks for, for the record.
    print("glibc versions needed:", sorted(versions)[-3:])


def test_binary_is_x86_64_elf_shared_object(so):
    header = tool("readelf", "-h", str(so))
    assert "DYN" in header and "X86-64" in header
