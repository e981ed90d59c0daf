"""The sphere's shell-averaged kernel in closed form: against the exact integral (rational arithmetic on the
kernels' own definitions), against an adaptive quadrature of the defining integral, its derivatives and symmetry."""

import math
from fractions import Fraction

import numpy as np
import pytest
from scipy.integrate import quad

from sph1d.names import KERNELS
from sph1d.sph.averaged import shell_kernel
from sph1d.sph.kernels import BREAKPOINTS, SIGMA, wd

# ---- exact reference: each kernel's 3D shape from its definition (sph.kernels' docstring), as polynomials in q
# with rational coefficients (lists, lowest power first), piece by piece


def _mul(p, s):
    out = [Fraction(0)] * (len(p) + len(s) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(s):
            out[i + j] += a * b
    return out


def _add(p, s):
    n = max(len(p), len(s))
    return [(p[i] if i < len(p) else 0) + (s[i] if i < len(s) else 0) for i in range(n)]


def _pow(p, n):
    out = [Fraction(1)]
    for _ in range(n):
        out = _mul(out, p)
    return out


def _scale(p, c):
    return [c * a for a in p]


def _line(c0, c1):
    """c0 + c1 q"""
    return [Fraction(c0), Fraction(c1)]


def _pieces(name):
    """[(q0, q1, f_3 on [q0, q1])] of a kernel, from its definition."""
    third = Fraction(1, 3)
    if name == "cubic":
        outer = _scale(_pow(_line(2, -1), 3), Fraction(1, 4))
        return [(0, 1, _add(outer, _scale(_pow(_line(1, -1), 3), -1))), (1, 2, outer)]
    if name == "quintic":  # s = 3q/2
        a, b, c = (_pow(_line(k, Fraction(-3, 2)), 5) for k in (3, 2, 1))
        outer = a
        middle = _add(a, _scale(b, -6))
        return [(0, 2 * third, _add(middle, _scale(c, 15))), (2 * third, 4 * third, middle), (4 * third, 2, outer)]
    if name == "wendland_c2":
        return [(0, 2, _mul(_pow(_line(1, Fraction(-1, 2)), 4), _line(1, 2)))]
    if name == "wendland_c4":  # x = q/2
        x2 = [Fraction(0), Fraction(0), Fraction(1, 4)]
        return [(0, 2, _mul(_pow(_line(1, Fraction(-1, 2)), 6), _add(_scale(x2, Fraction(35, 3)), _line(1, 3))))]
    raise AssertionError(name)


def _integral(p, a, b):
    """integral_a^b q p(q) dq, exactly."""
    return sum(c * (b ** (k + 2) - a ** (k + 2)) / (k + 2) for k, c in enumerate(p))


def _g(pieces, q):
    """q f_3(q), exactly (0 for q >= 2)."""
    return next((q * sum(c * q**k for k, c in enumerate(p)) for q0, q1, p in pieces if q0 <= q < q1), Fraction(0))


def exact_shell(name, r, rp, h):
    """K = 4 pi sigma_3 I / (2 r r' h), I = integral_{|r-r'|/h}^{min((r+r')/h, 2)} q f_3(q) dq, and dK/dr, dK/dr',
    exact for the float inputs (only the constant 4 pi sigma_3 and the results rounded).

    dI/dr = (g(b) - sign(r - r') g(a)) / h with g = q f_3 (the upper limit fixed where cut at 2), and
    dK/dr = 4 pi sigma_3 (dI/dr - I/r) / (2 r r' h)."""
    pieces = _pieces(name)
    r, rp, h = Fraction(r), Fraction(rp), Fraction(h)
    a, b = abs(r - rp) / h, min((r + rp) / h, Fraction(2))
    total = sum(_integral(p, max(a, q0), min(b, q1)) for q0, q1, p in pieces if min(b, q1) > max(a, q0))
    sign = 1 if r > rp else -1
    outer = _g(pieces, b) / h if b < 2 else 0
    i_r, i_rp = outer - sign * _g(pieces, a) / h, outer + sign * _g(pieces, a) / h
    c = 4.0 * math.pi * SIGMA[KERNELS.code(name), 2]
    rr2h = 2 * r * rp * h
    return c * float(total / rr2h), c * float((i_r - total / r) / rr2h), c * float((i_rp - total / rp) / rr2h)


def _peak(name, h):
    """4 pi W_3D(0; h), the largest value of the shell kernel."""
    return 4.0 * math.pi * wd(KERNELS.code(name), 3, 0.0, h)


def _grid():
    """(r, r', h): thin shells both ways (r'/r = 1e-6 ... 1e6), near the axis, across each breakpoint, near 2h."""
    pairs = []
    for h in (1.0, 0.37, 3.1e-3):
        for r in (2e-6, 1e-4, 0.013, 0.3, 0.66, 0.999, 1.0, 1.3, 1.7, 1.98, 5.0, 40.0):
            for ratio in (1e-6, 1e-4, 1e-2, 0.3, 0.9, 1.0, 1.1, 1.5):
                for rp in (r * ratio, r / ratio):
                    pairs.append((r * h, rp * h, h))
        for r, rp in ((0.5, 0.5 + 1e-9), (1.0 - 1e-7, 1.0 + 1e-7), (1.4, 0.6), (0.2, 1.75), (0.6, 0.73)):
            pairs.append((r * h, rp * h, h))
    return pairs


@pytest.mark.parametrize("name", list(KERNELS))
def test_shell_kernel_is_the_exact_integral(name):
    """To 1e-13 relative wherever the kernel is above 1e-4 of its peak (near the edge 2h the value itself is
    ill-conditioned in r: K ~ (2 - q)^n), for r'/r from 1e-6 to 1e6."""
    kind = KERNELS.code(name)
    worst = 0.0
    for r, rp, h in _grid():
        if r < 1e-6 * h or rp < 1e-6 * h or abs(r - rp) >= 2.0 * h:
            continue
        value = shell_kernel(kind, r, rp, h)[0]
        exact = exact_shell(name, r, rp, h)[0]
        scale = max(abs(exact), 1e-4 * _peak(name, h))
        worst = max(worst, abs(value - exact) / scale)
        assert value == pytest.approx(exact, rel=0, abs=1e-13 * scale), (r / h, rp / h, h)
    assert worst > 0.0  # the grid reached the general case


@pytest.mark.parametrize("name", list(KERNELS))
def test_shell_kernel_derivatives_are_exact_to_the_thin_shells_cancellation(name):
    """dK/dr, dK/dr' against the exact ones: to 1e-14 of 4 pi W_3D(0)/h, times h / min(r, r') (their formula
    subtracts terms ~ K / min(r, r') whose difference is ~ K / h: a thin shell near r' = 1e-6 h keeps 8 digits)."""
    kind = KERNELS.code(name)
    for r, rp, h in _grid():
        if r < 1e-6 * h or rp < 1e-6 * h or abs(r - rp) >= 2.0 * h:
            continue
        _, d_r, d_rp = shell_kernel(kind, r, rp, h)
        _, e_r, e_rp = exact_shell(name, r, rp, h)
        bound = 1e-14 * _peak(name, h) / h * max(1.0, h / min(r, rp))
        assert abs(d_r - e_r) <= bound and abs(d_rp - e_rp) <= bound, (r / h, rp / h, h)


@pytest.mark.parametrize("name", list(KERNELS))
def test_shell_kernel_matches_adaptive_quadrature(name):
    """K against scipy's adaptive quadrature of 4 pi / (2 r r') integral s W_3D(s) ds, split at the breakpoints."""
    kind = KERNELS.code(name)
    h = 0.8
    for r, rp in ((0.1, 0.3), (0.5, 0.52), (0.7, 1.9), (1.2, 0.45), (3.0, 2.2), (6.0, 6.5), (0.05, 1.0)):
        lo, hi = abs(r - rp), min(r + rp, 2.0 * h)
        edges = sorted({lo, hi, *(q * h for q in BREAKPOINTS[kind] if lo < q * h < hi)})
        total = sum(quad(lambda s: s * wd(kind, 3, s, h), e0, e1, epsabs=0.0, epsrel=2e-14)[0]
                    for e0, e1 in zip(edges[:-1], edges[1:]))
        reference = 4.0 * math.pi * total / (2.0 * r * rp)
        assert shell_kernel(kind, r, rp, h)[0] == pytest.approx(reference, rel=1e-13), (r, rp)


@pytest.mark.parametrize("name", list(KERNELS))
def test_shell_kernel_is_symmetric_bit_for_bit(name):
    """K(r, r') and K(r', r) are the same number (the pair terms conserve energy to round-off, and the tiles
    compute a pair's kernel once for both particles), the derivatives swapped; also where both radii are
    within the axis limit (r, r' < 1e-6 h)."""
    kind = KERNELS.code(name)
    both_tiny = [(3e-7, 5e-8, 1.0), (0.0, 4e-7, 0.5), (2e-9, 1e-9, 3e-3)]
    for r, rp, h in _grid() + both_tiny:
        k, k_r, k_rp = shell_kernel(kind, r, rp, h)
        assert (k, k_rp, k_r) == shell_kernel(kind, rp, r, h)


@pytest.mark.parametrize("name", list(KERNELS))
def test_shell_kernel_derivatives_are_the_slopes_of_its_value(name):
    """dK/dr and dK/dr' against central differences of K (fourth order), away from the axis limit."""
    kind = KERNELS.code(name)
    h = 0.7
    eps = 1e-4 * h
    rng = np.random.default_rng(7)
    for r, rp in rng.uniform(0.02, 3.0, size=(40, 2)) * h:
        if abs(r - rp) > 1.9 * h:
            continue
        value, d_r, d_rp = shell_kernel(kind, r, rp, h)

        def slope(f):
            return (8.0 * (f(eps) - f(-eps)) - (f(2 * eps) - f(-2 * eps))) / (12.0 * eps)

        fd_r = slope(lambda e: shell_kernel(kind, r + e, rp, h)[0])
        fd_rp = slope(lambda e: shell_kernel(kind, r, rp + e, h)[0])
        scale = _peak(name, h) / h
        assert d_r == pytest.approx(fd_r, abs=1e-7 * scale), (r / h, rp / h)
        assert d_rp == pytest.approx(fd_rp, abs=1e-7 * scale), (r / h, rp / h)
