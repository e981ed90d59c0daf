"""Restart: a run continued from a snapshot of its file ends bit for bit where the uninterrupted run ends.

Every built-in problem is run both ways at small N for a few steps: once to
T with an output at T0, and once to T0, written to a file, continued from
that file to T (the further end time given to the restart).  The arrays are
compared in this process with np.array_equal.
"""

import os
import signal

import numpy as np
import pytest

import sph1d
from sph1d.engine.restart import restart
from sph1d.engine.simulation import RunInterrupted, Simulation
from sph1d.io import SnapshotWriter, read_run
from sph1d.state import STANDARD_NAMES

FIELDS = tuple(STANDARD_NAMES)


def _config(problem, nu=None, n=60, span=0.02, overrides=()):
    """A problem at n particles; returns (config, T0, T) with T a fraction ``span`` of its run and T0 halfway."""
    config = sph1d.load_config(problem, nu=nu, n=n, overrides=list(overrides))
    t = config.time
    end = t.t_start + span * (t.t_end - t.t_start)
    return config, t.t_start + 0.5 * (end - t.t_start), end


def _with(config, **time):
    out = sph1d.apply_overrides(config, [f"time.{key}={value!r}" for key, value in time.items()])
    return out


def _first_leg(config, t0, path, **kwargs):
    """Run config to t0 writing every snapshot and its checkpoint to path, as the command line does."""
    simulation = Simulation(_with(config, t_end=t0, outputs=[]), **kwargs)
    with SnapshotWriter(path, simulation.config) as writer:
        result = simulation.run(on_snapshot=lambda s, k: writer.write(s, k, simulation.checkpoint()))
    return result


def _assert_same(a, b):
    assert a.t == b.t
    for name in FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def _both_ways(tmp_path, config, t0, t_end, **kwargs):
    whole = Simulation(_with(config, t_end=t_end, outputs=[t0]), **kwargs).run()
    path = tmp_path / "first.h5"
    first = _first_leg(config, t0, path, **kwargs)
    _assert_same(first.final, whole.at(t0))
    continued = restart(path, t_end=t_end, **kwargs)
    _assert_same(continued.final, whole.final)
    assert continued.steps == whole.steps > first.steps > 0
    assert continued.particle_steps == whole.particle_steps
    assert continued.balance.work == whole.balance.work
    assert continued.balance.energy0 == whole.balance.energy0
    return whole, continued


CASES = {
    # every built-in problem with its own defaults (fused leapfrog; block steps for blast and sedov)
    **{name: (name, None, ()) for name in sph1d.PROBLEMS},
    # the other integrators and paths, the other geometries
    "sod-cylinder-euler": ("sod", 1, ("time.integrator='euler'",)),
    "sod-sphere-rk2": ("sod", 2, ("time.integrator='rk2'",)),
    "noh-plane-plain": ("noh", 0, ("engine.path='plain'",)),
    "sedov-cylinder-global": ("sedov", 1, ("time.stepping='global'",)),
    # the viscosity switch, evolved per particle: on global and on block steps
    "sod-switch": ("sod", 0, ("sph.switch_floor=0.1",)),
    "sedov-switch": ("sedov", 2, ("sph.switch_floor=0.1",)),
}


@pytest.mark.parametrize("case", CASES)
def test_a_restarted_run_ends_bit_for_bit_where_the_whole_run_ends(tmp_path, case):
    problem, nu, overrides = CASES[case]
    config, t0, t_end = _config(problem, nu=nu, overrides=overrides)
    _both_ways(tmp_path, config, t0, t_end)


SLOW_CASES = {
    "sod-threads-2": ("sod", 0, ("engine.threads=2", "engine.parallel_from=10")),
    "sedov-block-threads-2": ("sedov", 2, ("engine.threads=2", "engine.parallel_from=10")),
    "noh-compatible": ("noh", 2, ("sph.energy='compatible'",)),
    "noh-plane-continuity": ("noh", 0, ("sph.density='continuity'",)),
    **{f"{name}-nu{nu}": (name, nu, ()) for name, module in sph1d.PROBLEMS.items() for nu in module.GEOMETRIES},
}


@pytest.mark.slow
@pytest.mark.parametrize("case", SLOW_CASES)
def test_a_restarted_run_ends_bit_for_bit_in_every_variant(tmp_path, case):
    problem, nu, overrides = SLOW_CASES[case]
    config, t0, t_end = _config(problem, nu=nu, n=200, span=0.1, overrides=overrides)
    _both_ways(tmp_path, config, t0, t_end)


