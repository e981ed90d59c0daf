"""Kernels: normalisation in 1, 2, 3 dimensions, derivatives, and the shell/ring-averaged kernels."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from sph1d.names import KERNELS
from sph1d.sph.kernels import BREAKPOINTS, dw1, dwd, w1, wd
from sph1d.sph.averaged import ring_kernel, shell_kernel

MEASURE = {1: lambda s: 2.0, 2: lambda s: 2.0 * math.pi * s, 3: lambda s: 4.0 * math.pi * s * s}


def _pieces():
    return lambda kind: [0.0, *BREAKPOINTS[kind], 2.0]


@pytest.mark.parametrize("name", list(KERNELS))
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_kernel_integrates_to_one(name, dim):
    kind = KERNELS.code(name)
    edges = _pieces()(kind)
    h = 0.37
    total = sum(
        quad(lambda s: MEASURE[dim](s) * wd(kind, dim, s, h), a * h, b * h, epsabs=1e-14, epsrel=1e-13)[0]
        for a, b in zip(edges[:-1], edges[1:])
    )
    assert total == pytest.approx(1.0, abs=1e-12)


@pytest.mark.parametrize("name", list(KERNELS))
def test_one_dimensional_kernel_matches_dimensional_form(name):
    kind = KERNELS.code(name)
    for x in (-1.7, -0.4, 0.0, 0.3, 1.2, 1.99, 2.5):
        assert w1(kind, x, 0.8) == pytest.approx(wd(kind, 1, abs(x), 0.8), abs=1e-15)


@pytest.mark.parametrize("name", list(KERNELS))
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_kernel_derivative_against_finite_differences(name, dim):
    kind = KERNELS.code(name)
    h, eps = 0.9, 1e-6
    for s in np.linspace(0.05, 1.95, 23) * h:
        fd = (wd(kind, dim, s + eps, h) - wd(kind, dim, s - eps, h)) / (2 * eps)
        assert dwd(kind, dim, s, h) == pytest.approx(fd, rel=1e-6, abs=1e-8)
    # the 1D derivative is odd in x
    assert dw1(kind, 0.5, h) == pytest.approx(-dw1(kind, -0.5, h))


def test_kernel_vanishes_beyond_support():
    for kind in map(KERNELS.code, KERNELS):
        for dim in (1, 2, 3):
            assert wd(kind, dim, 2.0, 1.0) == 0.0
            assert dwd(kind, dim, 2.0001, 1.0) == 0.0


def test_unknown_kernel_lists_the_known_ones():
    with pytest.raises(ValueError, match="sph.kernel = 'gauss' is not one of cubic, quintic, wendland_c2 or wendland_c4"):
        KERNELS.code("gauss")


AVERAGED = [(2, shell_kernel), (1, ring_kernel)]


@pytest.mark.parametrize("nu,kernel", AVERAGED)
@pytest.mark.parametrize("name", list(KERNELS))
@pytest.mark.parametrize("r", [0.0, 0.3, 1.0, 1.7, 3.0, 12.0])
def test_averaged_kernel_is_normalised(nu, kernel, name, r):
    """integral_0^inf K(r, r') r'^nu dr' = 1: a uniform unit density is reproduced at any r."""
    kind = KERNELS.code(name)
    points = [p for p in (r - 1.0, r, r + 1.0) if p > 0]
    total = quad(lambda rp: kernel(kind, r, rp, 1.0)[0] * rp**nu, max(0.0, r - 2.0), r + 2.0,
                 points=points or None, limit=200, epsabs=1e-13)[0]
    assert total == pytest.approx(1.0, abs=1e-7)


@pytest.mark.parametrize("nu,kernel", AVERAGED)
@pytest.mark.parametrize("name", list(KERNELS))
def test_averaged_kernel_derivatives_and_symmetry(nu, kernel, name):
    kind = KERNELS.code(name)
    eps = 1e-6
    for r, rp in ((0.2, 0.5), (0.7, 0.31), (1.5, 2.6), (5.0, 5.9), (0.05, 1.2)):
        value, d_r, d_rp = kernel(kind, r, rp, 0.6)
        assert value == pytest.approx(kernel(kind, rp, r, 0.6)[0], rel=1e-12)
        fd_r = (kernel(kind, r + eps, rp, 0.6)[0] - kernel(kind, r - eps, rp, 0.6)[0]) / (2 * eps)
        fd_rp = (kernel(kind, r, rp + eps, 0.6)[0] - kernel(kind, r, rp - eps, 0.6)[0]) / (2 * eps)
        scale = max(abs(fd_r), abs(fd_rp), 1.0)
        assert d_r == pytest.approx(fd_r, abs=1e-6 * scale)
        assert d_rp == pytest.approx(fd_rp, abs=1e-6 * scale)


@pytest.mark.parametrize("nu,kernel", AVERAGED)
def test_averaged_kernel_far_from_axis_is_planar(nu, kernel):
    """Far from the axis r^nu K(r, r') tends to a normalised 1D kernel of r - r' (to O(h/r))."""
    kind = KERNELS.code("cubic")
    r = 400.0
    total = quad(lambda d: kernel(kind, r, r + d, 1.0)[0] * r**nu, -2.0, 2.0, points=[-1, 0, 1])[0]
    assert total == pytest.approx(1.0, abs=2e-2 / r)
