"""Compile the variants of the loops that the default test run uses, before its workers start.

Each variant of the compiled loops (:mod:`sph1d.sph.variants`: a geometry,
kernel, formulation and energy update, serial or threaded, global or block
steps) takes 20 s to 2 minutes to compile on a 2 GHz core, and two test
workers that reach one at the same time both compile it.  For a whole run
on several workers, ``tests/conftest.py`` therefore has them compiled
first, by as many processes as the session has workers, each taking the
next family below when it is free (a family shares its pair terms, so it
stays in one process), into the session's numba cache, which the workers
then read.  A variant missing here is compiled by the first test that
needs it: this list costs time when it is out of date, never correctness.

    python tests/warm_loops.py PROCESSES
"""

from __future__ import annotations

import multiprocessing
import sys
import time

FAST = ["particles.n=40", "time.t_end=0.001", "problem.reference_cells=64"]
PLAIN, BLOCK, THREADS, COMPATIBLE = "engine.path=plain", "time.stepping=block", "engine.threads=2", "sph.energy=compatible"
PAPER, OMANG = "sph.formulation=paper", "sph.formulation=omang"

#: family: its runs as (problem, nu, overrides); handed out in this order, so that the sphere's pair terms
#: (in its first family) are compiled before its other families need them, and so that on two processes the
#: two longest families (the sphere and the cylinder) start at once
FAMILIES = {
    "sphere": [("sod", 2, [OMANG]), ("sod", 2, [OMANG, COMPATIBLE])],
    "cylinder": [("sod", 1, [OMANG]), ("sod", 1, [PAPER]), ("sod", 1, [PAPER, PLAIN])],
    "planar": [("sod", 0, []), ("sod", 0, [COMPATIBLE]), ("sod", 0, [PLAIN]), ("sod", 0, [BLOCK]),
               ("sod", 0, [THREADS])],
    "sphere with the paper's formulation": [("sod", 2, [PAPER]), ("sod", 2, [PAPER, PLAIN])],
    "sphere's block steps": [("sod", 2, [OMANG, BLOCK]), ("sod", 2, [OMANG, BLOCK, THREADS])],
}


def warm(name: str) -> tuple[str, float]:
    """A few steps of each run of family ``name``, compared with its solution: every loop they use compiled.
    Returns the name and the seconds it took."""
    import sph1d

    start = time.perf_counter()
    for problem, nu, overrides in FAMILIES[name]:
        simulation = sph1d.Simulation(sph1d.load_config(problem, nu=nu, overrides=[*overrides, *FAST]))
        simulation.compare(simulation.run().final)
    return name, time.perf_counter() - start


if __name__ == "__main__":
    with multiprocessing.get_context("spawn").Pool(int(sys.argv[1])) as pool:
        for name, seconds in pool.imap_unordered(warm, FAMILIES):
            print(f"  compiled the loops of the {name}: {seconds:.0f} s", flush=True)
