"""Analytic cases of the scheme: uniform gas at rest, summation density, exact conservation."""

import numpy as np
import pytest

import sph1d
from sph1d.model.boundaries import Centre, Free, Periodic, Wall
from sph1d.config import SPHSection
from sph1d.model.eos import IdealGas
from sph1d.model.geometry import shell_volume
from sph1d.engine.scheme import SPHScheme
from sph1d.state import ParticleState

SOUND_SPEED = np.sqrt(1.4)


def _uniform_gas(nu, formulation, away_from_axis, n=100, t_end=1.0):
    overrides = [
        f"sph.formulation={formulation}", f"time.t_end={t_end}", "geometry.r_max=2.0",
        "initial.regions=[{r_max=2.0, density=1.0, pressure=1.0}]",
    ]
    if away_from_axis:
        overrides += ["geometry.r_min=1.0", "boundaries.left=wall"]
    config = sph1d.load_config("custom", nu=nu, n=n, overrides=overrides)
    return sph1d.run(config)


@pytest.mark.parametrize("nu,formulation", [(0, "paper"), (0, "omang"), (1, "paper")])
def test_uniform_gas_away_from_axis_stays_exactly_at_rest(nu, formulation):
    """For nu = 0, 1 the linear masses m / r^nu of equal shells are equal: a perfect lattice
    (the ring-averaged kernel of the Omang formulation is not a lattice kernel: next test)."""
    final = _uniform_gas(nu, formulation, away_from_axis=True).final
    assert np.abs(final.u).max() < 1e-12 * SOUND_SPEED
    assert np.abs(final.rho - 1.0).max() < 1e-12


@pytest.mark.parametrize("nu,formulation,speed,density", [
    (1, "omang", 2e-4, 1e-3),    # measured 4.5e-5, 2.7e-4
    (2, "paper", 5e-6, 2e-5),    # measured 9.0e-7, 4.0e-6 (m/r^2 = rho dr (1 + dr^2/12 r^2))
    (2, "omang", 5e-6, 2e-5),
])
def test_uniform_gas_away_from_axis_stays_at_rest(nu, formulation, speed, density):
    final = _uniform_gas(nu, formulation, away_from_axis=True).final
    assert np.abs(final.u).max() < speed * SOUND_SPEED
    assert np.abs(final.rho - 1.0).max() < density


@pytest.mark.parametrize("nu", [1, 2])
@pytest.mark.parametrize("formulation", ["paper", "omang"])
def test_uniform_gas_at_the_centre_stays_at_rest(nu, formulation):
    """Near the axis the particles relax by a fraction of a percent and stay (measured over
    t = 1, 60 sound-crossing times of a shell: |u|/c <= 1.6e-3, |rho - 1| <= 8e-3; the sound
    waves of that relaxation reach the outer half with |rho - 1| <= 5e-4)."""
    result = _uniform_gas(nu, formulation, away_from_axis=False)
    final = result.final
    assert np.abs(final.u).max() < 5e-3 * SOUND_SPEED
    assert np.abs(final.rho - 1.0).max() < 2e-2
    assert np.all(np.diff(final.r) > 0) and final.r[0] >= 0.0
    # the relaxation happens at the centre: the outer half stays uniform
    outer = final.r > 1.0
    assert np.abs(final.rho[outer] - 1.0).max() < 1e-3


def _scheme(nu, left, right, **sph):
    return SPHScheme(nu, IdealGas(1.4), left, right, SPHSection(**sph))


def _lattice(nu, r_min, r_max, n):
    edges = np.linspace(r_min, r_max, n + 1)
    r = 0.5 * (edges[1:] + edges[:-1])
    m = shell_volume(edges[:-1], edges[1:], nu)
    zeros = np.zeros(n)
    return ParticleState(0.0, r, zeros.copy(), np.full(n, 2.5), np.ones(n), zeros.copy(), zeros.copy(), m, zeros.copy())


@pytest.mark.parametrize("nu", [1, 2])
def test_summation_density_uniform_away_from_axis(nu):
    """rho_i = sum_j (m_j / r_j^nu) W_ij reproduces a uniform density away from the axis."""
    state = _lattice(nu, 2.0, 4.0, 200)
    scheme = _scheme(nu, Wall(2.0), Wall(4.0), density="summation", formulation="paper")
    scheme.refresh(state)
    # m_j / r_j^nu = rho dr exactly for nu = 1, and rho dr (1 + dr^2 / (12 r^2)) for nu = 2
    assert np.abs(state.rho - 1.0).max() < (1e-13 if nu == 1 else 1e-5)


@pytest.mark.parametrize("nu,bound", [(1, 1e-4), (2, 1e-5)])
def test_averaged_kernel_density_uniform_away_from_axis(nu, bound):
    """rho_i = sum_j m_j K(r_i, r_j) of a uniform lattice, away from the axis (measured
    5.1e-5 for the ring, 2.1e-6 for the shell: the averaged kernels are not lattice kernels)."""
    state = _lattice(nu, 2.0, 4.0, 200)
    scheme = _scheme(nu, Wall(2.0), Wall(4.0), density="summation", formulation="omang")
    scheme.refresh(state)
    assert np.abs(state.rho - 1.0).max() < bound


