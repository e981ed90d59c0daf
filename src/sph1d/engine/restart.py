"""Restart: a run continued from a snapshot of its file, bit for bit.

A snapshot holds the particles; what else the steps after it depend on is
its :class:`Checkpoint` (written beside it by :class:`sph1d.io.SnapshotWriter`):

- the stepper's arrays (:meth:`~sph1d.engine.steppers.GlobalStepper.checkpoint`):
  the rates of the state, which for the leapfrog are those of the closing
  kick (computed at the predicted velocities, so not the rates of the stored
  state), and for block steps every particle's rates and the ring width;
  the block levels are recomputed from them at every synchronisation, as
  the uninterrupted run does, and the global step controller keeps no
  history beyond the rates;
- a piston's integration point (the quadrature of a callable velocity);
- the counters: steps, particle steps, the boundaries' work, the limits.

The configuration comes from the file; a table the run read from a CSV
file is stored inline there (:func:`sph1d.provenance.embed_tables`), so a
restart does not need the original file.  Continuing from the snapshot at
an output time T0 gives, at every later time, the arrays of the
uninterrupted run with an output at T0; continuing from the last snapshot
of an interrupted run gives those of the uninterrupted run (its last step
was an ordinary step).  With ``t_end`` the run may go on further than the
file's end time.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

import numpy as np

from sph1d.config import ConfigError
from sph1d.problems import drop_outputs_outside

GLOBAL_STEPPERS = ("plain", "fused")  # their checkpoints are the same kind: the rates


@dataclass
class Checkpoint:
    """What a run needs besides the particles of a snapshot to continue bit for bit from it.

    ``stepper``: the name of the stepper that wrote it; ``arrays``: its arrays
    (:meth:`checkpoint` of the stepper); ``steps``, ``particle_steps``,
    ``work`` (the boundaries' work so far), ``limits`` (steps per limiting
    criterion): the run's counters; ``boundaries``: each end's
    :meth:`~sph1d.model.boundaries.Boundary.path_state`.
    """

    stepper: str
    arrays: dict[str, np.ndarray]
    steps: int
    particle_steps: int
    work: float
    limits: dict[str, int] = field(default_factory=dict)
    boundaries: dict[str, tuple] = field(default_factory=dict)


def snapshot_index(run_file, time: float | None = None) -> int:
    """The index of the snapshot to continue from: the last one with a checkpoint, or the one at ``time``
    (ConfigError naming the times there are if none is within 1e-12 of the run's duration)."""
    usable = [k for k, c in enumerate(run_file.checkpoints) if c is not None]
    if not usable:
        raise ConfigError("the file holds no snapshot with restart data (written by an earlier version of sph1d?)")
    if time is None:
        return usable[-1]
    t = run_file.config.time
    tolerance = 1e-12 * max(abs(t.t_end - t.t_start), abs(time), 1e-300)
    for k in usable:
        if abs(run_file.snapshots[k].t - time) <= tolerance:
            return k
    there = ", ".join(f"{run_file.snapshots[k].t:.10g}" for k in usable)
    raise ConfigError(f"--restart-time {time!r}: no snapshot at that time; the snapshots with restart data are at t = {there}")


def from_snapshot(cls, source, *, time: float | None = None, t_end: float | None = None, **kwargs):
    """A :class:`~sph1d.engine.simulation.Simulation` (of class ``cls``) at a snapshot of a run file, to go on.

    Parameters
    ----------
    source : path or sph1d.io.RunFile
        The run's file (or what :func:`sph1d.io.read_run` read from it).
    time : float, optional
        The snapshot's time (default: the last snapshot that can be continued).
    t_end : float, optional
        A new end time (default: the file's); later than the snapshot.
    **kwargs
        Given to the Simulation (a callable piston velocity, c(t): the same as the first run's).

    Its :meth:`run` continues the run; its ``initial`` is the file's first snapshot (for the balance and the
    comparison), and the counters of the result go on from the snapshot's.
    """
    from sph1d.io import RunFile, read_run

    run_file = source if isinstance(source, RunFile) else read_run(source)
    k = snapshot_index(run_file, time)
    state, checkpoint = run_file.snapshots[k], run_file.checkpoints[k]
    config = copy.deepcopy(run_file.config)
    if t_end is not None:
        if not (math.isfinite(t_end) and t_end > state.t):
            raise ConfigError(f"--t-end {t_end!r} must be later than the snapshot the run continues from (t = {state.t:.10g})")
        config.time.t_end = float(t_end)
        drop_outputs_outside(config.time)  # as a shorter --t-end of a new run does
    simulation = cls(config, **kwargs)
    if simulation.state.n != state.n:
        raise ConfigError(f"the snapshot at t = {state.t:.10g} has {state.n} particles, its configuration {simulation.state.n}")
    same = (checkpoint.stepper == simulation.stepper.name
            or {checkpoint.stepper, simulation.stepper.name} <= set(GLOBAL_STEPPERS))
    if not same:
        raise ConfigError(f"the snapshot at t = {state.t:.10g} was written by the {checkpoint.stepper} steps; "
                          f"its configuration now runs the {simulation.stepper.name} steps")
    for side, boundary in (("left", simulation.scheme.left), ("right", simulation.scheme.right)):
        values = checkpoint.boundaries.get(side, ())
        if len(values):
            boundary.restore_path(values)
    simulation.initial = run_file.snapshots[0].copy()
    simulation.state = state.copy()
    simulation._resume = checkpoint
    return simulation


def restart(source, *, time: float | None = None, t_end: float | None = None, **kwargs):
    """Continue the run of a file from a snapshot (see :func:`from_snapshot`); returns its RunResult."""
    from sph1d.engine.simulation import Simulation

    return Simulation.from_snapshot(source, time=time, t_end=t_end, **kwargs).run()
