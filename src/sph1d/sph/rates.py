"""The SPH rates dρ/dt, dU/dt, dE/dt and the XSPH drift, one gather loop.

Notation (see :mod:`sph1d.state`): r position, u velocity, rho density, p
pressure, c sound speed, h smoothing length, m mass per unit angle,
mu = m / r^nu the linear mass, w = r^nu u, A = p / rho^2, h_ij = (h_i + h_j)/2,
dW = dW(r_i - r_j; h_ij)/dr_i.

Classical pair (Zubov & Lebedev, eqs. 2–4), for the paper's formulation::

    drho_i/dt = sum_j mu_j ((r_i/r_j)^nu u_i - u_j) dW
    du_i/dt   = -sum_j mu_j (A_i + A_j + Pi_ij) dW
    de_i/dt   = sum_j mu_j ((r_i/r_j)^nu u_i - u_j) (A_i + Pi_ij/2) dW

Note ((r_i/r_j)^nu u_i - u_j) = (w_i - w_j) / r_j^nu.  For nu > 0 these
pair terms do not cancel in sum_i m_i (u_i du_i/dt + de_i/dt): the paper's
scheme does not conserve total energy exactly (the SPH estimate of
-rho_i r^-nu d(r^nu u)/dr at i would have 1/r_i^nu in place of 1/r_j^nu).

Near the axis (nu > 0) the shell/ring-averaged kernel K(r_i, r_j; h_ij) of
:mod:`sph1d.sph.axis` replaces mu_j W (Omang, Børve & Trulsen 2006); from
the Lagrangian with rho_i = sum_j m_j K(r_i, r_j) (self term included)::

    drho_i/dt = sum_j m_j (u_i dK/dr_i + u_j dK/dr_j)
    du_i/dt   = -sum_j m_j (A_i + A_j + Pi_ij) dK/dr_i
    de_i/dt   = sum_j m_j (A_i + Pi_ij/2) (u_i dK/dr_i + u_j dK/dr_j)

The paper switches particle by particle (r_i < axis_factor h_i; the paper
has axis_factor = 2); the Omang formulation uses K everywhere.  K is
symmetric in (r_i, r_j) and h_ij is symmetric, so with K everywhere the pair
terms cancel in sum_i m_i (u_i du_i/dt + de_i/dt): total energy is conserved
by the semi-discrete scheme in every geometry.

Artificial viscosity (Kuropatenko, in the paper's form)::

    Pi_ij = (-alpha c_ij mu_ij + beta mu_ij^2) / rho_ij   if (w_i - w_j)(r_i - r_j) < 0
    mu_ij = h_ij (w_i - w_j)(r_i - r_j) / (rbar_ij^nu ((r_i - r_j)^2 + eta^2 h_ij^2))

with pair means c_ij, rho_ij, rbar_ij.  For a pair that uses the averaged
kernel, "approaching" means that the pair's mutual density grows,
u_i dK/dr_i + u_j dK/dr_j > 0, which makes its viscous heating
(Pi/2)(u_i dK/dr_i + u_j dK/dr_j) positive; the paper's criterion on w does
not, and lets cold gas near the axis cool below zero.  A near-axis shell
also closes on itself: its far side, at -r_i, moves at -u_i, and its self
pair gets the viscosity of that approach (mu_ii = h (2u_i)(2r_i) /
((2r_i)^2 + eta^2 h^2)), which conserves energy like any pair term and
stops a cold shell from passing through the centre.  The paper prints the denominator as
rbar^nu (r_i - r_j)^2 + eta^2 h^2, which for nu > 0 adds terms of different
dimensions (lengths to the power nu + 2 and 2); with rbar^nu factored out
mu_ij is a velocity in every geometry, (w_i - w_j)/rbar^nu being the
difference of U corrected for the divergence of the geometry, and the
softening acts at eta h as in the planar case.  For nu = 0 both agree.  XSPH (Monaghan 1989)::

    dr_i/dt = u_i + eps sum_j (mu_j / rho_ij) (u_j - u_i) W_ij
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sph1d.kernels import dw1, w1
from sph1d.sph.axis import axis_kernel

PAPER = 0
OMANG = 1

FORMULATIONS = {"paper": PAPER, "omang": OMANG}


@njit(cache=True, error_model="numpy")
def near_axis(nu, formulation, r, h, axis_factor):
    """True where a particle uses the averaged kernel as its own formula."""
    if nu == 0:
        return False
    if formulation == OMANG:
        return True
    return r < axis_factor * h


@njit(cache=True, error_model="numpy")
def compute_rates(
    nu, kind, formulation, r, u, rho, p, c, h, m, lo, hi, first, last,
    alpha, beta, eta, axis_factor, xsph_eps,
):
    """Rates of the real particles first..last-1 of the (ghost-extended) arrays.

    Returns arrays over the real particles: drho, du, de, drift (the XSPH
    velocity correction, zero if xsph_eps = 0), vsig (signal speed for the
    time step), and power_left, power_right: m_i (u_i du_i + de_i) due to the
    ghosts beyond the left and the right end.
    """
    n = last - first
    drho = np.zeros(n)
    du = np.zeros(n)
    de = np.zeros(n)
    drift = np.zeros(n)
    vsig = np.zeros(n)
    power_left = np.zeros(n)
    power_right = np.zeros(n)
    for i in range(first, last):
        k = i - first
        ri = r[i]
        ui = u[i]
        rhoi = rho[i]
        ci = c[i]
        hi_ = h[i]
        ai = p[i] / (rhoi * rhoi)
        wi = ri**nu * ui
        axis_i = near_axis(nu, formulation, ri, hi_, axis_factor)
        s_rho = 0.0
        s_u = 0.0
        s_e = 0.0
        s_x = 0.0
        v_max = ci * (1.0 + 1.2 * alpha)
        gl_u = 0.0
        gl_e = 0.0
        gr_u = 0.0
        gr_e = 0.0
        for j in range(lo[i], hi[i] + 1):
            rj = r[j]
            d = ri - rj
            hij = 0.5 * (hi_ + h[j])
            if abs(d) >= 2.0 * hij:
                continue
            if j == i and not axis_i:
                continue
            uj = u[j]
            rnu_j = rj**nu
            wj = rnu_j * uj
            dw = wi - wj
            cij = 0.5 * (ci + c[j])
            rhoij = 0.5 * (rhoi + rho[j])
            aj = p[j] / (rho[j] * rho[j])
            v_max = max(v_max, abs(ui - uj))
            if axis_i:
                kval, k_i, k_j = axis_kernel(nu, kind, ri, rj, hij)
                div = ui * k_i + uj * k_j
                visc = 0.0
                if div > 0.0:  # the pair's mutual density grows: compression
                    if j == i:  # the shell closing on itself: its far side at -r moves at -u
                        mu_ij = -abs(hij * 4.0 * ui * ri / (4.0 * ri * ri + eta * eta * hij * hij))
                    else:
                        mu_ij = -abs(hij * dw * d / (0.5 * (ri + rj)) ** nu / (d * d + eta * eta * hij * hij))
                    visc = (-alpha * cij * mu_ij + beta * mu_ij * mu_ij) / rhoij
                    v_max = max(v_max, ci * (1.0 + 1.2 * alpha) - 1.2 * beta * mu_ij)
                t_rho = m[j] * div
                t_u = -m[j] * (ai + aj + visc) * k_i
                t_e = m[j] * (ai + 0.5 * visc) * div
            else:
                visc = 0.0
                if dw * d < 0.0:
                    mu_ij = hij * dw * d / ((0.5 * (ri + rj)) ** nu * (d * d + eta * eta * hij * hij))
                    visc = (-alpha * cij * mu_ij + beta * mu_ij * mu_ij) / rhoij
                    v_max = max(v_max, ci * (1.0 + 1.2 * alpha) - 1.2 * beta * mu_ij)
                dwdr = dw1(kind, d, hij)
                mu_j = m[j] / rnu_j
                flux = dw / rnu_j
                t_rho = mu_j * flux * dwdr
                t_u = -mu_j * (ai + aj + visc) * dwdr
                t_e = mu_j * flux * (ai + 0.5 * visc) * dwdr
            s_rho += t_rho
            s_u += t_u
            s_e += t_e
            if xsph_eps != 0.0 and j != i:
                s_x += m[j] / rnu_j / (0.5 * (rhoi + rho[j])) * (uj - ui) * w1(kind, d, hij)
            if j < first:
                gl_u += t_u
                gl_e += t_e
            elif j >= last:
                gr_u += t_u
                gr_e += t_e
        drho[k] = s_rho
        du[k] = s_u
        de[k] = s_e
        drift[k] = xsph_eps * s_x
        vsig[k] = v_max
        power_left[k] = m[i] * (ui * gl_u + gl_e)
        power_right[k] = m[i] * (ui * gr_u + gr_e)
    return drho, du, de, drift, vsig, power_left, power_right


@njit(cache=True, error_model="numpy")
def summation_density(nu, kind, formulation, r, h, m, lo, hi, first, last, axis_factor):
    """Density by summation for the real particles first..last-1.

    Classical particles: rho_i = sum_j (m_j / r_j^nu) W(r_i - r_j; h_ij), the
    linear-mass sum, uniform for a uniform distribution away from the axis.
    Near-axis particles: rho_i = sum_j m_j K(r_i, r_j; h_ij), self term included.
    """
    n = last - first
    rho = np.zeros(n)
    for i in range(first, last):
        ri = r[i]
        axis_i = near_axis(nu, formulation, ri, h[i], axis_factor)
        s = 0.0
        for j in range(lo[i], hi[i] + 1):
            d = ri - r[j]
            hij = 0.5 * (h[i] + h[j])
            if abs(d) >= 2.0 * hij:
                continue
            if axis_i:
                s += m[j] * axis_kernel(nu, kind, ri, r[j], hij)[0]
            else:
                s += m[j] / r[j] ** nu * w1(kind, d, hij)
        rho[i - first] = s
    return rho
