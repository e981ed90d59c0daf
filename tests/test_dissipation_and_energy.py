"""The radial viscosity, the artificial conductivity and the compatible energy update, each against a case
where it must vanish, conserve or be exact."""

import numpy as np
import pytest

import sph1d
from sph1d.config import ConfigError, SPHSection
from sph1d.engine.scheme import SPHScheme
from sph1d.model.boundaries import Centre, Free, Wall
from sph1d.model.eos import IdealGas
from sph1d.model.geometry import shell_volume
from sph1d.state import ParticleState


def _scheme(nu, left, right, **sph):
    return SPHScheme(nu, IdealGas(1.4), left, right, SPHSection(**sph))


def _lattice(nu, r_min, r_max, n, u=0.0, e=2.5):
    edges = np.linspace(r_min, r_max, n + 1)
    r = 0.5 * (edges[1:] + edges[:-1])
    m = shell_volume(edges[:-1], edges[1:], nu)
    zeros = np.zeros(n)
    return ParticleState(0.0, r, np.full(n, float(u)), np.full(n, float(e)), np.ones(n), zeros.copy(), zeros.copy(),
                         m, zeros.copy())


# -- the radial viscosity ---------------------------------------------------------------


@pytest.mark.parametrize("nu", [1, 2])
def test_radial_viscosity_leaves_a_uniform_inflow_alone(nu):
    """u = -1 everywhere: u_i - u_j = 0, so beyond r = h (no self pair) the radial viscosity adds
    nothing, bit for bit; the paper's, on w = r^nu u, heats the converging gas."""
    state = _lattice(nu, 0.0, 1.0, 200, u=-1.0, e=1e-3)
    rates = {}
    for name, sph in (("none", dict(viscosity="radial", alpha=0.0, beta=0.0)), ("radial", dict(viscosity="radial")),
                      ("paper", dict(viscosity="paper")), ("paper_none", dict(viscosity="paper", alpha=0.0, beta=0.0))):
        rates[name] = _scheme(nu, Centre(0.0), Free(1.0), formulation="omang", **sph).rates(state.copy())
    away = state.r > 2.0 * 0.02  # two smoothing lengths (h = 2 * 0.005)
    assert np.array_equal(rates["radial"].du[away], rates["none"].du[away])
    assert np.array_equal(rates["radial"].de[away], rates["none"].de[away])
    heating = rates["paper"].de[away] - rates["paper_none"].de[away]
    assert np.all(heating > 0.0) and heating.min() > 1e-3 * np.abs(rates["paper_none"].de[away]).max()


def test_radial_and_paper_viscosity_are_one_formula_in_a_plane():
    rng = np.random.default_rng(7)
    state = _lattice(0, 0.0, 1.0, 120)
    state.u = rng.normal(0.0, 1.0, state.n)
    paper = _scheme(0, Wall(0.0), Wall(1.0), viscosity="paper").rates(state.copy())
    radial = _scheme(0, Wall(0.0), Wall(1.0), viscosity="radial").rates(state.copy())
    for name in ("du", "de", "vsig"):
        assert np.array_equal(getattr(paper, name), getattr(radial, name)), name


@pytest.mark.parametrize("nu,formulation", [(1, "omang"), (2, "omang"), (2, "paper")])
def test_radial_viscosity_conserves_energy_where_the_pairs_do(nu, formulation):
    """The weighted viscous force and its heating cancel pair by pair (Omang), and the classical
    pairs keep the paper's residual (not zero: the sign of the test of the paper formulation)."""
    rng = np.random.default_rng(11)
    state = _lattice(nu, 0.0, 1.0, 150)
    state.r = state.r + 0.2 / 150 * rng.uniform(-1, 1, state.n)
    state.u = rng.normal(0.0, 1.0, state.n)
    state.e = rng.uniform(1.0, 3.0, state.n)
    rates = _scheme(nu, Centre(0.0), Free(1.0), formulation=formulation, viscosity="radial").rates(state)
    total = float(np.sum(state.m * (state.u * rates.du + rates.de)))
    scale = float(np.sum(state.m * np.abs(state.u * rates.du)))
    if formulation == "omang":
        assert abs(total) < 1e-12 * scale
    else:
        assert abs(total) > 1e-6 * scale


