"""What the command line shows while it works: progress bars, compile notices, a clock.

Everything here writes to stderr and only on a terminal (a pipe or a file
gets the summary alone); the library calls the hooks given to it
(``on_step`` of a run, ``on_step`` of the grid reference, ``progress`` of a
study) and knows nothing of this module.

- :class:`CompileWatch` listens to numba's ``numba:compile`` event, which
  numba sends only when a function is not in its on-disk cache: it says,
  once, that compiled code is being built, and adds up the time spent.
- :class:`RunBar` is a bar over simulated time for one SPH run; it starts
  at the first step (after the compile of the step) and never passes 100 %.
- :class:`TimeBar` is the same for the grid reference solver.
- :class:`StageBar` counts the parts of a study (reference, levels, schemes).
- :func:`process_age` is the clock of a run's time "in all": from the process's start.
"""

from __future__ import annotations

import os
import sys
import time


def interactive(stream=None) -> bool:
    """Whether ``stream`` (default stderr) is a terminal."""
    stream = stream or sys.stderr
    return bool(getattr(stream, "isatty", None)) and stream.isatty()


def say(message: str) -> None:
    """One line on stderr that does not break a tqdm bar under way."""
    from tqdm import tqdm

    tqdm.write(message, file=sys.stderr)


def process_age() -> float:
    """Seconds since this process started (interpreter start-up and imports included).

    On Linux from the start time in ``/proc/self/stat`` (field 22, clock ticks
    since boot) against ``CLOCK_BOOTTIME``; elsewhere since sph1d was imported.
    """
    try:
        with open("/proc/self/stat", encoding="ascii") as stat:
            ticks = int(stat.read().rpartition(")")[2].split()[19])  # after the command's name, fields 3, 4, ...
        return time.clock_gettime(time.CLOCK_BOOTTIME) - ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, AttributeError):
        from sph1d import _IMPORTED

        return time.perf_counter() - _IMPORTED


class CompileWatch:
    """Time spent compiling (numba's cache misses) while installed; a notice at the first one.

    A context manager; ``seconds`` is the compile time so far, ``count`` the
    number of top-level functions compiled.  ``notice`` is False where a
    notice has already been given (the first run of a version says so itself).
    """

    def __init__(self, *, notice: bool = True):
        self.seconds = 0.0
        self.count = 0
        self.notice = notice
        self._depth = 0
        self._started = 0.0
        self._listeners = []  # called with the seconds of each top-level compile that ends

    def __enter__(self):
        from numba.core import event

        watch = self

        class _Listener(event.Listener):
            def on_start(self, ev):
                watch._start(ev)

            def on_end(self, ev):
                watch._end()

        self._listener = _Listener()
        event.register("numba:compile", self._listener)
        return self

    def __exit__(self, *exc):
        from numba.core import event

        event.unregister("numba:compile", self._listener)
        return False

    def add_listener(self, callback) -> None:
        """``callback(seconds)`` after each top-level compile (a bar moves its clock by it)."""
        self._listeners.append(callback)

    def _start(self, ev) -> None:
        self._depth += 1
        if self._depth > 1:
            return
        self._started = time.perf_counter()
        if self.notice:
            self.notice = False
            name = getattr(getattr(ev.data.get("dispatcher"), "py_func", None), "__qualname__", "") or "compiled code"
            say(f"sph1d: compiling {name} and what it needs (first use; cached afterwards) ...")

    def _end(self) -> None:
        self._depth -= 1
        if self._depth > 0:
            return
        seconds = time.perf_counter() - self._started
        self.seconds += seconds
        self.count += 1
        for callback in self._listeners:
            callback(seconds)


