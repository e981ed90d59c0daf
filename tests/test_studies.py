"""The convergence command, on small configurations (the report builder: tests/test_paper_report.py)."""

import csv
import os
import time
from pathlib import Path

import numba
import numpy as np
import pytest

import sph1d
from sph1d.cli import main
from sph1d.reference import ReferenceSolverError
from sph1d.verify import studies
from sph1d.verify.studies import convergence_study, level_configs, resolutions, run_one


def test_resolutions_double():
    assert resolutions(250, 6) == [250, 500, 1000, 2000, 4000, 8000]
    with pytest.raises(sph1d.ConfigError, match="at least 2 levels"):
        resolutions(250, 1)


def test_levels_side_by_side_take_one_thread_each_but_the_finest_takes_the_free_cores():
    config = sph1d.load_config("blast")
    side_by_side = level_configs(config, [250, 500, 20000], workers=2)
    assert [c.particles.n for c in side_by_side] == [250, 500, 20000]
    assert all(c.engine.threads == 1 and c.problem.compare == "none" for c in side_by_side[:2])
    finest = side_by_side[-1]  # automatic at any size: the cores the others leave as they end
    assert finest.engine.threads == 0 and finest.engine.parallel_from == 1 and finest.problem.compare == "none"
    assert all(c.engine.threads == 0 for c in level_configs(config, [250, 20000], workers=1))  # alone: automatic
    config.engine.threads = numba.config.NUMBA_NUM_THREADS
    chosen = level_configs(config, [250, 20000], workers=2)
    assert all(c.engine.threads == numba.config.NUMBA_NUM_THREADS for c in chosen)  # as the user said


def test_converge_command_writes_the_table(tmp_path, capsys):
    """Sod, N = 100 ... 800 against the exact solution: practical first order
    (measured 1.03, 0.98, 1.04), consistent with the full study."""
    assert main(["converge", "sod", "--n0", "100", "--levels", "4", "-o", str(tmp_path)]) == 0
    with open(tmp_path / "convergence.csv") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:3] == ["n", "l1_rho", "order"]
    assert [int(r[0]) for r in rows[1:]] == [100, 200, 400, 800]
    assert rows[-1][2] == ""
    orders = np.array([float(r[2]) for r in rows[1:-1]])
    assert np.all((orders > 0.8) & (orders < 1.25))
    assert (tmp_path / "convergence.png").stat().st_size > 0
    assert "against the exact (riemann)" in capsys.readouterr().out


def test_grid_schemes_on_the_same_chart():
    config = sph1d.load_config("sod")
    study = convergence_study(config, n0=100, levels=2, grid_schemes=("godunov", "muscl"))
    # first-order Godunov is less accurate than MUSCL at the same number of cells
    assert all(g > m for g, m in zip(study.grid_errors["godunov"], study.grid_errors["muscl"]))
    assert study.l1[1] < study.l1[0]


def _marked_level(config):
    """A level's run that leaves a mark, in the directory $LEVEL_MARKS, when it starts."""
    (Path(os.environ["LEVEL_MARKS"]) / f"level{config.particles.n}").touch()
    return run_one(config)


def test_the_levels_run_beside_the_reference(tmp_path, monkeypatch):
    """On two workers every level has started before the reference is computed: the reference, in a process
    of its own, waits for their marks and fails without them."""
    monkeypatch.setenv("LEVEL_MARKS", str(tmp_path))
    monkeypatch.setattr(studies, "run_one", _marked_level)
    reference = studies._reference
    levels = {"level60", "level120"}  # (the workers' warm-up run leaves its own mark)

    def marks():
        return {p.name for p in tmp_path.iterdir()}

    def waiting_reference(*args):
        deadline = time.monotonic() + 60
        while not levels <= marks() and time.monotonic() < deadline:
            time.sleep(0.05)
        if not levels <= marks():
            raise RuntimeError(f"the levels did not start beside the reference: {sorted(marks())}")
        (tmp_path / "reference-pid").write_text(str(os.getpid()))
        return reference(*args)

    monkeypatch.setattr(studies, "_reference", waiting_reference)
    stages = []
    study = convergence_study(sph1d.load_config("sod"), n0=60, levels=2, workers=2, progress=False,
                              stages=lambda stage, done, total: stages.append(stage))
    assert int((tmp_path / "reference-pid").read_text()) != os.getpid()  # in a process of its own
    assert "the levels run beside it" in stages[0]
    assert [s for s in stages if s.startswith("N = ")] and len(study.l1) == 2


def test_a_reference_ahead_gives_the_reference_computed_here_and_its_errors(monkeypatch):
    config = sph1d.load_config("blast", overrides=["problem.reference_cells=256"])
    with studies.ReferenceAhead(config, "reference", 20) as ahead:
        label, profile = ahead.result()
    here_label, here = studies._reference(config, "reference", 20)
    assert label == here_label == "reference (lagrange2, 256 cells)"
    np.testing.assert_array_equal(profile.density, here.density)
    monkeypatch.setattr(studies, "_reference", _failing_reference)
    with studies.ReferenceAhead(config, "reference", 20) as ahead, pytest.raises(ReferenceSolverError,
                                                                                    match="tangled cells in cell 7"):
        ahead.result()


def _failing_reference(*args):
    raise ReferenceSolverError("lagrange2: tangled cells in cell 7")


def _sleeping_reference(*args):
    time.sleep(60)


def test_a_reference_ahead_that_is_closed_early_ends_its_process(monkeypatch):
    monkeypatch.setattr(studies, "_reference", _sleeping_reference)
    start = time.monotonic()
    ahead = studies.ReferenceAhead(sph1d.load_config("blast"), "reference", 20)
    ahead.close()
    assert time.monotonic() - start < 30 and not ahead._process.is_alive()
