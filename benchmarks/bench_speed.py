"""Speed of the SPH engine and of each of its optimisations, measured in the same run.

    python benchmarks/bench_speed.py [--sizes 1000 10000 100000 1000000] [--repeat 3] [--against COMMIT]

The paper's planar scheme on Woodward-Colella (cubic kernel, summation
density, leapfrog: one rate evaluation per step, XSPH), from the initial
state, for a fixed number of steps per size.  Every measurement runs in a
fresh process (so its peak memory is its own) after one warm-up step, and
the best of ``--repeat`` is kept.  The engines, each adding one optimisation:

- plain:    SPHScheme.rates and the Leapfrog integrator (numpy + numba pair loops)
- fused:    one compiled call per step on preallocated arrays, gather loops
- +SIMD:    the pair loops offset-major, vectorised (the default serial path)
- +threads: the same on all cores (prange over blocks; identical results)

Columns: N, engine, steps, wall s, CPU s, particle-steps/s (by wall time),
microseconds per particle-step (CPU), peak memory of the process, its growth
per particle over a 1000-particle run of the same engine, and the speed-up
over the plain path (wall).  Then the fixed cost of a step (N = 250).

With ``--against COMMIT`` every measurement also runs on that commit (its
sources exported beside this tree), the two alternating so that both see the
same machine; each row is then printed for both, with this tree's rate over
the other's.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

from trees import ROOT, environment, export

ENGINES = {
    "plain": {"path": "plain", "threads": 1, "vector": True},
    "fused": {"path": "fused", "threads": 1, "vector": False},
    "+SIMD": {"path": "fused", "threads": 1, "vector": True},
    "+threads": {"path": "fused", "threads": 0, "vector": True},
}

MEASURE = r"""
import json, resource, sys, time
import numba
import sph1d
spec = json.loads(sys.argv[1])
n, steps, engine = spec["n"], spec["steps"], spec["engine"]
threads = engine["threads"] or numba.config.NUMBA_NUM_THREADS
overrides = ["problem.compare=none", f"engine.path={engine['path']}", f"engine.threads={threads}",
             "sph.formulation=paper", "time.stepping=global"]
config = sph1d.load_config("blast", n=n, overrides=overrides)
simulation = sph1d.Simulation(config)
stepper = simulation.stepper
if engine["path"] == "fused" and not engine["vector"]:
    # a stepper built for the gather loops: its compiled step binds the choice when it is made
    # (sph.variants), so changing the record of a built one changes nothing
    try:
        stepper = type(stepper)(simulation.scheme, n, threads=threads, vector=False)
    except TypeError:  # before the engine rebuild: no such constructor, the flag read at each step
        stepper.vector = False
state, rates = simulation.state, simulation.rates
courant, force = config.time.courant, config.time.force_factor
def limit(state, rates):
    try:
        return stepper.time_step(state, rates, courant, force)  # before the engine rebuild
    except TypeError:
        return stepper.time_step(state, rates)
def advance(state, rates, count):
    for _ in range(count):
        dt = limit(state, rates).dt
        state, rates, *_ = stepper.step(state, rates, dt)
    return state, rates
state, rates = advance(state, rates, 1)  # warm-up (compiled functions loaded)
wall, cpu = time.perf_counter(), time.process_time()
state, rates = advance(state, rates, steps)
wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
print(json.dumps({"wall": wall, "cpu": cpu, "peak_kb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                  "threads": stepper.threads}))
"""


def measure(n: int, steps: int, engine: str, repeat: int, trees: dict) -> dict:
    """The best of ``repeat`` runs on each tree (label -> environment), the trees alternating."""
    spec = json.dumps({"n": n, "steps": steps, "engine": ENGINES[engine]})
    best = {}
    for _ in range(repeat):
        for label, env in trees.items():
            out = subprocess.run([sys.executable, "-c", MEASURE, spec], env=env, capture_output=True, text=True)
            if out.returncode:
                raise RuntimeError(f"measurement {spec} on {label} failed:\n{out.stderr}")
            row = json.loads(out.stdout.strip().splitlines()[-1])
            if label not in best or row["wall"] < best[label]["wall"]:
                best[label] = row
    return best


def steps_for(n: int, engine: str) -> int:
    """About 2e7 particle-steps for the compiled paths, 4e6 for the plain one; 20 to 2000 steps."""
    budget = 4e6 if engine == "plain" else 2e7
    return int(min(2000, max(20, budget // n)))


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000, 1000000])
    parser.add_argument("--engines", nargs="+", default=list(ENGINES), choices=list(ENGINES))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--against", help="also measure this commit, alternating with this tree")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="sph1d-bench-") as tmp:
        scratch = Path(tmp)
        trees = {"this tree": environment(ROOT, scratch, "this")}
        if args.against:
            trees[args.against] = environment(export(args.against, scratch / "other"), scratch, "other")
        table(args, trees)


def table(args, trees: dict) -> None:
    print(f"# Woodward-Colella, paper's planar scheme; {machine()}")
    base = {engine: measure(1000, 20, engine, 1, trees) for engine in args.engines}
    header = (f"{'N':>8} {'engine':<9} {'steps':>6} {'wall s':>8} {'CPU s':>8} {'p-steps/s':>10} {'us/p-step':>9} "
              f"{'peak MB':>8} {'B/particle':>10} {'speed-up':>8}")
    print(header + ("  tree" if len(trees) > 1 else ""))
    for n in args.sizes:
        plain_rate = {}
        for engine in args.engines:
            steps = steps_for(n, engine)
            rows = measure(n, steps, engine, args.repeat, trees)
            for label, row in rows.items():
                rate = n * steps / row["wall"]
                if engine == "plain":
                    plain_rate[label] = rate
                growth = (max(0.0, (row["peak_kb"] - base[engine][label]["peak_kb"]) * 1024.0 / max(n - 1000, 1))
                          if n > 1000 else float("nan"))
                speedup = f"{rate / plain_rate[label]:7.1f}x" if label in plain_rate else "       -"
                name = engine if engine != "+threads" else f"+{row['threads']} thr"
                versus = ""
                if len(trees) > 1:
                    first = next(iter(rows.values()))
                    versus = f"  {label}" + (f" ({rate / (n * steps / first['wall']):.3f} of this tree)"
                                              if row is not first else "")
                print(f"{n:>8} {name:<9} {steps:>6} {row['wall']:>8.3f} {row['cpu']:>8.3f} {rate:>10.3e} "
                      f"{1e6 * row['cpu'] / (n * steps):>9.4f} {row['peak_kb'] / 1024:>8.0f} {growth:>10.0f} "
                      f"{speedup}{versus}", flush=True)
    print()
    print("# the fixed cost of a step: N = 250, 2000 steps")
    print(f"{'engine':<9} {'us/step':>8} {'us/step above 250 x (us/p-step at N = 10^4)':>45}" +
          ("  tree" if len(trees) > 1 else ""))
    for engine in args.engines:
        if engine == "+threads":
            continue
        small = measure(250, 2000, engine, args.repeat, trees)
        large = measure(10000, steps_for(10000, engine), engine, 1, trees)
        for label in trees:
            per_particle = large[label]["cpu"] / (10000 * steps_for(10000, engine))
            per_step = small[label]["cpu"] / 2000
            tag = f"  {label}" if len(trees) > 1 else ""
            print(f"{engine:<9} {1e6 * per_step:>8.1f} {1e6 * (per_step - 250 * per_particle):>45.1f}{tag}", flush=True)


if __name__ == "__main__":
    main()
