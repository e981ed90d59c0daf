"""The step loop: time step, output schedule, checks, conservation bookkeeping.

:class:`Simulation` turns a validated :class:`~sph1d.config.Config` into an
EOS, boundaries, an :class:`~sph1d.scheme.SPHScheme`, an integrator and the
initial particles, and advances them to the end time, landing exactly on
every output time.  After every step it checks that the state is finite,
densities positive, particles ordered and inside the walls; a run that goes
bad raises :class:`SimulationError` saying which particle, where and when,
after the snapshots before it have been handed out.

Energy balance: E(t) = sum m (u^2/2 + e) changes only by the work W of
moving boundaries (pistons), computed from the ghost forces; the reported
imbalance is (E(t) - E(0) - W) / max(|E(0)|, |E(t)|).  Fixed walls do no work, so any energy
they exchange with the gas counts as imbalance.
"""

from __future__ import annotations

import csv
import logging
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from sph1d.boundaries import Boundary, Piston, make_boundary
from sph1d.config import Config, ConfigError
from sph1d.eos import EOS, EquationOfState, Isothermal
from sph1d.initial import initial_state
from sph1d.integrators import INTEGRATORS
from sph1d.problems import check, get_problem
from sph1d.scheme import SPHScheme
from sph1d.state import ParticleState
from sph1d.stepper import make_stepper, thread_count
from sph1d.timesteps import BlockError, BlockStepper, block_unsupported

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


def build_eos(config: Config, sound_speed: Callable[[float], float] | None = None) -> EquationOfState:
    """The EOS of a configuration; an isothermal c(t) comes from ``sound_speed`` or the problem."""
    e = config.eos
    if e.kind == "ideal":
        return EOS["ideal"](e.gamma)
    if e.kind == "stiffened":
        return EOS["stiffened"](e.gamma, e.p_inf)
    problem = get_problem(config.problem.name)
    if sound_speed is None and hasattr(problem, "sound_speed"):
        sound_speed = problem.sound_speed(config)
    return Isothermal(sound_speed if sound_speed is not None else e.sound_speed)


def build_boundary(config: Config, side: str, velocity=None) -> Boundary:
    """The boundary at one end; a piston's velocity from ``velocity``, the config or the problem."""
    b, g = config.boundaries, config.geometry
    kind = getattr(b, side)
    x0 = g.r_min if side == "left" else g.r_max
    setting = getattr(b, f"{side}_velocity")
    if kind != "piston":
        if velocity is not None or setting not in (0, 0.0):
            raise ConfigError(f"boundaries.{side}_velocity = {setting!r} is set, but boundaries.{side} = {kind!r} is not a piston")
        boundary = make_boundary(kind, x0)
    elif velocity is not None:
        boundary = Piston(x0, velocity, t0=config.time.t_start)
    elif setting == "problem":
        problem = get_problem(config.problem.name)
        if not hasattr(problem, "piston"):
            raise ConfigError(f"boundaries.{side}_velocity = 'problem', but problem {problem.NAME!r} prescribes no piston")
        velocity, position = problem.piston(config, side)
        boundary = Piston(x0, velocity, t0=config.time.t_start, position=position)
    else:
        boundary = Piston(x0, _piston_table(side, setting), t0=config.time.t_start)
    try:
        boundary.check(g.nu, side)
    except ValueError as err:
        raise ConfigError(str(err)) from None
    return boundary


