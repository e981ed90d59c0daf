"""Boundaries (pistons, inflow, the centre) against exact solutions; input checks; runs that go bad."""

import math

import numpy as np
import pytest

from sph1d.reference import SCHEMES, Inflow, Piston, ReferenceSolverError, Region, solve

LAGRANGIAN = [name for name, s in SCHEMES.items() if s.frame == "lagrangian"]
EULERIAN = [name for name, s in SCHEMES.items() if s.frame == "eulerian"]


def l1_against(solution, exact_density, points=32):
    """L1 density error (length measure) against the exact cell averages (volume-weighted midpoint rule)."""
    a, b = solution.edges[:-1], solution.edges[1:]
    r = a[:, None] + (b - a)[:, None] * ((np.arange(points) + 0.5) / points)[None, :]
    w = r**solution.nu
    exact = np.sum(w * exact_density(r), axis=1) / np.sum(w, axis=1)
    return float(np.sum(np.abs(solution.density - exact) * (b - a)))


# ------------------------------------------------------------------ the piston problem
GAMMA, RHO0, P0, U_PISTON, T_PISTON = 1.4, 1.0, 0.1, 1.0, 0.5


def piston_shock():
    """A piston at speed U into gas at rest: shock speed S = a + sqrt(a^2 + c0^2), a = (gamma+1) U / 4,
    density behind rho0 S / (S - U) (Rankine-Hugoniot)."""
    c0 = math.sqrt(GAMMA * P0 / RHO0)
    a = 0.25 * (GAMMA + 1.0) * U_PISTON
    speed = a + math.sqrt(a * a + c0 * c0)
    return speed, RHO0 * speed / (speed - U_PISTON)


def piston_density(x):
    speed, rho1 = piston_shock()
    return np.where(x < speed * T_PISTON, rho1, RHO0)


@pytest.mark.parametrize("scheme", LAGRANGIAN)
def test_piston_drives_the_exact_shock(scheme):
    errors = []
    for n in (100, 200, 400):
        sol = solve(scheme, geometry="planar", r_min=0.0, r_max=1.0, n_cells=n, initial=[Region(1.0, RHO0, 0.0, P0)],
                    gamma=GAMMA, left=Piston(U_PISTON), t_end=T_PISTON)
        assert sol.edges[0] == pytest.approx(U_PISTON * T_PISTON, rel=1e-12)
        errors.append(l1_against(sol, piston_density))
    speed, rho1 = piston_shock()
    # the shock's density jump (rho1 - rho0 = 3.3) smeared over a few cells: error ~ a few cells' width
    assert errors[-1] < 3.0 * (rho1 - RHO0) / 400
    assert errors[0] > errors[1] > errors[2]


@pytest.mark.parametrize("scheme", LAGRANGIAN)
def test_piston_with_a_prescribed_path_matches_the_integrated_one(scheme):
    common = dict(geometry="planar", r_min=0.0, r_max=1.0, n_cells=100, initial=[Region(1.0, RHO0, 0.0, P0)],
                  gamma=GAMMA, t_end=T_PISTON)
    free = solve(scheme, left=Piston(U_PISTON), **common)
    guided = solve(scheme, left=Piston(U_PISTON, position=lambda t: U_PISTON * t), **common)
    assert np.allclose(free.density, guided.density, rtol=1e-10)
    assert np.allclose(free.edges, guided.edges, rtol=0, atol=1e-12)


@pytest.mark.parametrize("scheme", LAGRANGIAN)
def test_mirrored_piston_on_the_right(scheme):
    common = dict(geometry="planar", r_min=0.0, r_max=1.0, n_cells=100, initial=[Region(1.0, RHO0, 0.0, P0)],
                  gamma=GAMMA, t_end=T_PISTON)
    left = solve(scheme, left=Piston(U_PISTON), **common)
    right = solve(scheme, right=Piston(-U_PISTON), **common)
    assert np.allclose(left.density, right.density[::-1], rtol=1e-11)
    assert np.allclose(left.edges, 1.0 - right.edges[::-1], atol=1e-13)


