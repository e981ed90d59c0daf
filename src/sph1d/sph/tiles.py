"""The fast pair loops: tiles of particles, summed offset-major so that the compiler vectorises them.

With the particles sorted, the neighbours of i are i + k for a few offsets
k.  Instead of looping over i and then over its window (the gather loop of
:mod:`sph1d.sph.gather`), the pairs of a tile of particles are summed by
looping over k outside and over the tile's i inside.  The inner loop then
reads contiguous, shifted rows of the packed array X and writes one row of
the output, without branches (the kernels have no case distinction, the
pair test selects the term), so the compiler turns it into SIMD code.  For
each i the offsets still run from the leftmost to the rightmost neighbour,
so every sum adds the same terms in the same order as the gather loop, and
non-interacting pairs add exact zeros.  The offset range of a tile is
bounded by the reach of its particles, and each offset's span of
interacting i is found first (:func:`sph1d.sph.neighbours.spans`).

Vectorised: the classical pairs (the paper's formulation away from the
axis, and every planar pair), and the sphere's averaged-kernel pairs with
the cubic spline (the Omang formulation's default in a sphere).  Every
other particle is summed by the gather loop over its window.  The per-pair
physics is that of :func:`sph1d.sph.physics.pair_terms` and
:func:`~sph1d.sph.physics.density_term`, inlined.

The sphere's averaged kernel, a closed-form shell integral, costs more than
the rest of its pair.  Positions and h do not change between the densities
of a step and its rates, so the densities evaluate each pair's kernel once,
for both of its particles, and keep it in K; the rates, which run after
every tile's density, read it there (:func:`_keep_kernels`).  A tile with
an interacting pair more than ``KEPT_OFFSETS`` apart in index is summed by
the gather loops instead.
"""

from __future__ import annotations

import numpy as np
from numba import njit, uint64

from sph1d.sph.gather import COMPATIBLE, density_row, ghost_power, rates_row
from sph1d.sph.kernels import CUBIC
from sph1d.sph.layout import QE, QKL, QKR, QPL, QPR, QRHO, QU, QV, QX, XC, XH, XM, XMU, XR
from sph1d.sph.averaged import shell_kernel
from sph1d.sph.physics import (
    OMANG, averaged_density_term, averaged_terms, classical_density_term, classical_terms, load_pair, near_axis,
    pair_h, sound_signal,
)
from sph1d.sph.variants import ENERGY, FORMULATION, KERNEL, NU, VECTOR

TILE = 512  # real particles per tile of the loops (the unit of work of a thread)
SPAN_OFFSETS = 16  # offsets whose spans a tile keeps from the density to the rates
KEPT_OFFSETS = 6  # offsets whose averaged kernels the tiles keep from the densities to the rates (a tile with
# a pair farther apart in index is summed by the gather loops: docs/speed.md §3)


@njit(cache=True, error_model="numpy", inline="always")
def _classical_offset(X, Q, first, lo, hi, k, P, nu, xsph_on):
    """Add the classical terms of the neighbours i + k to the rows of the real particles i = lo..hi-1.

    ``nu`` and ``xsph_on`` are literals at the call: the compiler drops the
    divisions by r^nu = 1 of the planar case and the unused XSPH terms.
    """
    i0 = uint64(lo)
    j0 = uint64(lo + k)
    o0 = uint64(lo - first)
    for t in range(uint64(hi - lo)):
        i = i0 + t
        j = j0 + t
        o = o0 + t
        near, t_rho, t_u, t_e, t_x, v, s, c = classical_terms(load_pair(X, i, j, nu), P, Q[QV, o], nu, KERNEL)
        Q[QRHO, o] += t_rho if near else 0.0
        Q[QU, o] += t_u if near else 0.0
        Q[QE, o] += t_e if near else 0.0
        if xsph_on:
            Q[QX, o] += t_x if near else 0.0
        Q[QV, o] = v


@njit(cache=True, error_model="numpy")
def _averaged_offset(X, Q, K, first, lo, hi, k, P, same, xsph_on):
    """Like :func:`_classical_offset` for the sphere's averaged-kernel pairs, with the kernels that the
    densities kept in K (:func:`_keep_kernels`): the pair (i, i + k) in column i of row k, the pair
    (i, i - k) in column i - k of row k, seen from its other end (the derivatives swapped).

    ``same`` (a literal): k = 0, the self pair of each shell.  A call, not inlined: numba compiles one
    copy per pair of literal flags, each typed on its own, which takes 2/3 of the time that typing the
    three copies inlined in one function took (docs/speed.md).
    """
    i0 = uint64(lo)
    j0 = uint64(lo + k)
    o0 = uint64(lo - first)
    row = abs(k)
    x0 = uint64(lo + min(k, 0))  # the column of the pair: its left particle
    mine, other = (1, 2) if k >= 0 else (2, 1)  # the rows of dK/dr_i and dK/dr_j
    for t in range(uint64(hi - lo)):
        i = i0 + t
        j = j0 + t
        o = o0 + t
        x = x0 + t
        p = load_pair(X, i, j, 2)
        near, t_rho, t_u, t_e, t_x, v, s, c = averaged_terms(p, P, Q[QV, o], same, 2, CUBIC, K[mine, row, x],
                                                             K[other, row, x])
        Q[QRHO, o] += t_rho if near else 0.0
        Q[QU, o] += t_u if near else 0.0
        Q[QE, o] += t_e if near else 0.0
        if xsph_on and not same:
            Q[QX, o] += t_x if near else 0.0
        Q[QV, o] = v


