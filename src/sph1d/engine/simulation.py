"""The run loop: output schedule, checks, conservation bookkeeping; one loop for every stepper.

:class:`Simulation` turns a validated :class:`~sph1d.config.Config` into
the physical set-up (:mod:`sph1d.model`), an
:class:`~sph1d.engine.scheme.SPHScheme`, the initial particles and a
stepper (:mod:`sph1d.engine.steppers`: plain, fused or block), and advances
them to the end time, landing exactly on every output time.  After every
step it checks that the state is finite, densities positive, particles
ordered and inside the walls; a run that goes bad raises
:class:`SimulationError` saying which particle, where and when, after the
snapshots before it have been handed out.  Before the run, what can be known
is checked (:mod:`sph1d.engine.preflight`: pistons that meet the other end,
memory); during it, the budgets of steps and wall time and a collapsing
step (:mod:`sph1d.engine.watchdog`) stop it with :class:`RunLimitReached`.
SIGINT (Ctrl-C) or SIGTERM during
:meth:`Simulation.run` ends the step under way and raises
:class:`RunInterrupted` with that step's state (a second Ctrl-C stops at
once).  :meth:`Simulation.checkpoint` gives what a snapshot must keep to
continue the run bit for bit, :meth:`Simulation.from_snapshot` continues it
(:mod:`sph1d.engine.restart`).

Energy balance: E(t) = sum m (u^2/2 + e) changes only by the work W of
moving boundaries (pistons), computed from the ghost forces; the reported
imbalance is (E(t) - E(0) - W) / max(|E(0)|, |E(t)|).  Fixed walls do no work, so any energy
they exchange with the gas counts as imbalance.
"""

from __future__ import annotations

import logging
import math
import signal
import threading
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from sph1d import names
from sph1d.config import Config
from sph1d.engine.integrators import INTEGRATORS
from sph1d.engine.preflight import preflight
from sph1d.engine.scheme import SPHScheme
from sph1d.engine.steppers import StepChecksFailed, StepCollapse, energy_update, make_stepper
from sph1d.engine.watchdog import Watchdog
from sph1d.model.initial import initial_state
from sph1d.model.setup import physical_setup
from sph1d.problems import check
from sph1d.state import ParticleState

log = logging.getLogger(__name__)


class SimulationError(RuntimeError):
    """A run that went bad: NaN, collapsing time step, crossed particles, ...

    ``last_state`` is the last good state, ``t`` and ``step`` where it happened.
    """

    def __init__(self, message: str, *, t: float, step: int, last_state: ParticleState | None = None):
        super().__init__(message)
        self.t = t
        self.step = step
        self.last_state = last_state

    def __reduce__(self):  # its keyword arguments travel too (back from a worker process)
        return _rebuild_error, (type(self), self.args, self.__dict__)


class RunLimitReached(SimulationError):
    """A run stopped by ``time.max_steps``, ``time.max_wall_time`` or a collapsing time step."""


class RunInterrupted(SimulationError):
    """A run stopped by SIGINT or SIGTERM (``signal``, its name); ``last_state`` is the state after the
    last completed step (with block steps: the last moment all particles were synchronised)."""

    def __init__(self, message: str, *, signal: str, t: float, step: int, last_state: ParticleState):
        super().__init__(message, t=t, step=step, last_state=last_state)
        self.signal = signal


def _rebuild_error(kind, args, attributes):
    """A :class:`SimulationError` (or subclass) back from its pickle."""
    error = kind.__new__(kind)
    error.args = args
    error.__dict__.update(attributes)
    return error


