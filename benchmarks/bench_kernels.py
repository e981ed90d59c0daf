"""What the sphere's averaged kernel costs: per call, per pair of the rates loop, and per step of the Omang
formulation in a sphere.

    python benchmarks/bench_kernels.py [--sizes 4000 10000 20000] [--repeat 3] [--against COMMIT] [--scratch DIR]

Three tables, each measurement in a fresh process (one thread, after a
warm-up that compiles), the best of ``--repeat``:

- the kernels alone: the shell's (``shell_kernel``, inlined) and the
  ring's (``averaged_kernel``, a call), value and both derivatives, in a
  compiled loop over pairs at |r - r'| < 2h, r < 6h; nanoseconds per pair;
- the offset-major pair loops alone (sph.tiles), over 4000 particles of a
  converging flow, called from compiled code as the steps call them: the
  rates of the sphere's averaged pairs (cubic; one offset, with and
  without XSPH; in trees that keep the kernels from the density, read from
  there), the density of the averaged pairs (every offset, the kernels
  evaluated where the tree evaluates them), and the classical pairs,
  planar and spherical, for scale; nanoseconds per pair (a loop that falls
  out of its SIMD code shows here, about 3x slower: docs/speed.md §3);
- a step: Noh's implosion and Sedov's blast in the sphere, the Omang
  formulation (averaged-kernel pairs everywhere), fused global steps, one
  thread, for the cubic spline (the vectorised tile loops) and Wendland C4
  (the gather loops); steps per second and microseconds per step.

With ``--against COMMIT`` every measurement also runs on that commit (its
sources exported beside this tree), the two alternating so that both see
the same machine; each row then gives this tree's speed over the other's.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

from trees import ROOT, environment, export

KERNEL = r"""
import json, sys, time
import numpy as np
from numba import njit
from sph1d.names import KERNELS
from sph1d.sph.averaged import averaged_kernel, shell_kernel
spec = json.loads(sys.argv[1])
@njit(cache=False, error_model="numpy")
def shell(kind, r, rp, h, out):
    for i in range(r.size):
        k, k_r, k_rp = shell_kernel(kind, r[i], rp[i], h)
        out[i] = k + k_r + k_rp
@njit(cache=False, error_model="numpy")
def ring(kind, r, rp, h, out):
    for i in range(r.size):
        k, k_r, k_rp = averaged_kernel(1, kind, r[i], rp[i], h)
        out[i] = k + k_r + k_rp
loop = shell if spec["nu"] == 2 else ring
rng = np.random.default_rng(1)
n = 200000
r = rng.uniform(0.0, 6.0, n)
rp = np.abs(r + rng.uniform(-2.0, 2.0, n))
out = np.empty(n)
result = {}
for name in KERNELS:
    kind = KERNELS.code(name)
    loop(kind, r[:10], rp[:10], 1.0, out)
    best = float("inf")
    for _ in range(10):
        start = time.perf_counter()
        loop(kind, r, rp, 1.0, out)
        best = min(best, time.perf_counter() - start)
    result[name] = 1e9 * best / n
print(json.dumps(result))
"""

PAIRS = r"""
import inspect, json, sys, time
import numpy as np
from numba import njit
import sph1d
from sph1d.sph import layout, neighbours, tiles, variants
from sph1d.sph.averaged import shell_kernel
from sph1d.sph.kernels import CUBIC
def scheme(problem):
    config = sph1d.load_config(problem, n=200, overrides=["problem.compare=none", "engine.threads=1"])
    return layout.Scheme(*sph1d.Simulation(config).scheme.record)
sphere, planar = scheme("sedov"), scheme("sod")
classical_planar = variants.specialised(tiles._classical_offset, variants.loop_constants(planar))
classical_sphere = variants.specialised(tiles._classical_offset, variants.loop_constants(sphere))
# trees from 2026-12-18 on keep the sphere's kernels from the density to the rates (K, row k: the pairs (i, i + k))
KEPT = "K" in inspect.signature(tiles._averaged_offset.py_func).parameters
# and from 2026-12-18 on the averaged pairs read a loop constant (the viscosity switch): the run's copy
averaged_offset = (variants.specialised(tiles._averaged_offset, variants.loop_constants(sphere))
                   if variants.reads(tiles._averaged_offset) else tiles._averaged_offset)
