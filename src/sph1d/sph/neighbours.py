"""Neighbour search on the 1D ordering of the particles, O(N) per step.

Particles i and j interact when |r_i - r_j| < 2 h_ij = h_i + h_j.  Since
h_i + h_j <= 2 max(h_i, h_j), j is within 2h_i of i or i within 2h_j of j
(also after rounding, if the distance is the same rounded difference).
With the particles sorted by position, the own-reach ranges
[L_i, R_i] = {j : |r_i - r_j| < 2 h_i} are found by walking pointers, and
every j that reaches i from the left satisfies j >= min{k : R_k >= i}, which
is monotone in i (prefix maxima of R); likewise on the right.  The result is,
for each i, an index window [lo_i, hi_i] that contains every interacting j;
the loops then test each pair exactly.
"""

from __future__ import annotations

import numpy as np
from numba import njit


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
