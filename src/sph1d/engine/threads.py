"""How many threads the automatic choice (``engine.threads = 0``) takes: only the cores that are free.

Threads that share a core with another busy process wait for each other at
every step (each step ends in a barrier), so on a loaded machine two threads
can be several times slower than one (measured in docs/speed.md,
``benchmarks/bench_threads.py``).  The automatic choice therefore uses
several threads only for ``engine.parallel_from`` particles or more, and
then only as many as there are cores free of other work:

    threads = min(numba's threads, usable cores - busy cores other processes keep busy)

rounded down unless within a quarter of a core of the next (a shared core costs far more than an idle one), and at least one.  The busy cores are
measured over ``SAMPLE`` seconds from ``/proc/stat`` (the time all cores
spent busy, less this process's own), else taken from the one-minute load
average; where neither is known, every thread is used.  The choice is made
when a run's stepper is built and made again every ``RECHECK`` seconds of
the run (:class:`ThreadChoice`), from the CPU time other processes used
since the last look: a run that started alone gives up a core that another
process has come to share, and takes it back when that process ends.  The
numbers do not depend on it: the threaded steps give the serial ones bit
for bit.
"""

from __future__ import annotations

import logging
import os
import time

log = logging.getLogger(__name__)

SAMPLE = 0.25  # seconds over which the busy cores are measured
RECHECK = 5.0  # seconds of a run between two looks at the machine


def usable_cores() -> int:
    """The cores this process may run on (its affinity mask, else the machine's count)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def busy_cores(sample: float = SAMPLE) -> float | None:
    """Cores kept busy by other processes, measured over ``sample`` seconds; None if unknown."""
    first = _look()
    time.sleep(sample)
    busy = _busy_between(first, _look())
    return _load_average() if busy is None else busy


def _look() -> tuple[float, tuple[float, float] | None, float]:
    """(now, the machine's busy and total core seconds, this process's CPU seconds)."""
    return time.monotonic(), _cpu_times(), time.process_time()


def _busy_between(first, second) -> float | None:
    """Cores other processes kept busy between two looks (:func:`_look`); None if unknown."""
    (_, before, own_before), (_, after, own_after) = first, second
    if before is None or after is None:
        return None
    busy, total = after[0] - before[0], after[1] - before[1]
    wall = total / (os.cpu_count() or 1)  # seconds of each core's time between the looks
    if wall <= 0.0:
        return None
    return max(0.0, (busy - (own_after - own_before)) / wall)


def _cpu_times() -> tuple[float, float] | None:
    """(busy, total) seconds summed over all cores since boot, from /proc/stat; None elsewhere."""
    try:
        with open("/proc/stat") as fh:
            fields = fh.readline().split()
    except OSError:
        return None
    if not fields or fields[0] != "cpu":
        return None
    ticks = [int(v) for v in fields[1:]]
    idle = ticks[3] + (ticks[4] if len(ticks) > 4 else 0)  # idle and iowait
    hertz = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
    total = sum(ticks[:8])  # guest time is already counted in user time
    return (total - idle) / hertz, total / hertz


def _load_average() -> float | None:
    try:
        return os.getloadavg()[0]
    except (AttributeError, OSError):
        return None


def automatic_threads(most: int, n: int, parallel_from: int) -> int:
    """The thread count of ``engine.threads = 0``: one below ``parallel_from`` particles, else the free cores
    (at most ``most``, numba's threads)."""
    if n < parallel_from or most <= 1:
        return 1
    busy = busy_cores()
    return most if busy is None else _fitting(busy, most)


def _fitting(busy: float, most: int) -> int:
    """Threads for the cores free of ``busy`` cores of other work (at most ``most``)."""
    free = usable_cores() - busy
    threads = max(1, min(most, int(free + 0.25)))
    log.debug("automatic threads: %d of %d (%.2f cores busy elsewhere)", threads, most, busy)
    return threads


class ThreadChoice:
    """The threads of a run's steps: ``engine.threads`` if set, else the automatic choice, looked at again
    every ``RECHECK`` seconds (:meth:`now`) when it may take more than one thread."""

    def __init__(self, setting: int, n: int = 0, parallel_from: int = 0, most: int = 1):
        self.automatic = setting == 0 and n >= parallel_from and most > 1
        self.most = most
        self.threads = automatic_threads(most, n, parallel_from) if setting == 0 else int(setting)
        self.changes = 0
        self._last = _look()

    def now(self) -> int:
        """The thread count for the next step: the automatic choice made again if ``RECHECK`` seconds
        have passed since the last look."""
        if self.automatic and time.monotonic() - self._last[0] >= RECHECK:
            look = _look()
            busy = _busy_between(self._last, look)
            self._last = look
            threads = self.threads if busy is None else _fitting(busy, self.most)
            if threads != self.threads:
                log.info("automatic threads: %d, was %d (%.2f cores busy elsewhere)", threads, self.threads, busy)
                self.threads = threads
                self.changes += 1
        return self.threads
