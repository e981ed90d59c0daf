"""The fused SPH step: one compiled call per time step on preallocated arrays.

The plain path (:meth:`sph1d.scheme.SPHScheme.rates` and the integrators of
:mod:`sph1d.integrators`) builds the ghosts twice, the neighbour windows
twice and the summation density twice per leapfrog step, and every stage
allocates new arrays.  :func:`fused_step` does one step of the same scheme
in one call:

1. kick and drift (leapfrog: the half kick, the drift, the predicted
   u and e; Euler: the paper's update), reflection at the centre;
2. h from the particle spacing, the ghosts, the reach of every particle;
3. summation density, the EOS, the ghosts' fields;
4. the rates (the pair loop), the work of the ghosts on the gas;
5. the closing kick and the EOS (leapfrog), the time-step limits, and
   cheap checks (finite, positive, ordered) whose failure the Python driver
   turns into the usual error message.

It computes exactly what the plain path computes, operation for operation,
so that both give the same numbers (the tests compare them); only the sums
of the boundary power are summed in another order.

The pair loops, "offset-major"
------------------------------
With the particles sorted, the neighbours of i are i + k for a few offsets
k.  Instead of looping over i and then over its window (the plain gather
loop), the classical pairs are summed by looping over k outside and over a
block of i inside.  The inner loop then reads contiguous, shifted rows of
one packed array ``X`` and writes one row of the output, without branches
(the kernel is written with ``max(.., 0)`` in place of its case
distinction, and the pair test selects the term), so the compiler turns it
into SIMD code.  For each i the offsets still run from the leftmost to the
rightmost neighbour, so every sum adds the same terms in the same order as
the plain loop, and non-interacting pairs add exact zeros.  The offset range
of a block is bounded by the *reach* of the particles: if i and j interact,
|r_i - r_j| < h_i + h_j <= 2 max(h_i, h_j), so j is within 2h_i of i or i
within 2h_j of j; ``reach[x]`` is the largest index distance to a particle
within 2h_x of x.

Particles that use the averaged kernel near the axis (and every particle of
the Omang formulation) are summed by the plain gather loop over their
window (:func:`_rates_row`, :func:`_density_row`).

The per-pair physics is written once, in :func:`pair_terms` (viscosity,
signal speed, classical and near-axis terms, XSPH), in the same form and
order as :func:`sph1d.sph.rates.compute_rates`.

Blocks and threads
------------------
Everything that depends on more than one particle is done per block of
``BLOCK`` real particles, each block writing only its own entries, so the
blocks can run on several threads (``prange``) with the same results: there
are no atomics and no sums across blocks except the minimum of the time
step and the few terms of the boundary power, done after the blocks.
:func:`fused_step` and :func:`fused_step_parallel` are the same function
compiled twice, serial and with threads.
"""

from __future__ import annotations

import math
import types

import numpy as np
from numba import njit, prange, uint64

from sph1d.eos import eos_fill
from sph1d.kernels import _SIGMA, w1
from sph1d.sph.axis import _GL4_W, _GL4_X, _TINY, axis_kernel
from sph1d.sph.ghosts import MIRROR, _mirror
from sph1d.sph.rates import OMANG, near_axis

BLOCK = 512  # real particles per block of the pair loops
SPAN_OFFSETS = 16  # offsets whose spans are kept from the density to the rates
SCAN_OFFSETS = 5  # offsets whose spans are found by scanning

# rows of the packed, ghost-extended array X (ghosts, then the real particles, then ghosts)
XR, XU, XRHO, XP, XC, XH, XM, XA, XRNU, XW, XMU = range(11)
NX = 11
# rows of the state array S: the fields of ParticleState, in its order
SR, SU, SE, SRHO, SP, SC, SM, SH = range(8)
NS = 8
# rows of the rates array Q
QRHO, QU, QE, QX, QV, QPL, QPR = range(7)  # QRHO: the compression, SPH drho/dt (eq. 2)
NQ = 7
# rows of the per-block integers
BK, BG = range(2)  # offsets a block needs; largest reach in a block of X
# integrators
EULER = 0
LEAPFROG = 1
# what fused_step returns
OK = 0
GROW = 1  # more ghosts than X has room for: reallocate and call again
SUSPECT = 2  # a check failed: the Python driver finds and reports it
WALL_TOO_CLOSE = 3  # nu > 0: the image of a particle in an inner wall falls at r <= 0
# the checks, as bits of the per-block flags
NOT_FINITE = 1
NOT_POSITIVE = 2
NEGATIVE_ENERGY = 4
NOT_ORDERED = 8


@njit(cache=True, error_model="numpy", inline="always")
def pow_nu(x, nu):
    """x**nu for nu = 0, 1, 2, as numba's integer power computes it (1, x, x*x)."""
    if nu == 0:
        return 1.0
    if nu == 1:
        return x
    return x * x


@njit(cache=True, error_model="numpy", inline="always")
def shape_pair(kind, q):
    """The 1D kernel shape f(q) and df/dq without a branch on q.

    Equal, bit for bit, to :func:`sph1d.kernels.shape` and
    :func:`~sph1d.kernels.shape_derivative` with dim = 1 for q < 2 (the
    pieces that vanish are clamped to zero by ``max``, which adds and
    subtracts exact zeros); for q >= 2 the callers drop the pair.
    """
    if kind == 0:
        a = max(2.0 - q, 0.0)
        b = max(1.0 - q, 0.0)
        return 0.25 * a * a * a - b * b * b, -0.75 * a * a + 3.0 * b * b
    if kind == 1:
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
    a = max(1.0 - 0.5 * q, 0.0)
    return a * a * a * (1.5 * q + 1.0), -3.0 * q * a * a


