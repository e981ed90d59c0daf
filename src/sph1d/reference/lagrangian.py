"""Lagrangian Godunov-type solver: cells of fixed mass whose faces move with the flow.

Cell j has faces x_j < x_{j+1}, a fixed mass m_j per unit angle, velocity u_j
and specific total energy E_j; its density is m_j / V_j with V_j the exact
shell volume of its faces (so the geometric conservation law holds by
construction).  Each face carries the star state (P*, u*) of the Riemann
problem between its two neighbouring face states, and

    dx_f/dt = u*_f,
    m_j du_j/dt = -(A_j + A_{j+1})/2 (P*_{j+1} - P*_j),
    m_j dE_j/dt = -(A_{j+1} P*_{j+1} u*_{j+1} - A_j P*_j u*_j),

with face areas A = x^nu.  The momentum line is the integral of
-r^nu dP/dr = -d(r^nu P)/dr + P d(r^nu)/dr over the cell with the geometric
part int P dA taken with the mean face pressure (P*_j + P*_{j+1})/2: a
uniform pressure cancels exactly, and the pressure on the centre face (area
0) still acts on the centre cell, which a cold gas converging on the centre
(Noh's problem) needs.  Mass is conserved exactly and total energy to
round-off (the telescoping flux form), up to the work of moving boundaries.  This is Godunov's scheme in Lagrangian form
(Godunov et al., *Numerical Solution of Multidimensional Problems of Gas
Dynamics*, 1976; Toro 2009, sect. 1.6 for the equations in mass coordinates).

* ``lagrange1``: face states = cell states, forward Euler;
* ``lagrange2``: limited linear reconstruction of (rho, u, P) in r between
  cell centres (mirror ghost cells at the boundaries), and the two-stage SSP
  Runge-Kutta method of Shu & Osher (1988).

Boundaries are velocity boundaries (walls, the centre, pistons): the face
moves with the prescribed velocity U_b(t) and carries the pressure of the
Riemann problem between the boundary cell and its mirror image
(rho, 2 U_b - u, P).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph1d.reference.errors import ReferenceSolverError
from sph1d.reference.grid_geometry import cell_volumes, courant_width, shell
from sph1d.reference.reconstruction import limited_slope
from sph1d.reference.riemann import HLLC, IDEAL, hllc_stars, star_state, wall_pressure

BAD_DENSITY = 1
BAD_PRESSURE = 2
BAD_VALUE = 3
TANGLED = 4
_BAD_MESSAGES = {
    BAD_DENSITY: "density not positive",
    BAD_PRESSURE: "negative pressure",
    BAD_VALUE: "non-finite velocity or pressure",
    TANGLED: "tangled cells (faces out of order)",
}
_ROUND_OFF = 1e-10  # relative size of a negative internal energy taken for round-off of a cold gas


@njit(cache=True, error_model="numpy")
def _power(x, nu):
    if nu == 0:
        return 1.0
    if nu == 1:
        return x
    return x * x


@njit(cache=True, error_model="numpy")
def lagrangian_rates(x, mass, u, en, nu, order, limiter, eos, solver, gamma, csq, left_velocity, right_velocity,
                     geometric_width, want_dt, area, rho, p, wl, wr, ustar, pstar, du_dt, de_dt):
    """Face states, face Riemann solutions and the rates of u and E; return (dt limit, bad index, code).

    The time-step limit (inf unless ``want_dt``) is
    min_j w_j / (sqrt(g P_max / rho_j) + max(0, u*_j - u*_{j+1}))
    with P_max the largest of the cell's and its faces' pressures (so that a
    shock's Lagrangian speed is bounded), g = gamma (ideal) or 1 (isothermal,
    where a shock runs at c sqrt(rho*/rho)), and w_j the Courant width of
    :mod:`sph1d.reference.grid_geometry` if ``geometric_width``, else x_{j+1} - x_j.
    The cell states come from a loop without early exits; a bad cell is looked
    for only when that loop saw one.
    """
    n = mass.size
    if not _cell_states(x, mass, u, en, nu, eos, gamma, csq, area, rho, p):
        bad, code = _first_bad_cell(x, mass, u, en, nu, eos, gamma, csq)
        return 0.0, bad, code
    # face states: wr[:, j] just right of face j (cell j's left value), wl[:, j + 1] just left of face j + 1
    for j in range(n):
        r0 = rho[j]
        u0 = u[j]
        p0 = p[j]
        sr = su = sp = 0.0
        if order == 2:
            centre = 0.5 * (x[j] + x[j + 1])
            if j == 0:
                rm, um, pm, cm = r0, 2.0 * left_velocity - u0, p0, 2.0 * x[0] - centre
            else:
                rm, um, pm, cm = rho[j - 1], u[j - 1], p[j - 1], 0.5 * (x[j - 1] + x[j])
            if j == n - 1:
                rp, up, pp, cp = r0, 2.0 * right_velocity - u0, p0, 2.0 * x[n] - centre
            else:
                rp, up, pp, cp = rho[j + 1], u[j + 1], p[j + 1], 0.5 * (x[j + 1] + x[j + 2])
            # slopes times the half width (the limiters are homogeneous of degree one)
            half = 0.5 * (x[j + 1] - x[j])
            back = half / (centre - cm)
            ahead = half / (cp - centre)
            sr = limited_slope((r0 - rm) * back, (rp - r0) * ahead, limiter)
            su = limited_slope((u0 - um) * back, (up - u0) * ahead, limiter)
            if eos == IDEAL:
                sp = limited_slope((p0 - pm) * back, (pp - p0) * ahead, limiter)
            if not (r0 - sr > 0.0 and r0 + sr > 0.0):
                sr = 0.0
            if not (p0 - sp >= 0.0 and p0 + sp >= 0.0):
                sp = 0.0
        wr[0, j] = r0 - sr
        wr[1, j] = u0 - su
        wl[0, j + 1] = r0 + sr
        wl[1, j + 1] = u0 + su
        if eos == IDEAL:
            wr[2, j] = p0 - sp
            wl[2, j + 1] = p0 + sp
        else:
            wr[2, j] = csq * (r0 - sr)
            wl[2, j + 1] = csq * (r0 + sr)
    if eos == IDEAL and solver == HLLC:  # a vectorised loop
        hllc_stars(wl[0, 1:n], wl[1, 1:n], wl[2, 1:n], wr[0, 1:n], wr[1, 1:n], wr[2, 1:n], gamma,
                   pstar[1:n], ustar[1:n])
    else:
        for f in range(1, n):  # the previous star pressure starts the exact solvers' iteration
            pstar[f], ustar[f] = star_state(eos, solver, gamma, csq, wl[0, f], wl[1, f], wl[2, f],
                                            wr[0, f], wr[1, f], wr[2, f], pstar[f])
    ustar[0] = left_velocity
    pstar[0] = wall_pressure(eos, solver, gamma, csq, wr[0, 0], wr[1, 0], wr[2, 0], left_velocity, -1)
    ustar[n] = right_velocity
    pstar[n] = wall_pressure(eos, solver, gamma, csq, wl[0, n], wl[1, n], wl[2, n], right_velocity, 1)
    for j in range(n):
        a_l = area[j]
        a_r = area[j + 1]
        du_dt[j] = -0.5 * (a_l + a_r) * (pstar[j + 1] - pstar[j]) / mass[j]
        de_dt[j] = -(a_r * pstar[j + 1] * ustar[j + 1] - a_l * pstar[j] * ustar[j]) / mass[j]
    dt_limit = math.inf
    if want_dt:
        g = gamma if eos == IDEAL else 1.0
        for j in range(n):
            p_max = max(p[j], max(pstar[j], pstar[j + 1]))
            speed = math.sqrt(g * p_max / rho[j]) + max(0.0, ustar[j] - ustar[j + 1])
            width = courant_width(x[j], x[j + 1], nu) if geometric_width else x[j + 1] - x[j]
            limit = width / speed if speed > 0.0 else math.inf
            dt_limit = limit if limit < dt_limit else dt_limit
    return dt_limit, -1, 0


@njit(cache=True, error_model="numpy")
def _cell_states(x, mass, u, en, nu, eos, gamma, csq, area, rho, p):
    """Face areas, and density and pressure of every cell; False if a cell is bad (tangled, not positive,
    not finite: :func:`_first_bad_cell` says which)."""
    n = mass.size
    for f in range(n + 1):
        area[f] = _power(x[f], nu)
    good = True
    for j in range(n):
        r = mass[j] / shell(x[j], x[j + 1], nu)
        if eos == IDEAL:
            internal = en[j] - 0.5 * u[j] * u[j]
            fine = not internal < -_ROUND_OFF * abs(en[j])
            internal = 0.0 if internal < 0.0 else internal  # a negative one is round-off here
            pr = (gamma - 1.0) * r * internal
        else:
            fine = True
            pr = csq * r
        rho[j] = r
        p[j] = pr
        good &= (x[j + 1] > x[j]) & (r > 0.0) & (r < math.inf) & fine & (abs(pr) < math.inf) & (abs(u[j]) < math.inf)
    return good


@njit(cache=True, error_model="numpy")
def _first_bad_cell(x, mass, u, en, nu, eos, gamma, csq):
    """(index, code) of the first bad cell, checked in the order tangled, density, pressure, values; (-1, 0) if none."""
    for j in range(mass.size):
        if not (x[j + 1] > x[j]):
            return j, TANGLED
        r = mass[j] / shell(x[j], x[j + 1], nu)
        if not (r > 0.0 and math.isfinite(r)):
            return j, BAD_DENSITY
        if eos == IDEAL:
            internal = en[j] - 0.5 * u[j] * u[j]
            if internal < -_ROUND_OFF * abs(en[j]):
                return j, BAD_PRESSURE
            pr = (gamma - 1.0) * r * (0.0 if internal < 0.0 else internal)
        else:
            pr = csq * r
        if not (math.isfinite(pr) and math.isfinite(u[j])):
            return j, BAD_VALUE
    return -1, 0


@njit(cache=True, error_model="numpy")
def lagrangian_update(x, u, en, ustar, du_dt, de_dt, dt, keep, x0, u0, e0):
    """q_new = keep q0 + (1 - keep)(q + dt dq/dt) for the faces x and the cells' u, E, in place."""
    for f in range(x.size):
        v = x[f] + dt * ustar[f]
        x[f] = keep * x0[f] + (1.0 - keep) * v if keep != 0.0 else v
    for j in range(u.size):
        a = u[j] + dt * du_dt[j]
        b = en[j] + dt * de_dt[j]
        if keep != 0.0:
            a = keep * u0[j] + (1.0 - keep) * a
            b = keep * e0[j] + (1.0 - keep) * b
        u[j] = a
        en[j] = b