class RunBar:
    """A bar over the simulated time of one run, on a terminal only.

    It appears at the first step (so that its clock leaves out the compile
    of the step; a later compile is taken off its clock too), its position is
    the simulated time clamped to [0, t_end - t_start], and its step count
    is the run's (substeps with block steps), set at the end from the result.
    """

    def __init__(self, t_start: float, t_end: float, *, quiet: bool = False, watch: CompileWatch | None = None,
                 label: str = ""):
        self.t_start, self.total = t_start, t_end - t_start
        self.enabled = not quiet and interactive()
        self.label = label
        self.bar = None
        self.steps = 0
        if watch is not None:
            watch.add_listener(self._compiled)

    def _open(self) -> None:
        from tqdm import tqdm

        self.bar = tqdm(total=self.total, desc=self.label or None, unit="t", file=sys.stderr, delay=0.5,
                        bar_format="{l_bar}{bar}| t {n:.4g}/{total:.4g} [{elapsed}<{remaining}{postfix}]")

    def step(self, state, dt, step) -> None:
        """The ``on_step`` hook of :meth:`sph1d.Simulation.run`."""
        self.steps = step
        if not self.enabled:
            return
        if self.bar is None:
            self._open()
        done = min(max(state.t - self.t_start, 0.0), self.total)
        self.bar.set_postfix_str(f"steps {step}, dt {dt:.2e}", refresh=False)
        self.bar.update(done - self.bar.n)

    def _compiled(self, seconds: float) -> None:
        if self.bar is not None:  # take the compile off the bar's clock
            self.bar.start_t += seconds

    def close(self, steps: int | None = None) -> None:
        """Close the bar; with ``steps`` (the run's count), at 100 % showing that count."""
        if self.bar is not None:
            if steps is not None:
                self.bar.set_postfix_str(f"steps {steps}", refresh=False)
                self.bar.update(self.total - self.bar.n)
            self.bar.close()
            self.bar = None


class TimeBar:
    """The grid reference solver's ``on_step(t)``: a notice at its first step, then a bar on a terminal.

    A solution served from the cache makes no step, so says nothing
    (``steps`` stays 0).
    """

    def __init__(self, t_start: float, t_end: float, label: str, *, quiet: bool = False):
        self.t_start, self.total = t_start, t_end - t_start
        self.label = label
        self.quiet = quiet
        self.bar = None
        self.steps = 0

    def __call__(self, t: float) -> None:
        if self.steps == 0:
            if not self.quiet:
                say(f"sph1d: computing the {self.label} to t = {self.t_start + self.total:g} (once; cached afterwards) ...")
            if not self.quiet and interactive():
                from tqdm import tqdm

                self.bar = tqdm(total=self.total, desc="reference", unit="t", file=sys.stderr, delay=0.5,
                                bar_format="{l_bar}{bar}| t {n:.4g}/{total:.4g} [{elapsed}<{remaining}]")
        self.steps += 1
        if self.bar is not None:
            self.bar.update(min(max(t - self.t_start, 0.0), self.total) - self.bar.n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.update(self.total - self.bar.n)
            self.bar.close()
            self.bar = None


class StageBar:
    """The parts of a study counted as they end (``progress(stage, done, total)``), with a line per part.

    On a terminal a bar counts them; elsewhere (a log file) each part is a
    line with its time, so a study stopped by a time limit says how far it went.
    """

    def __init__(self, label: str, *, quiet: bool = False):
        self.label = label
        self.quiet = quiet
        self.bar = None
        self.started = self.last = time.perf_counter()

    def __call__(self, stage: str, done: int, total: int) -> None:
        if self.quiet:
            return
        now = time.perf_counter()
        line = f"sph1d: {self.label}: {stage} [{done}/{total} done, {now - self.last:.1f} s, {now - self.started:.0f} s in all]"
        self.last = now
        if interactive():
            from tqdm import tqdm

            if self.bar is None:
                self.bar = tqdm(total=total, desc=self.label, unit="part", file=sys.stderr,
                                bar_format="{l_bar}{bar}| {n}/{total} [{elapsed}<{remaining}]")
            self.bar.write(line, file=sys.stderr)
            self.bar.total = total
            self.bar.update(done - self.bar.n)
        else:
            print(line, file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