@njit(cache=True, error_model="numpy", inline="always")
def _cubic(q):
    """The cubic spline's shape f(q) and f'(q) (any dimension) without a branch on q (see shape_pair)."""
    a = max(2.0 - q, 0.0)
    b = max(1.0 - q, 0.0)
    return 0.25 * a * a * a - b * b * b, -0.75 * a * a + 3.0 * b * b


@njit(cache=True, error_model="numpy", inline="always")
def shell_cubic(r, rp, h):
    """:func:`sph1d.sph.axis.shell_kernel` for the cubic spline, without branches.

    The same operations in the same order (4-point Gauss-Legendre on both
    pieces of the spline, the r -> 0 limit, zero beyond the support), each
    case computed and the right one selected, so that it is equal to
    shell_kernel(0, r, rp, h) bit for bit and the offset-major loops of the
    sphere's averaged-kernel pairs become SIMD code.
    """
    d = abs(r - rp)
    four_pi = 4.0 * math.pi
    sigma3 = _SIGMA[0, 2]
    h3 = h * (h * h)  # h**3 and h**4 as numba's integer power computes them
    h4 = (h * h) * (h * h)
    tiny_r = r < _TINY * h
    tiny = tiny_r or rp < _TINY * h
    # the limit r -> 0 (or r' -> 0): the shell collapses to a point at distance r' (or r)
    far = rp if tiny_r else r
    f_far, df_far = _cubic(far / h)
    value_t = four_pi * (sigma3 * f_far / h3)
    slope_t = four_pi * (sigma3 * df_far / h4)
    # the general case: integral over s of s W_3D(s) from |r - r'| to r + r' (or 2h)
    a = d / h
    b = min((r + rp) / h, 2.0)
    total = 0.0
    for piece in range(2):
        q0 = 0.0 if piece == 0 else 1.0
        q1 = 1.0 if piece == 0 else 2.0
        lo = max(a, q0)
        hi = min(b, q1)
        half = 0.5 * (hi - lo)
        mid = 0.5 * (hi + lo)
        for k in range(4):
            q = mid + half * _GL4_X[k]
            term = half * _GL4_W[k] * q * _cubic(q)[0]
            total += term if hi > lo else 0.0
    integral = sigma3 * total / h
    rr2 = 2.0 * r * rp
    value = integral / rr2
    outer = (r + rp) * (sigma3 * _cubic((r + rp) / h)[0] / h3)
    inner = sigma3 * _cubic(d / h)[0] / h3
    k_r = (outer - (r - rp) * inner) / rr2 - value / r
    k_rp = (outer - (rp - r) * inner) / rr2 - value / rp
    out = d >= 2.0 * h
    value = 0.0 if out else (value_t if tiny else four_pi * value)
    k_r = 0.0 if out else ((0.0 if tiny_r else slope_t) if tiny else four_pi * k_r)
    k_rp = 0.0 if out else ((slope_t if tiny_r else 0.0) if tiny else four_pi * k_rp)
    return value, k_r, k_rp


@njit(cache=True, error_model="numpy", inline="always")
def averaged_kernel(nu, kind, r, rp, h):
    """:func:`sph1d.sph.axis.axis_kernel`, through :func:`shell_cubic` for the sphere's cubic spline."""
    if nu == 2 and kind == 0:
        return shell_cubic(r, rp, h)
    return axis_kernel(nu, kind, r, rp, h)


@njit(cache=True, error_model="numpy", inline="always")
def pair_terms(ri, rj, hi, hj, ui, uj, wi, wj, ci, cj, rhoi, rhoj, ai, aj, rnu_j, mu_j, mj, axis_i, same,
               nu, kind, alpha, beta, eta, v_i):
    """The terms of neighbour j in the rates of particle i: one pair of compute_rates.

    Arguments are the fields of i and j (w = r^nu u, a = p / rho^2,
    mu = m / r^nu); ``axis_i``: i uses the averaged kernel; ``same``: j is i
    (the self pair of a near-axis shell).  Returns (near, t_rho, t_u, t_e,
    t_x, v): near is False if the pair does not interact (the caller drops
    the terms), t_x the XSPH term before the factor eps (the caller drops
    the self term), v the signal speed of i updated with this pair.  The
    physics and the order of every operation are those of
    :func:`sph1d.sph.rates.compute_rates`.  Scalars only, and inlined, so
    that the offset-major loop becomes SIMD code.
    """
    d = ri - rj
    hij = 0.5 * (hi + hj)
    near = not (abs(d) >= 2.0 * hij)
    dw = wi - wj
    cij = 0.5 * (ci + cj)
    rhoij = 0.5 * (rhoi + rhoj)
    v = v_i
    if near:
        v = max(v, abs(ui - uj))
    q = abs(d) / hij
    f, df = shape_pair(kind, q)
    if axis_i:
        # -- the averaged kernel near the axis (Omang, Borve & Trulsen 2006)
        kval, k_i, k_j = averaged_kernel(nu, kind, ri, rj, hij)
        div = ui * k_i + uj * k_j
        visc = 0.0
        if div > 0.0:  # the pair's mutual density grows: compression
            if same:  # the shell closing on itself: its far side at -r moves at -u
                mu_ij = -abs(hij * 4.0 * ui * ri / (4.0 * ri * ri + eta * eta * hij * hij))
            else:
                mu_ij = -abs(hij * dw * d / pow_nu(0.5 * (ri + rj), nu) / (d * d + eta * eta * hij * hij))
            visc = (-alpha * cij * mu_ij + beta * mu_ij * mu_ij) / rhoij
            if near:
                v = max(v, ci * (1.0 + 1.2 * alpha) - 1.2 * beta * mu_ij)
        t_rho = mj * div
        t_u = -mj * (ai + aj + visc) * k_i
        t_e = mj * (ai + 0.5 * visc) * div
    else:
        # -- the classical pair with linear masses (the paper's eqs. 2-4), Kuropatenko viscosity
        mu_ij = hij * dw * d / (pow_nu(0.5 * (ri + rj), nu) * (d * d + eta * eta * hij * hij))
        approaching = dw * d < 0.0
        visc = (-alpha * cij * mu_ij + beta * mu_ij * mu_ij) / rhoij if approaching else 0.0
        if near and approaching:
            v = max(v, ci * (1.0 + 1.2 * alpha) - 1.2 * beta * mu_ij)
        g = _SIGMA[kind, 0] * df / (hij * hij)
        dwdr = g if d >= 0.0 else -g
        flux = dw / rnu_j
        t_rho = mu_j * flux * dwdr
        t_u = -mu_j * (ai + aj + visc) * dwdr
        t_e = mu_j * flux * (ai + 0.5 * visc) * dwdr
    # -- XSPH
    t_x = mu_j / rhoij * (uj - ui) * (_SIGMA[kind, 0] * f / hij)
    return near, t_rho, t_u, t_e, t_x, v


