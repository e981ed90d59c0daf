"""Block (individual power-of-two) time steps against the global step: same solution, no worse energy.

The block scheme is the same leapfrog on each chunk of particles with its own
step, so it cannot reproduce the global run bit for bit (its steps are powers
of two of the output interval, and neighbours are predicted); the bounds
below are the measured differences (in the comments) with a margin.
"""

import functools

import numba
import numpy as np
import pytest

import sph1d
from sph1d.config import ConfigError


@functools.lru_cache(maxsize=None)
def _run(problem, nu, n, stepping, *overrides):
    """A run and its simulation, computed once per process (the tests below share them; none changes them)."""
    config = sph1d.load_config(problem, nu=nu, n=n, overrides=[f"time.stepping={stepping}", *overrides])
    simulation = sph1d.Simulation(config)
    return simulation.run(), simulation


def _both(problem, nu, n, *overrides, chunk=None):
    """The global and the block run of a configuration (``chunk``: time.block_size, which the global run ignores),
    both with the standard energy update (that of the block steps; ``auto`` is compatible on global steps)."""
    block = (f"time.block_size={chunk}",) if chunk else ()
    standard = ("sph.energy=standard",)
    return (_run(problem, nu, n, "global", *standard, *overrides),
            _run(problem, nu, n, "block", *standard, *overrides, *block))


def _l1_difference(a, b):
    """Mass-weighted L1 difference of the densities, relative: sum m |rho_a - rho_b| / sum m rho_a."""
    return np.sum(a.m * np.abs(b.rho - a.rho)) / np.sum(a.m * a.rho)


@pytest.mark.parametrize("nu,overrides,bound", [
    (0, [], 3e-5),                                   # measured 8.5e-6
    (0, ["particles.spacing=equal-mass"], 7e-5),     # 3.42e-5
    pytest.param(1, [], 6e-5, marks=pytest.mark.slow),  # 3.32e-5 (slow: the cylinder's reference, for it alone)
    (2, [], 1.1e-4),                                 # 5.64e-5
    pytest.param(2, ["sph.formulation=paper"], 5e-5, marks=pytest.mark.slow),  # 2.45e-5
])
def test_block_steps_agree_with_the_global_step_on_sod(nu, overrides, bound):
    n = 400 if nu == 0 else 300
    (glob, simulation_glob), (block, simulation_block) = _both("sod", nu, n, *overrides)
    l1_glob = simulation_glob.compare(glob.final)[2]
    l1_block = simulation_block.compare(block.final)[2]
    assert _l1_difference(glob.final, block.final) < bound
    # as close to the exact (or reference) solution: L1(rho) within 0.5 %
    assert abs(l1_block - l1_glob) < 5e-3 * l1_glob
    assert block.balance.mass_change == 0.0
    assert np.all(np.diff(block.final.r) > 0)


@pytest.mark.parametrize("nu,overrides", [
    (0, []), (0, ["particles.spacing=equal-mass"]),
    pytest.param(1, [], marks=pytest.mark.slow),  # (slow: it alone would compile the cylinder's block steps)
    (2, []),
])
def test_block_steps_keep_total_energy_at_least_as_well_on_sod(nu, overrides):
    """Measured imbalances (global, block): -1.4e-6, -6.5e-7; -1.9e-6, -7.1e-7; -3.5e-6, -1.6e-6; -4.2e-6, -1.6e-6."""
    (glob, _), (block, _) = _both("sod", nu, 400 if nu == 0 else 300, *overrides)
    assert abs(block.balance.energy_imbalance) <= abs(glob.balance.energy_imbalance)


