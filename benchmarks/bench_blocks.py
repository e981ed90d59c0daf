"""Block (individual power-of-two) time steps against one global step, on the runs a user waits for.

    python benchmarks/bench_blocks.py [--parts sedov blast threads] [--sedov-n 20000] [--skip-global-sedov]
                                      [--blast 250 500 ...] [--against COMMIT]

1. The paper's point explosion (spherical, 20 000 particles to t = 0.5, the
   paper's formulation), with each stepping.
2. The Woodward-Colella convergence study, N = 250 ... 8000 (the levels run
   one after another here, so the wall times add up; ``sph1d converge``
   runs them side by side on the cores).
3. The block steps on one thread and on all of them (the chunks' densities
   and rates side by side): the point explosion in both formulations, wall
   time, CPU time and whether the final states are the same bit for bit.

Every run is a process of its own, through the public API.  Columns:
problem, N, stepping, steps (substeps of the finest chunk for block steps),
particle updates, wall s (the run itself), relative energy imbalance,
L1(rho) against the exact or reference solution, and for the block rows
the L1 difference of the two final densities, sum m |rho_block - rho_global|
/ sum m rho_global.

With ``--against COMMIT`` every run also runs on that commit (exported
beside this tree), right after this tree's, and its rows follow with the
ratio of the wall times (this tree / the other) and whether the final
particles are the same bit for bit.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numba
import numpy as np

from trees import ROOT, environment, export

RUN = r"""
import json, sys, time
import numpy as np
import sph1d
spec = json.loads(sys.argv[1])
config = sph1d.load_config(spec["problem"], nu=spec["nu"], n=spec["n"], overrides=spec["overrides"])
simulation = sph1d.Simulation(config)
cpu = time.process_time()
result = simulation.run()
cpu = time.process_time() - cpu
compared = simulation.compare(result.final) if config.problem.compare != "none" else None
final = result.final
np.savez(spec["out"], r=final.r, u=final.u, e=final.e, rho=final.rho, h=final.h, m=final.m)
print(json.dumps({"steps": result.steps, "particle_steps": result.particle_steps, "wall": result.wall_time,
                  "cpu": cpu, "energy": result.balance.energy_imbalance,
                  "l1": compared[2] if compared else float("nan"), "threads": simulation.stepper.threads}))
"""


class Runner:
    """Runs one configuration on every tree, each in a process of its own."""

    def __init__(self, trees: dict, scratch: Path):
        self.trees = trees
        self.scratch = scratch
        self.count = 0

    def __call__(self, problem: str, nu: int, n: int, stepping: str, *overrides: str) -> dict:
        rows = {}
        for label, env in self.trees.items():
            self.count += 1
            out = self.scratch / f"run{self.count}.npz"
            spec = json.dumps({"problem": problem, "nu": nu, "n": n, "out": str(out),
                               "overrides": [f"time.stepping={stepping}", *overrides]})
            done = subprocess.run([sys.executable, "-c", RUN, spec], env=env, capture_output=True, text=True)
            if done.returncode:
                raise RuntimeError(f"{problem} n={n} {stepping} {overrides} on {label} failed:\n{done.stderr}")
            row = json.loads(done.stdout.strip().splitlines()[-1])
            row["final"] = dict(np.load(out))
            rows[label] = row
        return rows


def difference(a, b) -> float:
    """sum m |rho_b - rho_a| / sum m rho_a over the particles (the same particles in both runs)."""
    return float(np.sum(a["m"] * np.abs(b["rho"] - a["rho"])) / np.sum(a["m"] * a["rho"]))


def same_bits(a, b) -> bool:
    return all(np.array_equal(a[k], b[k]) for k in ("r", "u", "e", "rho", "h"))


def versus(rows: dict, label: str) -> str:
    """'' for this tree; for the other one: this tree's wall time over its own, and whether the bits agree."""
    first_label = next(iter(rows))
    if label == first_label:
        return ""
    mine, theirs = rows[first_label], rows[label]
    same = "same bits" if same_bits(mine["final"], theirs["final"]) else "DIFFERENT"
    return f"  {label}: this tree takes {mine['wall'] / theirs['wall']:.3f} of its time, {same}"


