"""How the particles get from one time to the next: the plain, the fused and the block steppers, side by side.

A *stepper* is what :class:`~sph1d.engine.simulation.Simulation` calls; its
contract:

1. ``name``, ``threads``; ``unsupported(scheme, integrator_name)`` says why
   it cannot run a scheme ('' if it can);
2. ``start(state, rates)`` takes the particles and their rates;
3. ``advance(t_next, dt_max, dt_floor, on_step)`` moves them on, at most to
   ``t_next`` (an output time) and by at most ``dt_max``: one global time
   step, or the block steps of one top step.  It lands exactly on
   ``t_next`` when it reaches it, calls ``on_step(state, dt, k)`` after each
   of its k = 1, 2, ... (sub)steps, and returns an :class:`Advance`; a step
   that fails raises :class:`StepCollapse` or :class:`StepChecksFailed`
   (or ArithmeticError, ValueError), leaving the state before it intact;
4. ``checkpoint()`` returns what its next advance depends on besides the
   particles (a dict of arrays: the rates, for the leapfrog the rates of
   the closing kick that made the velocities; for block steps every
   particle's rates and the ring width), and ``restore(state, arrays)``
   takes the particles and such a dict in place of ``start``: the advances
   that follow are bit for bit those that would have followed the checkpoint.

- :class:`PlainStepper`: the readable reference, the integrator of
  :mod:`sph1d.engine.integrators` calling :meth:`SPHScheme.rates`.
- :class:`FusedStepper`: the same arithmetic in one compiled call per step
  (:mod:`sph1d.sph.fused`) on preallocated arrays, serially or on threads;
  the states it hands out are views of its two buffers, valid until the
  step after next.
- :class:`BlockStepper`: individual power-of-two steps per chunk of
  particles (:mod:`sph1d.sph.substeps`), synchronised at every output time
  and every ``time.dt_max``.

:func:`make_stepper` picks one from ``engine.path`` and ``time.stepping``.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numba
import numpy as np

from sph1d import names
from sph1d.config import ConfigError
from sph1d.engine.scheme import Rates, SPHScheme, StepLimit, limit_from
from sph1d.engine.threads import ThreadChoice
from sph1d.sph import fused, substeps
from sph1d.sph.layout import (
    ACTIVE, COLLAPSE, COLLAPSED_AT, FINEST, FINEST_LEVEL, GHOSTS_LEFT, GHOSTS_RIGHT, GROW, LAST_RING, LAST_TICK,
    NEED_LEFT, NEED_RIGHT, NEXT_TICK, PERIODIC, POWER_LEFT, POWER_RIGHT, QE, QPL, QPR, QRHO, QU, QV, QX,
    CLOSE_LEFT, CLOSE_RIGHT, KICK_LEFT, KICK_RIGHT, OFFSETS_NEEDED, QEK, QEO,
    RATE_ROWS, RING, SM, SR, STATE_ROWS, SUBSTEPS, SUSPECT, TOTAL_LEFT, TOTAL_RIGHT, UPDATES, WALL_TOO_CLOSE,
    WORK_LEFT, WORK_RIGHT, BATCH_TOTALS,
)
from sph1d.sph.tiles import keeps_kernels
from sph1d.sph.variants import loop_constants
from sph1d.state import ParticleState

log = logging.getLogger(__name__)

BATCH = 256  # block substeps per compiled call where boundaries and EOS do not depend on time


@dataclass
class Advance:
    """What one advance did.

    ``state``, ``rates``: the particles after it (views of the stepper's
    buffers, valid until the advance after next); ``steps``: time steps
    (substeps of the finest chunk for block steps); ``particle_steps``:
    particle updates; ``limit``: what set the step ('signal speed', ...,
    'finest level 12'); ``suspect``: False only if the compiled checks
    (finite, positive, ordered) passed, so the full check may be skipped.
    """

    state: ParticleState
    rates: Rates
    work_left: float
    work_right: float
    steps: int
    particle_steps: int
    limit: str
    suspect: bool = True


class StepCollapse(RuntimeError):
    """A time step below the floor: at time ``t``, set by ``particle`` of ``state`` (``dt``, ``criterion`` if known)."""

    def __init__(self, t: float, particle: int, state: ParticleState, dt: float | None = None,
                 criterion: str | None = None, steps: int = 0):
        super().__init__("time step collapse")
        self.t, self.particle, self.state, self.dt, self.criterion, self.steps = t, particle, state, dt, criterion, steps


class StepChecksFailed(RuntimeError):
    """A block step whose compiled checks failed at time ``t``; ``state`` is where the substep saw the particles."""

    def __init__(self, t: float, state: ParticleState, steps: int = 0):
        super().__init__("checks failed")
        self.t, self.state, self.steps = t, state, steps


def _wall_too_close(scheme: SPHScheme, t: float) -> ValueError:
    return ValueError(
        f"the inner wall at r = {scheme.left.position(t):g} is too close to the axis for mirror ghosts "
        f"(an image falls at r <= 0); use r_min = 0 with boundaries.left = 'centre'"
    )


class GlobalStepper:
    """One time step for all particles: the step chosen from the limits, landing on the output times."""

    name = ""
    threads = 1

    def start(self, state: ParticleState, rates: Rates) -> None:
        self.state, self.rates = state, rates

    def rates_of(self, state: ParticleState) -> Rates:
        """Refresh ``state`` in place (h, density, pressure, sound speed) and return its rates."""
        return self.scheme.rates(state)

    def checkpoint(self) -> dict[str, np.ndarray]:
        """The rates of the present state (copies; absent optional fields left out)."""
        rates = self.rates
        return {name: np.array(value, dtype=float) for name, value in vars(rates).items() if value is not None}

    def restore(self, state: ParticleState, arrays: dict[str, np.ndarray]) -> None:
        """Take ``state`` and the rates of :meth:`checkpoint`."""
        values = {name: (float(value) if np.ndim(value) == 0 else np.array(value, dtype=float))
                  for name, value in arrays.items()}
        self.start(state, Rates(**values))

    def time_step(self, state: ParticleState, rates: Rates) -> StepLimit:
        raise NotImplementedError

    def step(self, state: ParticleState, rates: Rates, dt: float):
        """-> (new state, new rates, (work left, work right), suspect); never changes ``state`` or ``rates``."""
        raise NotImplementedError

    def advance(self, t_next: float, dt_max: float, dt_floor: float, on_step=None) -> Advance:
        state, rates = self.state, self.rates
        limit = self.time_step(state, rates)
        dt = min(limit.dt, dt_max)
        remaining = t_next - state.t
        landing = dt >= remaining * (1.0 - 1e-12)
        if landing:
            dt = remaining
        elif dt > 0.5 * remaining:
            dt = 0.5 * remaining  # two near-equal steps rather than a sliver
        elif dt < dt_floor or not math.isfinite(dt):
            raise StepCollapse(state.t, limit.particle, state, dt, limit.criterion)
        new, new_rates, (work_left, work_right), suspect = self.step(state, rates, dt)
        if landing:
            new.t = t_next
        self.state, self.rates = new, new_rates
        if on_step is not None:
            on_step(new, dt, 1)
        return Advance(new, new_rates, work_left, work_right, 1, new.n, limit.criterion, suspect)


class PlainStepper(GlobalStepper):
    """The integrator's own step, SPHScheme.rates and the full Python checks."""

    name = "plain"

    def __init__(self, scheme: SPHScheme, integrator):
        self.scheme = scheme
        self.integrator = integrator

    @staticmethod
    def unsupported(scheme: SPHScheme, integrator_name: str) -> str:
        return ""

    def time_step(self, state, rates) -> StepLimit:
        return self.scheme.time_step(state, rates)

    def step(self, state, rates, dt):
        new, new_rates, work = self.integrator.step(self.scheme, state, rates, dt)
        if self.scheme.left.ghosts == PERIODIC:
            _wrap_periodic(new, new_rates, self.scheme.left.position(new.t), self.scheme.right.position(new.t))
        return new, new_rates, work, True