@njit(cache=True, error_model="numpy")
def _clear_rates(X, Q, first, a, b, P):
    """Start the sums of Q for the particles a..b-1: zero rates, the signal speed c_i (1 + 1.2 alpha)."""
    for i in range(a, b):
        o = i - first
        Q[QRHO, o] = 0.0
        Q[QU, o] = 0.0
        Q[QE, o] = 0.0
        Q[QX, o] = 0.0
        Q[QV, o] = sound_signal(P, X[XC, i])


@njit(cache=True, error_model="numpy")
def _classical_tile(X, Q, spans, first, a, b, k_max, P):
    """Classical rates of the real particles a..b-1 (indices of X), offset-major.

    Writes Q[QRHO..QV, i - first]; every row gets the terms of its
    neighbours in ascending order, as in the gather loop.  ``spans[0, k + k_max]``
    .. ``spans[1, k + k_max]`` are the i that interact with i + k.
    """
    _clear_rates(X, Q, first, a, b, P)
    xsph_on = P.xsph != 0.0
    for k in range(-k_max, k_max + 1):
        lo = spans[0, k + k_max]
        hi = spans[1, k + k_max]
        if k == 0 or hi <= lo:
            continue
        # literal flags: the compiler drops the divisions by r^nu = 1 and the unused XSPH terms
        if xsph_on:
            _classical_offset(X, Q, first, lo, hi, k, P, NU, True)
        else:
            _classical_offset(X, Q, first, lo, hi, k, P, NU, False)


@njit(cache=True, error_model="numpy")
def _averaged_tile(X, Q, K, spans, first, a, b, k_max, P):
    """Rates of the real particles a..b-1 with the sphere's averaged kernel (cubic), offset-major, from the
    kernels that their density kept in K."""
    _clear_rates(X, Q, first, a, b, P)
    xsph_on = P.xsph != 0.0
    for k in range(-k_max, k_max + 1):
        lo = spans[0, k + k_max]
        hi = spans[1, k + k_max]
        if hi <= lo:
            continue
        if k == 0:  # (literal flags, as in _classical_tile)
            _averaged_offset(X, Q, K, first, lo, hi, k, P, True, False)
        elif xsph_on:
            _averaged_offset(X, Q, K, first, lo, hi, k, P, False, True)
        else:
            _averaged_offset(X, Q, K, first, lo, hi, k, P, False, False)


@njit(cache=True, error_model="numpy")
def _classical_density_tile(X, rho, spans, first, a, b, k_max):
    """rho_i = sum_j mu_j W(r_i - r_j; h_ij) for the real particles a..b-1, offset-major."""
    for i in range(a, b):
        rho[i - first] = 0.0
    for k in range(-k_max, k_max + 1):
        lo = spans[0, k + k_max]
        hi = spans[1, k + k_max]
        i0 = uint64(lo)
        j0 = uint64(lo + k)
        o0 = uint64(lo - first)
        for t in range(uint64(max(hi - lo, 0))):
            i = i0 + t
            j = j0 + t
            rho[o0 + t] += classical_density_term(X[XR, i] - X[XR, j], pair_h(X[XH, i], X[XH, j]), X[XMU, j], KERNEL)


@njit(cache=True, error_model="numpy")
def _pair_kernels(X, values, k_i, k_j, jlo, jhi, k, at):
    """values[j - at], k_i[j - at], k_j[j - at] = (K, dK/dr_j, dK/dr_j+k) of the sphere's averaged kernel
    (cubic, inlined) of the pairs (j, j + k), j = jlo..jhi-1 (indices of X)."""
    j0 = uint64(jlo)
    o0 = uint64(jlo - at)
    for t in range(uint64(max(jhi - jlo, 0))):
        i = j0 + t
        j = i + uint64(k)
        o = o0 + t
        values[o], k_i[o], k_j[o] = shell_kernel(CUBIC, X[XR, i], X[XR, j], pair_h(X[XH, i], X[XH, j]))