@pytest.mark.parametrize("nu", [1, 2])
@pytest.mark.parametrize("formulation", ["paper", "omang"])
def test_summation_density_uniform_at_the_centre(nu, formulation):
    """With the averaged kernels the density at the axis is uniform to kernel accuracy.

    Shells at their midpoints: measured 2.9 % (cylinder) and 5.9 % (sphere) at the first shell,
    falling to 0.1 % at the tenth (the midpoint rule for integral K(r, r') r'^nu dr').
    """
    state = _lattice(nu, 0.0, 1.0, 100)
    scheme = _scheme(nu, Centre(0.0), Wall(1.0), density="summation", formulation=formulation)
    scheme.refresh(state)
    assert np.abs(state.rho[:10] - 1.0).max() < 8e-2
    assert np.abs(state.rho[10:] - 1.0).max() < 2e-3


def _random_flow(nu, r_min, r_max, n, seed):
    rng = np.random.default_rng(seed)
    state = _lattice(nu, r_min, r_max, n)
    state.r = state.r + 0.2 * (r_max - r_min) / n * rng.uniform(-1, 1, n)
    state.u = rng.normal(0.0, 1.0, n)
    state.e = rng.uniform(1.0, 3.0, n)
    return state


def _energy_rate(scheme, state):
    rates = scheme.rates(state)
    return float(np.sum(state.m * (state.u * rates.du + rates.de))), float(np.sum(state.m * np.abs(state.u * rates.du))), rates


@pytest.mark.parametrize("density", ["summation", "continuity"])
def test_planar_scheme_conserves_energy_exactly(density):
    """sum_i m_i (u_i du_i/dt + dE_i/dt) = 0 to round-off for a random planar flow (periodic)."""
    state = _random_flow(0, 0.0, 1.0, 200, seed=3)
    scheme = _scheme(0, Periodic(0.0), Periodic(1.0), density=density)
    total, scale, _ = _energy_rate(scheme, state)
    assert abs(total) < 1e-12 * scale


def test_fixed_walls_do_no_work_in_planar_geometry():
    state = _random_flow(0, 0.0, 1.0, 200, seed=4)
    scheme = _scheme(0, Wall(0.0), Wall(1.0))
    total, scale, rates = _energy_rate(scheme, state)
    assert abs(total) < 1e-12 * scale
    assert abs(rates.power_left) < 1e-12 * scale and abs(rates.power_right) < 1e-12 * scale


@pytest.mark.parametrize("nu", [1, 2])
def test_omang_formulation_conserves_energy_exactly(nu):
    state = _random_flow(nu, 0.0, 1.0, 150, seed=5)
    scheme = _scheme(nu, Centre(0.0), Free(1.0), formulation="omang")
    total, scale, _ = _energy_rate(scheme, state)
    assert abs(total) < 1e-12 * scale


@pytest.mark.parametrize("nu", [1, 2])
def test_paper_formulation_does_not_conserve_energy_exactly(nu):
    """The paper's (w_i - w_j)/r_j^nu pair terms leave a residual of order h/r (documented)."""
    state = _random_flow(nu, 0.0, 1.0, 150, seed=5)
    scheme = _scheme(nu, Centre(0.0), Free(1.0), formulation="paper")
    total, scale, _ = _energy_rate(scheme, state)
    assert abs(total) > 1e-6 * scale


@pytest.mark.parametrize("nu", [0, 1, 2])
def test_mass_is_conserved_exactly(nu):
    config = sph1d.load_config("sod", nu=nu, n=120)
    result = sph1d.run(config)
    assert np.array_equal(result.final.m, result.initial.m)
    assert result.balance.mass_change == 0.0
    g = config.geometry
    assert np.all((result.final.r > g.r_min) & (result.final.r < g.r_max))


def test_xsph_drift_smooths_the_velocity_and_vanishes_for_uniform_flow():
    """dr_i/dt = u_i + eps sum_j (mu_j / rho_ij) (u_j - u_i) W_ij (Monaghan 1989)."""
    state = _lattice(0, 0.0, 1.0, 100)
    state.u[:] = 0.7
    scheme = _scheme(0, Periodic(0.0), Periodic(1.0), xsph=0.5)
    assert np.abs(scheme.rates(state).drift).max() < 1e-14
    state.u = np.where(state.r < 0.5, 1.0, 0.0)
    drift = scheme.rates(state).drift
    left_of_jump, right_of_jump = np.searchsorted(state.r, 0.5) - 1, np.searchsorted(state.r, 0.5)
    # the particles beside the jump are pulled toward the mean velocity of their neighbours
    assert drift[left_of_jump] < 0.0 < drift[right_of_jump]
    # on a lattice with h = 2 dr the smoothed velocity is exact away from the jump
    assert np.abs(drift[(np.abs(state.r - 0.5) > 0.05) & (np.abs(state.r - 0.5) < 0.45)]).max() < 1e-14
    off = _scheme(0, Periodic(0.0), Periodic(1.0), xsph=0.0)
    assert np.all(off.rates(state).drift == 0.0)