# -- the signal speed ---------------------------------------------------------------------


@pytest.mark.parametrize("conductivity", [0.0, 1.0])
def test_signal_speed_is_the_largest_of_its_terms(conductivity):
    """v_i = max(c_i (1 + 1.2 alpha), |u_i - u_j|, c_i (1 + 1.2 alpha) - 1.2 beta mu_ij, alpha_c v_c) over the
    neighbours j with |r_i - r_j| < 2 h_ij (the viscous term where the pair approaches), evaluated here pair
    by pair in Python for the particles that no ghost reaches, on an uneven spacing."""
    rng = np.random.default_rng(3)
    edges = np.linspace(0.0, 1.0, 81) ** 2  # spacing, and h, growing outward
    state = _lattice(0, 0.0, 1.0, 80)
    state.r, state.m = 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)
    state.u = rng.normal(0.0, 1.0, state.n)
    state.e = rng.uniform(1.0, 3.0, state.n)
    sph = SPHSection(viscosity="paper", alpha=1.0, beta=2.0, conductivity=conductivity)
    rates = SPHScheme(0, IdealGas(1.4), Wall(0.0), Wall(1.0), sph).rates(state)  # (refreshes rho, p, c, h)
    r, u, p, c, h, rho = state.r, state.u, state.p, state.c, state.h, state.rho
    inner = np.flatnonzero((r > 3.0 * h.max()) & (r < 1.0 - 3.0 * h.max()))
    assert inner.size > 30
    for i in inner:
        base = c[i] * (1.0 + 1.2 * sph.alpha)
        speeds = [base]
        for j in range(state.n):
            d, hij = r[i] - r[j], 0.5 * (h[i] + h[j])
            if j == i or abs(d) >= 2.0 * hij:
                continue
            speeds.append(abs(u[i] - u[j]))
            if (u[i] - u[j]) * d < 0.0:
                mu = -abs(hij * (u[i] - u[j]) * d) / (d * d + sph.eta**2 * hij * hij)
                speeds.append(base - 1.2 * sph.beta * mu)
            speeds.append(conductivity * np.sqrt(abs(p[i] - p[j]) / (0.5 * (rho[i] + rho[j]))))
        assert rates.vsig[i] == pytest.approx(max(speeds), rel=1e-12), i


# -- the artificial conductivity -----------------------------------------------------------


def _contact(nu, r_min, pressure_jump):
    """Dense (rho 1, e 2.5) inside, light (rho 0.125) outside, at rest; p equal on both sides (bit for bit:
    0.125 * 20 = 1 * 2.5) unless ``pressure_jump`` raises the light side's e."""
    state = _lattice(nu, r_min, r_min + 1.0, 160)
    outer = state.r > r_min + 0.5
    state.rho[outer] = 0.125
    state.e[outer] = 20.0 * (1.0 + pressure_jump)
    state.m[outer] *= 0.125
    return state


@pytest.mark.parametrize("nu,formulation", [(0, "paper"), (1, "omang"), (2, "omang"), (2, "paper")])
def test_conductivity_vanishes_in_a_contact_at_equal_pressure(nu, formulation):
    state = _contact(nu, 1.0 if nu else 0.0, 0.0)
    ends = (Wall(state.r[0] - 0.5 / 160), Wall(state.r[-1] + 0.5 / 160))
    off = _scheme(nu, *ends, formulation=formulation, density="continuity").rates(state.copy())
    on = _scheme(nu, *ends, formulation=formulation, density="continuity", conductivity=1.0).rates(state.copy())
    assert np.array_equal(on.de, off.de)