@njit(cache=True, error_model="numpy")
def _keep_kernels(X, K, B, spans, first, a, b, k_max):
    """The kernels of the pairs of the particles a..b-1 of X (a tile), each pair evaluated once.

    K[:, k, x] = (K, dK/dr_x, dK/dr_x+k) of the pair (x, x + k) for the tile's x whose pair interacts
    (k = 0..min(k_max, rows of K - 1)): the pair (i, i - k) of the tile's offset -k is the pair
    (i - k, i) of offset k seen from its other end, with the same kernel and the derivatives swapped
    (:func:`sph1d.sph.averaged.shell_kernel` is symmetric to the bit).  Where i - k is left of the
    tile, the tile to the left keeps that pair (the rates, which run after every density, read it
    there), and this tile's density takes it from B[:, k, i - a]; the first tile keeps the pairs of
    the left ghosts in their own columns of K.
    """
    lo, hi = spans[0, k_max], spans[1, k_max]  # the self pairs
    _pair_kernels(X, K[0, 0], K[1, 0], K[2, 0], lo, hi, 0, 0)
    for k in range(1, min(k_max, K.shape[1] - 1) + 1):
        _pair_kernels(X, K[0, k], K[1, k], K[2, k], spans[0, k_max + k], spans[1, k_max + k], k, 0)
        lo_m, hi_m = spans[0, k_max - k] - k, min(spans[1, k_max - k] - k, a)  # the j < a of (j, j + k)
        if a == first:  # the left ghosts: only this tile reads and writes their columns
            _pair_kernels(X, K[0, k], K[1, k], K[2, k], lo_m, hi_m, k, 0)
        else:
            _pair_kernels(X, B[0, k], B[1, k], B[2, k], lo_m, hi_m, k, a - k)


@njit(cache=True, error_model="numpy")
def _averaged_density_tile(X, rho, K, spans, first, a, b, k_max):
    """rho_i = sum_j m_j K(r_i, r_j; h_ij) with the sphere's averaged kernel (cubic), offset-major, from
    the kernels of the tile's pairs, which it keeps in K for the rates (:func:`_keep_kernels`)."""
    B = np.empty((3, K.shape[1], K.shape[1]))
    _keep_kernels(X, K, B, spans, first, a, b, k_max)
    for i in range(a, b):
        rho[i - first] = 0.0
    for k in range(-k_max, k_max + 1):
        lo = spans[0, k + k_max]
        hi = spans[1, k + k_max]
        m = abs(k)
        # the pairs (i, i - m) with i - m left of the tile: from B (none if the left ghosts are in K)
        split = lo if (k >= 0 or a == first) else min(max(a + m, lo), hi)
        for i in range(lo, split):
            rho[i - first] += averaged_density_term(X[XR, i] - X[XR, i + k], pair_h(X[XH, i], X[XH, i + k]),
                                                    X[XM, i + k], B[0, m, i - a])
        i0 = uint64(split)
        j0 = uint64(split + k)
        o0 = uint64(split - first)
        x0 = uint64(split + min(k, 0))
        for t in range(uint64(max(hi - split, 0))):
            i = i0 + t
            j = j0 + t
            rho[o0 + t] += averaged_density_term(X[XR, i] - X[XR, j], pair_h(X[XH, i], X[XH, j]), X[XM, j],
                                                 K[0, m, x0 + t])


@njit(cache=True, error_model="numpy")
def has_room(K, spans, k_max, b):
    """True if K has room for the kernels of the particles up to b - 1 of X and of every offset whose span
    is not empty (k_max bounds each particle's reach with its own h, and may exceed KEPT_OFFSETS where no
    pair of the tile interacts that far)."""
    if b > K.shape[2]:
        return False
    for k in range(K.shape[1], k_max + 1):
        if spans[1, k_max + k] > spans[0, k_max + k] or spans[1, k_max - k] > spans[0, k_max - k]:
            return False
    return True


def kept_kernels(width: int, kernels: bool) -> np.ndarray:
    """Room for the averaged kernels of the pairs up to KEPT_OFFSETS apart of the particles of an X of that
    width ((3, 1, 0) if not ``kernels``: then no tile has room, and the gather loops sum the averaged pairs)."""
    return np.zeros((3, KEPT_OFFSETS + 1, width) if kernels else (3, 1, 0))


def keeps_kernels(record) -> bool:
    """True if the loops of a run (its :class:`~sph1d.sph.layout.Scheme`) keep the sphere's averaged kernels
    from the density to the rates: the condition of the first branch of :func:`tile_density`."""
    return (bool(record.vector) and record.nu == 2 and record.kernel == CUBIC and record.formulation == OMANG
            and record.energy != COMPATIBLE)


