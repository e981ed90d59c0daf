"""Does this tree compute the same numbers as another commit?  Runs both side by side.

    python benchmarks/same_numbers.py --against COMMIT [--cases quick|docs|all] [--keep DIR]

The other commit is exported with ``git archive`` into a temporary
directory; every case runs in a fresh process per tree (each with its own
numba cache), through the public API only (``sph1d.load_config``,
``sph1d.Simulation``), so any two versions of sph1d can be compared.  For
each case the final particles of the two trees are compared field by field:
``same`` if every array is equal bit for bit, else the largest difference
relative to the field's largest magnitude; then the step counts, the energy
imbalance and, where the case is compared with a solution, L1(rho).

Cases: ``quick`` are short runs over the paths, formulations, kernels,
geometries, integrators, boundaries and EOS (a minute); ``docs`` are the runs
behind the numbers of docs/engine.md and docs/speed.md (several minutes).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from trees import ROOT, environment, export
FIELDS = ("r", "u", "e", "rho", "p", "c", "h")

PISTON_SPHERE = [
    "geometry.r_min=1.0", "geometry.r_max=2.0", "boundaries.left=wall", "boundaries.right=piston",
    "boundaries.right_velocity=-0.3", "initial.regions=[{r_max=2.0, density=1.0, pressure=1.0}]",
]
ISOTHERMAL = ["eos.kind=isothermal", "initial.regions=[{r_max=0.5, density=2.0}, {r_max=1.0, density=1.0}]"]
SHORT = [  # (problem, nu, n, overrides): a few dozen steps each
    ("blast", 0, 300, ["time.t_end=0.002"]),
    ("sod", 0, 200, ["sph.kernel=quintic", "time.integrator=euler", "time.t_end=0.02"]),
    ("sod", 0, 200, ["sph.kernel=wendland_c2", "particles.spacing=equal-mass", "time.t_end=0.02"]),
    ("sod", 1, 200, ["sph.formulation=paper", "time.t_end=0.05"]),
    ("sod", 1, 200, ["sph.formulation=omang", "sph.kernel=quintic", "sph.xsph=0.5", "time.t_end=0.05"]),
    ("sod", 2, 200, ["sph.formulation=paper", "sph.axis_factor=2.0", "time.t_end=0.05"]),
    ("sod", 2, 200, ["sph.formulation=omang", "time.integrator=euler", "time.t_end=0.05"]),
    ("sod", 2, 200, ["sph.kernel=wendland_c2", "time.t_end=0.05"]),
    ("sod", 1, 200, ["sph.kernel=wendland_c2", "sph.formulation=paper", "time.t_end=0.05"]),
    ("sedov", 2, 300, ["time.t_end=0.0005", "time.stepping=global"]),
    ("noh", 2, 200, ["time.t_end=0.05"]),
    ("noh", 1, 200, ["time.t_end=0.05"]),
    ("noh", 0, 200, ["time.t_end=0.05"]),
    ("guderley", 2, 200, ["time.t_end=0.1"]),
    ("homothermal", 1, 200, ["time.t_end=-0.35"]),
    ("custom", 2, 100, [*PISTON_SPHERE, "time.t_end=0.05"]),
    ("custom", 2, 100, [*PISTON_SPHERE, "sph.formulation=paper", "time.t_end=0.05"]),
    ("custom", 0, 100, ["boundaries.left=piston", "boundaries.left_velocity=0.5", "boundaries.right=free",
                        "time.t_end=0.05"]),
    ("custom", 1, 100, [*ISOTHERMAL, "time.t_end=0.05"]),
    ("custom", 0, 100, ["eos.kind=stiffened", "eos.gamma=4.4", "eos.p_inf=1.0", "time.t_end=0.02"]),
]
PLAIN_ONLY = [  # options only the plain path has
    ("sod", 0, 200, ["time.integrator=rk2", "time.t_end=0.02"]),
    ("sod", 2, 200, ["time.integrator=rk2", "time.t_end=0.05"]),
    ("sod", 0, 200, ["sph.density=continuity", "time.t_end=0.005"]),
    ("sod", 1, 200, ["sph.smoothing=mass", "sph.formulation=paper", "time.t_end=0.05"]),
    ("custom", 0, 100, ["boundaries.left=periodic", "boundaries.right=periodic",
                        "initial.regions=[{r_max=0.5, density=1.0, velocity=0.3, pressure=1.0},"
                        " {r_max=1.0, density=0.5, velocity=0.3, pressure=1.0}]", "time.t_end=0.05"]),
]
BLOCKS = [
    ("sod", 0, 400, ["time.stepping=block", "time.block_size=64", "time.t_end=0.05"]),
    ("sod", 2, 300, ["time.stepping=block", "time.block_size=64", "time.t_end=0.1"]),
    ("sedov", 2, 4000, ["time.t_end=0.002"]),
    ("sedov", 2, 4000, ["time.t_end=0.002", "sph.formulation=paper"]),
    ("blast", 0, 1000, ["time.t_end=0.005", "time.block_size=64"]),
    ("custom", 2, 300, [*PISTON_SPHERE, "time.stepping=block", "time.block_size=64", "time.t_end=0.05"]),
    ("guderley", 2, 400, ["time.stepping=block", "time.block_size=64", "time.t_end=0.2"]),
]


QUIET = ["problem.compare=none", "time.outputs=[]"]  # short runs: no solution to compare, no snapshots


def quick_cases() -> list[dict]:
    cases = []
    for problem, nu, n, overrides in SHORT:
        for path in ("plain", "fused"):
            cases.append(dict(problem=problem, nu=nu, n=n, overrides=[*overrides, f"engine.path={path}", *QUIET]))
    for problem, nu, n, overrides in PLAIN_ONLY:
        cases.append(dict(problem=problem, nu=nu, n=n, overrides=[*overrides, *QUIET]))
    for problem, nu, n, overrides in BLOCKS:
        for threads in (1, 2):
            cases.append(dict(problem=problem, nu=nu, n=n, overrides=[*overrides, f"engine.threads={threads}", *QUIET]))
    for problem, nu, overrides in (("blast", 0, ["time.t_end=0.001"]), ("sod", 2, ["sph.formulation=paper"]),
                                   ("sod", 2, ["time.t_end=0.02"]), ("custom", 2, [*PISTON_SPHERE, "time.t_end=0.01"])):
        cases.append(dict(problem=problem, nu=nu, n=3000, overrides=[*overrides, "engine.threads=2", "engine.path=fused",
                                                                    *QUIET]))
    return cases


def docs_cases() -> list[dict]:
    """The runs of docs/engine.md section 6, the formulation comparison of the README and docs/speed.md."""
    cases = []
    for n in (200, 400, 800):
        cases.append(dict(problem="sod", nu=0, n=n, overrides=[]))
        cases.append(dict(problem="sod", nu=0, n=n, overrides=["particles.spacing=equal-mass"]))
    for nu in (1, 2):
        for formulation in ("omang", "paper"):
            cases.append(dict(problem="sod", nu=nu, n=None, overrides=[f"sph.formulation={formulation}"]))
    cases.append(dict(problem="blast", nu=0, n=None, overrides=[]))
    cases.append(dict(problem="blast", nu=0, n=None, overrides=["time.stepping=global"]))
    for formulation in ("omang", "paper"):
        cases.append(dict(problem="sedov", nu=2, n=2000, overrides=[f"sph.formulation={formulation}"]))
        cases.append(dict(problem="guderley", nu=2, n=400, overrides=[f"sph.formulation={formulation}", "time.t_end=0.7"]))
        cases.append(dict(problem="noh", nu=2, n=500, overrides=[f"sph.formulation={formulation}"]))
    return cases


WORKER = r"""
import json, sys, time
import numpy as np
import sph1d
cases = json.loads(open(sys.argv[1]).read())
out = {}
for k, case in enumerate(cases):
    config = sph1d.load_config(case["problem"], nu=case["nu"], n=case["n"], overrides=case["overrides"])
    simulation = sph1d.Simulation(config)
    try:
        result = simulation.run()
    except Exception as err:  # a run that fails must fail in both trees
        out[f"{k}/error"] = np.array(str(err))
        continue
    for name in ("r", "u", "e", "rho", "p", "c", "h"):
        out[f"{k}/{name}"] = getattr(result.final, name)
    l1 = np.nan
    if config.problem.compare != "none":
        compared = simulation.compare(result.final)
        l1 = compared[2] if compared else np.nan
    out[f"{k}/numbers"] = np.array([result.steps, result.particle_steps, result.balance.energy_imbalance, l1])
