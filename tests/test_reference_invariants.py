"""Invariants of every grid scheme in every geometry: rest, conservation, symmetry, stability at the centre."""

import numpy as np
import pytest

from sph1d.reference import SCHEMES, Region, solve

GEOMETRIES = [0, 1, 2]
EULERIAN = [name for name, s in SCHEMES.items() if s.frame == "eulerian"]


def boundaries(nu, r_min):
    return ("centre" if nu and r_min == 0.0 else "wall"), "wall"


@pytest.mark.parametrize("r_min", [0.0, 0.5])
@pytest.mark.parametrize("nu", GEOMETRIES)
@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("gas", ["ideal", "isothermal"])
def test_uniform_gas_at_rest_stays_at_rest(scheme, nu, r_min, gas):
    left, right = boundaries(nu, r_min)
    keywords = {"gamma": 1.4} if gas == "ideal" else {"isothermal_sound_speed": lambda t: 0.8 + 0.1 * t}
    region = Region(1.0, 1.3, 0.0, 0.7 if gas == "ideal" else None)
    sol = solve(scheme, geometry=nu, r_min=r_min, r_max=1.0, n_cells=40, initial=[region], t_end=2.0,
                left=left, right=right, **keywords)
    assert sol.steps > 50
    if SCHEMES[scheme].frame == "eulerian":  # the rest-preserving source balances bit for bit
        assert np.all(sol.velocity == 0.0)
        assert np.all(sol.density == 1.3)
    else:  # cell masses m = rho V are rounded once; what follows stays at round-off
        assert np.max(np.abs(sol.velocity)) < 1e-13
        assert np.max(np.abs(sol.density / 1.3 - 1.0)) < 1e-13


@pytest.mark.parametrize("nu", GEOMETRIES)
@pytest.mark.parametrize("scheme", SCHEMES)
def test_contact_at_rest_stays_at_rest(scheme, nu):
    """Equal pressures, a density jump on a face: HLLC and the exact solver keep it exactly."""
    left, right = boundaries(nu, 0.0)
    initial = [Region(0.5, 1.0, 0.0, 0.4), Region(1.0, 0.1, 0.0, 0.4)]
    sol = solve(scheme, geometry=nu, r_min=0.0, r_max=1.0, n_cells=40, initial=initial, t_end=2.0,
                left=left, right=right)
    if SCHEMES[scheme].frame == "eulerian":
        assert np.all(sol.velocity == 0.0)
        assert np.all(sol.density == np.where(sol.position < 0.5, 1.0, 0.1))
    else:
        assert np.max(np.abs(sol.velocity)) < 1e-13
        assert np.max(np.abs(sol.pressure / 0.4 - 1.0)) < 1e-13


@pytest.mark.parametrize("r_min", [0.0, 0.3])
@pytest.mark.parametrize("nu", GEOMETRIES)
@pytest.mark.parametrize("scheme", SCHEMES)
def test_mass_and_energy_are_conserved_in_a_closed_domain(scheme, nu, r_min):
    left, right = boundaries(nu, r_min)
    initial = [Region(0.55, 1.0, 0.3, 1.0), Region(1.0, 0.125, -0.2, 0.1)]
    end = solve(scheme, geometry=nu, r_min=r_min, r_max=1.0, n_cells=100, initial=initial, t_end=0.6,
                left=left, right=right, output_times=[0.0])
    start = end.snapshots[0]
    assert end.steps > 50
    assert end.total_mass() == pytest.approx(start.total_mass(), rel=1e-13)
    assert end.total_energy() == pytest.approx(start.total_energy(), rel=1e-12)
    if SCHEMES[scheme].frame == "lagrangian":
        assert np.array_equal(end.mass, start.mass)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_mirrored_problem_gives_the_mirrored_solution(scheme):
    """Planar: the set-up reflected about x = 1/2 gives the reflected solution (boundaries, faces, solvers)."""
    a = [Region(0.3, 1.0, 0.5, 1.0), Region(1.0, 0.125, 0.0, 0.1)]
    b = [Region(0.7, 0.125, 0.0, 0.1), Region(1.0, 1.0, -0.5, 1.0)]
    sa, sb = (solve(scheme, geometry="planar", r_min=0.0, r_max=1.0, n_cells=100, initial=i, t_end=0.4)
              for i in (a, b))
    assert sa.steps == sb.steps
    assert np.allclose(sa.density, sb.density[::-1], rtol=1e-11, atol=0)
    assert np.allclose(sa.velocity, -sb.velocity[::-1], rtol=0, atol=1e-11)
    assert np.allclose(sa.edges, 1.0 - sb.edges[::-1], rtol=0, atol=1e-13)


@pytest.mark.parametrize("nu", [1, 2])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_small_perturbations_decay_at_the_centre(scheme, nu):
    """At the default Courant number a 1e-8 density noise must not grow, however long the run.

    (Single-stage schemes are unstable at the centre if the Courant limit uses
    dr: forward Euler above 0.82 (cylinder) and 0.72 (sphere) of dr/c.)
    """
    noise = np.random.default_rng(1).standard_normal(40)

    def initial(r):
        return 1.0 + 1e-8 * noise[np.clip((r * 40).astype(int), 0, 39)], 0.0 * r, 1.0 / 1.4 + 0.0 * r

    sol = solve(scheme, geometry=nu, r_min=0.0, r_max=1.0, n_cells=40, initial=initial, t_end=30.0, left="centre")
    assert np.max(np.abs(sol.velocity)) < 1e-12
