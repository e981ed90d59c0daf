"""Cullen & Dehnen's viscosity switch (sph.switch = cullen_dehnen): the slopes and the rate of div u it reads,
its formula, a smooth wave and a shock tube."""

import numpy as np
import pytest

import sph1d
from sph1d.config import SPHSection
from sph1d.engine.scheme import SPHScheme
from sph1d.exact.riemann import RiemannSolver
from sph1d.model.boundaries import Wall
from sph1d.model.eos import IdealGas
from sph1d.sph import fused
from sph1d.sph.indicator import divergence_and_rate, slopes
from sph1d.sph.layout import QU, STATE_ROWS

FLOOR, DECAY = 0.1, 0.1


def _rows(r, u, a, h, c=None, s=None, rho=None):
    """The state rows S and the rates Q (du/dt = a) of particles at r; masses for unit linear density."""
    n = r.size
    rho = np.ones(n) if rho is None else rho
    state = dict(r=r, u=u, e=np.ones(n), rho=rho, p=np.ones(n), c=np.ones(n) if c is None else c,
                 m=np.gradient(r) * rho, h=h, s=np.ones(n) if s is None else s)
    S = np.array([state[name] for name in STATE_ROWS], dtype=float)
    Q = np.zeros((QU + 1, n))
    Q[QU] = a
    return S, Q


def _irregular(n=80, seed=3, r_min=0.0):
    rng = np.random.default_rng(seed)
    edges = np.linspace(r_min, r_min + 1.0, n + 1)
    r = 0.5 * (edges[1:] + edges[:-1]) + 0.3 / n * rng.uniform(-1.0, 1.0, n)
    return r, np.full(n, 2.0 / n)


def test_the_slopes_are_exact_for_linear_fields_on_any_spacing_ends_included():
    r, h = _irregular()
    S, Q = _rows(r, 0.7 - 2.5 * r, 3.0 * r - 1.25, h)
    for i in range(r.size):
        du, da = slopes(S, Q, i)
        assert du == pytest.approx(-2.5, rel=1e-12) and da == pytest.approx(3.0, rel=1e-12), i


@pytest.mark.parametrize("nu", [0, 1, 2])
def test_the_rate_of_div_u_is_its_lagrangian_derivative_in_a_homologous_flow(nu):
    """u = k r with a = 0 moves every particle at its own constant speed: div u(t) = (1 + nu) k / (1 + k t), so
    D(div u)/Dt = -(1 + nu) k^2 at t = 0; the finite difference of the indicator's div u over a short time
    agrees with its rate."""
    k, dt = -0.8, 1e-6
    r, h = _irregular(r_min=0.5)
    S0, Q = _rows(r, k * r, np.zeros(r.size), h)
    S1, _ = _rows(r + dt * k * r, k * r, np.zeros(r.size), h)
    for i in range(r.size):
        div, rate = divergence_and_rate(S0, Q, i, nu)
        later, _ = divergence_and_rate(S1, Q, i, nu)
        assert div == pytest.approx((1 + nu) * k, rel=1e-12)
        assert rate == pytest.approx(-(1 + nu) * k * k, rel=1e-12)
        assert (later - div) / dt == pytest.approx(rate, rel=1e-5)


def _record(**sph):
    return SPHScheme(0, IdealGas(1.4), Wall(0.0), Wall(1.0),
                     SPHSection(switch_floor=FLOOR, switch_decay=DECAY, **sph)).record


def _switched(S, Q, dt, kind):
    out = np.empty(S.shape[1])
    fused.switch_after(tuple(_record(switch=kind)), dt, S, Q, out)
    return out


