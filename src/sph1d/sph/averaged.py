"""Shell- and ring-averaged kernels of the curvilinear geometries (Omang, Børve & Trulsen 2006).

A particle of sph1d at radius r' with mass m' per unit angle stands for a
whole sphere shell (nu = 2, mass 4 pi m') or cylinder ring (nu = 1, mass
2 pi m').  Spreading that mass with the Cartesian kernel of the full
dimension and averaging over the shell gives its density at radius r,

    rho(r) = m' * K(r, r'; h),

    K = 4 pi W_S,  W_S(r, r'; h) = 1/(2 r r') * integral_{|r-r'|}^{r+r'} s W_3D(s; h) ds   (nu = 2)
    K = 2 pi W_C,  W_C(r, r'; h) = 1/pi * integral_0^pi W_2D(s(phi); h) dphi            (nu = 1)

with s(phi)^2 = r^2 + r'^2 - 2 r r' cos(phi).  K is symmetric in (r, r') and,
far from the axis, tends to W_1D'(r - r') / r^nu with W_1D' the projection of
the Cartesian kernel onto a line.

The sphere's integrand s W_3D(s) is a polynomial on each piece of the kernel,
so the integral is its antiderivative's difference G(b) - G(a), written as
(b - a) times the divided difference of G (:func:`_divided`): exact, with no
cancellation for a thin shell (r' << r, b - a = 2 r'/h), and with G in a
variable that vanishes where the integrand does (at the axis, at the kernel's
edge), so that it keeps its relative accuracy there.  The ring
integrand is smooth on each piece, in phi near the axis (12 points per piece)
and in y = s sin(angle) elsewhere (8 points per piece, see
:func:`ring_kernel`), to about 1e-8 of the kernel.  Derivatives come from
differentiating under the integral sign (the integrand and its slope vanish
at s = 2h, so the moving limit adds nothing), so K_r and K_rp are the exact
derivatives of the quadrature up to its own error:

    dI/dr = (r+r') W_3D(r+r') - (r-r') W_3D(|r-r'|),  I = 2 r r' W_S,
    dW_C/dr = 1/pi * integral dW_2D/ds * (r - r' cos phi)/s dphi.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph1d.sph.kernels import BREAKPOINTS, CUBIC, QUINTIC, SIGMA, WENDLAND_C2, WENDLAND_C4, dwd, power, shape, wd

_GL12_X, _GL12_W = np.polynomial.legendre.leggauss(12)
_GL8_X, _GL8_W = np.polynomial.legendre.leggauss(8)
_WIDEST = max(max(len(b) for b in BREAKPOINTS.values()), 1)  # a row of breakpoints per kernel, padded with 2


def _rows(breakpoints):
    return np.array([list(breakpoints[k]) + [2.0] * (_WIDEST - len(breakpoints[k])) for k in sorted(breakpoints)])


_BREAKS = _rows(BREAKPOINTS)
_NBREAKS = np.array([len(BREAKPOINTS[k]) for k in sorted(BREAKPOINTS)])
# the y-form of the ring kernel splits a kernel without breakpoints at q = 1, where its
# integrand changes from ~ sqrt(d^2 + y^2) behaviour to smooth
_YBREAKPOINTS = {k: b or (1.0,) for k, b in BREAKPOINTS.items()}
_YBREAKS = _rows(_YBREAKPOINTS)
_NYBREAKS = np.array([len(_YBREAKPOINTS[k]) for k in sorted(_YBREAKPOINTS)])

TINY = 1e-6  # below r/h = 1e-6 the r -> 0 limit of the averaged kernels is used


@njit(cache=True, error_model="numpy", inline="always")
def _piece(kind, k):
    """Edges (q0, q1) of the k-th polynomial piece of a kernel's shape."""
    last = _NBREAKS[kind]
    q0 = 0.0 if k == 0 else _BREAKS[kind, k - 1]
    q1 = 2.0 if k == last else _BREAKS[kind, k]
    return q0, q1