if KEPT:
    @njit(error_model="numpy")
    def shell(X, Q, K, spans, lo, hi, P):
        averaged_offset(X, Q, K, 0, lo, hi, 1, P, False, False)
    @njit(error_model="numpy")
    def shell_xsph(X, Q, K, spans, lo, hi, P):
        averaged_offset(X, Q, K, 0, lo, hi, 1, P, False, True)
    @njit(error_model="numpy")
    def density(X, rho, K, spans, lo, hi, P):
        tiles._averaged_density_tile(X, rho, K, spans, 0, lo, hi, 4)
else:
    @njit(error_model="numpy")
    def shell(X, Q, K, spans, lo, hi, P):
        tiles._averaged_offset(X, Q, 0, lo, hi, 1, P, False, False)
    @njit(error_model="numpy")
    def shell_xsph(X, Q, K, spans, lo, hi, P):
        tiles._averaged_offset(X, Q, 0, lo, hi, 1, P, False, True)
    @njit(error_model="numpy")
    def density(X, rho, K, spans, lo, hi, P):
        tiles._averaged_density_tile(X, rho, spans, 0, lo, hi, 4)
@njit(error_model="numpy")
def classical_0(X, Q, K, spans, lo, hi, P):
    classical_planar(X, Q, 0, lo, hi, 1, P, 0, True)
@njit(error_model="numpy")
def classical_2(X, Q, K, spans, lo, hi, P):
    classical_sphere(X, Q, 0, lo, hi, 1, P, 2, False)
@njit(error_model="numpy")
def keep(X, K, lo, hi):  # the kernels of the pairs (i, i + 1), in row 1 as the densities keep them
    for i in range(lo, hi):
        K[0, 1, i], K[1, 1, i], K[2, 1, i] = shell_kernel(
            CUBIC, X[layout.XR, i], X[layout.XR, i + 1], 0.5 * (X[layout.XH, i] + X[layout.XH, i + 1]))
n = 4000
r = np.linspace(0.1, 1.0, n + 64)
X = np.zeros((layout.NX, r.size))
X[layout.XR], X[layout.XH], X[layout.XU] = r, 2.0 * (r[1] - r[0]), -0.1 * r
X[layout.XC], X[layout.XRHO], X[layout.XP], X[layout.XA], X[layout.XE] = 1.0, 1.0, 1.0 + r, 1.0 + r, 1.0
X[layout.XM], X[layout.XMU], X[layout.XRNU] = 1e-4, 1e-4, r * r
X[layout.XW] = X[layout.XRNU] * X[layout.XU]
Q = np.zeros((len(layout.RATE_ROWS), r.size))
K = tiles.kept_kernels(r.size, True) if KEPT else np.zeros((3, 1, 0))
if KEPT:
    keep(X, K, 10, 10 + n)
reach = np.zeros(r.size, dtype=np.int64)
neighbours.own_reach(X, reach, 0, r.size, 0, r.size, r.size)
spans = np.zeros((2, 9), dtype=np.int64)
neighbours.spans(X, reach, 10, 10 + n, 4, r.size, spans)
pairs_per_particle = sum(int(spans[1, k] - spans[0, k]) for k in range(9)) / n
result = {}
for name, loop, P, per in (("shell", shell, sphere, 1.0), ("shell + xsph", shell_xsph, sphere, 1.0),
                           ("shell density, all offsets", density, sphere, pairs_per_particle),
                           ("classical planar + xsph", classical_0, planar, 1.0),
                           ("classical sphere", classical_2, sphere, 1.0)):
    out = Q[0] if loop is density else Q
    loop(X, out, K, spans, 10, 10 + n, P)
    best = float("inf")
    for _ in range(20):
        start = time.perf_counter()
        loop(X, out, K, spans, 10, 10 + n, P)
        best = min(best, time.perf_counter() - start)
    result[name] = 1e9 * best / (n * per)
