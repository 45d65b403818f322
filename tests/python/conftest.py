"""Shared fixtures of the FMU test suite: the packaged FMU and the model library's exact runs."""

import os
import pathlib
import shutil
import subprocess

import pytest

from asst_accuracy import load_events
from asst_fmu import Model, read_csv

ROOT = pathlib.Path(__file__).resolve().parents[2]

FMU = pathlib.Path(os.environ.get("ASST_FMU", ROOT / "fmu" / "ASST.fmu"))


def sigint_as_at_a_terminal():
    """For `preexec_fn` of a child a test interrupts with SIGINT: the default disposition, as a
    process started at a terminal has. A child inherits an ignored SIGINT (a test run started in
    the background by a non-interactive shell ignores it), and Python then installs no
    KeyboardInterrupt handler, so the interrupt the test sends would never arrive."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def asst_cli() -> list[str]:
    """The `asst` command line of the model library: $ASST_BIN, else built from these sources."""
    if os.environ.get("ASST_BIN"):
        return [os.environ["ASST_BIN"]]
    subprocess.run(["cargo", "build", "--locked", "--quiet", "-p", "asst-cli", "--bin", "asst"], check=True, cwd=ROOT, timeout=1800)
    return [str(ROOT / "target" / "debug" / "asst")]


def unpacked(name: str, tmp_path_factory) -> tuple[pathlib.Path, pathlib.Path]:
    """fmu/<name>.fmu and a fresh directory it is unzipped into."""
    path = ROOT / "fmu" / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with scripts/build-fmu.sh")
    unzip = tmp_path_factory.mktemp(name)
    shutil.unpack_archive(str(path), str(unzip), "zip")
    return path, unzip


@pytest.fixture(scope="session")
def fmu_path() -> pathlib.Path:
    if not FMU.is_file():
        pytest.fail(f"{FMU} is missing: build it with scripts/build-fmu.sh")
    return FMU


@pytest.fixture(scope="session")
def model(fmu_path, tmp_path_factory) -> Model:
    unzip = tmp_path_factory.mktemp("fmu")
    shutil.unpack_archive(str(fmu_path), str(unzip), "zip")
    return Model(fmu_path, unzip)


@pytest.fixture(scope="session")
def exact(tmp_path_factory):
    """exact(name, dt) -> (columns of DIR/<name>.csv, events of DIR/<name>_events.json)."""
    cache = {}
    base = tmp_path_factory.mktemp("exact")

    def run(name: str, dt: float = 1e-3, t_end: float = 5.0):
        key = (name, dt, t_end)
        if key not in cache:
            out = base / f"{name}-{dt}-{t_end}"
            cmd = asst_cli() + ["run", name, "--out", str(out), "--dt", repr(dt), "--t-end", repr(t_end)]
            subprocess.run(cmd, check=True, cwd=ROOT, timeout=600)
            cache[key] = (read_csv(out / f"{name}.csv"), load_events(out / f"{name}_events.json"))
        return cache[key]

    return run