# The sphere's integrand g(q) = q f_3(q) on each part of [0, 2], as the antiderivative
# G(v) = sum_k c[k] v^(k+1) of g in a variable v = v0 + v1 q that is >= 0 on the part: q (or x = q/2,
# s = 3q/2) on the part that holds the axis q = 0, where g ~ q; the distance to the kernel's edge
# (2 - q, 1 - q/2, 3 - 3q/2) on the outer parts, where g ~ v^n.  The Wendland kernels, one polynomial
# on [0, 2], change variable at q = 4/5, where both forms cancel least.
_CUBIC_IN = (0.0, 1.0 / 2.0, 0.0, -3.0 / 8.0, 3.0 / 20.0)  # v = q: g = q - 3q^3/2 + 3q^4/4
_CUBIC_OUT = (0.0, 0.0, 0.0, 1.0 / 8.0, -1.0 / 20.0)  # v = 2 - q: g = v^3/2 - v^4/4
# quintic, with s = 3q/2 and g = (2/3) s F(s): v = s; v = 2 - s; v = 3 - s
_QUINTIC_IN = tuple(2.0 / 3.0 * c for c in (0.0, 33.0, 0.0, -15.0, 0.0, 5.0, -10.0 / 7.0))
_QUINTIC_MID = tuple(2.0 / 3.0 * c for c in (2.0, 9.0 / 2.0, 5.0, 5.0 / 2.0, 0.0, -5.0 / 2.0, 5.0 / 7.0))
_QUINTIC_OUT = tuple(2.0 / 3.0 * c for c in (0.0, 0.0, 0.0, 0.0, 0.0, 1.0 / 2.0, -1.0 / 7.0))
# Wendland C2, g = 2x (1-x)^4 (4x + 1) with x = q/2: v = x; v = u = 1 - x, g = 10u^4 - 18u^5 + 8u^6
_WC2_IN = (0.0, 1.0, 0.0, -5.0, 8.0, -5.0, 8.0 / 7.0)
_WC2_OUT = (0.0, 0.0, 0.0, 0.0, 2.0, -3.0, 8.0 / 7.0)
# Wendland C4, g = 2x (1-x)^6 (35x^2/3 + 6x + 1): v = x; v = u = 1 - x,
# g = (2/3) u^6 (56 - 144u + 123u^2 - 35u^3)
_WC4_IN = (0.0, 1.0, 0.0, -14.0 / 3.0, 0.0, 70.0 / 3.0, -128.0 / 3.0, 35.0, -128.0 / 9.0, 7.0 / 3.0)
_WC4_OUT = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 16.0 / 3.0, -12.0, 82.0 / 9.0, -7.0 / 3.0)
WENDLAND_SPLIT = 0.8  # q where the Wendland kernels' integral changes variable


@njit(cache=True, error_model="numpy", inline="always")
def _divided(c, x, y):
    """(G(x) - G(y)) / (x - y) for G(v) = sum_k c[k] v^(k+1), as sum_k c[k] sum_j x^j y^(k-j).

    For x, y >= 0 no term cancels another of the same power, so a thin interval
    (x close to y) loses nothing, unlike the difference G(x) - G(y).
    """
    rest = c[len(c) - 1]
    total = rest
    for k in range(len(c) - 2, -1, -1):
        rest = c[k] + y * rest
        total = rest + x * total
    return total


@njit(cache=True, error_model="numpy", inline="always")
def _part(c, mid, half, q0, q1, v0, v1):
    """integral of g over [mid - half, mid + half] within [q0, q1], where G (coefficients c) is g's
    antiderivative in v = v0 + v1 q; 0 if they do not overlap.

    The width min(mid + half, q1) - max(mid - half, q0) is taken from the offsets to mid,
    min(half, q1 - mid) - max(-half, q0 - mid), so that a thin shell's width 2 half is exact.
    """
    lo = min(max(mid - half, q0), q1)
    hi = max(min(mid + half, q1), q0)
    width = max(min(half, q1 - mid) - max(-half, q0 - mid), 0.0)
    return width * _divided(c, v0 + v1 * lo, v0 + v1 * hi)


@njit(cache=True, error_model="numpy", inline="always")
def _shell_integral(kind, mid, half):
    """integral of q f_3(q) dq over [mid - half, mid + half] (cut at q = 2), exact for each kernel's
    polynomial pieces; nan for an unknown kind."""
    if kind == CUBIC:
        return _part(_CUBIC_IN, mid, half, 0.0, 1.0, 0.0, 1.0) + _part(_CUBIC_OUT, mid, half, 1.0, 2.0, 2.0, -1.0)
    if kind == QUINTIC:
        inner = _part(_QUINTIC_IN, mid, half, 0.0, 2.0 / 3.0, 0.0, 1.5)
        middle = _part(_QUINTIC_MID, mid, half, 2.0 / 3.0, 4.0 / 3.0, 2.0, -1.5)
        return inner + middle + _part(_QUINTIC_OUT, mid, half, 4.0 / 3.0, 2.0, 3.0, -1.5)
    if kind == WENDLAND_C2:
        return (_part(_WC2_IN, mid, half, 0.0, WENDLAND_SPLIT, 0.0, 0.5)
                + _part(_WC2_OUT, mid, half, WENDLAND_SPLIT, 2.0, 1.0, -0.5))
    if kind == WENDLAND_C4:
        return (_part(_WC4_IN, mid, half, 0.0, WENDLAND_SPLIT, 0.0, 0.5)
                + _part(_WC4_OUT, mid, half, WENDLAND_SPLIT, 2.0, 1.0, -0.5))
    return np.nan


