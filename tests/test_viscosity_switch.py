"""The viscosity switch (sph.switch_floor < 1): each particle's factor s of the viscosity, against its
equation, a shock tube and the energy it must conserve."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import sph1d
from sph1d.config import SPHSection
from sph1d.engine.scheme import SPHScheme
from sph1d.exact.riemann import RiemannSolver
from sph1d.model.boundaries import Centre, Free, Wall
from sph1d.model.eos import IdealGas
from sph1d.model.geometry import shell_volume
from sph1d.sph import fused
from sph1d.sph.layout import QRHO, STATE_ROWS
from sph1d.state import ParticleState

FLOOR, DECAY = 0.1, 0.1


def _record(**sph):
    return SPHScheme(0, IdealGas(1.4), Wall(0.0), Wall(1.0), SPHSection(**sph)).record


def _switched(s, compression, rho, h, c, dt):
    """fused.switch_after on one particle per entry."""
    n = s.size
    state = dict(r=np.zeros(n), u=np.zeros(n), e=np.zeros(n), rho=rho, p=np.zeros(n), c=c, m=np.ones(n), h=h, s=s)
    S = np.array([state[name] for name in STATE_ROWS], dtype=float)
    Q = np.zeros((QRHO + 1, n))
    Q[QRHO] = compression
    out = np.empty(n)
    fused.switch_after(tuple(_record(switch_floor=FLOOR, switch_decay=DECAY)), dt, S, Q, out)
    return out


def test_the_switch_decays_as_its_equation_says():
    """From above its equilibrium, s follows ds/dt = -(s - floor) l c / h + S (1 - s), S = drho/dt / rho, exactly
    for rates frozen over the step (compared with an accurate numerical solution)."""
    rho, h, c, dt = 2.0, 0.01, 1.5, 0.004
    for s0, compression in ((1.0, 0.0), (0.9, 3.0), (0.5, 10.0), (0.3, -5.0)):
        decay, source = DECAY * c / h, max(compression / rho, 0.0)
        ode = solve_ivp(lambda t, s: -(s - FLOOR) * decay + source * (1.0 - s), (0.0, dt), [s0], rtol=1e-12, atol=1e-14)
        s1 = _switched(np.array([s0]), np.array([compression]), np.array([rho]), np.array([h]), np.array([c]), dt)[0]
        assert s1 == pytest.approx(ode.y[0, -1], rel=1e-9), (s0, compression)
        assert FLOOR < s1 < s0


def test_the_switch_rises_to_its_equilibrium_at_once_and_stays_between_floor_and_one():
    rho, h, c, dt = 1.0, 0.01, 1.0, 1e-4
    compression = np.array([0.0, 1.0, 100.0, 1e4, 1e8])
    s1 = _switched(np.full(5, FLOOR), compression, np.full(5, rho), np.full(5, h), np.full(5, c), dt)
    decay = DECAY * c / h
    equilibrium = (FLOOR * decay + compression / rho) / (decay + compression / rho)
    assert np.allclose(s1, equilibrium, rtol=1e-14, atol=0.0)
    assert s1[0] == FLOOR and np.all(np.diff(s1) > 0.0) and 0.999 < s1[-1] <= 1.0


def test_cold_gas_at_rest_and_a_step_of_length_zero_leave_the_switch_alone():
    s0 = np.array([0.7, 0.4])
    assert np.array_equal(_switched(s0, np.zeros(2), np.ones(2), np.full(2, 0.01), np.zeros(2), 0.01), s0)
    assert np.array_equal(_switched(s0, np.array([5.0, -1.0]), np.ones(2), np.full(2, 0.01), np.ones(2), 0.0), s0)


def test_without_the_switch_every_particle_keeps_the_full_viscosity_to_the_bit():
    result = sph1d.run(sph1d.load_config("sod", n=100, overrides=["problem.compare=none"]))
    assert np.all(result.final.s == 1.0)


def _sod(*overrides):
    """Sod's tube at N = 400: (the final state, its L1(rho) against the exact solution)."""
    simulation = sph1d.Simulation(sph1d.load_config("sod", n=400, overrides=list(overrides)))
    final = simulation.run().final
    return final, simulation.compare(final)[2]


