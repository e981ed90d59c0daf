r"""Exact self-similar converging shock in a homothermal gas (cylinder and sphere).

The gas obeys :math:`p = c(t)^2\rho`: its temperature is uniform in space
(infinite heat conduction) and varies in time.  Ahead of the shock it rests,
:math:`u = 0`, :math:`\rho = \rho_0`; the shock converges as

.. math::

    r_s(t) = r_0 \left(\frac{t_f - t}{t_f - t_0}\right)^{\alpha}, \qquad
    c(t) = \frac{|\dot r_s|}{M} = \frac{\alpha r_0}{M (t_f - t_0)^\alpha}\,|t_f - t|^{\alpha - 1},

reaching the centre at :math:`t_f`.  The exponent :math:`\alpha` is free in
:math:`(1/(\nu+1), 1)`; the Mach number :math:`M(\alpha)` is the eigenvalue
fixed by regular passage of the similarity solution through its sonic point
(:mod:`sph1d.exact.homothermal_similarity`, ``docs/homothermal.md``).  With
c constant (:math:`\alpha = 1`) no such solution exists.

Behind the shock :math:`u = c(t)\,U(\eta)`, :math:`\rho = \rho_0 R(\eta)`,
:math:`\eta = r/(c(t)|t_f - t|)`.  The profiles are those of the flow in
infinite space; the piston of the paper's test is the gas particle at the
shock at :math:`t_0` (:meth:`HomothermalSolver.piston`), and the flow inside
its path is the piston problem's exact solution.  After focusing, with
:math:`c(t)` continued as :math:`C|t - t_f|^{\alpha-1}`, the reflected
phase is self-similar too: a reflected shock :math:`r = \eta_r c(t)(t - t_f)`
leaves gas at rest behind it.

``specific_internal_energy`` is not used by this equation of state; the
solver returns :math:`c(t)^2 = p/\rho` (the isothermal :math:`RT/\mu`,
uniform in space), which is the specific internal energy of an ideal gas
with :math:`\gamma = 2`; divide by :math:`\gamma - 1` for another
:math:`\gamma`.  At :math:`t = t_f` (focusing) c is infinite for
:math:`\alpha < 1`: density and velocity take their finite limits
(:math:`\rho = \rho_0 R_\infty`, :math:`u \propto r^{1 - 1/\alpha}`), the
pressure and the energy are ``inf``.

References
----------
A. D. Zubov, A. M. Lebedev, the SPH paper reproduced by sph1d, section on the
homothermal self-similar converging spherical shock (start at t = -0.4,
focusing at t = 0, profiles at t = -0.1, -0.02, -0.0008); its ref. 14,
A. D. Zubov, "Self-similar converging shock wave in a homothermal gas",
Zababakhin readings IX, Snezhinsk 2007, pp. 26-27 (not available to us).
"""

from __future__ import annotations

import math

import numpy as np

from sph1d.exact._base import ExactSolver, Parameter, finite, geometry, positive
from sph1d.exact.homothermal_similarity import (
    CONVERGING,
    REFLECTED,
    check_exponent,
    similarity_solution,
)
from sph1d.model.geometry import geometry_index, geometry_name

#: Default similarity exponent (see docs/homothermal.md, "Choice of the default alpha").
DEFAULT_ALPHA = 0.6
#: Relative distance in eta within which a particle counts as being on a shock.
SHOCK_MATCH = 1e-11