@njit(cache=True, error_model="numpy", inline="always")
def shell_kernel(kind, r, rp, h):
    """K = 4 pi W_S(r, r'; h) and its derivatives (dK/dr, dK/dr') for the sphere.

    W_S is the 3D kernel averaged over the shell of radius r' seen from radius r
    (Omang, Børve & Trulsen 2006, spherical case); see the module docstring.
    Written without branches (every case computed, the right one selected,
    the pieces outside the integration range adding exact zeros) so that the
    pair loops that inline it become SIMD code.  Symmetric to the bit:
    K(r', r) is K(r, r') with the two derivatives swapped, so that a pair's
    kernel can be computed once for both particles (:mod:`sph1d.sph.tiles`).
    """
    d = abs(r - rp)
    four_pi = 4.0 * math.pi
    sigma3 = SIGMA[kind, 2]
    tiny = min(r, rp) < TINY * h
    tiny_r = tiny and r <= rp  # (the smaller of two tiny radii: K(r, r') and K(r', r) are the same numbers)
    # the limit r -> 0 (or r' -> 0): the shell collapses to a point at distance r' (or r)
    far = max(r, rp)
    h3 = power(h, 3)
    f_far, df_far = shape(kind, 3, far / h)
    value_t = four_pi * (sigma3 * f_far / h3)  # 4 pi W_3D(far), 4 pi dW_3D/ds(far)
    slope_t = four_pi * (sigma3 * df_far / power(h, 4))
    # the general case: integral over s of s W_3D(s) from |r - r'| to r + r' (or 2h), whose middle is
    # max(r, r') and half-width min(r, r')
    total = _shell_integral(kind, max(r, rp) / h, min(r, rp) / h)
    integral = sigma3 * total / h
    rr2 = 2.0 * r * rp
    value = integral / rr2
    outer = (r + rp) * (sigma3 * shape(kind, 3, (r + rp) / h)[0] / h3)
    inner = sigma3 * shape(kind, 3, d / h)[0] / h3
    k_r = (outer - (r - rp) * inner) / rr2 - value / r
    k_rp = (outer - (rp - r) * inner) / rr2 - value / rp
    out = d >= 2.0 * h
    value = 0.0 if out else (value_t if tiny else four_pi * value)
    k_r = 0.0 if out else ((0.0 if tiny_r else slope_t) if tiny else four_pi * k_r)
    k_rp = 0.0 if out else ((slope_t if tiny_r else 0.0) if tiny else four_pi * k_rp)
    return value, k_r, k_rp


@njit(cache=True, error_model="numpy")
def _cos_at(r, rp, s):
    """Angle phi in [0, pi] at which the ring point lies at distance s."""
    c = (r * r + rp * rp - s * s) / (2.0 * r * rp)
    if c >= 1.0:
        return 0.0
    if c <= -1.0:
        return math.pi
    return math.acos(c)


