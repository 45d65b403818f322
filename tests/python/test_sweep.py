"""The distributed sweep (python/asst_sweep.py) on a dask.distributed LocalCluster of
two workers: the merged files are byte for byte the local `asst sweep`'s, also when a worker is
killed mid-run, and a bad design is refused before any chunk is sent."""

import os
import re
import signal
import subprocess
import sys
import time

import distributed
import pytest

import asst_sweep
from conftest import asst_cli, sigint_as_at_a_terminal

DESIGN = ["--t-end", "0.5", "--grid", "P=2e4:1.5e5:6", "--random", "mu=0.1:0.3", "--samples", "20", "--seed", "5"]


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster, distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    """The same design run locally by `asst sweep`: (sweep.csv, sweep.json) as bytes."""
    out = tmp_path_factory.mktemp("local") / "sweep"
    subprocess.run(asst_cli() + ["sweep", *DESIGN, "--out", str(out)], check=True, timeout=600)
    return (out / "sweep.csv").read_bytes(), (out / "sweep.json").read_bytes()


def test_the_merged_files_are_the_local_run(client, local, tmp_path):
    out = tmp_path / "dask"
    seen = []
    path = asst_sweep.sweep(DESIGN, out, client, chunk=7, asst=asst_cli()[0], on_chunk=lambda d, n: seen.append((d, n)))
    assert path.read_bytes() == local[0]
    assert (out / "sweep.json").read_bytes() == local[1]
    assert seen[-1] == (18, 18) and len(seen) == 18  # 120 points in chunks of 7
    assert not (out / "chunks").exists()
    # Done is done: a rerun sends nothing and changes nothing.
    again = asst_sweep.sweep(DESIGN, out, client, chunk=7, asst=asst_cli()[0], on_chunk=lambda d, n: 1 / 0)
    assert again.read_bytes() == local[0]


def test_a_worker_killed_mid_run_loses_nothing_and_counts_nothing_twice(client, local, tmp_path):
    out = tmp_path / "dask"
    pids = client.run(os.getpid)
    killed = []

    def kill_one(done, total):
        # A worker with a chunk in flight (the scheduler's view), killed as a machine dies.
        busy = [w for w, keys in client.processing().items() if keys and w in pids]
        if not killed and busy:
            victim = pids[busy[0]]
            os.kill(victim, signal.SIGKILL)
            killed.append((victim, done, total))

    path = asst_sweep.sweep(DESIGN, out, client, chunk=3, asst=asst_cli()[0], on_chunk=kill_one)
    assert killed, "no worker was ever busy when a chunk came back"
    victim, done, total = killed[0]
    assert done < total, "the worker was killed after the last chunk"
    with pytest.raises(ProcessLookupError):
        os.kill(victim, 0)
    # The nanny replaced the worker, the scheduler reran its chunks: the file is whole and equal.
    assert path.read_bytes() == local[0]
    indices = [int(line.split(",", 1)[0]) for line in path.read_text().splitlines()[1:]]
    assert indices == list(range(120))

    def rerun_chunks(dask_scheduler):
        starts = {}
        for key, _, finish, *_ in dask_scheduler.transition_log:
            if str(key).startswith("asst-sweep-") and finish == "processing":
                starts[key] = starts.get(key, 0) + 1
        return sorted(k for k, n in starts.items() if n > 1)

    rerun = client.run_on_scheduler(rerun_chunks)
    assert rerun, "no chunk was in flight on the killed worker"
    client.wait_for_workers(2, timeout=60)


def test_a_kept_chunk_is_not_run_again(client, local, tmp_path):
    """A rerun after a stop sends only the chunks still missing (here: all but the first two)."""
    out = tmp_path / "dask"
    out.mkdir()
    (out / "sweep.json").write_text(asst_sweep.plan(asst_cli()[0], DESIGN))
    (out / "chunks").mkdir()
    for a, b in [(0, 50), (50, 100)]:
        (out / "chunks" / f"{a}-{b}.csv").write_text(asst_sweep.run_chunk(asst_cli()[0], DESIGN, a, b))
    seen = []
    path = asst_sweep.sweep(DESIGN, out, client, chunk=50, asst=asst_cli()[0], on_chunk=lambda d, n: seen.append(d))
    assert seen == [3]
    assert path.read_bytes() == local[0]


