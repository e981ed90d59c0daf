"""Slope limiters and the PPM interface values, shared by the grid solvers (numba).

Limiters act on two one-sided slopes a, b (differences or gradients; they
are homogeneous of degree one) and return 0 when a b <= 0:

* minmod:    sign(a) min(|a|, |b|);
* van Leer:  2 a b / (a + b)                    (van Leer, J. Comput. Phys. 14, 1974, 361);
* MC:        sign(a) min(2|a|, 2|b|, |a + b|/2) (van Leer, J. Comput. Phys. 23, 1977, 276).

PPM (Colella & Woodward, J. Comput. Phys. 54, 1984, 174, "CW84") on a
uniform grid: the interface value

    a_{j+1/2} = a_j + (a_{j+1} - a_j)/2 - (dm_{j+1} - dm_j)/6         (CW84 eq. 1.6)

with dm_j the monotonised central difference of CW84 eq. 1.8, then the
monotonicity constraints of CW84 eq. 1.10 on the parabola of cell j.
Everything is written as the cell value plus differences, so that uniform
data reconstruct exactly to themselves.
"""

from __future__ import annotations

from numba import njit

MINMOD = 0
VAN_LEER = 1
MC = 2
LIMITERS = {"minmod": MINMOD, "van_leer": VAN_LEER, "mc": MC}


@njit(cache=True, error_model="numpy", inline="always")
def limited_slope(a, b, limiter):
    """Limited slope from the backward slope ``a`` and the forward slope ``b``."""
    if a * b <= 0.0:
        return 0.0
    if limiter == VAN_LEER:
        return 2.0 * a * b / (a + b)
    if limiter == MC:
        s = min(2.0 * abs(a), 2.0 * abs(b), 0.5 * abs(a + b))
    else:
        s = min(abs(a), abs(b))
    return s if a > 0.0 else -s


@njit(cache=True, error_model="numpy")
def monotonised_difference(am, a0, ap):
    """CW84 eq. 1.8: min(|a_{j+1} - a_{j-1}|/2, 2|a_{j+1} - a_j|, 2|a_j - a_{j-1}|), signed; 0 at extrema."""
    dl = a0 - am
    dr = ap - a0
    if dl * dr <= 0.0:
        return 0.0
    s = min(0.5 * abs(dl + dr), 2.0 * abs(dl), 2.0 * abs(dr))
    return s if dr > 0.0 else -s


@njit(cache=True, error_model="numpy")
def ppm_cell(amm, am, a0, ap, app, flat):
    """Left and right interface values of the parabola in cell j (CW84 sect. 1).

    Parameters are a_{j-2} .. a_{j+2} and the flattening coefficient of the
    cell (0: full PPM, 1: piecewise constant).
    """
    dmm = monotonised_difference(amm, am, a0)
    d0 = monotonised_difference(am, a0, ap)
    dmp = monotonised_difference(a0, ap, app)
    # interface values, relative to a0
    left = 0.5 * (am - a0) - (d0 - dmm) / 6.0
    right = 0.5 * (ap - a0) - (dmp - d0) / 6.0
    left *= 1.0 - flat
    right *= 1.0 - flat
    if left * right >= 0.0:  # a0 is a local extremum: constant
        return a0, a0
    diff = right - left
    middle = -0.5 * (left + right)  # a0 - (aL + aR)/2
    if diff * middle > diff * diff / 6.0:
        left = -2.0 * right  # aL = 3 a0 - 2 aR
    elif -diff * diff / 6.0 > diff * middle:
        right = -2.0 * left  # aR = 3 a0 - 2 aL
    return a0 + left, a0 + right


@njit(cache=True, error_model="numpy")
def ppm_flattening(pmm, pm, p0, pp, ppp, um, up):
    """CW84 appendix, eqs. A.1-A.2: the unsided flattening coefficient of a cell.

    f = max(0, min(1, omega2 (dp1/dp2 - omega1))) with dp1 = p_{j+1} - p_{j-1},
    dp2 = p_{j+2} - p_{j-2}, omega1 = 3/4, omega2 = 10, where the cell is in a
    shock (|dp1| / min(p_{j+1}, p_{j-1}) > 1/3 and u_{j-1} > u_{j+1}); else 0.
    """
    dp1 = pp - pm
    if um <= up or abs(dp1) <= 0.33 * min(pp, pm):
        return 0.0
    dp2 = ppp - pmm
    if dp2 == 0.0:
        return 1.0
    return max(0.0, min(1.0, 10.0 * (dp1 / dp2 - 0.75)))
