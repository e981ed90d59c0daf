"""How a step is computed: the plain path or the fused, compiled one.

A *stepper* advances the particles of an :class:`~sph1d.scheme.SPHScheme` by
one global time step and is what :class:`~sph1d.simulation.Simulation`
calls:

1. ``time_step(state, rates, courant, force_factor)`` -> StepLimit;
2. ``step(state, rates, dt)`` -> ``(new_state, new_rates, work, suspect)``:
   ``work`` the work of the left and right ghosts during the step,
   ``suspect`` False only if the compiled checks (finite, positive,
   ordered) passed, so that the full Python check can be skipped;
3. it never changes ``state`` or ``rates``.

:class:`PlainStepper` is the readable reference: the integrator of
:mod:`sph1d.integrators` calling :meth:`SPHScheme.rates`.
:class:`FusedStepper` does the same arithmetic in one compiled call per step
(:mod:`sph1d.sph.step`) on preallocated arrays, serially or on several
threads; the states it hands out are views of its two buffers and stay
valid until the step after next (copy them to keep them).

``ENGINES`` names the choices of ``engine.path``; :func:`make_stepper`
picks one.
"""

from __future__ import annotations

import logging
import math

import numba
import numpy as np

from sph1d.scheme import Rates, SPHScheme, StepLimit
from sph1d.sph import step as fused
from sph1d.sph.ghosts import PERIODIC
from sph1d.state import ParticleState

log = logging.getLogger(__name__)

ENGINES = ("auto", "plain", "fused")
INTEGRATOR_CODES = {"euler": fused.EULER, "leapfrog": fused.LEAPFROG}


class PlainStepper:
    """The integrator's own step, SPHScheme.rates and the full Python checks."""

    name = "plain"
    threads = 1

    def __init__(self, scheme: SPHScheme, integrator):
        self.scheme = scheme
        self.integrator = integrator

    def time_step(self, state, rates, courant, force_factor) -> StepLimit:
        return self.scheme.time_step(state, rates, courant, force_factor)

    def step(self, state, rates, dt):
        new, new_rates, work = self.integrator.step(self.scheme, state, rates, dt)
        return new, new_rates, work, True


def fused_unsupported(scheme: SPHScheme, integrator_name: str) -> str:
    """Why the fused path cannot run this scheme ('' if it can)."""
    if integrator_name not in INTEGRATOR_CODES:
        return f"integrator {integrator_name!r} (fused: {', '.join(INTEGRATOR_CODES)})"
    if not scheme.summation:
        return "density = 'continuity' (fused: summation)"
    if scheme.smoothing != "spacing":
        return f"smoothing = {scheme.smoothing!r} (fused: spacing)"
    if PERIODIC in (scheme.left.ghosts, scheme.right.ghosts):
        return "periodic boundaries"
    return ""