class LagrangianGrid:
    """State and stepping of a Lagrangian run; driven by :func:`sph1d.reference.solve`.

    The driver calls :meth:`stable_dt` (which evaluates the rates at time t)
    before every :meth:`advance`.
    """

    def __init__(self, scheme, nu, edges, gas, left, right, averages, riemann: int, limiter: int):
        self.scheme = scheme
        self.nu = nu
        self.gas = gas
        self.gamma = getattr(gas, "gamma", 0.0)
        self.left = left
        self.right = right
        self.riemann = riemann
        self.limiter = limiter
        self.order = 2 if scheme.reconstruction == "linear" else 1
        n = edges.size - 1
        self.n = n
        density, momentum, energy = averages
        self.x = np.ascontiguousarray(edges, dtype=float).copy()
        self.mass = density * cell_volumes(self.x, nu)
        self.u = momentum / density
        self.en = energy / density
        self.x0, self.u0, self.e0 = np.empty(n + 1), np.empty(n), np.empty(n)
        self.area = np.zeros(n + 1)
        self.rho, self.p = np.zeros(n), np.zeros(n)
        self.wl, self.wr = np.zeros((3, n + 1)), np.zeros((3, n + 1))
        self.ustar, self.pstar = np.zeros(n + 1), np.zeros(n + 1)
        self.du_dt, self.de_dt = np.zeros(n), np.zeros(n)

    def stable_dt(self, t: float) -> float:
        """Evaluate the rates at time t and return the Courant limit of the time step."""
        return self._rates(t, True)

    def advance(self, t: float, dt: float) -> None:
        """One time step from t to t + dt (the rates must be those of time t)."""
        if self.order == 1:
            self._update(dt, 0.0)
            self._place_pistons(t + dt)
            self._check_order(t + dt)
            return
        np.copyto(self.x0, self.x)
        np.copyto(self.u0, self.u)
        np.copyto(self.e0, self.en)
        self._update(dt, 0.0)
        self._place_pistons(t + dt)
        self._rates(t + dt, False)
        self._update(dt, 0.5)
        self._place_pistons(t + dt)
        self._check_order(t + dt)

    def fields(self, t: float) -> dict:
        """Standard fields at time t."""
        self._rates(t, False)
        rho, p = self.rho.copy(), self.p.copy()
        if self.gas.eos == IDEAL:
            e = p / ((self.gamma - 1.0) * rho)
            c = np.sqrt(self.gamma * p / rho)
        else:
            e = np.full(self.n, np.nan)
            c = np.full(self.n, math.sqrt(self.gas.sound_speed_squared(t)))
        return {
            "edges": self.x.copy(),
            "position": 0.5 * (self.x[:-1] + self.x[1:]),
            "density": rho,
            "velocity": self.u.copy(),
            "pressure": p,
            "specific_internal_energy": e,
            "sound_speed": c,
            "mass": self.mass.copy(),
        }

    # ----------------------------------------------------------------- helpers
    def _rates(self, t: float, want_dt: bool) -> float:
        dt_limit, bad, code = lagrangian_rates(
            self.x, self.mass, self.u, self.en, self.nu, self.order, self.limiter, self.gas.eos, self.riemann,
            self.gamma, self.gas.sound_speed_squared(t), self.left.velocity_at(t), self.right.velocity_at(t),
            self.scheme.time_stepping != "ssp-rk2", want_dt, self.area, self.rho, self.p, self.wl, self.wr, self.ustar,
            self.pstar, self.du_dt, self.de_dt)
        if bad >= 0:
            self._fail(code, bad, t)
        return dt_limit

    def _update(self, dt: float, keep: float) -> None:
        lagrangian_update(self.x, self.u, self.en, self.ustar, self.du_dt, self.de_dt, dt, keep,
                          self.x0, self.u0, self.e0)

    def _place_pistons(self, t: float) -> None:
        for spec, index in ((self.left, 0), (self.right, self.n)):
            if spec.kind == "piston" and spec.condition.position is not None:
                self.x[index] = spec.condition.position_at(t)

    def _check_order(self, t: float) -> None:
        widths = np.diff(self.x)
        if not np.all(widths > 0.0):
            self._fail(TANGLED, int(np.argmin(np.where(np.isnan(widths), -np.inf, widths))), t)

    def _fail(self, code: int, cell: int, t: float):
        raise ReferenceSolverError(
            f"{self.scheme.name}: {_BAD_MESSAGES[code]} in cell {cell} "
            f"(faces {self.x[cell]:.9g}, {self.x[cell + 1]:.9g}) at t = {t:.9g}"
        )
