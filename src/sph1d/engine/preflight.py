"""What can be known before a run: the checks made before anything is allocated.

:func:`preflight` is called by :class:`~sph1d.engine.simulation.Simulation`
once the two ends are set up and before the particles exist; it raises
:class:`~sph1d.config.ConfigError` naming the field and its value when

- a piston meets the opposite end (a wall, the centre or the other piston)
  before ``time.t_end``: the gas between would be squeezed to nothing;
- the particles, the working arrays of a step and the snapshots a run keeps
  in memory would not fit in the memory available (:func:`check_memory`).

:func:`check_grid_steps` estimates the steps of a grid reference run
(``sph1d reference``) against ``time.max_steps``.

The smoothing length against the particle spacing is a check of the
configuration alone (:func:`sph1d.config.validate`).
"""

from __future__ import annotations

import math

import numpy as np

from sph1d.config import Config, ConfigError
from sph1d.state import ParticleState

#: bytes a particle takes in the arrays of a step (the steppers' buffers, rates and work rows;
#: docs/speed.md gives the measured growth of memory with N)
STEP_BYTES = 640
#: bytes a particle takes in one snapshot kept in memory
SNAPSHOT_BYTES = 8 * (len(ParticleState.__dataclass_fields__) - 1)
PATH_SAMPLES = 257  # times at which the paths of the ends are compared
GRID_CFL = 0.5  # the Courant number of the step-count estimate of a grid run


def preflight(config: Config, left, right) -> None:
    """Raise ConfigError if a piston meets the opposite end before t_end or the run cannot fit in memory."""
    check_ends_apart(config, left, right)
    snapshots = 2 + len({t for t in config.time.outputs if config.time.t_start < t < config.time.t_end})
    check_memory(config.particles.n, snapshots, "particles.n")


def check_ends_apart(config: Config, left, right) -> None:
    """Raise ConfigError if the ends meet (a piston reaching the other end or the centre) before t_end.

    The ends' paths are left as they were (a callable piston's quadrature continues from its last point,
    and the run, or its restart, must find it where it left it)."""
    if not (left.moving or right.moving) or "free" in (left.name, right.name) or left.name == "periodic":
        return
    paths = left.path_state(), right.path_state()
    try:
        _check_ends_apart(config, left, right)
    finally:
        left.restore_path(paths[0])
        right.restore_path(paths[1])


def _check_ends_apart(config: Config, left, right) -> None:
    t = config.time
    times = np.unique(np.concatenate([np.linspace(t.t_start, t.t_end, PATH_SAMPLES), _knots(left, t), _knots(right, t)]))
    gap = np.array([right.position(s) - left.position(s) for s in times])
    closed = np.flatnonzero(~(gap > 0.0))
    if closed.size == 0:
        return
    when = _first_contact(lambda s: right.position(s) - left.position(s), times, closed[0])
    side = "right" if right.moving else "left"
    other = {"left": left, "right": right}["left" if side == "right" else "right"]
    setting = getattr(config.boundaries, f"{side}_velocity")
    meets = "the other piston" if other.moving else f"the {other.name} at r = {other.position(when):.6g}"
    raise ConfigError(f"boundaries.{side}_velocity = {setting!r}: the {side} piston meets {meets} by t = {when:.6g}, "
                      f"before time.t_end = {t.t_end!r}; the gas between would have no volume left "
                      "(end the run earlier or slow the piston)")


def check_grid_steps(config: Config, cells: int, cfl: float = GRID_CFL) -> None:
    """Raise ConfigError if a grid run of ``cells`` cells over the run's time would take more than
    ``time.max_steps`` steps at the initial signal speed (max |u| + c of the regions; a prescribed c(t) is not known
    here, nor are the faster waves that may come later)."""
    t, g = config.time, config.geometry
    speeds = []
    for region in config.initial.regions:
        u, rho = abs(region.get("velocity", 0.0)), region["density"]
        if config.eos.kind == "isothermal":
            c2 = config.eos.sound_speed ** 2
        else:
            p = region.get("pressure", (config.eos.gamma - 1.0) * rho * region.get("specific_internal_energy", 0.0))
            c2 = config.eos.gamma * (p + config.eos.p_inf) / rho
        speeds.append(u + math.sqrt(max(c2, 0.0)))
    steps = (t.t_end - t.t_start) * max(speeds) * cells / ((g.r_max - g.r_min) * cfl)
    if steps > t.max_steps:
        raise ConfigError(f"time.t_end = {t.t_end!r}: the grid reference solution on {cells} cells would take about "
                          f"{steps:.3g} steps (signal speed {max(speeds):.3g}), more than time.max_steps = {t.max_steps}")


def _first_contact(gap, times: np.ndarray, k: int) -> float:
    """The first time the gap closes, between times[k - 1] (open) and times[k] (closed), by bisection."""
    if k == 0:
        return float(times[0])
    lo, hi = float(times[k - 1]), float(times[k])
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if gap(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return hi


def _knots(boundary, t) -> np.ndarray:
    """The times of a piston's velocity table inside the run (where its path may turn)."""
    table = getattr(boundary, "_table", None)
    if table is None:
        return np.empty(0)
    knots = table[:, 0]
    return knots[(knots > t.t_start) & (knots < t.t_end)]


def check_memory(n: int, snapshots: int, field: str) -> None:
    """Raise ConfigError (naming ``field`` = n) if n particles and ``snapshots`` snapshots would not fit
    in the memory available now (no check where that is unknown)."""
    need = n * (STEP_BYTES + snapshots * SNAPSHOT_BYTES)
    have = available_memory()
    if have is not None and need > have:
        raise ConfigError(f"{field} = {n}: the run would need about {need / 1e9:.3g} GB of memory "
                          f"({STEP_BYTES} bytes a particle, and {SNAPSHOT_BYTES} for each of {snapshots} snapshots), "
                          f"but {have / 1e9:.3g} GB are available")


def available_memory() -> int | None:
    """Bytes of memory available to a new allocation (Linux: MemAvailable), or None if unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        import os

        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None

