"""The plain, the fused and the block steps compute the same numbers: cases generated from the registries.

Every combination of geometry, kernel, formulation, integrator and pair of
ends that the configuration accepts (from :mod:`sph1d.names`, so a new name
is covered the day it is added), with the equation of state and XSPH
rotating through their choices, runs a few steps on each path that can run
it:

- plain (the gather loops between the integrators of engine.integrators)
  against fused (one compiled call per step): every array bit for bit, the
  ghost work to round-off (summed in another order);
- block time steps on one level (a step shorter than every particle's
  limit, so that every chunk is active at every substep) against the global
  leapfrog with that step: bit for bit.

The default run takes the cases of the default kernel (on block steps
planar, or in a sphere with Omang's formulation); the rest run with ``-m
slow`` (see :func:`_by_default`).
"""

from __future__ import annotations

import itertools
import math

import numba
import numpy as np
import pytest

import sph1d
from sph1d import names
from sph1d.config import ConfigError
from sph1d.engine.scheme import SPHScheme
from sph1d.engine.steppers import BlockStepper, FusedStepper, PlainStepper
from sph1d.model.setup import physical_setup
from sph1d.sph import tiles

FIELDS = ("r", "u", "e", "rho", "p", "c", "h", "s")
RATES = ("du", "de", "drift", "vsig", "compression")
STEPS = 5
N = 40


def _overrides(nu, kernel, formulation, integrator, left, right, eos, xsph, viscosity, conductivity, switch, kind):
    r_min = 0.0 if (left == "centre" or nu == 0) else 1.0
    r_max, middle = r_min + 1.0, r_min + 0.5
    if eos == "isothermal":
        regions = f"[{{r_max={middle}, density=1.0, velocity=0.0}}, {{r_max={r_max}, density=0.5, velocity=-0.3}}]"
    else:
        regions = (f"[{{r_max={middle}, density=1.0, velocity=0.0, pressure=1.0}}, "
                   f"{{r_max={r_max}, density=0.5, velocity=-0.3, pressure=0.4}}]")
    return [
        f"geometry.r_min={r_min}", f"geometry.r_max={r_max}", f"initial.regions={regions}",
        f"sph.kernel={kernel}", f"sph.formulation={formulation}", f"time.integrator={integrator}",
        f"boundaries.left={left}", f"boundaries.right={right}", f"eos.kind={eos}", f"sph.xsph={xsph}",
        f"boundaries.left_velocity={0.2 if left == 'piston' else 0.0}",
        f"boundaries.right_velocity={-0.2 if right == 'piston' else 0.0}",
        "eos.p_inf=0.1", "problem.compare=none", "engine.threads=1", "time.block_size=16",
        f"sph.viscosity={viscosity}", f"sph.conductivity={conductivity}", f"sph.switch_floor={switch}",
        f"sph.switch={kind}",
        "sph.energy=standard",  # the plain path's (auto would be compatible on the fused steps only)
    ]


DEFAULT_KERNEL = sph1d.default_config("custom").sph.kernel
# the viscosity switch's (floor, kind) in the rotation: off, and each kind on
SWITCHES = ((1.0, "morris_monaghan"), (0.2, "morris_monaghan"), (0.2, "cullen_dehnen"))


def _by_default(stepper, nu, kernel, formulation, switch) -> bool:
    """Whether a case runs on ``stepper`` by default (the rest with -m slow): the default kernel, and on block
    steps or with the viscosity switch planar or in a sphere with the formulation of the default schemes
    (Omang's; every planar pair is classical).  Each kernel, geometry, formulation and the switch is a variant
    of the loops to compile (sph.variants), up to two minutes each here; the other kernels take the paths of
    the default one through the loops but for the cubic spline's vectorised averaged pairs, the cylinder's
    block steps are the sphere's with the ring kernel (the default problem on block steps, the point
    explosion, is spherical), and the switch reads one more row in the same pair terms everywhere."""
    if stepper is BlockStepper or switch < 1.0:
        return kernel == DEFAULT_KERNEL and (nu == 0 or (nu == 2 and formulation == "omang"))
    return kernel == DEFAULT_KERNEL