# Which pairs the tiles sum offset-major (SIMD code): the classical pairs (the paper's formulation, every planar
# pair) and the sphere's averaged-kernel pairs of the Omang formulation with the cubic spline; not with the
# compatible energy update (its variants of these loops doubled the compile time).  The conditions are written
# on the loop constants in each ``if`` (sph.variants), so that numba drops the other branches.


@njit(cache=True, error_model="numpy")
def tile_density(X, rho, K, spans, nx, first, a, b, k_max, P):
    """Summation density of the real particles a..b-1 (real indices) into rho[a..b-1]; the sphere's
    averaged kernels of their pairs into K, if it has room for them (:func:`keeps_kernels`)."""
    if VECTOR and NU == 2 and KERNEL == CUBIC and FORMULATION == OMANG and ENERGY != COMPATIBLE:
        if has_room(K, spans, k_max, first + b):
            _averaged_density_tile(X, rho, K, spans, first, first + a, first + b, k_max)
        else:  # the gather loop (the same sums); the kernels kept for the tiles beside this one
            if first + b <= K.shape[2]:
                _keep_kernels(X, K, np.empty((3, K.shape[1], K.shape[1])), spans, first, first + a, first + b, k_max)
            for i in range(first + a, first + b):
                rho[i - first] = density_row(X, i, max(0, i - k_max), min(nx, i + k_max + 1) - 1, True, P)
    elif VECTOR and not (NU > 0 and FORMULATION == OMANG) and ENERGY != COMPATIBLE:
        _classical_density_tile(X, rho, spans, first, first + a, first + b, k_max)
        if NU > 0:
            for i in range(first + a, first + b):
                axis_i = near_axis(P, X[XR, i], X[XH, i])
                if axis_i:
                    rho[i - first] = density_row(X, i, max(0, i - k_max), min(nx, i + k_max + 1) - 1, axis_i, P)
    else:
        for i in range(first + a, first + b):
            axis_i = near_axis(P, X[XR, i], X[XH, i])
            rho[i - first] = density_row(X, i, max(0, i - k_max), min(nx, i + k_max + 1) - 1, axis_i, P)


@njit(cache=True, error_model="numpy")
def tile_rates(X, Q, C, K, spans, nx, first, last, a, b, k_max, P):
    """Rates of the real particles a..b-1 (real indices) into Q; returns their ghost power (left, right).

    The compatible energy update: also the pairs' c_ij into C (columns a..b-1, offsets up to k_max,
    which C must have room for) and s_i into Q[QS].  K: the kernels that the densities of this step
    kept (:func:`tile_density`, with the same spans).
    """
    if ENERGY == COMPATIBLE:
        C[:, a:b] = 0.0
    if VECTOR and NU == 2 and KERNEL == CUBIC and FORMULATION == OMANG and ENERGY != COMPATIBLE:
        if has_room(K, spans, k_max, first + b):
            _averaged_tile(X, Q, K, spans, first, first + a, first + b, k_max, P)
        else:  # the gather loop (the same sums)
            for i in range(first + a, first + b):
                rates_row(X, Q, C, i - first, i, max(0, i - k_max), min(nx, i + k_max + 1) - 1, True, P)
    elif VECTOR and not (NU > 0 and FORMULATION == OMANG) and ENERGY != COMPATIBLE:
        _classical_tile(X, Q, spans, first, first + a, first + b, k_max, P)
        if NU > 0:
            for i in range(first + a, first + b):
                axis_i = near_axis(P, X[XR, i], X[XH, i])
                if axis_i:
                    rates_row(X, Q, C, i - first, i, max(0, i - k_max), min(nx, i + k_max + 1) - 1, axis_i, P)
    else:
        for i in range(first + a, first + b):
            axis_i = near_axis(P, X[XR, i], X[XH, i])
            rates_row(X, Q, C, i - first, i, max(0, i - k_max), min(nx, i + k_max + 1) - 1, axis_i, P)
    for o in range(a, b):
        Q[QX, o] = P.xsph * Q[QX, o]
        Q[QPL, o] = 0.0
        Q[QPR, o] = 0.0
        Q[QKL, o] = 0.0
        Q[QKR, o] = 0.0
    if not P.uses_energy:
        for o in range(a, b):
            Q[QE, o] = 0.0
    # the particles that can see a ghost (within k_max of an end)
    power_left = 0.0
    power_right = 0.0
    for i in range(first + a, first + b):
        if i < first + k_max or i >= last - k_max:
            ghost_power(X, Q, i - first, i, max(0, i - k_max), min(nx, i + k_max + 1) - 1, first, last,
                        near_axis(P, X[XR, i], X[XH, i]), P)
            power_left += Q[QPL, i - first]
            power_right += Q[QPR, i - first]
    return power_left, power_right