def test_a_piston_table_from_a_csv_file_is_stored_and_the_restart_needs_no_file(tmp_path):
    table = tmp_path / "piston.csv"
    table.write_text("t,U\n0.0,0.0\n0.01,-0.3\n0.05,-0.5\n")
    config, t0, t_end = _config("custom", n=60, span=0.05, overrides=[
        "geometry.nu=2", "boundaries.left='centre'", "boundaries.right='piston'", f"boundaries.right_velocity='{table}'"])
    whole = Simulation(_with(config, t_end=t_end, outputs=[t0])).run()
    path = tmp_path / "first.h5"
    _first_leg(config, t0, path)
    stored = read_run(path)
    assert stored.config.boundaries.right_velocity == [[0.0, 0.0], [0.01, -0.3], [0.05, -0.5]]
    assert np.array_equal(stored.inputs["boundaries.right_velocity"], [[0.0, 0.0], [0.01, -0.3], [0.05, -0.5]])
    table.unlink()
    _assert_same(restart(path, t_end=t_end).final, whole.final)


def test_a_callable_piston_continues_its_integrated_path(tmp_path):
    def velocity(t):
        return -0.4 * np.sin(30.0 * t) ** 2

    config, t0, t_end = _config("custom", n=60, span=0.05, overrides=[
        "geometry.nu=1", "boundaries.left='centre'", "boundaries.right='piston'"])
    _, continued = _both_ways(tmp_path, config, t0, t_end, right_velocity=velocity)
    assert continued.balance.work != 0.0


@pytest.mark.parametrize("stepping", ["global", "block"])
def test_a_run_stopped_by_a_signal_continues_as_if_never_stopped(tmp_path, stepping):
    config, _, t_end = _config("sod", n=60, span=0.05, overrides=[f"time.stepping='{stepping}'", "time.dt_max=0.0004"])
    config = _with(config, outputs=[])
    whole = Simulation(config).run()
    simulation = Simulation(config)
    path = tmp_path / "stopped.h5"

    def interrupt(state, dt, step):
        if step == 4:
            os.kill(os.getpid(), signal.SIGINT)

    with SnapshotWriter(path, config) as writer:
        with pytest.raises(RunInterrupted) as stopped:
            simulation.run(on_snapshot=lambda s, k: writer.write(s, k, simulation.checkpoint()), on_step=interrupt)
        writer.write(stopped.value.last_state, stopped.value.step, simulation.checkpoint())
    assert 0.0 < stopped.value.t < t_end
    continued = restart(path)
    _assert_same(continued.final, whole.final)
    assert continued.steps == whole.steps


def test_the_restart_time_picks_a_snapshot_and_unknown_times_are_refused(tmp_path):
    config, t0, t_end = _config("sod", n=60)
    path = tmp_path / "run.h5"
    simulation = Simulation(_with(config, t_end=t_end, outputs=[t0]))
    with SnapshotWriter(path, simulation.config) as writer:
        whole = simulation.run(on_snapshot=lambda s, k: writer.write(s, k, simulation.checkpoint()))
    _assert_same(restart(path, time=t0).final, whole.final)
    _assert_same(Simulation.from_snapshot(path, time=t0).state, whole.at(t0))
    with pytest.raises(sph1d.ConfigError, match="no snapshot at that time"):
        Simulation.from_snapshot(path, time=0.5 * t0)
    with pytest.raises(sph1d.ConfigError, match="must be later"):
        Simulation.from_snapshot(path, t_end=0.5 * t0)


def test_a_restart_to_an_earlier_end_drops_the_later_outputs(tmp_path, caplog):
    config = _with(sph1d.load_config("sod", n=60), t_end=0.02, outputs=[0.005, 0.015])
    simulation = Simulation(config)
    with SnapshotWriter(tmp_path / "a.h5", simulation.config) as writer:
        simulation.run(on_snapshot=lambda s, k: writer.write(s, k, simulation.checkpoint()))
    continued = restart(tmp_path / "a.h5", time=0.005, t_end=0.01)
    assert "dropped 0.015" in caplog.text
    assert [s.t for s in continued.snapshots][-1] == 0.01
    _assert_same(continued.final, Simulation(_with(config, t_end=0.01, outputs=[0.005])).run().final)