def _generate():
    """Every accepted combination, as (nu, overrides, id, the steppers that can run it, the kernel, the
    formulation, the switch's floor); EOS, XSPH, viscosity, conductivity and the viscosity switch rotate so
    that each of their values is paired with each path."""
    cases = []
    rotation = itertools.cycle(itertools.product(names.EOS, (0.0, 0.5), names.VISCOSITIES, (0.0, 1.0), SWITCHES))
    for nu, kernel, formulation, integrator, left, right in itertools.product(
            (0, 1, 2), names.KERNELS, names.FORMULATIONS, names.INTEGRATORS, names.BOUNDARIES, names.BOUNDARIES):
        if nu == 0 and formulation != names.FORMULATIONS.name(0):
            continue  # for nu = 0 the formulations are the same scheme
        eos, xsph, viscosity, conductivity, (switch, kind) = next(rotation)
        overrides = _overrides(nu, kernel, formulation, integrator, left, right, eos, xsph, viscosity, conductivity,
                               switch, kind)
        try:
            config = sph1d.load_config("custom", nu=nu, n=N, overrides=overrides)
        except ConfigError:
            continue  # a combination the configuration refuses (e.g. a centre on the right)
        steppers = {stepper for stepper in (FusedStepper, BlockStepper) if _runs_on(stepper, config)}
        name = (f"nu{nu}-{kernel}-{formulation}-{integrator}-{left}-{right}-{eos}-{viscosity}-c{conductivity}-s{switch}"
                + ("-cd" if switch < 1.0 and kind == "cullen_dehnen" else ""))
        cases.append((nu, overrides, name, steppers, kernel, formulation, switch))
    return cases


def _params(stepper=None):
    """The generated cases that ``stepper`` can run (all if None), marked slow where not run by default."""
    params = []
    for nu, overrides, name, steppers, kernel, formulation, switch in _GENERATED:
        if stepper is None or stepper in steppers:
            default = _by_default(stepper or FusedStepper, nu, kernel, formulation, switch)
            params.append(pytest.param(nu, overrides, id=name, marks=() if default else pytest.mark.slow))
    return params


def _runs_on(stepper, config) -> bool:
    """Whether ``stepper`` (a stepper class) can run a configuration."""
    setup = physical_setup(config)
    scheme = SPHScheme(config.geometry.nu, setup.eos, setup.left, setup.right, config.sph,
                       integrator=config.time.integrator)
    return not stepper.unsupported(scheme, config.time.integrator)


_GENERATED = _generate()
CASES = _params()
FUSED_CASES = _params(FusedStepper)
BLOCK_CASES = _params(BlockStepper)


def test_the_cases_cover_every_registered_name():
    seen = {key: set() for key in ("sph.kernel", "sph.formulation", "time.integrator", "boundaries.left",
                                   "boundaries.right", "eos.kind", "sph.viscosity", "sph.conductivity",
                                   "sph.switch_floor")}
    for case in CASES:
        for item in case.values[1]:
            key, value = item.split("=", 1)
            if key in seen:
                seen[key].add(value)
    assert seen["sph.kernel"] == set(names.KERNELS)
    assert seen["sph.formulation"] == set(names.FORMULATIONS)
    assert seen["time.integrator"] == set(names.INTEGRATORS)
    assert seen["boundaries.left"] | seen["boundaries.right"] == set(names.BOUNDARIES)
    assert seen["eos.kind"] == set(names.EOS)
    assert seen["sph.viscosity"] == set(names.VISCOSITIES)
    assert seen["sph.conductivity"] == {"0.0", "1.0"}
    assert seen["sph.switch_floor"] == {"1.0", "0.2"}
    switched = {kind for case in CASES for kind in names.SWITCHES if "sph.switch_floor=0.2" in case.values[1]
                and f"sph.switch={kind}" in case.values[1]}
    assert switched == set(names.SWITCHES)
    assert FUSED_CASES and BLOCK_CASES
    default = [case for case in CASES if not case.marks]
    kernels = {item.split("=", 1)[1] for case in default for item in case.values[1] if item.startswith("sph.kernel=")}
    assert kernels == {DEFAULT_KERNEL}  # the rest with -m slow
    assert {case.values[0] for case in default} == {0, 1, 2}


