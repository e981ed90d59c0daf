"""GridSolution and l1_distance: fields, snapshots, sampling, exact L1 distances."""

import numpy as np
import pytest

from sph1d.reference import SCHEMES, GridSolution, Region, l1_distance, solve


def piecewise(edges, density, geometry="planar"):
    edges = np.asarray(edges, dtype=float)
    density = np.asarray(density, dtype=float)
    zeros = np.zeros_like(density)
    return GridSolution(scheme="test", geometry=geometry, t=0.0, edges=edges, position=0.5 * (edges[1:] + edges[:-1]),
                        mass=zeros, density=density, velocity=zeros, pressure=zeros,
                        specific_internal_energy=zeros, sound_speed=zeros)


def test_l1_distance_is_exact_for_piecewise_constants():
    a = piecewise([0.0, 0.5, 1.0], [1.0, 2.0])
    b = piecewise([0.0, 0.25, 0.75, 1.0], [1.5, 1.0, 3.0])
    # |1-1.5| 0.25 + |1-1| 0.25 + |2-1| 0.25 + |2-3| 0.25
    assert l1_distance(a, b) == pytest.approx(0.125 + 0.0 + 0.25 + 0.25, rel=1e-15)
    assert l1_distance(a, b) == l1_distance(b, a)
    sa, sb = piecewise([0.0, 1.0], [1.0], "spherical"), piecewise([0.0, 1.0], [3.0], "spherical")
    assert l1_distance(sa, sb, measure="volume") == pytest.approx(2.0 / 3.0, rel=1e-15)
    with pytest.raises(ValueError, match="measure = 'area'"):
        l1_distance(a, b, measure="area")


def test_sample_and_field():
    a = piecewise([0.0, 0.5, 1.0], [1.0, 2.0])
    assert np.array_equal(a.sample("density", [0.0, 0.25, 0.75, 1.0]), [1.0, 1.0, 2.0, 2.0])
    with pytest.raises(ValueError, match="must lie in"):
        a.sample("density", [1.5])
    with pytest.raises(KeyError, match="unknown field 'rho'"):
        a.field("rho")


@pytest.mark.parametrize("scheme", SCHEMES)
def test_snapshots_fields_and_parameters(scheme):
    sol = solve(scheme, geometry="cylindrical", r_min=0.0, r_max=1.0, n_cells=50, left="centre",
                initial=[Region(0.4, 1.0, 0.0, 1.0), Region(1.0, 0.2, 0.0, 0.1)], t_start=-0.2, t_end=0.1,
                output_times=[0.05, -0.2, 0.0, 0.1])
    assert [s.t for s in sol.snapshots] == [-0.2, 0.0, 0.05, 0.1]
    assert sol.t == 0.1 and sol.steps == sol.snapshots[-1].steps
    assert np.array_equal(sol.density, sol.snapshots[-1].density)
    assert sol.scheme == scheme and sol.geometry == "cylindrical" and sol.nu == 1
    assert sol.edges.size == 51 and sol.position.size == 50
    assert np.allclose(sol.mass, sol.density * sol.cell_volumes(), rtol=1e-12)
    assert np.allclose(sol.pressure, 0.4 * sol.density * sol.specific_internal_energy, rtol=1e-12)
    assert np.allclose(sol.sound_speed**2, 1.4 * sol.pressure / sol.density, rtol=1e-12)
    p = sol.parameters
    assert (p["scheme"], p["gas"], p["gamma"], p["cfl"]) == (scheme, "ideal", 1.4, SCHEMES[scheme].default_cfl)
    assert p["riemann"] == SCHEMES[scheme].default_riemann and p["left"] == "centre"
    assert p["initial"][0] == {"r_max": 0.4, "density": 1.0, "velocity": 0.0, "pressure": 1.0}


def test_arrays_round_trip():
    sol = solve("ppm", geometry="spherical", r_min=0.0, r_max=1.0, n_cells=20, left="centre",
                initial=[Region(1.0, 1.0, 0.0, 1.0)], t_end=0.1, output_times=[0.05])
    back = GridSolution.from_arrays(sol.to_arrays())
    assert back.parameters == sol.parameters and back.snapshots[0].t == 0.05
    assert np.array_equal(back.pressure, sol.pressure)


def test_lagrangian_faces_start_on_the_region_boundaries():
    sol = solve("lagrange2", geometry="planar", r_min=0.0, r_max=1.0, n_cells=10, t_end=1e-6,
                initial=[Region(0.33, 1.0, 0.0, 1.0), Region(1.0, 0.5, 0.0, 1.0)], output_times=[0.0])
    start = sol.snapshots[0]
    assert 0.33 in start.edges
    assert np.array_equal(start.density, np.where(start.position < 0.33, 1.0, 0.5))