def _wrap_periodic(state: ParticleState, rates: Rates, r_min: float, r_max: float) -> None:
    """Bring particles that left a periodic domain back in, keeping the arrays sorted."""
    period = r_max - r_min
    ahead = int(np.count_nonzero(state.r >= r_max))
    behind = int(np.count_nonzero(state.r < r_min))
    if ahead == behind == 0:
        return
    state.r[state.r >= r_max] -= period
    state.r[state.r < r_min] += period
    shift = ahead - behind
    for holder, fields in ((state, STATE_ROWS), (rates, ("drho", "du", "de", "drift", "vsig", "compression"))):
        for name in fields:
            setattr(holder, name, np.ascontiguousarray(np.roll(getattr(holder, name), shift)))


def _fused_unsupported(scheme: SPHScheme, integrator_name: str, what: str) -> str:
    """Why the compiled steps cannot run this scheme ('' if they can)."""
    if names.INTEGRATORS.code(integrator_name) not in fused.STEPPED:
        stepped = ", ".join(names.INTEGRATORS.name(code) for code in fused.STEPPED)
        return f"integrator {integrator_name!r} ({what}: {stepped})"
    if not scheme.summation:
        return f"density = 'continuity' ({what}: summation)"
    if scheme.smoothing != "spacing":
        return f"smoothing = {scheme.smoothing!r} ({what}: spacing)"
    if PERIODIC in (scheme.left.ghosts, scheme.right.ghosts):
        return "periodic boundaries"
    return ""