def _simulation(nu, overrides, *extra):
    return sph1d.Simulation(sph1d.load_config("custom", nu=nu, n=N, overrides=[*overrides, *extra]))


def _same(a, b, what):
    for name in FIELDS:
        assert np.array_equal(getattr(a, name), getattr(b, name)), f"{what}: {name}"


@pytest.mark.parametrize("nu,overrides", FUSED_CASES)
def test_plain_and_fused_steps_are_the_same(nu, overrides):
    plain = _simulation(nu, overrides, "engine.path=plain")
    fused = _simulation(nu, overrides, "engine.path=fused")
    one, two = plain.stepper, fused.stepper
    assert isinstance(one, PlainStepper) and isinstance(two, FusedStepper)
    a, rates_a = plain.state, plain.rates
    b, rates_b = fused.state, fused.rates
    _same(a, b, "initial state")  # the fused path's own rates of the initial state (a step of length zero)
    for name in RATES:
        assert np.array_equal(getattr(rates_a, name), getattr(rates_b, name)), f"initial {name}"
    work_a = work_b = 0.0
    for _ in range(STEPS):
        limit_a, limit_b = one.time_step(a, rates_a), two.time_step(b, rates_b)
        assert (limit_a.dt, limit_a.criterion, limit_a.particle) == (limit_b.dt, limit_b.criterion, limit_b.particle)
        a, rates_a, (left_a, right_a), _ = one.step(a, rates_a, limit_a.dt)
        b, rates_b, (left_b, right_b), suspect = two.step(b, rates_b, limit_b.dt)
        _same(a, b, "fused")
        for name in RATES:
            assert np.array_equal(getattr(rates_a, name), getattr(rates_b, name)), name
        work_a += left_a + right_a
        work_b += left_b + right_b
    assert abs(work_b - work_a) <= 1e-12 * abs(a.total_energy())


@pytest.mark.parametrize("nu,overrides", BLOCK_CASES)
def test_block_steps_on_one_level_are_the_global_leapfrog(nu, overrides):
    glob = _simulation(nu, overrides, "engine.path=fused")
    block = _simulation(nu, overrides, "time.stepping=block")
    one, blocks = glob.stepper, block.stepper
    assert isinstance(blocks, BlockStepper)
    dt = 0.25 * one.time_step(glob.state, glob.rates).dt  # below every particle's limit: one level
    a, rates_a = glob.state, glob.rates
    blocks.start(block.state, block.rates)
    t = block.state.t
    for _ in range(STEPS):
        t_next = t + dt
        a, rates_a, _, _ = one.step(a, rates_a, t_next - t)  # the step the block steps take, to the last bit
        done = blocks.advance(t_next, dt, 0.0)
        t = t_next
        assert done.limit == "finest level 0" and done.steps == 1
        _same(a, done.state, "block")


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two threads")
@pytest.mark.parametrize("problem,nu,overrides", [
    ("blast", 0, []),
    pytest.param("sod", 2, ["sph.formulation=paper"], marks=pytest.mark.slow),  # (each compiles a threaded
    pytest.param("sod", 1, [], marks=pytest.mark.slow),                         # variant no other test needs)
    pytest.param("custom", 2, ["geometry.r_min=1.0", "geometry.r_max=2.0", "boundaries.left=wall",
                               "boundaries.right=piston", "boundaries.right_velocity=-0.3",
                               "initial.regions=[{r_max=2.0, density=1.0, pressure=1.0}]"], marks=pytest.mark.slow),
])
def test_threaded_step_equals_the_serial_one(problem, nu, overrides):
    """Tiles of 512 particles: 3000 particles are six tiles on two threads."""
    runs = []
    for threads in (1, 2):
        config = sph1d.load_config(problem, nu=nu, n=3000, overrides=[
            *overrides, "problem.compare=none", "time.stepping=global", f"engine.threads={threads}"])
        simulation = sph1d.Simulation(config)
        assert simulation.stepper.threads == threads
        state, rates, stepper = simulation.state, simulation.rates, simulation.stepper
        works = []
        for _ in range(20):
            dt = stepper.time_step(state, rates).dt
            state, rates, work, _ = stepper.step(state, rates, dt)
            works.append(work)
        runs.append((state.copy(), works))
    _same(runs[0][0], runs[1][0], "threads")
    assert runs[0][1] == runs[1][1]


