"""The readable gather loops: each particle sums the terms of its neighbours, one after another.

Particle i gathers over an index window of the packed array X (see
:mod:`sph1d.sph.neighbours`), in ascending order, the terms of
:mod:`sph1d.sph.physics`.  These loops are the whole of the plain path
(``engine.path = "plain"``); the fused step and the block substeps use them
for the particles that the vectorised loops of :mod:`sph1d.sph.tiles` do
not sum (near the axis, or all of them with ``vector = False``), so every
path adds the same terms in the same order.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sph1d.names import ENERGIES
from sph1d.sph.layout import (
    QE, QKL, QKR, QPL, QPR, QRHO, QS, QU, QV, QX, RATE_ROWS, XC, XH, XM, XMU, XR, XU,
)
from sph1d.sph.neighbours import neighbour_windows
from sph1d.sph.physics import (
    classical_density_term, classical_terms, density_term, interact, load_pair, near_axis, pair_h, pair_terms,
    sound_signal,
)
from sph1d.sph.variants import ENERGY, KERNEL, NU

COMPATIBLE = ENERGIES.code("compatible")


@njit(cache=True, error_model="numpy", inline="always")
def rates_row(X, Q, C, o, i, jlo, jhi, axis_i, P):
    """The rates of particle i of X over the neighbours jlo..jhi (inclusive), into column o of Q.

    With the compatible energy update, also s_i = sum_j s_ij into Q[QS] and
    the c_ij of the neighbours at offsets k = j - i into C[K + k, o]
    (K = (rows of C - 1) / 2; the caller has zeroed the column).
    """
    s_rho = 0.0
    s_u = 0.0
    s_e = 0.0
    s_x = 0.0
    s_s = 0.0
    half = (C.shape[0] - 1) // 2
    v = sound_signal(P, X[XC, i])
    for j in range(jlo, jhi + 1):
        if (j == i and not axis_i) or not interact(X[XR, i] - X[XR, j], 0.5 * (X[XH, i] + X[XH, j])):
            continue
        if NU > 0 and axis_i:  # a call: the averaged kernel is compiled once
            near, t_rho, t_u, t_e, t_x, v, s, c = pair_terms(X, i, j, P, v, axis_i, j == i)
        else:  # inlined: a call per classical pair would cost more than its terms
            near, t_rho, t_u, t_e, t_x, v, s, c = classical_terms(load_pair(X, i, j, NU), P, v, NU, KERNEL)
        s_rho += t_rho
        s_u += t_u
        s_e += t_e
        if P.xsph != 0.0 and j != i:
            s_x += t_x
        if ENERGY == COMPATIBLE:
            s_s += s
            C[half + j - i, o] = c
    Q[QRHO, o] = s_rho
    Q[QU, o] = s_u
    Q[QE, o] = s_e
    Q[QX, o] = s_x
    Q[QV, o] = v
    if ENERGY == COMPATIBLE:
        Q[QS, o] = s_s


@njit(cache=True, error_model="numpy", inline="always")
def ghost_power(X, Q, o, i, jlo, jhi, first, last, axis_i, P):
    """m_i (u_i du_i + de_i) due to the ghosts beyond each end (j < first, j >= last), into Q[QPL, QPR];
    with the compatible energy update also m_i (du_i + s_i) due to them, into Q[QKL, QKR]."""
    gl_u = 0.0
    gl_e = 0.0
    gl_s = 0.0
    gr_u = 0.0
    gr_e = 0.0
    gr_s = 0.0
    v = 0.0
    for j in range(jlo, jhi + 1):
        if first <= j < last or not interact(X[XR, i] - X[XR, j], 0.5 * (X[XH, i] + X[XH, j])):
            continue
        near, t_rho, t_u, t_e, t_x, v, s, c = pair_terms(X, i, j, P, v, axis_i, j == i)
        if j < first:
            gl_u += t_u
            gl_e += t_e
            gl_s += s
        else:
            gr_u += t_u
            gr_e += t_e
            gr_s += s
    ui = X[XU, i]
    mi = X[XM, i]
    Q[QPL, o] = mi * (ui * gl_u + gl_e)
    Q[QPR, o] = mi * (ui * gr_u + gr_e)
    if ENERGY == COMPATIBLE:
        Q[QKL, o] = mi * (gl_u + gl_s)
        Q[QKR, o] = mi * (gr_u + gr_s)


@njit(cache=True, error_model="numpy", inline="always")
def density_row(X, i, jlo, jhi, axis_i, P):
    """The summation density of particle i of X over the neighbours jlo..jhi (inclusive)."""
    s = 0.0
    if NU > 0 and axis_i:
        for j in range(jlo, jhi + 1):
            s += density_term(X, i, j, P, axis_i)
    else:
        for j in range(jlo, jhi + 1):
            d = X[XR, i] - X[XR, j]
            hij = pair_h(X[XH, i], X[XH, j])
            if interact(d, hij):  # (the window reaches further than most pairs)
                s += classical_density_term(d, hij, X[XMU, j], KERNEL)
    return s


@njit(cache=True, error_model="numpy")
def gather_rates(X, first, n, P):
    """The rates (rows of sph.layout.RATE_ROWS) of the real particles first..first+n-1 of X, and the c_ij
    of the compatible energy update (sph.compatible; an empty array without it).

    The drift row holds the XSPH velocity eps sum_j ..., the power rows the
    work of each end's ghosts on each particle.
    """
    lo, hi = neighbour_windows(X[XR], X[XH])
    Q = np.zeros((len(RATE_ROWS), n))
    half = 0
    columns = 0
    if ENERGY == COMPATIBLE:
        for i in range(first, first + n):
            half = max(half, i - lo[i], hi[i] - i)
        columns = n
    C = np.zeros((2 * half + 1, columns))
    for i in range(first, first + n):
        axis_i = near_axis(P, X[XR, i], X[XH, i])
        rates_row(X, Q, C, i - first, i, lo[i], hi[i], axis_i, P)
        ghost_power(X, Q, i - first, i, lo[i], hi[i], first, first + n, axis_i, P)
        Q[QX, i - first] = P.xsph * Q[QX, i - first]
        if not P.uses_energy:
            Q[QE, i - first] = 0.0
    return Q, C


@njit(cache=True, error_model="numpy")
def gather_density(X, first, n, P):
    """The summation density of the real particles first..first+n-1 of X."""
    lo, hi = neighbour_windows(X[XR], X[XH])
    rho = np.empty(n)
    for i in range(first, first + n):
        rho[i - first] = density_row(X, i, lo[i], hi[i], near_axis(P, X[XR, i], X[XH, i]), P)
    return rho
