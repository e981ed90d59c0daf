"""Smoothing kernels W(|x|; h) of support 2h, in one, two and three dimensions.

Every kernel is a shape f(q), q = |x|/h, normalised in d dimensions:

    W_d(x; h) = sigma_d f_d(q) / h**d,   integral of W_d over R^d = 1.

The 1D kernel is the one of the classical SPH sums; the 2D and 3D ones are
averaged over rings and shells by :mod:`sph1d.sph.averaged` (Omang, Børve &
Trulsen 2006).  Kernels are chosen by the integer code of their name in
:data:`sph1d.names.KERNELS`, so the loops need no function arguments.

- ``cubic``: the M4 B-spline (Monaghan & Lattanzio 1985),
  f = (2-q)^3/4 - (1-q)^3 for q < 1, (2-q)^3/4 for 1 <= q < 2;
  sigma = 2/3, 10/(7 pi), 1/pi.
- ``quintic``: the M6 B-spline (support 3 in its own variable) rescaled to
  support 2h, f(q) = g(3q/2) with g = (3-s)^5 - 6(2-s)^5 + 15(1-s)^5;
  sigma = (3/2)^d (1/120, 7/(478 pi), 1/(120 pi)).
- ``wendland_c2``: Wendland's C2 function (Dehnen & Aly 2012) of support 2h,
  1D: (1-q/2)^3 (3q/2 + 1), sigma = 5/8;
  2D/3D: (1-q/2)^4 (2q + 1), sigma = 7/(4 pi), 21/(16 pi).
- ``wendland_c4``: Wendland's C4 function (Dehnen & Aly 2012) of support 2h,
  with x = q/2: 1D (1-x)^5 (8x^2 + 5x + 1), sigma = 3/4;
  2D/3D (1-x)^6 (35x^2/3 + 6x + 1), sigma = 9/(4 pi), 495/(256 pi).
  LLNL Spheral's spherical SPH uses it with about four particles per h.

A shape is written without a branch on q: each polynomial piece is clamped
with ``max(.., 0)``, so that the pieces that vanish add exact zeros, and the
pair loops that inline it become SIMD code.  A new kernel is a name in
:data:`sph1d.names.KERNELS`, a row of ``SIGMA``, its breakpoints and a
branch of :func:`shape` (docs/contributing.md).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph1d.names import KERNELS

CUBIC = KERNELS.code("cubic")
QUINTIC = KERNELS.code("quintic")
WENDLAND_C2 = KERNELS.code("wendland_c2")
WENDLAND_C4 = KERNELS.code("wendland_c4")

SUPPORT = 2.0  # every kernel vanishes for q >= 2

# sigma_d of each kernel (row: its code), d = 1, 2, 3
SIGMA = np.array(
    [
        [2.0 / 3.0, 10.0 / (7.0 * math.pi), 1.0 / math.pi],
        [1.5 / 120.0, 1.5**2 * 7.0 / (478.0 * math.pi), 1.5**3 / (120.0 * math.pi)],
        [5.0 / 8.0, 7.0 / (4.0 * math.pi), 21.0 / (16.0 * math.pi)],
        [3.0 / 4.0, 9.0 / (4.0 * math.pi), 495.0 / (256.0 * math.pi)],
    ]
)

# Points where a kernel's shape changes polynomial piece (q in (0, 2)); quadratures are split
# there so that each piece is integrated exactly.
BREAKPOINTS = {CUBIC: (1.0,), QUINTIC: (2.0 / 3.0, 4.0 / 3.0), WENDLAND_C2: (), WENDLAND_C4: ()}

KERNELS.require((KERNELS.name(code) for code in BREAKPOINTS), "the kernels of sph.kernels")
assert SIGMA.shape[0] == len(KERNELS)


@njit(cache=True, error_model="numpy", inline="always")
def power(x, k):
    """x**k for k = 0 ... 4, multiplied in the order of numba's integer power (x**3 = x (x x))."""
    if k == 0:
        return 1.0
    if k == 1:
        return x
    if k == 2:
        return x * x
    if k == 3:
        return x * (x * x)
    return (x * x) * (x * x)


