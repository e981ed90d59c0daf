"""Parameter sweeps and the study executor: locally, in a process pool and on a real Dask cluster."""

import csv
import os
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import sph1d
from sph1d.cli import main
from sph1d.io import read_run
from sph1d.verify.executor import DaskExecutor, InlineExecutor, LocalExecutor, make_executor
from sph1d.verify.studies import run_one, warm_up
from sph1d.verify.sweep import parse_vary, plan, read_sweep_table, run_key

SOD = ["--t-end", "0.05"]
VARY = {"particles.n": [60, 120], "sph.alpha": [0.5, 1.0]}
RESULTS = ("l1_rho", "mass_change", "energy_imbalance", "steps")


@pytest.fixture(scope="module")
def cluster():
    """A real Dask scheduler and two single-threaded workers (``dask scheduler``, ``dask worker``, no nanny)
    on 127.0.0.1, in processes of their own with this session's environment (its numba cache among it).
    The workers start loading the compiled code at once, while the tests that do not need them run."""
    distributed = pytest.importorskip("distributed")
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL, "env": dict(os.environ)}
    processes = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                   "--port", str(port), "--no-dashboard"], **quiet)]
    try:
        processes += [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1",
                                        "--no-nanny", "--no-dashboard", "--host", "127.0.0.1"], **quiet) for _ in range(2)]
        with distributed.Client(address, timeout=120) as client:
            client.wait_for_workers(2, timeout=120)
            loading = [client.submit(warm_up, small_sod(), workers=[worker], pure=False)
                       for worker in client.scheduler_info()["workers"]]
            yield address, client
            del loading
    finally:  # nothing of theirs to keep: SIGKILL (a graceful close of a cluster that lost a worker takes long)
        for process in processes:
            process.kill()
        for process in processes:
            process.wait()


def test_executor_choice(monkeypatch, cluster):  # first: it starts the cluster
    assert isinstance(make_executor(workers=1), InlineExecutor)
    assert isinstance(make_executor(workers=2), LocalExecutor)
    monkeypatch.setenv("SPH1D_SCHEDULER", cluster[0])
    with make_executor() as executor:
        assert isinstance(executor, DaskExecutor) and executor.workers == 2
    with pytest.raises(sph1d.ConfigError, match="at least 1 worker"):
        make_executor(workers=0)


def small_sod(**changes):
    config = sph1d.load_config("sod", n=60, t_end=0.05)
    for dotted, value in changes.items():
        section, key = dotted.split(".")
        setattr(getattr(config, section), key, value)
    return config


def test_vary_values_are_toml_literals():
    assert parse_vary("n=100,200") == ("particles.n", [100, 200])
    assert parse_vary("sph.scheme=paper,classic") == ("sph.scheme", ["paper", "classic"])
    assert parse_vary('sph.scheme="paper", "best"') == ("sph.scheme", ["paper", "best"])
    assert parse_vary("time.outputs=[0.01,0.02],[0.03]") == ("time.outputs", [[0.01, 0.02], [0.03]])
    with pytest.raises(sph1d.ConfigError, match="KEY=V1,V2"):
        parse_vary("sph.alpha")


def test_plan_is_the_product_or_the_zip_and_checks_every_value():
    config = small_sod()
    runs = plan(config, VARY)
    assert [r.values for r in runs] == [{"particles.n": n, "sph.alpha": a} for n in (60, 120) for a in (0.5, 1.0)]
    assert [(r.config.particles.n, r.config.sph.alpha) for r in runs] == [(60, 0.5), (60, 1.0), (120, 0.5), (120, 1.0)]
    assert len({r.key for r in runs}) == 4 and runs[0].key == run_key(small_sod(**{"sph.alpha": 0.5}))
    zipped = plan(config, VARY, zip=True)
    assert [(r.config.particles.n, r.config.sph.alpha) for r in zipped] == [(60, 0.5), (120, 1.0)]
    with pytest.raises(sph1d.ConfigError, match="same length"):
        plan(config, {"particles.n": [60, 120], "sph.alpha": [1.0]}, zip=True)
    with pytest.raises(sph1d.ConfigError, match="particles.n = 5 is too few"):
        plan(config, {"particles.n": [60, 5]})
    with pytest.raises(sph1d.ConfigError, match="unknown key 'sph.alfa'"):
        plan(config, {"sph.alfa": [1.0]})
    with pytest.raises(sph1d.ConfigError, match="same run twice"):
        plan(config, {"particles.n": [60, 60]})


