"""What a coupled run leaves behind: no temporary folder (FMPy's `extract` made three per call and
removed none), after a run, a run that fails, a run interrupted by Ctrl-C, a coupled sweep on a
Dask LocalCluster and python/ssp.py; and libcosim's time series: every step of a run longer than
its default buffer of 10 000 samples.

The code under test gets a temporary directory of its own (TMPDIR, and tempfile's cache of it in
this process), so that other processes' folders do not count, and each test checks that the code
did unpack there while it ran: an empty directory afterwards then means removed, not elsewhere."""

import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import replace

import pytest
from fmpy.fmi1 import FMICallException

import drilling_system as ds
from conftest import ROOT, asst_cli, sigint_as_at_a_terminal

SHORT = replace(ds.CASES["pendulum"], t_end=0.05)


@pytest.fixture
def tmp(tmp_path, monkeypatch):
    """The temporary directory of the code under test, empty."""
    d = tmp_path / "tmp"
    d.mkdir()
    monkeypatch.setenv("TMPDIR", str(d))
    monkeypatch.setattr(tempfile, "tempdir", str(d))
    return d


def contents(d: pathlib.Path) -> list[str]:
    return sorted(p.name for p in d.iterdir())


@pytest.fixture
def seen(tmp, monkeypatch):
    """What the temporary directory held when each FMU instance was made (so a test knows the
    code unpacked there)."""
    seen = []
    make = ds.Component.__init__

    def spy(self, *a, **kw):
        seen.append(contents(tmp))
        make(self, *a, **kw)

    monkeypatch.setattr(ds.Component, "__init__", spy)
    return seen


def test_a_coupled_run_leaves_no_folder(tmp, seen):
    rec = ds.run_fmpy(SHORT)
    assert len(rec["time"]) == 51
    # initial_values and the run make three instances each, from one unpacked copy.
    assert len(seen) == 6 and all(len(s) == 1 for s in seen), seen
    assert contents(tmp) == []


def test_a_failing_run_leaves_no_folder(tmp, seen):
    # A pre-load the tool refuses: fmi2SetReal fails in initialization mode.
    bad = replace(SHORT, tool=dict(SHORT.tool, P=-1.0))
    with pytest.raises(FMICallException):
        ds.run_fmpy(bad)
    assert seen and seen[-1], "the run unpacked the FMUs before it failed"
    assert contents(tmp) == []


def test_an_interrupted_run_leaves_no_folder(tmp):
    """A run of 60 s in another process, interrupted by SIGINT (Ctrl-C) once it has unpacked."""
    code = "import drilling_system as ds; ds.run_fmpy(ds.CASES['pendulum'])"
    env = dict(os.environ, TMPDIR=str(tmp))
    p = subprocess.Popen([sys.executable, "-c", code], env=env, stderr=subprocess.PIPE, text=True,
                         preexec_fn=sigint_as_at_a_terminal)
    try:
        deadline = time.monotonic() + 60
        while not contents(tmp) and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.05)
        assert contents(tmp), "the run never unpacked its FMUs"
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert p.returncode != 0 and "KeyboardInterrupt" in err, err[-2000:]
    assert contents(tmp) == []


def test_writing_the_ssp_leaves_no_folder(tmp, tmp_path):
    out = tmp_path / "DrillingSystem.ssp"
    env = dict(os.environ, TMPDIR=str(tmp))
    r = subprocess.run([sys.executable, str(ROOT / "python" / "ssp.py"), "--out", str(out)], env=env,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert out.is_file()
    assert contents(tmp) == []


def test_a_coupled_sweep_on_a_local_cluster_leaves_no_folder(tmp, tmp_path):
    import coupled_sweep
    import dask
    import distributed

    # Dask's own scratch space elsewhere: the temporary directory holds what the sweep makes.
    with dask.config.set({"temporary-directory": str(tmp_path / "dask")}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                     env={"TMPDIR": str(tmp)}) as cluster, \
            distributed.Client(cluster) as client:
        # The workers' temporary directory is the test's.
        assert set(client.run(tempfile.gettempdir).values()) == {str(tmp)}
        path = coupled_sweep.sweep("pendulum", ["--grid", "tool.P=3e4:5e4:3"], tmp_path / "sweep", client,
                                   fixed={"t_end": 0.05}, chunk=1, asst=asst_cli()[0])
    rows = path.read_text().splitlines()[1:]
    assert len(rows) == 3 and all(r.endswith(",ok") for r in rows), rows
    assert contents(tmp) == []


def test_libcosim_records_every_step_of_a_run_longer_than_its_default_buffer():
    # 10 500 steps: the time-series observer's default buffer keeps the last 10 000.
    case = replace(ds.CASES["pendulum"], t_end=10.5)
    rec = ds.run_libcosim(case)
    n = 10_500
    assert len(rec["step"]) == n + 1
    assert list(rec["step"][1:]) == list(range(1, n + 1))
    for _, _, col in ds.RECORD:
        assert all(map(lambda x: x == x, rec[col][1:])), col