# --------------------------------------------------------------------------- Noh
NOH_GAMMA, NOH_T = 5.0 / 3.0, 0.6
# L1 density error at N = 400 (measured: docs/reference.md); the wall-heating dip at the centre
# dominates it and converges at first order in every scheme
NOH_BOUNDS = {0: 0.01, 1: 0.12, 2: 1.2}


def noh_density(nu):
    """Noh (1987): shock at r = t/3; behind it rho = 4^(nu+1) (gamma = 5/3), ahead rho = (1 + t/r)^nu."""

    def density(r):
        return np.where(r < NOH_T / 3.0, 4.0 ** (nu + 1), (1.0 + NOH_T / r) ** nu)

    return density


def run_noh(scheme, nu, n):
    if SCHEMES[scheme].frame == "lagrangian":
        right = Piston(-1.0)
    else:
        right = Inflow(lambda r, t: ((1.0 + t / r) ** nu, -1.0, 0.0))
    return solve(scheme, geometry=nu, r_min=0.0, r_max=1.0, n_cells=n, initial=[Region(1.0, 1.0, -1.0, 0.0)],
                 gamma=NOH_GAMMA, left="centre" if nu else "wall", right=right, t_end=NOH_T)


@pytest.mark.parametrize("nu", [0, 1, 2])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_noh_converges_to_the_exact_solution(scheme, nu):
    errors = [l1_against(run_noh(scheme, nu, n), noh_density(nu)) for n in (100, 200, 400)]
    assert errors[-1] < NOH_BOUNDS[nu]
    assert errors[0] > errors[1] > errors[2]


# ----------------------------------------------------- homothermal and Guderley-type pistons
def homothermal(scheme, n, position=None):
    """Spherical isothermal gas with c(t) = 0.3 + t, squeezed by a piston U_p(t) = -t/2 (R = 1 - t^2/4)."""
    return solve(scheme, geometry="spherical", r_min=0.0, r_max=1.0, n_cells=n, initial=[Region(1.0, 1.0, 0.0)],
                 isothermal_sound_speed=lambda t: 0.3 + t, left="centre",
                 right=Piston(lambda t: -0.5 * t, position=position), t_end=0.8)


@pytest.mark.parametrize("scheme", LAGRANGIAN)
def test_homothermal_piston_follows_its_path_and_converges(scheme):
    solutions = [homothermal(scheme, n) for n in (50, 100, 200)]
    path = 1.0 - 0.25 * 0.8**2
    # SSP-RK2 integrates a linear U_p(t) exactly; forward Euler is off by dt |dU_p| / 2 at most
    tolerance = 1e-12 if SCHEMES[scheme].order == 2 else 0.5 * 0.8 * 0.5 * 0.8 / solutions[0].steps * 4
    for sol in solutions:
        assert sol.edges[-1] == pytest.approx(path, abs=tolerance)
        assert sol.total_mass() == pytest.approx(1.0 / 3.0, rel=1e-13)
    from sph1d.reference import l1_distance

    d1, d2 = (l1_distance(a, b) for a, b in zip(solutions[:-1], solutions[1:]))
    assert d2 < d1


@pytest.mark.parametrize("scheme", LAGRANGIAN)
def test_prescribed_homothermal_path_is_followed_exactly(scheme):
    sol = homothermal(scheme, 50, position=lambda t: 1.0 - 0.25 * t * t)
    assert sol.edges[-1] == 1.0 - 0.25 * 0.8 * 0.8