def test_a_whole_run_is_the_same_on_both_paths():
    runs = {}
    for path in ("plain", "fused"):
        config = sph1d.load_config("sod", nu=2, n=150, overrides=["problem.compare=none", "time.t_end=0.1",
                                                                f"engine.path={path}"])
        simulation = sph1d.Simulation(config)
        runs[path] = simulation.run()
        assert simulation.stepper.name == path
    assert runs["plain"].steps == runs["fused"].steps > 40
    _same(runs["plain"].final, runs["fused"].final, "run")
    assert math.isclose(runs["plain"].balance.energy_imbalance, runs["fused"].balance.energy_imbalance,
                        rel_tol=1e-9, abs_tol=1e-15)


def test_the_stepper_is_chosen_by_what_it_supports(monkeypatch):
    from sph1d.engine import threads

    monkeypatch.setattr(threads, "busy_cores", lambda sample=0.0: 0.0)  # an idle machine: the choice by size alone
    monkeypatch.setattr(threads, "usable_cores", lambda: numba.config.NUMBA_NUM_THREADS)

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


@pytest.mark.parametrize("h_factor,kept", [(2.0, True), (3.6, False)])
def test_the_spheres_averaged_pairs_keep_their_kernels_where_the_reach_is_short(h_factor, kept):
    """In a sphere with Omang's formulation and the cubic spline the tiles keep each pair's kernel from the
    densities to the rates, for offsets up to ``tiles.KEPT_OFFSETS`` (h = 2 spacings reach 4); a tile with
    a pair farther apart (h = 3.6 spacings: 7) is summed by the gather loops.  Both give the plain path's
    numbers to the bit."""
    overrides = ["problem.compare=none", "engine.threads=1", "time.stepping=global", f"sph.h_factor={h_factor}"]
    runs = {}
    for path in ("plain", "fused"):
        simulation = sph1d.Simulation(sph1d.load_config("sod", nu=2, n=300, overrides=[*overrides,
                                                                                        f"engine.path={path}"]))
        state, rates, stepper = simulation.state, simulation.rates, simulation.stepper
        for _ in range(STEPS):
            state, rates, _, _ = stepper.step(state, rates, stepper.time_step(state, rates).dt)
        runs[path] = (state, stepper)
    _same(runs["plain"][0], runs["fused"][0], "fused")
    state, fused = runs["fused"]
    assert fused._work.K.shape[2] >= state.n  # room kept for the kernels
    reach = max(k for k in range(1, 12)
                if np.any(np.abs(state.r[k:] - state.r[:-k]) < (state.h[k:] + state.h[:-k])))
    assert (reach <= tiles.KEPT_OFFSETS) == kept, reach


