"""Coupled sweeps on Dask: python/asst_sweep.py runs the chunks of `asst sweep --ssp` on a
LocalCluster (each chunk the same command with --indices) and merges them into the file that
`asst sweep --ssp` writes alone, byte for byte, whatever the chunks."""

import os
import subprocess
import sys

from conftest import ROOT, asst_cli

SSP = str(ROOT / "fmu" / "DrillingSystem.ssp")
DESIGN = ["--ssp", SSP, "--grid", "tool.P=2e4:1e9:2", "--grid", "rock.W_ob=4e4:6e4:3", "--t-end", "4"]


def test_a_coupled_sweep_on_dask_is_the_local_one(tmp_path):
    asst = asst_cli()[0]
    local = subprocess.run([asst, "sweep", *DESIGN, "--out", str(tmp_path / "local")],
                           capture_output=True, text=True, timeout=900)
    assert local.returncode == 0, local.stderr
    env = dict(os.environ, ASST_BIN=asst)
    dask = subprocess.run([sys.executable, "-m", "asst_sweep", *DESIGN, "--out", str(tmp_path / "dask"),
                           "--local", "2", "--chunk", "2"], capture_output=True, text=True, timeout=900, env=env)
    assert dask.returncode == 0, dask.stderr
    a = (tmp_path / "local" / "sweep.csv").read_text()
    b = (tmp_path / "dask" / "sweep.csv").read_text()
    assert a == b
    rows = a.splitlines()[1:]
    assert len(rows) == 6 and all(r.endswith(",ok") for r in rows), rows
