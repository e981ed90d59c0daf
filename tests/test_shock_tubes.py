"""Shock tubes against the exact Riemann solution and the grid reference solution."""

import numpy as np
import pytest

import sph1d


def _l1(config):
    simulation = sph1d.Simulation(config)
    result = simulation.run()
    comparison, _, error = simulation.compare(result.final)
    return error, comparison, result


@pytest.mark.parametrize("spacing,bounds", [
    # measured L1(rho): 5.43e-3, 2.74e-3, 1.34e-3 (uniform); 8.47e-3, 4.47e-3, 2.11e-3 (equal mass)
    ("uniform", (6.5e-3, 3.3e-3, 1.6e-3)),
    ("equal-mass", (1.0e-2, 5.4e-3, 2.5e-3)),
])
def test_planar_sod_converges_to_the_exact_solution(spacing, bounds):
    errors = []
    for n, bound in zip((200, 400, 800), bounds):
        error, comparison, result = _l1(sph1d.load_config("sod", n=n, overrides=[f"particles.spacing={spacing}"]))
        assert comparison.kind == "exact"
        assert error < bound
        errors.append(error)
    assert errors[0] > errors[1] > errors[2]
    # practical first order on a solution with a shock and a contact
    assert np.log2(errors[0] / errors[1]) > 0.8 and np.log2(errors[1] / errors[2]) > 0.8


@pytest.mark.parametrize("integrator,bound", [("leapfrog", 5e-6), ("rk2", 5e-6)])
def test_planar_second_order_schemes_conserve_energy(integrator, bound):
    """Planar Sod, N = 400, t = 0.2: the semi-discrete scheme conserves energy exactly, the
    time integration to O(dt^2): measured -1.4e-6 (leapfrog), 3.7e-7 (rk2); the paper's Euler step 5.2e-4."""
    config = sph1d.load_config("sod", overrides=[f"time.integrator={integrator}", "problem.compare=none"])
    assert abs(sph1d.run(config).balance.energy_imbalance) < bound


@pytest.mark.parametrize("nu", [1, 2])
@pytest.mark.parametrize("formulation", ["paper", "omang"])
def test_curvilinear_sod_against_the_reference(nu, formulation):
    """The paper's Riemann problem in a cylinder and a sphere: no NaN, mass kept, close to the
    grid reference (measured L1(rho) 6.7e-3 to 8.9e-3 against 2000 Lagrangian cells)."""
    config = sph1d.load_config("sod", nu=nu, overrides=[f"sph.formulation={formulation}", "problem.reference_cells=2000"])
    error, comparison, result = _l1(config)
    final = result.final
    assert comparison.kind == "reference"
    assert all(np.all(np.isfinite(getattr(final, f))) for f in ("r", "u", "rho", "e", "p"))
    assert result.balance.mass_change == 0.0
    assert error < 1.2e-2


def test_omang_formulation_keeps_total_energy_in_the_sphere():
    """Measured -4.2e-6 (the time integration); the paper's formulation gives -4.5e-4."""
    config = sph1d.load_config("sod", nu=2, overrides=["sph.formulation=omang", "problem.compare=none"])
    assert abs(sph1d.run(config).balance.energy_imbalance) < 2e-5
