"""Neighbour search on the 1D ordering of the particles, O(N) per step.

Particles i and j interact when |r_i - r_j| < 2 h_ij = h_i + h_j.  Since
h_i + h_j <= 2 max(h_i, h_j), j is within 2h_i of i or i within 2h_j of j
(also after rounding, if the distance is the same rounded difference).
With the particles sorted by position, the neighbours of i are i + k for a
few offsets k, and two descriptions of them serve the loops:

- windows (the gather loops of the plain path): for each i an index window
  [lo_i, hi_i] that contains every interacting j.  The own-reach ranges
  [L_i, R_i] = {j : |r_i - r_j| < 2 h_i} are found by walking pointers, and
  every j that reaches i from the left satisfies j >= min{k : R_k >= i},
  which is monotone in i (prefix maxima of R); likewise on the right.
- reach and spans (the offset-major loops): ``reach[x]``, the largest index
  distance from x to a particle within 2 h_x of it, bounds the offsets a
  tile of particles needs; for each offset k, the span of i in the tile that
  interact with i + k (outside it every term is an exact zero).

The loops then test each pair exactly (:func:`sph1d.sph.physics.interact`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sph1d.sph.layout import XH, XR
from sph1d.sph.physics import interact

SCAN_OFFSETS = 5  # offsets whose spans are found by scanning in from the ends of a tile


@njit(cache=True, error_model="numpy")
def neighbour_windows(r, h):
    """Return (lo, hi): for sorted r, every j with |r_i - r_j| < h_i + h_j lies in lo[i]..hi[i]."""
    n = r.size
    reach_lo = np.empty(n, dtype=np.int64)
    reach_hi = np.empty(n, dtype=np.int64)
    # own reach, tested on the rounded difference r_i - r_j as the pair loops test it
    # (comparing r_j with the rounded r_i - 2 h_i could drop a pair at the edge)
    j = 0
    for i in range(n):
        two_h = 2.0 * h[i]
        if j > i:
            j = i
        while j > 0 and r[i] - r[j - 1] < two_h:
            j -= 1
        while j < i and not (r[i] - r[j] < two_h):
            j += 1
        reach_lo[i] = j
    j = n - 1
    for i in range(n - 1, -1, -1):
        two_h = 2.0 * h[i]
        if j < i:
            j = i
        while j < n - 1 and r[j + 1] - r[i] < two_h:
            j += 1
        while j > i and not (r[j] - r[i] < two_h):
            j -= 1
        reach_hi[i] = j
    lo = np.empty(n, dtype=np.int64)
    hi = np.empty(n, dtype=np.int64)
    # lo_i = min(reach_lo_i, first k with max_{k' <= k} reach_hi_k' >= i)
    k = 0
    running = reach_hi[0]
    for i in range(n):
        while running < i:
            k += 1
            running = max(running, reach_hi[k])
        lo[i] = min(reach_lo[i], k)
    # hi_i = max(reach_hi_i, last k with min_{k' >= k} reach_lo_k' <= i)
    k = n - 1
    running = reach_lo[n - 1]
    for i in range(n - 1, -1, -1):
        while running > i:
            k -= 1
            running = min(running, reach_lo[k])
        hi[i] = max(reach_hi[i], k)
    return lo, hi


@njit(cache=True, error_model="numpy")
def own_reach(X, reach, lo, hi, rlo, rhi, nx):
    """reach[x] for x in lo..hi-1 of X: the largest index distance to a particle within 2 h_x of x,
    looking only at rlo..rhi-1.

    Returns (largest reach, True if some walk stopped at rlo > 0 or rhi < nx,
    where the computed positions end, with the particle there still in reach).
    """
    r = X[XR]
    best = 0
    touched = False
    j = lo
    k = lo
    for x in range(lo, hi):
        two_h = 2.0 * X[XH, x]
        rx = r[x]
        if j > x:
            j = x
        while j > rlo and rx - r[j - 1] < two_h:
            j -= 1
        while j < x and not (rx - r[j] < two_h):
            j += 1
        if k < x:
            k = x
        while k < rhi - 1 and r[k + 1] - rx < two_h:
            k += 1
        while k > x and not (r[k] - rx < two_h):
            k -= 1
        touched |= (j == rlo and rlo > 0 and rx - r[rlo] < two_h) or (k == rhi - 1 and rhi < nx and r[rhi - 1] - rx < two_h)
        reach[x] = max(x - j, k - x)
        best = max(best, reach[x])
    return best, touched


@njit(cache=True, error_model="numpy")
def offsets_needed(reach, lo, hi, g, rlo, rhi):
    """The offsets the particles lo..hi-1 of X may need: the largest reach within g of them (in rlo..rhi-1)."""
    k = 0
    for x in range(max(rlo, lo - g), min(rhi, hi + g)):
        k = max(k, reach[x])
    return k


@njit(cache=True, error_model="numpy", inline="always")
def _near(X, i, j):
    return interact(X[XR, i] - X[XR, j], 0.5 * (X[XH, i] + X[XH, j]))


@njit(cache=True, error_model="numpy")
def spans(X, reach, a, b, k_max, nx, out):
    """For each offset k in -k_max..k_max, the range of i in a..b-1 that interact with i + k.

    out[0, k + k_max] is the first such i, out[1, k + k_max] one past the
    last (equal if there is none).  Outside that range every term is an
    exact zero, so leaving it out changes no sum.  Offsets up to
    SCAN_OFFSETS are found by scanning in from both ends of the tile; larger
    ones only from the few particles whose reach is that large (if i and
    i + k interact, one of them reaches |k|).
    """
    k0 = min(k_max, SCAN_OFFSETS)
    for k in range(-k_max, k_max + 1):
        out[0, k + k_max] = a
        out[1, k + k_max] = a
    for k in range(-k0, k0 + 1):
        lo = max(a, -k)
        hi = min(b, nx - k)
        first = lo
        while first < hi and not _near(X, first, first + k):
            first += 1
        last = hi
        while last > first and not _near(X, last - 1, last - 1 + k):
            last -= 1
        out[0, k + k_max] = first
        out[1, k + k_max] = last
    if k_max <= k0:
        return
    x0 = max(0, a - k_max)
    far = np.empty(min(nx, b + k_max) - x0, dtype=np.int64)
    n_far = 0
    for x in range(x0, min(nx, b + k_max)):
        if reach[x] > k0:
            far[n_far] = x
            n_far += 1
    for k in range(-k_max, k_max + 1):
        if abs(k) <= k0:
            continue
        lo = max(a, -k)
        hi = min(b, nx - k)
        first = hi
        last = lo
        for f in range(n_far):
            x = far[f]
            if reach[x] < abs(k):
                continue
            for i in (x, x - k):
                if lo <= i < hi:
                    first = min(first, i)
                    last = max(last, i + 1)
        while first < last and not _near(X, first, first + k):
            first += 1
        while last > first and not _near(X, last - 1, last - 1 + k):
            last -= 1
        out[0, k + k_max] = first
        out[1, k + k_max] = max(first, last)
