"""Every registered integrator: conservation, and its order on a smooth acoustic wave."""

import numpy as np
import pytest

from sph1d.model.boundaries import Periodic
from sph1d.config import SPHSection
from sph1d.model.eos import IdealGas
from sph1d.engine.integrators import INTEGRATORS
from sph1d.engine.scheme import SPHScheme
from sph1d.state import ParticleState

GAMMA = 1.4


def _acoustic_wave(n, amplitude=1e-4):
    """A right-going sound wave of unit sound speed on equal-mass particles, periodic on [0, 1)."""
    s = (np.arange(n) + 0.5) / n
    x = s.copy()
    for _ in range(60):  # mass coordinate s = x + A (1 - cos 2 pi x) / (2 pi)
        x = s + amplitude / (2 * np.pi) * (np.cos(2 * np.pi * x) - 1.0)
    rho = 1.0 + amplitude * np.sin(2 * np.pi * x)
    u = amplitude * np.sin(2 * np.pi * x)
    p = rho**GAMMA / GAMMA
    eos = IdealGas(GAMMA)
    e = eos.energy_from_pressure(rho, p)
    zeros = np.zeros(n)
    state = ParticleState(0.0, x, u, e, rho.copy(), p, zeros.copy(), np.full(n, 1.0 / n), zeros.copy())
    scheme = SPHScheme(0, eos, Periodic(0.0), Periodic(1.0), SPHSection(alpha=0.0, beta=0.0))
    return state, scheme


def _advance(integrator, n, t_end, courant=0.3):
    state, scheme = _acoustic_wave(n)
    rates = scheme.rates(state)
    energy0 = state.total_energy()
    while state.t < t_end - 1e-14:
        dt = min(scheme.time_step(state, rates, courant, 0.25).dt, t_end - state.t)
        state, rates, _ = integrator.step(scheme, state, rates, dt)
    exact = 1e-4 * np.sin(2 * np.pi * (state.r - state.t))
    return np.mean(np.abs(state.u - exact)) / 1e-4, state, energy0


@pytest.mark.parametrize("name", list(INTEGRATORS))
def test_integrator_keeps_mass_and_order(name):
    error, state, _ = _advance(INTEGRATORS[name], 64, 0.25)
    assert np.all(np.diff(state.r) > 0)
    assert state.m.sum() == pytest.approx(1.0, abs=1e-15)
    assert error < 0.05


@pytest.mark.parametrize("name", [k for k, v in INTEGRATORS.items() if v.order == 2])
def test_second_order_integrators_converge_at_second_order(name):
    """With h = 2 dr the cubic spline is exact on a lattice, so the wave converges at order 2
    (measured orders 1.97 and 1.99 for the leapfrog)."""
    errors = [_advance(INTEGRATORS[name], n, 1.0)[0] for n in (32, 64, 128)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 1.8)


def test_euler_is_first_order_in_time():
    """At a fixed spacing the paper's Euler step has an error linear in the Courant number."""
    errors = [_advance(INTEGRATORS["euler"], 64, 1.0, courant)[0] for courant in (0.2, 0.1, 0.05)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 0.8)


def test_leapfrog_energy_error_is_second_order_in_time():
    drift = []
    for courant in (0.2, 0.1):
        _, state, energy0 = _advance(INTEGRATORS["leapfrog"], 64, 1.0, courant)
        drift.append(abs(state.total_energy() - energy0) / energy0)
    assert drift[1] < drift[0] / 3.0
