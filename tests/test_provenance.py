"""Provenance in every run file: the code, tools, machine, command, times, steps and warnings; and the
command line's restart, which keeps the earlier snapshots and the earlier file's provenance."""

import datetime
import hashlib
import logging
import platform
import sys

import h5py
import numpy as np
import numba

import sph1d
from sph1d.cli import main
from sph1d.engine.simulation import Simulation
from sph1d.io import SnapshotWriter, read_run
from sph1d.jit_cache import source_hash
from sph1d.provenance import Provenance


def _run(tmp_path, *extra):
    assert main(["run", "sod", "-n", "60", "-q", "--no-plot", "-o", str(tmp_path), "--t-end", "0.004",
                 "--set", "time.outputs=[0.002]", *extra]) == 0
    return read_run(tmp_path / "sod.h5")


def test_every_run_file_holds_the_provenance_of_its_run(tmp_path):
    run = _run(tmp_path)
    p = run.provenance
    assert p["sph1d_version"] == sph1d.__version__
    assert p["source_hash"] == source_hash()
    assert p["git_dirty"] in ("yes", "no", "")
    assert p["git_commit"] == "" or len(p["git_commit"]) == 40
    assert p["python"] == platform.python_version()
    assert p["numpy"] == np.__version__ and p["numba"] == numba.__version__ and p["h5py"] == h5py.__version__
    assert p["host"] and p["cpu"] and p["threads"] == 1
    assert p["command"] == " ".join(sys.argv)  # this process's command line (pytest, or an xdist worker's)
    start = datetime.datetime.fromisoformat(p["start_time"])
    end = datetime.datetime.fromisoformat(p["end_time"])
    assert start <= end and 0.0 < p["wall_time"] < 600.0
    assert p["steps"] == run.steps[-1] > 0
    assert p["warnings"] == [] and p["restarted_from"] == ""


def test_the_warnings_of_a_run_are_kept(tmp_path):
    config = sph1d.load_config("sod", n=60, t_end=0.002)
    simulation = Simulation(config)
    with SnapshotWriter(tmp_path / "w.h5", config, provenance=Provenance(threads=simulation.stepper.threads)) as writer:
        logging.getLogger("sph1d.test").warning("something to know: %d", 42)
        simulation.run(on_snapshot=writer.write)
    logging.getLogger("sph1d.test").warning("after the file was closed")
    assert read_run(tmp_path / "w.h5").provenance["warnings"] == ["WARNING: something to know: 42"]


def test_a_piston_csv_is_stored_with_its_source_and_hash(tmp_path):
    table = tmp_path / "u.csv"
    table.write_text("t,U\n0,0\n0.004,-0.1\n")
    toml = tmp_path / "p.toml"
    toml.write_text(f"""[problem]\nname = "custom"\n[geometry]\nnu = 0\n[boundaries]\nright = "piston"
right_velocity = "{table}"\n[particles]\nn = 60\n[time]\nt_end = 0.004\noutputs = [0.002]\n""")
    assert main(["run", str(toml), "-q", "--no-plot", "-o", str(tmp_path / "out")]) == 0
    with h5py.File(tmp_path / "out" / "custom.h5") as fh:
        data = fh["inputs/boundaries.right_velocity"]
        assert np.array_equal(data[()], [[0.0, 0.0], [0.004, -0.1]])
        assert data.attrs["source"] == str(table.resolve())
        assert data.attrs["sha256"] == hashlib.sha256(table.read_bytes()).hexdigest()
    assert read_run(tmp_path / "out" / "custom.h5").config.boundaries.right_velocity == [[0.0, 0.0], [0.004, -0.1]]


def test_the_command_line_restart_continues_a_run_into_a_whole_file(tmp_path, capsys):
    first = _run(tmp_path / "a", "--set", "time.t_end=0.002", "--set", "time.outputs=[]")
    whole = _run(tmp_path / "w")
    capsys.readouterr()
    assert main(["run", "--restart", str(tmp_path / "a" / "sod.h5"), "--t-end", "0.004", "-q", "--no-plot",
                 "-o", str(tmp_path / "b")]) == 0
    assert "restarted    from t = 0.002" in capsys.readouterr().out
    continued = read_run(tmp_path / "b" / "sod.h5")
    assert [s.t for s in continued.snapshots] == [s.t for s in whole.snapshots]
    for a, b in zip(continued.snapshots, whole.snapshots):
        assert all(np.array_equal(getattr(a, f), getattr(b, f)) for f in ("r", "u", "e", "rho", "p", "c", "m", "h"))
    assert continued.steps == whole.steps
    assert continued.provenance["restarted_from"].endswith(f"sod.h5 at t = {first.snapshots[-1].t!r}")
    assert continued.provenance["previous"]["start_time"] == first.provenance["start_time"]


def test_the_command_line_restart_refuses_what_it_cannot_do(tmp_path, capsys):
    _run(tmp_path)
    path = str(tmp_path / "sod.h5")
    assert main(["run", "--restart", path, "-q"]) == 2  # into its own name: an earlier run's file
    assert "--overwrite" in capsys.readouterr().err
    assert main(["run", "--restart", path, "-n", "100", "-q", "-o", str(tmp_path / "x")]) == 2
    assert "-n cannot be given" in capsys.readouterr().err
    assert main(["run", "--restart", path, "--restart-time", "0.001", "-q", "-o", str(tmp_path / "x")]) == 2
    assert "no snapshot at that time" in capsys.readouterr().err
    assert main(["run", "--restart", str(tmp_path / "none.h5"), "-q"]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["run", "-q"]) == 2
    assert "give a problem, a TOML file or --restart" in capsys.readouterr().err