@pytest.mark.parametrize("nu,formulation", [(0, "paper"), (1, "omang"), (2, "omang"), (1, "paper"), (2, "paper")])
def test_conductivity_moves_heat_from_hot_to_cold_and_conserves_it(nu, formulation):
    """sum_i m_i de_i of the conduction alone is zero to round-off in every geometry and formulation
    (the pair's heat is written symmetrically), and it cools the hot side of a pressure jump."""
    state = _contact(nu, 0.0, 0.5)
    ends = (Centre(0.0), Free(1.0)) if nu else (Wall(0.0), Free(1.0))
    off = _scheme(nu, *ends, formulation=formulation, density="continuity").rates(state.copy())
    on = _scheme(nu, *ends, formulation=formulation, density="continuity", conductivity=1.0).rates(state.copy())
    heat = on.de - off.de
    assert abs(float(np.sum(state.m * heat))) < 1e-12 * float(np.sum(state.m * np.abs(heat)))
    hot = state.e > 25.0
    interface = np.flatnonzero(hot)[0]
    assert heat[interface] < 0.0 < heat[interface - 1]  # the hot side cools, the cold side warms
    assert np.all(heat[state.r < 0.3] == 0.0) and np.all(heat[state.r > 0.7] == 0.0)  # nothing far from it


def test_conductivity_reduces_the_pressure_blip_of_a_planar_contact():
    """Sod, N = 400: the pressure wiggle at the contact (exact: none), with and without conduction."""
    def blip(*overrides):
        result = sph1d.run(sph1d.load_config("sod", n=400, overrides=list(overrides)))
        s = result.final
        plateau = (s.r > 0.6) & (s.r < 0.78)  # between the rarefaction's tail and the shock, t = 0.2
        return np.max(np.abs(s.p[plateau] - 0.30313)) / 0.30313
    without, with_conduction = blip(), blip("sph.conductivity=1.0")
    assert without > 0.05  # measured 0.13
    assert with_conduction < 0.6 * without  # measured 0.070: a spike of one particle stays (goal 1 %: not reached)


# -- the compatible energy update ----------------------------------------------------------


#: the compatible update in a cylinder runs with -m slow: these tests alone would compile that variant of the
#: loops (38 s on a 2 GHz core) for the default run; the update is the same gather code in every geometry, and
#: the cylinder's ring kernel has default tests of its own
CYLINDER_COMPATIBLE = pytest.mark.slow


def _imbalance(problem, nu, n, *overrides):
    config = sph1d.load_config(problem, nu=nu, n=n, overrides=["sph.energy=compatible", "problem.compare=none",
                                                               *overrides])
    return sph1d.run(config).balance.energy_imbalance


@pytest.mark.parametrize("problem,nu,n,overrides", [
    ("sod", 0, 200, ()),                                    # two fixed walls
    ("sod", 2, 200, ("boundaries.right=piston",)),          # centre and a piston at rest (its work counted)
    ("noh", 0, 100, ()),                                    # a wall and a piston
    pytest.param("noh", 1, 100, (), marks=CYLINDER_COMPATIBLE),   # centre and a piston
    ("noh", 2, 100, ("sph.viscosity=radial", "sph.conductivity=1.0")),
    ("guderley", 2, 200, ()),                               # the exact piston of the converging shock
    ("sod", 0, 200, ("time.integrator=euler",)),
    pytest.param("sod", 1, 200, ("boundaries.right=piston",), marks=CYLINDER_COMPATIBLE),  # a piston at rest
])
def test_compatible_update_conserves_total_energy_to_round_off(problem, nu, n, overrides):
    assert abs(_imbalance(problem, nu, n, *overrides)) < 1e-12


@pytest.mark.slow  # compiles the threaded fused step for this test alone (55 s)
def test_compatible_update_conserves_energy_on_two_threads():
    assert abs(_imbalance("noh", 2, 400, "engine.threads=2", "time.t_end=0.2")) < 1e-12


