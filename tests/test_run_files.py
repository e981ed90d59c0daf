"""A run's files are never lost: partial names moved into place, no overwriting without --overwrite,
one writer per name, a clean stop on SIGINT/SIGTERM and on a full disk, readers during a run."""

import csv
import os
import resource
import signal
import subprocess
import sys
import threading
import time

import h5py
import numpy as np
import pytest

import sph1d
from sph1d.cli import main
from sph1d.config import ConfigError
from sph1d.io import RunFiles, SnapshotWriter, read_run

RUN = [sys.executable, "-m", "sph1d", "run"]


def _rows(path):
    with open(path) as fh:
        return list(csv.reader(fh))[1:]


# -- RunFiles -----------------------------------------------------------------------


def test_an_output_directory_that_is_a_file_or_under_a_file_is_refused(tmp_path):
    (tmp_path / "plain").write_text("x")
    with pytest.raises(ConfigError, match="is a file"):
        RunFiles(tmp_path / "plain", "sod")
    with pytest.raises(ConfigError, match="cannot be created"):
        RunFiles(tmp_path / "plain" / "below", "sod")


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_an_unwritable_output_directory_is_refused(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    with pytest.raises(ConfigError, match="not writable"):
        RunFiles(locked, "sod")


def test_an_output_file_that_is_a_directory_is_refused(tmp_path):
    (tmp_path / "sod.h5").mkdir()
    with pytest.raises(ConfigError, match="sod.h5 is a directory"):
        RunFiles(tmp_path, "sod")


def test_earlier_files_are_kept_unless_overwrite_and_then_replaced_as_a_set(tmp_path):
    for suffix in (".h5", ".csv", ".png"):
        (tmp_path / f"sod{suffix}").write_text("earlier")
    with pytest.raises(ConfigError, match="--overwrite"):
        RunFiles(tmp_path, "sod")
    files = RunFiles(tmp_path, "sod", overwrite=True)
    assert files.finish() == []  # a run that wrote nothing changes nothing
    assert all((tmp_path / f"sod{s}").read_text() == "earlier" for s in (".h5", ".csv", ".png"))
    files = RunFiles(tmp_path, "sod", overwrite=True)
    files.partial[".h5"].write_text("new")
    files.partial[".csv"].write_text("new")
    assert (tmp_path / "sod.h5").read_text() == "earlier"  # until the run ends
    assert files.finish() == [tmp_path / "sod.h5", tmp_path / "sod.csv"]
    assert (tmp_path / "sod.h5").read_text() == "new" and (tmp_path / "sod.csv").read_text() == "new"
    assert not (tmp_path / "sod.png").exists()  # the earlier figure is not left beside the new run
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sod.csv", "sod.h5"]  # no partial files, no lock


def test_a_partial_file_of_a_killed_run_needs_overwrite(tmp_path):
    (tmp_path / "sod.partial.h5").write_text("killed")
    with pytest.raises(ConfigError, match="sod.partial.h5"):
        RunFiles(tmp_path, "sod")
    RunFiles(tmp_path, "sod", overwrite=True).finish()
    assert not (tmp_path / "sod.partial.h5").exists()


def test_two_writers_of_one_name_cannot_coexist(tmp_path):
    first = RunFiles(tmp_path, "sod")
    with pytest.raises(ConfigError, match="another run is writing"):
        RunFiles(tmp_path, "sod")
    other = RunFiles(tmp_path, "blast")  # another name is free
    other.finish()
    first.finish()
    RunFiles(tmp_path, "sod").finish()  # free again


def test_a_second_cli_run_of_a_locked_name_stops_before_writing(tmp_path, capsys):
    holder = RunFiles(tmp_path, "sod")
    try:
        assert main(["run", "sod", "-n", "100", "-o", str(tmp_path), "-q"]) == 2
    finally:
        holder.finish()
    assert "another run is writing" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_a_rerun_refuses_to_overwrite_and_keeps_the_earlier_files(tmp_path, capsys):
    argv = ["run", "sod", "-n", "100", "--no-plot", "-q", "-o", str(tmp_path)]
    assert main(argv) == 0
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    assert set(before) == {"sod.h5", "sod.csv"}
    capsys.readouterr()
    assert main(argv) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before
    assert main([*argv, "--overwrite", "--set", "sph.alpha=1.5"]) == 0
    assert read_run(tmp_path / "sod.h5").config.sph.alpha == 1.5


def test_a_run_that_goes_bad_replaces_the_earlier_set_and_says_failed(tmp_path, capsys):
    base = ["run", "sod", "-n", "100", "-q", "-o", str(tmp_path)]
    assert main(base) == 0
    assert main([*base, "--overwrite", "--set", "time.dt_min=0.5"]) == 3  # the step collapses at once
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sod.h5"]  # no CSV or figure of the earlier run
    run = read_run(tmp_path / "sod.h5")
    assert run.status.startswith("failed: time step collapsed") and len(run.snapshots) == 1


# -- readers during a run -----------------------------------------------------------


def test_plain_h5py_readers_always_find_the_run_file_whole(tmp_path):
    outputs = "[" + ", ".join(f"{0.004 * k:g}" for k in range(1, 20)) + "]"
    process = subprocess.Popen([*RUN, "sod", "-n", "400", "-q", "--no-plot", "-o", str(tmp_path), "--t-end", "0.08",
                                "--set", f"time.outputs={outputs}", "--set", "problem.compare=none"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    reads, seen, failures = 0, [], []
    while process.poll() is None or reads == 0:
        path = tmp_path / ("sod.partial.h5" if (tmp_path / "sod.partial.h5").exists() else "sod.h5")
        try:
            with h5py.File(path, "r") as fh:  # HDF5's defaults: file locking on, no SWMR
                counted = len(fh["snapshots"])
                for key in fh["snapshots"]:
                    assert fh["snapshots"][key]["density"].shape == (400,)
        except FileNotFoundError:  # between two runs' names (the partial file moved into place)
            continue
        except (OSError, KeyError) as err:
            if not path.exists():  # the same, seen by HDF5 as "can't retrieve stat info for file"
                continue
            failures.append(f"{path.name}: {err}")
            continue
        reads += 1
        seen.append(counted)
    assert process.returncode == 0, process.communicate()[1]
    assert failures == []
    assert reads >= 10 and seen == sorted(seen) and len(set(seen)) >= 5  # read while the snapshots came
    assert len(read_run(tmp_path / "sod.h5").snapshots) == 21
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sod.csv", "sod.h5"]  # no folder left


def test_a_reader_waits_for_another_process_holding_the_file(tmp_path):
    config = sph1d.load_config("sod", n=20)
    writer = SnapshotWriter(tmp_path / "a.h5", config)
    state = sph1d.Simulation(config).state
    writer.write(state, 0)
    holder = h5py.File(tmp_path / "a.h5", "a")  # a user's script, say
    threading.Timer(0.3, holder.close).start()
    run = read_run(tmp_path / "a.h5")
    assert run.status == "running" and len(run.snapshots) == 1
    np.testing.assert_array_equal(run.snapshots[0].rho, state.rho)


# -- signals and a full disk (separate processes) -------------------------------------


def _wait_for_snapshots(path, count, process, timeout=300.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        assert process.poll() is None, process.communicate()
        if path.exists():
            try:
                if len(read_run(path, wait=0.5).snapshots) >= count:
                    return
            except OSError:
                pass
        time.sleep(0.2)
    raise AssertionError(f"no {count} snapshots in {path} after {timeout} s")


@pytest.mark.parametrize("number", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_run_after_a_step_and_keeps_its_state(tmp_path, number):
    outputs = "[" + ", ".join(f"{0.002 * k:g}" for k in range(1, 200)) + "]"
    process = subprocess.Popen([*RUN, "sod", "-n", "400", "-q", "--no-plot", "-o", str(tmp_path), "--t-end", "20",
                                "--set", f"time.outputs={outputs}", "--set", "problem.compare=none"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _wait_for_snapshots(tmp_path / "sod.partial.h5", 3, process)
    process.send_signal(number)
    out, err = process.communicate(timeout=120)
    assert process.returncode == 128 + number, err
    assert f"stopped by {signal.Signals(number).name}" in err and "Traceback" not in err
    run = read_run(tmp_path / "sod.h5")
    assert run.status.startswith(f"interrupted: stopped by {signal.Signals(number).name} at t = ")
    last = run.snapshots[-1]
    assert 0.0 < last.t < 20.0 and np.all(np.diff([s.t for s in run.snapshots]) > 0)
    rows = np.array(_rows(tmp_path / "sod.csv"), dtype=float)
    np.testing.assert_array_equal(rows[:, 0], last.r)  # the CSV is the state of the last step
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sod.csv", "sod.h5"]


def test_a_full_disk_gives_a_message_and_keeps_the_earlier_snapshots(tmp_path):
    def small_disk():  # files may not grow beyond 1.5 MB: a snapshot of 4000 particles with its restart data
        # (512 kB) fits in one, but not two gathered into the run's file with room for their metadata
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (1_500_000, 1_500_000))

    process = subprocess.run([*RUN, "sod", "-n", "4000", "-q", "-o", str(tmp_path), "--t-end", "0.002",
                              "--set", "time.outputs=[0.001]", "--set", "problem.compare=none"],
                             capture_output=True, text=True, preexec_fn=small_disk, timeout=600)
    assert process.returncode == 4, process.stderr
    assert "could not write snapshot 1 (t = 0.001)" in process.stderr and "Traceback" not in process.stderr
    run = read_run(tmp_path / "sod.h5")
    assert run.status.startswith("failed: could not write snapshot 1") and len(run.snapshots) == 1
    assert run.snapshots[0].n == 4000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sod.h5"]


def _tmpfs(path, size):
    """Mount a file system of ``size`` at ``path`` (skip where this process may not)."""
    path.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)], capture_output=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a small file system here: {mounted.stderr.decode().strip()}")


# a run in which the room check always passes, as if the disk filled between the check and the write,
# and whose snapshots are stored uncompressed (so that their sizes are known)
OPTIMIST = [sys.executable, "-c", "import sys, sph1d.io as io; io._room = lambda d: (1 << 60, 1 << 60); "
            "io.COMPRESSION = {}; from sph1d.cli import main; sys.exit(main(sys.argv[1:]))", "run"]


@pytest.mark.parametrize("size, fails", [("900k", "snapshot"), ("2500k", "gathering")])
def test_a_disk_that_fills_after_the_check_loses_no_snapshot(tmp_path, size, fails):
    disk = tmp_path / "disk"
    _tmpfs(disk, size)
    try:  # 4000 particles: a snapshot with its restart data is 512 kB; three snapshots (t = 0, 0.001, 0.002)
        process = subprocess.run([*OPTIMIST, "sod", "-n", "4000", "-q", "--no-plot", "-o", str(disk), "--t-end",
                                  "0.002", "--set", "time.outputs=[0.001]", "--set", "problem.compare=none"],
                                 capture_output=True, text=True, timeout=600)
        assert process.returncode == 4, process.stderr
        assert "Traceback" not in process.stderr
        assert "the snapshots could not be copied into the run's file (No space left on device)" in process.stderr
        run = read_run(disk / "sod.h5")  # it links to the snapshots in its folder
        folders = [p for p in disk.iterdir() if p.name.endswith(".snapshots")]
        assert len(folders) == 1 and folders[0].name.startswith(".sod.partial-")
        if fails == "snapshot":  # the second snapshot's file did not fit: the first is whole
            assert "could not write snapshot 1 (t = 0.001)" in process.stderr
            assert run.status.startswith("failed: could not write snapshot 1") and len(run.snapshots) == 1
        else:  # all fit, but not a copy of them in the run's file: the run is complete all the same
            assert run.status == "complete" and [s.t for s in run.snapshots] == [0.0, 0.001, 0.002]
            assert sorted(p.name for p in disk.iterdir()) == sorted(["sod.h5", "sod.csv", folders[0].name])
        assert run.snapshots[0].n == 4000 and np.all(run.snapshots[0].rho > 0)
    finally:
        subprocess.run(["umount", str(disk)], check=False)


def test_snapshots_are_stored_compressed_and_read_back_bit_for_bit(tmp_path):
    config = sph1d.load_config("sod", n=4000, overrides=["time.t_end=0.002", "time.outputs=[0.001]",
                                                          "problem.compare=none"])
    simulation = sph1d.Simulation(config)
    kept = []
    with SnapshotWriter(tmp_path / "sod.h5", config) as writer:
        def on_snapshot(state, step):
            checkpoint = simulation.checkpoint()
            writer.write(state, step, checkpoint)
            kept.append((state.copy(), checkpoint.arrays))
        simulation.run(on_snapshot=on_snapshot)
    raw = sum(np.asarray(v).nbytes for state, arrays in kept for v in (*state.as_dict().values(), *arrays.values()))
    assert (tmp_path / "sod.h5").stat().st_size < 0.5 * raw  # measured: about a quarter
    run = read_run(tmp_path / "sod.h5")
    for (state, arrays), read, checkpoint in zip(kept, run.snapshots, run.checkpoints):
        for name in ("r", "u", "e", "rho", "p", "c", "m", "h", "s"):
            assert np.array_equal(getattr(state, name), getattr(read, name)), name
        assert all(np.array_equal(arrays[name], checkpoint.arrays[name]) for name in arrays)


def test_a_file_written_before_the_viscosity_switch_reads_with_the_full_viscosity(tmp_path):
    config = sph1d.load_config("sod", n=100, overrides=["time.t_end=0.002", "problem.compare=none",
                                                         "sph.switch_floor=0.5"])
    with SnapshotWriter(tmp_path / "sod.h5", config) as writer:
        sph1d.Simulation(config).run(on_snapshot=lambda state, step: writer.write(state, step))
    assert np.all(read_run(tmp_path / "sod.h5").snapshots[-1].s < 1.0)
    with h5py.File(tmp_path / "sod.h5", "r+") as fh:  # as the files of earlier versions are
        for key in fh["snapshots"]:
            del fh["snapshots"][key]["viscosity_switch"]
    assert all(np.array_equal(state.s, np.ones(100)) for state in read_run(tmp_path / "sod.h5").snapshots)


def test_a_killed_run_leaves_its_snapshots_readable_and_restartable(tmp_path):
    outputs = "[" + ", ".join(f"{0.002 * k:g}" for k in range(1, 200)) + "]"
    process = subprocess.Popen([*RUN, "sod", "-n", "400", "-q", "--no-plot", "-o", str(tmp_path), "--t-end", "20",
                                "--set", f"time.outputs={outputs}", "--set", "problem.compare=none"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _wait_for_snapshots(tmp_path / "sod.partial.h5", 3, process)
    process.kill()
    process.communicate(timeout=60)
    run = read_run(tmp_path / "sod.h5")  # reads the partial file
    assert run.status == "running" and len(run.snapshots) >= 3
    kept = len(run.snapshots)
    assert main(["run", "--restart", str(tmp_path / "sod.partial.h5"), "--t-end", f"{run.snapshots[-1].t + 0.004!r}",
                 "-q", "--no-plot",
                 "-o", str(tmp_path / "again")]) == 0
    again = read_run(tmp_path / "again" / "sod.h5")
    assert again.status == "complete" and again.snapshots[kept - 1].t == run.snapshots[-1].t
    assert len(list(tmp_path.glob(".sod.partial-*.snapshots"))) == 1
    assert main(["run", "sod", "-n", "100", "-q", "--no-plot", "-o", str(tmp_path), "--overwrite"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["again", "sod.csv", "sod.h5"]  # the killed run's folder went


def test_a_closed_pipe_ends_the_output_quietly():
    shell = subprocess.run(f"{sys.executable} -m sph1d show-config sod | head -2", shell=True,
                           capture_output=True, text=True, timeout=120)
    assert len(shell.stdout.splitlines()) == 2
    assert shell.stderr == ""


def test_an_output_name_with_a_directory_is_bad_input(tmp_path, capsys):
    assert main(["run", "sod", "-n", "100", "-q", "-o", str(tmp_path), "--set", "output.name=a/b"]) == 2
    assert "output.name = 'a/b' must be a plain file name" in capsys.readouterr().err


@pytest.mark.parametrize("stepping", ["global", "block"])
def test_the_api_stops_on_a_signal_with_the_last_synchronised_state(stepping):
    config = sph1d.load_config("sod", n=200, overrides=[f"time.stepping={stepping}", "time.t_end=0.1",
                                                        "time.dt_max=0.01", "problem.compare=none"])
    simulation = sph1d.Simulation(config)
    before = signal.getsignal(signal.SIGINT)  # (SIG_IGN where the test run was started in the background)

    sent = []

    def on_step(state, dt, step):  # (block steps report batches of substeps: step jumps)
        if step >= 5 and not sent:
            sent.append(step)
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(sph1d.RunInterrupted, match="stopped by SIGINT at t = ") as stopped:
        simulation.run(on_step=on_step)
    last = stopped.value.last_state
    assert 0.0 < last.t < 0.1 and stopped.value.signal == "SIGINT"
    if stepping == "block":  # all chunks meet at every multiple of dt_max
        assert last.t == pytest.approx(round(last.t / 0.01) * 0.01, abs=1e-12)
    assert signal.getsignal(signal.SIGINT) is before  # the handler is given back


def test_a_study_stopped_by_a_signal_ends_with_a_message(monkeypatch, capsys):
    from sph1d.engine.simulation import RunInterrupted

    def stopped(*args, **kwargs):
        raise RunInterrupted("stopped by SIGTERM at t = 0.1, step 7", signal="SIGTERM", t=0.1, step=7, last_state=None)

    monkeypatch.setattr("sph1d.verify.paper.build_report", stopped)
    assert main(["paper", "-o", "unused", "--scale", "0.1"]) == 128 + signal.SIGTERM
    assert "stopped by SIGTERM at t = 0.1" in capsys.readouterr().err


def test_a_first_run_still_going_is_read_from_its_partial_file(tmp_path):
    from sph1d.model.initial import initial_state
    from sph1d.model.setup import build_eos

    config = sph1d.load_config("sod", n=50)
    writer = SnapshotWriter(tmp_path / "sod.partial.h5", config)
    writer.write(initial_state(config, build_eos(config)), 0)
    run = read_run(tmp_path / "sod.h5")
    assert run.status == "running" and len(run.snapshots) == 1 and run.snapshots[0].n == 50
    with pytest.raises(FileNotFoundError):
        read_run(tmp_path / "other.h5")
