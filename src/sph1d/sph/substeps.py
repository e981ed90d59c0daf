"""Block time steps: chunks of particles on their own power-of-two steps (kick-drift-kick).

The particles are cut into chunks of ``P.chunk`` neighbours
(``time.block_size``, 256 by default).  A top step of length Delta (to the
next output time) is 2**LEVELS ticks; a chunk on level l takes steps of
Delta / 2**l, i.e. 2**(LEVELS - l) ticks, that start on a multiple of their
length.  Every chunk follows the leapfrog of
:class:`sph1d.engine.integrators.Leapfrog` with its own step tau:

    u_half = u + tau/2 du,  e_half = e + tau/2 de            (opening kick)
    r(t)   = r_0 + (t - t_0) (u_half + drift)                 (drift)
    u      = u_half + tau/2 du(end),  e = e_half + ...        (closing kick)

so that with one level for all it is the global scheme, bit for bit.  A
chunk is *active* at the tick where its step ends: its rates are computed
there from the positions of all particles at that tick and the predicted
velocity and energy of the others (u_half + (t - t_0 - tau/2) du, the
leapfrog's prediction), and it chooses its next level from the same limits
as the global step (:func:`sph1d.sph.physics.limits`), the minimum over its
particles.  Only the active chunks and the two rings of neighbours their
rates depend on (the density of the neighbours, and their neighbours'
positions) are computed: gas at rest on a long step costs nothing until
something reaches it.

Neighbouring chunks may differ by at most a factor ``RATIO`` = 2 in step
(Saitoh & Makino 2009, ApJ 697, L99, use 4; docs/speed.md measures why 2):
a chunk's level is at least its neighbours' minus 1, and when a chunk
refines, a neighbour on a step more than 2 times longer is woken: its step
is cut to end at the next tick its allowed level reaches, with its opening
kick corrected to the shorter step (and its drift re-based at the present
position), as Durier & Dalla Vecchia (2012, MNRAS 419, 465) found necessary
for blast waves.

The density, EOS, rates and checks are the stages of the fused step
(:mod:`sph1d.sph.tiles`, :mod:`sph1d.sph.ghosts`) on the index ranges of
the rings.  With threads (:func:`block_steps` with ``parallel``) the
densities of the ring chunks, then the rates and
closing kicks of the active chunks, run side by side, each chunk writing
only its own entries; what is summed over chunks is summed afterwards in
chunk order, so the numbers are those of the serial functions bit for bit.
The rings are assumed to contain every particle that reaches into them (the
reach of the particles in the rings is checked, and the rings widened until
it fits).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, prange

from sph1d.sph.eos import eos_rows
from sph1d.sph.fused import end_gaps, spacing_lengths, switch_step
from sph1d.sph.ghosts import fill_fields, fill_geometry, fill_ghosts, wall_needed, wall_reach
from sph1d.sph.layout import (
    ACTIVE, CLEV, COLLAPSE, COLLAPSED_AT, CT0, CT1, CTB, DR, DV, FINEST, FINEST_LEVEL, GROW, HE, HU, LAST_RING,
    RATE_ROWS, LAST_TICK, MIRROR, NEED_LEFT, NEED_RIGHT, NEXT_TICK, NOT_ORDERED, NX, OK, QE, QPL, QPR, QRHO, QU, QV, QX,
    RING, SE, SH, SM, SP, SR, SRHO, SS, STATE_ROWS, SU, SUBSTEP_REPORT, SUBSTEPS, SUSPECT, TOTAL_LEFT, TOTAL_RIGHT,
    UPDATES,
    WALL_TOO_CLOSE, WORK_LEFT, WORK_RIGHT, XR, Clock, Ends, Scheme,
)
from sph1d.sph.neighbours import offsets_needed, own_reach, spans
from sph1d.sph.physics import checks, limits, through_centre
from sph1d.sph.tiles import kept_kernels, tile_density, tile_rates
from sph1d.sph.variants import NU, specialised

CHUNK = 256  # particles per chunk by default (fewer: more chunk edges, where the energy error arises)
LEVELS = 40  # a top step is 2**LEVELS ticks: the finest step is Delta / 2**40
RATIO = 2  # largest ratio of the steps of neighbouring chunks
SPREAD = 1  # the same in levels: log2(RATIO)
# marks of the chunks in a substep
ACTIVE_CHUNK, DENSITY_RING, GEOMETRY_RING, POSITION_RING = 1, 2, 3, 4


class BlockWork(NamedTuple):
    """The arrays of the block steps, allocated once per run (:func:`block_work`)."""

    S: np.ndarray  # (state rows, n): every particle at the end of its last step
    Q: np.ndarray  # (rate rows, n): its rates there
    H: np.ndarray  # (2, n): u and e after its opening kick
    D: np.ndarray  # (2, n): its drift
    C: np.ndarray  # (4, chunks) int: the chunks' ticks and levels (rows CT0, CT1, CTB, CLEV)
    E: np.ndarray  # (state rows, n): the particles at the present tick
    QN: np.ndarray  # (rate rows, n): the new rates of the active chunks
    X: np.ndarray  # (NX, n + room for ghosts): packed and ghost-extended
    reach: np.ndarray  # (width of X,) int
    levels: np.ndarray  # (chunks,) int: the next levels
    marks: np.ndarray  # (chunks,) int: the active chunks and their rings
    report: np.ndarray  # (SUBSTEP_REPORT,): what a substep reports (slots of sph.layout)
    pairs: np.ndarray  # (1, 0): no c_ij kept (the compatible energy update is not in the block steps)
    K: np.ndarray  # (3, KEPT_OFFSETS + 1, width of X): the sphere's averaged kernels, kept from density to rates
    want: np.ndarray  # (n,): the step each particle of an active chunk asks for (scratch of its closing kick)


def block_work(n: int, chunk: int, ghosts: int, kernels: bool = False) -> BlockWork:
    """The arrays of the block steps of n particles in chunks of ``chunk``, with room for ``ghosts`` ghosts
    and, with ``kernels`` (:func:`sph1d.sph.tiles.keeps_kernels`), for the averaged kernels of the pairs."""
    nc = (n + chunk - 1) // chunk
    width = n + 2 * ghosts
    return BlockWork(
        S=np.zeros((len(STATE_ROWS), n)), Q=np.zeros((len(RATE_ROWS), n)), H=np.zeros((2, n)), D=np.zeros((2, n)),
        C=np.zeros((4, nc), dtype=np.int64), E=np.zeros((len(STATE_ROWS), n)), QN=np.zeros((len(RATE_ROWS), n)),
        X=np.zeros((NX, width)), reach=np.zeros(width, dtype=np.int64), levels=np.zeros(nc, dtype=np.int64),
        marks=np.zeros(nc, dtype=np.int64), report=np.zeros(SUBSTEP_REPORT), pairs=np.zeros((1, 0)),
        K=kept_kernels(width, kernels), want=np.zeros(n),
    )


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


@njit(cache=True, error_model="numpy", inline="always")
def _dt_wanted(P, S, Q, i):
    """The step particle i asks for: the smallest of its limits."""
    sig, acc, comp = limits(P, S[SH, i], Q[QV, i], Q[QU, i], S[SRHO, i], Q[QRHO, i])
    return min(min(sig, acc), comp)


@njit(cache=True, error_model="numpy", inline="always")
def chunk_range(c, n, chunk):
    """The particles lo..hi-1 of chunk c."""
    return c * chunk, min(n, (c + 1) * chunk)


@njit(cache=True, error_model="numpy")
def predict(W, P, tau, dtick, c, n, chunk, active):
    """Positions at tick tau and the predicted u, e of chunk c into E (m too), and its viscosity switch
    there (from the step's start, as the global step takes it: sph.fused.switch_step)."""
    S, Q, H, D, C, E = W.S, W.Q, W.H, W.D, W.C, W.E
    lo, hi = chunk_range(c, n, chunk)
    since = (tau - C[CTB, c]) * dtick
    half = 0.5 * ((C[CT1, c] - C[CT0, c]) * dtick)
    ahead = (tau - C[CT0, c]) * dtick - half  # time past the middle of the step
    switch_step(P, (tau - C[CT0, c]) * dtick, S, Q, E[SS], lo, hi)
    for i in range(lo, hi):
        E[SR, i] = D[DR, i] + since * D[DV, i]
        E[SM, i] = S[SM, i]
        if active:
            E[SU, i] = H[HU, i] + half * Q[QU, i]
            E[SE, i] = H[HE, i] + half * Q[QE, i]
        else:
            E[SU, i] = H[HU, i] + ahead * Q[QU, i]
            E[SE, i] = H[HE, i] + ahead * Q[QE, i]


@njit(cache=True, error_model="numpy")
def _opening_kick(W, lo, hi, half, since, position_now):
    """u_half = u + half du, e_half = e + half de for lo..hi-1; the drift re-based at the present position.

    The present position is S[SR] if ``position_now``, else the drift's
    D[DR] + since D[DV]; the drift velocity is u_half plus the XSPH term.
    """
    S, Q, H, D = W.S, W.Q, W.H, W.D
    for i in range(lo, hi):
        r_now = S[SR, i] if position_now else D[DR, i] + since * D[DV, i]
        u_half = S[SU, i] + half * Q[QU, i]
        H[HU, i] = u_half
        H[HE, i] = S[SE, i] + half * Q[QE, i]
        D[DR, i] = r_now
        D[DV, i] = u_half + Q[QX, i]


@njit(cache=True, error_model="numpy")
def open_step(W, tau, dtick, c, level, n, chunk, position_now):
    """Start chunk c on a step of ``level`` at tick tau: opening kick, drift from the position now.

    ``position_now``: True if S[SR] is the position at tau (a chunk that just
    ended its step); else the present position is taken from the drift.
    """
    C = W.C
    lo, hi = chunk_range(c, n, chunk)
    length = ticks(level)
    half = 0.5 * (length * dtick)
    since = (tau - C[CTB, c]) * dtick
    _opening_kick(W, lo, hi, half, since, position_now)
    C[CT0, c] = tau
    C[CTB, c] = tau
    C[CT1, c] = tau + length
    C[CLEV, c] = level


@njit(cache=True, error_model="numpy")
def _wake(W, tau, dtick, c, level, n, chunk):
    """Cut the step of inactive chunk c to end at the next tick of ``level`` (it started at C[CT0, c]).

    The opening kick is redone for the shorter step; the drift continues
    from the present position with the corrected velocity.
    """
    C = W.C
    length = ticks(level)
    end = (tau // length + 1) * length
    if end >= C[CT1, c]:
        return False
    lo, hi = chunk_range(c, n, chunk)
    half = 0.5 * ((end - C[CT0, c]) * dtick)
    since = (tau - C[CTB, c]) * dtick
    _opening_kick(W, lo, hi, half, since, False)
    C[CTB, c] = tau
    C[CT1, c] = end
    C[CLEV, c] = level
    return True


@njit(cache=True, error_model="numpy")
def wake_neighbours(W, tau, dtick, first, n, chunk):
    """Enforce the step ratio outwards from chunk ``first``: wake every chunk too slow for its neighbour."""
    C = W.C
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
            if not _wake(W, tau, dtick, nb, allowed, n, chunk):
                break
            woken += 1
            c = nb
    return woken


@njit(cache=True, error_model="numpy")
def _reflect(W, count):
    """The shells among the first ``count`` that moved through the centre, reflected (physics.through_centre):
    their predicted position and velocity, their u_half, and the drift and the acceleration that a repeated
    prediction of this substep (wider rings, more ghosts) starts from, so that it predicts the reflected
    shell."""
    E, H, D, Q = W.E, W.H, W.D, W.Q
    for i in range(count):
        if E[SR, i] < 0.0:
            D[DR, i] = -D[DR, i]
            D[DV, i] = -D[DV, i]
            Q[QU, i] = -Q[QU, i]
    through_centre(E[SR], E[SU], H[HU], count)


@njit(cache=True, error_model="numpy")
def _mark_rings(marks, ring):
    """Mark the rings around the active chunks (marked 1): 2 density, 3 positions and h, 4 positions."""
    nc = marks.size
    for c in range(nc):
        if marks[c] > ACTIVE_CHUNK:
            marks[c] = 0
    for c in range(nc):
        if marks[c] == ACTIVE_CHUNK:
            for mark, width in ((DENSITY_RING, ring), (GEOMETRY_RING, 2 * ring), (POSITION_RING, 2 * ring + 1)):
                for nb in range(max(0, c - width), min(nc, c + width + 1)):
                    if marks[nb] == 0 or marks[nb] > mark:
                        marks[nb] = mark


def _block_substep(work, scheme, ends_now, eos_params, clock):
    """Advance the chunks whose steps end at tick ``clock.tau`` (see the module docstring).

    ``work``: the arrays of :class:`BlockWork` (S, Q hold every particle's
    state and rates at the end of its last step, H its u_half and e_half, D
    its drift, C the chunks' ticks and levels; the rest is scratch), as a
    plain tuple; ``scheme``, ``ends_now``, ``clock``: the
    :class:`~sph1d.sph.layout.Scheme`, :class:`~sph1d.sph.layout.Ends` and
    :class:`~sph1d.sph.layout.Clock`, as plain tuples.  ``clock.ring`` is
    the width of the rings in chunks (1 if no particle reaches farther than
    a chunk).  Writes the report (slots of sph.layout); returns OK, GROW,
    SUSPECT, COLLAPSE or WALL_TOO_CLOSE.
    """
    W = BlockWork(*work)
    P = Scheme(*scheme)
    ends = Ends(*ends_now)
    tau, dtick, delta, dt_floor, ring = Clock(*clock)
    S, C, E, X, reach = W.S, W.C, W.E, W.X, W.reach
    levels, marks, report = W.levels, W.marks, W.report
    chunk = P.chunk
    n = S.shape[1]
    nc = C.shape[1]
    # -- the active chunks and their rings
    for c in range(nc):
        marks[c] = ACTIVE_CHUNK if C[CT1, c] == tau else 0
    while True:
        _mark_rings(marks, ring)
        for c in range(nc):
            if marks[c] > 0:
                predict(W, P, tau, dtick, c, n, chunk, marks[c] == ACTIVE_CHUNK)
        r = E[SR]
        if P.centre and r[0] < 0.0 and marks[0] == ACTIVE_CHUNK:  # as the leapfrog does, before h
            _reflect(W, min(chunk, n))
        # h for the chunks of the geometry ring (a particle at the end of a run of marks uses its outer neighbour)
        first_gap, last_gap = end_gaps(P, r, ends)
        for c in range(nc):
            if ACTIVE_CHUNK <= marks[c] <= GEOMETRY_RING:
                lo, hi = chunk_range(c, n, chunk)
                spacing_lengths(P, r, E[SH], first_gap, last_gap, lo, hi)
        # ghosts, from the chunks at the ends (if they are in the rings)
        n_left = 0
        n_right = 0
        if P.left == MIRROR and ACTIVE_CHUNK <= marks[0] <= GEOMETRY_RING:
            lo = 0
            hi = chunk_range(min(nc - 1, 2 * ring), n, chunk)[1]
            reach_left = wall_reach(r, E[SH], ends.x_left, True, lo, hi)
            n_left = min(wall_needed(r, E[SH], ends.x_left, True, reach_left, lo, hi), n)
        if P.right == MIRROR and ACTIVE_CHUNK <= marks[nc - 1] <= GEOMETRY_RING:
            lo = chunk_range(max(0, nc - 1 - 2 * ring), n, chunk)[0]
            hi = n
            reach_right = wall_reach(r, E[SH], ends.x_right, False, lo, hi)
            n_right = min(wall_needed(r, E[SH], ends.x_right, False, reach_right, lo, hi), n)
        report[NEED_LEFT] = n_left
        report[NEED_RIGHT] = n_right
        nx = n_left + n + n_right
        if nx > X.shape[1]:
            return GROW
        if NU > 0 and n_left > 0 and 2.0 * ends.x_left - r[n_left - 1] <= 0.0:
            return WALL_TOO_CLOSE
        # the geometry of the rings in X, and the reach of every particle in them
        for c in range(nc):
            lo, hi = chunk_range(c, n, chunk)
            if ACTIVE_CHUNK <= marks[c] <= GEOMETRY_RING:
                fill_geometry(X, E, n_left, NU, lo, hi)
            elif marks[c] == POSITION_RING:
                for i in range(lo, hi):  # positions only: where the reach of the ring ends
                    X[XR, n_left + i] = E[SR, i]
        if n_left or n_right:
            fill_ghosts(X, E, n_left, n_right, P, ends)
        too_far = False
        g = 0
        for c in range(nc):
            if ACTIVE_CHUNK <= marks[c] <= GEOMETRY_RING:
                lo, hi = chunk_range(c, n, chunk)
                rlo, rhi = _run_bounds(marks, c, n, chunk, n_left, nx, POSITION_RING)
                best, touched = own_reach(X, reach, lo + n_left, hi + n_left, rlo, rhi, nx)
                g = max(g, best)
                too_far |= touched
        if n_left:
            best, touched = own_reach(X, reach, 0, n_left, 0, chunk_range(min(nc - 1, 2 * ring), n, chunk)[1] + n_left, nx)
            g = max(g, best)
        if n_right:
            best, touched = own_reach(X, reach, n_left + n, nx, chunk_range(max(0, nc - 1 - 2 * ring), n, chunk)[0] + n_left,
                                      nx, nx)
            g = max(g, best)
        if (g < ring * chunk and not too_far) or ring >= nc:
            break
        ring += 1  # some particle reaches farther than the rings: widen them and start again
    report[RING] = ring
    # -- density, EOS and the fields in X, on the density ring (and the active chunks), the chunks side by side
    tasks = np.empty((3, nc), dtype=np.int64)  # the work of one thread: chunk, first particle, end
    count = 0
    for c in range(nc):
        if ACTIVE_CHUNK <= marks[c] <= DENSITY_RING:
            lo, hi = chunk_range(c, n, chunk)
            if marks[c] == DENSITY_RING:
                # only the particles within g of an active one: the others' densities are not read
                lo, hi = _near_active(marks, c, n, chunk, g, ring)
            if hi > lo:
                tasks[0, count], tasks[1, count], tasks[2, count] = c, lo, hi
                count += 1
    for p in prange(count):
        _chunk_density(W, P, eos_params, tasks[0, p], tasks[1, p], tasks[2, p], g, n_left, nx)
    if n_left or n_right:
        fill_ghosts(X, E, n_left, n_right, P, ends)
    # -- rates, closing kick, EOS and checks of the active chunks side by side, then summed in order
    count = 0
    for c in range(nc):
        if marks[c] == ACTIVE_CHUNK:
            lo, hi = chunk_range(c, n, chunk)
            tasks[0, count], tasks[1, count], tasks[2, count] = c, lo, hi
            count += 1
    sums = np.empty((2, count))  # the work of the wall forces on each active chunk
    flags = np.empty(count, dtype=np.int64)  # its failed checks
    wanted = np.empty(count)  # the smallest step its particles ask for
    where = np.empty(count, dtype=np.int64)  # the particle that asks for it
    into = (sums, flags, wanted, where)
    for p in prange(count):
        _chunk_close(W, P, eos_params, p, tasks[0, p], tasks[1, p], tasks[2, p], g, n_left, nx, dtick, into)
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
            if 0 <= nb < nc and marks[nb] != ACTIVE_CHUNK:
                level = max(level, C[CLEV, nb] - SPREAD)
        levels[c] = level  # before the neighbours that end now are known
    # positions in the rings must stay ordered
    for c in range(nc):
        if marks[c] > 0:
            lo, hi = chunk_range(c, n, chunk)
            for i in range(max(lo, 1), hi):
                if marks[(i - 1) // chunk] > 0 and not (E[SR, i] - E[SR, i - 1] > 0.0):
                    bad |= NOT_ORDERED
    report[ACTIVE] = active
    report[COLLAPSED_AT] = collapse
    report[WORK_LEFT] = work_left
    report[WORK_RIGHT] = work_right
    if collapse >= 0:
        return COLLAPSE
    # -- open the next steps: the active chunks agree among themselves, then wake slow neighbours
    changed = True
    while changed:
        changed = False
        for c in range(nc):
            if marks[c] != ACTIVE_CHUNK:
                continue
            level = levels[c]
            for nb in (c - 1, c + 1):
                if 0 <= nb < nc and marks[nb] == ACTIVE_CHUNK:
                    level = max(level, levels[nb] - SPREAD)
            while level < LEVELS and tau % ticks(level) != 0:
                level += 1
            if level != levels[c]:
                levels[c] = level
                changed = True
    for c in range(nc):
        if marks[c] == ACTIVE_CHUNK:
            level = levels[c]
            if level > LEVELS:
                report[COLLAPSED_AT] = chunk_range(c, n, chunk)[0]
                return COLLAPSE
            open_step(W, tau, dtick, c, level, n, chunk, True)
    for c in range(nc):
        if marks[c] == ACTIVE_CHUNK:
            wake_neighbours(W, tau, dtick, c, n, chunk)
    next_tick = C[CT1, 0]
    finest = 0
    for c in range(nc):
        next_tick = min(next_tick, C[CT1, c])
        finest = max(finest, C[CLEV, c])
    report[NEXT_TICK] = next_tick
    report[FINEST] = finest
    return SUSPECT if bad else OK


@njit(cache=True, error_model="numpy")
def _chunk_spans(W, c, lo, hi, g, n, chunk, n_left, nx):
    """The spans (sph.neighbours.spans) of particles lo..hi-1 of chunk c within the run of ring chunks, and k_max."""
    rlo, rhi = _run_bounds(W.marks, c, n, chunk, n_left, nx, GEOMETRY_RING)
    k_max = offsets_needed(W.reach, lo + n_left, hi + n_left, g, rlo, rhi)
    out = np.empty((2, 2 * k_max + 1), dtype=np.int64)
    spans(W.X, W.reach, lo + n_left, hi + n_left, k_max, nx, out)
    return out, k_max


@njit(cache=True, error_model="numpy")
def _chunk_density(W, P, eos_params, c, lo, hi, g, n_left, nx):
    """Summation density, EOS and the fields in X of particles lo..hi-1 of chunk c (writes only their entries)."""
    n = W.S.shape[1]
    chunk_spans, k_max = _chunk_spans(W, c, lo, hi, g, n, P.chunk, n_left, nx)
    tile_density(W.X, W.E[SRHO], W.K, chunk_spans, nx, n_left, lo, hi, k_max, P)
    eos_rows(P, eos_params, W.E, lo, hi)
    fill_fields(W.X, W.E, n_left, lo, hi)


@njit(cache=True, error_model="numpy")
def _chunk_close(W, P, eos_params, p, c, lo, hi, g, n_left, nx, dtick, into):
    """End the step of active chunk c (particles lo..hi-1): rates, closing kick, EOS, checks (only their entries).

    Into entry p of ``into`` = (sums, flags, wanted, where): sums[:, p] the
    work of the wall forces, flags the failed checks, wanted the smallest
    step a particle asks for, where that particle.
    """
    sums, flags, wanted, where = into
    S, Q, H, C, E, QN = W.S, W.Q, W.H, W.C, W.E, W.QN
    n = S.shape[1]
    chunk_spans, k_max = _chunk_spans(W, c, lo, hi, g, n, P.chunk, n_left, nx)
    tile_rates(W.X, QN, W.pairs, W.K, chunk_spans, nx, n_left, n_left + n, lo, hi, k_max, P)
    half = 0.5 * ((C[CT1, c] - C[CT0, c]) * dtick)
    # one loop per kind of work, each over contiguous rows (SIMD code where it has no running sum)
    work_left = 0.0
    work_right = 0.0
    for i in range(lo, hi):
        work_left += half * (Q[QPL, i] + QN[QPL, i])
        work_right += half * (Q[QPR, i] + QN[QPR, i])
    for i in range(lo, hi):
        S[SR, i] = E[SR, i]
        S[SU, i] = H[HU, i] + half * QN[QU, i]
        S[SE, i] = H[HE, i] + half * QN[QE, i]
        S[SRHO, i] = E[SRHO, i]
        S[SH, i] = E[SH, i]
        S[SS, i] = E[SS, i]
    for row in range(QN.shape[0]):
        for i in range(lo, hi):
            Q[row, i] = QN[row, i]
    sums[0, p] = work_left
    sums[1, p] = work_right
    eos_rows(P, eos_params, S, lo, hi)
    want = W.want
    bad = 0
    for i in range(lo, hi):
        want[i] = _dt_wanted(P, S, Q, i)
    for i in range(lo, hi):
        bad |= checks(P, S[SR, i], S[SU, i], S[SRHO, i], S[SE, i], S[SP, i])
    dt_want = np.inf
    at = lo
    for i in range(lo, hi):  # the first particle that asks for the smallest step
        if want[i] < dt_want:
            dt_want = want[i]
            at = i
    flags[p] = bad
    wanted[p] = dt_want
    where[p] = at


@njit(cache=True, error_model="numpy")
def _near_active(marks, c, n, chunk, g, ring):
    """The particles of ring chunk c within g (in index) of an active chunk: (lo, hi)."""
    nc = marks.size
    lo, hi = chunk_range(c, n, chunk)
    first = hi
    last = lo
    for other in range(max(0, c - ring), min(nc, c + ring + 1)):
        if marks[other] != ACTIVE_CHUNK:
            continue
        a, b = chunk_range(other, n, chunk)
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
    while a > 0 and ACTIVE_CHUNK <= marks[a - 1] <= deepest:
        a -= 1
    b = c
    while b < nc - 1 and ACTIVE_CHUNK <= marks[b + 1] <= deepest:
        b += 1
    rlo = 0 if a == 0 else chunk_range(a, n, chunk)[0] + n_left
    rhi = nx if b == nc - 1 else chunk_range(b, n, chunk)[1] + n_left
    return rlo, rhi


@njit(cache=True, error_model="numpy")
def start_levels(work, scheme, tau, dtick, delta):
    """Open the first steps of a top step: each chunk's level from its limits, then the step ratio.

    Returns the finest level (LEVELS + 1 if some chunk needs a step finer than the finest).
    """
    W = BlockWork(*work)
    P = Scheme(*scheme)
    C, levels, chunk = W.C, W.levels, P.chunk
    n = W.S.shape[1]
    nc = C.shape[1]
    for c in range(nc):
        lo, hi = chunk_range(c, n, chunk)
        dt_want = np.inf
        for i in range(lo, hi):
            dt_want = min(dt_want, _dt_wanted(P, W.S, W.Q, i))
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
        open_step(W, tau, dtick, c, min(levels[c], LEVELS), n, chunk, True)
    return worst


def _block_run(work, scheme, ends_now, eos_params, clock, end, max_substeps, totals):
    """Up to ``max_substeps`` substeps of :func:`_block_substep` from ``clock.tau``, with boundaries and EOS
    fixed in time.

    Stops early at tick ``end`` or at a status other than OK.  ``totals``
    receives the tick of the last substep, the substeps done, the active
    particles, the work of each end, the finest level and the ring (slots of
    sph.layout); returns the last status.
    """
    report = BlockWork(*work).report
    tau, dtick, delta, dt_floor, ring = clock
    totals[SUBSTEPS] = 0.0
    totals[UPDATES] = 0.0
    totals[TOTAL_LEFT] = 0.0
    totals[TOTAL_RIGHT] = 0.0
    totals[FINEST_LEVEL] = 0.0
    status = OK
    while True:
        status = _block_substep(work, scheme, ends_now, eos_params, (tau, dtick, delta, dt_floor, ring))
        totals[LAST_TICK] = tau
        if status != OK:
            break
        ring = max(1, np.int64(report[RING]))
        totals[SUBSTEPS] += 1.0
        totals[UPDATES] += report[ACTIVE]
        totals[TOTAL_LEFT] += report[WORK_LEFT]
        totals[TOTAL_RIGHT] += report[WORK_RIGHT]
        totals[FINEST_LEVEL] = max(totals[FINEST_LEVEL], report[FINEST])
        totals[LAST_RING] = ring
        if tau == end or totals[SUBSTEPS] >= max_substeps:
            break
        tau = np.int64(report[NEXT_TICK])
    return status


def block_steps(constants, parallel: bool):
    """(substep, run): :func:`_block_substep` and :func:`_block_run` compiled for the loop constants of a run
    (sph.variants); with ``parallel`` the densities and rates of a substep's chunks side by side on threads
    (the same numbers bit for bit)."""
    suffix = "_parallel" if parallel else ""
    substep = specialised(_block_substep, constants, name="block_substep" + suffix, parallel=parallel)
    return substep, specialised(_block_run, constants, name="block_run" + suffix, _block_substep=substep)