print(json.dumps(result))
"""

STEP = r"""
import json, sys, time
import sph1d
spec = json.loads(sys.argv[1])
overrides = ["problem.compare=none", "engine.threads=1", "engine.path=fused", "time.stepping=global",
             "sph.formulation=omang", f"sph.kernel={spec['kernel']}"]
config = sph1d.load_config(spec["problem"], nu=2, n=spec["n"], overrides=overrides)
simulation = sph1d.Simulation(config)
stepper = simulation.stepper
state, rates = simulation.state, simulation.rates
def advance(state, rates, count):
    for _ in range(count):
        dt = stepper.time_step(state, rates).dt
        state, rates, *_ = stepper.step(state, rates, dt)
    return state, rates
state, rates = advance(state, rates, 2)  # warm-up (compiled functions loaded)
wall = time.perf_counter()
state, rates = advance(state, rates, spec["steps"])
print(json.dumps({"us": 1e6 * (time.perf_counter() - wall) / spec["steps"]}))
"""


def measure(code: str, spec: dict, repeat: int, trees: dict) -> dict:
    """label -> {field: its least value} over ``repeat`` runs on each tree (label -> environment), the trees
    alternating."""
    best = {}
    for _ in range(repeat):
        for label, env in trees.items():
            out = subprocess.run([sys.executable, "-c", code, json.dumps(spec)], env=env, capture_output=True, text=True)
            if out.returncode:
                raise RuntimeError(f"measurement {spec} on {label} failed:\n{out.stderr}")
            row = json.loads(out.stdout.strip().splitlines()[-1])
            best[label] = {key: min(value, best.get(label, row)[key]) for key, value in row.items()}
    return best


def versus(rows: dict, label: str) -> str:
    """'' for one tree; else the label and, on the other tree's row, how many times faster this tree is."""
    if len(rows) == 1:
        return ""
    first = next(iter(rows))
    return f"  {label}" + ("" if label == first else f" (this tree {rows[label] / rows[first]:.2f}x faster)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[4000, 10000, 20000])
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--against", help="also measure this commit, alternating with this tree")
    parser.add_argument("--scratch", help="keep the other commit's sources and both numba caches in this directory "
                                          "(default: a temporary one), so that a second run compiles nothing")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="sph1d-bench-") as tmp:
        scratch = Path(args.scratch or tmp)
        trees = {"this tree": environment(ROOT, scratch, "this")}
        if args.against:
            other = scratch / "other"
            trees[args.against] = environment(other if (other / "src").is_dir() else export(args.against, other),
                                              scratch, "other")
        print(f"{'average':<7} {'kernel':<12} {'ns/pair':>8}" + ("  tree" if len(trees) > 1 else ""))
        for nu, average in ((2, "shell"), (1, "ring")):
            rows = measure(KERNEL, {"nu": nu}, args.repeat, trees)
            for kernel in next(iter(rows.values())):
                times = {label: row[kernel] for label, row in rows.items()}
                for label, ns in times.items():
                    print(f"{average:<7} {kernel:<12} {ns:>8.1f}{versus(times, label)}", flush=True)
        print()
        print(f"{'pair loop':<28} {'ns/pair':>8}" + ("  tree" if len(trees) > 1 else ""))
        rows = measure(PAIRS, {}, args.repeat, trees)
        for loop in next(iter(rows.values())):
            times = {label: row[loop] for label, row in rows.items()}
            for label, ns in times.items():
                print(f"{loop:<28} {ns:>8.1f}{versus(times, label)}", flush=True)
        print()
        print(f"{'problem':<7} {'kernel':<12} {'N':>6} {'steps':>5} {'steps/s':>8} {'us/step':>8}"
              + ("  tree" if len(trees) > 1 else ""))
        for problem in ("noh", "sedov"):
            for kernel in ("cubic", "wendland_c4"):
                for n in args.sizes:
                    spec = {"problem": problem, "kernel": kernel, "n": n, "steps": args.steps}
                    times = {label: row["us"] for label, row in measure(STEP, spec, args.repeat, trees).items()}
                    for label, us in times.items():
                        print(f"{problem:<7} {kernel:<12} {n:>6} {args.steps:>5} {1e6 / us:>8.1f} {us:>8.0f}"
                              f"{versus(times, label)}", flush=True)


if __name__ == "__main__":
    main()
