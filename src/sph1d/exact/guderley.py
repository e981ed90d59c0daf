r"""The Guderley converging and reflected shock in a cold ideal gas (nu = 1, 2).

A strong shock converges on the axis (nu = 1) or the centre (nu = 2) through
an ideal gas at rest with density rho0 and zero pressure, focuses at t_f and
reflects.  The flow is self-similar (Guderley 1942): with ``tau = t - t_f``
the converging shock is at ``r_s = A (-tau)^alpha``, the reflected one at
``r_r = A (tau / B)^alpha``, and every field is a power of r times a function
of ``x = tau (A/r)^(1/alpha)``.  The exponent alpha and the reflected-shock
coordinate B are eigenvalues of the reduced equations, found in
:mod:`sph1d.exact.guderley_similarity`; the equations are in
:mod:`sph1d.exact.guderley_equations` and docs/exact_guderley.md.

Normalisation.  The shock passes the radius ``r0`` at ``t = 0``, so
``A = r0 t_f^-alpha`` and its speed there is ``D0 = alpha r0 / t_f``.  The
time scale is set by exactly one of ``t_focus`` (t_f), ``shock_speed`` (D0)
or ``post_shock_pressure`` (``p_s = 2 rho0 D0^2/(gamma+1)`` at t = 0); by
default ``post_shock_pressure = 1``.  For gamma = 5/3, nu = 2, rho0 = r0 = 1
this gives t_f = 0.596152 and the reflected shock meets the particle that
started at r0 (the piston of the test of Zubov & Lebedev) at t = 0.789577;
the paper prints 0.5958 and 0.7895 (see docs/exact_guderley.md for why both
cannot hold at once).

Fields, with ``D0 (r/r0)^(1-1/alpha)`` the velocity scale,

    u = D0 (r/r0)^(1-1/alpha) U(x),   c^2 = D0^2 (r/r0)^(2-2/alpha) W(x),
    rho = rho0 G(x),   p = rho c^2 / gamma,   e = c^2 / (gamma (gamma-1)).

Gas particles: the mass inside r is ``rho0 r^(nu+1) G (1 - x U)/(nu+1)``, so
the particle that started at rest at radius a sits where
``r^(nu+1) G (1 - x U) = a^(nu+1)`` (:meth:`GuderleySolver.particle_path`).

References
----------
G. Guderley, Luftfahrtforschung 19 (1942) 302-312.
R. B. Lazarus, SIAM J. Numer. Anal. 18 (1981) 316-371.
A. D. Zubov, A. M. Lebedev, SPH method for gas-dynamics problems with
spherical and cylindrical symmetries (RFNC-VNIITF), the Guderley test.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from sph1d.exact._base import ExactSolver, Parameter, greater_than, positive
from sph1d.exact.guderley_similarity import GuderleySimilarity
from sph1d.model.geometry import geometry_index


def _curvilinear(value) -> str | None:
    """Check: a cylindrical or spherical geometry (name or nu = 1, 2)."""
    try:
        nu = geometry_index(value)
    except ValueError as err:
        return str(err)
    return None if nu in (1, 2) else "must be cylindrical or spherical (the shock needs an axis or a centre)"


def _optional_positive(value) -> str | None:
    """Check: None or a finite number > 0."""
    return None if value is None else positive(value)


@lru_cache(maxsize=16)
def similarity_solution(nu: int, gamma: float) -> GuderleySimilarity:
    """The reduced Guderley solution for ``nu`` and ``gamma`` (cached: it costs about a second)."""
    return GuderleySimilarity(nu, gamma)


class GuderleySolver(ExactSolver):
    """Guderley's converging shock and its reflection from the centre or axis.

    Call as ``solver(r, t)``; ``t`` may be before or after the focusing time
    ``t_f``.  Extra methods: :meth:`shock_position`, :meth:`particle_path`,
    :meth:`piston`.
    """

    name = "guderley"
    parameters = {
        "geometry": Parameter("spherical", "cylindrical or spherical (nu = 1, 2)", _curvilinear),
        "gamma": Parameter(5.0 / 3.0, "ratio of specific heats of the ideal gas", greater_than(1.0)),
        "rho0": Parameter(1.0, "density of the cold gas at rest ahead of the converging shock", positive),
        "r0": Parameter(1.0, "radius the converging shock passes at t = 0 (the piston starts there)", positive),
        "t_focus": Parameter(None, "focusing time t_f (sets the time scale; give at most one of three)",
                             _optional_positive),
        "shock_speed": Parameter(None, "speed of the converging shock at r0, t = 0 (sets the time scale)",
                                 _optional_positive),
        "post_shock_pressure": Parameter(None, "pressure behind the shock at r0, t = 0 (the default scale: 1)",
                                         _optional_positive),
    }

    def _setup(self) -> None:
        given = [k for k in ("t_focus", "shock_speed", "post_shock_pressure") if self.params[k] is not None]
        if len(given) > 1:
            raise ValueError(
                f"GuderleySolver: give at most one of t_focus, shock_speed, post_shock_pressure "
                f"(got {', '.join(f'{k} = {self.params[k]!r}' for k in given)})"
            )
        self.nu = geometry_index(self.params["geometry"])
        gamma, rho0, r0 = float(self.params["gamma"]), float(self.params["rho0"]), float(self.params["r0"])
        self.similarity = sim = similarity_solution(self.nu, gamma)
        self.alpha, self.lam = sim.alpha, sim.lam
        if self.params["t_focus"] is not None:
            self.t_f = float(self.params["t_focus"])
        else:
            speed = self.params["shock_speed"]
            if speed is None:
                pressure = self.params["post_shock_pressure"]
                pressure = 1.0 if pressure is None else float(pressure)
                speed = math.sqrt(0.5 * (gamma + 1.0) * pressure / rho0)
            self.t_f = sim.alpha * r0 / float(speed)
        self.shock_speed_initial = sim.alpha * r0 / self.t_f
        self._gamma, self._rho0, self._r0 = gamma, rho0, r0
        self._build_path_table()

    # ------------------------------------------------------------------ similarity coordinates
    def similarity_coordinate(self, r, t: float):
        """``x = ((t - t_f)/t_f) (r0/r)^(1/alpha)``: -1 on the converging shock, B on the reflected one."""
        r = np.asarray(r, dtype=float)
        tau = (t - self.t_f) / self.t_f
        with np.errstate(divide="ignore", invalid="ignore"):
            return tau * (self._r0 / r) ** self.lam

    def shock_position(self, t):
        """Radius of the converging shock (t < t_f) or of the reflected shock (t > t_f).

        ``r_s = r0 (1 - t/t_f)^alpha`` and ``r_r = r0 ((t/t_f - 1)/B)^alpha``.
        """
        tau = (np.asarray(t, dtype=float) - self.t_f) / self.t_f
        b = self.similarity.x_reflected
        return self._r0 * np.where(tau < 0.0, np.abs(tau), np.abs(tau) / b) ** self.alpha

    def _fields(self, r, x):
        """Physical fields at radii r (> 0) and similarity coordinates x."""
        u_, w, g = self.similarity.state(x)
        scale = self.shock_speed_initial * (r / self._r0) ** (1.0 - self.lam)
        with np.errstate(invalid="ignore"):
            u = scale * u_
            c2 = scale * scale * w
        rho = self._rho0 * g
        gamma = self._gamma
        return rho, u, rho * c2 / gamma, c2 / (gamma * (gamma - 1.0))

    def _profiles(self, r, t):
        rho = np.empty_like(r)
        u = np.empty_like(r)
        p = np.empty_like(r)
        e = np.empty_like(r)
        off = r > 0.0
        x = self.similarity_coordinate(r[off], t)
        rho[off], u[off], p[off], e[off] = self._fields(r[off], x)
        centre = ~off
        if np.any(centre):
            rho[centre], u[centre], p[centre], e[centre] = self._centre_state(t)
        return rho, u, p, e

    def _centre_state(self, t):
        """State at r = 0: at rest before the shock arrives, the focus singularity, or the hot centre after."""
        if t < self.t_f:
            return self._rho0, 0.0, 0.0, 0.0
        if t == self.t_f:
            return self._rho0 * self.similarity.state(0.0)[2][0], -math.inf, math.inf, math.inf
        tau = t - self.t_f
        a_const = self._r0 * self.t_f ** (-self.alpha)
        p = (self._rho0 * self.alpha ** 2 * a_const ** 2 * tau ** (2.0 * self.alpha - 2.0)
             * self.similarity.centre_pressure_coefficient / self._gamma)
        return 0.0, 0.0, p, math.inf

    # ------------------------------------------------------------------ jumps and numbers
    def jumps(self, t):
        if t <= self.t_f:
            return {"shock": float(self.shock_position(t))}
        return {"reflected_shock": float(self.shock_position(t))}

    def info(self, t):
        sim = self.similarity
        out = {
            "alpha": sim.alpha,
            "t_focus": self.t_f,
            "shock_speed_initial": self.shock_speed_initial,
            "x_sonic": sim.x_sonic,
            "V_sonic": sim.v_sonic,
            "C_sonic": math.sqrt(sim.z_sonic),
            "x_reflected_shock": sim.x_reflected,
            "density_at_focus": self._rho0 * float(sim.state(0.0)[2][0]),
            "t_reflected_shock_at_piston": self.reflected_shock_arrival(self._r0),
        }
        r_s = float(self.shock_position(t))
        tau = t - self.t_f
        if tau < 0.0:
            speed = -self.alpha * r_s / (-tau)
            rho, u, p, _ = self._fields(np.array([r_s]), np.array([-1.0]))
            out.update(shock_position=r_s, shock_speed=speed, post_shock_density=rho[0],
                       post_shock_velocity=u[0], post_shock_pressure=p[0])
        elif tau > 0.0:
            speed = self.alpha * r_s / tau
            b = sim.x_reflected
            ahead = self._fields(np.array([r_s]), np.array([b]))
            behind = self._fields(np.array([r_s]), np.array([np.nextafter(b, np.inf)]))
            out.update(shock_position=r_s, shock_speed=speed,
                       pre_shock_density=ahead[0][0], pre_shock_velocity=ahead[1][0],
                       pre_shock_pressure=ahead[2][0],
                       post_shock_density=behind[0][0], post_shock_velocity=behind[1][0],
                       post_shock_pressure=behind[2][0])
        return {k: float(v) for k, v in out.items()}

    # ------------------------------------------------------------------ gas particles
    def _build_path_table(self):
        """Table of ``F(x) = x mu(x)^(-lam/(nu+1))``, monotone in x, for inverting particle paths.

        Along the path of the particle that started at radius a,
        ``r = a mu(x)^(-1/(nu+1))`` and ``(t - t_f)/t_f = (a/r0)^lam F(x)``.
        """
        sim = self.similarity
        x = np.concatenate([np.linspace(-1.0, 0.0, 2001), np.geomspace(1e-12, 1e15, 4000)])
        f = x * sim.lagrangian_invariant(x) ** (-self.lam / (self.nu + 1))
        f[np.isclose(x, 0.0, atol=0.0)] = 0.0
        if not np.all(np.diff(f) > 0.0):
            raise RuntimeError("Guderley: particle paths are not monotone in x (solution inaccurate)")
        self._path_x, self._path_f = x, f

    def _path_coordinate(self, target):
        """x with ``F(x) = target``: the table gives a bracket, the Illinois method refines it.

        Vectorised regula falsi with the Illinois modification (halving the
        retained end's value when the same end is kept twice) converges
        superlinearly on the smooth, monotone F inside one table interval.
        """
        power = -self.lam / (self.nu + 1)

        def f(x):
            return x * self.similarity.lagrangian_invariant(x) ** power - target

        k = np.clip(np.searchsorted(self._path_f, target) - 1, 0, self._path_f.size - 2)
        lo, hi = self._path_x[k].copy(), self._path_x[k + 1].copy()
        f_lo, f_hi = self._path_f[k] - target, self._path_f[k + 1] - target
        x = lo.copy()
        side = np.zeros(target.size, dtype=int)
        for _ in range(40):
            with np.errstate(invalid="ignore", divide="ignore"):
                x = np.where(f_hi != f_lo, (lo * f_hi - hi * f_lo) / (f_hi - f_lo), lo)
            x = np.clip(x, lo, hi)
            fx = f(x)
            low_side = fx < 0.0
            f_hi = np.where(low_side & (side == -1), 0.5 * f_hi, f_hi)
            f_lo = np.where(~low_side & (side == 1), 0.5 * f_lo, f_lo)
            lo, f_lo = np.where(low_side, x, lo), np.where(low_side, fx, f_lo)
            hi, f_hi = np.where(low_side, hi, x), np.where(low_side, f_hi, fx)
            side = np.where(low_side, -1, 1)
            if np.all((hi - lo) <= 4e-16 * np.maximum(np.abs(x), 1e-300)) or np.all(fx == 0.0):
                break
        return x

    def particle_path(self, r_initial: float, t):
        """Position and velocity of the gas particle that started at rest at radius ``r_initial``.

        The particle stays at rest until the converging shock reaches it at
        ``t = t_f (1 - (r_initial/r0)^(1/alpha))``; then its similarity
        coordinate x solves ``(t - t_f)/t_f = (r_initial/r0)^lam F(x)`` and
        ``r = r_initial mu(x)^(-1/(nu+1))``, ``u = D0 (r/r0)^(1-lam) U(x)``
        (mass conservation in the self-similar Lagrangian coordinate; see
        :meth:`GuderleySimilarity.lagrangian_invariant`).

        Parameters
        ----------
        r_initial : float
            Initial radius of the particle, > 0.
        t : float or array_like
            Times.

        Returns
        -------
        r, u : ndarray
            Position and velocity at the times t.
        """
        if not (isinstance(r_initial, (int, float, np.floating, np.integer)) and r_initial > 0
                and math.isfinite(r_initial)):
            raise ValueError(f"r_initial = {r_initial!r} must be a finite number > 0")
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if not np.all(np.isfinite(t)):
            raise ValueError("t must be finite")
        target = (t - self.t_f) / self.t_f * (r_initial / self._r0) ** (-self.lam)
        r = np.full_like(t, float(r_initial))
        u = np.zeros_like(t)
        moving = target >= -1.0
        if np.any(moving):
            if np.max(target[moving]) > self._path_f[-1]:
                raise ValueError(f"t = {np.max(t)!r} is too late for the particle path table")
            x = self._path_coordinate(target[moving])
            r_moving = r_initial * self.similarity.lagrangian_invariant(x) ** (-1.0 / (self.nu + 1))
            r[moving] = r_moving
            u[moving] = self._fields(r_moving, x)[1]
        return r, u

    def shock_arrival(self, r_initial: float) -> float:
        """Time the converging shock reaches the particle that started at ``r_initial`` (= a).

        ``t = t_f (1 - (a/r0)^(1/alpha))``.
        """
        return self.t_f * (1.0 - (r_initial / self._r0) ** self.lam)

    def reflected_shock_arrival(self, r_initial: float) -> float:
        """Time the reflected shock reaches the particle that started at ``r_initial``.

        The particle meets the shock at ``x = B``: ``t = t_f [1 + (a/r0)^lam F(B)]``
        with ``F(x) = x mu(x)^(-lam/(nu+1))`` (see :meth:`particle_path`).
        """
        b = self.similarity.x_reflected
        f_b = b * float(self.similarity.lagrangian_invariant(b)[0]) ** (-self.lam / (self.nu + 1))
        return self.t_f * (1.0 + (r_initial / self._r0) ** self.lam * f_b)

    def piston(self, t):
        """Position and velocity ``(r_p, U_p)`` of the piston: the particle that started at r0."""
        return self.particle_path(self._r0, t)
