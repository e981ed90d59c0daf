"""The smooth approximation <f(x)>, the L1 norm and the practical order."""

import numpy as np
import pytest

from sph1d.verify.analysis import l1_norm, practical_orders, smoothed, window_mean_error
from sph1d.state import ParticleState


def _lattice(n=100, field=lambda x: np.ones_like(x)):
    dx = 1.0 / n
    r = (np.arange(n) + 0.5) * dx
    rho = np.ones(n)
    return ParticleState(0.0, r, field(r), np.full(n, 2.0), rho, field(r), np.ones(n), rho * dx, np.full(n, 2.0 * dx))


def test_uniform_and_linear_fields_are_reproduced_inside():
    state = _lattice(field=lambda x: 3.0 + 2.0 * x)
    x = np.linspace(0.1, 0.9, 81)
    # h = 2 dx: the cubic spline reproduces constants and linear functions on a lattice exactly
    assert smoothed(state, x, "pressure") == pytest.approx(3.0 + 2.0 * x, rel=1e-12)
    assert smoothed(state, x, "density") == pytest.approx(np.ones_like(x), rel=1e-12)


def test_mirror_images_keep_the_ends_from_sagging():
    state = _lattice()
    x = np.array([0.0, 0.005, 0.995, 1.0])
    plain = smoothed(state, x, "density")
    walls = smoothed(state, x, "density", left=("wall", 0.0, 0.0), right=("wall", 1.0, 0.0))
    assert np.all(plain < 0.9)
    assert walls == pytest.approx(np.ones(4), rel=1e-12)
    # velocity is odd across a fixed wall
    state.u[:] = 1.0
    assert smoothed(state, np.array([0.0]), "velocity", left=("wall", 0.0, 0.0))[0] == pytest.approx(0.0, abs=1e-12)


def test_l1_norm_and_orders():
    x = np.linspace(0.0, 2.0, 2001)
    assert l1_norm(x, np.where(x < 1.0, -1.0, 1.0)) == pytest.approx(2.0, abs=1e-12)
    assert practical_orders([0.4, 0.2, 0.05]) == pytest.approx([1.0, 2.0])


def test_window_mean_error_weighs_each_particle_by_its_spacing():
    r = np.array([0.0, 0.1, 0.2, 0.4])  # spacings (numpy's gradient): 0.1, 0.1, 0.15, 0.2
    exact = np.array([5.0, 5.0, 5.0, 5.0])
    values = exact + np.array([1.0, -2.0, 3.0, -4.0])
    assert window_mean_error(r, values, exact, 0.1, 0.4) == pytest.approx((2 * 0.1 + 3 * 0.15 + 4 * 0.2) / 0.45)
    assert np.isnan(window_mean_error(r, values, exact, 0.25, 0.35))  # no particle inside
