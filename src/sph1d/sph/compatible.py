"""The compatible energy update (Owen 2014): the internal energy gains exactly the work of the pair forces.

A rate evaluation at the velocities u* (the leapfrog's predicted ones)
gives, pair by pair (:mod:`sph1d.sph.physics`), de_i = sum_j (s_ij u*_i +
c_ij u*_j) + conduction.  A kick of length tau changes the kinetic energy
by sum_i m_i ubar_i du_i tau exactly, ubar the kick's time-centred
velocity.  With the pair terms taken at ubar instead of u*,

    de_i(ubar) = de_i(u*) + s_i delta_i + sum_j c_ij delta_j,   delta = ubar - u*,   s_i = sum_j s_ij,

the two particles of a pair gain together, in kinetic and internal energy,
exactly nothing wherever the semi-discrete pair terms conserve energy (the
averaged kernels, every planar pair): total energy then changes by the
work of the ghosts alone, to round-off, whatever the time step.  A ghost's
delta is its particle's, mirrored like the velocity (w = r^nu u changes
sign; the wall's own change of velocity within a kick is left out), so
that a fixed wall does no work, to round-off, in this update too.

Kick-drift-kick with step tau: the closing kick has ubar = u_half + tau/4 a,
delta_b = ubar - u*; the next opening kick, of step tau', ubar = u + tau'/4 a,
so delta = (u - u*) + tau'/4 a with u - u* = delta_b + tau/4 a.  Euler: the
evaluation is at the final velocities (u* = u) and ubar = u + tau'/2 a.
Every evaluation therefore needs two gathers, G_b = sum_j c_ij delta_b,j and
G_a = sum_j c_ij a_j, and then (rows of sph.layout)::

    closing kick:  de_i = QE + delta_b QS + G_b
    opening kick:  de_i = QEO + (tau'/4) QEK   (Euler: tau'/2)
    QEO = QE + (delta_b + tau/4 a) QS + G_b + tau/4 G_a,   QEK = a QS + G_a

and the ghosts' power moves with delta in the same way (QKL, QKR).
"""

from __future__ import annotations

from numba import njit

from sph1d.sph.layout import MIRROR, QE, QEK, QEO, QKL, QKR, QPL, QPR, QS, QU, XRNU


ROUND_OFF = 1e-12  # of the kinetic energy: how negative a cold particle's e may come out of the update


@njit(cache=True, error_model="numpy", inline="always")
def floor(e, u):
    """e, or 0 where it is negative by round-off only: the update adds differences of kinetic energies,
    so a cold gas (e = 0) can come out at -1e-17 u^2; anything more negative stays (and fails the checks)."""
    return 0.0 if (e < 0.0 and e >= -ROUND_OFF * 0.5 * u * u) else e


@njit(cache=True, error_model="numpy")
def shifts(D, Q, H, S_u, first, lo, hi, dt, leapfrog):
    """D[0] = delta_b, D[1] = a of the real particles lo..hi-1 (columns first + i of D).

    ``H`` holds u_half (the leapfrog), ``S_u`` the velocities of the
    evaluation; Euler: delta_b = 0.
    """
    for i in range(lo, hi):
        a = Q[QU, i]
        D[0, first + i] = H[i] + 0.25 * dt * a - S_u[i] if leapfrog else 0.0
        D[1, first + i] = a


@njit(cache=True, error_model="numpy")
def ghost_shifts(D, X, P, first, n, nx):
    """delta and a of the ghosts (the columns of D before first and from first + n up to nx), mirrored as
    their velocities are (sph.ghosts): -(r_k / r_g)^nu times their particle's at a wall, the same if periodic."""
    for g in range(first):
        k = first - 1 - g if P.left == MIRROR else n - first + g
        factor = -X[XRNU, k + first] / X[XRNU, g] if P.left == MIRROR else 1.0
        D[0, g] = factor * D[0, first + k]
        D[1, g] = factor * D[1, first + k]
    for g in range(nx - first - n):
        k = n - 1 - g if P.right == MIRROR else g
        x = first + n + g
        factor = -X[XRNU, k + first] / X[XRNU, x] if P.right == MIRROR else 1.0
        D[0, x] = factor * D[0, first + k]
        D[1, x] = factor * D[1, first + k]


