"""Stopping a run that would go on too long: a step budget, a wall-time budget, a collapsing time step.

:class:`Watchdog` is asked after every advance of the run loop; it returns
a message when the run must stop (the loop raises
:class:`~sph1d.engine.simulation.RunLimitReached`, exit code 3 on the command
line, with the snapshots before it kept):

- ``time.max_steps`` time steps done (substeps of the finest chunk with block
  steps);
- ``time.max_wall_time`` seconds of wall time spent;
- a time step that keeps shrinking without reaching the floor
  ``time.dt_min``: the mean step of the last ``WINDOW`` steps is smaller than
  that of the window before, and at that mean step the rest of the run would
  take more than ``time.max_steps`` steps.  A step that shrinks for a while
  and recovers (a shock reaching the centre) passes while the projection
  stays within the budget.
"""

from __future__ import annotations

import math
import time

from sph1d.config import TimeSection

WINDOW = 100  # steps over which the mean time step is taken


class Watchdog:
    """The budgets of one run, from its ``[time]`` section; :meth:`check` after every advance."""

    def __init__(self, time_cfg: TimeSection, *, steps: int = 0):
        self.max_steps = time_cfg.max_steps
        self.max_wall_time = time_cfg.max_wall_time
        self.t_end = time_cfg.t_end
        self.started = time.perf_counter()
        self._mark = (steps, time_cfg.t_start)
        self._mean = math.nan  # the mean step of the last full window

    def check(self, steps: int, t: float) -> str:
        """'' while the run may go on, else why it must stop (at ``steps`` steps, time ``t``)."""
        if steps >= self.max_steps and t < self.t_end:
            return (f"time.max_steps = {self.max_steps} steps done at t = {t:.6g}, before time.t_end = {self.t_end:g} "
                    f"(raise time.max_steps to go on)")
        spent = time.perf_counter() - self.started
        if spent > self.max_wall_time:
            return (f"time.max_wall_time = {self.max_wall_time:g} s spent ({spent:.1f} s) at t = {t:.6g}, step {steps}, "
                    f"before time.t_end = {self.t_end:g}")
        first, t_first = self._mark
        if steps - first < WINDOW:
            return ""
        mean = (t - t_first) / (steps - first)
        previous, self._mean, self._mark = self._mean, mean, (steps, t)
        projected = steps + (self.t_end - t) / mean if mean > 0.0 else math.inf
        if mean < previous and projected > self.max_steps:
            return (f"the time step is collapsing: its mean over {WINDOW} steps fell from {previous:.3g} to {mean:.3g} "
                    f"by t = {t:.6g}, step {steps}; at that step the run would need about {projected:.3g} steps, "
                    f"more than time.max_steps = {self.max_steps}")
        return ""
