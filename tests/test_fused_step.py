"""The fused step computes what the plain path computes, and the threaded one what the serial one does.

The fused step (sph1d.sph.step) performs the same floating-point operations
in the same order as SPHScheme.rates and the integrators, so the particle
arrays agree bit for bit; only the boundary power is summed in another
order.  Each case runs a few dozen steps of both paths side by side.
"""

import numba
import numpy as np
import pytest

import sph1d
from sph1d.config import ConfigError
from sph1d.stepper import FusedStepper, PlainStepper, make_stepper

FIELDS = ("r", "u", "e", "rho", "p", "c", "h")
RATES = ("drho", "du", "de", "drift", "vsig", "compression")

PISTON_SPHERE = [
    "geometry.r_min=1.0", "geometry.r_max=2.0", "boundaries.left=wall", "boundaries.right=piston",
    "boundaries.right_velocity=-0.3", "initial.regions=[{r_max=2.0, density=1.0, pressure=1.0}]",
]
CASES = [
    ("blast", 0, 300, []),
    ("sod", 0, 200, ["sph.kernel=quintic", "time.integrator=euler"]),
    ("sod", 0, 200, ["sph.kernel=wendland_c2", "particles.spacing=equal-mass"]),
    ("sod", 1, 200, ["sph.formulation=paper"]),
    ("sod", 1, 200, ["sph.formulation=omang", "sph.kernel=quintic", "sph.xsph=0.5"]),
    ("sod", 2, 200, ["sph.formulation=paper", "sph.axis_factor=2.0"]),
    ("sod", 2, 200, ["sph.formulation=omang", "time.integrator=euler"]),
    ("sedov", 2, 300, []),
    ("noh", 2, 200, []),
    ("guderley", 2, 200, []),
    ("homothermal", 1, 200, []),
    ("custom", 2, 100, PISTON_SPHERE),
    ("custom", 2, 100, [*PISTON_SPHERE, "sph.formulation=paper"]),
    ("custom", 0, 100, ["boundaries.left=piston", "boundaries.left_velocity=0.5", "boundaries.right=free"]),
    ("custom", 1, 100, ["eos.kind=isothermal", "initial.regions=[{r_max=0.5, density=2.0}, {r_max=1.0, density=1.0}]"]),
]


def _pair(problem, nu, n, overrides, threads=1):
    config = sph1d.load_config(problem, nu=nu, n=n, overrides=[*overrides, "problem.compare=none"])
    plain, fused = sph1d.Simulation(config), sph1d.Simulation(config)
    stepper = FusedStepper(fused.scheme, config.time.integrator, n, threads=threads)
    stepper.configure(config.time.courant, config.time.force_factor)
    return config, plain, fused, stepper


@pytest.mark.parametrize("problem,nu,n,overrides", CASES)
def test_fused_step_equals_the_plain_path(problem, nu, n, overrides):
    config, plain, fused, stepper = _pair(problem, nu, n, overrides)
    courant, force = config.time.courant, config.time.force_factor
    a, rates_a = plain.state, plain.rates
    b, rates_b = fused.state, fused.rates
    work_a = work_b = 0.0
    for _ in range(40):
        limit_a = plain.scheme.time_step(a, rates_a, courant, force)
        limit_b = stepper.time_step(b, rates_b, courant, force)
        assert (limit_b.dt, limit_b.criterion, limit_b.particle) == (limit_a.dt, limit_a.criterion, limit_a.particle)
        a, rates_a, (left_a, right_a) = plain.integrator.step(plain.scheme, a, rates_a, limit_a.dt)
        b, rates_b, (left_b, right_b), suspect = stepper.step(b, rates_b, limit_b.dt)
        assert not suspect
        for name in FIELDS:
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
        for name in RATES:
            assert np.array_equal(getattr(rates_a, name), getattr(rates_b, name)), name
        work_a += left_a + right_a
        work_b += left_b + right_b
    # the boundary power: the same terms, summed in another order
    assert abs(work_b - work_a) <= 1e-12 * abs(a.total_energy())


def test_a_whole_run_is_the_same_on_both_paths():
    config = sph1d.load_config("sod", nu=2, n=150, overrides=["problem.compare=none", "time.t_end=0.1"])
    runs = {}
    for path in ("plain", "fused"):
        config.engine.path = path
        simulation = sph1d.Simulation(config)
        runs[path] = simulation.run()
        assert simulation.stepper.name == path
    assert runs["plain"].steps == runs["fused"].steps > 40
    for name in FIELDS:
        assert np.array_equal(getattr(runs["plain"].final, name), getattr(runs["fused"].final, name))


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two threads")
@pytest.mark.parametrize("problem,nu,overrides", [("blast", 0, []), ("sod", 2, ["sph.formulation=paper"]), ("custom", 2, PISTON_SPHERE)])
def test_threaded_step_equals_the_serial_one(problem, nu, overrides):
    """Blocks of 512 particles: 3000 particles are six blocks on two threads."""
    config, _, serial, one = _pair(problem, nu, 3000, overrides)
    _, _, threaded, two = _pair(problem, nu, 3000, overrides, threads=2)
    a, rates_a = serial.state, serial.rates
    b, rates_b = threaded.state, threaded.rates
    for _ in range(20):
        dt = one.time_step(a, rates_a, config.time.courant, config.time.force_factor).dt
        a, rates_a, work_a, _ = one.step(a, rates_a, dt)
        b, rates_b, work_b, _ = two.step(b, rates_b, dt)
        for name in FIELDS:
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
        assert work_a == work_b


def test_the_stepper_is_chosen_by_what_it_supports():
    def stepper(*overrides, n=100):
        return sph1d.Simulation(sph1d.load_config("sod", n=n, overrides=list(overrides))).stepper

    assert isinstance(stepper(), FusedStepper) and stepper().threads == 1
    assert isinstance(stepper("engine.path=plain"), PlainStepper)
    for unsupported in ("sph.density=continuity", "sph.smoothing=mass", "time.integrator=rk2"):
        assert isinstance(stepper(unsupported), PlainStepper)
        with pytest.raises(ConfigError, match="does not support"):
            stepper(unsupported, "engine.path=fused")
    if numba.config.NUMBA_NUM_THREADS >= 2:
        assert stepper("engine.parallel_from=100").threads == numba.config.NUMBA_NUM_THREADS
        assert stepper("engine.parallel_from=101").threads == 1
    assert stepper("engine.threads=1", "engine.parallel_from=10").threads == 1


def test_a_failing_fused_step_reports_like_the_plain_path():
    """A density that goes non-positive is caught by the compiled checks and reported by Simulation._check."""
    messages = {}
    for path in ("plain", "fused"):
        config = sph1d.load_config("sod", n=50, overrides=[f"engine.path={path}", "time.courant=1.0", "time.force_factor=1.0",
                                                          "sph.alpha=0.0", "sph.beta=0.0", "problem.compare=none"])
        with pytest.raises(sph1d.SimulationError) as info:
            sph1d.run(config)
        messages[path] = str(info.value)
    assert messages["plain"] == messages["fused"]


def test_make_stepper_rejects_unknown_paths():
    simulation = sph1d.Simulation(sph1d.load_config("sod", n=50))
    with pytest.raises(ValueError, match="engine.path"):
        make_stepper(simulation.scheme, simulation.integrator, 50, path="fast")