@pytest.mark.parametrize("scheme", LAGRANGIAN)
def test_guderley_type_piston_into_cold_gas(scheme):
    """Cold gas (P = 0) at rest in a sphere, a piston U_p(t) = -(0.3 + t): a converging shock forms ahead of it."""
    solutions = [solve(scheme, geometry="spherical", r_min=0.0, r_max=1.0, n_cells=n,
                       initial=[Region(1.0, 1.0, 0.0, 0.0)], gamma=5.0 / 3.0, left="centre",
                       right=Piston(lambda t: -(0.3 + t)), t_end=0.4) for n in (100, 200, 400)]
    from sph1d.reference import l1_distance

    for sol in solutions:
        assert sol.total_mass() == pytest.approx(1.0 / 3.0, rel=1e-13)
        assert np.all(sol.pressure >= 0.0)
        # the piston is at R = 0.8, the shock well ahead of the core r < 0.4, which no signal has reached
        core = sol.position < 0.4
        assert np.all(sol.density[core] == 1.0) and np.all(sol.pressure[core] == 0.0)
        assert np.all(sol.pressure[sol.position > 0.78] > 0.1)  # the shocked layer behind the front at 0.75
        assert sol.edges[-1] == pytest.approx(1.0 - 0.3 * 0.4 - 0.5 * 0.4**2, abs=0.01)
    d1, d2 = (l1_distance(a, b) for a, b in zip(solutions[:-1], solutions[1:]))
    assert d2 < d1


# ----------------------------------------------------------------- inflow and outflow
@pytest.mark.parametrize("scheme", EULERIAN)
def test_supersonic_pulse_enters_and_leaves_without_trace(scheme):
    """Uniform flow u = 3 (Mach 3) with an entropy pulse: prescribed inflow on the left, outflow on the right.

    Once the pulse has been carried out, the outflow boundary (upwind, all waves leaving) must have
    left no reflection: the uniform state remains to round-off.
    """
    state = (1.0, 3.0, 1.0 / 1.4)

    def initial(r):
        return 1.0 + 0.5 * np.exp(-(((r - 0.5) / 0.1) ** 2)), 3.0 + 0.0 * r, 1.0 / 1.4 + 0.0 * r

    sol = solve(scheme, geometry="planar", r_min=0.0, r_max=1.0, n_cells=100, initial=initial,
                left=Inflow(state), right="outflow", t_end=1.0, output_times=[0.1])
    assert sol.snapshots[0].density.max() > 1.4  # the pulse was there
    assert np.allclose(sol.density, 1.0, rtol=1e-12)
    assert np.allclose(sol.velocity, 3.0, rtol=1e-12)


# ------------------------------------------------------------------------ validation
BASE = dict(scheme="muscl", geometry="planar", r_min=0.0, r_max=1.0, n_cells=20,
            initial=[Region(1.0, 1.0, 0.0, 1.0)], t_end=0.1)


@pytest.mark.parametrize("change, message", [
    ({"scheme": "weno"}, "scheme = 'weno' is not one of godunov, muscl, ppm, lagrange1, lagrange2"),
    ({"geometry": "conical"}, "geometry = 'conical'"),
    ({"geometry": 3}, "nu = 3"),
    ({"n_cells": 2}, "n_cells = 2 must be an integer >= 4"),
    ({"n_cells": 20.5}, "n_cells = 20.5"),
    ({"r_max": 0.0}, "r_max = 0.0 must be > 0"),
    ({"geometry": "spherical", "r_min": -1.0}, "r_min = -1.0 must be >= 0"),
    ({"t_end": -1.0}, "t_end = -1.0 must be > 0"),
    ({"t_end": float("nan")}, "t_end = nan must be a finite number"),
    ({"cfl": 1.5}, "cfl = 1.5 must be <= 1"),
    ({"cfl": 0.0}, "cfl = 0.0 must be > 0"),
    ({"riemann": "roe"}, "riemann = 'roe' is not one of hllc, exact"),
    ({"limiter": "superbee"}, "limiter = 'superbee'"),
    ({"gamma": 1.0}, "gamma = 1.0 must be > 1"),
    ({"gamma": 1.4, "isothermal_sound_speed": 1.0}, "give one of them"),
    ({"isothermal_sound_speed": -1.0}, "isothermal_sound_speed = -1.0 must be > 0"),
    ({"isothermal_sound_speed": 2.0}, "fixes P = c\\^2 rho"),
    ({"initial": [Region(0.5, 1.0, 0.0, 1.0)]}, "before the domain end"),
    ({"initial": [Region(0.7, 1.0, 0.0, 1.0), Region(0.5, 1.0, 0.0, 1.0)]}, "must increase"),
    ({"initial": [Region(1.0, 1.0, 0.0)]}, "needs a pressure"),
    ({"initial": "sod"}, "initial = 'sod'"),
    ({"initial": lambda r: (1.0 - 2.0 * r, 0.0 * r, 1.0 + 0 * r)}, "density must be finite and > 0"),
    ({"left": "open"}, "left = 'open' is not a boundary"),
    ({"left": "centre"}, "needs the left end at r_min = 0 in cylindrical or spherical geometry"),
    ({"geometry": "spherical", "right": "centre"}, "right = 'centre'"),
    ({"geometry": "spherical", "left": "outflow"}, "the left boundary is the centre"),
    ({"left": Piston(1.0)}, "Piston\\(...\\) needs a Lagrangian scheme"),
    ({"scheme": "lagrange2", "right": "outflow"}, "gas cannot cross the boundary of a Lagrangian grid"),
    ({"scheme": "lagrange2", "right": Piston(-1.0, position=lambda t: 0.9)}, "must equal the domain end 1.0"),
    ({"output_times": [0.05, 0.2]}, "output_times: 0.2 lies outside"),
    ({"max_dt": 0.0}, "max_dt = 0.0 must be > 0"),
    ({"right": Inflow(lambda r, t: (1.0, 0.0, -1.0 + 0 * r))}, "Inflow state at t = 0.0: pressure"),
])
def test_invalid_input_is_rejected_with_a_clear_message(change, message):
    with pytest.raises(ValueError, match=message):
        solve(**{**BASE, **change})


