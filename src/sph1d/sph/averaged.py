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
so a 4-point Gauss–Legendre rule per piece integrates it exactly (5 points
for Wendland C4, whose integrand has degree 9).  The ring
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

from sph1d.sph.kernels import BREAKPOINTS, SIGMA, WENDLAND_C4, dwd, power, shape, wd

_GL4_X, _GL4_W = np.polynomial.legendre.leggauss(4)
_GL5_X, _GL5_W = np.polynomial.legendre.leggauss(5)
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


@njit(cache=True, error_model="numpy", inline="always")
def _shell_rule(kind):
    """The Gauss–Legendre rule exact for s W_3D(s) on a piece: 4 points (degree 7), 5 for Wendland C4."""
    if kind == WENDLAND_C4:
        return _GL5_X, _GL5_W
    return _GL4_X, _GL4_W


@njit(cache=True, error_model="numpy", inline="always")
def shell_kernel(kind, r, rp, h):
    """K = 4 pi W_S(r, r'; h) and its derivatives (dK/dr, dK/dr') for the sphere.

    W_S is the 3D kernel averaged over the shell of radius r' seen from radius r
    (Omang, Børve & Trulsen 2006, spherical case); see the module docstring.
    Written without branches (every case computed, the right one selected,
    the pieces outside the integration range adding exact zeros) so that the
    pair loops that inline it become SIMD code.
    """
    d = abs(r - rp)
    four_pi = 4.0 * math.pi
    sigma3 = SIGMA[kind, 2]
    tiny_r = r < TINY * h
    tiny = tiny_r or rp < TINY * h
    # the limit r -> 0 (or r' -> 0): the shell collapses to a point at distance r' (or r)
    far = rp if tiny_r else r
    h3 = power(h, 3)
    f_far, df_far = shape(kind, 3, far / h)
    value_t = four_pi * (sigma3 * f_far / h3)  # 4 pi W_3D(far), 4 pi dW_3D/ds(far)
    slope_t = four_pi * (sigma3 * df_far / power(h, 4))
    # the general case: integral over s of s W_3D(s) from |r - r'| to r + r' (or 2h)
    a = d / h
    b = min((r + rp) / h, 2.0)
    total = 0.0
    nodes, weights = _shell_rule(kind)
    for piece in range(_NBREAKS[kind] + 1):
        q0, q1 = _piece(kind, piece)
        lo = max(a, q0)
        hi = min(b, q1)
        half = 0.5 * (hi - lo)
        mid = 0.5 * (hi + lo)
        for k in range(len(nodes)):
            q = mid + half * nodes[k]
            term = half * weights[k] * q * shape(kind, 3, q)[0]
            total += term if hi > lo else 0.0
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
