"""Individual time steps: chunks of particles on their own power-of-two steps (kick-drift-kick).

The particles are cut into chunks of ``chunk`` neighbours (``time.block_size``, 256 by default).  A top step of
length Delta (to the next output time) is 2**LEVELS ticks; a chunk on level
l takes steps of Delta / 2**l, i.e. 2**(LEVELS - l) ticks, that start on a
multiple of their length.  Every chunk follows the leapfrog of
:class:`sph1d.integrators.Leapfrog` with its own step tau:

    u_half = u + tau/2 du,  e_half = e + tau/2 de            (opening kick)
    r(t)   = r_0 + (t - t_0) (u_half + drift)                 (drift)
    u      = u_half + tau/2 du(end),  e = e_half + ...        (closing kick)

so that with one level for all it is the global scheme.  A chunk is
*active* at the tick where its step ends: its rates are computed there from
the positions of all particles at that tick and the predicted velocity and
energy of the others (u_half + (t - t_0 - tau/2) du, the leapfrog's
prediction), and it chooses its next level from the same limits as the
global step (courant h / v_sig, force_factor sqrt(h / |du|)), the minimum
over its particles.  Only the active chunks and the two rings of
neighbours their rates depend on (the density of the neighbours, and their
neighbours' positions) are computed: gas at rest on a long step costs
nothing until something reaches it.

Neighbouring chunks may differ by at most a factor ``RATIO`` = 2 in step
(Saitoh & Makino 2009, ApJ 697, L99, use 4; with 4 the Sedov energy error
was 50 times the global step's, with 2 it is below it): a chunk's level is
at least its neighbours' minus 1, and when a chunk refines, a neighbour on a
step more than 2 times longer is woken: its step is cut to end at the next tick its
allowed level reaches, with its opening kick corrected to the shorter step
(and its drift re-based at the present position), as Durier & Dalla Vecchia
(2012, MNRAS 419, 465) found necessary for blast waves.

The rates, densities, ghosts and checks are the compiled stages of
:mod:`sph1d.sph.step` on the index ranges of the rings.  With threads
(``block_substep_parallel``, ``block_run_parallel``) the densities of the
ring chunks, then the rates and closing kicks of the active chunks, run
side by side, each chunk writing only its own entries; what is summed over
chunks is summed afterwards in chunk order, so the numbers are those of
the serial functions bit for bit.  The rings are
assumed to contain every particle that reaches into them (the reach of the
particles in the rings is checked, and the rings widened until it fits).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from sph1d.sph.ghosts import MIRROR
from sph1d.sph.step import (
    GROW, NEGATIVE_ENERGY, NOT_FINITE, NOT_ORDERED, NOT_POSITIVE, OK, QE, QPL, QPR, QRHO, QU, QV, QX, SE, SH, SM, SP, SR,
    SRHO, SU, SUSPECT, WALL_TOO_CLOSE, XR, _block_density, _block_rates, _compiled, _eos, _fill_fields, _fill_geometry,
    _fill_ghosts, _own_reach_within, _spans, _wall_needed, _wall_reach,
)

CHUNK = 256  # particles per chunk (fewer: more chunk edges, where the energy error arises)
LEVELS = 40  # a top step is 2**LEVELS ticks: the finest step is Delta / 2**40
RATIO = 2  # largest ratio of the steps of neighbouring chunks
SPREAD = 1  # the same in levels: log2(RATIO)
# rows of the per-chunk integers
CT0, CT1, CTB, CLEV = range(4)  # step start, step end, drift base (ticks), level
# rows of the per-particle scratch D
DR, DV = range(2)  # position at the drift base tick, drift velocity u_half + drift
# what block_substep returns
# (and OK, GROW, SUSPECT, WALL_TOO_CLOSE of sph.step)
COLLAPSE = 4  # a time step below dt_floor (out[2] = the particle)


@njit(cache=True, error_model="numpy")
def ticks(level):
    """The step of a level, in ticks."""
    return np.int64(1) << np.int64(LEVELS - level)


@njit(cache=True, error_model="numpy")
def level_for(dt, delta):
    """The coarsest level whose step delta / 2**l is at most dt (LEVELS + 1 if none is)."""
    if not (dt < delta):
        return 0
    level = 0
    step = delta
    while step > dt and level <= LEVELS:
        level += 1
        step = 0.5 * step
    return level


@njit(cache=True, error_model="numpy")
def _dt_want(S, Q, i, courant, force_factor):
    """The step particle i asks for: the smallest limit of SPHScheme.time_step (nan -> inf)."""
    sig = courant * S[SH, i] / Q[QV, i]
    acc = force_factor * math.sqrt(S[SH, i] / abs(Q[QU, i]))
    comp = courant * S[SRHO, i] / abs(Q[QRHO, i])
    return min(min(sig if sig == sig else np.inf, acc if acc == acc else np.inf), comp if comp == comp else np.inf)


@njit(cache=True, error_model="numpy")
def _chunk_range(c, n, chunk):
    return c * chunk, min(n, (c + 1) * chunk)


@njit(cache=True, error_model="numpy")
def _offsets_within(reach, lo, hi, g, rlo, rhi):
    k = 0
    for x in range(max(rlo, lo - g), min(rhi, hi + g)):
        k = max(k, reach[x])
    return k


@njit(cache=True, error_model="numpy")
def predict(tau, dtick, S, Q, H, D, C, E, c, n, chunk, active):
    """Positions at tick tau and the predicted u, e of chunk c into E (m too)."""
    lo, hi = _chunk_range(c, n, chunk)
    since = (tau - C[CTB, c]) * dtick
    half = 0.5 * ((C[CT1, c] - C[CT0, c]) * dtick)
    ahead = (tau - C[CT0, c]) * dtick - half  # time past the middle of the step
    for i in range(lo, hi):
        E[SR, i] = D[DR, i] + since * D[DV, i]
        E[SM, i] = S[SM, i]
        if active:
            E[SU, i] = H[0, i] + half * Q[QU, i]
            E[SE, i] = H[1, i] + half * Q[QE, i]
        else:
            E[SU, i] = H[0, i] + ahead * Q[QU, i]
            E[SE, i] = H[1, i] + ahead * Q[QE, i]


@njit(cache=True, error_model="numpy")
def _opening_kick(S, Q, H, D, lo, hi, half, since, position_now):
    """u_half = u + half du, e_half = e + half de for lo..hi-1; the drift re-based at the present position.

    The present position is S[SR] if ``position_now``, else the drift's
    D[DR] + since D[DV]; the drift velocity is u_half plus the XSPH term.
    """
    for i in range(lo, hi):
        r_now = S[SR, i] if position_now else D[DR, i] + since * D[DV, i]
        u_half = S[SU, i] + half * Q[QU, i]
        H[0, i] = u_half
        H[1, i] = S[SE, i] + half * Q[QE, i]
        D[DR, i] = r_now
        D[DV, i] = u_half + Q[QX, i]


@njit(cache=True, error_model="numpy")
def open_step(tau, dtick, S, Q, H, D, C, c, level, n, chunk, position_now):
    """Start chunk c on a step of ``level`` at tick tau: opening kick, drift from the position now.

    ``position_now``: True if S[SR] is the position at tau (a chunk that just
    ended its step); else the present position is taken from the drift.
    """
    lo, hi = _chunk_range(c, n, chunk)
    length = ticks(level)
    half = 0.5 * (length * dtick)
    since = (tau - C[CTB, c]) * dtick
    _opening_kick(S, Q, H, D, lo, hi, half, since, position_now)
    C[CT0, c] = tau
    C[CTB, c] = tau
    C[CT1, c] = tau + length
    C[CLEV, c] = level


@njit(cache=True, error_model="numpy")
def _wake(tau, dtick, S, Q, H, D, C, c, level, n, chunk):
    """Cut the step of inactive chunk c to end at the next tick of ``level`` (it started at C[CT0, c]).

    The opening kick is redone for the shorter step; the drift continues
    from the present position with the corrected velocity.
    """
    length = ticks(level)
    end = (tau // length + 1) * length
    if end >= C[CT1, c]:
        return False
    lo, hi = _chunk_range(c, n, chunk)
    half = 0.5 * ((end - C[CT0, c]) * dtick)
    since = (tau - C[CTB, c]) * dtick
    _opening_kick(S, Q, H, D, lo, hi, half, since, False)
    C[CTB, c] = tau
    C[CT1, c] = end
    C[CLEV, c] = level
    return True


@njit(cache=True, error_model="numpy")
def wake_neighbours(tau, dtick, S, Q, H, D, C, first, n, chunk):
    """Enforce the step ratio outwards from chunk ``first``: wake every chunk too slow for its neighbour."""
    nc = C.shape[1]
    woken = 0
    for direction in (-1, 1):
        c = first
        while True:
            nb = c + direction
            if nb < 0 or nb >= nc:
                break
            allowed = C[CLEV, c] - SPREAD
            if C[CLEV, nb] >= allowed or C[CT1, nb] == tau:
                break
            if not _wake(tau, dtick, S, Q, H, D, C, nb, allowed, n, chunk):
                break
            woken += 1
            c = nb
    return woken


def _block_substep(
    tau, dtick, delta, dt_floor, S, Q, H, D, C, E, QN, X, reach, levels, marks, out,
    nu, kind, formulation, vector, hf2, alpha, beta, eta, axis_factor, xsph, uses_energy,
    left_kind, left_centre, x_left, u_left, right_kind, x_right, u_right,
    eos_code, eos_params, courant, force_factor, ring, chunk,
):
    """Advance the chunks whose steps end at tick tau (see the module docstring).

    S, Q hold every particle's state and rates at the end of its last step,
    H its u_half and e_half, D its drift, C the chunks' ticks and levels; E,
    QN, X, reach, levels, marks are scratch.  ``ring`` is the width of the rings
    in chunks (1 if no particle reaches farther than a chunk).  Writes into
    out: [next tick, active particles, particle of a collapse, work left,
    work right, ghosts needed left, right, ring used, finest level].  Returns OK,
    SUSPECT, COLLAPSE or WALL_TOO_CLOSE.
    """
    n = S.shape[1]
    nc = C.shape[1]
    # -- the active chunks and their rings: 1 active, 2 density, 3 positions and h, 4 positions
    for c in range(nc):
        marks[c] = 1 if C[CT1, c] == tau else 0
    while True:
        for c in range(nc):
            if marks[c] > 1:
                marks[c] = 0
        for c in range(nc):
            if marks[c] == 1:
                for mark, width in ((2, ring), (3, 2 * ring), (4, 2 * ring + 1)):
                    for nb in range(max(0, c - width), min(nc, c + width + 1)):
                        if marks[nb] == 0 or marks[nb] > mark:
                            marks[nb] = mark
        for c in range(nc):
            if marks[c] > 0:
                predict(tau, dtick, S, Q, H, D, C, E, c, n, chunk, marks[c] == 1)
        r = E[SR]
        # h for chunks marked 1..3 (a particle at the end of a run of marks uses its outer neighbour)
        first_gap = 2.0 * (r[0] - x_left) if left_kind == MIRROR else r[1] - r[0]
        last_gap = 2.0 * (x_right - r[n - 1]) if right_kind == MIRROR else r[n - 1] - r[n - 2]
        for c in range(nc):
            if 1 <= marks[c] <= 3:
                lo, hi = _chunk_range(c, n, chunk)
                for i in range(lo, hi):
                    before = first_gap if i == 0 else r[i] - r[i - 1]
                    after = last_gap if i == n - 1 else r[i + 1] - r[i]
                    E[SH, i] = hf2 * before * after / (before + after)
        if left_centre and r[0] < 0.0 and marks[0] == 1:  # SPHScheme.through_centre, as the leapfrog does
            for i in range(min(chunk, n)):
                if r[i] < 0.0:
                    r[i] = -r[i]
                    E[SU, i] = -E[SU, i]
                    H[0, i] = -H[0, i]
        # ghosts, from the chunks at the ends (if they are in the rings)
        n_left = 0
        n_right = 0
        if left_kind == MIRROR and 1 <= marks[0] <= 3:
            lo, hi = _chunk_range(0, n, chunk)
            hi = _chunk_range(min(nc - 1, 2 * ring), n, chunk)[1]
            reach_left = _wall_reach(r, E[SH], x_left, True, lo, hi)
            n_left = min(_wall_needed(r, E[SH], x_left, True, reach_left, lo, hi), n)
        if right_kind == MIRROR and 1 <= marks[nc - 1] <= 3:
            lo = _chunk_range(max(0, nc - 1 - 2 * ring), n, chunk)[0]
            hi = n
            reach_right = _wall_reach(r, E[SH], x_right, False, lo, hi)
            n_right = min(_wall_needed(r, E[SH], x_right, False, reach_right, lo, hi), n)
        out[5] = n_left
        out[6] = n_right
        nx = n_left + n + n_right
        if nx > X.shape[1]:
            return GROW
        if nu > 0 and n_left > 0 and 2.0 * x_left - r[n_left - 1] <= 0.0:
            return WALL_TOO_CLOSE
        # the geometry of the rings in X, and the reach of every particle in them
        for c in range(nc):
            lo, hi = _chunk_range(c, n, chunk)
            if 1 <= marks[c] <= 3:
                _fill_geometry(X, E, n_left, nu, lo, hi)
            elif marks[c] == 4:
                for i in range(lo, hi):  # positions only: where the reach of the ring ends
                    X[XR, n_left + i] = E[SR, i]
        if n_left or n_right:
            _fill_ghosts(X, E, nu, n, n_left, n_right, left_kind, x_left, u_left, right_kind, x_right, u_right)
        too_far = False
        g = 0
        for c in range(nc):
            if 1 <= marks[c] <= 3:
                lo, hi = _chunk_range(c, n, chunk)
                rlo, rhi = _run_bounds(marks, c, n, chunk, n_left, nx, 4)
                best, touched = _own_reach_within(X, reach, lo + n_left, hi + n_left, rlo, rhi, nx)
                g = max(g, best)
                too_far |= touched
        if n_left:
            best, touched = _own_reach_within(X, reach, 0, n_left, 0, _chunk_range(min(nc - 1, 2 * ring), n, chunk)[1] + n_left, nx)
            g = max(g, best)
        if n_right:
            best, touched = _own_reach_within(X, reach, n_left + n, nx, _chunk_range(max(0, nc - 1 - 2 * ring), n, chunk)[0] + n_left, nx, nx)
            g = max(g, best)
        if (g < ring * chunk and not too_far) or ring >= nc:
            break
        ring += 1  # some particle reaches farther than the rings: widen them and start again
    out[7] = ring
    # -- density, EOS and the fields in X, on the density ring (and the active chunks), the chunks side by side
    tasks = np.empty((3, nc), dtype=np.int64)  # the work of one thread: chunk, first particle, end
    count = 0
    for c in range(nc):
        if 1 <= marks[c] <= 2:
            lo, hi = _chunk_range(c, n, chunk)
            if marks[c] == 2:
                # only the particles within g of an active one: the others' densities are not read
                lo, hi = _near_active(marks, c, n, chunk, g, ring)
            if hi > lo:
                tasks[0, count], tasks[1, count], tasks[2, count] = c, lo, hi
                count += 1
    for p in prange(count):
        _chunk_density(tasks[0, p], tasks[1, p], tasks[2, p], X, E, reach, marks, g, n, chunk, n_left, nx, nu, kind,
                       formulation, axis_factor, vector, eos_code, eos_params, uses_energy)
    if n_left or n_right:
        _fill_ghosts(X, E, nu, n, n_left, n_right, left_kind, x_left, u_left, right_kind, x_right, u_right)
    # -- rates, closing kick, EOS and checks of the active chunks side by side, then summed in order
    count = 0
    for c in range(nc):
        if marks[c] == 1:
            lo, hi = _chunk_range(c, n, chunk)
            tasks[0, count], tasks[1, count], tasks[2, count] = c, lo, hi
            count += 1
    sums = np.empty((2, count))  # the work of the wall forces on each active chunk
    flags = np.empty(count, dtype=np.int64)  # its failed checks
    wanted = np.empty(count)  # the smallest step its particles ask for
    where = np.empty(count, dtype=np.int64)  # the particle that asks for it
    for p in prange(count):
        _chunk_close(p, tasks[0, p], tasks[1, p], tasks[2, p], S, Q, H, C, E, QN, X, reach, marks, sums, flags, wanted,
                     where, g, n, chunk, n_left, nx, dtick, nu, kind, formulation, alpha, beta, eta, axis_factor, xsph,
                     uses_energy, vector, eos_code, eos_params, courant, force_factor)
    work_left = 0.0
    work_right = 0.0
    active = 0
    bad = 0
    collapse = -1
    for p in range(count):  # in chunk order
        c = tasks[0, p]
        active += tasks[2, p] - tasks[1, p]
        work_left += sums[0, p]
        work_right += sums[1, p]
        bad |= flags[p]
        if wanted[p] < dt_floor and collapse < 0:
            collapse = where[p]
        level = level_for(wanted[p], delta)
        for nb in (c - 1, c + 1):
            if 0 <= nb < nc and marks[nb] != 1:
                level = max(level, C[CLEV, nb] - SPREAD)
        levels[c] = level  # before the neighbours that end now are known
    # positions in the rings must stay ordered
    for c in range(nc):
        if marks[c] > 0:
            lo, hi = _chunk_range(c, n, chunk)
            for i in range(max(lo, 1), hi):
                if marks[(i - 1) // chunk] > 0 and not (E[SR, i] - E[SR, i - 1] > 0.0):
                    bad |= NOT_ORDERED
    out[1] = active
    out[2] = collapse
    out[3] = work_left
    out[4] = work_right
    if collapse >= 0:
        return COLLAPSE
    # -- open the next steps: the active chunks agree among themselves, then wake slow neighbours
    changed = True
    while changed:
        changed = False
        for c in range(nc):
            if marks[c] != 1:
                continue
            level = levels[c]
            for nb in (c - 1, c + 1):
                if 0 <= nb < nc and marks[nb] == 1:
                    level = max(level, levels[nb] - SPREAD)
            while level < LEVELS and tau % ticks(level) != 0:
                level += 1
            if level != levels[c]:
                levels[c] = level
                changed = True
    for c in range(nc):
        if marks[c] == 1:
            level = levels[c]
            if level > LEVELS:
                out[2] = _chunk_range(c, n, chunk)[0]
                return COLLAPSE
            open_step(tau, dtick, S, Q, H, D, C, c, level, n, chunk, True)
    for c in range(nc):
        if marks[c] == 1:
            wake_neighbours(tau, dtick, S, Q, H, D, C, c, n, chunk)
    next_tick = C[CT1, 0]
    finest = 0
    for c in range(nc):
        next_tick = min(next_tick, C[CT1, c])
        finest = max(finest, C[CLEV, c])
    out[0] = next_tick
    out[8] = finest
    return SUSPECT if bad else OK


@njit(cache=True, error_model="numpy")
def _chunk_spans(c, lo, hi, X, reach, marks, g, n, chunk, n_left, nx):
    """The spans (see sph.step._spans) of particles lo..hi-1 of chunk c within the run of ring chunks, and k_max."""
    rlo, rhi = _run_bounds(marks, c, n, chunk, n_left, nx, 3)
    k_max = _offsets_within(reach, lo + n_left, hi + n_left, g, rlo, rhi)
    spans = np.empty((2, 2 * k_max + 1), dtype=np.int64)
    _spans(X, reach, lo + n_left, hi + n_left, k_max, nx, spans)
    return spans, k_max


@njit(cache=True, error_model="numpy")
def _chunk_density(c, lo, hi, X, E, reach, marks, g, n, chunk, n_left, nx, nu, kind, formulation, axis_factor, vector,
                   eos_code, eos_params, uses_energy):
    """Summation density, EOS and the fields in X of particles lo..hi-1 of chunk c (writes only their entries)."""
    spans, k_max = _chunk_spans(c, lo, hi, X, reach, marks, g, n, chunk, n_left, nx)
    _block_density(X, E, spans, nx, n_left, n, lo, hi, k_max, nu, kind, formulation, axis_factor, vector)
    _eos(eos_code, eos_params, uses_energy, E, lo, hi)
    _fill_fields(X, E, n_left, lo, hi)


@njit(cache=True, error_model="numpy")
def _chunk_close(p, c, lo, hi, S, Q, H, C, E, QN, X, reach, marks, sums, flags, wanted, where, g, n, chunk, n_left,
                 nx, dtick, nu, kind, formulation, alpha, beta, eta, axis_factor, xsph, uses_energy, vector, eos_code,
                 eos_params, courant, force_factor):
    """End the step of active chunk c (particles lo..hi-1): rates, closing kick, EOS, checks (only their entries).

    Into entry p: sums[:, p] the work of the wall forces, flags the failed
    checks, wanted the smallest step a particle asks for, where that particle.
    """
    spans, k_max = _chunk_spans(c, lo, hi, X, reach, marks, g, n, chunk, n_left, nx)
    _block_rates(X, QN, spans, nx, n_left, n, lo, hi, k_max, nu, kind, formulation, alpha, beta, eta, axis_factor,
                 xsph, uses_energy, vector)
    half = 0.5 * ((C[CT1, c] - C[CT0, c]) * dtick)
    work_left = 0.0
    work_right = 0.0
    for i in range(lo, hi):
        work_left += half * (Q[QPL, i] + QN[QPL, i])
        work_right += half * (Q[QPR, i] + QN[QPR, i])
        S[SR, i] = E[SR, i]
        S[SU, i] = H[0, i] + half * QN[QU, i]
        S[SE, i] = H[1, i] + half * QN[QE, i]
        S[SRHO, i] = E[SRHO, i]
        S[SH, i] = E[SH, i]
        for row in range(QN.shape[0]):
            Q[row, i] = QN[row, i]
    sums[0, p] = work_left
    sums[1, p] = work_right
    _eos(eos_code, eos_params, uses_energy, S, lo, hi)
    dt_want = np.inf
    at = lo
    bad = 0
    for i in range(lo, hi):
        want = _dt_want(S, Q, i, courant, force_factor)
        if want < dt_want:
            dt_want = want
            at = i
        total = S[SR, i] + S[SU, i] + S[SRHO, i] + S[SE, i] + S[SP, i]
        if not (total - total == 0.0):
            bad |= NOT_FINITE
        if not (S[SRHO, i] > 0.0):
            bad |= NOT_POSITIVE
        if uses_energy and S[SE, i] < 0.0:
            bad |= NEGATIVE_ENERGY
    flags[p] = bad
    wanted[p] = dt_want
    where[p] = at


@njit(cache=True, error_model="numpy")
def _near_active(marks, c, n, chunk, g, ring):
    """The particles of ring chunk c within g (in index) of an active chunk: (lo, hi)."""
    nc = marks.size
    lo, hi = _chunk_range(c, n, chunk)
    first = hi
    last = lo
    for other in range(max(0, c - ring), min(nc, c + ring + 1)):
        if marks[other] != 1:
            continue
        a, b = _chunk_range(other, n, chunk)
        if other < c:  # an active chunk on the left: the particles of c up to b + g
            start, end = lo, min(hi, b + g)
        else:  # on the right: from a - g
            start, end = max(lo, a - g), hi
        first = min(first, start)
        last = max(last, end)
    if first >= last:
        return lo, lo
    return first, last


@njit(cache=True, error_model="numpy")
def _run_bounds(marks, c, n, chunk, n_left, nx, deepest):
    """Extended-index bounds of the run of chunks marked 1..deepest around chunk c."""
    nc = marks.size
    a = c
    while a > 0 and 1 <= marks[a - 1] <= deepest:
        a -= 1
    b = c
    while b < nc - 1 and 1 <= marks[b + 1] <= deepest:
        b += 1
    rlo = 0 if a == 0 else _chunk_range(a, n, chunk)[0] + n_left
    rhi = nx if b == nc - 1 else _chunk_range(b, n, chunk)[1] + n_left
    return rlo, rhi


@njit(cache=True, error_model="numpy")
def start_levels(tau, dtick, delta, S, Q, H, D, C, levels, courant, force_factor, n, chunk):
    """Open the first steps of a top step: each chunk's level from its limits, then the step ratio.

    Returns the finest level (LEVELS + 1 if some chunk needs a step finer than the finest).
    """
    nc = C.shape[1]
    for c in range(nc):
        lo, hi = _chunk_range(c, n, chunk)
        dt_want = np.inf
        for i in range(lo, hi):
            dt_want = min(dt_want, _dt_want(S, Q, i, courant, force_factor))
        levels[c] = level_for(dt_want, delta)
    changed = True
    while changed:
        changed = False
        for c in range(nc):
            level = levels[c]
            for nb in (c - 1, c + 1):
                if 0 <= nb < nc:
                    level = max(level, levels[nb] - SPREAD)
            if level != levels[c]:
                levels[c] = level
                changed = True
    worst = 0
    for c in range(nc):
        worst = max(worst, levels[c])
        C[CTB, c] = tau
        open_step(tau, dtick, S, Q, H, D, C, c, min(levels[c], LEVELS), n, chunk, True)
    return worst


def _block_run(
    max_substeps, tau, end, dtick, delta, dt_floor, S, Q, H, D, C, E, QN, X, reach, levels, marks, out, acc,
    nu, kind, formulation, vector, hf2, alpha, beta, eta, axis_factor, xsph, uses_energy,
    left_kind, left_centre, x_left, u_left, right_kind, x_right, u_right,
    eos_code, eos_params, courant, force_factor, ring, chunk,
):
    """Up to ``max_substeps`` substeps of :func:`_block_substep` from tick tau, with boundaries and EOS fixed in time.

    Stops early at tick ``end`` or at a status other than OK.  acc receives
    [tick of the last substep, substeps done, active particles, work left,
    work right, finest level, ring]; returns the last status.
    """
    acc[1] = 0.0
    acc[2] = 0.0
    acc[3] = 0.0
    acc[4] = 0.0
    acc[5] = 0.0
    status = OK
    while True:
        status = block_substep(
            tau, dtick, delta, dt_floor, S, Q, H, D, C, E, QN, X, reach, levels, marks, out,
            nu, kind, formulation, vector, hf2, alpha, beta, eta, axis_factor, xsph, uses_energy,
            left_kind, left_centre, x_left, u_left, right_kind, x_right, u_right,
            eos_code, eos_params, courant, force_factor, ring, chunk,
        )
        acc[0] = tau
        if status != OK:
            break
        ring = max(1, np.int64(out[7]))
        acc[1] += 1.0
        acc[2] += out[1]
        acc[3] += out[3]
        acc[4] += out[4]
        acc[5] = max(acc[5], out[8])
        acc[6] = ring
        if tau == end or acc[1] >= max_substeps:
            break
        tau = np.int64(out[0])
    return status


# serial and threaded (the density and rates of the chunks side by side, the same numbers bit for bit)
block_substep = _compiled(_block_substep, "block_substep", parallel=False)
block_substep_parallel = _compiled(_block_substep, "block_substep_parallel", parallel=True)
block_run = _compiled(_block_run, "block_run", parallel=False)
block_run_parallel = _compiled(_block_run, "block_run_parallel", parallel=False, block_substep=block_substep_parallel)
