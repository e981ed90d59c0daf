"""Block (individual power-of-two) time steps against one global step, on the runs a user waits for.

    python benchmarks/bench_blocks.py [--parts sedov blast threads] [--sedov-n 20000] [--skip-global-sedov]

1. The paper's point explosion (spherical, 20 000 particles to t = 0.5, the
   paper's formulation), with each stepping.
2. The Woodward-Colella convergence study, N = 250 ... 8000 (the levels run
   one after another here, so the wall times add up; ``sph1d converge``
   runs them side by side on the cores).
3. The block steps on one thread and on all of them (the chunks' densities
   and rates side by side): the point explosion in both formulations, wall
   time, CPU time and whether the final states are the same bit for bit.

Columns: problem, N, stepping, steps (substeps of the finest chunk for
block steps), particle updates, wall s, relative energy imbalance, L1(rho)
against the exact or reference solution, and for the block rows the L1
difference of the two final densities, sum m |rho_block - rho_global| /
sum m rho_global.
"""

from __future__ import annotations

import argparse
import time

import numba
import numpy as np

import sph1d


def run(problem: str, nu: int, n: int, stepping: str, *overrides: str):
    config = sph1d.load_config(problem, nu=nu, n=n, overrides=[f"time.stepping={stepping}", *overrides])
    simulation = sph1d.Simulation(config)
    result = simulation.run()
    _, _, l1 = simulation.compare(result.final)
    return result, l1


def difference(a, b) -> float:
    """sum m |rho_b - rho_a| / sum m rho_a over the particles (the same particles in both runs)."""
    return float(np.sum(a.m * np.abs(b.rho - a.rho)) / np.sum(a.m * a.rho))


def row(problem, n, stepping, result, l1, diff=None):
    diff_text = f"{diff:>10.2e}" if diff is not None else f"{'-':>10}"
    print(f"{problem:<8} {n:>6} {stepping:<7} {result.steps:>8} {result.particle_steps:>12.4e} "
          f"{result.wall_time:>8.2f} {result.balance.energy_imbalance:>+10.3e} {l1:>10.4e} {diff_text}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sedov-n", type=int, default=20000)
    parser.add_argument("--skip-global-sedov", action="store_true", help="the global Sedov run takes minutes")
    parser.add_argument("--blast", type=int, nargs="+", default=[250, 500, 1000, 2000, 4000, 8000])
    parser.add_argument("--parts", nargs="+", choices=("sedov", "blast", "threads"), default=["sedov", "blast", "threads"])
    args = parser.parse_args()
    run("sod", 0, 100, "block", "time.t_end=0.01")  # compile outside the measurements
    run("sedov", 2, 2000, "block", "time.t_end=0.001", f"engine.threads={numba.config.NUMBA_NUM_THREADS}")
    if "sedov" in args.parts or "blast" in args.parts:
        steppings(args)
    if "threads" in args.parts:
        threads(args.sedov_n)


def steppings(args) -> None:
    print(f"{'problem':<8} {'N':>6} {'stepping':<7} {'steps':>8} {'p-updates':>12} {'wall s':>8} "
          f"{'energy':>10} {'L1(rho)':>10} {'L1 diff':>10}")
    totals = {"global": 0.0, "block": 0.0}
    sedov = ("sedov", 2, args.sedov_n)
    paper = "sph.formulation=paper"
    if "sedov" in args.parts:
        block, l1_block = run(*sedov, "block", paper)
        if args.skip_global_sedov:
            row("sedov", args.sedov_n, "block", block, l1_block)
        else:
            glob, l1_glob = run(*sedov, "global", paper)
            row("sedov", args.sedov_n, "global", glob, l1_glob)
            row("sedov", args.sedov_n, "block", block, l1_block, difference(glob.final, block.final))
    if "blast" not in args.parts:
        return
    for n in args.blast:
        glob, l1_glob = run("blast", 0, n, "global")
        block, l1_block = run("blast", 0, n, "block")
        totals["global"] += glob.wall_time
        totals["block"] += block.wall_time
        row("blast", n, "global", glob, l1_glob)
        row("blast", n, "block", block, l1_block, difference(glob.final, block.final))
    print(f"\nWoodward-Colella study N = {args.blast[0]} ... {args.blast[-1]}, one run after another: "
          f"global {totals['global']:.1f} s, block {totals['block']:.1f} s")


def threads(n: int) -> None:
    """The point explosion with block steps on 1 and on all threads."""
    print(f"\n{'formulation':<12} {'N':>6} {'threads':>7} {'wall s':>8} {'CPU s':>8} {'speed-up':>8} {'same bits':>9}")
    for formulation in ("paper", "omang"):
        finals = {}
        walls = {}
        for count in (1, numba.config.NUMBA_NUM_THREADS):
            cpu = time.process_time()
            result, _ = run("sedov", 2, n, "block", f"sph.formulation={formulation}", f"engine.threads={count}")
            cpu = time.process_time() - cpu
            finals[count] = result.final
            walls[count] = result.wall_time
            same = ""
            if count > 1:
                same = str(all(np.array_equal(getattr(finals[1], k), getattr(result.final, k))
                               for k in ("r", "u", "e", "rho", "h")))
            print(f"{formulation:<12} {n:>6} {count:>7} {result.wall_time:>8.2f} {cpu:>8.2f} "
                  f"{walls[1] / result.wall_time:>7.2f}x {same:>9}", flush=True)


if __name__ == "__main__":
    main()
