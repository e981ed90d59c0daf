"""Time integrators in a registry: the paper's Euler step and second-order schemes.

Contract of an integrator (a class with no state of its own):

1. ``name``: registry key; ``order``: formal order; ``evaluations``: rate
   evaluations per step;
2. ``step(scheme, state, rates, dt)`` advances ``state`` (whose ``rates``
   are already known) by ``dt`` and returns ``(new_state, new_rates, work)``
   (after every drift it lets ``scheme.through_centre`` reflect the shells
   that passed through the centre, with every velocity it will use later):
   the new state with refreshed derived quantities (h, p, c), its rates (for
   the next step's time step and first stage), and the work done on the gas
   by the left and right boundary ghosts during the step;
3. it never modifies ``state`` in place.

The state vector is (r, u, e, rho); dr/dt = u + drift (XSPH), the other
rates come from :meth:`sph1d.engine.scheme.SPHScheme.rates`.  The viscosity
switch s is advanced over each step from the rates at its start
(:meth:`sph1d.engine.scheme.SPHScheme.switched`).  With summation
density rho is recomputed from positions and its integrated value unused.
The registry is bound to the names of :data:`sph1d.names.INTEGRATORS`; the
fused step (:mod:`sph1d.sph.fused`) does the same arithmetic as ``euler``
and ``leapfrog`` in one compiled call.
"""

from __future__ import annotations

from sph1d import names
from sph1d.engine.scheme import Rates, SPHScheme
from sph1d.state import ParticleState


class Euler:
    """The paper's explicit scheme: rho, U, E by one Euler step, then r with the new U.

        U^{n+1} = U^n + tau dU/dt,  E^{n+1} = E^n + tau dE/dt,  rho^{n+1} = rho^n + tau drho/dt,
        r^{n+1} = r^n + tau (U^{n+1} + drift^n)            (Zubov & Lebedev, eqs. 2–5)
    """

    name = "euler"
    order = 1
    evaluations = 1

    @staticmethod
    def step(scheme: SPHScheme, state: ParticleState, rates: Rates, dt: float):
        new = state.copy()
        new.t = state.t + dt
        new.u = state.u + dt * rates.du
        new.e = state.e + dt * rates.de
        new.rho = state.rho + dt * rates.drho
        new.r = state.r + dt * (new.u + rates.drift)
        new.s = scheme.switched(state, rates, dt)
        scheme.through_centre(new.r, new.u)
        new_rates = scheme.rates(new)
        return new, new_rates, (dt * rates.power_left, dt * rates.power_right)


class Leapfrog:
    """Kick–drift–kick leapfrog (velocity Verlet) with a predicted end-of-step state.

        y^{n+1/2} = y^n + tau/2 f^n          (y = u, e, rho)
        r^{n+1}   = r^n + tau (u^{n+1/2} + drift^n)
        f^{n+1}   = f(r^{n+1}, y^{n+1/2} + tau/2 f^n)
        y^{n+1}   = y^{n+1/2} + tau/2 f^{n+1}

    One rate evaluation per step; second order; for a time-reversible force
    it conserves energy to O(tau^2) without secular drift.
    """

    name = "leapfrog"
    order = 2
    evaluations = 1

    @staticmethod
    def step(scheme: SPHScheme, state: ParticleState, rates: Rates, dt: float):
        half = 0.5 * dt
        u_half = state.u + half * rates.du
        e_half = state.e + half * rates.de
        rho_half = state.rho + half * rates.drho
        new = state.copy()
        new.t = state.t + dt
        new.r = state.r + dt * (u_half + rates.drift)
        new.u = u_half + half * rates.du
        new.s = scheme.switched(state, rates, dt)
        scheme.through_centre(new.r, u_half, new.u)
        new.e = e_half + half * rates.de
        new.rho = rho_half + half * rates.drho
        new_rates = scheme.rates(new)
        new.u = u_half + half * new_rates.du
        new.e = e_half + half * new_rates.de
        new.rho = rho_half + half * new_rates.drho
        scheme.refresh(new)
        work = (half * (rates.power_left + new_rates.power_left), half * (rates.power_right + new_rates.power_right))
        return new, new_rates, work


class RK2:
    """Heun's predictor–corrector (the TVD second-order Runge–Kutta scheme).

        y* = y^n + tau f(y^n),   y^{n+1} = y^n + tau/2 (f(y^n) + f(y*))     (y = r, u, e, rho)
    """

    name = "rk2"
    order = 2
    evaluations = 2

    @staticmethod
    def step(scheme: SPHScheme, state: ParticleState, rates: Rates, dt: float):
        half = 0.5 * dt
        trial = state.copy()
        trial.t = state.t + dt
        trial.r = state.r + dt * (state.u + rates.drift)
        trial.u = state.u + dt * rates.du
        trial.e = state.e + dt * rates.de
        trial.rho = state.rho + dt * rates.drho
        trial.s = scheme.switched(state, rates, dt)  # exact for the rates frozen over the step: also new.s
        scheme.through_centre(trial.r, trial.u)
        trial_rates = scheme.rates(trial)
        new = state.copy()
        new.t = trial.t
        new.r = state.r + half * (state.u + rates.drift + trial.u + trial_rates.drift)
        new.u = state.u + half * (rates.du + trial_rates.du)
        new.e = state.e + half * (rates.de + trial_rates.de)
        new.rho = state.rho + half * (rates.drho + trial_rates.drho)
        new.s = trial.s
        scheme.through_centre(new.r, new.u)
        new_rates = scheme.rates(new)
        work = (half * (rates.power_left + trial_rates.power_left), half * (rates.power_right + trial_rates.power_right))
        return new, new_rates, work


INTEGRATORS = {cls.name: cls for cls in (Euler, Leapfrog, RK2)}
names.INTEGRATORS.require(INTEGRATORS, "the integrators of sph1d.engine.integrators")