@njit(cache=True, error_model="numpy")
def gathers(C, D, Q, first, nx, lo, hi):
    """G_b = sum_j c_ij delta_b,j into Q[QEO], G_a = sum_j c_ij a_j into Q[QEK], real particles lo..hi-1.

    C[K + k, i] is c_ij of j = i + k (columns of X: first + i + k), K = (rows of C - 1) / 2.
    """
    half = (C.shape[0] - 1) // 2
    for i in range(lo, hi):
        x = first + i
        g_b = 0.0
        g_a = 0.0
        for k in range(max(-half, -x), min(half, nx - 1 - x) + 1):
            c = C[half + k, i]
            g_b += c * D[0, x + k]
            g_a += c * D[1, x + k]
        Q[QEO, i] = g_b
        Q[QEK, i] = g_a


@njit(cache=True, error_model="numpy")
def finish(Q, D, e_half, e, u, first, lo, hi, dt, leapfrog, uses_energy):
    """The closing kick e = e_half + dt/2 de (leapfrog; ``u``: the velocities, for :func:`floor`) and the
    opening rates QEO, QEK of particles lo..hi-1, from the gathers (see the module docstring)."""
    quarter = 0.25 * dt
    for i in range(lo, hi):
        if not uses_energy:
            Q[QEO, i] = 0.0
            Q[QEK, i] = 0.0
            continue
        delta = D[0, first + i]
        a = Q[QU, i]
        s = Q[QS, i]
        g_b = Q[QEO, i]
        g_a = Q[QEK, i]
        if leapfrog:
            e[i] = floor(e_half[i] + 0.5 * dt * (Q[QE, i] + delta * s + g_b), u[i])
            Q[QEO, i] = Q[QE, i] + (delta + quarter * a) * s + g_b + quarter * g_a
        else:
            Q[QEO, i] = Q[QE, i]
        Q[QEK, i] = a * s + g_a


@njit(cache=True, error_model="numpy")
def powers(Q, C, D, m, first, n, nx, lo, hi, dt, leapfrog):
    """The ghosts' power of particles lo..hi-1 (masses m): (closing left, right, opening left, right, kick
    left, right); the next opening kick of step tau' has the power opening + tau'/4 kick (Euler: tau'/2).

    Particle i gains m_i (ubar_i du_i + de_i(ubar)) from the ghost pairs: at u* the rows QPL, QPR,
    then (du_i + s_i) m_i delta_i (rows QKL, QKR) and m_i sum_g c_ig delta_g.
    """
    quarter = 0.25 * dt
    half = (C.shape[0] - 1) // 2
    close_l = close_r = open_l = open_r = kick_l = kick_r = 0.0
    for i in range(lo, hi):
        x = first + i
        delta = D[0, x]
        a = Q[QU, i]
        shift = delta + quarter * a if leapfrog else 0.0  # u - u*
        close_l += Q[QPL, i] + delta * Q[QKL, i]
        close_r += Q[QPR, i] + delta * Q[QKR, i]
        open_l += Q[QPL, i] + shift * Q[QKL, i]
        open_r += Q[QPR, i] + shift * Q[QKR, i]
        kick_l += a * Q[QKL, i]
        kick_r += a * Q[QKR, i]
        if x - half < first or x + half >= first + n:  # a ghost may be a neighbour
            for k in range(max(-half, -x), min(half, nx - 1 - x) + 1):
                j = x + k
                if first <= j < first + n:
                    continue
                c = m[i] * C[half + k, i]
                shift_j = D[0, j] + quarter * D[1, j] if leapfrog else 0.0
                if j < first:
                    close_l += c * D[0, j]
                    open_l += c * shift_j
                    kick_l += c * D[1, j]
                else:
                    close_r += c * D[0, j]
                    open_r += c * shift_j
                    kick_r += c * D[1, j]
    return close_l, close_r, open_l, open_r, kick_l, kick_r