@pytest.fixture(scope="module")
def sod_with_the_switch():
    return _sod(f"sph.switch_floor={FLOOR}", f"sph.switch_decay={DECAY}")


def test_the_switch_is_up_at_the_shock_and_at_its_floor_in_the_rarefaction(sod_with_the_switch):
    """Sod's tube at t = 0.2: s well above its floor at the shock, where the gas is compressed; in the
    rarefaction, which expands the gas (no source), s has decayed from 1 to within a few per cent of its range
    above the floor (about 4 decay times h / (l c) have passed)."""
    final = sod_with_the_switch[0]
    jumps = RiemannSolver().jumps(final.t)
    head, tail, shock = jumps["left_rarefaction_head"], jumps["left_rarefaction_tail"], jumps["right_shock"]
    h = np.median(final.h)
    at_shock = np.abs(final.r - shock) < 2.0 * h
    fan = (final.r > head + 4.0 * h) & (final.r < tail - 4.0 * h)
    assert final.s[at_shock].max() > 0.5  # measured 0.78: Sod's shock is weak (Mach 1.75)
    decayed = (final.s[fan] - FLOOR) / (1.0 - FLOOR)  # measured at most 0.027
    assert np.all(decayed < 0.05), decayed.max()
    assert np.all(final.s >= FLOOR) and np.all(final.s <= 1.0)


def test_the_switch_brings_sods_tube_closer_to_the_exact_density(sod_with_the_switch):
    """Measured at N = 400: 2.52e-3 with the switch at floor 0.1 against 2.74e-3 without (docs/engine.md 7.2)."""
    assert sod_with_the_switch[1] < 0.95 * _sod()[1]


@pytest.mark.parametrize("nu", [0, 2])
def test_the_switched_viscosity_conserves_energy_pair_by_pair(nu):
    """s_ij = (s_i + s_j) / 2 is symmetric, so the pair terms still cancel in sum m (u du/dt + de/dt)."""
    rng = np.random.default_rng(5)
    n = 150
    edges = np.linspace(0.0, 1.0, n + 1)
    r = 0.5 * (edges[1:] + edges[:-1]) + 0.2 / n * rng.uniform(-1, 1, n)
    zeros = np.zeros(n)
    state = ParticleState(0.0, r, rng.normal(0.0, 1.0, n), rng.uniform(1.0, 3.0, n), np.ones(n), zeros.copy(),
                          zeros.copy(), shell_volume(edges[:-1], edges[1:], nu), zeros.copy(),
                          s=rng.uniform(FLOOR, 1.0, n))
    left = Centre(0.0) if nu else Free(0.0)
    scheme = SPHScheme(nu, IdealGas(1.4), left, Free(1.0), SPHSection(formulation="omang", switch_floor=FLOOR))
    rates = scheme.rates(state.copy())
    full = scheme.rates(ParticleState(**{**vars(state), "s": None}))
    total = float(np.sum(state.m * (state.u * rates.du + rates.de)))
    scale = float(np.sum(state.m * np.abs(state.u * rates.du)))
    assert abs(total) < 1e-12 * scale
    assert not np.array_equal(rates.du, full.du)  # the switch acts


@pytest.mark.parametrize("problem,nu,overrides", [
    # the plane and the point explosion with -m slow: each is a variant of the loops to compile for these
    # tests alone (the pairs are those of the sphere's case, which also has the centre and a piston)
    pytest.param("sod", 0, (), marks=pytest.mark.slow),
    ("noh", 2, ()),
    pytest.param("sedov", 2, ("time.stepping=global", "time.t_end=0.05"), marks=pytest.mark.slow),
])
def test_the_compatible_update_keeps_energy_to_round_off_with_the_switch(problem, nu, overrides):
    config = sph1d.load_config(problem, nu=nu, n=200, overrides=["sph.energy=compatible", "problem.compare=none",
                                                                 f"sph.switch_floor={FLOOR}", *overrides])
    result = sph1d.run(config)
    assert np.any(result.final.s < 0.5)  # the switch acted
    assert abs(result.balance.energy_imbalance) < 1e-12