@njit(cache=True, error_model="numpy", inline="always")
def pair_of(X, i, j, axis_i, nu, kind, alpha, beta, eta, v_i):
    """:func:`pair_terms` for particles i and j of the packed array X."""
    return pair_terms(
        X[XR, i], X[XR, j], X[XH, i], X[XH, j], X[XU, i], X[XU, j], X[XW, i], X[XW, j], X[XC, i], X[XC, j],
        X[XRHO, i], X[XRHO, j], X[XA, i], X[XA, j], X[XRNU, j], X[XMU, j], X[XM, j], axis_i, j == i,
        nu, kind, alpha, beta, eta, v_i,
    )


@njit(cache=True, error_model="numpy", inline="always")
def _classical_offset(X, Q, first, lo, hi, k, nu, kind, alpha, beta, eta, xsph_on, planar):
    """Add the terms of the neighbours i + k to the rows of the real particles i = lo..hi-1.

    ``planar`` and ``xsph_on`` are literals at the call: the compiler drops
    the divisions by r^nu = 1 (which changes no bit) and the XSPH terms.
    """
    i0 = uint64(lo)
    j0 = uint64(lo + k)
    o0 = uint64(lo - first)
    for t in range(uint64(hi - lo)):
        i = i0 + t
        j = j0 + t
        o = o0 + t
        near, t_rho, t_u, t_e, t_x, v = pair_terms(
            X[XR, i], X[XR, j], X[XH, i], X[XH, j], X[XU, i], X[XU, j], X[XW, i], X[XW, j], X[XC, i], X[XC, j],
            X[XRHO, i], X[XRHO, j], X[XA, i], X[XA, j], 1.0 if planar else X[XRNU, j], X[XMU, j], X[XM, j], False,
            False, 0 if planar else nu, kind, alpha, beta, eta, Q[QV, o],
        )
        Q[QRHO, o] += t_rho if near else 0.0
        Q[QU, o] += t_u if near else 0.0
        Q[QE, o] += t_e if near else 0.0
        if xsph_on:
            Q[QX, o] += t_x if near else 0.0
        Q[QV, o] = v


@njit(cache=True, error_model="numpy")
def _classical_block(X, Q, spans, first, a, b, k_max, nu, kind, alpha, beta, eta, xsph_on):
    """Classical rates of the real particles a..b-1, offset-major (see the module docstring).

    Writes Q[QRHO..QV, i - first]; every row gets the terms of its
    neighbours in ascending order, as in the plain loop.  ``spans[0, k + k_max]``
    .. ``spans[1, k + k_max]`` are the i that interact with i + k.
    """
    for i in range(a, b):
        o = i - first
        Q[QRHO, o] = 0.0
        Q[QU, o] = 0.0
        Q[QE, o] = 0.0
        Q[QX, o] = 0.0
        Q[QV, o] = X[XC, i] * (1.0 + 1.2 * alpha)
    for k in range(-k_max, k_max + 1):
        lo = spans[0, k + k_max]
        hi = spans[1, k + k_max]
        if k == 0 or hi <= lo:
            continue
        # literal flags: the compiler drops the divisions by r^nu = 1 and the unused XSPH terms
        if nu == 0 and xsph_on:
            _classical_offset(X, Q, first, lo, hi, k, 0, kind, alpha, beta, eta, True, True)
        elif nu == 0:
            _classical_offset(X, Q, first, lo, hi, k, 0, kind, alpha, beta, eta, False, True)
        elif xsph_on:
            _classical_offset(X, Q, first, lo, hi, k, nu, kind, alpha, beta, eta, True, False)
        else:
            _classical_offset(X, Q, first, lo, hi, k, nu, kind, alpha, beta, eta, False, False)


@njit(cache=True, error_model="numpy", inline="always")
def _averaged_offset(X, Q, first, lo, hi, k, alpha, beta, eta, xsph_on, same):
    """Like :func:`_classical_offset` for the sphere's averaged-kernel pairs (cubic spline).

    ``same`` (a literal): k = 0, the self pair of each shell.
    """
    i0 = uint64(lo)
    j0 = uint64(lo + k)
    o0 = uint64(lo - first)
    for t in range(uint64(hi - lo)):
        i = i0 + t
        j = j0 + t
        o = o0 + t
        near, t_rho, t_u, t_e, t_x, v = pair_terms(
            X[XR, i], X[XR, j], X[XH, i], X[XH, j], X[XU, i], X[XU, j], X[XW, i], X[XW, j], X[XC, i], X[XC, j],
            X[XRHO, i], X[XRHO, j], X[XA, i], X[XA, j], X[XRNU, j], X[XMU, j], X[XM, j], True, same,
            2, 0, alpha, beta, eta, Q[QV, o],
        )
        Q[QRHO, o] += t_rho if near else 0.0
        Q[QU, o] += t_u if near else 0.0
        Q[QE, o] += t_e if near else 0.0
        if xsph_on and not same:
            Q[QX, o] += t_x if near else 0.0
        Q[QV, o] = v