def test_sweep_table_of_a_toml_file(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text('[problem]\nname = "sod"\n[time]\nt_end = 0.05\n[particles]\nn = 60\n'
                    "[sweep]\nzip = true\n[sweep.vary]\nn = [60, 120]\nsph.alpha = [0.5, 1.0]\n")
    rows = sph1d.sweep(str(path), workers=1, progress=False)
    assert [(r["particles.n"], r["sph.alpha"], r["status"]) for r in rows] == [(60, 0.5, "complete"), (120, 1.0, "complete")]
    assert rows[1]["l1_rho"] < rows[0]["l1_rho"]  # more particles, closer to the exact solution
    with pytest.raises(sph1d.ConfigError, match="sweep.vary.sph.alpha = 1.0: expected a non-empty list"):
        read_sweep_table({"vary": {"sph": {"alpha": 1.0}}}, "study.toml")
    with pytest.raises(sph1d.ConfigError, match="unknown key"):
        read_sweep_table({"varry": {}}, "study.toml")


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    """The small sweep on local worker processes (two), with its files."""
    outdir = tmp_path_factory.mktemp("local") / "sweep"
    assert main(["sweep", "sod", "--vary", "n=60,120", "--vary", "sph.alpha=0.5,1.0", *SOD,
                 "-o", str(outdir), "--workers", "2", "-q"]) == 0
    return outdir, read_csv(outdir / "sweep.csv")


def test_small_sweep_writes_rows_runs_and_chart(local_sweep):
    outdir, rows = local_sweep
    assert list(rows[0]) == ["key", "particles.n", "sph.alpha", "l1_rho", "mass_change", "energy_imbalance", "steps",
                             "wall_time", "status", "message", "h5", "compared_with"]
    assert [(int(r["particles.n"]), float(r["sph.alpha"])) for r in rows] == [(60, 0.5), (60, 1.0), (120, 0.5), (120, 1.0)]
    assert all(r["status"] == "complete" and r["compared_with"] == "exact (riemann)" for r in rows)
    for row in rows:
        run = read_run(outdir / row["h5"])
        assert run.status == "complete" and run.config.sph.alpha == float(row["sph.alpha"])
        assert run.config.particles.n == int(row["particles.n"]) and run.config.engine.threads == 1  # side by side
        run.config.engine.threads = 0
        assert run_key(run.config) == row["key"]  # the key is of the configuration as given
        assert abs(float(row["mass_change"])) < 1e-12 and int(row["steps"]) > 0
    by = {(int(r["particles.n"]), float(r["sph.alpha"])): float(r["l1_rho"]) for r in rows}
    assert by[120, 0.5] < by[60, 0.5] and by[120, 1.0] < by[60, 1.0]
    assert (outdir / "sweep.png").stat().st_size > 0


def test_resume_skips_complete_rows_and_redoes_failed_and_missing(local_sweep, tmp_path):
    source, rows = local_sweep
    outdir = tmp_path / "sweep"
    (outdir / "runs").mkdir(parents=True)
    for row in rows:
        os.link(source / row["h5"], outdir / row["h5"])
    edited = [dict(row) for row in rows]
    edited[1].update(status="failed", message="SimulationError: invented")
    with open(outdir / "sweep.csv", "w", newline="") as fh:  # row 3 missing, row 2 failed
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows([edited[k] for k in (0, 1, 3)])
    before = {row["key"]: (outdir / row["h5"]).stat().st_mtime_ns for row in rows}
    records = sph1d.sweep(small_sod(), VARY, outdir=outdir, workers=1, progress=False)
    again = read_csv(outdir / "sweep.csv")
    assert [r["key"] for r in again] == [r["key"] for r in rows] == [r["key"] for r in records]
    assert all(r["status"] == "complete" for r in again)
    for k in (0, 3):  # reused as they were: the same wall time, the same file
        assert again[k] == rows[k] and (outdir / rows[k]["h5"]).stat().st_mtime_ns == before[rows[k]["key"]]
    for k in (1, 2):  # run again: the same numbers, a new file
        assert [again[k][name] for name in RESULTS] == [rows[k][name] for name in RESULTS]
        assert (outdir / rows[k]["h5"]).stat().st_mtime_ns != before[rows[k]["key"]]
    chart = (outdir / "sweep.png").stat().st_mtime_ns
    assert sph1d.sweep(small_sod(), VARY, outdir=outdir, workers=1, progress=False) == records  # nothing left to run
    assert read_csv(outdir / "sweep.csv") == again and (outdir / "sweep.png").stat().st_mtime_ns == chart


def test_a_failed_run_is_a_row_with_its_message(tmp_path):
    """A time step collapsing at once (time.dt_min = 0.5 of the run) fails in its worker; the sweep goes on."""
    code = main(["sweep", "sod", "--vary", "time.dt_min=1e-12,0.5", "-n", "60", *SOD, "-o", str(tmp_path), "--workers", "2",
                 "-q", "--no-plot"])
    rows = read_csv(tmp_path / "sweep.csv")
    assert code == 3
    assert [r["status"] for r in rows] == ["complete", "failed"]
    assert rows[1]["message"].startswith("SimulationError: time step collapsed") and rows[1]["l1_rho"] == "nan"
    assert read_run(tmp_path / rows[1]["h5"]).status.startswith("failed: time step collapsed")


def final_arrays(summary):
    f = summary.final
    return np.concatenate([f.r, f.rho, f.u, f.e, f.h, [summary.steps]])




def test_same_numbers_in_process_in_a_pool_and_on_dask(cluster):
    address, _ = cluster
    configs = [small_sod(**{"sph.alpha": 0.5}), small_sod(**{"particles.n": 90})]
    alone = [final_arrays(run_one(c)) for c in configs]
    with InlineExecutor() as inline, LocalExecutor(2) as pool, DaskExecutor(address) as dask:
        for executor in (inline, pool, dask):
            for got, expected in zip(executor.map(run_one, configs), alone):
                assert np.array_equal(final_arrays(got), expected), executor.name
            for got, expected in zip(executor.submit(run_one, configs).results(), alone):
                assert np.array_equal(final_arrays(got), expected), executor.name


def _mark(path):
    path.write_text("ran")
    return path.name


def _die_once(path):
    """Kill the worker process the first time, then return 7."""
    if not path.exists():
        path.write_text("died")
        os._exit(3)
    return 7


def test_submitted_runs_start_at_once_on_the_workers_and_are_asked_for_later(tmp_path):
    marks = [tmp_path / f"run{k}" for k in range(3)]
    with LocalExecutor(2) as pool:
        batch = pool.submit(_mark, marks)
        deadline = time.monotonic() + 120
        while not all(m.exists() for m in marks) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert all(m.exists() for m in marks)  # before results() was called
        done = []
        assert batch.results(done=done.append) == ["run0", "run1", "run2"]
        assert sorted(done) == [0, 1, 2]  # each run reported once as it ended
    with InlineExecutor() as inline:  # one process: the runs run when asked
        marks = [tmp_path / "inline0", tmp_path / "inline1"]
        batch = inline.submit(_mark, marks)
        assert not marks[0].exists()
        done = []
        assert batch.results(done=done.append) == ["inline0", "inline1"] and marks[0].exists()
        assert done == [0, 1]


def test_a_submitted_run_whose_worker_died_runs_again(tmp_path):
    with LocalExecutor(2) as pool:
        flag = tmp_path / "died"
        done = []
        assert pool.submit(_die_once, [flag]).results(done=done.append) == [7]
        assert done == [0]  # reported once, when it ran again
        assert flag.read_text() == "died"
        assert pool.map(_mark, [flag.with_name("after")]) == ["after"]  # the pool works on


def test_a_submitted_run_that_fails_raises_its_error_when_asked():
    with LocalExecutor(2) as pool:
        batch = pool.submit(run_one, [small_sod(**{"particles.n": 2})])
        with pytest.raises(sph1d.ConfigError, match="particles.n"):
            batch.results()


def test_sweep_through_the_scheduler_gives_the_local_rows(cluster, local_sweep, tmp_path):
    address, _ = cluster
    outdir = tmp_path / "sweep"
    assert main(["sweep", "sod", "--vary", "n=60,120", "--vary", "sph.alpha=0.5,1.0", *SOD, "-o", str(outdir),
                 "--scheduler", address, "-q", "--no-plot"]) == 0
    rows = read_csv(outdir / "sweep.csv")
    expected = local_sweep[1]
    assert [r["key"] for r in rows] == [r["key"] for r in expected]
    for got, want in zip(rows, expected):
        assert [got[name] for name in RESULTS] == [want[name] for name in RESULTS] and got["status"] == "complete"
        assert read_run(outdir / got["h5"]).status == "complete"


def test_a_worker_killed_during_a_sweep_loses_only_its_run(cluster, tmp_path):
    """SIGKILL to the worker process running a run: the scheduler gives that run to the other worker.
    (The last test of the cluster: one worker is left.)"""
    address, client = cluster
    config = sph1d.load_config("sod", n=150, t_end=0.1)
    vary = {"sph.alpha": [0.5, 1.0, 1.5, 2.0]}
    pids = client.run(os.getpid)
    killed = []

    def kill_a_busy_worker():
        deadline = time.monotonic() + 60
        while not killed and time.monotonic() < deadline:
            busy = [address for address, keys in client.processing().items() if keys and address in pids]
            if busy:
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed.append(busy[0])
            time.sleep(0.05)

    killer = threading.Thread(target=kill_a_busy_worker)
    killer.start()
    try:
        rows = sph1d.sweep(config, vary, scheduler=address, outdir=tmp_path, plot=False, progress=False)
    finally:
        killer.join()
    assert killed and killed[0] not in client.scheduler_info()["workers"]
    assert [r["status"] for r in rows] == ["complete"] * 4
    expected = sph1d.sweep(config, vary, workers=1, progress=False)
    for got, want in zip(rows, expected):
        assert [got[name] for name in RESULTS] == [want[name] for name in RESULTS]


def test_run_errors_travel_back_from_a_worker_with_their_fields():
    import pickle

    from sph1d.engine.simulation import RunInterrupted, SimulationError

    error = pickle.loads(pickle.dumps(SimulationError("time step collapsed", t=0.25, step=7)))
    assert type(error) is SimulationError and str(error) == "time step collapsed" and (error.t, error.step) == (0.25, 7)
    stop = pickle.loads(pickle.dumps(RunInterrupted("stopped", signal="SIGTERM", t=0.5, step=3, last_state=None)))
    assert type(stop) is RunInterrupted and (stop.signal, stop.t, stop.step) == ("SIGTERM", 0.5, 3)
