"""Ghost particles: mirror images at walls and pistons, periodic images, in the packed array X.

A wall (fixed or moving) at x_w with velocity U_w is represented by mirror
ghosts: the image of real particle k sits at r_g = 2 x_w - r_k with the same
density, pressure, sound speed, smoothing length and linear mass
m_g / r_g^nu = m_k / r_k^nu, and the mirrored flux variable

    w_g = 2 w_w - w_k,   w = r^nu U,  w_w = x_w^nu U_w,

so that u_g = w_g / r_g^nu (for nu = 0 this is the usual u_g = 2 U_w - u_k).
Mirroring w rather than U makes a fixed wall exactly energy-neutral for the
conservative pair form in every geometry.  A periodic side gets the images
of the particles near the opposite end, shifted by the period.

A ghost of k is needed when it can reach some real i: the distance across
the wall is d_i + d_k (d = distance to the wall) and the pair interacts if
d_i + d_k < h_i + h_k, i.e. if d_k - h_k < max_i (h_i - d_i).

X holds the left ghosts (in ascending position: slot g is the image of
particle n_left - 1 - g, or of n - n_left + g for a periodic side), the real
particles, then the right ghosts.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sph1d.sph.kernels import power
from sph1d.sph.layout import (
    MIRROR, NX, PERIODIC, SC, SE, SH, SM, SP, SR, SRHO, SS, SU,
    XA, XC, XE, XH, XM, XMU, XP, XR, XRHO, XRNU, XS, XU, XW,
)
from sph1d.sph.variants import NU


@njit(cache=True, error_model="numpy")
def wall_reach(r, h, x_wall, from_left, lo, hi):
    """max (h_i - d_i) over particles lo..hi-1, d the distance to the wall: how far beyond it they see."""
    best = -np.inf
    for i in range(lo, hi):
        d = r[i] - x_wall if from_left else x_wall - r[i]
        best = max(best, h[i] - d)
    return best


@njit(cache=True, error_model="numpy")
def wall_needed(r, h, x_wall, from_left, reach, lo, hi):
    """The images that particles lo..hi-1 call for, counted from the wall (reach: of the other side)."""
    n = r.size
    count = 0
    for i in range(lo, hi):
        d = r[i] - x_wall if from_left else x_wall - r[i]
        if d - h[i] < reach:
            count = max(count, i + 1 if from_left else n - i)
    return count


@njit(cache=True, error_model="numpy")
def ghost_counts(r, h, P, ends):
    """(n_left, n_right): the ghosts each end needs (mirror or periodic), at most n each."""
    n = r.size
    reach_left = wall_reach(r, h, ends.x_left, True, 0, n)
    reach_right = wall_reach(r, h, ends.x_right, False, 0, n)
    n_left = 0
    n_right = 0
    if P.left == MIRROR:
        n_left = wall_needed(r, h, ends.x_left, True, reach_left, 0, n)
    elif P.left == PERIODIC:
        n_left = wall_needed(r, h, ends.x_right, False, reach_left, 0, n)
    if P.right == MIRROR:
        n_right = wall_needed(r, h, ends.x_right, False, reach_right, 0, n)
    elif P.right == PERIODIC:
        n_right = wall_needed(r, h, ends.x_left, True, reach_right, 0, n)
    return min(n_left, n), min(n_right, n)


@njit(cache=True, error_model="numpy", inline="always")
def _mirror(X, S, k, slot, nu, x_wall, u_wall):
    """The mirror image of real particle k at a wall at x_wall moving at u_wall, into X[:, slot]."""
    r = S[SR, k]
    rg = 2.0 * x_wall - r
    X[XR, slot] = rg
    X[XRHO, slot] = S[SRHO, k]
    X[XP, slot] = S[SP, k]
    X[XC, slot] = S[SC, k]
    X[XH, slot] = S[SH, k]
    X[XE, slot] = S[SE, k]
    X[XS, slot] = S[SS, k]
    if nu == 0:
        X[XU, slot] = 2.0 * u_wall - S[SU, k]
        X[XM, slot] = S[SM, k]
    else:
        w_wall = power(x_wall, nu) * u_wall
        X[XU, slot] = (2.0 * w_wall - power(r, nu) * S[SU, k]) / power(rg, nu)
        X[XM, slot] = S[SM, k] * power(rg / r, nu)


@njit(cache=True, error_model="numpy", inline="always")
def _shift(X, S, k, slot, shift):
    """Real particle k shifted by a period, into X[:, slot]."""
    X[XR, slot] = S[SR, k] + shift
    X[XU, slot] = S[SU, k]
    X[XRHO, slot] = S[SRHO, k]
    X[XP, slot] = S[SP, k]
    X[XC, slot] = S[SC, k]
    X[XH, slot] = S[SH, k]
    X[XM, slot] = S[SM, k]
    X[XE, slot] = S[SE, k]
    X[XS, slot] = S[SS, k]


@njit(cache=True, error_model="numpy")
def fill_ghosts(X, S, n_left, n_right, P, ends):
    """The ghosts of both ends of the real particles S into X, with their derived rows."""
    n = S.shape[1]
    nu = NU
    period = ends.x_right - ends.x_left
    for g in range(n_left):
        if P.left == MIRROR:
            _mirror(X, S, n_left - 1 - g, g, nu, ends.x_left, ends.u_left)
        else:
            _shift(X, S, n - n_left + g, g, -period)
    for g in range(n_right):
        if P.right == MIRROR:
            _mirror(X, S, n - 1 - g, n_left + n + g, nu, ends.x_right, ends.u_right)
        else:
            _shift(X, S, g, n_left + n + g, period)
    for g in range(n_left + n_right):
        x = g if g < n_left else n + g
        rnu = power(X[XR, x], nu)
        X[XRNU, x] = rnu
        X[XMU, x] = X[XM, x] / rnu
        X[XA, x] = X[XP, x] / (X[XRHO, x] * X[XRHO, x])
        X[XW, x] = rnu * X[XU, x]


@njit(cache=True, error_model="numpy")
def fill_geometry(X, S, n_left, nu, lo, hi):
    """Copy r, h, m of the real particles lo..hi-1 into X, with r^nu and m / r^nu."""
    for i in range(lo, hi):
        x = n_left + i
        r = S[SR, i]
        rnu = power(r, nu)
        X[XR, x] = r
        X[XH, x] = S[SH, i]
        X[XM, x] = S[SM, i]
        X[XRNU, x] = rnu
        X[XMU, x] = S[SM, i] / rnu


@njit(cache=True, error_model="numpy")
def fill_fields(X, S, n_left, lo, hi):
    """Copy u, rho, p, c, e, s of the real particles lo..hi-1 into X, with p / rho^2 and r^nu u."""
    for i in range(lo, hi):
        x = n_left + i
        u = S[SU, i]
        rho = S[SRHO, i]
        p = S[SP, i]
        X[XU, x] = u
        X[XRHO, x] = rho
        X[XP, x] = p
        X[XC, x] = S[SC, i]
        X[XE, x] = S[SE, i]
        X[XS, x] = S[SS, i]
        X[XA, x] = p / (rho * rho)
        X[XW, x] = X[XRNU, x] * u


@njit(cache=True, error_model="numpy")
def pack(S, P, ends):
    """The packed, ghost-extended array X of the real particles S (all rows), and n_left.

    (The plain path's one call; the fused step fills its own X tile by tile.)
    """
    n = S.shape[1]
    n_left, n_right = ghost_counts(S[SR], S[SH], P, ends)
    X = np.empty((NX, n_left + n + n_right))
    fill_geometry(X, S, n_left, NU, 0, n)
    fill_fields(X, S, n_left, 0, n)
    fill_ghosts(X, S, n_left, n_right, P, ends)
    return X, n_left
