"""The paper's problems at reduced resolution against their exact solutions.

Bounds are the measured values (in the docstrings) with a margin of about 20 %;
shock positions are where the density crosses half-way between the exact states
on the two sides of the shock, within a few particle spacings of the exact one.
"""

import numpy as np
import pytest

import sph1d
from sph1d.verify.analysis import crossing


def _run(name, nu, n, overrides=()):
    config = sph1d.load_config(name, nu=nu, n=n, overrides=list(overrides))
    simulation = sph1d.Simulation(config)
    result = simulation.run()
    comparison, profile, l1 = simulation.compare(result.final)
    assert comparison.kind == "exact"
    return config, result, profile, l1


def _shock(result, profile, name):
    exact = profile.jumps[name]
    inside = np.interp(exact - 1e-6, profile.position, profile.density)
    outside = np.interp(exact + 1e-6, profile.position, profile.density)
    return crossing(result.final.r, result.final.rho, 0.5 * (inside + outside), exact), exact


@pytest.mark.parametrize("nu,l1_bound,spacings,plateau", [
    # measured with the radial viscosity (the default scheme): L1 2.31, shock at 0.2063 (1.3
    # spacings ahead), density behind the shock 58.5 = 0.91 x 64 (the paper's viscosity: 6.23,
    # 0.2254, 45.8 = 0.72 x 64: it heats the cold inflow, docs/engine.md section 7)
    (2, 2.8, 2, (0.88, 0.95)),
    (1, 0.23, 1, (0.96, 1.0)),     # 0.185, 0.2015, 15.79 = 0.987 x 16 (paper viscosity: 0.575, 0.2087, 0.94)
    (0, 0.028, 1, (0.98, 1.02)),   # 0.0227, 0.2024, 4.0002
])
def test_noh(nu, l1_bound, spacings, plateau):
    config, result, profile, l1 = _run("noh", nu, 200)
    position, exact = _shock(result, profile, "shock")
    assert exact == pytest.approx(0.2)
    assert l1 < l1_bound
    assert abs(position - exact) < spacings * 1.0 / 200
    behind = result.final.rho[(result.final.r > 0.08) & (result.final.r < 0.16)]
    low, high = plateau
    assert low < np.median(behind) / 4.0 ** (nu + 1) < high


def test_sedov_in_a_smaller_sphere():
    """The paper's deposit (1e7 in r < 0.1, 10 particles there) in r < 5, to t = 0.1:
    measured with block steps (the default) L1 8.58e-2, energy imbalance 6.6e-5, shock within
    0.4 spacings (with one global step 8.65e-2, 1.6e-4, 1.4 spacings)."""
    config, result, profile, l1 = _run("sedov", 2, 500, [
        "geometry.r_max=5.0", "time.t_end=0.1",
        "initial.regions=[{r_max=0.1, density=1.0, specific_internal_energy=1e7}, "
        "{r_max=5.0, density=1.0, specific_internal_energy=0.0}]",
    ])
    position, exact = _shock(result, profile, "shock")
    assert l1 < 0.11
    assert abs(position - exact) < 3 * 0.01
    assert abs(result.balance.energy_imbalance) < 5e-4


@pytest.mark.parametrize("t,jump,l1_bound", [
    (0.5, "shock", 0.13),            # measured 0.100
    (0.7, "reflected_shock", 0.52),  # measured 0.428
])
def test_guderley(t, jump, l1_bound):
    config, result, profile, l1 = _run("guderley", 2, 200, ["time.outputs=[]", f"time.t_end={t}"])
    position, exact = _shock(result, profile, jump)
    assert l1 < l1_bound
    assert abs(position - exact) < 3 * 1.0 / 200


def test_homothermal():
    """Measured L1 3.05e-2 at t = -0.02; the shock at 0.1657."""
    config, result, profile, l1 = _run("homothermal", 2, 200, ["time.outputs=[]", "time.t_end=-0.02"])
    position, exact = _shock(result, profile, "shock")
    assert l1 < 0.04
    assert abs(position - exact) < 3 * 1.0 / 200
