r"""Noh's implosion problem in planar, cylindrical and spherical geometry, any gamma.

A cold (:math:`p = 0`) ideal gas of density :math:`\rho_0` moves uniformly
toward the centre, :math:`u = -u_0`, from :math:`t = 0`.  A shock forms at
:math:`r = 0` and runs outward at constant speed :math:`D`, leaving gas at
rest behind it (W. F. Noh, J. Comput. Phys. 72 (1987) 78-120).

**Ahead of the shock** (:math:`r > Dt`) the gas keeps :math:`u = -u_0`,
:math:`p = 0`, and converging flow compresses it: a shell that started at
:math:`r + u_0 t` has reached :math:`r`, so mass conservation per unit angle
gives

.. math::

    \rho(r, t) = \rho_0 \left(1 + \frac{u_0 t}{r}\right)^{\nu}.

**The shock.**  With :math:`\rho_1 = \rho_0 (1 + u_0/D)^\nu` just ahead of it,
velocity :math:`-u_0` ahead and 0 behind, the jump conditions in the shock
frame read :math:`\rho_1 (u_0 + D) = \rho_2 D` (mass),
:math:`\rho_1 (u_0 + D)^2 = \rho_2 D^2 + p_2` (momentum) and, for a strong
shock into a cold gas, :math:`\rho_2/\rho_1 = (\gamma + 1)/(\gamma - 1)`
(energy).  Hence, for every :math:`\gamma > 1`,

.. math::

    D = \frac{\gamma - 1}{2} u_0,\qquad
    \rho_2 = \rho_0 \left(\frac{\gamma+1}{\gamma-1}\right)^{\nu+1},\qquad
    p_2 = \rho_0 \left(\frac{\gamma+1}{\gamma-1}\right)^{\nu}\frac{\gamma+1}{2} u_0^2,
    \qquad e_2 = \frac{u_0^2}{2},

uniform behind the shock.  For :math:`\gamma = 5/3`: :math:`D = u_0/3`,
:math:`\rho_2 = 4, 16, 64` and :math:`p_2 = 4/3, 16/3, 64/3` (times
:math:`\rho_0 u_0^2`) for :math:`\nu = 0, 1, 2`.
"""

from __future__ import annotations


import numpy as np

from sph1d.exact._base import ExactSolver, Parameter, geometry, greater_than, positive
from sph1d.model.geometry import geometry_index


def _zero(value) -> str | None:
    """Check: exactly 0 (the exact solution is for a cold gas)."""
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool) and value == 0
    return None if ok else "must be 0: Noh's exact solution is for a cold gas"


class NohSolver(ExactSolver):
    """Noh's problem: cold gas flowing in at speed u0, a shock running out at (gamma-1) u0 / 2.

    ``info(t)`` gives the shock position and speed, the pre-shock density just
    ahead of the shock and the post-shock density, pressure and energy.  In
    planar geometry negative x are accepted (gas flows toward x = 0 from both
    sides).  The paper's problem: ``NohSolver()`` (spherical, gamma 5/3) at
    t = 0.6, shock at r = 0.2 with density 64 behind it.
    """

    name = "noh"
    parameters = {
        "geometry": Parameter("spherical", "planar, cylindrical or spherical (or nu = 0, 1, 2)", geometry),
        "gamma": Parameter(5.0 / 3.0, "ratio of specific heats, > 1", greater_than(1.0)),
        "rho0": Parameter(1.0, "initial (uniform) density", positive),
        "u0": Parameter(1.0, "inflow speed magnitude: the gas moves toward the centre at -u0", positive),
        "p0": Parameter(0.0, "initial pressure: 0 (cold gas, the only case with an exact solution)", _zero),
    }

    def _setup(self) -> None:
        self.nu = geometry_index(self.geometry)
        g = self.gamma
        ratio = (g + 1.0) / (g - 1.0)
        self.shock_speed = 0.5 * (g - 1.0) * self.u0
        self.postshock_density = self.rho0 * ratio ** (self.nu + 1)
        self.postshock_pressure = self.rho0 * ratio**self.nu * 0.5 * (g + 1.0) * self.u0**2
        self.preshock_density = self.rho0 * ratio**self.nu  # just ahead of the shock, any t > 0

    def jumps(self, t: float) -> dict[str, float]:
        """``shock`` at D t."""
        return {"shock": self.shock_speed * t}

    def info(self, t: float) -> dict[str, float]:
        """Shock position and speed; densities either side of it; post-shock pressure and energy."""
        return {
            "shock_position": self.shock_speed * t,
            "shock_speed": self.shock_speed,
            "preshock_density": self.preshock_density if t > 0 else self.rho0,
            "postshock_density": self.postshock_density,
            "postshock_pressure": self.postshock_pressure,
            "postshock_specific_internal_energy": 0.5 * self.u0**2,
            "compression_ratio": (self.gamma + 1.0) / (self.gamma - 1.0),
        }

    def _profiles(self, r: np.ndarray, t: float):
        if t < 0:
            raise ValueError(f"t = {t!r} must be >= 0")
        sign = np.ones_like(r)
        if self.nu == 0:  # symmetric about x = 0: the gas flows toward it from both sides
            sign = np.where(r < 0, -1.0, 1.0)
            r = np.abs(r)
        elif np.any(r < 0):
            raise ValueError("radii must be >= 0 in cylindrical and spherical geometry")
        r_s = self.shock_speed * t
        behind = (r <= r_s) & (t > 0)  # the shock itself carries the post-shock state
        with np.errstate(divide="ignore", invalid="ignore"):
            compression = np.where(r > 0, 1.0 + self.u0 * t / np.where(r > 0, r, 1.0), 1.0)
        rho = np.where(behind, self.postshock_density, self.rho0 * compression**self.nu)
        u = np.where(behind, 0.0, -self.u0 * sign)
        p = np.where(behind, self.postshock_pressure, 0.0)
        e = np.where(behind, 0.5 * self.u0**2, 0.0)
        return rho, u, p, e