np.savez(sys.argv[2], **out)
"""


def run_tree(tree: Path, cases: list[dict], scratch: Path, label: str) -> dict:
    spec = scratch / f"{label}.json"
    spec.write_text(json.dumps(cases))
    result = scratch / f"{label}.npz"
    subprocess.run([sys.executable, "-c", WORKER, str(spec), str(result)], env=environment(tree, scratch, label),
                   check=True)
    return dict(np.load(result))


def describe(case: dict) -> str:
    n = f" n={case['n']}" if case["n"] else ""
    extra = " ".join(o for o in case["overrides"] if not o.startswith("initial.regions") and o not in QUIET)
    return f"{case['problem']} nu={case['nu']}{n} {extra}"


def compare(cases, ours, theirs) -> bool:
    all_same = True
    print(f"{'#':>3} {'fields':>10} {'steps':>13} {'energy (ours, theirs)':>25} {'L1 (ours, theirs)':>23}  case")
    for k, case in enumerate(cases):
        if f"{k}/error" in ours or f"{k}/error" in theirs:
            same = ours.get(f"{k}/error") == theirs.get(f"{k}/error")
            all_same &= bool(same)
            print(f"{k:>3} {'both fail' if same else 'DIFFER':>10}  {describe(case)}")
            continue
        worst = 0.0
        for name in FIELDS:
            a, b = ours[f"{k}/{name}"], theirs[f"{k}/{name}"]
            if a.shape != b.shape:
                worst = np.inf
                break
            if not np.array_equal(a, b):
                scale = max(np.abs(b).max(), 1e-300)
                worst = max(worst, float(np.abs(a - b).max() / scale))
        steps_a, psteps_a, energy_a, l1_a = ours[f"{k}/numbers"]
        steps_b, psteps_b, energy_b, l1_b = theirs[f"{k}/numbers"]
        fields = "same" if worst == 0.0 else f"{worst:.1e}"
        steps = "same" if steps_a == steps_b else f"{int(steps_a)}/{int(steps_b)}"
        all_same &= worst == 0.0 and steps_a == steps_b
        l1 = "" if np.isnan(l1_a) else f"{l1_a:.6e} {l1_b:.6e}"
        print(f"{k:>3} {fields:>10} {steps:>13} {energy_a:+.5e} {energy_b:+.5e} {l1:>23}  {describe(case)}")
    return all_same


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", required=True, help="the other commit (anything git understands)")
    parser.add_argument("--cases", choices=("quick", "docs", "all"), default="quick")
    parser.add_argument("--keep", type=Path, help="keep the exported tree and the results in this directory")
    args = parser.parse_args()
    cases = {"quick": quick_cases, "docs": docs_cases, "all": lambda: quick_cases() + docs_cases()}[args.cases]()
    with tempfile.TemporaryDirectory(prefix="sph1d-same-") as tmp:
        scratch = args.keep or Path(tmp)
        scratch.mkdir(parents=True, exist_ok=True)
        other = export(args.against, scratch / "other")
        os.environ.setdefault("SPH1D_CACHE_DIR", str(scratch / "references"))  # one reference cache for both
        theirs = run_tree(other, cases, scratch, "theirs")
        ours = run_tree(ROOT, cases, scratch, "ours")
    print(f"# this tree against {args.against}: {len(cases)} cases")
    same = compare(cases, ours, theirs)
    print("# every case the same bit for bit" if same else "# some cases differ")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
