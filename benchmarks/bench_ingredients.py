"""What each ingredient beyond the paper costs per step: the radial viscosity, the conductivity, the
compatible energy update, the viscosity switch of each kind (each on top of the classic scheme), and the best scheme, on
the fused global steps.

    python benchmarks/bench_ingredients.py [--n 4000] [--repeat 3]

Runs (each in this process, after one warm-up run that compiles): Noh's
implosion in the sphere (averaged-kernel pairs) and Sod's tube in the plane
(classical pairs), N particles, 200 steps each (``time.t_end`` large, the run
stopped by a step count is not available, so t_end is chosen for about 200
steps).  Columns: case, ingredient, steps, microseconds per step (the best
of ``--repeat`` runs), the ratio to the classic scheme, and the relative
energy imbalance of the run.
"""

from __future__ import annotations

import argparse
import time

import sph1d

INGREDIENTS = {  # each on top of the classic scheme
    "classic": ["sph.scheme=classic"],
    "radial viscosity": ["sph.scheme=classic", "sph.viscosity=radial"],
    "conductivity 1": ["sph.scheme=classic", "sph.conductivity=1.0"],
    "compatible energy": ["sph.scheme=classic", "sph.energy=compatible"],
    "viscosity switch": ["sph.scheme=classic", "sph.switch_floor=0.1"],
    "switch, Cullen-Dehnen": ["sph.scheme=classic", "sph.switch_floor=0.1", "sph.switch=cullen_dehnen"],
    "scheme best": ["sph.scheme=best"],
}
CASES = {  # problem, nu, end time for about 200 steps at N = 4000 (scaled by 4000 / N)
    "noh sphere": ("noh", 2, 0.012),
    "sod plane": ("sod", 0, 0.012),
}


def per_step(problem, nu, n, t_end, overrides, repeat):
    best = None
    for _ in range(repeat):
        config = sph1d.load_config(problem, nu=nu, n=n, t_end=t_end,
                                   overrides=["problem.compare=none", "engine.threads=1", *overrides])
        start = time.perf_counter()
        result = sph1d.run(config)
        wall = time.perf_counter() - start
        if best is None or wall < best[0]:
            best = (wall, result.steps, result.balance.energy_imbalance)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=4000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"{'case':<12} {'ingredient':<22} {'steps':>6} {'us/step':>9} {'ratio':>6} {'energy':>10}")
    for case, (problem, nu, t_end) in CASES.items():
        t_end *= 4000 / args.n
        base = None
        for name, overrides in INGREDIENTS.items():
            per_step(problem, nu, min(args.n, 200), t_end, overrides, 1)  # compile
            wall, steps, energy = per_step(problem, nu, args.n, t_end, overrides, args.repeat)
            us = 1e6 * wall / steps
            base = base or us
            print(f"{case:<12} {name:<22} {steps:>6} {us:>9.1f} {us / base:>6.2f} {energy:>+10.1e}", flush=True)


if __name__ == "__main__":
    main()
