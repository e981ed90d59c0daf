"""The Lagrangian schemes give the numbers they gave before their kernels were restructured for speed.

``tests/data/lagrangian_before.npz`` holds the solutions of the cases below computed before
that change (commit d0c45fd, ``python tests/test_reference_lagrangian_before.py write`` on that tree);
the test asks for the same steps and the same fields bit for bit.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

from sph1d.reference import Piston, Region, solve

DATA = Path(__file__).parent / "data" / "lagrangian_before.npz"
WOODWARD_COLELLA = [Region(0.1, 1.0, 0.0, 1000.0), Region(0.9, 1.0, 0.0, 0.01), Region(1.0, 1.0, 0.0, 100.0)]
SOD = [Region(1.0, 1.0, 0.0, 1.0), Region(2.0, 0.125, 0.0, 0.1)]
FIELDS = ("edges", "density", "velocity", "pressure")


def cases():
    """name -> keyword arguments of solve (each runs in well under a second)."""
    wc = dict(geometry="planar", r_min=0.0, r_max=1.0, initial=WOODWARD_COLELLA, gamma=1.4, t_end=0.038)
    return {
        "wc_lagrange2_hllc": dict(scheme="lagrange2", n_cells=300, riemann="hllc", output_times=[0.028], **wc),
        "wc_lagrange2_exact": dict(scheme="lagrange2", n_cells=300, **wc),
        "wc_lagrange1": dict(scheme="lagrange1", n_cells=200, **wc),
        "sod_sphere": dict(scheme="lagrange2", geometry="spherical", r_min=0.0, r_max=2.0, n_cells=200, initial=SOD,
                           gamma=1.4, left="centre", t_end=0.5, riemann="hllc"),
        "sod_cylinder_minmod": dict(scheme="lagrange2", geometry="cylindrical", r_min=0.0, r_max=2.0, n_cells=160,
                                    initial=SOD, gamma=1.4, left="centre", t_end=0.5, limiter="minmod"),
        "noh_sphere": dict(scheme="lagrange2", geometry="spherical", r_min=0.0, r_max=1.0, n_cells=100,
                           initial=[Region(1.0, 1.0, -1.0, 0.0)], gamma=5.0 / 3.0, left="centre",
                           right=Piston(-1.0), t_end=0.6, riemann="hllc"),
        "isothermal_piston": dict(scheme="lagrange2", geometry="planar", r_min=0.0, r_max=1.0, n_cells=120,
                                  initial=[Region(1.0, 1.0, 0.0)], isothermal_sound_speed=lambda t: 0.5 + t,
                                  left=Piston(0.3), t_end=0.5),
    }


def solutions(name):
    """The final solution of a case and its snapshots, as (label, GridSolution) pairs."""
    solution = solve(**cases()[name])
    return [("final", solution)] + [(f"snapshot{k}", s) for k, s in enumerate(solution.snapshots)]


@pytest.mark.parametrize("name", list(cases()))
def test_the_same_numbers_as_before(name):
    with np.load(DATA) as before:
        for label, solution in solutions(name):
            assert solution.steps == int(before[f"{name}/{label}/steps"])
            for field in FIELDS:
                np.testing.assert_array_equal(getattr(solution, field), before[f"{name}/{label}/{field}"],
                                              err_msg=f"{name}, {label}, {field}")


def write() -> None:
    arrays = {}
    for name in cases():
        for label, solution in solutions(name):
            arrays[f"{name}/{label}/steps"] = np.array(solution.steps)
            for field in FIELDS:
                arrays[f"{name}/{label}/{field}"] = getattr(solution, field)
    DATA.parent.mkdir(exist_ok=True)
    np.savez_compressed(DATA, **arrays)
    print(f"wrote {DATA}: {len(arrays)} arrays")


if __name__ == "__main__" and sys.argv[1:] == ["write"]:
    write()
