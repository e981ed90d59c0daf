"""The SPH physics, each formula once: the pair terms, the viscosity, the signal speed, XSPH,
the smoothing length, the time-step limits, the checks and the reflection at the centre.

Every loop of sph1d inlines these functions: the readable gather loops
(:mod:`sph1d.sph.gather`), the vectorised offset-major loops
(:mod:`sph1d.sph.tiles`), the fused step (:mod:`sph1d.sph.fused`) and the
block substeps (:mod:`sph1d.sph.substeps`).  A change of a formula is a
change here.

Notation (see :mod:`sph1d.state`): r position, u velocity, rho density, p
pressure, c sound speed, h smoothing length, m mass per unit angle,
mu = m / r^nu the linear mass, w = r^nu u, A = p / rho^2, h_ij = (h_i + h_j)/2,
dW = dW(r_i - r_j; h_ij)/dr_i.  The parameters are those of the record
:class:`sph1d.sph.layout.Scheme` (alpha, beta, eta, xsph, ...).

Classical pair (Zubov & Lebedev, eqs. 2–4), for the paper's formulation::

    drho_i/dt = sum_j mu_j ((r_i/r_j)^nu u_i - u_j) dW
    du_i/dt   = -sum_j mu_j (A_i + A_j + Pi_ij) dW
    de_i/dt   = sum_j mu_j ((r_i/r_j)^nu u_i - u_j) (A_i + Pi_ij/2) dW

Note ((r_i/r_j)^nu u_i - u_j) = (w_i - w_j) / r_j^nu.  For nu > 0 these
pair terms do not cancel in sum_i m_i (u_i du_i/dt + de_i/dt): the paper's
scheme does not conserve total energy exactly.

With the shell/ring-averaged kernel K(r_i, r_j; h_ij) of
:mod:`sph1d.sph.averaged` in place of mu_j W (Omang, Børve & Trulsen 2006),
from the Lagrangian with rho_i = sum_j m_j K(r_i, r_j) (self term included)::

    drho_i/dt = sum_j m_j (u_i dK/dr_i + u_j dK/dr_j)
    du_i/dt   = -sum_j m_j (A_i + A_j + Pi_ij) dK/dr_i
    de_i/dt   = sum_j m_j (A_i + Pi_ij/2) (u_i dK/dr_i + u_j dK/dr_j)

The paper switches particle by particle (r_i < axis_factor h_i; the paper
has axis_factor = 2); the Omang formulation uses K everywhere.  K is
symmetric in (r_i, r_j) and h_ij is symmetric, so with K everywhere the pair
terms cancel in sum_i m_i (u_i du_i/dt + de_i/dt): total energy is conserved
by the semi-discrete scheme in every geometry.

Artificial viscosity (Kuropatenko, in the paper's form)::

    Pi_ij = s_ij (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij   if (w_i - w_j)(r_i - r_j) < 0
    mu_ij = h_ij (w_i - w_j)(r_i - r_j) / (rbar_ij^nu ((r_i - r_j)^2 + eta^2 h_ij^2))

with pair means c_ij, rho_ij, rbar_ij, s_ij.  s_i is each particle's
viscosity switch: 1 without it; with ``switch_floor`` < 1 it decays toward
that floor where the gas is not compressed and rises toward 1 where it is
(Morris & Monaghan 1997, :func:`switched`), or where the compression grows,
as a shock arrives (Cullen & Dehnen 2010, :func:`indicated`, with the rate
of div u of :mod:`sph1d.sph.indicator`).  The signal speed keeps the
full alpha and beta, so that the time step does not depend on the switch.
For a pair that uses the averaged
kernel, "approaching" means that the pair's mutual density grows,
u_i dK/dr_i + u_j dK/dr_j > 0, which makes its viscous heating
(Pi/2)(u_i dK/dr_i + u_j dK/dr_j) positive; the paper's criterion on w does
not, and lets cold gas near the axis cool below zero.  A near-axis shell
also closes on itself: its far side, at -r_i, moves at -u_i, and its self
pair gets the viscosity of that approach (mu_ii = h (2u_i)(2r_i) /
((2r_i)^2 + eta^2 h^2)), which conserves energy like any pair term and
stops a cold shell from passing through the centre.  The paper prints the
denominator as rbar^nu (r_i - r_j)^2 + eta^2 h^2, which for nu > 0 adds
terms of different dimensions; with rbar^nu factored out mu_ij is a
velocity in every geometry.  For nu = 0 both agree.

The jump of w = r^nu u is not zero in a uniform flow toward the axis
(w_i - w_j ~ nu u (r_i - r_j) / r): the paper's viscosity heats gas that
only converges, e.g. the cold inflow of Noh's problem, whose entropy then
stays too high behind the shock.  The ``radial`` viscosity measures the jump
of u instead (the Monaghan & Gingold 1983 form, as spherical SPH codes use
it), mu_ij = h (u_i - u_j)(r_i - r_j) / ((r_i - r_j)^2 + eta^2 h^2) where
(u_i - u_j)(r_i - r_j) < 0, and keeps the paper's test of compression on
top, so that its heating stays positive.  For nu = 0 both are one formula.
In a pair with the averaged kernel it also weights the viscous force toward
the outer particle, as LLNL Spheral's spherical SPH does (measured there
and here to sharpen a converging shock)::

    du_i/dt = -sum_j m_j (A_i + A_j + 2 f_i Pi_ij) dK/dr_i,   f_i = r_j / (r_i + r_j)
    de_i/dt = sum_j m_j (A_i (u_i dK/dr_i + u_j dK/dr_j) + Pi_ij (f_i u_i dK/dr_i + f_j u_j dK/dr_j))

which keeps the pair's energy exact (f_i + f_j = 1), with the test of
compression on f_i u_i dK/dr_i + f_j u_j dK/dr_j, so that the heating stays
positive; the self pair of a
shell closing on itself is weighted by W(2 r_i) / W(0), so that it acts
only where the kernel reaches the far side (r_i < h).
Artificial conductivity (Price 2008), alpha_c = ``conductivity``, with the
signal speed of the pressure jump, v_c = sqrt(|p_i - p_j| / rho_ij), so that
it vanishes in a contact at equal pressure and smooths the energy where
the SPH pressure blips::

    de_i/dt += alpha_c v_c (e_i - e_j) G_ij / rho_ij
    G_ij = (rbar / r_i)^nu mu_j dW/d|r_i - r_j|     (classical pairs)
    G_ij = -m_j |dK/dr_i - dK/dr_j| / 2             (averaged kernels)

m_i G_ij is symmetric in i and j (G <= 0), so the heat that leaves one
particle of a pair enters the other: total energy is unchanged in every
geometry and formulation.

XSPH (Monaghan 1989)::

    dr_i/dt = u_i + eps sum_j (mu_j / rho_ij) (u_j - u_i) W_ij

Signal speed and time step (Monaghan 1992, with a relative-velocity and a
compression limit)::

    v_i = max( c_i (1 + 1.2 alpha) + 1.2 beta max_j |mu_ij|,  max_j |u_i - u_j| )
    dt  = min_i min( courant h_i / v_i,  force_factor sqrt(h_i / |du_i/dt|),
                     courant rho_i / |drho_i/dt| )

Smoothing length from the particle spacing: h_i = h_factor * 2 a b / (a + b)
with a, b the distances to the two neighbours (their harmonic mean).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from sph1d.names import FORMULATIONS, VISCOSITIES
from sph1d.sph.averaged import averaged_kernel
from sph1d.sph.kernels import SIGMA, power, shape
from sph1d.sph.layout import (
    NEGATIVE_ENERGY, NOT_FINITE, NOT_POSITIVE, XA, XC, XE, XH, XM, XMU, XP, XR, XRHO, XRNU, XS, XU, XW,
)
from sph1d.sph.variants import FORMULATION, KERNEL, NU, SWITCH

PAPER = FORMULATIONS.code("paper")
OMANG = FORMULATIONS.code("omang")
RADIAL = VISCOSITIES.code("radial")


@njit(cache=True, error_model="numpy", inline="always")
def near_axis(P, r, h):
    """True where particle i uses the averaged kernel as its own formula (every particle of Omang's)."""
    if NU == 0:
        return False
    if FORMULATION == OMANG:
        return True
    return r < P.axis_factor * h


@njit(cache=True, error_model="numpy", inline="always")
def interact(d, hij):
    """The pair test of every loop: |r_i - r_j| < 2 h_ij."""
    return not (abs(d) >= 2.0 * hij)


@njit(cache=True, error_model="numpy", inline="always")
def pair_mu(P, d, hij, dw, du, rbar_nu):
    """mu_ij (<= 0) of a pair that the compression test has found approaching.

    paper:  mu = -h |(w_i - w_j)(r_i - r_j)| / (rbar^nu ((r_i - r_j)^2 + eta^2 h^2))
    radial: mu = h (u_i - u_j)(r_i - r_j) / ((r_i - r_j)^2 + eta^2 h^2) where (u_i - u_j)(r_i - r_j) < 0, else 0
    """
    soft = d * d + P.eta * P.eta * hij * hij
    if P.viscosity == RADIAL:
        return hij * du * d / soft if du * d < 0.0 else 0.0
    return -abs(hij * dw * d) / (rbar_nu * soft)


@njit(cache=True, error_model="numpy", inline="always")
def conduction(P, p, rhoij, grad):
    """The conductive heating of i by j and its signal speed: (alpha_c v_c (e_i - e_j) grad / rho_ij, v_c),
    v_c = sqrt(|p_i - p_j| / rho_ij) (Price 2008).

    ``grad`` (<= 0) is the pair's kernel derivative with the mass of j; m_i grad is
    symmetric in i and j, so that the pair's heat leaves one particle and enters the other.
    """
    vc = math.sqrt(abs(p.pi - p.pj) / rhoij)
    return P.conductivity * vc * (p.ei - p.ej) * grad / rhoij, vc


@njit(cache=True, error_model="numpy", inline="always")
def viscosity(P, mu, cij, rhoij, sij):
    """Pi_ij = s_ij (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij, s_ij = (s_i + s_j) / 2 the pair's viscosity switch."""
    return sij * ((-P.alpha * cij * mu + P.beta * mu * mu) / rhoij)


@njit(cache=True, error_model="numpy", inline="always")
def switched(P, s, compression, rho, h, c, dt):
    """The viscosity switch s of a particle after dt (Morris & Monaghan 1997, with the source of Rosswog 2000)::

        ds/dt = -(s - s_min) / tau + S (1 - s),   tau = h / (l c),   S = max(-div u, 0) = max(drho/dt / rho, 0)

    (s_min = ``switch_floor``, l = ``switch_decay``), solved exactly with tau and S frozen over the step:
    s -> s_eq + (s - s_eq) exp(-(1/tau + S) dt), s_eq = (s_min/tau + S) / (1/tau + S), except that s
    below s_eq rises to it at once (as Cullen & Dehnen 2010 raise alpha to their local value): a shock
    meets its full viscosity when it arrives, and s decays to s_min within a few tau behind it.
    """
    decay = P.switch_decay * c / h
    source = max(compression / rho, 0.0)
    rate = decay + source
    if not (rate > 0.0) or dt == 0.0:  # cold gas at rest, or no time: s stays (to the bit)
        return s
    target = (P.switch_floor * decay + source) / rate
    return max(target, target + (s - target) * math.exp(-rate * dt))


@njit(cache=True, error_model="numpy", inline="always")
def indicated(P, s, div, rate, h, c, dt):
    """The viscosity switch s of a particle after dt (Cullen & Dehnen 2010, with c for their signal speed, as
    SWIFT's SPHENIX takes it), from div u and its rate D(div u)/Dt (sph.indicator)::

        A = max(-D(div u)/Dt, 0) where div u < 0, else 0;   s_loc = (2h)^2 A / (c^2 + (2h)^2 A)
        s -> s_loc if s < s_loc, else s_loc + (s - s_loc) exp(-l c dt / h);   then at least s_min

    (2h the kernel's support, l = ``switch_decay``, s_min = ``switch_floor``).  A rises before the
    compression does, as a shock approaches, and is zero where the compression no longer grows, so s
    decays behind a shock towards s_min instead of towards an equilibrium with the compression that
    remains (Morris & Monaghan)."""
    if dt == 0.0:  # no time: s stays (to the bit)
        return s
    source = 4.0 * h * h * max(-rate, 0.0) if div < 0.0 else 0.0
    local = source / (c * c + source) if source > 0.0 else 0.0
    if local >= s:
        return max(local, P.switch_floor)
    return max(local + (s - local) * math.exp(-P.switch_decay * c / h * dt), P.switch_floor)


@njit(cache=True, error_model="numpy", inline="always")
def sound_signal(P, c):
    """The signal speed of a particle with no approaching neighbour: c (1 + 1.2 alpha)."""
    return c * (1.0 + 1.2 * P.alpha)


@njit(cache=True, error_model="numpy", inline="always")
def viscous_signal(P, c, mu):
    """The signal speed of a particle in an approaching pair: c (1 + 1.2 alpha) - 1.2 beta mu_ij (mu < 0)."""
    return sound_signal(P, c) - 1.2 * P.beta * mu


@njit(cache=True, error_model="numpy", inline="always")
def raised(v, speed, where):
    """The signal speed v (>= 0) raised to ``speed`` where ``where``: max(v, speed if where else 0).

    The same number as ``if where: v = max(v, speed)``, without the branch:
    that branch kept the sphere's averaged-pair loop of :mod:`sph1d.sph.tiles`
    from running its SIMD code (LLVM stored v through a choice of two
    addresses, and the run-time overlap check of the vectorised loop failed
    on every call: docs/speed.md §3).
    """
    return max(v, speed if where else 0.0)


class Pair(NamedTuple):
    """The fields of particles i and j that a pair's terms read (from the packed array X)."""

    ri: float
    rj: float
    hi: float
    hj: float
    ui: float
    uj: float
    wi: float  # r^nu u
    wj: float
    ci: float
    cj: float
    rhoi: float
    rhoj: float
    ai: float  # p / rho^2
    aj: float
    pi: float
    pj: float
    ei: float  # specific internal energy
    ej: float
    mj: float  # mass per unit angle
    mu_j: float  # linear mass m / r^nu
    rnu_j: float  # r_j^nu
    sij: float  # the pair's viscosity switch (s_i + s_j) / 2


@njit(cache=True, error_model="numpy", inline="always")
def load_pair(X, i, j, nu):
    """The :class:`Pair` of particles i and j of X (``nu`` a literal where it can be: r^nu = 1 for nu = 0;
    s_ij = 1 without the viscosity switch, whose rows the pairs then do not read).

    Only the loops read X; the functions below take the pair's scalars (an
    inlined function that reads an array inside another inlined function
    keeps the loop from becoming SIMD code).
    """
    return Pair(X[XR, i], X[XR, j], X[XH, i], X[XH, j], X[XU, i], X[XU, j], X[XW, i], X[XW, j], X[XC, i], X[XC, j],
                X[XRHO, i], X[XRHO, j], X[XA, i], X[XA, j], X[XP, i], X[XP, j], X[XE, i], X[XE, j], X[XM, j],
                X[XMU, j], 1.0 if nu == 0 else X[XRNU, j], 0.5 * (X[XS, i] + X[XS, j]) if SWITCH else 1.0)


@njit(cache=True, error_model="numpy", inline="always")
def pair_h(hi, hj):
    """h_ij = (h_i + h_j) / 2: the same length in the force of i on j and of j on i."""
    return 0.5 * (hi + hj)


@njit(cache=True, error_model="numpy", inline="always")
def _pair_common(p, v):
    """What every pair needs: r_i - r_j, h_ij, the pair test, w_i - w_j, the pair means of c and rho,
    and the signal speed v of i updated with |u_i - u_j|."""
    d = p.ri - p.rj
    hij = pair_h(p.hi, p.hj)
    near = interact(d, hij)
    v = raised(v, abs(p.ui - p.uj), near)
    return d, hij, near, p.wi - p.wj, 0.5 * (p.ci + p.cj), 0.5 * (p.rhoi + p.rhoj), v


@njit(cache=True, error_model="numpy", inline="always")
def _xsph(p, rhoij, hij, f, kind):
    """The XSPH term of the pair before the factor eps: (mu_j / rho_ij) (u_j - u_i) W_ij (f: the 1D shape)."""
    return p.mu_j / rhoij * (p.uj - p.ui) * (SIGMA[kind, 0] * f / hij)


@njit(cache=True, error_model="numpy", inline="always")
def classical_terms(p, P, v, nu, kind):
    """The classical pair with linear masses (the paper's eqs. 2-4) and the Kuropatenko viscosity.

    Returns (near, t_rho, t_u, t_e, t_x, v, s, c), as :func:`pair_terms`.
    """
    d, hij, near, dw, cij, rhoij, v = _pair_common(p, v)
    f, df = shape(kind, 1, abs(d) / hij)
    rbar_nu = power(0.5 * (p.ri + p.rj), nu)
    mu = pair_mu(P, d, hij, dw, p.ui - p.uj, rbar_nu) if dw * d < 0.0 else 0.0
    approaching = mu < 0.0
    visc = viscosity(P, mu, cij, rhoij, p.sij) if approaching else 0.0
    v = raised(v, viscous_signal(P, p.ci, mu), near and approaching)
    g = SIGMA[kind, 0] * df / (hij * hij)
    dwdr = g if d >= 0.0 else -g
    flux = dw / p.rnu_j
    t_rho = p.mu_j * flux * dwdr
    t_u = -p.mu_j * (p.ai + p.aj + visc) * dwdr
    heat, vc = conduction(P, p, rhoij, rbar_nu / power(p.ri, nu) * p.mu_j * g)
    v = raised(v, P.conductivity * vc, near)
    t_e = p.mu_j * flux * (p.ai + 0.5 * visc) * dwdr + heat
    c = -p.mu_j * (p.ai + 0.5 * visc) * dwdr  # t_e = s u_i + c u_j + heat
    s = -c * (power(p.ri, nu) / p.rnu_j)
    return near, t_rho, t_u, t_e, _xsph(p, rhoij, hij, f, kind), v, s, c


@njit(cache=True, error_model="numpy", inline="always")
def averaged_terms(p, P, v, same, nu, kind, k_i, k_j):
    """The pair with the shell- or ring-averaged kernel (Omang, Borve & Trulsen 2006), viscous where the
    pair's mutual density grows; ``same``: the self pair of a shell, closing on itself.

    ``k_i``, ``k_j``: dK/dr_i and dK/dr_j of the averaged kernel K(r_i, r_j; h_ij)
    (:func:`sph1d.sph.averaged.averaged_kernel`), which the caller computes.
    Returns (near, t_rho, t_u, t_e, t_x, v, s, c), as :func:`pair_terms`.
    """
    d, hij, near, dw, cij, rhoij, v = _pair_common(p, v)
    ri, ui, eta = p.ri, p.ui, P.eta
    div = ui * k_i + p.uj * k_j
    f_i = p.rj / (ri + p.rj)  # the radial viscosity's weight of i (f_j = 1 - f_i)
    heated = f_i * ui * k_i + (1.0 - f_i) * p.uj * k_j if P.viscosity == RADIAL else div
    visc = 0.0
    if heated > 0.0:  # the pair's mutual density grows (weighted as its viscous heating is): compression
        if same:  # the shell closing on itself: its far side at -r moves at -u
            mu = -abs(hij * 4.0 * ui * ri / (4.0 * ri * ri + eta * eta * hij * hij))
            if P.viscosity == RADIAL:  # only as far as the kernel sees the far side: r < h
                mu *= shape(kind, 1, 2.0 * ri / hij)[0] / shape(kind, 1, 0.0)[0]
        else:
            mu = pair_mu(P, d, hij, dw, p.ui - p.uj, power(0.5 * (ri + p.rj), nu))
        visc = viscosity(P, mu, cij, rhoij, p.sij)
        v = raised(v, viscous_signal(P, p.ci, mu), near and mu < 0.0)
    t_rho = p.mj * div
    heat, vc = conduction(P, p, rhoij, -0.5 * p.mj * abs(k_i - k_j))
    v = raised(v, P.conductivity * vc, near)
    f = shape(kind, 1, abs(d) / hij)[0]
    if P.viscosity == RADIAL:  # the viscous force weighted to the outer particle of the pair
        t_u = -p.mj * ((p.ai + p.aj) + 2.0 * f_i * visc) * k_i
        s = p.mj * (p.ai + f_i * visc) * k_i  # t_e = s u_i + c u_j + heat
        c = p.mj * (p.ai + (1.0 - f_i) * visc) * k_j
        return near, t_rho, t_u, s * ui + c * p.uj + heat, _xsph(p, rhoij, hij, f, kind), v, s, c
    t_u = -p.mj * (p.ai + p.aj + visc) * k_i
    t_e = p.mj * (p.ai + 0.5 * visc) * div + heat
    work = p.mj * (p.ai + 0.5 * visc)  # t_e = s u_i + c u_j + heat
    return near, t_rho, t_u, t_e, _xsph(p, rhoij, hij, f, kind), v, work * k_i, work * k_j


@njit(cache=True, error_model="numpy")
def pair_terms(X, i, j, P, v, axis_i, same):
    """The terms of neighbour j in the rates of particle i (particles of the packed array X).

    ``v`` is the signal speed of i so far; ``axis_i``: i uses the averaged
    kernel (:func:`averaged_terms`, else :func:`classical_terms`); ``same``:
    j is i (the self pair of a shell near the axis).  Returns (near, t_rho,
    t_u, t_e, t_x, v, s, c): near is False if the pair does not interact (the
    caller drops the terms), t_x the XSPH term before the factor eps (the
    caller drops the self term), v the signal speed of i updated with this
    pair, s and c the factors of u_i and u_j in t_e (t_e = s u_i + c u_j +
    the conduction; the compatible energy update evaluates them at
    time-centred velocities).

    This is a call (the gather loops share one compiled copy); the
    vectorised loops inline :func:`classical_terms` and
    :func:`averaged_terms` themselves, with ``nu`` and ``kind`` as literals
    where they can (then the compiler drops, e.g., the divisions by
    r^nu = 1 of the planar case).
    """
    p = load_pair(X, i, j, NU)
    if NU > 0 and axis_i:
        kval, k_i, k_j = averaged_kernel(NU, KERNEL, p.ri, p.rj, pair_h(p.hi, p.hj))
        return averaged_terms(p, P, v, same, NU, KERNEL, k_i, k_j)
    return classical_terms(p, P, v, NU, KERNEL)


@njit(cache=True, error_model="numpy", inline="always")
def classical_density_term(d, hij, mu_j, kind):
    """The term of a neighbour at r_i - r_j = d in the summation density of a classical particle:
    mu_j W(d; h_ij) (0 if apart)."""
    term = mu_j * (SIGMA[kind, 0] * shape(kind, 1, abs(d) / hij)[0] / hij)
    return term if interact(d, hij) else 0.0


@njit(cache=True, error_model="numpy", inline="always")
def averaged_density_term(d, hij, mj, kval):
    """The term of a neighbour in the summation density with the averaged kernel: m_j K(r_i, r_j; h_ij)
    (``kval``: K, which the caller computes; 0 if apart)."""
    term = mj * kval
    return term if interact(d, hij) else 0.0


@njit(cache=True, error_model="numpy")
def density_term(X, i, j, P, axis_i):
    """The term of neighbour j in the summation density of i (averaged kernel if ``axis_i``); a call,
    as :func:`pair_terms`."""
    ri, rj = X[XR, i], X[XR, j]
    hij = pair_h(X[XH, i], X[XH, j])
    if NU > 0 and axis_i:
        return averaged_density_term(ri - rj, hij, X[XM, j], averaged_kernel(NU, KERNEL, ri, rj, hij)[0])
    return classical_density_term(ri - rj, hij, X[XMU, j], KERNEL)


@njit(cache=True, error_model="numpy", inline="always")
def spacing_h(P, before, after):
    """h = h_factor * 2 a b / (a + b): the harmonic mean of the distances a, b to the two neighbours."""
    return P.h_factor * 2.0 * before * after / (before + after)


@njit(cache=True, error_model="numpy", inline="always")
def limits(P, h, vsig, du, rho, compression):
    """The three time-step limits of a particle (signal speed, acceleration, compression); nan -> inf."""
    sig = P.courant * h / vsig
    acc = P.force_factor * math.sqrt(h / abs(du))
    comp = P.courant * rho / abs(compression)
    return (sig if sig == sig else np.inf, acc if acc == acc else np.inf, comp if comp == comp else np.inf)


@njit(cache=True, error_model="numpy", inline="always")
def checks(P, r, u, rho, e, p):
    """The cheap checks of a particle, as flag bits: not finite, density not positive, negative energy.

    (r + u + rho + e + p is nan unless all five are finite; an overflow of the sum is a false
    alarm that the Python check then clears.)
    """
    total = r + u + rho + e + p
    flags = NOT_FINITE if not (total - total == 0.0) else 0
    flags |= NOT_POSITIVE if not (rho > 0.0) else 0
    flags |= NEGATIVE_ENERGY if (P.uses_energy and e < 0.0) else 0
    return flags


@njit(cache=True, error_model="numpy")
def through_centre(r, u, v, n):
    """Reflect the first n shells that moved through the centre: r -> -r, u -> -u, v -> -v.

    A shell at -r is the same shell at r moving the other way; ``u`` and
    ``v`` are the velocities the integrator still uses (the leapfrog's
    half-step velocity and its prediction; a scratch array where there is
    only one).
    """
    for i in range(n):
        if r[i] < 0.0:
            r[i] = -r[i]
            u[i] = -u[i]
            v[i] = -v[i]
