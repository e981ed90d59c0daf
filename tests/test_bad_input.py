"""Bad input fails before the run with a message naming the field and value;
a run that goes bad stops saying which particle, where and when, and keeps its snapshots."""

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