def row(problem, n, stepping, rows, diffs=None):
    for label, result in rows.items():
        diff = diffs.get(label) if diffs else None
        diff_text = f"{diff:>10.2e}" if diff is not None else f"{'-':>10}"
        print(f"{problem:<8} {n:>6} {stepping:<7} {result['steps']:>8} {result['particle_steps']:>12.4e} "
              f"{result['wall']:>8.2f} {result['energy']:>+10.3e} {result['l1']:>10.4e} {diff_text}"
              f"{versus(rows, label)}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sedov-n", type=int, default=20000)
    parser.add_argument("--skip-global-sedov", action="store_true", help="the global Sedov run takes minutes")
    parser.add_argument("--blast", type=int, nargs="+", default=[250, 500, 1000, 2000, 4000, 8000])
    parser.add_argument("--parts", nargs="+", choices=("sedov", "blast", "threads"), default=["sedov", "blast", "threads"])
    parser.add_argument("--against", help="also run this commit, each run right after this tree's")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="sph1d-blocks-") as tmp:
        scratch = Path(tmp)
        trees = {"this tree": environment(ROOT, scratch, "this")}
        if args.against:
            trees[args.against] = environment(export(args.against, scratch / "other"), scratch, "other")
        run = Runner(trees, scratch)
        run("sod", 0, 100, "block", "time.t_end=0.01")  # compile outside the measurements
        run("sedov", 2, 2000, "block", "time.t_end=0.001", f"engine.threads={numba.config.NUMBA_NUM_THREADS}")
        if "sedov" in args.parts or "blast" in args.parts:
            steppings(args, run)
        if "threads" in args.parts:
            threads(args.sedov_n, run)


def steppings(args, run) -> None:
    print(f"{'problem':<8} {'N':>6} {'stepping':<7} {'steps':>8} {'p-updates':>12} {'wall s':>8} "
          f"{'energy':>10} {'L1(rho)':>10} {'L1 diff':>10}")
    totals = {}
    sedov = ("sedov", 2, args.sedov_n)
    paper = "sph.formulation=paper"
    if "sedov" in args.parts:
        block = run(*sedov, "block", paper)
        if args.skip_global_sedov:
            row("sedov", args.sedov_n, "block", block)
        else:
            glob = run(*sedov, "global", paper)
            row("sedov", args.sedov_n, "global", glob)
            row("sedov", args.sedov_n, "block", block,
                {label: difference(glob[label]["final"], block[label]["final"]) for label in block})
    if "blast" not in args.parts:
        return
    for n in args.blast:
        glob = run("blast", 0, n, "global")
        block = run("blast", 0, n, "block")
        for label in glob:
            totals.setdefault(label, {"global": 0.0, "block": 0.0})
            totals[label]["global"] += glob[label]["wall"]
            totals[label]["block"] += block[label]["wall"]
        row("blast", n, "global", glob)
        row("blast", n, "block", block, {label: difference(glob[label]["final"], block[label]["final"]) for label in block})
    for label, total in totals.items():
        print(f"\nWoodward-Colella study N = {args.blast[0]} ... {args.blast[-1]}, one run after another ({label}): "
              f"global {total['global']:.1f} s, block {total['block']:.1f} s")


def threads(n: int, run) -> None:
    """The point explosion with block steps on 1 and on all threads."""
    print(f"\n{'formulation':<12} {'N':>6} {'threads':>7} {'wall s':>8} {'CPU s':>8} {'speed-up':>8} {'same bits':>9}")
    for formulation in ("paper", "omang"):
        one = run("sedov", 2, n, "block", f"sph.formulation={formulation}", "engine.threads=1")
        every = run("sedov", 2, n, "block", f"sph.formulation={formulation}",
                    f"engine.threads={numba.config.NUMBA_NUM_THREADS}")
        for label in one:
            for count, rows in ((1, one), (numba.config.NUMBA_NUM_THREADS, every)):
                result = rows[label]
                same = str(same_bits(one[label]["final"], result["final"])) if count > 1 else ""
                print(f"{formulation:<12} {n:>6} {count:>7} {result['wall']:>8.2f} {result['cpu']:>8.2f} "
                      f"{one[label]['wall'] / result['wall']:>7.2f}x {same:>9}{versus(rows, label)}", flush=True)


if __name__ == "__main__":
    main()