@njit(cache=True, error_model="numpy")
def _averaged_block(X, Q, spans, first, a, b, k_max, alpha, beta, eta, xsph_on):
    """Rates of the real particles a..b-1 with the sphere's averaged kernel (cubic), offset-major."""
    for i in range(a, b):
        o = i - first
        Q[QRHO, o] = 0.0
        Q[QU, o] = 0.0
        Q[QE, o] = 0.0
        Q[QX, o] = 0.0
        Q[QV, o] = X[XC, i] * (1.0 + 1.2 * alpha)
    for k in range(-k_max, k_max + 1):
        lo = spans[0, k + k_max]
        hi = spans[1, k + k_max]
        if hi <= lo:
            continue
        if k == 0:  # (literal flags, as in _classical_block)
            _averaged_offset(X, Q, first, lo, hi, k, alpha, beta, eta, False, True)
        elif xsph_on:
            _averaged_offset(X, Q, first, lo, hi, k, alpha, beta, eta, True, False)
        else:
            _averaged_offset(X, Q, first, lo, hi, k, alpha, beta, eta, False, False)


@njit(cache=True, error_model="numpy")
def _averaged_density_block(X, rho, spans, first, a, b, k_max):
    """rho_i = sum_j m_j K(r_i, r_j; h_ij) with the sphere's averaged kernel (cubic), offset-major."""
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
            o = o0 + t
            d = X[XR, i] - X[XR, j]
            hij = 0.5 * (X[XH, i] + X[XH, j])
            term = X[XM, j] * shell_cubic(X[XR, i], X[XR, j], hij)[0]
            rho[o] += term if not (abs(d) >= 2.0 * hij) else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def _near(X, i, j):
    """The pair test of the loops: |r_i - r_j| < 2 h_ij."""
    return not (abs(X[XR, i] - X[XR, j]) >= 2.0 * (0.5 * (X[XH, i] + X[XH, j])))


@njit(cache=True, error_model="numpy")
def _spans(X, reach, a, b, k_max, nx, spans):
    """For each offset k in -k_max..k_max, the range of i in a..b-1 that interact with i + k.

    spans[0, k + k_max] is the first such i, spans[1, k + k_max] one past the
    last (equal if there is none).  Outside that range every term is an
    exact zero, so leaving it out changes no sum.  Offsets up to
    SCAN_OFFSETS are found by scanning in from both ends of the block; larger
    ones only from the few particles whose reach is that large (if i and
    i + k interact, one of them reaches |k|).
    """
    k0 = min(k_max, SCAN_OFFSETS)
    for k in range(-k_max, k_max + 1):
        spans[0, k + k_max] = a
        spans[1, k + k_max] = a
    for k in range(-k0, k0 + 1):
        lo = max(a, -k)
        hi = min(b, nx - k)
        first = lo
        while first < hi and not _near(X, first, first + k):
            first += 1
        last = hi
        while last > first and not _near(X, last - 1, last - 1 + k):
            last -= 1
        spans[0, k + k_max] = first
        spans[1, k + k_max] = last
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
        spans[0, k + k_max] = first
        spans[1, k + k_max] = max(first, last)


@njit(cache=True, error_model="numpy")
def _rates_row(X, Q, nx, first, last, i, k_max, axis_i, nu, kind, alpha, beta, eta, xsph_on):
    """Rates of one real particle by the plain gather loop over j = i - k_max .. i + k_max."""
    o = i - first
    s_rho = 0.0
    s_u = 0.0
    s_e = 0.0
    s_x = 0.0
    v = X[XC, i] * (1.0 + 1.2 * alpha)
    for j in range(max(0, i - k_max), min(nx, i + k_max + 1)):
        if (j == i and not axis_i) or not _near(X, i, j):
            continue
        near, t_rho, t_u, t_e, t_x, v = pair_of(X, i, j, axis_i, nu, kind, alpha, beta, eta, v)
        s_rho += t_rho
        s_u += t_u
        s_e += t_e
        if xsph_on and j != i:
            s_x += t_x
    Q[QRHO, o] = s_rho
    Q[QU, o] = s_u
    Q[QE, o] = s_e
    Q[QX, o] = s_x
    Q[QV, o] = v


@njit(cache=True, error_model="numpy")
def _ghost_power(X, Q, nx, first, last, i, k_max, axis_i, nu, kind, alpha, beta, eta):
    """m_i (u_i du_i + de_i) due to the ghosts beyond each end, for real particle i."""
    gl_u = 0.0
    gl_e = 0.0
    gr_u = 0.0
    gr_e = 0.0
    v = 0.0
    for j in range(max(0, i - k_max), min(nx, i + k_max + 1)):
        if first <= j < last or not _near(X, i, j):
            continue
        near, t_rho, t_u, t_e, t_x, v = pair_of(X, i, j, axis_i, nu, kind, alpha, beta, eta, v)
        if j < first:
            gl_u += t_u
            gl_e += t_e
        else:
            gr_u += t_u
            gr_e += t_e
    ui = X[XU, i]
    mi = X[XM, i]
    o = i - first
    Q[QPL, o] = mi * (ui * gl_u + gl_e)
    Q[QPR, o] = mi * (ui * gr_u + gr_e)


