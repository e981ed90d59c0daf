"""Speed and accuracy of the grid solvers of sph1d.reference on the Woodward-Colella blast waves.

    python benchmarks/bench_reference.py speed [--cells 8192] [--repeat 3]
    python benchmarks/bench_reference.py table [--reference-scheme lagrange2] [--reference-cells 32768]
    python benchmarks/bench_reference.py reference [--cells 16384 32768]
    python benchmarks/bench_reference.py resolution [--cells 4096 ... 65536] [--sph-error 3.1e-3] [--problem blast --nu 0]

``speed``: cell-updates per second (cells x time steps / wall time; a step is
one full time step, however many stages it has) of each scheme, best of
``--repeat`` runs after a warm-up run that compiles the kernels.  The numba
kernels are single-threaded.  The targets are half the figures of a widely
used C++ grid code on one core of the development machine: 1.9e7 (first
order), 9.1e6 (second order, PLM, two-stage), 4.0e6 (PPM, two-stage).

``table``: L1 density error (length measure) of every scheme at
N = 250 * 2^(k-1), k = 1..6, against the finest run of the reference scheme
(computed once, stored in the reference cache) and the observed orders
log2(e_k / e_{k+1}).  The L1 norm of the reference density is its mass, 1, so
the errors are also the relative errors of the paper's figure 2.

``reference``: the wall time of the reference that ``sph1d converge blast`` and
``sph1d paper`` compare with (lagrange2, HLLC, Woodward-Colella to t = 0.038),
computed afresh at each number of cells after a small compiling run; works on
older trees too (it only calls ``solve``), for a before/after table.

``resolution``: the own error of that reference.  Each resolution is computed
once through the comparison of ``sph1d converge blast`` (so it lands in, or
comes from, the reference cache under the same key), then the L1(rho) distance
d(N) = ||rho_N - rho_2N|| of successive resolutions, their observed order
p = log2(d(N) / d(2N)), the distance to the finest run, and the Richardson
estimate of the error against the converged solution, e(N) = d(N) / (1 - 2^-p)
(the geometric sum of the distances still to come, with the last measured p).
A reference is fine enough when e(N) is below a tenth of ``--sph-error`` (the
SPH error it judges: L1(rho) of the paper study's finest run, N = 8000).
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from sph1d.reference import SCHEMES, Region, l1_distance, solve
from sph1d.reference.cache import cached

WOODWARD_COLELLA = [Region(0.1, 1.0, 0.0, 1000.0), Region(0.9, 1.0, 0.0, 0.01), Region(1.0, 1.0, 0.0, 100.0)]
TARGETS = {"godunov": 0.5 * 1.9e7, "muscl": 0.5 * 9.1e6, "ppm": 0.5 * 4.0e6}
TABLE_CELLS = [250 * 2**k for k in range(6)]


def woodward_colella(scheme: str, n: int, riemann: str | None = None):
    return solve(scheme, geometry="planar", r_min=0.0, r_max=1.0, n_cells=n, initial=WOODWARD_COLELLA,
                 gamma=1.4, left="wall", right="wall", t_end=0.038, riemann=riemann)


def variants():
    """Every scheme with its default Riemann solver, and the Lagrangian ones with the other one too."""
    for name, scheme in SCHEMES.items():
        yield name, None
        if scheme.frame == "lagrangian":
            yield name, "hllc" if scheme.default_riemann == "exact" else "exact"


def speed(cells: int, repeat: int) -> None:
    print(f"Woodward-Colella, {cells} cells, t = 0.038; best of {repeat} after a warm-up run")
    print(f"{'scheme':10s} {'riemann':8s} {'steps':>7s} {'time/s':>8s} {'cell-updates/s':>15s} {'target':>9s}")
    for name, riemann in variants():
        woodward_colella(name, 64, riemann)  # compile
        best = math.inf
        steps = 0
        for _ in range(repeat):
            start = time.perf_counter()
            steps = woodward_colella(name, cells, riemann).steps
            best = min(best, time.perf_counter() - start)
        rate = cells * steps / best
        target = TARGETS.get(name)
        verdict = "" if target is None else ("meets" if rate >= target else "BELOW")
        target_text = f"{target:9.2e}" if target else f"{'-':>9s}"
        solver = riemann or SCHEMES[name].default_riemann
        print(f"{name:10s} {solver:8s} {steps:7d} {best:8.2f} {rate:15.3e} {target_text}  {verdict}")


def table(reference_scheme: str, reference_cells: int) -> None:
    key = {"problem": "woodward-colella", "scheme": reference_scheme, "n_cells": reference_cells}
    start = time.perf_counter()
    reference = cached(key, lambda: woodward_colella(reference_scheme, reference_cells))
    print(f"reference: {reference_scheme}, {reference_cells} cells ({reference.steps} steps; "
          f"{time.perf_counter() - start:.0f} s to compute or load)")
    norm = float(np.sum(np.abs(reference.density) * np.diff(reference.edges)))
    print(f"L1 norm of the reference density: {norm:.6f}")
    header = " ".join(f"{n:>9d}" for n in TABLE_CELLS)
    print(f"{'L1 error':18s} {header}")
    for name in SCHEMES:
        errors = [l1_distance(woodward_colella(name, n), reference) for n in TABLE_CELLS]
        orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
        print(f"{name:18s} " + " ".join(f"{e:9.3e}" for e in errors))
        print(f"{'  order':18s} {'':9s} " + " ".join(f"{a:9.2f}" for a in orders))


def reference_speed(cells: list[int]) -> None:
    print("Woodward-Colella reference (lagrange2, HLLC, t = 0.038), computed afresh; after a 64-cell compiling run")
    print(f"{'cells':>7s} {'steps':>7s} {'time/s':>8s} {'cell-updates/s':>15s}")
    woodward_colella("lagrange2", 64, "hllc")
    for n in cells:
        start = time.perf_counter()
        steps = woodward_colella("lagrange2", n, "hllc").steps
        seconds = time.perf_counter() - start
        print(f"{n:7d} {steps:7d} {seconds:8.2f} {n * steps / seconds:15.3e}", flush=True)


def resolution(cells: list[int], sph_error: float, problem: str, nu: int | None) -> None:
    from sph1d import load_config
    from sph1d.engine.simulation import Simulation
    from sph1d.verify.comparison import ReferenceComparison

    config = load_config(problem, nu=nu)
    simulation = Simulation(config)
    bounds = (simulation.scheme.left, simulation.scheme.right)
    solutions = []
    print(f"the reference of `sph1d converge {problem}` ({config.name}, lagrange2, HLLC), t = {config.time.t_end:g}")
    for n in sorted(cells):
        start = time.perf_counter()
        solution = ReferenceComparison(config, bounds, simulation.eos, n).solution([config.time.t_end])
        print(f"  {n:6d} cells: {solution.steps} steps, {time.perf_counter() - start:.1f} s to compute or load", flush=True)
        solutions.append((n, solution))
    finest_n, finest = solutions[-1]
    bar = 0.1 * sph_error
    print(f"SPH error judged: {sph_error:.3g}; a tenth of it: {bar:.3g}")
    print(f"{'cells':>7s} {'d(N)=|N-2N|':>12s} {'order p':>8s} {'|N-finest|':>11s} {'e(N) est.':>10s}  fine enough")
    distances = [l1_distance(a, b) for (_, a), (_, b) in zip(solutions[:-1], solutions[1:])]
    orders = [math.log2(a / b) for a, b in zip(distances[:-1], distances[1:])]
    for k, (n, solution) in enumerate(solutions[:-1]):
        p = orders[min(k, len(orders) - 1)] if orders else 1.0
        estimate = distances[k] / (1.0 - 2.0 ** -p) if p > 0 else math.inf
        order_text = f"{orders[k]:8.2f}" if k < len(orders) else f"{'-':>8s}"
        print(f"{n:7d} {distances[k]:12.3e} {order_text} {l1_distance(solution, finest):11.3e} {estimate:10.3e}  "
              f"{'yes' if estimate < bar else 'no'}")
    print(f"{finest_n:7d} (finest)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("speed", help="cell-updates per second of every scheme")
    p.add_argument("--cells", type=int, default=8192)
    p.add_argument("--repeat", type=int, default=3)
    p = sub.add_parser("table", help="Woodward-Colella L1 error table against a fine reference run")
    p.add_argument("--reference-scheme", default="lagrange2", choices=list(SCHEMES))
    p.add_argument("--reference-cells", type=int, default=32768)
    p = sub.add_parser("reference", help="wall time of the Woodward-Colella reference, computed afresh")
    p.add_argument("--cells", type=int, nargs="+", default=[16384, 32768])
    p = sub.add_parser("resolution", help="own error of the Woodward-Colella reference at each resolution")
    p.add_argument("--cells", type=int, nargs="+", default=[4096, 8192, 16384, 32768, 65536])
    p.add_argument("--sph-error", type=float, default=3.1e-3,
                   help="L1(rho) of the SPH run it judges (N = 8000 in the paper's study)")
    p.add_argument("--problem", default="blast", help="a problem compared with the grid reference")
    p.add_argument("--nu", type=int, default=None)
    args = parser.parse_args()
    if args.command == "speed":
        speed(args.cells, args.repeat)
    elif args.command == "reference":
        reference_speed(args.cells)
    elif args.command == "resolution":
        resolution(args.cells, args.sph_error, args.problem, args.nu)
    else:
        table(args.reference_scheme, args.reference_cells)


if __name__ == "__main__":
    main()