def test_bad_designs_are_refused_before_any_chunk(client, tmp_path):
    for args, says in [
        (["--grid", "P=2e4:1e4:3"], "--grid P: LO = 20000 > HI = 10000"),
        (["--grid", "Q=1:2:3"], "unknown parameter 'Q'"),
        (["--grid", "P=1e4:2e4:2", "--indices", "0:1"], "--indices is the entry point's own"),
    ]:
        with pytest.raises(asst_sweep.SweepError, match=says.replace("(", r"\(")):
            asst_sweep.sweep(args, tmp_path / "never", client, asst=asst_cli()[0])
        assert not (tmp_path / "never").exists()


def test_the_command_line_runs_on_a_local_cluster(local, tmp_path):
    out = tmp_path / "cli"
    env = dict(os.environ, ASST_BIN=asst_cli()[0])
    done = subprocess.run(
        [sys.executable, "-m", "asst_sweep", *DESIGN, "--out", str(out), "--local", "2", "--chunk", "40"],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    assert "sweep: 120 points" in done.stdout
    assert (out / "sweep.csv").read_bytes() == local[0]
    bad = subprocess.run(
        [sys.executable, "-m", "asst_sweep", "--grid", "X=1:2:2", "--out", str(out / "x"), "--local", "1"],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert bad.returncode == 2 and bad.stderr.startswith("error: --grid: unknown parameter 'X'"), bad.stderr


def test_a_coupled_sweep_is_the_coupled_runs_point_by_point(client, tmp_path):
    """python/coupled_sweep.py: each row is the stick-slip measures of the coupled system's own
    master run at that point (drilling_system.run_fmpy, the real FMUs through FMPy), the case
    built here by hand. Over 20 s the tool with P = 40 kN activates during the bit's breakaways
    (docs/coupling.md) and the rigid one (P = 1e9 N) never does: the swept value reaches the FMU."""
    from dataclasses import replace

    import coupled_sweep
    import drilling_system as ds

    design = ["--grid", "tool.P=4e4:1e9:2", "--grid", "omega_td=2:2:1"]
    path = coupled_sweep.sweep("pendulum", design, tmp_path / "c", client, {"t_end": 20.0}, chunk=1, asst=asst_cli()[0])
    lines = path.read_text().splitlines()
    assert lines[0] == "index,tool.P,omega_td," + ",".join(coupled_sweep.METRICS) + ",status"
    assert [line.split(",")[:3] for line in lines[1:]] == [["0", "40000.0", "2.0"], ["1", "1000000000.0", "2.0"]]
    base = ds.CASES["pendulum"]
    for line in lines[1:]:
        f = line.split(",")
        case = replace(base, tool={**base.tool, "P": float(f[1])}, omega_td=float(f[2]), t_end=20.0)
        m = ds.metrics(ds.run_fmpy(case, "gauss-seidel"))
        assert f[3:-1] == [repr(m[k]) for k in coupled_sweep.METRICS] and f[-1] == "ok", line
    activated = [float(line.split(",")[3 + coupled_sweep.METRICS.index("time_activated")]) for line in lines[1:]]
    assert activated[0] > 0.0 and activated[1] == 0.0, activated


def test_a_coupled_sweep_refuses_unknown_names_and_fractional_integers(client, tmp_path):
    import coupled_sweep

    for design, fixed, says in [
        (["--grid", "tool.Q=1:2:2"], {}, "unknown name 'tool.Q'"),
        (["--grid", "pipe.P=1:2:2"], {}, "unknown name 'pipe.P'"),
        (["--random", "string.N=2:30", "--samples", "3"], {}, "string.N = "),
        (["--grid", "tool.P=4e4:5e4:2"], {"string.N": 2.5}, "--set string.N = 2.5"),
        (["--grid", "tool.P=5e4:4e4:2"], {}, "--grid tool.P: LO = 50000 > HI = 40000"),
    ]:
        with pytest.raises(asst_sweep.SweepError, match=re.escape(says)):
            coupled_sweep.sweep("pendulum", design, tmp_path / "never", client, fixed, asst=asst_cli()[0])
        assert not (tmp_path / "never").exists()


def _driver(args, env=None, timeout=120):
    env = dict(os.environ, ASST_BIN=asst_cli()[0], **(env or {}))
    return subprocess.run([sys.executable, "-m", "asst_sweep", *args], capture_output=True, text=True, env=env,
                          timeout=timeout)


@pytest.mark.parametrize("args, says", [
    (["--local", "0", "--grid", "P=1:2:2"], "error: --local 0 is invalid: allowed a number of workers >= 1"),
    (["--local", "1", "--chunk", "0", "--grid", "P=1:2:2"], "error: --chunk 0 is invalid"),
    (["--local", "1", "--grid", "K_B=1:2:2"], "error: --grid: unknown parameter 'K_B': did you mean 'K_b'?"),
    (["--local", "1", "--coupled", "pendulum", "--grid", "tool.P=2e4:8e4:2", "--set", "t_end=-5"],
     "error: --set t_end = -5.0 is invalid: allowed a finite number > 0"),
    (["--local", "1", "--coupled", "pendulum", "--grid", "tool.Q=2e4:8e4:2"], "error: unknown name 'tool.Q': allowed"),
    (["--local", "1", "--coupled", "pendulum", "--grid", "tool.p=2e4:8e4:2"],
     "error: unknown name 'tool.p': did you mean 'tool.P'?"),
    (["--local", "1", "--coupled", "pendulum", "--grid", "tool.e_return=0:2:3"],
     "error: point 2: tool.e_return = 2.0 is invalid: tool.e_return takes values in [0, 1]"),
    (["--local", "1", "--coupled", "pendulm", "--grid", "tool.P=2e4:8e4:2"], "error: --coupled: unknown case 'pendulm'"),
    (["--scheduler", "tcp://127.0.0.1:1", "--grid", "P=1:2:2"], "error: no Dask scheduler answers at tcp://127.0.0.1:1"),
    (["--local"], "error: argument --local: expected one argument"),
])
def test_every_bad_input_of_the_driver_is_one_line_before_a_cluster_starts(tmp_path, args, says):
    started = time.monotonic()
    done = _driver([*args, "--out", str(tmp_path / "never")])
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith(says) and done.stderr.count("\n") == 1, done.stderr
    assert "Traceback" not in done.stderr and not (tmp_path / "never").exists()
    # The unreachable scheduler waits its 10 s, no more; the others start no cluster at all.
    assert time.monotonic() - started < 25


def test_ctrl_c_keeps_the_chunks_says_so_and_the_same_command_resumes(local, tmp_path):
    """Ctrl-C at a terminal reaches the whole process group (driver, LocalCluster workers and the
    asst runs): the driver exits 130 with one true line, and the rerun reuses what it kept."""
    out = tmp_path / "cut"
    args = [*DESIGN, "--out", str(out), "--local", "2", "--chunk", "1"]
    env = dict(os.environ, ASST_BIN=asst_cli()[0])
    child = subprocess.Popen([sys.executable, "-m", "asst_sweep", *args], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env, start_new_session=True,
                             preexec_fn=sigint_as_at_a_terminal)
    deadline = time.monotonic() + 120
    while len(list((out / "chunks").glob("*.csv"))) < 3:
        assert time.monotonic() < deadline and child.poll() is None, "no chunk kept"
        time.sleep(0.02)
    os.killpg(child.pid, signal.SIGINT)
    _, err = child.communicate(timeout=120)
    assert child.returncode == 130, err
    kept = len(list((out / "chunks").glob("*.csv")))
    assert err.strip().splitlines()[-1] == f"interrupted: {kept} of 120 chunks are kept in {out / 'chunks'}; the same command resumes", err
    assert "Traceback" not in err and "asst-sweep-" not in err, err
    again = _driver(args)
    assert again.returncode == 0, again.stderr
    assert f"resuming {out}: {kept} of 120 chunks ({kept} of 120 points) are kept in {out / 'chunks'}, {120 - kept} to run" in again.stderr
    assert (out / "sweep.csv").read_bytes() == local[0]


def test_a_sweep_on_dask_prints_its_progress_in_a_log(tmp_path):
    done = _driver([*DESIGN, "--out", str(tmp_path / "p"), "--local", "1", "--chunk", "10"], {"ASST_PROGRESS": "0.01"})
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.startswith("sweep: ")]
    assert lines, done.stderr
    for line in lines:
        assert re.fullmatch(r"sweep: \d+ of 12 chunks \(\d+ %\), [\d.]+ chunks/s, .+ left", line), line
