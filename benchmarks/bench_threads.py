"""One thread, two threads and the automatic choice, on an idle machine and beside one busy process.

    python benchmarks/bench_threads.py [--problem sod] [-n 20000] [--t-end 0.01] [--repeat 2]
                                       [--threads 1 2 0] [--conditions idle loaded arriving]

Each configuration runs in-process through the public API (``engine.threads``
= 1, 2 and 0, the automatic choice), first with nothing else started by this
script ("idle": on a shared machine other work may still be running, so the
table also shows the busy cores measured just before each run) and then
beside a competitor this script starts itself: a Python process spinning
in a busy loop (one core); "arriving" starts that competitor ``--arrive``
seconds after each run has started (the automatic choice, made again every
``sph1d.engine.threads.RECHECK`` seconds, should then give up its second
thread).  Columns: condition, threads asked, threads the run took (first
and last, if they differ), wall s (the best of ``--repeat`` runs), particle-steps per second,
and the busy cores other processes kept (``sph1d.engine.threads.busy_cores``,
measured over 0.25 s before the run).  A warm-up run compiles the threaded
step first, so no row includes compilation.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import threading
import time

import sph1d
from sph1d.engine.threads import busy_cores

SPIN = "import os\nparent = {}\nwhile os.getppid() == parent:\n    pass\n"  # busy until this script ends


def competitor() -> subprocess.Popen:
    """A process spinning on one core until this script ends."""
    return subprocess.Popen([sys.executable, "-c", SPIN.format(os.getpid())])


def run(problem: str, n: int, t_end: float, threads: int, repeat: int, arrive: float | None = None):
    """(threads taken, best wall s, particle-steps per second, busy cores before) of ``repeat`` runs;
    ``arrive``: a competitor starts that many seconds into each run."""
    best, taken, busy, rate = float("inf"), "", 0.0, 0.0
    for _ in range(repeat):
        config = sph1d.load_config(problem, n=n, t_end=t_end, overrides=[f"engine.threads={threads}", "problem.compare=none"])
        busy = busy_cores()
        simulation = sph1d.Simulation(config)
        first = simulation.stepper.threads
        started_late = []
        timer = threading.Timer(arrive, lambda: started_late.append(competitor())) if arrive is not None else None
        started = time.perf_counter()
        if timer:
            timer.start()
        try:
            result = simulation.run(stop_on_signal=False)
        finally:
            if timer:
                timer.cancel()
            for process in started_late:
                process.kill()
                process.wait()
        wall = time.perf_counter() - started
        if wall < best:
            last = simulation.stepper.threads
            best, rate = wall, result.particle_steps / wall
            taken = f"{first}" if last == first else f"{first} -> {last}"
    return taken, best, rate, busy


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default="sod")
    parser.add_argument("-n", type=int, default=20_000)
    parser.add_argument("--t-end", type=float, default=0.01)
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2, 0], help="engine.threads values (0: automatic)")
    parser.add_argument("--conditions", nargs="+", choices=("idle", "loaded", "arriving"),
                        default=["idle", "loaded", "arriving"],
                        help="loaded: beside one busy process started here; arriving: one started during each run")
    parser.add_argument("--arrive", type=float, default=3.0, help="seconds into a run when the arriving one starts")
    args = parser.parse_args()
    print(f"{args.problem}, N = {args.n}, t_end = {args.t_end}; warming up (compiling the threaded step) ...", flush=True)
    run(args.problem, 2000, args.t_end / 10, 2, 1)
    sph1d.Simulation(sph1d.load_config(args.problem, n=args.n, t_end=args.t_end / 10, overrides=["engine.threads=1"])).run()
    rows = []
    for condition in args.conditions:
        spinning = None
        if condition == "loaded":
            spinning = competitor()
            time.sleep(1.0)  # let it take its core
        try:
            for threads in args.threads:
                label = str(threads) if threads else "auto"
                arrive = args.arrive if condition == "arriving" else None
                taken, wall, rate, busy = run(args.problem, args.n, args.t_end, threads, args.repeat, arrive)
                rows.append((condition, label, taken, wall, rate, busy))
                print(f"  {condition:<17} threads {label:<4} took {taken}: {wall:7.2f} s", flush=True)
        finally:
            if spinning is not None:
                spinning.kill()
                spinning.wait()
    print()
    print("| condition | engine.threads | threads taken | wall s | particle-steps/s | busy cores elsewhere |")
    print("|---|---|--:|--:|--:|--:|")
    for condition, label, taken, wall, rate, busy in rows:
        print(f"| {condition} | {label} | {taken} | {wall:.2f} | {rate:.3g} | {busy:.2f} |")


if __name__ == "__main__":
    main()
