"""The fused SPH step: one compiled call per time step on preallocated arrays.

:func:`fused_step` does one leapfrog (or Euler) step of the scheme in one
call, tile by tile:

1. kick and drift (leapfrog: the half kick, the drift, the predicted u and
   e; Euler: the paper's update), the reflection at the centre;
2. h from the particle spacing, the ghosts, the reach of every particle;
3. summation density, the EOS, the ghosts' fields;
4. the rates (:mod:`sph1d.sph.tiles`), the work of the ghosts on the gas;
   with the compatible energy update, its two gathers (:mod:`sph1d.sph.compatible`);
5. the closing kick and the EOS (leapfrog), the time-step limits, and
   cheap checks (finite, positive, ordered) whose failure the Python driver
   turns into the usual error message.

It computes exactly what the plain path (the gather loops of
:mod:`sph1d.sph.gather` between the integrators of
:mod:`sph1d.engine.integrators`) computes, operation for operation, so
that both give the same numbers (the tests compare them bit for bit); only
the boundary power is summed in another order.

Tiles and threads: everything that depends on more than one particle is
done per tile of ``TILE`` real particles, each tile writing only its own
entries, so the tiles can run on several threads (``prange``) with the same
results: no atomics, no sums across tiles except the minimum of the time
step and the few terms of the boundary power, taken after the tiles in
order.  :func:`fused_step` compiles the step for a run's loop constants,
serially or on threads: the same function, the same numbers
(:mod:`sph1d.sph.variants`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sph1d.names import INTEGRATORS, SWITCHES
from sph1d.sph.compatible import floor, finish, gathers, ghost_shifts, powers, shifts
from sph1d.sph.eos import eos_rows
from sph1d.sph.ghosts import fill_fields, fill_geometry, fill_ghosts, wall_needed, wall_reach
from sph1d.sph.layout import (
    AT_SIGNAL, CLOSE_LEFT, CLOSE_RIGHT, DT_SIGNAL, GHOSTS_LEFT, GHOSTS_RIGHT, GROW, HE, HU, KICK_LEFT, KICK_RIGHT,
    MIRROR, NOT_ORDERED, NX, OFFSETS_NEEDED, OK, POWER_LEFT, POWER_RIGHT, QE, QEK, QEO, QU, QV, QX, QRHO, SE, SH, SP,
    SC, SM, SR, SRHO, SS, STEP_REPORT, SU, SUSPECT, TACC, TCOMP, TSIG, WALL_TOO_CLOSE, Ends, Scheme,
)
from sph1d.sph.indicator import divergence_and_rate
from sph1d.sph.neighbours import offsets_needed, own_reach, spans
from sph1d.sph.physics import checks, indicated, limits, spacing_h, switched, through_centre
from sph1d.sph.tiles import COMPATIBLE, SPAN_OFFSETS, TILE, kept_kernels, tile_density, tile_rates
from sph1d.sph.variants import ENERGY, NU, specialised

EULER = INTEGRATORS.code("euler")
LEAPFROG = INTEGRATORS.code("leapfrog")
CULLEN_DEHNEN = SWITCHES.code("cullen_dehnen")
STEPPED = (EULER, LEAPFROG)  # the integrators the fused step does

# rows of the per-tile reals and integers
(REACH_LEFT, REACH_RIGHT, MIN_SIG, MIN_ACC, MIN_COMP, TILE_POWER_LEFT, TILE_POWER_RIGHT,
 TILE_CLOSE_LEFT, TILE_CLOSE_RIGHT, TILE_KICK_LEFT, TILE_KICK_RIGHT) = range(11)
NEED_LEFT, NEED_RIGHT, AT_SIG, AT_ACC, AT_COMP, OFFSETS, X_REACH, FLAGS = range(8)


class FusedWork(NamedTuple):
    """The scratch arrays of the fused step, allocated once per run (:func:`fused_work`)."""

    H: np.ndarray  # (2, n): u and e after the opening kick
    T: np.ndarray  # (3, n): the time-step limits of each particle
    X: np.ndarray  # (NX, n + room for ghosts): packed and ghost-extended
    reach: np.ndarray  # (width of X,) int: index distance to the farthest particle within 2h
    spans: np.ndarray  # (tiles, 2, 2 SPAN_OFFSETS + 1) int: each offset's span, kept from density to rates
    tiles: np.ndarray  # (11, tiles of X): per tile the wall reaches, the minima of the limits, the powers
    tile_ints: np.ndarray  # (8, tiles of X) int: ghosts needed, the particles of the minima, offsets, flags
    report: np.ndarray  # (STEP_REPORT,): what the step reports (slots of sph.layout)
    C: np.ndarray  # (2 K + 1, n): the compatible update's c_ij at offsets -K..K ((1, 0) without it)
    D: np.ndarray  # (2, width of X): the compatible update's velocity shift and acceleration
    K: np.ndarray  # (3, KEPT_OFFSETS + 1, width of X): the sphere's averaged kernels, kept from density to rates


def fused_work(n: int, ghosts: int, offsets: int = -1, kernels: bool = False) -> FusedWork:
    """Scratch arrays for n particles with room for ``ghosts`` ghosts at each end and, with the compatible
    energy update, for the c_ij of ``offsets`` neighbours on each side (-1: without it); with ``kernels``
    (:func:`sph1d.sph.tiles.keeps_kernels`), room for the averaged kernels of the pairs."""
    width = n + 2 * ghosts
    tiles = width // TILE + 2
    keep = offsets >= 0
    return FusedWork(
        H=np.zeros((2, n)), T=np.zeros((3, n)), X=np.zeros((NX, width)), reach=np.zeros(width, dtype=np.int64),
        spans=np.zeros((n // TILE + 1, 2, 2 * SPAN_OFFSETS + 1), dtype=np.int64),
        tiles=np.zeros((11, tiles)), tile_ints=np.zeros((8, tiles), dtype=np.int64), report=np.zeros(STEP_REPORT),
        C=np.zeros((2 * offsets + 1, n) if keep else (1, 0)), D=np.zeros((2, width if keep else 0)),
        K=kept_kernels(width, kernels),
    )


# -- the stages of a step, per tile -------------------------------------------------------


@njit(cache=True, error_model="numpy")
def kick_drift(P, dt, S0, Q0, S1, H, lo, hi):
    """The update before the rate evaluation, for particles lo..hi-1.

    Leapfrog (kick-drift-kick): H holds u and e after the half kick, S1 the
    drifted positions and the predicted u, e; Euler: S1 is the new state.
    Both: S1's viscosity switch is that at the step's end.
    (rho is not updated: with summation density its rate is zero and the
    evaluation sets it; m is constant and both buffers hold it.)
    """
    half = 0.5 * dt
    if ENERGY == COMPATIBLE:  # de of the opening kick at its centred velocities (sph.compatible)
        shift = 0.25 * dt if P.integrator == LEAPFROG else half
        for i in range(lo, hi):
            de = Q0[QEO, i] + shift * Q0[QEK, i]
            u = S0[SU, i] + (half if P.integrator == LEAPFROG else dt) * Q0[QU, i]
            if P.integrator == LEAPFROG:
                e_half = floor(S0[SE, i] + half * de, u)
                H[HU, i] = u
                H[HE, i] = e_half
                S1[SR, i] = S0[SR, i] + dt * (u + Q0[QX, i])
                S1[SU, i] = u + half * Q0[QU, i]
                S1[SE, i] = floor(e_half + half * de, u)
            else:
                S1[SU, i] = u
                S1[SE, i] = floor(S0[SE, i] + dt * de, u)
                S1[SR, i] = S0[SR, i] + dt * (u + Q0[QX, i])
    elif P.integrator == LEAPFROG:
        for i in range(lo, hi):
            u_half = S0[SU, i] + half * Q0[QU, i]
            e_half = S0[SE, i] + half * Q0[QE, i]
            H[HU, i] = u_half
            H[HE, i] = e_half
            S1[SR, i] = S0[SR, i] + dt * (u_half + Q0[QX, i])
            S1[SU, i] = u_half + half * Q0[QU, i]
            S1[SE, i] = e_half + half * Q0[QE, i]
    elif P.integrator == EULER:
        for i in range(lo, hi):
            u = S0[SU, i] + dt * Q0[QU, i]
            S1[SU, i] = u
            S1[SE, i] = S0[SE, i] + dt * Q0[QE, i]
            S1[SR, i] = S0[SR, i] + dt * (u + Q0[QX, i])
    else:
        for i in range(lo, hi):
            S1[SR, i] = np.nan
    switch_step(P, dt, S0, Q0, S1[SS], lo, hi)


@njit(cache=True, error_model="numpy")
def switch_step(P, dt, S0, Q0, s, lo, hi):
    """The viscosity switch after the step dt into s[lo:hi], from the state S0 and rates Q0 at its start
    (physics.switched or, with sph.switch = cullen_dehnen, physics.indicated; s = S0's where there is no
    switch)."""
    if P.switch_floor < 1.0 and P.switch == CULLEN_DEHNEN:
        for i in range(lo, hi):
            div, rate = divergence_and_rate(S0, Q0, i, P.nu)
            s[i] = indicated(P, S0[SS, i], div, rate, S0[SH, i], S0[SC, i], dt)
    elif P.switch_floor < 1.0:
        for i in range(lo, hi):
            s[i] = switched(P, S0[SS, i], Q0[QRHO, i], S0[SRHO, i], S0[SH, i], S0[SC, i], dt)
    else:
        for i in range(lo, hi):
            s[i] = S0[SS, i]


@njit(cache=True, error_model="numpy")
def spacing_lengths(P, r, h, first_gap, last_gap, lo, hi):
    """h of particles lo..hi-1 from the spacing (physics.spacing_h); the gaps beyond the two ends given."""
    n = r.size
    for i in range(max(lo, 1), min(hi, n - 1)):
        h[i] = spacing_h(P, r[i] - r[i - 1], r[i + 1] - r[i])
    if lo == 0:
        h[0] = spacing_h(P, first_gap, r[1] - r[0])
    if hi == n:
        h[n - 1] = spacing_h(P, r[n - 1] - r[n - 2], last_gap)


@njit(cache=True, error_model="numpy", inline="always")
def end_gaps(P, r, ends):
    """The spacing beyond the first and the last particle: twice the distance to a wall, else the last gap."""
    n = r.size
    first_gap = 2.0 * (r[0] - ends.x_left) if P.left == MIRROR else r[1] - r[0]
    last_gap = 2.0 * (ends.x_right - r[n - 1]) if P.right == MIRROR else r[n - 1] - r[n - 2]
    return first_gap, last_gap


@njit(cache=True, error_model="numpy")
def time_step_limits(P, S, Q, T, lo, hi):
    """T[TSIG, TACC, TCOMP, i] for particles lo..hi-1 (physics.limits); one loop per limit: each is SIMD code."""
    for i in range(lo, hi):
        T[TSIG, i] = limits(P, S[SH, i], Q[QV, i], Q[QU, i], S[SRHO, i], Q[QRHO, i])[0]
    for i in range(lo, hi):
        T[TACC, i] = limits(P, S[SH, i], Q[QV, i], Q[QU, i], S[SRHO, i], Q[QRHO, i])[1]
    for i in range(lo, hi):
        T[TCOMP, i] = limits(P, S[SH, i], Q[QV, i], Q[QU, i], S[SRHO, i], Q[QRHO, i])[2]


@njit(cache=True, error_model="numpy")
def minimum(x, lo, hi):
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


@njit(cache=True, error_model="numpy")
def first_minimum(x, lo, hi):
    """(min(x[lo:hi]), the first index where it is) (lo if x is empty or all nan)."""
    best = minimum(x, lo, hi)
    at = lo
    while at < hi - 1 and not (x[at] == best):
        at += 1
    return best, at


@njit(cache=True, error_model="numpy")
def _finish(P, eos_params, dt, S1, Q1, W, t, n_left, nx):
    """Closing kick and EOS (leapfrog), the time-step limits and the checks of the particles of tile t.

    The compatible energy update: its closing kick and next opening rates (sph.compatible) and the
    ghosts' powers of the tile (W.C, W.D: the c_ij and the shifts, columns n_left + i of X's nx).
    """
    H, T, tiles, tile_ints, C, D = W.H, W.T, W.tiles, W.tile_ints, W.C, W.D
    n = S1.shape[1]
    lo = t * TILE
    hi = min(n, (t + 1) * TILE)
    half = 0.5 * dt
    leapfrog = P.integrator == LEAPFROG
    if ENERGY == COMPATIBLE:
        finish(Q1, D, H[HE], S1[SE], H[HU], n_left, lo, hi, dt, leapfrog, P.uses_energy)
        (tiles[TILE_CLOSE_LEFT, t], tiles[TILE_CLOSE_RIGHT, t], tiles[TILE_POWER_LEFT, t], tiles[TILE_POWER_RIGHT, t],
         tiles[TILE_KICK_LEFT, t], tiles[TILE_KICK_RIGHT, t]) = powers(
            Q1, C, D, S1[SM], n_left, n, nx, lo, hi, dt, leapfrog)
    if leapfrog:
        for i in range(lo, hi):
            S1[SU, i] = H[HU, i] + half * Q1[QU, i]
        if ENERGY != COMPATIBLE:
            for i in range(lo, hi):
                S1[SE, i] = H[HE, i] + half * Q1[QE, i]
        eos_rows(P, eos_params, S1, lo, hi)
    time_step_limits(P, S1, Q1, T, lo, hi)
    for row in range(3):
        tiles[MIN_SIG + row, t], tile_ints[AT_SIG + row, t] = first_minimum(T[row], lo, hi)
    flags = 0
    for i in range(lo, hi):
        flags |= checks(P, S1[SR, i], S1[SU, i], S1[SRHO, i], S1[SE, i], S1[SP, i])
    for i in range(lo, min(hi, n - 1)):
        flags |= NOT_ORDERED if not (S1[SR, i + 1] - S1[SR, i] > 0.0) else 0
    tile_ints[FLAGS, t] = flags


def _fused_step(S0, Q0, S1, Q1, work, scheme, ends_now, eos_params, dt):
    """One step of the scheme from state S0 with rates Q0 to S1, Q1 (see the module docstring).

    ``work``: the arrays of :class:`FusedWork`, as a plain tuple;
    ``scheme``, ``ends_now``: the :class:`~sph1d.sph.layout.Scheme` and the
    :class:`~sph1d.sph.layout.Ends` (at the new time t + dt), as plain
    tuples; ``eos_params``: the EOS parameters at t + dt.  Writes the
    report (slots of sph.layout).  Returns OK, GROW (X too small; the report
    says how many ghosts are needed), WALL_TOO_CLOSE or SUSPECT (some check
    failed).
    """
    P = Scheme(*scheme)
    ends = Ends(*ends_now)
    W = FusedWork(*work)  # named fields in locals: prange bodies must not write through W (sph.layout)
    H, X, reach, spans_kept = W.H, W.X, W.reach, W.spans
    tiles, tile_ints, report = W.tiles, W.tile_ints, W.report
    C, D = W.C, W.D
    n = S0.shape[1]
    nt = (n + TILE - 1) // TILE
    # 1. kick and drift
    for t in prange(nt):
        kick_drift(P, dt, S0, Q0, S1, H, t * TILE, min(n, (t + 1) * TILE))
    r = S1[SR]
    if P.centre and r[0] < 0.0:
        through_centre(r, S1[SU], H[HU], n)
    # 2. smoothing length, ghosts, reach
    first_gap, last_gap = end_gaps(P, r, ends)
    h = S1[SH]
    for t in prange(nt):
        spacing_lengths(P, r, h, first_gap, last_gap, t * TILE, min(n, (t + 1) * TILE))
    # how many ghosts each wall needs, per tile
    for t in prange(nt):
        lo = t * TILE
        hi = min(n, (t + 1) * TILE)
        tiles[REACH_LEFT, t] = wall_reach(r, h, ends.x_left, True, lo, hi)
        tiles[REACH_RIGHT, t] = wall_reach(r, h, ends.x_right, False, lo, hi)
    reach_left = -np.inf
    reach_right = -np.inf
    for t in range(nt):
        reach_left = max(reach_left, tiles[REACH_LEFT, t])
        reach_right = max(reach_right, tiles[REACH_RIGHT, t])
    for t in prange(nt):
        lo = t * TILE
        hi = min(n, (t + 1) * TILE)
        tile_ints[NEED_LEFT, t] = wall_needed(r, h, ends.x_left, True, reach_left, lo, hi) if P.left == MIRROR else 0
        tile_ints[NEED_RIGHT, t] = wall_needed(r, h, ends.x_right, False, reach_right, lo, hi) if P.right == MIRROR else 0
    n_left = 0
    n_right = 0
    for t in range(nt):
        n_left = max(n_left, tile_ints[NEED_LEFT, t])
        n_right = max(n_right, tile_ints[NEED_RIGHT, t])
    n_left = min(n_left, n)
    n_right = min(n_right, n)
    nx = n_left + n + n_right
    report[GHOSTS_LEFT] = n_left
    report[GHOSTS_RIGHT] = n_right
    if nx > X.shape[1]:
        return GROW
    if NU > 0 and n_left > 0 and 2.0 * ends.x_left - r[n_left - 1] <= 0.0:
        return WALL_TOO_CLOSE
    for t in prange(nt):
        fill_geometry(X, S1, n_left, NU, t * TILE, min(n, (t + 1) * TILE))
    fill_ghosts(X, S1, n_left, n_right, P, ends)
    ntx = (nx + TILE - 1) // TILE
    for t in prange(ntx):
        tile_ints[X_REACH, t] = own_reach(X, reach, t * TILE, min(nx, (t + 1) * TILE), 0, nx, nx)[0]
    g = np.int64(0)  # (a literal 0 here would have offsets_needed compiled for it too, never to run)
    for t in range(ntx):
        g = max(g, tile_ints[X_REACH, t])
    for t in prange(nt):
        tile_ints[OFFSETS, t] = offsets_needed(reach, n_left + t * TILE, n_left + min(n, (t + 1) * TILE), g, 0, nx)
    if ENERGY == COMPATIBLE:  # C must keep every pair's c_ij
        k_most = 0
        for t in range(nt):
            k_most = max(k_most, tile_ints[OFFSETS, t])
        report[OFFSETS_NEEDED] = k_most
        if 2 * k_most + 1 > C.shape[0] or nx > D.shape[1]:
            return GROW
    # 3. summation density, EOS, the ghosts' fields
    for t in prange(nt):
        lo = t * TILE
        hi = min(n, (t + 1) * TILE)
        tile_spans = _tile_spans(spans_kept, t, X, reach, n_left + lo, n_left + hi, tile_ints[OFFSETS, t], nx)
        tile_density(X, S1[SRHO], W.K, tile_spans, nx, n_left, lo, hi, tile_ints[OFFSETS, t], P)
        eos_rows(P, eos_params, S1, lo, hi)
        fill_fields(X, S1, n_left, lo, hi)
    fill_ghosts(X, S1, n_left, n_right, P, ends)
    # 4. rates
    for t in prange(nt):
        lo = t * TILE
        hi = min(n, (t + 1) * TILE)
        k_max = tile_ints[OFFSETS, t]
        if 2 * k_max + 1 <= spans_kept.shape[2]:
            tile_spans = spans_kept[t]
        else:
            tile_spans = _tile_spans(spans_kept, t, X, reach, n_left + lo, n_left + hi, k_max, nx)
        pl, pr = tile_rates(X, Q1, C, W.K, tile_spans, nx, n_left, n_left + n, lo, hi, k_max, P)
        tiles[TILE_POWER_LEFT, t] = pl
        tiles[TILE_POWER_RIGHT, t] = pr
    if ENERGY == COMPATIBLE:  # the two gathers over every pair's c_ij
        for t in prange(nt):
            shifts(D, Q1, H[HU], S1[SU], n_left, t * TILE, min(n, (t + 1) * TILE), dt, P.integrator == LEAPFROG)
        ghost_shifts(D, X, P, n_left, n, nx)
        for t in prange(nt):
            gathers(C, D, Q1, n_left, nx, t * TILE, min(n, (t + 1) * TILE))
    # 5. closing kick, EOS, time step, checks
    for t in prange(nt):
        _finish(P, eos_params, dt, S1, Q1, W, t, n_left, nx)
    for row in range(3):
        best = np.inf
        at = 0
        for t in range(nt):
            if tiles[MIN_SIG + row, t] < best:
                best = tiles[MIN_SIG + row, t]
                at = tile_ints[AT_SIG + row, t]
        report[DT_SIGNAL + 2 * row] = best
        report[AT_SIGNAL + 2 * row] = at
    bad = 0
    for t in range(nt):
        bad |= tile_ints[FLAGS, t]
    power_left = 0.0
    power_right = 0.0
    for t in range(nt):
        power_left += tiles[TILE_POWER_LEFT, t]
        power_right += tiles[TILE_POWER_RIGHT, t]
    report[POWER_LEFT] = power_left
    report[POWER_RIGHT] = power_right
    report[CLOSE_LEFT] = power_left
    report[CLOSE_RIGHT] = power_right
    report[KICK_LEFT] = 0.0
    report[KICK_RIGHT] = 0.0
    if ENERGY == COMPATIBLE:
        for row, slot in ((TILE_CLOSE_LEFT, CLOSE_LEFT), (TILE_CLOSE_RIGHT, CLOSE_RIGHT), (TILE_KICK_LEFT, KICK_LEFT),
                          (TILE_KICK_RIGHT, KICK_RIGHT)):
            total = 0.0
            for t in range(nt):
                total += tiles[row, t]
            report[slot] = total
    return SUSPECT if bad else OK


@njit(cache=True, error_model="numpy")
def _tile_spans(spans_kept, t, X, reach, a, b, k_max, nx):
    """The spans of tile t (indices a..b-1 of X), in spans_kept[t] if they fit, else in a new array."""
    if 2 * k_max + 1 <= spans_kept.shape[2]:
        out = spans_kept[t]
    else:
        out = np.empty((2, 2 * k_max + 1), dtype=np.int64)
    spans(X, reach, a, b, k_max, nx, out)
    return out


def fused_step(constants, parallel: bool):
    """:func:`_fused_step` compiled for the loop constants of a run (sph.variants), on threads if ``parallel``."""
    return specialised(_fused_step, constants, name="fused_step_parallel" if parallel else "fused_step",
                       parallel=parallel)


@njit(cache=True, error_model="numpy")
def switch_after(scheme, dt, S, Q, s):
    """The viscosity switch of every particle after dt into s (:func:`switch_step`, for the plain path)."""
    switch_step(Scheme(*scheme), dt, S, Q, s, np.int64(0), S.shape[1])


@njit(cache=True, error_model="numpy")
def step_limits(scheme, S, Q, T, report):
    """The limits of a state and its rates into the report's limit slots: (dt, particle) per criterion."""
    P = Scheme(*scheme)
    n = S.shape[1]
    lo = np.int64(0)  # not the literal 0, for which numba would compile the callees once more
    time_step_limits(P, S, Q, T, lo, n)
    for row in range(3):
        best, at = first_minimum(T[row], lo, n)
        report[DT_SIGNAL + 2 * row] = best
        report[AT_SIGNAL + 2 * row] = at
