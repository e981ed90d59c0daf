"""The SPH scheme: formulation, kernel, viscosity, smoothing length, chosen by name.

:class:`SPHScheme` binds the compiled loops of :mod:`sph1d.sph` to one
``[sph]`` configuration section, an EOS and two boundaries.  It builds the
parameter record :class:`~sph1d.sph.layout.Scheme` once, checking every
name against its registry in :mod:`sph1d.names` (an unknown name is an
error here, never a fallback in the loops), and gives the plain path its
rates: the gather loops of :mod:`sph1d.sph.gather` on a
:class:`~sph1d.state.ParticleState`.

- formulation ``paper`` (Zubov & Lebedev, as published: classical pairs,
  the averaged kernel for particles near the axis) or ``omang`` (the
  averaged kernel everywhere, exactly energy-conserving) — see
  :mod:`sph1d.sph.physics`;
- density ``continuity`` (integrate drho/dt, the paper's eq. 2) or
  ``summation`` (rho_i = sum_j mu_j W_ij, averaged kernel near the axis);
- smoothing length h_i = h_factor * Delta_i from the local particle spacing:
  ``spacing`` (the harmonic mean of the distances to the two neighbours) or
  ``mass`` (Delta_i = m_i / (r_i^nu rho_i), the width of the particle's shell).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sph1d import names
from sph1d.config import SPHSection
from sph1d.model.boundaries import Boundary
from sph1d.model.eos import EquationOfState
from sph1d.model.geometry import shell_width
from sph1d.sph import compatible, fused
from sph1d.sph.gather import gather_density, gather_rates
from sph1d.sph.ghosts import pack
from sph1d.sph.layout import (
    AT_SIGNAL, DT_SIGNAL, LIMITS, MIRROR, PERIODIC, QE, QEK, QEO, QPL, QPR, QRHO, QU, QV, QX, SPH_PARAMETERS, STATE_ROWS,
    STEP_REPORT, XR, Ends, Scheme,
)
from sph1d.sph.physics import through_centre
from sph1d.sph.variants import loop_constants, specialised
from sph1d.state import ParticleState


@dataclass
class Rates:
    """Time derivatives of the real particles and the boundary power.

    ``drift`` is the XSPH correction to dr/dt; ``vsig`` the signal speed;
    ``compression`` the SPH estimate of drho/dt (eq. 2) also where the
    density comes from summation and ``drho`` is zero;
    ``power_left``/``power_right`` the rate of work of the ghosts of each end
    on the gas, sum_i m_i (u_i du_i + de_i) restricted to ghost neighbours.
    The compatible energy update (:mod:`sph1d.sph.compatible`): the next
    opening kick of step tau has de = de_open + (tau/4) de_kick (Euler:
    tau/2) and the ghosts' power power + (tau/4) kick (both ends).
    """

    drho: np.ndarray
    du: np.ndarray
    de: np.ndarray
    drift: np.ndarray
    vsig: np.ndarray
    compression: np.ndarray
    power_left: float
    power_right: float
    de_open: np.ndarray | None = None
    de_kick: np.ndarray | None = None
    kick_left: float = 0.0
    kick_right: float = 0.0


@dataclass
class StepLimit:
    """The time step and what limits it: criterion name and particle index."""

    dt: float
    criterion: str
    particle: int


def limit_from(report) -> StepLimit:
    """The smallest of the (dt, particle) pairs of the limit slots of a compiled report."""
    best = StepLimit(math.inf, "none", -1)
    for k, name in enumerate(LIMITS):
        dt = report[DT_SIGNAL + 2 * k]
        if dt < best.dt:
            best = StepLimit(float(dt), name, int(report[AT_SIGNAL + 2 * k]))
    return best


class SPHScheme:
    """One configured SPH discretisation of the 1D gas-dynamics equations.

    Parameters
    ----------
    nu : int
        Symmetry index.
    eos, left, right
        The equation of state and the two ends.
    sph : SPHSection
        The ``[sph]`` section.
    integrator, courant, force_factor, chunk
        What the compiled steps need besides: the ``[time]`` choices.
    """

    def __init__(self, nu: int, eos: EquationOfState, left: Boundary, right: Boundary, sph: SPHSection, *,
                 integrator: str = "leapfrog", courant: float = 0.3, force_factor: float = 0.25, chunk: int = 256):
        if nu not in (0, 1, 2):
            raise ValueError(f"nu = {nu!r} is not one of 0, 1, 2")
        self.nu = nu
        self.eos = eos
        self.left = left
        self.right = right
        names.DENSITIES.code(sph.density)  # an unknown name raises ValueError here
        names.SMOOTHINGS.code(sph.smoothing)
        self.summation = sph.density == "summation"
        self.smoothing = sph.smoothing
        self.h_factor = sph.h_factor
        self.record = Scheme(
            nu=int(nu), kernel=names.KERNELS.code(sph.kernel), formulation=names.FORMULATIONS.code(sph.formulation),
            viscosity=names.VISCOSITIES.code(sph.viscosity), energy=names.ENERGIES.code(sph.energy),
            switch=names.SWITCHES.code(sph.switch),
            integrator=names.INTEGRATORS.code(integrator), eos=names.EOS.code(eos.name),
            uses_energy=bool(eos.uses_energy), courant=float(courant), force_factor=float(force_factor),
            left=int(left.ghosts), right=int(right.ghosts), centre=left.name == "centre", vector=True,
            chunk=int(chunk), **{name: float(getattr(sph, name)) for name in SPH_PARAMETERS},
        )

    def compiled(self, function, **options):
        """``function``, a loop of sph1d.sph, compiled for this scheme's loop constants (sph.variants)."""
        return specialised(function, loop_constants(self.record), **options)

    # -- what the compiled loops read at a time t ------------------------------------------

    def ends(self, t: float) -> Ends:
        """Positions and velocities of the two ends at time t."""
        return Ends(float(self.left.position(t)), float(self.left.velocity(t)),
                    float(self.right.position(t)), float(self.right.velocity(t)))

    def eos_params(self, t: float) -> np.ndarray:
        """The EOS parameter vector at time t."""
        return self.eos.params(t)

    # -- the plain path ----------------------------------------------------------------------

    def smoothing_length(self, state: ParticleState) -> np.ndarray:
        """h_i = h_factor * Delta_i with Delta_i the local particle spacing.

        ``spacing``: Delta_i = 2 a b / (a + b), the harmonic mean of the
        distances a, b to the two neighbours (mirror images beyond a wall;
        at the centre and at a free end the one distance there is; the
        wrapped distance at a periodic end); h follows the closer
        neighbour, so it shrinks at once where a shock squeezes particles
        together (:func:`sph1d.sph.physics.spacing_h`).  ``mass``: Delta_i is
        the width of the shell of volume m_i / rho_i at r_i, m_i / (r_i^nu rho_i)
        away from the axis (:func:`sph1d.model.geometry.shell_width`).
        """
        if self.smoothing == "mass":
            return self.h_factor * shell_width(state.r, state.m / state.rho, self.nu)
        r = state.r
        if self.left.ghosts == PERIODIC:
            t = state.t
            wrap = r[0] + (self.right.position(t) - self.left.position(t)) - r[-1]
            first, last = wrap, wrap
        else:
            first, last = fused.end_gaps(self.record, r, self.ends(state.t))
        h = np.empty(r.size)
        fused.spacing_lengths(self.record, r, h, first, last, 0, r.size)
        return h

    def refresh(self, state: ParticleState) -> None:
        """Update h, (summation) density, pressure and sound speed of ``state`` in place.

        For a gas whose pressure does not depend on E (isothermal), E is set
        to P / rho = c^2 so that the field means the same as in the exact solution.
        """
        state.h = self.smoothing_length(state)
        if self.summation:
            X, first = self._pack(state)
            state.rho = self.compiled(gather_density)(X, first, state.n, self.record)
            state.h = self.smoothing_length(state)
        state.p, state.c = self.eos.evaluate(state.rho, state.e, state.t)
        if not self.eos.uses_energy:
            state.e = state.c * state.c  # P / rho, what the exact solutions report as E

    def _pack(self, state: ParticleState):
        """The packed, ghost-extended array X of ``state`` and the index of its first real particle."""
        S = np.array([getattr(state, name) for name in STATE_ROWS])
        X, first = self.compiled(pack)(S, self.record, self.ends(state.t))
        if self.nu > 0 and self.left.ghosts == MIRROR and first > 0 and X[XR, 0] <= 0.0:
            raise ValueError(
                f"the inner wall at r = {self.left.position(state.t):g} is too close to the axis for mirror ghosts "
                f"(an image falls at r = {X[XR, 0]:g}); use r_min = 0 with boundaries.left = 'centre'"
            )
        return X, first

    def switched(self, state: ParticleState, rates: Rates, dt: float) -> np.ndarray:
        """The viscosity switch after a step dt from ``state`` with its ``rates`` (sph.physics.switched)."""
        if self.record.switch_floor >= 1.0:
            return state.s.copy()
        S = np.array([getattr(state, name) for name in STATE_ROWS])
        Q = np.zeros((QU + 1, state.n))
        Q[QRHO] = rates.compression
        Q[QU] = rates.du
        s = np.empty(state.n)
        fused.switch_after(tuple(self.record), float(dt), S, Q, s)
        return s

    def through_centre(self, r: np.ndarray, *velocities: np.ndarray) -> None:
        """Reflect, in place, shells that moved through the centre: r -> -r, u -> -u (one or two velocities).

        A shell at -r is the same shell at r moving the other way.
        """
        if self.left.name == "centre" and r[0] < 0.0:
            u = velocities[0]
            v = velocities[1] if len(velocities) > 1 else np.empty_like(r)
            through_centre(r, u, v, r.size)

    def rates(self, state: ParticleState) -> Rates:
        """Refresh the derived quantities of ``state`` and return its time derivatives (the gather loops)."""
        self.refresh(state)
        X, first = self._pack(state)
        Q, C = self.compiled(gather_rates)(X, first, state.n, self.record)
        compression = Q[QRHO]
        drho = np.zeros_like(compression) if self.summation else compression
        rates = Rates(drho, Q[QU], Q[QE], Q[QX], Q[QV], compression, float(Q[QPL].sum()), float(Q[QPR].sum()))
        if self.record.energy == names.ENERGIES.code("compatible"):
            nx = X.shape[1]
            D = np.zeros((2, nx))
            D[1, first:first + state.n] = Q[QU]
            compatible.ghost_shifts(D, X, self.record, first, state.n, nx)
            compatible.gathers(C, D, Q, first, nx, 0, state.n)
            compatible.finish(Q, D, Q[QE], Q[QE], state.u, first, 0, state.n, 0.0, False, self.eos.uses_energy)
            _, _, rates.power_left, rates.power_right, rates.kick_left, rates.kick_right = (
                compatible.powers(Q, C, D, state.m, first, state.n, nx, 0, state.n, 0.0, False))
            rates.de_open, rates.de_kick = Q[QEO], Q[QEK]
        return rates

    def time_step(self, state: ParticleState, rates: Rates, courant: float | None = None,
                  force_factor: float | None = None) -> StepLimit:
        """The largest stable explicit step (sph.physics.limits) and what limits it.

        ``courant`` and ``force_factor`` default to the record's.
        """
        record = self.record
        if courant is not None or force_factor is not None:
            record = record._replace(courant=float(record.courant if courant is None else courant),
                                     force_factor=float(record.force_factor if force_factor is None else force_factor))
        S = np.array([getattr(state, name) for name in STATE_ROWS])
        Q = np.array([rates.compression, rates.du, rates.de, rates.drift, rates.vsig])
        report = np.zeros(STEP_REPORT)
        fused.step_limits(tuple(record), S, Q, np.empty((3, state.n)), report)
        return limit_from(report)