@njit(cache=True, error_model="numpy")
def ring_kernel(kind, r, rp, h):
    """K = 2 pi W_C(r, r'; h) and its derivatives (dK/dr, dK/dr') for the cylinder.

    W_C is the 2D kernel averaged over the ring of radius r' seen from radius r
    (Omang, Børve & Trulsen 2006, cylindrical case); see the module docstring.
    Where the ring's far side is out of reach, (r + r')^2 >= 8 h^2, the
    integral is taken over y = s sin(angle at the point), in which
    dphi = 2 dy / sqrt(4 r r' - y^2) is smooth:

        W_C = (2/pi) integral_0^{sqrt(4h^2 - d^2)} W_2D(sqrt(d^2 + y^2)) dy / sqrt(4 r r' - y^2)

    with 8 points per kernel piece (relative error below 1e-9); nearer the
    axis over phi with 12 points per piece.
    """
    d = abs(r - rp)
    if d >= 2.0 * h:
        return 0.0, 0.0, 0.0
    two_pi = 2.0 * math.pi
    if r < TINY * h or rp < TINY * h:
        far = rp if r < TINY * h else r
        value = two_pi * wd(kind, 2, far, h)
        slope = two_pi * dwd(kind, 2, far, h)
        if r < TINY * h:
            return value, 0.0, slope
        return value, slope, 0.0
    if (r + rp) ** 2 >= 8.0 * h * h:
        return _ring_far(kind, r, rp, h)
    norm = SIGMA[kind, 1] / (h * h)
    value = 0.0
    k_r = 0.0
    k_rp = 0.0
    for k in range(_NBREAKS[kind] + 1):
        q0, q1 = _piece(kind, k)
        lo = _cos_at(r, rp, q0 * h)
        hi = _cos_at(r, rp, q1 * h)
        if hi > lo:
            half = 0.5 * (hi - lo)
            mid = 0.5 * (hi + lo)
            for n in range(12):
                phi = mid + half * _GL12_X[n]
                cphi = math.cos(phi)
                s = math.sqrt(max(r * r + rp * rp - 2.0 * r * rp * cphi, 0.0))
                q = s / h
                wgt = half * _GL12_W[n]
                f, df = shape(kind, 2, q)
                value += wgt * f
                if s > 0.0:
                    slope = df / (h * s)
                    k_r += wgt * slope * (r - rp * cphi)
                    k_rp += wgt * slope * (rp - r * cphi)
    # (1/pi) * integral, times 2 pi for the full ring
    return 2.0 * norm * value, 2.0 * norm * k_r, 2.0 * norm * k_rp


@njit(cache=True, error_model="numpy")
def _ring_far(kind, r, rp, h):
    """The ring kernel in the y-form (see :func:`ring_kernel`), for (r + r')^2 >= 8 h^2.

    With D = r - r' and g = 4 r r' - y^2, the integrand F = W(sqrt(D^2 + y^2)) / sqrt(g)
    has dF/dr = W' D / s / sqrt(g) - 2 r' W / g^1.5 (and r <-> r', D -> -D); the
    moving upper limit adds nothing since W and W' vanish at s = 2h.
    """
    diff = r - rp
    d2 = diff * diff
    four_rr = 4.0 * r * rp
    norm = SIGMA[kind, 1] / (h * h)
    value = 0.0
    k_r = 0.0
    k_rp = 0.0
    last = _NYBREAKS[kind]
    for k in range(last + 1):
        q0 = 0.0 if k == 0 else _YBREAKS[kind, k - 1]
        q1 = 2.0 if k == last else _YBREAKS[kind, k]
        lo = math.sqrt(max(q0 * q0 * h * h - d2, 0.0))
        hi = math.sqrt(max(q1 * q1 * h * h - d2, 0.0))
        if hi > lo:
            half = 0.5 * (hi - lo)
            mid = 0.5 * (hi + lo)
            for n in range(8):
                y = mid + half * _GL8_X[n]
                s = math.sqrt(d2 + y * y)
                g = four_rr - y * y
                root = math.sqrt(g)
                w, dw = shape(kind, 2, s / h)
                wgt = half * _GL8_W[n] / root
                value += wgt * w
                radial = dw / (h * s) if s > 0.0 else 0.0
                k_r += wgt * (radial * diff - 2.0 * rp * w / g)
                k_rp += wgt * (-radial * diff - 2.0 * r * w / g)
    # (2/pi) * integral, times 2 pi for the full ring
    return 4.0 * norm * value, 4.0 * norm * k_r, 4.0 * norm * k_rp


@njit(cache=True, error_model="numpy", inline="always")
def averaged_kernel(nu, kind, r, rp, h):
    """Averaged kernel K(r, r'; h) with full angle, and (dK/dr, dK/dr'), for nu = 2 (shell) or 1 (ring).

    The ring's quadrature is evaluated with the smaller radius first, so that K(r, r') and
    K(r', r) are the same numbers and energy is conserved to round-off, not to the quadrature's error.
    """
    if nu == 2:
        return shell_kernel(kind, r, rp, h)
    if nu == 1:
        if r <= rp:
            return ring_kernel(kind, r, rp, h)
        k, k_rp, k_r = ring_kernel(kind, rp, r, h)
        return k, k_r, k_rp
    return np.nan, np.nan, np.nan