@njit(cache=True, error_model="numpy")
def _classical_density_block(X, rho, spans, first, a, b, k_max, kind):
    """rho_i = sum_j mu_j W(r_i - r_j; h_ij) for the real particles a..b-1, offset-major."""
    for i in range(a, b):
        rho[i - first] = 0.0
    sigma = _SIGMA[kind, 0]
    for k in range(-k_max, k_max + 1):
        lo = spans[0, k + k_max]
        hi = spans[1, k + k_max]
        i0 = uint64(lo)
        j0 = uint64(lo + k)
        o0 = uint64(lo - first)
        for t in range(uint64(max(hi - lo, 0))):
            i = i0 + t
            j = j0 + t
            o = o0 + t
            d = X[XR, i] - X[XR, j]
            hij = 0.5 * (X[XH, i] + X[XH, j])
            f, df = shape_pair(kind, abs(d) / hij)
            term = X[XMU, j] * (sigma * f / hij)
            rho[o] += term if not (abs(d) >= 2.0 * hij) else 0.0


@njit(cache=True, error_model="numpy")
def _density_row(X, nx, i, k_max, axis_i, nu, kind):
    """Summation density of one particle by the plain gather loop (summation_density)."""
    ri = X[XR, i]
    s = 0.0
    for j in range(max(0, i - k_max), min(nx, i + k_max + 1)):
        d = ri - X[XR, j]
        hij = 0.5 * (X[XH, i] + X[XH, j])
        if abs(d) >= 2.0 * hij:
            continue
        if axis_i:
            s += X[XM, j] * averaged_kernel(nu, kind, ri, X[XR, j], hij)[0]
        else:
            s += X[XM, j] / X[XR, j] ** nu * w1(kind, d, hij)
    return s


# -- the stages of a step, per block ---------------------------------------------------


@njit(cache=True, error_model="numpy")
def _kick_drift(integrator, dt, S0, Q0, S1, H, lo, hi):
    """The update before the rate evaluation, for particles lo..hi-1.

    Leapfrog (kick-drift-kick): H holds u and e after the half kick, S1 the
    drifted positions and the predicted u, e; Euler: S1 is the new state.
    (rho is not updated: with summation density its rate is zero and the
    evaluation sets it; m is constant and both buffers hold it.)
    """
    half = 0.5 * dt
    if integrator == LEAPFROG:
        for i in range(lo, hi):
            u_half = S0[SU, i] + half * Q0[QU, i]
            e_half = S0[SE, i] + half * Q0[QE, i]
            H[0, i] = u_half
            H[1, i] = e_half
            S1[SR, i] = S0[SR, i] + dt * (u_half + Q0[QX, i])
            S1[SU, i] = u_half + half * Q0[QU, i]
            S1[SE, i] = e_half + half * Q0[QE, i]
    else:
        for i in range(lo, hi):
            u = S0[SU, i] + dt * Q0[QU, i]
            S1[SU, i] = u
            S1[SE, i] = S0[SE, i] + dt * Q0[QE, i]
            S1[SR, i] = S0[SR, i] + dt * (u + Q0[QX, i])


@njit(cache=True, error_model="numpy")
def _spacing_h(r, h, hf2, first_gap, last_gap, lo, hi):
    """h_i = h_factor * 2 a b / (a + b) with a, b the distances to the two neighbours (SPHScheme)."""
    n = r.size
    a = max(lo, 1)
    b = min(hi, n - 1)
    for i in range(a, b):
        before = r[i] - r[i - 1]
        after = r[i + 1] - r[i]
        h[i] = hf2 * before * after / (before + after)
    if lo == 0:
        after = r[1] - r[0]
        h[0] = hf2 * first_gap * after / (first_gap + after)
    if hi == n:
        before = r[n - 1] - r[n - 2]
        h[n - 1] = hf2 * before * last_gap / (before + last_gap)


@njit(cache=True, error_model="numpy")
def _fill_geometry(X, S, n_left, nu, lo, hi):
    """Copy r, h, m of the real particles lo..hi-1 into X, with r^nu and m / r^nu."""
    for i in range(lo, hi):
        x = n_left + i
        r = S[SR, i]
        rnu = pow_nu(r, nu)
        X[XR, x] = r
        X[XH, x] = S[SH, i]
        X[XM, x] = S[SM, i]
        X[XRNU, x] = rnu
        X[XMU, x] = S[SM, i] / rnu


@njit(cache=True, error_model="numpy")
def _fill_fields(X, S, n_left, lo, hi):
    """Copy u, rho, p, c of the real particles lo..hi-1 into X, with p / rho^2 and r^nu u."""
    for i in range(lo, hi):
        x = n_left + i
        u = S[SU, i]
        rho = S[SRHO, i]
        p = S[SP, i]
        X[XU, x] = u
        X[XRHO, x] = rho
        X[XP, x] = p
        X[XC, x] = S[SC, i]
        X[XA, x] = p / (rho * rho)
        X[XW, x] = X[XRNU, x] * u


@njit(cache=True, error_model="numpy")
def _fill_ghosts(X, S, nu, n, n_left, n_right, left_kind, x_left, u_left, right_kind, x_right, u_right):
    """The ghosts of ghosts.with_ghosts, in X, with their derived rows."""
    r = S[SR]
    u = S[SU]
    rho = S[SRHO]
    p = S[SP]
    c = S[SC]
    h = S[SH]
    m = S[SM]
    er = X[XR]
    eu = X[XU]
    erho = X[XRHO]
    ep = X[XP]
    ec = X[XC]
    eh = X[XH]
    em = X[XM]
    for g in range(n_left):
        _mirror(nu, r, u, rho, p, c, h, m, n_left - 1 - g, x_left, u_left, g, er, eu, erho, ep, ec, eh, em)
    for g in range(n_right):
        _mirror(nu, r, u, rho, p, c, h, m, n - 1 - g, x_right, u_right, n_left + n + g, er, eu, erho, ep, ec, eh, em)
    for g in range(n_left + n_right):
        x = g if g < n_left else n + g
        rnu = X[XR, x] ** nu
        X[XRNU, x] = rnu
        X[XMU, x] = X[XM, x] / rnu
        X[XA, x] = X[XP, x] / (X[XRHO, x] * X[XRHO, x])
        X[XW, x] = rnu * X[XU, x]