def test_boundary_objects_check_their_values():
    with pytest.raises(ValueError, match="Inflow state: density -1.0 must be finite and > 0"):
        Inflow((-1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="Piston velocity = nan must be a finite number"):
        Piston(float("nan"))
    with pytest.raises(ValueError, match="Region density = 0.0 must be > 0"):
        Region(1.0, 0.0, 0.0, 1.0)


# -------------------------------------------------------------------------- bad runs
def test_tangled_cells_are_reported_with_place_and_time():
    with pytest.raises(ReferenceSolverError, match=r"lagrange1: tangled cells .* in cell \d+ .* at t = "):
        solve(**{**BASE, "scheme": "lagrange1", "right": Piston(0.0, position=lambda t: 1.0 - 10.0 * t)})


def test_collapsing_time_step_is_reported():
    def sound_speed(t):
        return 1.0 if t < 0.05 else 1e12

    with pytest.raises(ReferenceSolverError, match=r"muscl: the time step collapsed to .* at t = 0\.0[5-9]"):
        solve(**{**BASE, "initial": [Region(1.0, 1.0, 0.0)], "isothermal_sound_speed": sound_speed})


@pytest.mark.parametrize("scheme", SCHEMES)
def test_unphysical_state_is_reported_with_place_and_time(scheme, monkeypatch):
    """A negative density appearing in a cell stops the run with the cell, its radius and the time."""
    from sph1d.reference import eulerian, lagrangian

    grid_class = eulerian.EulerianGrid if SCHEMES[scheme].frame == "eulerian" else lagrangian.LagrangianGrid
    advance = grid_class.advance

    def spoiled(self, t, dt):
        advance(self, t, dt)
        if t > 0.05:
            if hasattr(self, "d"):
                self.d[7] = -1.0
            else:
                self.mass[7] = -1.0

    monkeypatch.setattr(grid_class, "advance", spoiled)
    with pytest.raises(ReferenceSolverError, match=rf"{scheme}: density not positive in cell 7 .* at t = 0\.\d+"):
        solve(**{**BASE, "scheme": scheme})


if __name__ == "__main__":  # print the measured errors quoted in docs/reference.md
    for nu in (0, 1, 2):
        for name in SCHEMES:
            e = [l1_against(run_noh(name, nu, n), noh_density(nu)) for n in (100, 200, 400)]
            print(f"Noh nu = {nu} {name:10s}", " ".join(f"{x:.3e}" for x in e))
