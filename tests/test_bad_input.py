"""Bad input fails before the run with a message naming the field and value;
a run that goes bad stops saying which particle, where and when, and keeps its snapshots."""

import pickle
import re

import numba
import numpy as np
import pytest

import sph1d
from sph1d.cli import EXIT_BAD_INPUT, EXIT_RUN_FAILED, main
from sph1d.config import ConfigError
from sph1d.io import read_run
from sph1d.engine.simulation import SimulationError


@pytest.mark.parametrize("overrides,message", [
    (["sph.alphaa=1"], "unknown key 'sph.alphaa'"),
    (["initial.regions=[{r_max=0.5, density=-1.0, pressure=1.0}, {r_max=1.0, density=1.0, pressure=1.0}]"],
     r"initial.regions\[0\].density = -1.0 must be > 0"),
    (["initial.regions=[{r_max=1.0, density=1.0, pressure=-0.5}]"], r"initial.regions\[0\].pressure = -0.5 must be >= 0"),
    (["eos.gamma=1.0"], "eos.gamma = 1.0 must be > 1"),
    (["eos.gamma=0.7"], "eos.gamma = 0.7 must be > 1"),
    (["particles.n=5"], "particles.n = 5 is too few"),
    (["geometry.nu=3"], "geometry.nu = 3 is not one of 0, 1, 2"),
    (["time.t_end=0.0"], "time.t_end = 0.0 must be > time.t_start = 0.0"),
    (["sph.kernel=gauss"], "sph.kernel = 'gauss' is not one of"),
    (["sph.alpha=one"], "sph.alpha = 'one': expected a number"),
    (["particles.n=1.5"], "particles.n = 1.5: expected an integer"),
    (["bogus.key=1"], r"unknown section \[bogus\]"),
    (["problem.energy=3"], "unknown key.*problem.energy"),
    (["engine.threads=-1"], "engine.threads = -1 must be >= 0"),
    (["sph.switch_floor=0.0"], r"sph.switch_floor = 0.0 must be in \(0, 1\]"),
    (["sph.switch_floor=1.5"], r"sph.switch_floor = 1.5 must be in \(0, 1\]"),
    (["sph.switch_decay=-0.1"], "sph.switch_decay = -0.1 must be > 0"),
    (["sph.switch_decay=inf"], "sph.switch_decay = inf must be > 0 and finite"),
    ([f"engine.threads={numba.config.NUMBA_NUM_THREADS + 1}"],
     f"engine.threads = {numba.config.NUMBA_NUM_THREADS + 1}: at most {numba.config.NUMBA_NUM_THREADS} here"),
])
def test_bad_config_names_field_and_value(overrides, message):
    with pytest.raises(ConfigError, match=message):
        sph1d.load_config("sod", overrides=overrides)


def test_unknown_problem_lists_the_known_ones():
    with pytest.raises(ConfigError, match="unknown problem 'sodd'; known problems: sod, blast"):
        sph1d.load_config("sodd")


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        sph1d.load_config(str(tmp_path / "nothing.toml"))
    bad = tmp_path / "bad.toml"
    bad.write_text("[time\nt_end = 1\n")
    with pytest.raises(ConfigError, match="is not valid TOML"):
        sph1d.load_config(str(bad))