@pytest.mark.parametrize("nu", [pytest.param(1, marks=CYLINDER_COMPATIBLE), 2])
def test_a_fixed_curvilinear_wall_exchanges_a_little_energy(nu):
    """Mirror ghosts at a fixed curvilinear wall are not exactly neutral (K(r_i, 2x - r_k) is not
    K(r_k, 2x - r_i)); the compatible update shows it (measured 3.9e-10 and 3.4e-11 of the energy,
    not counted as work: a fixed wall does none)."""
    assert 1e-12 < abs(_imbalance("sod", nu, 200)) < 1e-8


def test_compatible_update_is_as_accurate_as_the_standard_one():
    def l1(*overrides):
        simulation = sph1d.Simulation(sph1d.load_config("sod", n=300, overrides=list(overrides)))
        return simulation.compare(simulation.run().final)[2]
    standard, compatible = l1(), l1("sph.energy=compatible")
    assert abs(compatible - standard) < 0.05 * standard


@pytest.mark.parametrize("overrides,named", [
    (("time.stepping=block",), "time.stepping = 'block'"),
    (("engine.path=plain",), "engine.path = 'plain'"),
    (("time.integrator=rk2",), "integrator 'rk2'"),
    (("sph.density=continuity",), "density = 'continuity'"),
])
def test_compatible_update_names_what_it_cannot_run_with(overrides, named):
    config = sph1d.load_config("sod", n=60, overrides=["sph.energy=compatible", *overrides])
    with pytest.raises(ConfigError, match="sph.energy = 'compatible'") as error:
        sph1d.Simulation(config)
    assert named in str(error.value)


@pytest.mark.parametrize("problem,overrides,update", [
    ("sod", (), "compatible"),
    ("blast", (), "standard"),                      # the block steps of the blast waves
    ("sod", ("engine.path=plain",), "standard"),
    ("sod", ("time.integrator=rk2",), "standard"),
])
def test_auto_energy_update_is_compatible_where_the_fused_global_steps_run(problem, overrides, update):
    config = sph1d.load_config(problem, n=60, overrides=["sph.energy=auto", *overrides])
    simulation = sph1d.Simulation(config)
    assert simulation.energy_update == update
    assert sph1d.names.ENERGIES.name(simulation.scheme.record.energy) == update


def _spheral_noh_measure(scheme, n=100):
    """Noh's sphere at t = 0.6: the mean of |rho - rho_exact| over 0.05 <= r <= 0.35, weighted by the
    particle spacing (the measure of LLNL Spheral's regression test, 2.69 there at N = 100)."""
    final = sph1d.Simulation(sph1d.load_config("noh", nu=2, n=n, overrides=[f"sph.scheme={scheme}"])).run().final
    exact = np.where(final.r < 0.2, 64.0, (1.0 + 0.6 / final.r) ** 2)
    width = np.gradient(final.r)
    inside = (final.r >= 0.05) & (final.r <= 0.35)
    return np.sum(np.abs(final.rho - exact)[inside] * width[inside]) / np.sum(width[inside])


@pytest.mark.slow  # (it compiles the loops of the sharp scheme's kernel, which no other default test needs)
def test_the_sharp_scheme_beats_best_and_spherals_number_on_noh():
    sharp, best = _spheral_noh_measure("sharp"), _spheral_noh_measure("best")
    assert sharp < 2.69 < best


@pytest.mark.slow  # (the sharp scheme's kernel, as above)
def test_the_implosion_scheme_cures_the_wall_heating_at_nohs_centre():
    """Noh's sphere at N = 500, t = 0.6: the innermost shell's density, exact 64, comes to 45.9 with the
    conductivity of ``implosion`` against 26.0 with ``sharp`` (docs/engine.md 7.4), Spheral's measure the same
    (0.384 against 0.380)."""
    inner = {}
    for scheme in ("sharp", "implosion"):
        config = sph1d.load_config("noh", nu=2, n=500, overrides=[f"sph.scheme={scheme}"])
        inner[scheme] = sph1d.Simulation(config).run().final.rho[0]
    assert inner["implosion"] > 40.0 and inner["sharp"] < 30.0