@njit(cache=True, error_model="numpy")
def _wall_reach(r, h, x_wall, from_left, lo, hi):
    """max (h_i - d_i) over particles lo..hi-1, d the distance to the wall (ghosts._reach)."""
    best = -np.inf
    for i in range(lo, hi):
        d = r[i] - x_wall if from_left else x_wall - r[i]
        best = max(best, h[i] - d)
    return best


@njit(cache=True, error_model="numpy")
def _wall_needed(r, h, x_wall, from_left, reach, lo, hi):
    """The ghosts that particles lo..hi-1 call for, counted from the wall (ghosts._needed)."""
    n = r.size
    count = 0
    for i in range(lo, hi):
        d = r[i] - x_wall if from_left else x_wall - r[i]
        if d - h[i] < reach:
            count = max(count, i + 1 if from_left else n - i)
    return count


@njit(cache=True, error_model="numpy")
def _own_reach_within(X, reach, lo, hi, rlo, rhi, nx):
    """reach[x] for x in lo..hi-1: the largest index distance to a particle within 2 h_x of x,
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
def _own_reach(X, reach, lo, hi, nx):
    """reach[x] for x in lo..hi-1 over all of X; returns the largest of them."""
    return _own_reach_within(X, reach, lo, hi, 0, nx, nx)[0]


@njit(cache=True, error_model="numpy")
def _block_offsets(reach, lo, hi, g, nx):
    """The offsets block lo..hi-1 (extended indices) may need: the largest reach within g of it."""
    k = 0
    for x in range(max(0, lo - g), min(nx, hi + g)):
        k = max(k, reach[x])
    return k


@njit(cache=True, error_model="numpy")
def _block_density(X, S1, spans, nx, n_left, n, a, b, k_max, nu, kind, formulation, axis_factor, vector):
    """Summation density of the real particles a..b-1 (real indices) into S1[SRHO]."""
    first = n_left
    rho = S1[SRHO]
    if vector and nu == 2 and kind == 0 and formulation == OMANG:
        _averaged_density_block(X, rho, spans, first, first + a, first + b, k_max)
        return
    if vector and not (nu > 0 and formulation == OMANG):
        _classical_density_block(X, rho, spans, first, first + a, first + b, k_max, kind)
        if nu == 0:
            return
        for i in range(first + a, first + b):
            if near_axis(nu, formulation, X[XR, i], X[XH, i], axis_factor):
                rho[i - first] = _density_row(X, nx, i, k_max, True, nu, kind)
        return
    for i in range(first + a, first + b):
        axis_i = near_axis(nu, formulation, X[XR, i], X[XH, i], axis_factor)
        rho[i - first] = _density_row(X, nx, i, k_max, axis_i, nu, kind)


@njit(cache=True, error_model="numpy")
def _block_rates(X, Q, spans, nx, n_left, n, a, b, k_max, nu, kind, formulation, alpha, beta, eta, axis_factor, xsph,
                 uses_energy, vector):
    """Rates of the real particles a..b-1 into Q; returns their ghost power (left, right)."""
    first = n_left
    last = n_left + n
    xsph_on = xsph != 0.0
    classical = vector and not (nu > 0 and formulation == OMANG)
    averaged = vector and nu == 2 and kind == 0 and formulation == OMANG
    if classical:
        _classical_block(X, Q, spans, first, first + a, first + b, k_max, nu, kind, alpha, beta, eta, xsph_on)
    elif averaged:
        _averaged_block(X, Q, spans, first, first + a, first + b, k_max, alpha, beta, eta, xsph_on)
    if (nu > 0 or not classical) and not averaged:
        for i in range(first + a, first + b):
            axis_i = near_axis(nu, formulation, X[XR, i], X[XH, i], axis_factor)
            if axis_i or not classical:
                _rates_row(X, Q, nx, first, last, i, k_max, axis_i, nu, kind, alpha, beta, eta, xsph_on)
    for o in range(a, b):
        Q[QX, o] = xsph * Q[QX, o]
        Q[QPL, o] = 0.0
        Q[QPR, o] = 0.0
    if not uses_energy:
        for o in range(a, b):
            Q[QE, o] = 0.0
    # the particles that can see a ghost (within k_max of an end)
    power_left = 0.0
    power_right = 0.0
    for i in range(first + a, first + b):
        if i < first + k_max or i >= last - k_max:
            _ghost_power(X, Q, nx, first, last, i, k_max, near_axis(nu, formulation, X[XR, i], X[XH, i], axis_factor),
                         nu, kind, alpha, beta, eta)
            power_left += Q[QPL, i - first]
            power_right += Q[QPR, i - first]
    return power_left, power_right


@njit(cache=True, error_model="numpy")
def _block_spans(spans_buf, blk, X, reach, a, b, k_max, nx):
    """The spans of block blk (extended indices a..b-1), in spans_buf[blk] if they fit, else in a new array."""
    if 2 * k_max + 1 <= spans_buf.shape[2]:
        spans = spans_buf[blk]
    else:
        spans = np.empty((2, 2 * k_max + 1), dtype=np.int64)
    _spans(X, reach, a, b, k_max, nx, spans)
    return spans


@njit(cache=True, error_model="numpy")
def _block_finish(integrator, dt, S1, Q1, H, T, eos_code, eos_params, uses_energy, courant, force_factor, lo, hi,
                  dtb, ib, flags, blk):
    """Closing kick and EOS (leapfrog), the time-step limits and the checks of particles lo..hi-1."""
    half = 0.5 * dt
    if integrator == LEAPFROG:
        for i in range(lo, hi):
            S1[SU, i] = H[0, i] + half * Q1[QU, i]
            S1[SE, i] = H[1, i] + half * Q1[QE, i]
        _eos(eos_code, eos_params, uses_energy, S1, lo, hi)
    # the limits of SPHScheme.time_step, nan -> inf
    _limits(S1, Q1, T, courant, force_factor, lo, hi)
    for row in range(3):
        best = _minimum(T[row], lo, hi)
        at = lo
        while at < hi - 1 and not (T[row, at] == best):
            at += 1
        dtb[row, blk] = best
        ib[row, blk] = at
    # the cheap checks; Simulation._check finds and reports what failed
    not_finite = False
    not_positive = False
    negative = False
    for i in range(lo, hi):
        total = S1[SR, i] + S1[SU, i] + S1[SRHO, i] + S1[SE, i] + S1[SP, i]
        not_finite |= not (total - total == 0.0)  # nan unless all five are finite (overflow: a false alarm)
        not_positive |= not (S1[SRHO, i] > 0.0)
        negative |= S1[SE, i] < 0.0
    n = S1.shape[1]
    unordered = False
    for i in range(lo, min(hi, n - 1)):
        unordered |= not (S1[SR, i + 1] - S1[SR, i] > 0.0)
    flags[blk] = (NOT_FINITE * not_finite + NOT_POSITIVE * not_positive
                  + NEGATIVE_ENERGY * (negative and uses_energy) + NOT_ORDERED * unordered)


@njit(cache=True, error_model="numpy")
def _eos(eos_code, eos_params, uses_energy, S, lo, hi):
    """P and c of particles lo..hi-1 (SPHScheme.refresh: E = P / rho = c^2 where P does not depend on E)."""
    eos_fill(eos_code, eos_params, S[SRHO, lo:hi], S[SE, lo:hi], S[SP, lo:hi], S[SC, lo:hi])
    if not uses_energy:
        for i in range(lo, hi):
            S[SE, i] = S[SC, i] * S[SC, i]


@njit(cache=True, error_model="numpy")
def _limits(S, Q, T, courant, force_factor, lo, hi):
    """T[0..2, i]: the signal-speed, acceleration and compression limits of SPHScheme.time_step (nan -> inf).

    (Separate loops: each is SIMD code, one would not be.)
    """
    for i in range(lo, hi):
        sig = courant * S[SH, i] / Q[QV, i]
        T[0, i] = sig if sig == sig else np.inf
    for i in range(lo, hi):
        acc = force_factor * math.sqrt(S[SH, i] / abs(Q[QU, i]))
        T[1, i] = acc if acc == acc else np.inf
    for i in range(lo, hi):
        comp = courant * S[SRHO, i] / abs(Q[QRHO, i])
        T[2, i] = comp if comp == comp else np.inf


@njit(cache=True, error_model="numpy")
def _minimum(x, lo, hi):
    """min(x[lo:hi]) (inf if empty), with eight independent partial minima."""
    m0 = m1 = m2 = m3 = m4 = m5 = m6 = m7 = np.inf
    i = lo
    while i + 8 <= hi:
        m0 = min(m0, x[i])
        m1 = min(m1, x[i + 1])
        m2 = min(m2, x[i + 2])
        m3 = min(m3, x[i + 3])
        m4 = min(m4, x[i + 4])
        m5 = min(m5, x[i + 5])
        m6 = min(m6, x[i + 6])
        m7 = min(m7, x[i + 7])
        i += 8
    while i < hi:
        m0 = min(m0, x[i])
        i += 1
    return min(min(min(m0, m1), min(m2, m3)), min(min(m4, m5), min(m6, m7)))


def _fused_step(integrator, dt, S0, Q0, S1, Q1, H, T, X, reach, kb, spans_buf, dtb, ib, flags, out,
                nu, kind, formulation, vector, hf2, alpha, beta, eta, axis_factor, xsph, uses_energy,
                left_kind, left_centre, x_left, u_left, right_kind, x_right, u_right,
                eos_code, eos_params, courant, force_factor):
    """One step of the scheme from state S0 with rates Q0 to S1, Q1 (see the module docstring).

    Parameters are those of SPHScheme and its boundaries at the new time t + dt
    (``left_centre``: the left end is the symmetry centre).  ``out`` receives
    [dt limited by the signal speed, its particle, dt by the acceleration,
    its particle, power left, power right, ghosts left, ghosts right].
    Returns OK, GROW (X too small; ``out[6:8]`` say how many ghosts are needed),
    WALL_TOO_CLOSE or SUSPECT (some check failed).
    """
    n = S0.shape[1]
    nb = (n + BLOCK - 1) // BLOCK
    # 1. kick and drift
    for blk in prange(nb):
        _kick_drift(integrator, dt, S0, Q0, S1, H, blk * BLOCK, min(n, (blk + 1) * BLOCK))
    r = S1[SR]
    if left_centre and r[0] < 0.0:  # SPHScheme.through_centre: the shell at -r is the shell at r
        for i in range(n):
            if r[i] < 0.0:
                r[i] = -r[i]
                S1[SU, i] = -S1[SU, i]
                if integrator == LEAPFROG:
                    H[0, i] = -H[0, i]
    # 2. smoothing length, ghosts, reach
    first_gap = 2.0 * (r[0] - x_left) if left_kind == MIRROR else r[1] - r[0]
    last_gap = 2.0 * (x_right - r[n - 1]) if right_kind == MIRROR else r[n - 1] - r[n - 2]
    for blk in prange(nb):
        _spacing_h(r, S1[SH], hf2, first_gap, last_gap, blk * BLOCK, min(n, (blk + 1) * BLOCK))
    h = S1[SH]
    # how many ghosts each wall needs (ghosts.with_ghosts), per block
    for blk in prange(nb):
        lo = blk * BLOCK
        hi = min(n, (blk + 1) * BLOCK)
        dtb[0, blk] = _wall_reach(r, h, x_left, True, lo, hi)
        dtb[1, blk] = _wall_reach(r, h, x_right, False, lo, hi)
    reach_left = -np.inf
    reach_right = -np.inf
    for blk in range(nb):
        reach_left = max(reach_left, dtb[0, blk])
        reach_right = max(reach_right, dtb[1, blk])
    for blk in prange(nb):
        lo = blk * BLOCK
        hi = min(n, (blk + 1) * BLOCK)
        ib[0, blk] = _wall_needed(r, h, x_left, True, reach_left, lo, hi) if left_kind == MIRROR else 0
        ib[1, blk] = _wall_needed(r, h, x_right, False, reach_right, lo, hi) if right_kind == MIRROR else 0
    n_left = 0
    n_right = 0
    for blk in range(nb):
        n_left = max(n_left, ib[0, blk])
        n_right = max(n_right, ib[1, blk])
    n_left = min(n_left, n)
    n_right = min(n_right, n)
    nx = n_left + n + n_right
    out[6] = n_left
    out[7] = n_right
    if nx > X.shape[1]:
        return GROW
    if nu > 0 and n_left > 0 and 2.0 * x_left - r[n_left - 1] <= 0.0:
        return WALL_TOO_CLOSE
    for blk in prange(nb):
        _fill_geometry(X, S1, n_left, nu, blk * BLOCK, min(n, (blk + 1) * BLOCK))
    _fill_ghosts(X, S1, nu, n, n_left, n_right, left_kind, x_left, u_left, right_kind, x_right, u_right)
    nxb = (nx + BLOCK - 1) // BLOCK
    for blk in prange(nxb):
        kb[BG, blk] = _own_reach(X, reach, blk * BLOCK, min(nx, (blk + 1) * BLOCK), nx)
    g = 0
    for blk in range(nxb):
        g = max(g, kb[BG, blk])
    for blk in prange(nb):
        kb[BK, blk] = _block_offsets(reach, n_left + blk * BLOCK, n_left + min(n, (blk + 1) * BLOCK), g, nx)
    # 3. summation density, EOS, the ghosts' fields
    for blk in prange(nb):
        lo = blk * BLOCK
        hi = min(n, (blk + 1) * BLOCK)
        spans = _block_spans(spans_buf, blk, X, reach, n_left + lo, n_left + hi, kb[BK, blk], nx)
        _block_density(X, S1, spans, nx, n_left, n, lo, hi, kb[BK, blk], nu, kind, formulation, axis_factor, vector)
        _eos(eos_code, eos_params, uses_energy, S1, lo, hi)
        _fill_fields(X, S1, n_left, lo, hi)
    _fill_ghosts(X, S1, nu, n, n_left, n_right, left_kind, x_left, u_left, right_kind, x_right, u_right)
    # 4. rates
    for blk in prange(nb):
        lo = blk * BLOCK
        hi = min(n, (blk + 1) * BLOCK)
        if 2 * kb[BK, blk] + 1 <= spans_buf.shape[2]:
            spans = spans_buf[blk]
        else:
            spans = _block_spans(spans_buf, blk, X, reach, n_left + lo, n_left + hi, kb[BK, blk], nx)
        pl, pr = _block_rates(X, Q1, spans, nx, n_left, n, lo, hi, kb[BK, blk], nu, kind,
                              formulation, alpha, beta, eta, axis_factor, xsph, uses_energy, vector)
        dtb[3, blk] = pl
        dtb[4, blk] = pr
    # 5. closing kick, EOS, time step, checks
    for blk in prange(nb):
        _block_finish(integrator, dt, S1, Q1, H, T, eos_code, eos_params, uses_energy, courant, force_factor,
                      blk * BLOCK, min(n, (blk + 1) * BLOCK), dtb, ib, flags, blk)
    bad = 0
    for row in range(3):
        best = np.inf
        at = 0
        for blk in range(nb):
            if dtb[row, blk] < best:
                best = dtb[row, blk]
                at = ib[row, blk]
        out[8 + 2 * row] = best
        out[9 + 2 * row] = at
    for blk in range(nb):
        bad |= flags[blk]
    power_left = 0.0
    power_right = 0.0
    for blk in range(nb):
        power_left += dtb[3, blk]
        power_right += dtb[4, blk]
    out[4] = power_left
    out[5] = power_right
    return SUSPECT if bad else OK


def _compiled(function, name, parallel, **calls):
    """``function`` compiled with numba under its own name.

    The serial and the threaded variant are the same Python function; numba
    names its cache files after the function's qualified name, so each
    variant gets a copy under a name of its own (else the two would load
    each other's machine code from the cache).  ``calls`` replaces globals
    of the copy (name=compiled function), e.g. the threaded variant of a
    function it calls.
    """
    namespace = dict(function.__globals__, **calls) if calls else function.__globals__
    copy = types.FunctionType(function.__code__, namespace, name, function.__defaults__, function.__closure__)
    copy.__qualname__ = name
    copy.__doc__ = function.__doc__
    copy.__module__ = function.__module__
    return njit(cache=True, error_model="numpy", parallel=parallel)(copy)


fused_step = _compiled(_fused_step, "fused_step", parallel=False)
fused_step_parallel = _compiled(_fused_step, "fused_step_parallel", parallel=True)


@njit(cache=True, error_model="numpy")
def step_limits(S, Q, T, courant, force_factor):
    """The limits of SPHScheme.time_step: [(dt, particle) by signal speed, acceleration, compression]."""
    n = S.shape[1]
    _limits(S, Q, T, courant, force_factor, 0, n)
    out = np.empty(6)
    for row in range(3):
        best = _minimum(T[row], 0, n)
        at = 0
        while at < n - 1 and not (T[row, at] == best):
            at += 1
        out[2 * row] = best
        out[2 * row + 1] = at
    return out