class _StopOnSignal:
    """While active (in the main thread): SIGINT and SIGTERM only set ``received``; a second SIGINT
    raises KeyboardInterrupt at once."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, active: bool):
        self.active = active and threading.current_thread() is threading.main_thread()
        self.received: str | None = None
        self._saved = {}

    def _handle(self, number, frame):
        if self.received is not None and number == signal.SIGINT:
            raise KeyboardInterrupt
        self.received = signal.Signals(number).name
        log.warning("%s: stopping after the step under way (with block steps: when all particles next "
                    "meet, at the next output time or time.dt_max); Ctrl-C again stops at once", self.received)

    def __enter__(self):
        if self.active:
            self._saved = {number: signal.signal(number, self._handle) for number in self.SIGNALS}
        return self

    def __exit__(self, *exc):
        for number, handler in self._saved.items():
            signal.signal(number, handler)
        return False


@dataclass
class Balance:
    """Mass and energy now and at the start (per unit angle), and boundary work."""

    mass0: float
    mass: float
    energy0: float
    energy: float
    work: float

    @property
    def mass_change(self) -> float:
        """(M - M0) / M0."""
        return (self.mass - self.mass0) / self.mass0

    @property
    def energy_imbalance(self) -> float:
        """(E - E0 - W) / max(|E0|, |E|): relative to the larger of the initial and final energy
        (a gas at rest driven by a piston starts with E0 = 0)."""
        scale = max(abs(self.energy0), abs(self.energy))
        return (self.energy - self.energy0 - self.work) / scale if scale > 0.0 else 0.0


@dataclass
class RunResult:
    """What a run returns: final state, snapshots, counters, balance."""

    config: Config
    final: ParticleState
    snapshots: list[ParticleState]
    steps: int
    wall_time: float
    balance: Balance
    energy_uses: bool = True
    limits: dict[str, int] = field(default_factory=dict)
    particle_steps: int = 0  # particle updates; steps x n with global steps

    def __post_init__(self):
        if not self.particle_steps:
            self.particle_steps = self.steps * self.final.n

    @property
    def initial(self) -> ParticleState:
        return self.snapshots[0]

    def at(self, t: float) -> ParticleState:
        """The snapshot nearest to time t."""
        return min(self.snapshots, key=lambda s: abs(s.t - t))


class Simulation:
    """A configured SPH run.

    Parameters
    ----------
    config : Config
        A configuration (validated here).
    left_velocity, right_velocity : callable t -> U, optional
        Piston velocities that override the configuration's.
    sound_speed : callable t -> c, optional
        Isothermal sound speed c(t) that overrides the configuration's.
    """

    def __init__(self, config: Config, *, left_velocity=None, right_velocity=None, sound_speed=None):
        check(config)
        self.config = config
        setup = physical_setup(config, left_velocity=left_velocity, right_velocity=right_velocity,
                               sound_speed=sound_speed)
        preflight(config, setup.left, setup.right)
        self.eos = setup.eos
        time_cfg, engine = config.time, config.engine
        self.scheme = SPHScheme(config.geometry.nu, self.eos, setup.left, setup.right, config.sph,
                                integrator=time_cfg.integrator, courant=time_cfg.courant,
                                force_factor=time_cfg.force_factor, chunk=time_cfg.block_size)
        self.integrator = INTEGRATORS[time_cfg.integrator]
        #: the internal energy update this run uses (sph.energy = "auto" resolved)
        self.energy_update = energy_update(self.scheme, time_cfg.integrator, path=engine.path, stepping=time_cfg.stepping)
        self.scheme.record = self.scheme.record._replace(energy=names.ENERGIES.code(self.energy_update))
        self.state = initial_state(config, self.eos)
        self.stepper = make_stepper(self.scheme, self.integrator, self.state.n, path=engine.path,
                                    stepping=time_cfg.stepping, threads=engine.threads,
                                    parallel_from=engine.parallel_from)
        self.rates = self.stepper.rates_of(self.state)
        self.initial = self.state.copy()
        self._check(self.state, 0)
        self._resume = None  # a Checkpoint to continue from (from_snapshot)
        self._progress = (0, 0, 0.0, {})  # steps, particle steps, boundary work, limits: so far

    @classmethod
    def from_snapshot(cls, source, *, time: float | None = None, t_end: float | None = None, **kwargs) -> "Simulation":
        """The run of a file's snapshot, continued: see :func:`sph1d.engine.restart.from_snapshot`."""
        from sph1d.engine.restart import from_snapshot

        return from_snapshot(cls, source, time=time, t_end=t_end, **kwargs)

    def checkpoint(self):
        """What the run needs besides the particles to go on bit for bit from its present state
        (during :meth:`run`, e.g. in ``on_snapshot``, or after it): a :class:`~sph1d.engine.restart.Checkpoint`."""
        from sph1d.engine.restart import Checkpoint

        steps, particle_steps, work, limits = self._progress
        ends = {"left": self.scheme.left, "right": self.scheme.right}
        return Checkpoint(self.stepper.name, self.stepper.checkpoint(), steps, particle_steps, work, dict(limits),
                          {side: tuple(b.path_state()) for side, b in ends.items()})

    # -- the loop ------------------------------------------------------------------

    def run(
        self,
        on_snapshot: Callable[[ParticleState, int], None] | None = None,
        on_step: Callable[[ParticleState, float, int], None] | None = None,
        stop_on_signal: bool = True,
    ) -> RunResult:
        """Advance to the end time; ``on_snapshot(state, step)`` at t_start and every output time,
        ``on_step(state, dt, step)`` after every step (every substep of block steps, whose
        particles are synchronised only at the output times).  With ``stop_on_signal`` (and in
        the main thread) SIGINT and SIGTERM stop the run after the step under way
        (:class:`RunInterrupted`).  A run continued from a snapshot (:meth:`from_snapshot`) does not
        hand out its first state again; its counters go on from the snapshot's."""
        with _StopOnSignal(stop_on_signal) as stop:
            return self._run(on_snapshot, on_step, stop)

    def _run(self, on_snapshot, on_step, stop: _StopOnSignal) -> RunResult:
        cfg = self.config.time
        state = self.state
        times = sorted({t for t in cfg.outputs if t > state.t} | {cfg.t_end})
        dt_floor = cfg.dt_min * (cfg.t_end - cfg.t_start)
        left, right, stepper = self.scheme.left, self.scheme.right, self.stepper
        mass0, energy0 = self.initial.total_mass(), self.initial.total_energy()
        resume, self._resume = self._resume, None
        if resume is None:
            work, steps, particle_steps, limits = 0.0, 0, 0, {}
            stepper.start(state, self.rates)
        else:
            work, steps, particle_steps, limits = resume.work, resume.steps, resume.particle_steps, dict(resume.limits)
            stepper.restore(state, resume.arrays)
        self._progress = (steps, particle_steps, work, limits)
        snapshots = [state.copy()]
        if on_snapshot and resume is None:
            on_snapshot(snapshots[-1], steps)
        started = time.perf_counter()
        watchdog = Watchdog(cfg, steps=steps)

        def progress(current, dt, k):
            on_step(current, dt, steps + k)

        for t_next in times:
            while state.t < t_next:
                try:
                    done = stepper.advance(t_next, cfg.dt_max, dt_floor, progress if on_step else None)
                except StepCollapse as err:
                    raise SimulationError(self._collapse(err, steps + err.steps, dt_floor), t=err.t, step=steps,
                                          last_state=state) from None
                except StepChecksFailed as err:
                    self._check(err.state, steps + err.steps, previous=state)
                    raise SimulationError(f"a block step failed its checks at t = {err.t:.6g}", t=err.t, step=steps,
                                          last_state=state) from None
                except (ArithmeticError, ValueError) as err:
                    raise SimulationError(f"step {steps + 1} from t = {state.t:.6g} failed: {err}",
                                          t=state.t, step=steps, last_state=state) from err
                steps += done.steps
                particle_steps += done.particle_steps
                limits[done.limit] = limits.get(done.limit, 0) + done.steps
                if done.suspect:
                    self._check(done.state, steps, previous=state)
                else:
                    self._check_ends(done.state, steps, previous=state)
                if left.moving:
                    work += done.work_left
                if right.moving:
                    work += done.work_right
                state = done.state
                self._progress = (steps, particle_steps, work, limits)
                stopping = watchdog.check(steps, state.t)
                if stopping:
                    raise RunLimitReached(stopping, t=state.t, step=steps, last_state=state.copy())
                if stop.received:
                    raise RunInterrupted(f"stopped by {stop.received} at t = {state.t:.6g}, step {steps}",
                                         signal=stop.received, t=state.t, step=steps, last_state=state.copy())
            snapshots.append(state.copy())
            if on_snapshot:
                on_snapshot(snapshots[-1], steps)
        if stepper.name != "plain":
            state = state.copy()  # the stepper's buffers are reused by later steps
        self.state, self.rates = state, stepper.rates
        balance = Balance(mass0, state.total_mass(), energy0, state.total_energy(), work)
        return RunResult(
            config=self.config, final=state, snapshots=snapshots, steps=steps,
            wall_time=time.perf_counter() - started, balance=balance,
            energy_uses=self.eos.uses_energy, limits=limits, particle_steps=particle_steps,
        )

    @staticmethod
    def _collapse(err: StepCollapse, steps: int, dt_floor: float) -> str:
        """The message of a time step that collapsed."""
        i, current = err.particle, err.state
        to = f" to {err.dt:.3g}" if err.dt is not None else ""
        what = f"the {err.criterion} of particle" if err.criterion else "particle"
        return (f"time step collapsed{to} (below {dt_floor:.3g}) at t = {err.t:.6g}, step {steps}: "
                f"limited by {what} {i} at r = {current.r[i]:.6g} "
                f"(rho = {current.rho[i]:.4g}, u = {current.u[i]:.4g}, c = {current.c[i]:.4g}, h = {current.h[i]:.4g})")

    def comparison(self):
        """What this run is compared with (exact or reference solution), or None."""
        from sph1d.verify.comparison import comparison_for

        return comparison_for(self.config, self.initial, (self.scheme.left, self.scheme.right), self.eos)

    def compare(self, state: ParticleState, profile=None):
        """The exact or reference solution at the state's time and the L1 error of density.

        Returns (comparison, profile, l1) or None if there is nothing to compare with;
        a profile already at hand may be passed.
        """
        from sph1d.verify.comparison import l1_density_error

        comparison = self.comparison()
        if comparison is None:
            return None
        profile = profile if profile is not None else comparison.profiles([state.t])[0]
        ends = [(b.name, b.position(state.t), b.velocity(state.t)) for b in (self.scheme.left, self.scheme.right)]
        return comparison, profile, l1_density_error(state, profile, self.config, *ends)

    # -- checks ----------------------------------------------------------------------

    def _check(self, state: ParticleState, step: int, previous: ParticleState | None = None) -> None:
        """Raise SimulationError if the state is not finite, positive, ordered and inside the walls."""
        t = state.t
        last = previous if previous is not None else state

        def fail(message):
            raise SimulationError(f"{message} at t = {t:.6g}, step {step}", t=t, step=step, last_state=last)

        for name, values in (("position", state.r), ("velocity", state.u), ("density", state.rho),
                             ("specific internal energy", state.e), ("pressure", state.p)):
            bad = np.flatnonzero(~np.isfinite(values))
            if bad.size:
                i = int(bad[0])
                where = f"r = {last.r[i]:.6g}" if np.isfinite(last.r[i]) else "unknown position"
                fail(f"{name} of particle {i} ({where}) is not finite ({bad.size} particles affected)")
        bad = np.flatnonzero(state.rho <= 0.0)
        if bad.size:
            i = int(bad[0])
            fail(f"density of particle {i} at r = {state.r[i]:.6g} became {state.rho[i]:.4g} <= 0")
        if self.eos.uses_energy:
            bad = np.flatnonzero(state.e < 0.0)
            if bad.size:
                i = int(bad[0])
                fail(f"specific internal energy of particle {i} at r = {state.r[i]:.6g} became {state.e[i]:.4g} < 0")
        crossed = np.flatnonzero(np.diff(state.r) <= 0.0)
        if crossed.size:
            i = int(crossed[0])
            fail(f"particles {i} and {i + 1} crossed (r = {state.r[i]:.8g} and {state.r[i + 1]:.8g})")
        self._check_ends(state, step, previous)

    def _check_ends(self, state: ParticleState, step: int, previous: ParticleState | None = None) -> None:
        """Raise SimulationError if the first or last particle went through its boundary."""
        t = state.t
        last = previous if previous is not None else state

        def fail(message):
            raise SimulationError(f"{message} at t = {t:.6g}, step {step}", t=t, step=step, last_state=last)

        left, right = self.scheme.left, self.scheme.right
        x_left = left.position(t) if left.ghosts else (0.0 if left.name == "centre" else -math.inf)
        x_right = right.position(t) if right.ghosts else math.inf
        if left.name == "periodic":
            x_left, x_right = -math.inf, math.inf
        if state.r[0] <= x_left:
            fail(f"particle 0 at r = {state.r[0]:.6g} went through the left {left.name} at r = {x_left:.6g}")
        if state.r[-1] >= x_right:
            fail(f"particle {state.n - 1} at r = {state.r[-1]:.6g} went through the right {right.name} at r = {x_right:.6g}")


def run(config: Config, **kwargs) -> RunResult:
    """Build a :class:`Simulation` for ``config`` and run it (keywords go to Simulation)."""
    return Simulation(config, **kwargs).run()