def test_the_switch_rises_at_once_to_its_local_value_and_decays_towards_it():
    """s_loc = (2h)^2 A / (c^2 + (2h)^2 A), A = -D(div u)/Dt where div u < 0: a particle below s_loc takes it,
    one above decays to it as exp(-l c dt / h), never below the floor."""
    n, k, h, c, dt = 60, -30.0, 0.02, 0.5, 1e-3
    r = np.linspace(0.0, 1.0, n)
    low, high = np.full(n, FLOOR), np.ones(n)
    S, Q = _rows(r, k * r, np.zeros(n), np.full(n, h), c=np.full(n, c), s=low)
    local = 4 * h * h * k * k / (c * c + 4 * h * h * k * k)  # A = k^2 in the planar homologous flow: 0.85
    assert local > FLOOR
    assert np.allclose(_switched(S, Q, dt, "cullen_dehnen"), local, rtol=1e-12)
    S[STATE_ROWS.index("s")] = high
    decayed = local + (1.0 - local) * np.exp(-DECAY * c / h * dt)
    assert np.allclose(_switched(S, Q, dt, "cullen_dehnen"), decayed, rtol=1e-12)
    S[STATE_ROWS.index("u")] = -k * r  # expanding: no source, s decays to the floor
    assert np.allclose(_switched(S, Q, 100.0, "cullen_dehnen"), FLOOR, rtol=1e-12)
    assert np.array_equal(_switched(S, Q, 0.0, "cullen_dehnen"), high)  # no time, no change


def test_a_smooth_sound_wave_leaves_the_switch_at_its_floor():
    """A sound wave of amplitude 1e-2 (u = eps c cos kx, a = eps c^2 k sin kx, 200 particles a wavelength):
    Cullen & Dehnen's local value is at most (2h)^2 eps k^2 = 4e-5, below the floor, so s stays there to the
    bit; Morris & Monaghan's, driven by the compression itself, rises (measured 2.8e-3 above the floor)."""
    n, eps, c, k = 400, 1e-2, 1.0, 2.0 * np.pi
    r = (np.arange(n) + 0.5) / n
    h = np.full(n, 2.0 / n)
    S, Q = _rows(r, eps * c * np.cos(k * r), eps * c * c * k * np.sin(k * r), h, s=np.full(n, FLOOR))
    compression = np.zeros((1, n))
    compression[0] = eps * c * k * np.sin(k * r)  # drho/dt = -rho du/dx
    assert np.all(_switched(S, Q, 1e-3, "cullen_dehnen") == FLOOR)
    assert _switched(S, np.vstack([compression, Q[QU:]]), 1e-3, "morris_monaghan").max() > FLOOR + 1e-3


@pytest.fixture(scope="module")
def sods():
    """Sod's tube at N = 400 with each switch at floor 0.1, and without: final state and L1(rho) of each."""
    out = {}
    for name, overrides in (("none", []), ("morris_monaghan", [f"sph.switch_floor={FLOOR}"]),
                            ("cullen_dehnen", [f"sph.switch_floor={FLOOR}", "sph.switch=cullen_dehnen"])):
        simulation = sph1d.Simulation(sph1d.load_config("sod", n=400, overrides=overrides))
        final = simulation.run().final
        out[name] = final, simulation.compare(final)[2]
    return out


def test_on_sods_tube_the_switch_is_up_at_the_shock_and_at_its_floor_behind_it(sods):
    """Between the contact and the shock the gas is compressed no more: Cullen & Dehnen's s has decayed to its
    floor there (its target is 0), Morris & Monaghan's, which decays towards an equilibrium with the
    compression that remains, has not (measured: 0 against up to 0.14 of the range above the floor)."""
    jumps = RiemannSolver().jumps(0.2)
    contact, shock = jumps["contact"], jumps["right_shock"]
    final = sods["cullen_dehnen"][0]
    h = np.median(final.h)
    at_shock = np.abs(final.r - shock) < 2.0 * h
    assert final.s[at_shock].max() > 0.5  # measured 0.60 (Morris & Monaghan: 0.78)
    plateau = (final.r > contact + 4.0 * h) & (final.r < shock - 6.0 * h)
    above = {kind: (sods[kind][0].s[plateau] - FLOOR) / (1.0 - FLOOR) for kind in ("cullen_dehnen", "morris_monaghan")}
    assert above["cullen_dehnen"].max() < 1e-3 and above["morris_monaghan"].max() > 0.05
    assert np.all(final.s >= FLOOR) and np.all(final.s < 1.0)


def test_the_switch_brings_sods_tube_closer_to_the_exact_density(sods):
    """Measured at N = 400: 2.50e-3 against 2.74e-3 without a switch (docs/engine.md 7.2)."""
    assert sods["cullen_dehnen"][1] < 0.95 * sods["none"][1]
