"""DrillString.fmu and BitRock.fmu pass the checks ASST.fmu passes: FMPy's validator, fmutool,
libcosim, the shipped binary (the 34 fmi2 and 75 fmi3 exports, glibc 2.17, no other library), FMPy simulating with the
defaults; and the coupled system fmu/DrillingSystem.ssp loads in libcosim."""

import pathlib
import subprocess
import sys

import numpy as np
import pytest
from conftest import unpacked
from test_binary import check_glibc_library

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = pathlib.Path(sys.executable).parent
COMPANIONS = ["DrillString", "BitRock"]


@pytest.fixture(scope="module", params=COMPANIONS)
def companion(request, tmp_path_factory):
    path, unzip = unpacked(request.param, tmp_path_factory)
    return request.param, path, unzip


def test_fmpy_validate_reports_no_problems(companion):
    from fmpy.validation import validate_fmu

    _, path, _ = companion
    assert validate_fmu(str(path)) == []
    cli = subprocess.run([BIN / "fmpy", "validate", str(path)], capture_output=True, text=True, timeout=120)
    assert "No problems found." in cli.stdout, cli.stdout + cli.stderr


def test_fmutool_check_exits_zero(companion):
    _, path, _ = companion
    r = subprocess.run([BIN / "fmutool", "-input", str(path), "-check"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr


def test_binary_exports_the_fmi2_and_fmi3_functions_and_needs_only_glibc_2_17(companion):
    name, _, unzip = companion
    so = unzip / "binaries" / "linux64" / f"{name}.so"
    assert so.is_file()
    check_glibc_library(so)


def test_fmpy_simulates_the_defaults(companion):
    from fmpy import simulate_fmu

    name, path, _ = companion
    res = simulate_fmu(str(path), stop_time=2.0, output_interval=1e-3, fmi_call_logger=None)
    for col in res.dtype.names:
        assert np.all(np.isfinite(res[col])), col
    if name == "DrillString":
        # The defaults: the 2-DOF pendulum speed-driven at 5 rad/s from its steady state at 5 rad/s,
        # with no load below: the end turns with the drive.
        assert res["omega_end"] == pytest.approx(5.0, abs=1e-9)
    else:
        # Karnopp with a constant weight on a bit at rest: W_b = W_ob, no torque at zero speed.
        assert res["W_b"] == pytest.approx(5e4)
        assert res["T_b"] == pytest.approx(0.0, abs=1e-9)


def test_libcosim_loads_and_steps_each(companion):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave

    name, path, _ = companion
    ex = CosimExecution.from_step_size(step_size=1_000_000)
    idx = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(path.resolve()), instance_name=name.lower()))
    for _ in range(100):
        assert ex.step()
    assert ex.status().current_time == 100_000_000
    assert idx == 0


def test_the_ssp_holds_the_three_fmus_and_loads_in_libcosim():
    import zipfile

    from libcosimpy.CosimExecution import CosimExecution

    ssp = ROOT / "fmu" / "DrillingSystem.ssp"
    with zipfile.ZipFile(ssp) as z:
        names = set(z.namelist())
    assert names == {"SystemStructure.ssd", "resources/ASST.fmu", "resources/DrillString.fmu", "resources/BitRock.fmu"}
    ex = CosimExecution.from_ssp_file(str(ssp), step_size=1_000_000)
    assert ex.num_slaves() == 3
    for _ in range(10):
        assert ex.step()