def test_a_tile_keeps_its_kernels_unless_a_pair_is_farther_apart_than_the_room():
    """``k_max`` bounds each particle's reach with its own h, and exceeds the kept offsets at shocks and at the
    Sedov centre although no pair there interacts that far: the spans decide."""
    n, k_max, kept = 100, 9, tiles.KEPT_OFFSETS
    K = tiles.kept_kernels(n, True)
    spans = np.zeros((2, 2 * k_max + 1), dtype=np.int64)
    spans[:, k_max - kept:k_max + kept + 1] = [[10], [20]]  # pairs up to kept apart
    assert tiles.has_room(K, spans, k_max, n)
    assert not tiles.has_room(K, spans, k_max, n + 1)  # K has no column for particle n
    assert not tiles.has_room(tiles.kept_kernels(n, False), spans, k_max, n)
    for k in (kept + 1, -kept - 1, k_max):
        wider = spans.copy()
        wider[:, k_max + k] = [12, 13]
        assert not tiles.has_room(K, wider, k_max, n), k


def test_kept_tiles_beside_a_tile_of_the_gather_loops_read_the_kernels_it_kept():
    """Offset -k of a tile reads the pairs whose left particle is in the tile to its left, which keeps them
    even where a wider pair sends it to the gather loops: a tenfold density jump of equal-mass shells puts
    pairs 7 and more apart in the tiles at the jump only; fused and plain steps agree to the bit."""
    overrides = [*_overrides(2, "cubic", "omang", "leapfrog", "centre", "wall", "ideal", 0.0, "radial", 0.0,
                             1.0, "morris_monaghan"),
                 "particles.spacing=equal-mass",
                 "initial.regions=[{r_max=0.5, density=1.0, pressure=1.0}, {r_max=1.0, density=0.1, pressure=1.0}]"]
    runs = {}
    for path in ("plain", "fused"):
        simulation = sph1d.Simulation(sph1d.load_config("custom", nu=2, n=2000, overrides=[
            *overrides, f"engine.path={path}"]))
        state, rates, stepper = simulation.state, simulation.rates, simulation.stepper
        for _ in range(STEPS):
            state, rates, _, _ = stepper.step(state, rates, stepper.time_step(state, rates).dt)
        runs[path] = state
    _same(runs["plain"], runs["fused"], "fused")
    state = runs["fused"]
    reach = np.zeros(state.n, dtype=int)  # the widest interacting pair of each particle, in index
    for k in range(1, 40):
        near = np.abs(state.r[k:] - state.r[:-k]) < (state.h[k:] + state.h[:-k])
        reach[k:][near] = k
        reach[:-k][near] = np.maximum(reach[:-k][near], k)
    wide = [bool(reach[a:a + tiles.TILE].max() > tiles.KEPT_OFFSETS) for a in range(0, state.n, tiles.TILE)]
    assert any(wide) and not all(wide), wide


def test_block_steps_on_one_level_reflect_a_shell_at_the_centre_as_the_global_leapfrog_does():
    """A shell of Noh's implosion passes through the centre at the 32nd step: the block steps reflect it before
    its h is taken from the spacing, as the leapfrog does, and chunks of 2 particles widen the rings (the
    prediction is repeated after the reflection): bit for bit the global leapfrog."""
    overrides = ["problem.compare=none", "engine.threads=1"]
    glob = sph1d.Simulation(sph1d.load_config("noh", nu=2, n=40, overrides=[*overrides, "engine.path=fused"]))
    block = sph1d.Simulation(sph1d.load_config("noh", nu=2, n=40, overrides=[
        *overrides, "time.stepping=block", "time.block_size=2"]))
    one, blocks = glob.stepper, block.stepper
    dt = 0.25 * one.time_step(glob.state, glob.rates).dt
    a, rates_a = glob.state, glob.rates
    blocks.start(block.state, block.rates)
    t, crossed = block.state.t, False
    for _ in range(40):
        t_next = t + dt
        a, rates_a, _, _ = one.step(a, rates_a, t_next - t)  # the step the block steps take, to the last bit
        done = blocks.advance(t_next, dt, 0.0)
        t = t_next
        assert done.limit == "finest level 0"
        _same(a, done.state, "block")
        crossed |= a.u[0] > 0.0
    assert crossed
