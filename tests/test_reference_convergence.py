"""Self-convergence where no exact solution exists, and agreement of the Lagrangian and Eulerian grids.

Spherical Sod (r in [0, 2], t = 0.5) and the Woodward-Colella blast waves
(planar, t = 0.038): the L1 distance d_N between the density on N and 2N
cells must fall with N, and the Lagrangian and Eulerian second-order
solutions must approach each other as both are refined.  The distances
measured at the time of writing are in docs/reference.md.
"""

from functools import lru_cache

import numpy as np
import pytest

from sph1d.reference import SCHEMES, Region, l1_distance, solve

SOD = (Region(1.0, 1.0, 0.0, 1.0), Region(2.0, 0.125, 0.0, 0.1))
WOODWARD_COLELLA = (Region(0.1, 1.0, 0.0, 1000.0), Region(0.9, 1.0, 0.0, 0.01), Region(1.0, 1.0, 0.0, 100.0))
# on solutions with contacts and shocks the L1 distance falls at least like N^(-1/2) (first order)
# or N^(-2/3) (second order), the rates at which contacts spread (see test_reference_sod.py)
MIN_RATIO = {1: 2**0.5, 2: 2 ** (2 / 3)}


@lru_cache(maxsize=None)
def spherical_sod(scheme, n):
    return solve(scheme, geometry="spherical", r_min=0.0, r_max=2.0, n_cells=n, initial=list(SOD), gamma=1.4,
                 left="centre", right="wall", t_end=0.5)


@lru_cache(maxsize=None)
def woodward_colella(scheme, n):
    return solve(scheme, geometry="planar", r_min=0.0, r_max=1.0, n_cells=n, initial=list(WOODWARD_COLELLA),
                 gamma=1.4, left="wall", right="wall", t_end=0.038)


def self_distances(run, scheme, resolutions):
    solutions = [run(scheme, n) for n in resolutions]
    return np.array([l1_distance(a, b) for a, b in zip(solutions[:-1], solutions[1:])])


@pytest.mark.parametrize("scheme", SCHEMES)
def test_spherical_sod_self_converges(scheme):
    d = self_distances(spherical_sod, scheme, (100, 200, 400, 800))
    assert np.all(d[1:] / d[:-1] < 1.0 / MIN_RATIO[SCHEMES[scheme].order])


@pytest.mark.parametrize("scheme", SCHEMES)
def test_woodward_colella_self_converges(scheme):
    d = self_distances(woodward_colella, scheme, (200, 400, 800, 1600))
    assert np.all(d[1:] < d[:-1])
    if SCHEMES[scheme].order == 2:  # first-order Godunov is still far from its asymptotic rate here
        assert d[-2] / d[-1] > MIN_RATIO[2]


def agreement(run, resolutions):
    """L1 distances between lagrange2 and each second-order Eulerian scheme at the same resolutions."""
    eulerian = [name for name, s in SCHEMES.items() if s.frame == "eulerian" and s.order == 2]
    return {name: np.array([l1_distance(run("lagrange2", n), run(name, n)) for n in resolutions]) for name in eulerian}


def test_lagrangian_and_eulerian_agree_on_spherical_sod():
    for name, d in agreement(spherical_sod, (200, 400, 800)).items():
        assert np.all(d[1:] / d[:-1] < 1.0 / MIN_RATIO[2]), name
        assert d[-1] < 3e-3, name  # 0.3 % of the L1 norm of the density (1.125)


def test_lagrangian_and_eulerian_agree_on_woodward_colella():
    for name, d in agreement(woodward_colella, (400, 800, 1600)).items():
        assert np.all(d[1:] / d[:-1] < 1.0 / MIN_RATIO[2]), name
        assert d[-1] < 0.04, name  # 4 % of the L1 norm of the density (1)


@pytest.mark.slow
def test_lagrangian_and_eulerian_agree_on_woodward_colella_at_high_resolution():
    for name, d in agreement(woodward_colella, (3200, 6400)).items():
        assert d[1] < d[0] / MIN_RATIO[2], name
        assert d[1] < 0.04 / MIN_RATIO[2] ** 2, name  # the bound at N = 1600, carried to 6400 at the least rate


if __name__ == "__main__":  # print the measured distances quoted in docs/reference.md
    for label, run, ns in (("spherical Sod", spherical_sod, (100, 200, 400, 800)),
                           ("Woodward-Colella", woodward_colella, (200, 400, 800, 1600))):
        print(label, "d_N = |rho_N - rho_2N|_1 for N =", ns[:-1])
        for name in SCHEMES:
            print(f"  {name:10s}", " ".join(f"{x:.3e}" for x in self_distances(run, name, ns)))
        for name, d in agreement(run, ns[1:]).items():
            print(f"  lagrange2 - {name} at N = {ns[1:]}:", " ".join(f"{x:.3e}" for x in d))
