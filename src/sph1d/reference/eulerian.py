"""Eulerian finite-volume solver on a fixed uniform grid in r, for nu = 0, 1, 2.

The equations in conservation form with the geometric source,

    d/dt (r^nu U) + d/dr (r^nu F(U)) = (0, nu r^(nu-1) P, 0),
    U = (rho, rho u, rho E),  F = (rho u, rho u^2 + P, u (rho E + P)),

are integrated over cell j (faces r_{j-1/2}, r_{j+1/2}, face areas
A = r^nu, volume V_j = int r^nu dr):

    V_j dU_j/dt = -(A_{j+1/2} F_{j+1/2} - A_{j-1/2} F_{j-1/2}) + (0, P_j (A_{j+1/2} - A_{j-1/2}), 0),

with the geometric source int P dA taken with the mean of the two face
pressures (the pressures of the Riemann solutions on the faces, at the
half step for the second-order schemes), P_j = (P_{j-1/2} + P_{j+1/2}) / 2:
second-order, and the only way the pressure on the centre face (area 0)
acts on the centre cell, which a cold gas converging on the centre (Noh's
problem) needs.  The momentum line is evaluated as
-(A_{j+1/2} (F_{j+1/2} - P_j) - A_{j-1/2} (F_{j-1/2} - P_j)), the same sum
rearranged so that a uniform pressure cancels exactly: gas at rest stays
exactly at rest in every geometry.  Mass and total energy are conserved to
round-off (walls and the centre carry no mass or energy flux).

Schemes (face states, then fluxes by HLLC or the exact solver):

* ``godunov``: cell values (piecewise constant), forward Euler in time;
* ``muscl``: MUSCL-Hancock (van Leer 1984; Toro 2009, sect. 14.4): limited
  linear reconstruction of (rho, u, P), a half-step predictor from the
  primitive equations (with the geometric terms written as the discrete
  divergence (A_{j+1/2} u_{j+1/2} - A_{j-1/2} u_{j-1/2}) / V_j) and fluxes
  of the predicted face states;
* ``ppm``: the piecewise parabolic method of Colella & Woodward (J. Comput.
  Phys. 54, 1984, 174) in its direct Eulerian form: parabolic interface
  values with shock flattening and monotonicity constraints, face states at
  t + dt/2 by characteristic tracing of the parabolas (with a reference
  state, as in Colella 1990 and Stone et al. 2008), the geometric part of
  the divergence added as a source; no contact steepening.  (A method-of-lines
  PPM with two-stage Runge-Kutta is not used: unlimited PPM face values make
  a centred operator, which two-stage Runge-Kutta amplifies.)

Boundaries are imposed through ghost cells (mirror images at walls and the
centre, the prescribed state for inflow, copies for outflow); at walls and the
centre the flux is (0, P_wall, 0) with P_wall the star pressure against the
mirror state.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph1d.reference.boundaries import BoundarySpec
from sph1d.reference.errors import ReferenceSolverError
from sph1d.reference.grid_geometry import cell_volumes, courant_widths
from sph1d.reference.reconstruction import limited_slope, ppm_cell, ppm_flattening
from sph1d.reference.riemann import IDEAL, face_fluxes, wall_pressure

REFLECT = 0
OUTFLOW = 1
INFLOW = 2
_GHOST_KINDS = {"wall": REFLECT, "centre": REFLECT, "outflow": OUTFLOW, "inflow": INFLOW}

BAD_DENSITY = 1
BAD_PRESSURE = 2
BAD_VALUE = 3
_BAD_MESSAGES = {
    BAD_DENSITY: "density not positive",
    BAD_PRESSURE: "negative pressure",
    BAD_VALUE: "non-finite velocity or pressure",
}
_ROUND_OFF = 1e-10  # relative size of a negative internal energy taken for round-off of a cold gas


@njit(cache=True, error_model="numpy")
def conserved_to_primitive(d, m, en, ng, eos, gamma, csq, inv_width, rho, u, p):
    """Cell primitives from the conserved densities; return (max (|u| + c) / width, bad cell, bad code).

    P = (gamma - 1)(rho E - (rho u)^2 / (2 rho)) or P = c^2 rho.  A negative
    internal energy within round-off of the total energy (a cold gas, P = 0)
    is set to 0; anything worse, or a density that is not positive, stops the
    loop and reports the cell.
    """
    max_rate = 0.0
    for j in range(d.size):
        r = d[j]
        if not (r > 0.0 and math.isfinite(r)):
            return max_rate, j, BAD_DENSITY
        v = m[j] / r
        if eos == IDEAL:
            internal = en[j] - 0.5 * m[j] * v
            if internal < 0.0:
                if internal >= -_ROUND_OFF * abs(en[j]):
                    internal = 0.0
                else:
                    return max_rate, j, BAD_PRESSURE
            pr = (gamma - 1.0) * internal
            c2 = gamma * pr / r
        else:
            pr = csq * r
            c2 = csq
        if not (math.isfinite(v) and math.isfinite(pr)):
            return max_rate, j, BAD_VALUE
        rho[ng + j] = r
        u[ng + j] = v
        p[ng + j] = pr
        rate = (abs(v) + math.sqrt(c2)) * inv_width[j]
        if rate > max_rate:
            max_rate = rate
    return max_rate, -1, 0


@njit(cache=True, error_model="numpy")
def fill_ghosts(rho, u, p, ng, n, left_kind, right_kind, left_state, right_state):
    """Ghost cells: mirror images (u -> -u) at REFLECT ends, copies at OUTFLOW, given states at INFLOW.

    ``left_state`` and ``right_state`` (3 x ng: rho, u, P) hold the inflow
    states, the left one in the order of the array (outermost first), the
    right one from the boundary outwards.
    """
    for k in range(ng):
        g = ng - 1 - k
        if left_kind == REFLECT:
            rho[g] = rho[ng + k]
            u[g] = -u[ng + k]
            p[g] = p[ng + k]
        elif left_kind == OUTFLOW:
            rho[g] = rho[ng]
            u[g] = u[ng]
            p[g] = p[ng]
        else:
            rho[g] = left_state[0, g]
            u[g] = left_state[1, g]
            p[g] = left_state[2, g]
        g = ng + n + k
        if right_kind == REFLECT:
            rho[g] = rho[ng + n - 1 - k]
            u[g] = -u[ng + n - 1 - k]
            p[g] = p[ng + n - 1 - k]
        elif right_kind == OUTFLOW:
            rho[g] = rho[ng + n - 1]
            u[g] = u[ng + n - 1]
            p[g] = p[ng + n - 1]
        else:
            rho[g] = right_state[0, k]
            u[g] = right_state[1, k]
            p[g] = right_state[2, k]


@njit(cache=True, error_model="numpy")
def hancock_states(rho, u, p, ng, n, area, volume, dx, dt, eos, gamma, csq, limiter, wl, wr):
    """MUSCL-Hancock face states at t + dt/2.

    Predictor (primitive equations, limited slopes d rho, d u, d P per cell):
      rho* = rho - dt/2 (u d rho/dx + rho D),   u* = u - dt/2 (u d u + d P / rho)/dx,
      P*   = P   - dt/2 (u d P/dx + rho c^2 D),
    D = (A_{j+1/2} (u + du/2) - A_{j-1/2} (u - du/2)) / V_j the discrete divergence;
    face values rho* -+ d rho / 2, ... (Toro 2009, sect. 14.4).  A cell whose
    predicted face states are not physical falls back to its own values.
    ``area``/``volume`` are the face areas and volumes of the extended grid
    (ghost cells included); ``csq`` is c^2 at t + dt/2 (isothermal gas).
    """
    half = 0.5 * dt
    for j in range(ng - 1, ng + n + 1):
        r0 = rho[j]
        u0 = u[j]
        p0 = p[j]
        dr = limited_slope(r0 - rho[j - 1], rho[j + 1] - r0, limiter)
        du = limited_slope(u0 - u[j - 1], u[j + 1] - u0, limiter)
        div = (area[j + 1] * (u0 + 0.5 * du) - area[j] * (u0 - 0.5 * du)) / volume[j]
        rh = r0 - half * (u0 * dr / dx + r0 * div)
        if eos == IDEAL:
            dp = limited_slope(p0 - p[j - 1], p[j + 1] - p0, limiter)
            uh = u0 - half * (u0 * du + dp / r0) / dx
            ph = p0 - half * (u0 * dp / dx + gamma * p0 * div)
            pl_ = ph - 0.5 * dp
            pr_ = ph + 0.5 * dp
        else:
            uh = u0 - half * (u0 * du + csq * dr / r0) / dx
            pl_ = csq * (rh - 0.5 * dr)
            pr_ = csq * (rh + 0.5 * dr)
        rl_ = rh - 0.5 * dr
        rr_ = rh + 0.5 * dr
        ul_ = uh - 0.5 * du
        ur_ = uh + 0.5 * du
        if not (rl_ > 0.0 and rr_ > 0.0 and pl_ >= 0.0 and pr_ >= 0.0):
            rl_ = rr_ = r0
            ul_ = ur_ = u0
            pl_ = pr_ = p0 if eos == IDEAL else csq * r0
        f = j - ng
        if f >= 0:
            wr[0, f] = rl_
            wr[1, f] = ul_
            wr[2, f] = pl_
        if f < n:
            wl[0, f + 1] = rr_
            wl[1, f + 1] = ur_
            wl[2, f + 1] = pr_


@njit(cache=True, error_model="numpy")
def _trace_right(h, lam_m, lam_0, lam_p, d1r, d1u, d1p, w6r, w6u, w6p, r0, c, isothermal):
    """Characteristic-tracing correction of the right face state (CW84 sect. 3; Stone et al. 2008, sect. 4.2).

    Waves with speed lambda > 0 reach the right face; relative to the reference
    state (the fastest wave's average), wave k adds l_k . q_k r_k with
    q_k = (s_M - s_k)/2 (dW - W6) + (s_M^2 - s_k^2)/3 W6, s = lambda dt/dx.
    ``d1 = dW - W6``.  Returns the correction (d rho, d u, d P).
    """
    s_max = max(lam_p, 0.0) * h
    out_r = out_u = out_p = 0.0
    for k in range(3):
        lam = lam_m if k == 0 else (lam_0 if k == 1 else lam_p)
        if lam <= 0.0 or k == 2 or (isothermal and k == 1):
            continue
        s_k = lam * h
        a = 0.5 * (s_max - s_k)
        b = (s_max * s_max - s_k * s_k) / 3.0
        qr = a * d1r + b * w6r
        qu = a * d1u + b * w6u
        qp = a * d1p + b * w6p
        dr, du, dp = _project(k, qr, qu, qp, r0, c, isothermal)
        out_r += dr
        out_u += du
        out_p += dp
    return out_r, out_u, out_p


@njit(cache=True, error_model="numpy")
def _trace_left(h, lam_m, lam_0, lam_p, d2r, d2u, d2p, w6r, w6u, w6p, r0, c, isothermal):
    """As :func:`_trace_right` for the left face: waves with lambda < 0, s = -lambda dt/dx, ``d2 = -(dW + W6)``."""
    s_max = max(-lam_m, 0.0) * h
    out_r = out_u = out_p = 0.0
    for k in range(3):
        lam = lam_m if k == 0 else (lam_0 if k == 1 else lam_p)
        if lam >= 0.0 or k == 0 or (isothermal and k == 1):
            continue
        s_k = -lam * h
        a = 0.5 * (s_max - s_k)
        b = (s_max * s_max - s_k * s_k) / 3.0
        qr = a * d2r + b * w6r
        qu = a * d2u + b * w6u
        qp = a * d2p + b * w6p
        dr, du, dp = _project(k, qr, qu, qp, r0, c, isothermal)
        out_r += dr
        out_u += du
        out_p += dp
    return out_r, out_u, out_p


@njit(cache=True, error_model="numpy")
def _project(k, qr, qu, qp, r0, c, isothermal):
    """Component of (q_rho, q_u, q_P) along wave k (0: u - c, 1: u, 2: u + c) of the primitive Jacobian.

    Ideal gas, W = (rho, u, P): r_-+ = (1, -+c/rho, c^2), r_0 = (1, 0, 0),
    l_-+ = (0, -+rho/(2c), 1/(2c^2)), l_0 = (1, 0, -1/c^2).  Isothermal gas,
    W = (rho, u): r_-+ = (1, -+c/rho), l_-+ = (1/2, -+rho/(2c)); P = c^2 rho.
    """
    if isothermal:
        sign = -1.0 if k == 0 else 1.0
        alpha = 0.5 * qr + sign * 0.5 * r0 / c * qu
        return alpha, sign * c / r0 * alpha, c * c * alpha
    if k == 1:
        return qr - qp / (c * c), 0.0, 0.0
    sign = -1.0 if k == 0 else 1.0
    alpha = sign * 0.5 * r0 / c * qu + 0.5 * qp / (c * c)
    return alpha, sign * c / r0 * alpha, c * c * alpha


@njit(cache=True, error_model="numpy")
def ppm_states(rho, u, p, ng, n, nu, area, volume, dx, dt, eos, gamma, csq, wl, wr, flattening):
    """PPM face states at t + dt/2 by characteristic tracing.

    Per cell: CW84 interface values with shock flattening (flattening
    coefficient max(f_j, f_{j-s}), s = sign(P_{j+1} - P_{j-1}), CW84 eq. A.3)
    and monotonicity constraints, the parabola W(xi) = W_L + xi (dW + W6 (1 - xi)),
    then for each face the average over the domain of dependence of the
    fastest wave reaching it (CW84 eq. 1.12) corrected wave by wave (see
    :func:`_trace_right`).  The geometric part of the divergence,
    D_g = (A_R u_R - A_L u_L)/V - (u_R - u_L)/dx, adds -dt/2 (rho D_g, 0, rho c^2 D_g).
    A cell whose traced states are not physical falls back to its own values.
    """
    h = dt / dx
    half = 0.5 * dt
    isothermal = eos != IDEAL
    for j in range(ng - 2, ng + n + 2):
        flattening[j] = ppm_flattening(p[j - 2], p[j - 1], p[j], p[j + 1], p[j + 2], u[j - 1], u[j + 1])
    for j in range(ng - 1, ng + n + 1):
        s = p[j + 1] - p[j - 1]
        flat = flattening[j]
        if s > 0.0:
            flat = max(flat, flattening[j - 1])
        elif s < 0.0:
            flat = max(flat, flattening[j + 1])
        r0 = rho[j]
        u0 = u[j]
        p0 = p[j]
        rl0, rr0 = ppm_cell(rho[j - 2], rho[j - 1], r0, rho[j + 1], rho[j + 2], flat)
        ul0, ur0 = ppm_cell(u[j - 2], u[j - 1], u0, u[j + 1], u[j + 2], flat)
        if isothermal:
            pl0 = csq * rl0
            pr0 = csq * rr0
            c = math.sqrt(csq)
        else:
            pl0, pr0 = ppm_cell(p[j - 2], p[j - 1], p0, p[j + 1], p[j + 2], flat)
            c = math.sqrt(gamma * p0 / r0)
        dwr, dwu, dwp = rr0 - rl0, ur0 - ul0, pr0 - pl0
        w6r = 6.0 * r0 - 3.0 * (rl0 + rr0)
        w6u = 6.0 * u0 - 3.0 * (ul0 + ur0)
        w6p = 6.0 * (csq * r0 if isothermal else p0) - 3.0 * (pl0 + pr0)
        lam_m, lam_0, lam_p = u0 - c, u0, u0 + c
        # right face: reference state from the fastest right-moving wave
        sm = max(lam_p, 0.0) * h
        k = 1.0 - 2.0 * sm / 3.0
        ref_r = rr0 - 0.5 * sm * (dwr - k * w6r)
        ref_u = ur0 - 0.5 * sm * (dwu - k * w6u)
        ref_p = pr0 - 0.5 * sm * (dwp - k * w6p)
        cr, cu, cp = _trace_right(h, lam_m, lam_0, lam_p, dwr - w6r, dwu - w6u, dwp - w6p,
                                  w6r, w6u, w6p, r0, c, isothermal)
        rr_, ur_, pr_ = ref_r + cr, ref_u + cu, ref_p + cp
        # left face: reference state from the fastest left-moving wave
        sm = max(-lam_m, 0.0) * h
        k = 1.0 - 2.0 * sm / 3.0
        ref_r = rl0 + 0.5 * sm * (dwr + k * w6r)
        ref_u = ul0 + 0.5 * sm * (dwu + k * w6u)
        ref_p = pl0 + 0.5 * sm * (dwp + k * w6p)
        cr, cu, cp = _trace_left(h, lam_m, lam_0, lam_p, -(dwr + w6r), -(dwu + w6u), -(dwp + w6p),
                                 w6r, w6u, w6p, r0, c, isothermal)
        rl_, ul_, pl_ = ref_r + cr, ref_u + cu, ref_p + cp
        # the geometric part of the divergence
        if nu > 0:
            stiffness = csq * r0 if isothermal else gamma * p0
            geometric = (area[j + 1] * ur0 - area[j] * ul0) / volume[j] - dwu / dx
            rl_ -= half * r0 * geometric
            rr_ -= half * r0 * geometric
            pl_ -= half * stiffness * geometric
            pr_ -= half * stiffness * geometric
        if isothermal:
            pl_ = csq * rl_
            pr_ = csq * rr_
        if not (rl_ > 0.0 and rr_ > 0.0 and pl_ >= 0.0 and pr_ >= 0.0):
            rl_ = rr_ = r0
            ul_ = ur_ = u0
            pl_ = pr_ = csq * r0 if isothermal else p0
        f = j - ng
        if f >= 0:
            wr[0, f] = rl_
            wr[1, f] = ul_
            wr[2, f] = pl_
        if f < n:
            wl[0, f + 1] = rr_
            wl[1, f + 1] = ur_
            wl[2, f + 1] = pr_


@njit(cache=True, error_model="numpy")
def flux_update(rl, ul, pl, rr, ur, pr, area, inv_volume, dt, eos, solver, gamma, csq,
                left_wall, right_wall, fm, fp, fe, pf, d, m, en):
    """Fluxes through all faces and the finite-volume update of U = (d, m, en), in place.

    (rl, ul, pl) are the states left of the faces 0..n, (rr, ur, pr) right of
    them.  U_new = U - dt/V (A_R F_R - A_L F_L) + dt S/V, the momentum line in
    the rest-preserving arrangement of the module docstring with the mean
    face pressure ``pf``.  At a wall (``left_wall``, ``right_wall``) the flux
    is (0, P_wall, 0) and the face pressure P_wall.
    """
    n = d.size
    face_fluxes(eos, solver, gamma, csq, rl, ul, pl, rr, ur, pr, fm, fp, fe, pf)
    if left_wall:
        fm[0] = 0.0
        fp[0] = pf[0] = wall_pressure(eos, solver, gamma, csq, rr[0], ur[0], pr[0], 0.0, -1)
        fe[0] = 0.0
    if right_wall:
        fm[n] = 0.0
        fp[n] = pf[n] = wall_pressure(eos, solver, gamma, csq, rl[n], ul[n], pl[n], 0.0, 1)
        fe[n] = 0.0
    for j in range(n):
        k = dt * inv_volume[j]
        a_l = area[j]
        a_r = area[j + 1]
        pc = 0.5 * (pf[j] + pf[j + 1])
        d[j] -= k * (a_r * fm[j + 1] - a_l * fm[j])
        m[j] -= k * (a_r * (fp[j + 1] - pc) - a_l * (fp[j] - pc))
        en[j] -= k * (a_r * fe[j + 1] - a_l * fe[j])


_GHOSTS = {"constant": 1, "linear": 2, "parabolic": 4}


class EulerianGrid:
    """State and stepping of an Eulerian run; driven by :func:`sph1d.reference.solve`.

    The driver calls :meth:`stable_dt` (which also refreshes the primitive
    variables) before every :meth:`advance`.
    """

    def __init__(self, scheme, nu, edges, gas, left: BoundarySpec, right: BoundarySpec,
                 averages, riemann: int, limiter: int):
        self.scheme = scheme
        self.nu = nu
        self.gas = gas
        self.gamma = getattr(gas, "gamma", 0.0)
        self.left = left
        self.right = right
        self.riemann = riemann
        self.limiter = limiter
        n = edges.size - 1
        self.n = n
        self.ng = ng = _GHOSTS[scheme.reconstruction]
        self.edges = edges
        self.dx = (edges[-1] - edges[0]) / n
        extended = np.concatenate([edges[0] - self.dx * np.arange(ng, 0, -1), edges,
                                   edges[-1] + self.dx * np.arange(1, ng + 1)])
        self.area = edges**nu
        self.volume = cell_volumes(edges, nu)
        self.inv_volume = 1.0 / self.volume
        self.inv_width = 1.0 / courant_widths(edges, nu)
        # ghost cells beyond the centre get the (signed) areas and volumes of negative radii:
        # finite, and unused there, where walls set the boundary flux
        self.area_ext = extended**nu
        self.volume_ext = cell_volumes(extended, nu)
        self.ghost_centres_left = 0.5 * (extended[:ng] + extended[1:ng + 1])
        self.ghost_centres_right = 0.5 * (extended[ng + n:-1] + extended[ng + n + 1:])
        self.d, self.m, self.en = (np.ascontiguousarray(q, dtype=float) for q in averages)
        self.rho, self.u, self.p = (np.zeros(n + 2 * ng) for _ in range(3))
        self.wl, self.wr = np.zeros((3, n + 1)), np.zeros((3, n + 1))
        self.fluxes = np.zeros((4, n + 1))  # mass, momentum, energy, face pressure
        self.flattening = np.zeros(n + 2 * ng)
        self.left_kind = _GHOST_KINDS[left.kind]
        self.right_kind = _GHOST_KINDS[right.kind]
        self.left_state = np.zeros((3, ng))
        self.right_state = np.zeros((3, ng))

    # ----------------------------------------------------------------- stepping
    def stable_dt(self, t: float) -> float:
        """Refresh the primitives at time t and return min_j w_j / (|u_j| + c_j) (inf if nothing moves).

        w_j is the Courant width of :mod:`sph1d.reference.grid_geometry`.
        """
        max_rate = self._primitives(t, self.gas.sound_speed_squared(t))
        return 1.0 / max_rate if max_rate > 0.0 else math.inf

    def advance(self, t: float, dt: float) -> None:
        """One time step from t to t + dt (the primitives must be those of time t)."""
        self._ghosts(t)
        ng, n = self.ng, self.n
        if self.scheme.reconstruction == "constant":
            csq = self.gas.sound_speed_squared(t)
            left = (q[ng - 1:ng + n] for q in (self.rho, self.u, self.p))
            right = (q[ng:ng + n + 1] for q in (self.rho, self.u, self.p))
        else:
            csq = self.gas.sound_speed_squared(t + 0.5 * dt)
            if self.scheme.reconstruction == "linear":
                hancock_states(self.rho, self.u, self.p, ng, n, self.area_ext, self.volume_ext, self.dx, dt,
                               self.gas.eos, self.gamma, csq, self.limiter, self.wl, self.wr)
            else:
                ppm_states(self.rho, self.u, self.p, ng, n, self.nu, self.area_ext, self.volume_ext, self.dx, dt,
                           self.gas.eos, self.gamma, csq, self.wl, self.wr, self.flattening)
            left, right = self.wl, self.wr
        flux_update(*left, *right, self.area, self.inv_volume, dt, self.gas.eos, self.riemann,
                    self.gamma, csq, self.left_kind == REFLECT, self.right_kind == REFLECT, *self.fluxes,
                    self.d, self.m, self.en)

    # --------------------------------------------------------------- output
    def fields(self, t: float) -> dict:
        """Standard fields at time t (recomputes the primitives from the conserved state)."""
        csq = self.gas.sound_speed_squared(t)
        self._primitives(t, csq)
        interior = slice(self.ng, self.ng + self.n)
        rho, u, p = (q[interior].copy() for q in (self.rho, self.u, self.p))
        if self.gas.eos == IDEAL:
            e = p / ((self.gas.gamma - 1.0) * rho)
            c = np.sqrt(self.gas.gamma * p / rho)
        else:
            e = np.full(self.n, np.nan)
            c = np.full(self.n, math.sqrt(csq))
        return {
            "edges": self.edges.copy(),
            "position": 0.5 * (self.edges[:-1] + self.edges[1:]),
            "density": rho,
            "velocity": u,
            "pressure": p,
            "specific_internal_energy": e,
            "sound_speed": c,
            "mass": rho * self.volume,
        }

    # ----------------------------------------------------------------- helpers
    def _primitives(self, t: float, csq: float) -> float:
        max_rate, bad, code = conserved_to_primitive(self.d, self.m, self.en, self.ng, self.gas.eos,
                                                     self.gamma, csq, self.inv_width, self.rho, self.u, self.p)
        if bad >= 0:
            r = 0.5 * (self.edges[bad] + self.edges[bad + 1])
            raise ReferenceSolverError(
                f"{self.scheme.name}: {_BAD_MESSAGES[code]} in cell {bad} (r = {r:.6g}) at t = {t:.9g} "
                f"(density {self.d[bad]!r}, momentum {self.m[bad]!r}, energy {self.en[bad]!r})"
            )
        return max_rate

    def _ghosts(self, t: float) -> None:
        csq = self.gas.sound_speed_squared(t)
        for spec, centres, state in ((self.left, self.ghost_centres_left, self.left_state),
                                     (self.right, self.ghost_centres_right, self.right_state)):
            if spec.kind == "inflow":
                rho, u, p = spec.condition.state_at(centres, t)
                state[0], state[1] = rho, u
                state[2] = p if self.gas.eos == IDEAL else csq * rho
        fill_ghosts(self.rho, self.u, self.p, self.ng, self.n, self.left_kind, self.right_kind,
                    self.left_state, self.right_state)
