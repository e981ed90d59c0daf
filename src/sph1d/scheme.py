"""The SPH scheme: formulation, kernel, viscosity, smoothing length, chosen by name.

:class:`SPHScheme` binds the compiled loops of :mod:`sph1d.sph` to one
``[sph]`` configuration section and turns a
:class:`~sph1d.state.ParticleState` into rates.  Formulations, kernels,
density and smoothing modes are registry names (checked here):

- formulation ``paper`` (Zubov & Lebedev, as published: classical pairs,
  the averaged kernel for particles near the axis) or ``omang`` (the
  averaged kernel everywhere, exactly energy-conserving) — see
  :mod:`sph1d.sph.rates`;
- density ``continuity`` (integrate drho/dt, the paper's eq. 2) or
  ``summation`` (rho_i = sum_j mu_j W_ij, averaged kernel near the axis);
- smoothing length h_i = h_factor * Delta_i from the local particle spacing:
  ``spacing`` (the harmonic mean of the distances to the two neighbours) or
  ``mass`` (Delta_i = m_i / (r_i^nu rho_i), the width of the particle's shell).

Time step (Monaghan 1992, a relative-velocity and a compression limit)::

    dt = min_i min( courant h_i / v_i,  force_factor sqrt(h_i / |du_i/dt|),
                    courant rho_i / |drho_i/dt| )
    v_i = max( c_i (1 + 1.2 alpha) + 1.2 beta max_j |mu_ij|,  max_j |u_i - u_j| )
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sph1d.boundaries import Boundary
from sph1d.config import SPHSection
from sph1d.eos import EquationOfState
from sph1d.geometry import shell_width
from sph1d.kernels import kernel_code
from sph1d.sph.ghosts import MIRROR, PERIODIC, with_ghosts
from sph1d.sph.neighbours import neighbour_windows
from sph1d.sph.rates import FORMULATIONS, compute_rates, summation_density
from sph1d.state import ParticleState

DENSITY_MODES = ("continuity", "summation")
SMOOTHING_MODES = ("spacing", "mass")


@dataclass
class Rates:
    """Time derivatives of the real particles and the boundary power.

    ``drift`` is the XSPH correction to dr/dt; ``vsig`` the signal speed;
    ``compression`` the SPH estimate of drho/dt (eq. 2) also where the
    density comes from summation and ``drho`` is zero;
    ``power_left``/``power_right`` the rate of work of the ghosts of each end
    on the gas, sum_i m_i (u_i du_i + de_i) restricted to ghost neighbours.
    """

    drho: np.ndarray
    du: np.ndarray
    de: np.ndarray
    drift: np.ndarray
    vsig: np.ndarray
    compression: np.ndarray
    power_left: float
    power_right: float


@dataclass
class StepLimit:
    """The time step and what limits it: criterion name and particle index."""

    dt: float
    criterion: str
    particle: int


class SPHScheme:
    """One configured SPH discretisation of the 1D gas-dynamics equations."""

    def __init__(self, nu: int, eos: EquationOfState, left: Boundary, right: Boundary, sph: SPHSection):
        if nu not in (0, 1, 2):
            raise ValueError(f"nu = {nu!r} is not one of 0, 1, 2")
        for name, allowed in (("formulation", FORMULATIONS), ("density", DENSITY_MODES), ("smoothing", SMOOTHING_MODES)):
            if getattr(sph, name) not in allowed:
                raise ValueError(f"sph.{name} = {getattr(sph, name)!r} is not one of {', '.join(allowed)}")
        self.nu = nu
        self.eos = eos
        self.left = left
        self.right = right
        self.kernel = kernel_code(sph.kernel)
        self.formulation = FORMULATIONS[sph.formulation]
        self.summation = sph.density == "summation"
        self.smoothing = sph.smoothing
        self.h_factor = sph.h_factor
        self.alpha = sph.alpha
        self.beta = sph.beta
        self.eta = sph.eta
        self.axis_factor = sph.axis_factor
        self.xsph = sph.xsph

    # -- derived quantities ---------------------------------------------------

    def smoothing_length(self, state: ParticleState) -> np.ndarray:
        """h_i = h_factor * Delta_i with Delta_i the local particle spacing.

        ``spacing``: Delta_i = 2 a b / (a + b), the harmonic mean of the
        distances a, b to the two neighbours (mirror images beyond a wall;
        at the centre and at a free end the one distance there is).  The
        harmonic mean follows the closer neighbour, so h shrinks at once
        where a shock squeezes particles together.  ``mass``: Delta_i is the
        width of the shell of volume m_i / rho_i at r_i, m_i / (r_i^nu rho_i)
        away from the axis (:func:`sph1d.geometry.shell_width`).
        """
        if self.smoothing == "mass":
            return self.h_factor * shell_width(state.r, state.m / state.rho, self.nu)
        r = state.r
        t = state.t
        left, right = self.left, self.right
        gaps = np.diff(r)
        if left.ghosts == PERIODIC:
            wrap = r[0] + (right.position(t) - left.position(t)) - r[-1]
            first, last = wrap, wrap
        else:
            first = 2.0 * (r[0] - left.position(t)) if left.ghosts == MIRROR else gaps[0]
            last = 2.0 * (right.position(t) - r[-1]) if right.ghosts == MIRROR else gaps[-1]
        before = np.concatenate(([first], gaps))
        after = np.concatenate((gaps, [last]))
        return self.h_factor * 2.0 * before * after / (before + after)

    def refresh(self, state: ParticleState) -> None:
        """Update h, (summation) density, pressure and sound speed of ``state`` in place.

        For a gas whose pressure does not depend on E (isothermal), E is set
        to P / rho = c^2 so that the field means the same as in the exact solution.
        """
        state.h = self.smoothing_length(state)
        if self.summation:
            ext, first = self._extend(state)
            er, eu, erho, ep, ec, eh, em = ext
            lo, hi = neighbour_windows(er, eh)
            state.rho = summation_density(
                self.nu, self.kernel, self.formulation, er, eh, em, lo, hi,
                first, first + state.n, self.axis_factor,
            )
            state.h = self.smoothing_length(state)
        state.p, state.c = self.eos.evaluate(state.rho, state.e, state.t)
        if not self.eos.uses_energy:
            state.e = state.c * state.c  # P / rho, what the exact solutions report as E

    def _extend(self, state: ParticleState):
        left, right = self.left, self.right
        t = state.t
        ext = with_ghosts(
            self.nu, state.r, state.u, state.rho, state.p, state.c, state.h, state.m,
            left.ghosts, left.position(t), left.velocity(t),
            right.ghosts, right.position(t), right.velocity(t),
        )
        first = ext[-1]
        if self.nu > 0 and left.ghosts == MIRROR and first > 0 and ext[0][0] <= 0.0:
            raise ValueError(
                f"the inner wall at r = {left.position(t):g} is too close to the axis for mirror ghosts "
                f"(an image falls at r = {ext[0][0]:g}); use r_min = 0 with boundaries.left = 'centre'"
            )
        return ext[:-1], first

    def through_centre(self, r: np.ndarray, *velocities: np.ndarray) -> None:
        """Reflect, in place, shells that moved through the centre: r -> -r, u -> -u.

        A shell at -r is the same shell at r moving the other way.
        """
        if self.left.name == "centre" and r[0] < 0.0:
            through = r < 0.0
            r[through] = -r[through]
            for u in velocities:
                u[through] = -u[through]

    # -- rates and time step -------------------------------------------------

    def rates(self, state: ParticleState) -> Rates:
        """Refresh the derived quantities of ``state`` and return its time derivatives."""
        self.refresh(state)
        (er, eu, erho, ep, ec, eh, em), first = self._extend(state)
        lo, hi = neighbour_windows(er, eh)
        drho, du, de, drift, vsig, power_left, power_right = compute_rates(
            self.nu, self.kernel, self.formulation, er, eu, erho, ep, ec, eh, em, lo, hi,
            first, first + state.n, self.alpha, self.beta, self.eta, self.axis_factor, self.xsph,
        )
        if not self.eos.uses_energy:
            de[:] = 0.0
        compression = drho
        if self.summation:
            drho = np.zeros_like(compression)  # rho is a function of the positions
        return Rates(drho, du, de, drift, vsig, compression, float(power_left.sum()), float(power_right.sum()))

    def time_step(self, state: ParticleState, rates: Rates, courant: float, force_factor: float) -> StepLimit:
        """The largest stable explicit step (see the module docstring) and what limits it."""
        h = state.h
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            candidates = {
                "signal speed": courant * h / rates.vsig,
                "acceleration": force_factor * np.sqrt(h / np.abs(rates.du)),
                "compression": courant * state.rho / np.abs(rates.compression),
            }
        best = StepLimit(math.inf, "none", -1)
        for name, values in candidates.items():
            values = np.where(np.isnan(values), np.inf, values)
            i = int(np.argmin(values))
            if values[i] < best.dt:
                best = StepLimit(float(values[i]), name, i)
        return best