def _piston_table(side: str, setting):
    """A constant, a [[t, U], ...] table, or the table in a CSV file."""
    if isinstance(setting, (int, float, list)):
        return setting
    path = Path(setting)
    if not path.is_file():
        raise ConfigError(f"boundaries.{side}_velocity = {setting!r}: no such table file (CSV with columns t,U)")
    with path.open() as fh:
        rows = [row for row in csv.reader(fh) if row and not row[0].lstrip().startswith("#")]
    try:
        if rows and not _is_number(rows[0][0]):
            rows = rows[1:]
        return [[float(t), float(u)] for t, u, *rest in rows]
    except ValueError:
        raise ConfigError(f"boundaries.{side}_velocity = {setting!r}: rows must be 't,U' numbers") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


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
        self.eos = build_eos(config, sound_speed)
        left = build_boundary(config, "left", left_velocity)
        right = build_boundary(config, "right", right_velocity)
        self.scheme = SPHScheme(config.geometry.nu, self.eos, left, right, config.sph)
        self.integrator = INTEGRATORS[config.time.integrator]
        self.state = initial_state(config, self.eos)
        self.rates = self.scheme.rates(self.state)
        engine, time_cfg = config.engine, config.time
        try:
            self.stepper = make_stepper(
                self.scheme, self.integrator, self.state.n, engine.path, engine.threads, engine.parallel_from,
                time_cfg.courant, time_cfg.force_factor,
            )
        except ValueError as err:
            raise ConfigError(str(err)) from None
        self.blocks = None
        if time_cfg.stepping == "block":
            why = block_unsupported(self.scheme, time_cfg.integrator)
            if why:
                raise ConfigError(f"time.stepping = 'block' does not support {why}; use time.stepping = 'global'")
            self.blocks = BlockStepper(self.scheme, self.state.n, time_cfg.courant, time_cfg.force_factor,
                                       chunk=time_cfg.block_size,
                                       threads=thread_count(engine.threads, self.state.n, engine.parallel_from))
        self.initial = self.state.copy()
        self._check(self.state, 0)

    # -- the loop ------------------------------------------------------------------

    def run(
        self,
        on_snapshot: Callable[[ParticleState, int], None] | None = None,
        on_step: Callable[[ParticleState, float, int], None] | None = None,
    ) -> RunResult:
        """Advance to the end time; ``on_snapshot(state, step)`` at t_start and every output time,
        ``on_step(state, dt, step)`` after every step."""
        if self.blocks is not None:
            return self._run_blocks(on_snapshot, on_step)
        cfg = self.config.time
        times = sorted({t for t in cfg.outputs if t > cfg.t_start} | {cfg.t_end})
        dt_floor = cfg.dt_min * (cfg.t_end - cfg.t_start)
        state, rates, scheme, stepper = self.state, self.rates, self.scheme, self.stepper
        mass0, energy0 = state.total_mass(), state.total_energy()
        work = 0.0
        step = 0
        limits: dict[str, int] = {}
        snapshots = [state.copy()]
        if on_snapshot:
            on_snapshot(snapshots[-1], step)
        started = time.perf_counter()
        for t_next in times:
            while state.t < t_next:
                limit = stepper.time_step(state, rates, cfg.courant, cfg.force_factor)
                dt = min(limit.dt, cfg.dt_max)
                remaining = t_next - state.t
                landing = dt >= remaining * (1.0 - 1e-12)
                if landing:
                    dt = remaining
                elif dt > 0.5 * remaining:
                    dt = 0.5 * remaining  # two near-equal steps rather than a sliver
                elif dt < dt_floor or not math.isfinite(dt):
                    i = limit.particle
                    raise SimulationError(
                        f"time step collapsed to {dt:.3g} (below {dt_floor:.3g}) at t = {state.t:.6g}, step {step}: "
                        f"limited by the {limit.criterion} of particle {i} at r = {state.r[i]:.6g} "
                        f"(rho = {state.rho[i]:.4g}, u = {state.u[i]:.4g}, c = {state.c[i]:.4g}, h = {state.h[i]:.4g})",
                        t=state.t, step=step, last_state=state,
                    )
                limits[limit.criterion] = limits.get(limit.criterion, 0) + 1
                try:
                    new, new_rates, (work_left, work_right), suspect = stepper.step(state, rates, dt)
                except (ArithmeticError, ValueError) as err:
                    raise SimulationError(
                        f"step {step + 1} from t = {state.t:.6g} with dt = {dt:.3g} failed: {err}",
                        t=state.t, step=step, last_state=state,
                    ) from err
                step += 1
                if landing:
                    new.t = t_next
                if scheme.left.name == "periodic":
                    _wrap_periodic(new, new_rates, self.config.geometry.r_min, self.config.geometry.r_max)
                if suspect:
                    self._check(new, step, previous=state)
                else:
                    self._check_ends(new, step, previous=state)
                if scheme.left.moving:
                    work += work_left
                if scheme.right.moving:
                    work += work_right
                state, rates = new, new_rates
                if on_step:
                    on_step(state, dt, step)
            snapshots.append(state.copy())
            if on_snapshot:
                on_snapshot(snapshots[-1], step)
        if stepper.name != "plain":
            state = state.copy()  # the stepper's buffers are reused by later steps
        self.state, self.rates = state, rates
        balance = Balance(mass0, state.total_mass(), energy0, state.total_energy(), work)
        return RunResult(
            config=self.config, final=state, snapshots=snapshots, steps=step,
            wall_time=time.perf_counter() - started, balance=balance,
            energy_uses=self.eos.uses_energy, limits=limits,
        )

    def _run_blocks(self, on_snapshot, on_step) -> RunResult:
        """The run with block time steps: all particles meet at every output time (and every dt_max).

        ``on_step`` is called after every substep with the particles as they
        are (each on its own step; synchronised only at the output times).
        """
        cfg = self.config.time
        times = sorted({t for t in cfg.outputs if t > cfg.t_start} | {cfg.t_end})
        dt_floor = cfg.dt_min * (cfg.t_end - cfg.t_start)
        blocks, scheme = self.blocks, self.scheme
        state, rates = self.state, self.rates
        mass0, energy0 = state.total_mass(), state.total_energy()
        work = 0.0
        steps = particle_steps = 0
        levels: dict[str, int] = {}
        snapshots = [state.copy()]
        if on_snapshot:
            on_snapshot(snapshots[-1], 0)
        blocks.load(state, rates)
        started = time.perf_counter()

        def substep(current, dt, k):
            if on_step:
                on_step(current, dt, steps + k)

        for t_next in times:
            while state.t < t_next:
                t1 = t_next if t_next - state.t <= cfg.dt_max * (1.0 + 1e-12) else state.t + cfg.dt_max
                try:
                    done = blocks.advance(state.t, t1, dt_floor, substep if on_step else None)
                except BlockError as err:
                    self._block_failure(err, steps, state)
                except (ArithmeticError, ValueError) as err:
                    raise SimulationError(f"block steps from t = {state.t:.6g} failed: {err}",
                                          t=state.t, step=steps, last_state=state) from err
                steps += done.substeps
                particle_steps += done.particle_steps
                key = f"finest level {done.finest}"
                levels[key] = levels.get(key, 0) + done.substeps
                if scheme.left.moving:
                    work += done.work_left
                if scheme.right.moving:
                    work += done.work_right
                new = blocks.state(t1)
                self._check(new, steps, previous=state)
                state = new.copy()
            snapshots.append(state.copy())
            if on_snapshot:
                on_snapshot(snapshots[-1], steps)
        self.state, self.rates = state, blocks.rates()
        balance = Balance(mass0, state.total_mass(), energy0, state.total_energy(), work)
        return RunResult(
            config=self.config, final=state, snapshots=snapshots, steps=steps,
            wall_time=time.perf_counter() - started, balance=balance,
            energy_uses=self.eos.uses_energy, limits=levels, particle_steps=particle_steps,
        )

    def _block_failure(self, err: BlockError, steps: int, last: ParticleState):
        """Turn a BlockError into the SimulationError the global steps would raise."""
        current = err.state
        if err.kind == "check":
            self._check(current, steps, previous=last)
            raise SimulationError(f"a block step failed its checks at t = {err.t:.6g}", t=err.t, step=steps,
                                  last_state=last)
        i = err.particle
        dt_floor = self.config.time.dt_min * (self.config.time.t_end - self.config.time.t_start)
        raise SimulationError(
            f"time step collapsed (below {dt_floor:.3g}) at t = {err.t:.6g}, substep {steps}: "
            f"limited by particle {i} at r = {current.r[i]:.6g} "
            f"(rho = {current.rho[i]:.4g}, u = {current.u[i]:.4g}, c = {current.c[i]:.4g}, h = {current.h[i]:.4g})",
            t=err.t, step=steps, last_state=last,
        )

    def comparison(self):
        """What this run is compared with (exact or reference solution), or None."""
        from sph1d.comparison import comparison_for

        return comparison_for(self.config, self.initial, (self.scheme.left, self.scheme.right), self.eos)

    def compare(self, state: ParticleState, profile=None):
        """The exact or reference solution at the state's time and the L1 error of density.

        Returns (comparison, profile, l1) or None if there is nothing to compare with;
        a profile already at hand may be passed.
        """
        from sph1d.comparison import l1_density_error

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


def _wrap_periodic(state: ParticleState, rates, r_min: float, r_max: float) -> None:
    """Bring particles that left a periodic domain back in, keeping the arrays sorted."""
    period = r_max - r_min
    ahead = int(np.count_nonzero(state.r >= r_max))
    behind = int(np.count_nonzero(state.r < r_min))
    if ahead == behind == 0:
        return
    state.r[state.r >= r_max] -= period
    state.r[state.r < r_min] += period
    shift = ahead - behind
    for holder, names in ((state, ("r", "u", "e", "rho", "p", "c", "m", "h")), (rates, ("drho", "du", "de", "drift", "vsig", "compression"))):
        for name in names:
            setattr(holder, name, np.ascontiguousarray(np.roll(getattr(holder, name), shift)))


def run(config: Config, **kwargs) -> RunResult:
    """Build a :class:`Simulation` for ``config`` and run it (keywords go to Simulation)."""
    return Simulation(config, **kwargs).run()