@pytest.mark.parametrize("chunk,fraction", [(64, 0.1), (256, 0.25)])
def test_block_steps_skip_gas_at_rest(chunk, fraction):
    """A blast in cold gas at rest: the gas the shock has not reached costs nothing.

    Measured on 4000 particles (the hot ball in the first 20) to t = 0.01:
    the block steps do 0.077 (chunks of 64) and 0.195 (256, the default) of
    the particle updates of the global step; the densities differ by 4.1e-7
    and 4.5e-7 (L1, relative).  The energy imbalances, with the paper's
    viscosity (classic): +5.8e-6 (global), +5.4e-6 (64), -1.2e-6 (256); with
    the radial one (best, the default): +2.8e-6, +1.8e-5, +6.6e-6, so the
    block steps lose more than the global step here (measured, not explained).
    """
    (glob, _), (block, _) = _both("sedov", 2, 4000, "time.t_end=0.01", "problem.compare=none", chunk=chunk)
    assert block.particle_steps < fraction * glob.particle_steps
    assert _l1_difference(glob.final, block.final) < 1e-6
    assert abs(block.balance.energy_imbalance) < 3e-5


def test_block_steps_land_on_every_output_time():
    config = sph1d.load_config("sod", n=200, overrides=["time.stepping=block", "time.outputs=[0.05, 0.1, 0.15]",
                                                      "problem.compare=none"])
    result = sph1d.run(config)
    assert [s.t for s in result.snapshots] == [0.0, 0.05, 0.1, 0.15, 0.2]


def test_block_steps_need_the_leapfrog_and_summation_density():
    for unsupported in ("time.integrator=euler", "sph.density=continuity"):
        with pytest.raises(ConfigError, match="block"):
            sph1d.Simulation(sph1d.load_config("sod", n=100, overrides=["time.stepping=block", unsupported]))


def _final(problem, nu, n, *overrides):
    config = sph1d.load_config(problem, nu=nu, n=n, overrides=["time.stepping=block", "problem.compare=none",
                                                              *overrides])
    simulation = sph1d.Simulation(config)
    return simulation, simulation.run()


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two threads")
@pytest.mark.parametrize("problem,nu,n,overrides", [
    ("sedov", 2, 2000, ["time.t_end=0.004"]),                             # the shock's chunks and the hot centre
    pytest.param("sedov", 2, 4000, ["time.t_end=0.01", "sph.formulation=paper"], marks=pytest.mark.slow),
    pytest.param("sod", 1, 600, ["time.block_size=64"], marks=pytest.mark.slow),
    pytest.param("blast", 0, 1000, ["time.t_end=0.01", "time.block_size=64"],  # walls: ghost work summed in order
                 marks=pytest.mark.slow),  # (slow: it compiles the planar threaded block steps, a minute here)
])
def test_threaded_block_steps_give_the_serial_numbers_bit_for_bit(problem, nu, n, overrides):
    """The chunks' densities and rates side by side on two threads (several chunks a thread): every number as
    on one thread."""
    serial, one = _final(problem, nu, n, "engine.threads=1", *overrides)
    threaded, two = _final(problem, nu, n, "engine.threads=2", *overrides)
    assert serial.stepper.threads == 1 and threaded.stepper.threads == 2
    for name in ("r", "u", "e", "rho", "p", "h"):
        assert np.array_equal(getattr(one.final, name), getattr(two.final, name)), name
    assert one.particle_steps == two.particle_steps
    assert one.balance.energy_imbalance == two.balance.energy_imbalance


def test_block_steps_use_all_cores_from_parallel_from_particles(monkeypatch):
    from sph1d.engine import threads as choice

    monkeypatch.setattr(choice, "busy_cores", lambda sample=0.0: 0.0)  # an idle machine: the choice by size alone
    monkeypatch.setattr(choice, "usable_cores", lambda: numba.config.NUMBA_NUM_THREADS)

    def threads(*overrides):
        config = sph1d.load_config("sedov", n=400, overrides=["problem.compare=none", *overrides])
        return sph1d.Simulation(config).stepper.threads

    assert threads() == 1  # 400 < engine.parallel_from
    assert threads("engine.parallel_from=400") == numba.config.NUMBA_NUM_THREADS
    assert threads("engine.threads=1", "engine.parallel_from=10") == 1
