"""Sweeps: the local executor against the same runs one after another, the Dask path's cost per run, resuming.

    python benchmarks/bench_sweep.py                 # blast: alpha {0.5,1,2} x beta {1,2,4} x N {500,1000,2000}
    python benchmarks/bench_sweep.py --ns 500,1000   # a subset
    python benchmarks/bench_sweep.py --only-overhead --tiny 40   # only the cost per run of each executor

Prints two tables: (1) the sweep's wall time in this process one run after
another (``--workers 1``), on the local worker processes (one per core), and
resumed with every row complete; (2) the wall time per tiny run (Sod, N = 60,
t = 0.01) in this process, on the local pool and on a Dask LocalCluster on
127.0.0.1 with as many single-threaded workers, each warmed first.  Each
number is one run of the benchmark on this machine.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import sph1d
from sph1d.verify.executor import DaskExecutor, InlineExecutor, LocalExecutor
from sph1d.verify.studies import run_one, warm_up


def timed(make):
    started = time.perf_counter()
    value = make()
    return value, time.perf_counter() - started


def cpu_seconds() -> float:
    """CPU time of this process and of its ended children (the local pool's workers once it is shut down)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def sweep_table(ns, workers, root: Path) -> None:
    config = sph1d.load_config("blast")
    vary = {"sph.alpha": [0.5, 1.0, 2.0], "sph.beta": [1.0, 2.0, 4.0], "particles.n": ns}
    warm_up(config)  # outside the timings: this process loads the compiled code, the reference is computed
    sph1d.Simulation(config).comparison().profiles([config.time.t_end])
    cpu = [cpu_seconds()]
    serial, t_serial = timed(lambda: sph1d.sweep(config, vary, workers=1, outdir=root / "serial", progress=False))
    cpu.append(cpu_seconds())
    local, t_local = timed(lambda: sph1d.sweep(config, vary, workers=workers, outdir=root / "local", progress=False))
    cpu.append(cpu_seconds())
    _, t_resumed = timed(lambda: sph1d.sweep(config, vary, workers=workers, outdir=root / "local", progress=False))
    cpu.append(cpu_seconds())
    cpu = [b - a for a, b in zip(cpu, cpu[1:])]
    same = all(a[k] == b[k] for a, b in zip(serial, local) for k in ("l1_rho", "steps", "energy_imbalance"))
    failed = sum(row["status"] != "complete" for row in local)
    run_seconds = sum(row["wall_time"] for row in serial)
    print(f"blast sweep: {len(serial)} runs (N = {', '.join(map(str, ns))}), {failed} failed, "
          f"the same numbers one after another and side by side: {same}")
    print(f"| {'executor':<38} | {'wall s':>7} | {'ratio':>6} | {'CPU s':>7} |")
    print(f"|{'-' * 40}|{'-' * 9}|{'-' * 8}|{'-' * 9}|")
    print(f"| {'this process, one after another':<38} | {t_serial:7.1f} | {1.0:6.2f} | {cpu[0]:7.1f} |")
    print(f"| {f'local worker processes ({workers})':<38} | {t_local:7.1f} | {t_serial / t_local:6.2f} | {cpu[1]:7.1f} |")
    print(f"| {'resumed, every row complete':<38} | {t_resumed:7.2f} | {t_serial / t_resumed:6.0f} | {cpu[2]:7.2f} |")
    print(f"(the runs' own loops: {run_seconds:.1f} s of the {t_serial:.1f} s one after another; ratio: wall time "
          "one after another / wall time; CPU: this process and its workers)")
    print(f"load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())} on {os.cpu_count()} cores")


def overhead_table(count: int, workers: int) -> None:
    from distributed import LocalCluster

    config = sph1d.load_config("sod", n=60, t_end=0.01)
    configs = [sph1d.apply_overrides(config, [f"sph.alpha={1.0 + 1e-3 * k}"]) for k in range(count)]
    rows = []
    with LocalCluster(n_workers=workers, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                      silence_logs=40) as cluster:
        for make in (InlineExecutor, lambda: LocalExecutor(workers), lambda: DaskExecutor(cluster.scheduler_address)):
            with make() as executor:
                executor.progress = False
                executor.map(run_one, configs[:2 * workers])  # every worker loads the compiled code
                runs, seconds = timed(lambda: executor.map(run_one, configs))
                loops = sum(run.wall_time for run in runs)
                rows.append((executor.name, seconds, loops))
    print(f"\n{count} tiny runs (Sod, N = 60, t = 0.01), {workers} workers")
    print(f"| {'executor':<16} | {'wall s':>7} | {'ms per run':>10} | {'run loops s':>11} |")
    print(f"|{'-' * 18}|{'-' * 9}|{'-' * 12}|{'-' * 13}|")
    for name, seconds, loops in rows:
        print(f"| {name:<16} | {seconds:7.2f} | {1e3 * seconds / count:10.1f} | {loops:11.2f} |")
    pool, dask = rows[1][1], rows[2][1]
    print(f"Dask against the local pool: {1e3 * (dask - pool) / count:+.1f} ms per run of wall time")
    print(f"load average at the end: {', '.join(f'{x:.1f}' for x in os.getloadavg())} on {os.cpu_count()} cores")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ns", default="500,1000,2000", help="the particle counts of the sweep")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="local and Dask workers")
    parser.add_argument("--tiny", type=int, default=40, help="tiny runs for the cost per run")
    parser.add_argument("--only-overhead", action="store_true", help="skip the blast sweep")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as root:
        if not args.only_overhead:
            sweep_table([int(n) for n in args.ns.split(",")], args.workers, Path(root))
        overhead_table(args.tiny, args.workers)


if __name__ == "__main__":
    main()
