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
once, when a run's stepper is built.
"""

from __future__ import annotations

import logging
import os
import time

log = logging.getLogger(__name__)

SAMPLE = 0.25  # seconds over which the busy cores are measured


def usable_cores() -> int:
    """The cores this process may run on (its affinity mask, else the machine's count)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def busy_cores(sample: float = SAMPLE) -> float | None:
    """Cores kept busy by other processes, measured over ``sample`` seconds; None if unknown."""
    first, own = _cpu_times(), time.process_time()
    if first is None:
        return _load_average()
    time.sleep(sample)
    second, own = _cpu_times(), time.process_time() - own
    if second is None:
        return _load_average()
    busy, total = second[0] - first[0], second[1] - first[1]
    if total <= 0.0:
        return _load_average()
    cores = os.cpu_count() or 1
    wall = total / cores  # seconds of each core's time in the sample
    return max(0.0, busy / wall - own / wall) if wall > 0.0 else None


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
    if busy is None:
        return most
    free = usable_cores() - busy
    threads = max(1, min(most, int(free + 0.25)))
    log.debug("automatic threads: %d of %d (%.2f cores busy elsewhere)", threads, most, busy)
    return threads
