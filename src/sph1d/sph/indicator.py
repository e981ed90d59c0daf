"""The shock indicator of Cullen & Dehnen (2010): div u and its Lagrangian rate D(div u)/Dt per particle.

In a flow with planar, cylindrical or spherical symmetry the velocity
gradient is diag(du/dr, u/r, u/r) (nu entries u/r), and with
D(du/dr)/Dt = da/dr - (du/dr)^2, D(u/r)/Dt = a/r - (u/r)^2 (a = du/dt)::

    div u        = du/dr + nu u/r
    D(div u)/Dt  = da/dr + nu a/r - (du/dr)^2 - nu (u/r)^2

The slopes du/dr and da/dr of particle i are those of the weighted
least-squares line through its neighbours within the kernel's support,
|r_j - r_i| < 2 h_i::

    g_i = sum_j w_ij (f_j - f_i)(r_j - r_i) / sum_j w_ij (r_j - r_i)^2,   w_ij = (1 - (r_j - r_i)^2 / (2 h_i)^2)^2

exact for a linear f on any spacing (for any positive weights; this one
is smooth and costs no kernel call), one-sided at the ends (no ghosts).
The particles stay in order, so the neighbours are the index runs on
either side of i.  a is the acceleration of the rates (du/dt, the ends'
ghosts included), so the indicator needs no state of its own: no further
pair sum, nothing more in a file or a restart.  In the block steps a
neighbour's u and a are those of its last step's end.
"""

from __future__ import annotations

from numba import njit

from sph1d.sph.kernels import SUPPORT
from sph1d.sph.layout import QU, SH, SR, SU


@njit(cache=True, error_model="numpy")
def slopes(S, Q, i):
    """(du/dr, da/dr) of particle i: the weighted least-squares slopes through its neighbours (module doc)."""
    r, u, a, reach = S[SR, i], S[SU, i], Q[QU, i], SUPPORT * S[SH, i]
    n, scale = S.shape[1], 1.0 / (reach * reach)
    xx = xu = xa = 0.0
    for step in (-1, 1):
        j = i + step
        while 0 <= j < n and abs(S[SR, j] - r) < reach:
            dx = S[SR, j] - r
            w = 1.0 - dx * dx * scale
            w *= w
            xx += w * dx * dx
            xu += w * dx * (S[SU, j] - u)
            xa += w * dx * (Q[QU, j] - a)
            j += step
    if not xx > 0.0:  # no neighbour within reach
        return 0.0, 0.0
    return xu / xx, xa / xx


@njit(cache=True, error_model="numpy")
def divergence_and_rate(S, Q, i, nu):
    """(div u, D(div u)/Dt) of particle i (module doc)."""
    du, da = slopes(S, Q, i)
    if nu == 0:
        return du, da - du * du
    r = S[SR, i]
    ur, ar = S[SU, i] / r, Q[QU, i] / r
    return du + nu * ur, da + nu * ar - du * du - nu * ur * ur