class HomothermalSolver(ExactSolver):
    r"""Homothermal self-similar converging (and reflected) shock, :math:`p = c(t)^2\rho`.

    ``solver(r, t)`` gives density, velocity, pressure and
    ``specific_internal_energy`` (:math:`= c(t)^2`, see the module docstring)
    at radii ``r >= 0`` for any time; :meth:`sound_speed`,
    :meth:`particle_path` and :meth:`piston` give the driving data of the
    paper's test.
    """

    name = "homothermal"
    parameters = {
        "geometry": Parameter("spherical", "cylindrical or spherical (nu = 1, 2)", geometry),
        "alpha": Parameter(
            DEFAULT_ALPHA, "similarity exponent, r_s ~ (t_focus - t)^alpha, in (1/(nu+1), 1)", positive
        ),
        "rho0": Parameter(1.0, "density of the gas at rest ahead of the shock", positive),
        "r0": Parameter(1.0, "shock (and piston) radius at t = t0", positive),
        "t0": Parameter(-0.4, "start time: the shock is at r0", finite),
        "t_focus": Parameter(0.0, "focusing time: the shock reaches the centre", finite),
    }

    def _setup(self) -> None:
        self.nu = geometry_index(self.geometry)
        if self.nu == 0:
            raise ValueError(
                "HomothermalSolver: geometry = 'planar': a planar converging shock has no regular "
                "similarity solution (the sonic point needs nu = 1 or 2)"
            )
        try:
            check_exponent(self.alpha, self.nu)
        except ValueError as err:
            raise ValueError(f"HomothermalSolver: {err}") from None
        if not self.t0 < self.t_focus:
            raise ValueError(f"HomothermalSolver: t0 = {self.t0!r} must be < t_focus = {self.t_focus!r}")
        self.similarity = similarity_solution(self.alpha, self.nu)
        shock_coefficient = self.r0 / (self.t_focus - self.t0) ** self.alpha  # r_s = A tau^alpha
        self._sound_coefficient = self.alpha * shock_coefficient / self.similarity.mach  # c = C tau^(alpha-1)

    # ---------------------------------------------------------------- scales
    def _tau_sign(self, t: float) -> tuple[float, int]:
        dt = t - self.t_focus
        return abs(dt), (CONVERGING if dt < 0 else REFLECTED)

    def sound_speed(self, t):
        r"""The isothermal sound speed :math:`c(t) = C|t - t_f|^{\alpha-1}` (inf at t_f).

        :math:`C = \alpha r_0 / (M (t_f - t_0)^\alpha)`, so that the shock
        Mach number :math:`|\dot r_s|/c` is the eigenvalue M.
        """
        tau = np.abs(np.asarray(t, dtype=float) - self.t_focus)
        with np.errstate(divide="ignore"):
            c = self._sound_coefficient * tau ** (self.alpha - 1.0)
        return float(c) if np.ndim(c) == 0 else c

    def _length_scale(self, tau: float) -> float:
        """c(t)|t - t_f| = C tau^alpha: the unit of eta."""
        return self._sound_coefficient * tau**self.alpha

    def _shock_radius(self, tau: float, sign: int) -> float:
        """Radius of the converging (sign -1) or reflected (sign +1) shock at |t - t_f| = tau."""
        if sign == CONVERGING:
            return self.r0 * (tau / (self.t_focus - self.t0)) ** self.alpha
        return self.similarity.eta_reflected * self._length_scale(tau)

    def _eta(self, r, tau: float, sign: int):
        """eta = r / (c tau), written as eta_shock * r / r_shock so that r = r_shock maps exactly."""
        sim = self.similarity
        shock = sim.eta_shock if sign == CONVERGING else sim.eta_reflected
        return shock * (r / self._shock_radius(tau, sign))

    # -------------------------------------------------------------- profiles
    def _profiles(self, r: np.ndarray, t: float):
        if r.size and r[0] < 0:
            raise ValueError(f"r = {r[0]!r}: radii must be >= 0")
        tau, sign = self._tau_sign(t)
        sim = self.similarity
        if tau == 0.0:
            rho = np.full_like(r, self.rho0 * sim.far_density)
            with np.errstate(divide="ignore"):
                u = sim.far_coefficient * self._sound_coefficient ** (1.0 / self.alpha) * r**sim.far_exponent
            inf = np.full_like(r, math.inf)
            return rho, u, inf, inf
        c = self.sound_speed(t)
        U, R = sim.state(self._eta(r, tau, sign), sign)
        rho = self.rho0 * R
        return rho, c * U, c * c * rho, np.full_like(r, c * c)

    def _shock(self, t: float) -> tuple[float, float]:
        """(position, dr/dt) of the converging shock before t_f, the reflected one after."""
        tau, sign = self._tau_sign(t)
        if tau == 0.0:
            return 0.0, sign * math.inf
        radius = self._shock_radius(tau, sign)
        return radius, sign * self.alpha * radius / tau

    def jumps(self, t: float) -> dict[str, float]:
        """{"shock": radius}: the converging shock before t_focus, the reflected one after."""
        return {"shock": self._shock(t)[0]}

    def enclosed_mass(self, r, t: float):
        r"""Mass per unit angle inside radius r at time t, :math:`\int_0^r \rho r'^\nu dr'`.

        From the closed form :math:`\rho_0 (c\tau)^{\nu+1}\mu(\eta)`,
        :math:`\mu = -sR\eta^\nu W/(\alpha(\nu+1))` (``docs/homothermal.md``,
        eq. M1); at :math:`t_f`, :math:`\rho_0 R_\infty r^{\nu+1}/(\nu+1)`.
        """
        r = np.asarray(r, dtype=float)
        tau, sign = self._tau_sign(t)
        nu1 = self.nu + 1
        if tau == 0.0:
            m = self.rho0 * self.similarity.far_density * r**nu1 / nu1
        else:
            scale = self._length_scale(tau)
            m = self.rho0 * scale**nu1 * self.similarity.mass(np.atleast_1d(r) / scale, sign)
        return float(m[0]) if np.ndim(r) == 0 else m.reshape(r.shape)

    def particle_path(self, r_start: float, t):
        """Radius and velocity at times t of the gas particle that is at ``r_start`` at t0.

        The particle is found from the conservation of the mass inside it,
        :meth:`enclosed_mass` (r(t), t) = enclosed_mass(r_start, t0).

        Returns
        -------
        (r, u) : arrays of the shape of t (floats for scalar t).
        """
        if not (r_start > 0 and math.isfinite(r_start)):
            raise ValueError(f"r_start = {r_start!r} must be a finite number > 0")
        mass = self.enclosed_mass(r_start, self.t0)
        times = np.atleast_1d(np.asarray(t, dtype=float))
        r = np.empty_like(times)
        u = np.empty_like(times)
        sim, nu1 = self.similarity, self.nu + 1
        for i, ti in enumerate(times):
            tau, sign = self._tau_sign(float(ti))
            if tau == 0.0:
                r[i] = (nu1 * mass / (self.rho0 * sim.far_density)) ** (1.0 / nu1)
                u[i] = self._profiles(np.array([r[i]]), float(ti))[1][0]
                continue
            scale = self._length_scale(tau)
            eta = sim.eta_of_mass(mass / (self.rho0 * scale**nu1), sign)
            r[i] = scale * eta
            # a particle on a shock has the state behind it (the path is right-continuous in t)
            shock = sim.eta_shock if sign == CONVERGING else sim.eta_reflected
            if abs(eta / shock - 1.0) < SHOCK_MATCH:
                eta = shock * (1.0 - sign * SHOCK_MATCH)
            u[i] = self.sound_speed(float(ti)) * sim.state(eta, sign)[0][0]
        if np.ndim(t) == 0:
            return float(r[0]), float(u[0])
        return r.reshape(np.shape(t)), u.reshape(np.shape(t))

    def piston(self, t):
        """Piston path (r_p, U_p) at times t: the particle at the shock, r0, at t0."""
        return self.particle_path(self.r0, t)

    def reflected_shock_at_piston(self) -> float:
        r"""Time at which the reflected shock reaches the piston.

        Behind the reflected shock the gas rests with density
        :math:`\rho_0 R_b`, so the piston's mass :math:`\rho_0 r_0^{\nu+1}/(\nu+1)`
        fills the radius :math:`r_0 R_b^{-1/(\nu+1)} = \eta_r C (t - t_f)^\alpha`.
        """
        sim = self.similarity
        radius = self.r0 * sim.rest_density ** (-1.0 / (self.nu + 1))
        return self.t_focus + (radius / (sim.eta_reflected * self._sound_coefficient)) ** (1.0 / self.alpha)

    # ------------------------------------------------------------------ info
    def info(self, t: float) -> dict[str, float]:
        """Similarity constants and the state at time t (all plain floats).

        Keys: alpha, nu, mach_number (converging shock), shock_position,
        shock_velocity (dr/dt), sound_speed, pressure_ahead (c^2 rho0),
        shock_mach_number (relative to the gas ahead of the current shock),
        density/velocity/pressure_behind_shock, sonic_point_eta (eta_*),
        sonic_point_similarity_velocity (U_*), sonic_point_radius,
        sonic_point_velocity (NaN after focusing), piston_position,
        piston_velocity, density_at_focusing, reflected_shock_eta,
        t_reflected_at_piston.
        """
        sim, a = self.similarity, self.alpha
        tau, sign = self._tau_sign(t)
        c = self.sound_speed(t)
        position, velocity = self._shock(t)
        r_p, u_p = self.piston(t)
        out = {
            "alpha": a,
            "nu": float(self.nu),
            "mach_number": sim.mach,
            "shock_position": position,
            "shock_velocity": velocity,
            "sound_speed": c,
            "pressure_ahead": c * c * self.rho0,
            "sonic_point_eta": sim.eta_sonic,
            "sonic_point_similarity_velocity": sim.velocity_sonic,
            "piston_position": r_p,
            "piston_velocity": u_p,
            "density_at_focusing": self.rho0 * sim.far_density,
            "reflected_shock_eta": sim.eta_reflected,
            "t_reflected_at_piston": self.reflected_shock_at_piston(),
        }
        if tau == 0.0:
            behind = dict(shock_mach_number=math.inf, density=math.nan, velocity=math.nan)
            sonic_r = sonic_u = math.nan
        elif sign == CONVERGING:
            behind = dict(
                shock_mach_number=sim.mach,
                density=self.rho0 * sim.mach**2,
                velocity=velocity * (1.0 - 1.0 / sim.mach**2),
            )
            sonic_r = sim.eta_sonic * self._length_scale(tau)
            sonic_u = c * sim.velocity_sonic
        else:
            behind = dict(shock_mach_number=sim.reflected_mach, density=self.rho0 * sim.rest_density, velocity=0.0)
            sonic_r = sonic_u = math.nan
        out["shock_mach_number"] = behind["shock_mach_number"]
        out["density_behind_shock"] = behind["density"]
        out["velocity_behind_shock"] = behind["velocity"]
        out["pressure_behind_shock"] = c * c * behind["density"]
        out["sonic_point_radius"] = sonic_r
        out["sonic_point_velocity"] = sonic_u
        return {k: float(v) for k, v in out.items()}

    def __repr__(self) -> str:
        return (
            f"HomothermalSolver(geometry={geometry_name(self.nu)!r}, alpha={self.alpha!r}, "
            f"M={self.similarity.mach:.10g})"
        )