class FusedStepper(GlobalStepper):
    """Leapfrog or Euler steps of ``scheme`` by one compiled call (:func:`sph1d.sph.fused.fused_step`).

    Parameters
    ----------
    scheme : SPHScheme
        A scheme that :meth:`unsupported` accepts (its record names the integrator).
    n : int
        Number of particles.
    threads : int
        1: the serial compiled step; more: the threaded one on that many threads.
    vector : bool
        Sum the pairs offset-major (SIMD); False: by the gather loops (for
        measuring what that gains).
    """

    name = "fused"

    def __init__(self, scheme: SPHScheme, n: int, threads: int | ThreadChoice = 1, vector: bool = True):
        why = self.unsupported(scheme, names.INTEGRATORS.name(scheme.record.integrator))
        if why:
            raise ValueError(f"the fused step does not support {why}")
        self.scheme = scheme
        self.choice = threads if isinstance(threads, ThreadChoice) else ThreadChoice(threads)
        self.record = tuple(scheme.record._replace(vector=bool(vector)))
        self._leapfrog = scheme.record.integrator == fused.LEAPFROG
        constants = loop_constants(self.record)
        self._functions = _CompiledOnDemand(lambda parallel: fused.fused_step(constants, parallel))
        self._functions[self.threads > 1]  # compiled now, not in the first step
        self._S = [np.zeros((len(STATE_ROWS), n)), np.zeros((len(STATE_ROWS), n))]
        self._rows = [tuple(S) for S in self._S]  # fixed row views: a state's arrays are these
        self._Q = [np.zeros((len(RATE_ROWS), n)), np.zeros((len(RATE_ROWS), n))]
        self._zeros = np.zeros(n)  # drho: zero under summation density
        self._compatible = scheme.record.energy == names.ENERGIES.code("compatible")
        self._kernels = keeps_kernels(scheme.record._replace(vector=bool(vector)))
        self._work = fused.fused_work(n, 64, 8 if self._compatible else -1, self._kernels)
        self._limit = None

    @property
    def threads(self) -> int:
        """The threads of the next step (:class:`sph1d.engine.threads.ThreadChoice`)."""
        return self.choice.threads

    @staticmethod
    def unsupported(scheme: SPHScheme, integrator_name: str) -> str:
        return _fused_unsupported(scheme, integrator_name, "fused")

    def _views(self, k: int, t: float, power=(0.0, 0.0), kick=(0.0, 0.0)):
        Q = self._Q[k]
        state = ParticleState(t, *self._rows[k])
        rates = Rates(self._zeros, Q[QU], Q[QE], Q[QX], Q[QV], Q[QRHO], power[0], power[1], Q[QEO], Q[QEK], *kick)
        return state, rates

    def _owned(self, state, rates) -> int:
        """The buffer that holds ``state`` (copying it into buffer 0 if it is not one of ours)."""
        for k in (0, 1):
            if state.r is self._rows[k][SR]:
                return k
        S, Q = self._S[0], self._Q[0]
        for row, name in enumerate(STATE_ROWS):
            S[row] = getattr(state, name)
        self._S[1][SM] = state.m  # constant: the steps do not copy it
        for row, name in enumerate(RATE_ROWS[:QPL]):
            Q[row] = getattr(rates, name)
        if self._compatible:
            Q[QEO], Q[QEK] = rates.de_open, rates.de_kick
        self._limit = None
        return 0

    def rates_of(self, state: ParticleState) -> Rates:
        """Refresh ``state`` in place and return its rates, as ``SPHScheme.rates`` does, by a step of length
        zero: the same numbers (the kick and drift add zeros), and the plain path is not compiled.  The
        compatible update takes its first opening kick's rates from the plain path."""
        if self._compatible:
            return self.scheme.rates(state)
        zeros = np.zeros(state.n)
        new, rates, _, _ = self.step(state, Rates(zeros, zeros, zeros, zeros, zeros, zeros, 0.0, 0.0), 0.0)
        for name in STATE_ROWS:
            setattr(state, name, getattr(new, name).copy())
        self._limit = None
        return Rates(*(np.array(getattr(rates, name)) for name in ("drho", "du", "de", "drift", "vsig", "compression")),
                     rates.power_left, rates.power_right)

    def time_step(self, state, rates) -> StepLimit:
        if self._limit is not None and self._limit[0] is state.r:
            return self._limit[1]
        k = self._owned(state, rates)
        report = self._work.report
        fused.step_limits(self.record, self._S[k], self._Q[k], self._work.T, report)
        return limit_from(report)

    def step(self, state, rates, dt):
        scheme = self.scheme
        cur = self._owned(state, rates)
        new = 1 - cur
        t = state.t + dt
        ends = tuple(scheme.ends(t))
        params = scheme.eos_params(t)
        threads = self.choice.now()
        if threads > 1:
            numba.set_num_threads(threads)
        function = self._functions[threads > 1]
        while True:
            status = function(self._S[cur], self._Q[cur], self._S[new], self._Q[new], tuple(self._work),
                              self.record, ends, params, dt)
            if status != GROW:
                break
            report = self._work.report
            ghosts = int(max(report[GHOSTS_LEFT], report[GHOSTS_RIGHT]) * 1.5) + 16
            offsets = int(report[OFFSETS_NEEDED] * 1.5) + 4 if self._compatible else -1
            self._work = fused.fused_work(state.n, ghosts, offsets, self._kernels)
        if status == WALL_TOO_CLOSE:
            raise _wall_too_close(scheme, t)
        report = self._work.report
        new_state, new_rates = self._views(new, t, (float(report[POWER_LEFT]), float(report[POWER_RIGHT])),
                                           (float(report[KICK_LEFT]), float(report[KICK_RIGHT])))
        self._limit = (new_state.r, limit_from(report))
        # the opening kick's power at this step (sph.compatible: it grows with the step), the closing kick's
        close = (float(report[CLOSE_LEFT]), float(report[CLOSE_RIGHT]))
        half = 0.5 * dt
        if self._leapfrog:
            quarter = 0.25 * dt
            work = (half * ((rates.power_left + quarter * rates.kick_left) + close[0]),
                    half * ((rates.power_right + quarter * rates.kick_right) + close[1]))
        else:
            work = (dt * (rates.power_left + half * rates.kick_left), dt * (rates.power_right + half * rates.kick_right))
        return new_state, new_rates, work, status == SUSPECT