def test_cli_reports_bad_input_without_traceback(capsys):
    assert main(["run", "sod", "--set", "eos.gamma=1"]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "eos.gamma = 1.0 must be > 1" in err and "Traceback" not in err
    with pytest.raises(SystemExit):
        main(["run", "sod", "--nu", "5"])
    assert "--nu '5'" in capsys.readouterr().err


def test_crossing_particles_stop_the_run_and_keep_the_snapshots(tmp_path, capsys):
    """Without viscosity two colliding streams interpenetrate: particles cross."""
    code = main(["run", "custom", "-n", "400", "--set", "sph.alpha=0", "--set", "sph.beta=0",
                 "--set", "initial.regions=[{r_max=0.5, density=1.0, velocity=5.0, pressure=0.1}, "
                          "{r_max=1.0, density=1.0, velocity=-5.0, pressure=0.1}]",
                 "--set", "time.outputs=[1e-5]", "-q", "--no-plot", "-o", str(tmp_path)])
    assert code == EXIT_RUN_FAILED
    err = capsys.readouterr().err
    assert "particles 199 and 200 crossed (r = 0.5" in err and "at t = " in err and "step" in err
    run = read_run(tmp_path / "custom.h5")
    assert run.status.startswith("failed")
    assert [s.t for s in run.snapshots] == [0.0, 1e-5]


def test_time_step_collapse_names_the_particle():
    config = sph1d.load_config("sod", n=50, overrides=["time.dt_min=0.5"])
    with pytest.raises(SimulationError, match=r"time step collapsed .* particle \d+ at r = "):
        sph1d.run(config)


def test_nan_stops_the_run_saying_where():
    config = sph1d.load_config("sod", n=50)
    simulation = sph1d.Simulation(config)
    simulation.state.e[17] = np.nan
    simulation.rates = simulation.scheme.rates(simulation.state)
    # the bad energy of particle 17 spoils its neighbours within the first step
    with pytest.raises(SimulationError, match=r"of particle 1\d \(r = 0\.[0-9]+\) is not finite .* at t = [0-9.e-]+, step 1"):
        simulation.run()


# -- every bad input answered (issue: trustworthy runs) ------------------------------------------------


def _cli(capsys, *argv):
    """(exit code, stderr) of the sph1d command, checking that no traceback escaped."""
    try:
        code = main(list(argv))
    except SystemExit as stop:  # argparse
        code = stop.code
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    return code, captured.out, captured.err


@pytest.fixture
def files(tmp_path):
    (tmp_path / "latin1.toml").write_bytes(b'[problem]\nname = "custom"\ndescription = "caf\xe9"\n')
    (tmp_path / "problem5.toml").write_text("problem = 5\n")
    (tmp_path / "geometry.toml").write_text('geometry = "spherical"\n')
    (tmp_path / "listname.toml").write_text('problem = { name = ["sod"] }\n')
    (tmp_path / "binary.csv").write_bytes(bytes(range(256)))
    (tmp_path / "afile").write_text("")
    return tmp_path


BAD = [  # (arguments, message); {d} is a directory of test files
    (["show-config", "{d}/latin1.toml"], r"latin1.toml' is not UTF-8 text"),
    (["show-config", "{d}/problem5.toml"], r"\[problem\] must be a table, not 5"),
    (["show-config", "{d}/geometry.toml"], r"\[geometry\] must be a table, not 'spherical'"),
    (["show-config", "{d}/listname.toml"], r"problem.name = \['sod'\]: expected a string"),
    (["show-config", "sod", "--set", "sph.h_factor=inf"], "sph.h_factor = inf must be finite"),
    (["show-config", "sod", "--set", "sph.h_factor=1e-6"], r"sph.h_factor = 1e-06: .*no neighbour"),
    (["show-config", "sod", "-n", "50", "--set", "sph.h_factor=1e6"], r"sph.h_factor = 1000000.0: .*wider than"),
    (["show-config", "homothermal", "--set", "problem.alpha=0.2"], r"problem.alpha = 0.2 must be in \(1/\(nu \+ 1\), 1\)"),
    (["show-config", "guderley", "--set", "problem.t_focus=true"], "problem.t_focus = True must be a finite number > 0"),
    (["show-config", "guderley", "--set", "problem.t_focus=inf"], "problem.t_focus = inf must be a finite number > 0"),
    (["show-config", "sod", "--set", "problem.name=sedov"], r"problem.name = 'sedov': .*'sod'"),
    (["show-config", "custom", "--set", "boundaries.right=piston", "--set", "boundaries.right_velocity=[[0,true],[1,false]]"],
     r"boundaries.right_velocity = \[\[0, True\], \[1, False\]\]: expected a table"),
    (["run", "custom", "--set", "boundaries.right=piston", "--set", "boundaries.right_velocity={d}/binary.csv", "-o", "{d}"],
     r"binary.csv': not a text table"),
    (["run", "noh", "-n", "50", "--set", "boundaries.right_velocity=-100.0", "-o", "{d}",
      "--set", "initial.regions=[{r_max=1.0, density=1.0, velocity=-100.0, specific_internal_energy=0.0}]"],
     r"boundaries.right_velocity = -100.0: the right piston meets the centre at r = 0 by t = 0.01,"),
    (["run", "sod", "-n", "1000000000000", "-o", "{d}"], r"particles.n = 1000000000000: the run would need about .* GB"),
    (["exact", "sod", "--t", "-1"], r"--t -1.0: t = -1.0 must be >= 0"),
    (["exact", "sod", "--t", "nan"], "--t nan: "),
    (["exact", "sod", "--t", "inf"], "--t inf: "),
    (["exact", "sod", "--t", "0.1", "-o", "{d}"], r"-o .*: is a directory"),
    (["reference", "sod", "--scheme", "foo"], "--scheme 'foo' is not one of godunov"),
    (["reference", "sod", "-n", "-10"], "-n -10: at least 10 cells"),
    (["reference", "sod", "-n", "0"], "-n 0: at least 10 cells"),
    (["reference", "sod", "-n", "64", "--t-end", "1e6"],
     r"time.t_end = 1000000.0: the grid reference solution on 64 cells would take about 1.5\d*e\+08 steps"),
    (["converge", "sod", "--levels", "0", "-o", "{d}"], "--levels 0: a convergence study needs at least 2 levels"),
    (["converge", "sod", "--n0", "0", "-o", "{d}"], "--n0 0: at least 10 particles"),
    (["converge", "sod", "--levels", "40", "-o", "{d}"], r"the finest level, particles.n = \d+: the run would need about"),
]


@pytest.mark.parametrize("argv,message", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_each_bad_input_is_a_message_naming_field_and_value(files, capsys, argv, message):
    code, _, err = _cli(capsys, *(a.replace("{d}", str(files)) for a in argv))
    assert code == EXIT_BAD_INPUT
    assert re.search(message, err), err


def test_a_simulation_error_survives_a_process_pool():
    """converge runs its levels in worker processes: their error must come back as itself."""
    err = SimulationError("time step collapsed", t=0.25, step=7)
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is SimulationError and str(back) == "time step collapsed" and (back.t, back.step) == (0.25, 7)


def test_t_end_before_the_default_outputs_drops_them(caplog):
    config = sph1d.load_config("homothermal", t_end=-0.1)
    assert config.time.outputs == [-0.1]
    assert "-0.02" in caplog.text and "dropped" in caplog.text
    with pytest.raises(ConfigError, match="time.outputs contains -0.02"):  # outputs given beside it stay an error
        sph1d.load_config("homothermal", t_end=-0.1, overrides=["time.outputs=[-0.3, -0.02]"])


def test_the_comparison_counts_time_from_t_start():
    """A run from 0.1 to 0.2 is the tube of a run from 0 to 0.1: the same error, not one against t = 0.2."""
    errors = []
    for overrides in (["time.t_end=0.1"], ["time.t_start=0.1", "time.t_end=0.2"]):
        simulation = sph1d.Simulation(sph1d.load_config("sod", n=100, overrides=overrides))
        errors.append(simulation.compare(simulation.run().final)[2])
    assert errors[1] == pytest.approx(errors[0], rel=1e-3)


@pytest.mark.parametrize("ends", ["periodic", "free"])
def test_ends_the_solution_does_not_have_are_not_compared(capsys, tmp_path, ends):
    config = sph1d.load_config("sod", n=50, overrides=[f"boundaries.left={ends}", f"boundaries.right={ends}"])
    assert sph1d.Simulation(config).comparison() is None
    code, out, _ = _cli(capsys, "run", "sod", "-n", "50", "--t-end", "0.01", "--no-plot", "-q", "-o", str(tmp_path),
                        "--set", f"boundaries.left={ends}", "--set", f"boundaries.right={ends}")
    assert code == 0
    assert "L1(rho)      no comparison" in out and f"{ends} ends" in out


def test_a_failing_reference_solution_still_gives_the_summary(capsys, tmp_path, monkeypatch):
    from sph1d.reference.errors import ReferenceSolverError
    from sph1d.verify.comparison import ReferenceComparison

    def fail(self, times, on_step=None):
        raise ReferenceSolverError("density of cell 3 became -1 at t = 0.01")

    monkeypatch.setattr(ReferenceComparison, "profiles", fail)
    code, out, err = _cli(capsys, "run", "sod", "-n", "50", "--t-end", "0.01", "--no-plot", "-q", "-o", str(tmp_path),
                          "--set", "problem.compare=reference")
    assert code == 0
    assert "steps" in out and "no comparison: the reference solution failed: density of cell 3" in out
    assert (tmp_path / "sod.h5").exists()


@pytest.mark.parametrize("override,message", [
    ("time.max_steps=5", r"time.max_steps = 5 steps done at t = "),
    ("time.max_wall_time=1e-9", r"time.max_wall_time = 1e-09 s spent"),
])
def test_a_run_over_its_budget_stops_cleanly(capsys, tmp_path, override, message):
    code, _, err = _cli(capsys, "run", "sod", "-n", "50", "--no-plot", "-q", "-o", str(tmp_path), "--set", override)
    assert code == EXIT_RUN_FAILED
    assert re.search(message, err), err
    assert read_run(tmp_path / "sod.h5").status.startswith("failed")


def test_the_watchdog_stops_a_collapsing_step_and_lets_a_recovering_one_pass():
    from sph1d.engine.watchdog import WINDOW, Watchdog

    time_cfg = sph1d.load_config("noh").time  # t = 0 .. 0.6, time.max_steps 10 000 000
    shrinking, t, dt = Watchdog(time_cfg), 0.0, 1e-4
    for step in range(1, 20 * WINDOW):
        dt *= 0.99
        t += dt
        message = shrinking.check(step, t)
        if message:
            break
    assert message.startswith("the time step is collapsing") and "more than time.max_steps = 10000000" in message
    recovering, t, dt = Watchdog(time_cfg), 0.0, 1e-4
    for step in range(1, 60 * WINDOW):
        dt *= 0.99 if step < 5 * WINDOW else 1.01
        dt = min(dt, 1e-3)
        t += dt
        assert recovering.check(step, t) == ""


def test_the_automatic_thread_count_leaves_busy_cores_alone(monkeypatch):
    from sph1d.engine import threads

    assert 0.0 <= threads.busy_cores(0.05) <= threads.usable_cores() + 0.5  # measured: some fraction of the cores
    monkeypatch.setattr(threads, "usable_cores", lambda: 2)
    for busy, expected in ((0.0, 2), (0.1, 2), (0.7, 1), (1.0, 1), (2.5, 1), (None, 2)):
        monkeypatch.setattr(threads, "busy_cores", lambda sample=0.0, busy=busy: busy)
        assert threads.automatic_threads(2, 20_000, 10_000) == expected, busy
    assert threads.automatic_threads(2, 5_000, 10_000) == 1