class FusedStepper:
    """Leapfrog or Euler steps of ``scheme`` by one compiled call (:func:`sph1d.sph.step.fused_step`).

    Parameters
    ----------
    scheme : SPHScheme
        A scheme that :func:`fused_unsupported` accepts.
    integrator_name : str
        'leapfrog' or 'euler'.
    n : int
        Number of particles.
    threads : int
        1: the serial compiled step; more: the threaded one on that many threads.
    vector : bool
        Sum the classical pairs offset-major (SIMD); False: by the plain
        gather loop (for measuring what that gains).
    """

    name = "fused"

    def __init__(self, scheme: SPHScheme, integrator_name: str, n: int, threads: int = 1, vector: bool = True):
        why = fused_unsupported(scheme, integrator_name)
        if why:
            raise ValueError(f"the fused step does not support {why}")
        self.scheme = scheme
        self.integrator = INTEGRATOR_CODES[integrator_name]
        self.threads = int(threads)
        self.vector = bool(vector)
        self._function = fused.fused_step_parallel if self.threads > 1 else fused.fused_step
        self._S = [np.zeros((fused.NS, n)), np.zeros((fused.NS, n))]
        self._rows = [tuple(S) for S in self._S]  # fixed row views: a state's arrays are these
        self._Q = [np.zeros((fused.NQ, n)), np.zeros((fused.NQ, n))]
        self._H = np.zeros((2, n))
        self._T = np.zeros((3, n))
        self._zeros = np.zeros(n)  # drho: zero under summation density
        self._dtb = np.zeros((5, n // fused.BLOCK + 1))
        self._ib = np.zeros((3, n // fused.BLOCK + 1), dtype=np.int64)
        self._flags = np.zeros(n // fused.BLOCK + 1, dtype=np.int64)
        self._out = np.zeros(14)
        self._SP = np.zeros((n // fused.BLOCK + 1, 2, 2 * fused.SPAN_OFFSETS + 1), dtype=np.int64)
        self._allocate(n, 64)
        self._current = -1
        self._limit = None

    def _allocate(self, n: int, ghosts: int) -> None:
        width = n + 2 * ghosts
        self._X = np.zeros((fused.NX, width))
        self._reach = np.zeros(width, dtype=np.int64)
        self._kb = np.zeros((2, width // fused.BLOCK + 2), dtype=np.int64)

    # -- buffers -----------------------------------------------------------------------

    def _views(self, k: int, t: float, power=(0.0, 0.0)):
        Q = self._Q[k]
        state = ParticleState(t, *self._rows[k])
        rates = Rates(self._zeros, Q[fused.QU], Q[fused.QE], Q[fused.QX], Q[fused.QV], Q[fused.QRHO], power[0], power[1])
        return state, rates

    def _owned(self, state, rates) -> int:
        """The buffer that holds ``state`` (copying it into buffer 0 if it is not one of ours)."""
        for k in (0, 1):
            if state.r is self._rows[k][fused.SR]:
                return k
        S, Q = self._S[0], self._Q[0]
        for row, name in enumerate(("r", "u", "e", "rho", "p", "c", "m", "h")):
            S[row] = getattr(state, name)
        self._S[1][fused.SM] = state.m  # constant: the steps do not copy it
        for row, name in ((fused.QRHO, "compression"), (fused.QU, "du"), (fused.QE, "de"), (fused.QX, "drift"), (fused.QV, "vsig")):
            Q[row] = getattr(rates, name)
        self._limit = None
        return 0

    # -- the stepper contract ----------------------------------------------------------------

    def time_step(self, state, rates, courant, force_factor) -> StepLimit:
        if self._limit is not None and self._limit[0] is state.r:
            limits = self._limit[1]
        else:
            k = self._owned(state, rates)
            limits = fused.step_limits(self._S[k], self._Q[k], self._T, courant, force_factor)
        return _limit(limits)

    def step(self, state, rates, dt):
        scheme = self.scheme
        cur = self._owned(state, rates)
        new = 1 - cur
        t = state.t + dt
        left, right = scheme.left, scheme.right
        eos = scheme.eos
        if self.threads > 1:
            numba.set_num_threads(self.threads)
        while True:
            status = self._function(
                self.integrator, dt, self._S[cur], self._Q[cur], self._S[new], self._Q[new], self._H, self._T,
                self._X, self._reach, self._kb, self._SP, self._dtb, self._ib, self._flags, self._out,
                scheme.nu, scheme.kernel, scheme.formulation, self.vector, scheme.h_factor * 2.0,
                scheme.alpha, scheme.beta, scheme.eta, scheme.axis_factor, scheme.xsph, eos.uses_energy,
                left.ghosts, left.name == "centre", left.position(t), left.velocity(t),
                right.ghosts, right.position(t), right.velocity(t),
                eos.code, eos.params(t), self._courant, self._force_factor,
            )
            if status != fused.GROW:
                break
            self._allocate(state.n, int(max(self._out[6], self._out[7]) * 1.5) + 16)
        if status == fused.WALL_TOO_CLOSE:
            raise ValueError(
                f"the inner wall at r = {left.position(t):g} is too close to the axis for mirror ghosts "
                f"(an image falls at r <= 0); use r_min = 0 with boundaries.left = 'centre'"
            )
        out = self._out
        new_state, new_rates = self._views(new, t, (float(out[4]), float(out[5])))
        self._limit = (new_state.r, out[8:14].copy())
        if self.integrator == fused.LEAPFROG:
            half = 0.5 * dt
            work = (half * (rates.power_left + new_rates.power_left), half * (rates.power_right + new_rates.power_right))
        else:
            work = (dt * rates.power_left, dt * rates.power_right)
        return new_state, new_rates, work, status == fused.SUSPECT

    def configure(self, courant: float, force_factor: float) -> "FusedStepper":
        """Set the time-step factors the compiled step uses for the next step's limits."""
        self._courant = float(courant)
        self._force_factor = float(force_factor)
        return self


LIMITS = ("signal speed", "acceleration", "compression")  # the order of SPHScheme.time_step


def _limit(limits) -> StepLimit:
    """The StepLimit of SPHScheme.time_step from the compiled minima [(dt, particle) per criterion]."""
    best = StepLimit(math.inf, "none", -1)
    for k, name in enumerate(LIMITS):
        if limits[2 * k] < best.dt:
            best = StepLimit(float(limits[2 * k]), name, int(limits[2 * k + 1]))
    return best


def make_stepper(scheme: SPHScheme, integrator, n: int, path: str = "auto", threads: int = 0,
                 parallel_from: int = 10_000, courant: float = 0.3, force_factor: float = 0.25):
    """The stepper for ``engine.path`` (auto: fused where it is supported) and ``engine.threads``.

    threads = 0 chooses: all of numba's threads from ``parallel_from`` particles
    up, else one.
    """
    if path not in ENGINES:
        raise ValueError(f"engine.path = {path!r} is not one of {', '.join(ENGINES)}")
    if path == "plain":
        return PlainStepper(scheme, integrator)
    why = fused_unsupported(scheme, integrator.name)
    if why:
        if path == "fused":
            raise ValueError(f"engine.path = 'fused' does not support {why}")
        log.debug("plain steps: the fused path does not support %s", why)
        return PlainStepper(scheme, integrator)
    return FusedStepper(scheme, integrator.name, n, threads=thread_count(threads, n, parallel_from)).configure(
        courant, force_factor)


def thread_count(threads: int, n: int, parallel_from: int) -> int:
    """``engine.threads`` resolved: 0 means all of numba's threads from ``parallel_from`` particles up, else one."""
    if threads == 0:
        return numba.config.NUMBA_NUM_THREADS if n >= parallel_from else 1
    return threads