class BlockStepper:
    """Block time steps of ``scheme`` for n particles (:mod:`sph1d.sph.substeps`) on ``threads`` threads.

    All particles are synchronised at the end of every advance (an output
    time, or ``time.dt_max`` on), where the state is the same kind of state
    the global steps produce.  The differences from the global scheme are
    measured in ``docs/speed.md``.
    """

    name = "block"

    def __init__(self, scheme: SPHScheme, n: int, threads: int | ThreadChoice = 1, vector: bool = True):
        why = self.unsupported(scheme, names.INTEGRATORS.name(scheme.record.integrator))
        if why:
            raise ValueError(f"block time steps do not support {why}")
        if scheme.record.chunk < 1:
            raise ValueError(f"time.block_size = {scheme.record.chunk!r} must be >= 1")
        self.scheme = scheme
        self.n = n
        self.record = tuple(scheme.record._replace(vector=bool(vector)))
        self.vector = bool(vector)
        self.chunk = scheme.record.chunk
        self.choice = threads if isinstance(threads, ThreadChoice) else ThreadChoice(threads)
        constants = loop_constants(self.record)
        # with threads, the chunks' densities and rates side by side
        self._functions = _CompiledOnDemand(lambda parallel: substeps.block_steps(constants, parallel))
        self._substep, self._run = self._functions[self.threads > 1]  # compiled now, not in the first step
        self._kernels = keeps_kernels(scheme.record._replace(vector=self.vector))
        self.work = substeps.block_work(n, self.chunk, 64, self._kernels)
        self.ring = 1

    @property
    def threads(self) -> int:
        """The threads of the next step (:class:`sph1d.engine.threads.ThreadChoice`)."""
        return self.choice.threads

    @staticmethod
    def unsupported(scheme: SPHScheme, integrator_name: str) -> str:
        if integrator_name != "leapfrog":
            return f"integrator {integrator_name!r} (block steps: leapfrog)"
        return _fused_unsupported(scheme, integrator_name, "block steps")

    def _grow(self, report) -> None:
        """Room for more ghosts: a new X, reach and K, the rest kept."""
        ghosts = int(max(report[NEED_LEFT], report[NEED_RIGHT]) * 1.5) + 16
        room = substeps.block_work(self.n, self.chunk, ghosts, self._kernels)
        self.work = self.work._replace(X=room.X, reach=room.reach, K=room.K)

    def rates_of(self, state: ParticleState) -> Rates:
        """Refresh ``state`` in place (h, density, pressure, sound speed) and return its rates, as
        ``SPHScheme.rates`` does, by the serial fused step of length zero (:meth:`FusedStepper.rates_of`):
        the same numbers, from the loops the block steps compile anyway (tile_density, tile_rates, ...),
        where ``SPHScheme.rates`` would compile the plain gather loops for this one call."""
        return FusedStepper(self.scheme, self.n, vector=self.vector).rates_of(state)

    def start(self, state: ParticleState, rates: Rates) -> None:
        """Take a synchronised state and its rates."""
        W = self.work
        for row, name in enumerate(STATE_ROWS):
            W.S[row] = getattr(state, name)
        for row, name in enumerate(RATE_ROWS[:QPL]):
            W.Q[row] = getattr(rates, name)
        W.Q[QPL] = 0.0
        W.Q[QPR] = 0.0
        W.E[:] = W.S
        self.t = state.t

    def checkpoint(self) -> dict[str, np.ndarray]:
        """Every particle's rates (as the next top step's levels and kicks read them) and the ring width."""
        return {"Q": self.work.Q.copy(), "ring": np.array(self.ring)}

    def restore(self, state: ParticleState, arrays: dict[str, np.ndarray]) -> None:
        """Take a synchronised state and the arrays of :meth:`checkpoint`."""
        W = self.work
        for row, name in enumerate(STATE_ROWS):
            W.S[row] = getattr(state, name)
        W.Q[:] = arrays["Q"]
        W.E[:] = W.S
        self.t = state.t
        self.ring = int(arrays["ring"])

    @property
    def rates(self) -> Rates:
        Q = self.work.Q
        return Rates(np.zeros(self.n), Q[QU], Q[QE], Q[QX], Q[QV], Q[QRHO], float(Q[QPL].sum()), float(Q[QPR].sum()))

    def _state(self, t: float) -> ParticleState:
        """The particles as they are now (synchronised after an advance; views of the arrays)."""
        return ParticleState(t, *self.work.S)

    def _current(self, t: float) -> ParticleState:
        """A copy of the particles where the last substep saw them (for error messages)."""
        state = ParticleState(t, *self.work.S.copy())
        marked = np.repeat(self.work.marks > 0, self.chunk)[: self.n]
        state.r[marked] = self.work.E[SR][marked]
        return state

    def _raise_for(self, status: int, t: float, steps: int) -> None:
        """Raise for a substep that did not end well."""
        if status == WALL_TOO_CLOSE:
            raise _wall_too_close(self.scheme, t)
        if status == COLLAPSE:
            raise StepCollapse(t, int(self.work.report[COLLAPSED_AT]), self._current(t), steps=steps)
        if status == SUSPECT:
            raise StepChecksFailed(t, self._current(t), steps=steps)

    def advance(self, t_next: float, dt_max: float, dt_floor: float, on_step=None) -> Advance:
        """From the synchronised state now to the one at min(t_next, now + dt_max) (one top step of 2**LEVELS ticks)."""
        scheme = self.scheme
        t0 = self.t
        t1 = t_next if t_next - t0 <= dt_max * (1.0 + 1e-12) else t0 + dt_max
        delta = t1 - t0
        dtick = delta / float(1 << substeps.LEVELS)
        finest = substeps.start_levels(tuple(self.work), self.record, 0, dtick, delta)
        if finest > substeps.LEVELS:
            c = int(np.argmax(self.work.levels))
            raise StepCollapse(t0, c * self.chunk, self._state(t0).copy())
        left, right, eos = scheme.left, scheme.right, scheme.eos
        if left.moving or right.moving or eos.name == "isothermal":  # boundaries or EOS depend on time
            done = self._advance_substeps(t0, t1, dtick, delta, dt_floor, finest, on_step)
        else:  # nothing depends on time but the particles: batches of substeps in one compiled call
            done = self._advance_in_batches(t0, t1, dtick, delta, dt_floor, finest, on_step)
        self.t = t1
        return done

    def _take_threads(self) -> None:
        """The thread count of the next compiled call (:meth:`ThreadChoice.now`), and the functions for it."""
        threads = self.choice.now()
        if threads > 1:
            numba.set_num_threads(threads)
        self._substep, self._run = self._functions[threads > 1]

    def _advance_substeps(self, t0, t1, dtick, delta, dt_floor, finest, on_step) -> Advance:
        """One compiled call per substep, with the ends and the EOS at the substep's time."""
        scheme = self.scheme
        end = 1 << substeps.LEVELS
        tau = int(self.work.C[substeps.CT1].min())
        work_left = work_right = 0.0
        count = particle_steps = 0
        previous = 0
        while True:
            t = t1 if tau == end else t0 + tau * dtick
            clock = (tau, dtick, delta, dt_floor, self.ring)
            self._take_threads()
            while True:
                status = self._substep(tuple(self.work), self.record, tuple(scheme.ends(t)), scheme.eos_params(t), clock)
                if status != GROW:
                    break
                self._grow(self.work.report)
            report = self.work.report
            self._raise_for(status, t, count)
            self.ring = max(1, int(report[RING]))
            count += 1
            particle_steps += int(report[ACTIVE])
            work_left += report[WORK_LEFT]
            work_right += report[WORK_RIGHT]
            if on_step is not None:
                on_step(self._state(t), (tau - previous) * dtick, count)
            previous = tau
            finest = max(finest, int(report[FINEST]))
            if tau == end:
                break
            tau = int(report[NEXT_TICK])
        return Advance(self._state(t1).copy(), self.rates, work_left, work_right, count, particle_steps,
                       f"finest level {finest}")

    def _advance_in_batches(self, t0, t1, dtick, delta, dt_floor, finest, on_step) -> Advance:
        """Batches of BATCH substeps per compiled call (walls, centre, free ends; an EOS without c(t))."""
        scheme = self.scheme
        end = 1 << substeps.LEVELS
        tau = int(self.work.C[substeps.CT1].min())
        ends, params = tuple(scheme.ends(t0)), scheme.eos_params(t0)
        totals = np.zeros(BATCH_TOTALS)
        work_left = work_right = 0.0
        count = particle_steps = 0
        previous = 0
        while True:
            clock = (tau, dtick, delta, dt_floor, self.ring)
            self._take_threads()
            status = self._run(tuple(self.work), self.record, ends, params, clock, end, BATCH, totals)
            count += int(totals[SUBSTEPS])
            particle_steps += int(totals[UPDATES])
            work_left += totals[TOTAL_LEFT]
            work_right += totals[TOTAL_RIGHT]
            finest = max(finest, int(totals[FINEST_LEVEL]))
            if totals[SUBSTEPS] > 0:
                self.ring = int(totals[LAST_RING])
            last = int(totals[LAST_TICK])
            t = t1 if last == end else t0 + last * dtick
            if status == GROW:  # more room for ghosts, then this substep again
                self._grow(self.work.report)
                tau = last
                continue
            self._raise_for(status, t, count)
            if on_step is not None and totals[SUBSTEPS] > 0:
                on_step(self._state(t), (last - previous) * dtick, count)
            previous = last
            if last == end:
                return Advance(self._state(t1).copy(), self.rates, work_left, work_right, count, particle_steps,
                               f"finest level {finest}")
            tau = int(self.work.report[NEXT_TICK])