@njit(cache=True, error_model="numpy", inline="always")
def shape(kind, dim, q):
    """The shape f_d(q) and its slope df_d/dq (unnormalised); zero for q >= 2; nan for an unknown kind."""
    if kind == CUBIC:
        a = max(2.0 - q, 0.0)
        b = max(1.0 - q, 0.0)
        return 0.25 * a * a * a - b * b * b, -0.75 * a * a + 3.0 * b * b
    if kind == QUINTIC:
        s = 1.5 * q
        a = max(3.0 - s, 0.0)
        b = max(2.0 - s, 0.0)
        c = max(1.0 - s, 0.0)
        f = a * a * a * a * a
        f -= 6.0 * b * b * b * b * b
        f += 15.0 * c * c * c * c * c
        g = -5.0 * a * a * a * a
        g += 30.0 * b * b * b * b
        g -= 75.0 * c * c * c * c
        return f, 1.5 * g
    if kind == WENDLAND_C2:
        a = max(1.0 - 0.5 * q, 0.0)
        if dim == 1:
            # d/dq [a^3 (1.5 q + 1)] = -1.5 a^2 (1.5 q + 1) + 1.5 a^3 = -3 q a^2
            return a * a * a * (1.5 * q + 1.0), -3.0 * q * a * a
        # d/dq [a^4 (2 q + 1)] = -2 a^3 (2 q + 1) + 2 a^4 = -5 q a^3
        return a * a * a * a * (2.0 * q + 1.0), -5.0 * q * a * a * a
    if kind == WENDLAND_C4:
        x = 0.5 * q
        a = max(1.0 - x, 0.0)
        a4 = (a * a) * (a * a)
        if dim == 1:
            # d/dx [a^5 (8x^2 + 5x + 1)] = -14 x (4x + 1) a^4; d/dq = d/dx / 2
            return a4 * a * (8.0 * x * x + 5.0 * x + 1.0), -7.0 * x * (4.0 * x + 1.0) * a4
        # d/dx [a^6 (35x^2/3 + 6x + 1)] = -(56/3) x (5x + 1) a^5
        return a4 * a * a * ((35.0 / 3.0) * x * x + 6.0 * x + 1.0), -(28.0 / 3.0) * x * (5.0 * x + 1.0) * a4 * a
    return np.nan, np.nan


@njit(cache=True, error_model="numpy")
def sigma(kind, dim):
    """Normalisation constant sigma_d of a kernel."""
    return SIGMA[kind, dim - 1]


@njit(cache=True, error_model="numpy")
def w1(kind, x, h):
    """1D kernel W(x; h) = sigma_1 f(|x|/h) / h."""
    return SIGMA[kind, 0] * shape(kind, 1, abs(x) / h)[0] / h


@njit(cache=True, error_model="numpy")
def dw1(kind, x, h):
    """dW(x; h)/dx of the 1D kernel (odd in x)."""
    g = SIGMA[kind, 0] * shape(kind, 1, abs(x) / h)[1] / (h * h)
    return g if x >= 0.0 else -g


@njit(cache=True, error_model="numpy")
def wd(kind, dim, s, h):
    """d-dimensional kernel W_d(s; h) = sigma_d f_d(s/h) / h^d at distance s >= 0."""
    return SIGMA[kind, dim - 1] * shape(kind, dim, s / h)[0] / power(h, dim)


@njit(cache=True, error_model="numpy")
def dwd(kind, dim, s, h):
    """dW_d(s; h)/ds of the d-dimensional kernel at distance s >= 0."""
    return SIGMA[kind, dim - 1] * shape(kind, dim, s / h)[1] / power(h, dim + 1)