def thread_count(threads: int, n: int, parallel_from: int) -> ThreadChoice:
    """``engine.threads`` resolved: 0 means the cores free of other work from ``parallel_from`` particles up,
    looked at again as the run goes (:mod:`sph1d.engine.threads`), else one."""
    return ThreadChoice(threads, n, parallel_from, numba.config.NUMBA_NUM_THREADS)


class _CompiledOnDemand(dict):
    """{parallel: the compiled function(s) make(parallel)}, each made when first asked for."""

    def __init__(self, make):
        super().__init__()
        self._make = make

    def __missing__(self, parallel: bool):
        self[parallel] = self._make(parallel)
        return self[parallel]


def energy_update(scheme: SPHScheme, integrator_name: str, *, path: str = "auto", stepping: str = "global") -> str:
    """The update ``sph.energy`` resolves to: ``auto`` is compatible where the fused global steps run it."""
    chosen = names.ENERGIES.name(scheme.record.energy)
    if chosen != "auto":
        return chosen
    fused_global = stepping == "global" and path != "plain" and not FusedStepper.unsupported(scheme, integrator_name)
    return "compatible" if fused_global else "standard"


def make_stepper(scheme: SPHScheme, integrator, n: int, *, path: str = "auto", stepping: str = "global",
                 threads: int = 0, parallel_from: int = 10_000):
    """The stepper for ``time.stepping``, ``engine.path`` (auto: fused where supported) and ``engine.threads``.

    Raises ConfigError if the choice cannot run the scheme.
    """
    names.ENGINE_PATHS.code(path)
    names.STEPPINGS.code(stepping)
    threads = thread_count(threads, n, parallel_from)
    if scheme.record.energy == names.ENERGIES.code("compatible"):  # only the fused step has it (sph.compatible)
        why = ("time.stepping = 'block'" if stepping == "block" else "engine.path = 'plain'" if path == "plain"
               else FusedStepper.unsupported(scheme, integrator.name))
        if why:
            raise ConfigError(f"sph.energy = 'compatible' does not support {why}; it needs the fused global steps "
                              f"(time.stepping = 'global', engine.path = 'auto' or 'fused', leapfrog or euler, "
                              f"summation density, spacing smoothing, no periodic ends)")
        return FusedStepper(scheme, n, threads=threads)
    if stepping == "block":
        why = BlockStepper.unsupported(scheme, integrator.name)
        if why:
            raise ConfigError(f"time.stepping = 'block' does not support {why}; use time.stepping = 'global'")
        return BlockStepper(scheme, n, threads=threads)
    if path == "plain":
        return PlainStepper(scheme, integrator)
    why = FusedStepper.unsupported(scheme, integrator.name)
    if why:
        if path == "fused":
            raise ConfigError(f"engine.path = 'fused' does not support {why}")
        log.debug("plain steps: the fused path does not support %s", why)
        return PlainStepper(scheme, integrator)
    return FusedStepper(scheme, n, threads=threads)
