"""Tests of the Sedov-Taylor solver against published numbers and invariants.

Published numbers:

* Kamm, LA-UR-00-6055 (2000), Tables 1-3 (reprinted as Kamm & Timmes 2007,
  LA-UR-07-2849, Tables 1-3): lambda, V, f = u/u2, g = rho/rho2, h = p/p2
  for gamma = 1.4, uniform density, planar/cylindrical/spherical, 4 digits;
* Kamm & Timmes (2007), Tables 4-9: energy integrals J1, J2, alpha and the
  post-shock states of the standard (omega = 0), singular and vacuum test
  cases at gamma = 1.4, t = 1, 6 digits.

K&T's J1 and the profiles agree to all printed digits.  Their J2 (and the
alpha built from it) are low by 4.4e-4 (planar), 4e-5 (cylindrical) and
2e-5 (spherical) relative: the J2 integrand has an integrable singularity
at the centre (V -> V0), strongest in planar geometry.  Our J1, J2 are
confirmed to 1e-10 by an independent integration of the similarity ODEs
below and by the energy of the returned profiles, and our spherical alpha,
0.851072, is the value Kamm (2000) and ExactPack use to put the shock at
r = 1 at t = 1.  The K&T J2 values are therefore checked to 5e-4 only.
Their planar alpha counts one side of the slab; ours counts both (x2).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sph1d.exact import SOLVERS, SedovSolver
from sph1d.exact.sedov import SINGULAR, STANDARD, VACUUM
from sph1d.model.geometry import GEOMETRIES

GEOMETRY = {1: "planar", 2: "cylindrical", 3: "spherical"}  # keyed by j = nu + 1


# --------------------------------------------------------------- helpers
def sedov_ode(j, gamma, omega=0.0, lam_min=1e-4, lam_eval=None):
    """Integrate the similarity ODEs inward from the shock, independently of the closed form.

    Unknowns ln f, ln g, ln h (u = u2 f, rho = rho2 g, p = p2 h) in ln(lambda), plus the
    running integrals of J1 and J2.  The equations are continuity, momentum and entropy
    for u = u2(t) f(r/r_s), ... with r_s ~ t^(2/J), J = j + 2 - omega:
        (k f - lam) g' + k g f' = omega g - k (j-1) g f / lam
        (k f - lam) f' + h' / (b g) = -(1 - J/2) f
        (k f - lam) (h'/h - gamma g'/g) = j - gamma omega
    with k = 2/(gamma+1), b = (gamma+1)/(gamma-1), f = g = h = 1 at lam = 1.
    Inward integration has a growing mode ~ lam^-3: trust it for lam >~ 0.05.
    """
    J = j + 2.0 - omega
    k, b = 2.0 / (gamma + 1.0), (gamma + 1.0) / (gamma - 1.0)
    z = 8.0 / (J * J * (gamma + 1.0))

    def rhs(x, y):
        lam = math.exp(x)
        f, g, h = np.exp(y[:3])
        d = k * f - lam
        a = np.array([[k * g, d, 0.0], [d, 0.0, 1.0 / (b * g)], [0.0, -gamma * d / g, d / h]])
        r = np.array([omega * g - k * (j - 1) * g * f / lam, -(1.0 - J / 2.0) * f, j - gamma * omega])
        fp, gp, hp = np.linalg.solve(a, r)
        v = k * (2.0 / J) * f / lam  # V = u t / r
        return [lam * fp / f, lam * gp / g, lam * hp / h, -b * g * v * v * lam ** (j + 2), -z * h * lam**j]

    t_eval = None if lam_eval is None else np.log(lam_eval)
    sol = solve_ivp(rhs, (0.0, math.log(lam_min)), [0, 0, 0, 0, 0], method="DOP853",
                    rtol=1e-12, atol=1e-15, t_eval=t_eval)
    assert sol.status == 0
    return sol


def radial_integral(values_at, a, b, nu, panels=40, order=20):
    """Full-angle integral of f(r) over a < r < b: sum of A_nu r^nu f(r) dr.

    Composite Gauss-Legendre in y with r = a + (b - a) y^3, which smooths the
    algebraic behaviour at the inner end (centre or vacuum boundary).
    """
    x, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(0.0, 1.0, panels + 1)
    y = (0.5 * (edges[1:, None] - edges[:-1, None]) * x + 0.5 * (edges[1:, None] + edges[:-1, None])).ravel()
    wy = (0.5 * (edges[1:, None] - edges[:-1, None]) * w).ravel()
    r = a + (b - a) * y**3
    jac = 3.0 * (b - a) * y**2
    angle = 2.0 if nu == 0 else (2.0 * math.pi if nu == 1 else 4.0 * math.pi)
    return angle * np.sum(wy * jac * r**nu * values_at(r))


def total_energy_and_mass(s, t):
    r2 = s.shock_radius(t)
    inner = s.jumps(t).get("vacuum_boundary", 0.0)

    def energy(r):
        sol = s(r, t)
        out = 0.5 * sol.density * sol.velocity**2 + sol.pressure / (s.gamma - 1.0)
        return out[np.argsort(np.argsort(r))]

    def mass(r):
        sol = s(r, t)
        return sol.density[np.argsort(np.argsort(r))]

    return radial_integral(energy, inner, r2, s.nu), radial_integral(mass, inner, r2, s.nu)


def half_unit(printed: str) -> float:
    mantissa = printed.lower().split("e")[0]
    exponent = int(printed.lower().split("e")[1]) if "e" in printed.lower() else 0
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    return 0.5 * 10.0 ** (exponent - decimals) * (1 + 1e-9)


# ------------------------------------------------------------ registry
def test_registered_and_defaults():
    assert SOLVERS["sedov"] is SedovSolver
    s = SedovSolver()
    assert (s.geometry, s.gamma, s.energy, s.rho0, s.p0, s.omega) == ("spherical", 1.4, 1.0, 1.0, 0.0, 0.0)
    assert s.case == STANDARD


# ------------------------------------------- Kamm (2000) Tables 1-3 profiles
# lambda, V, f, g, h (Kamm's columns), gamma = 1.4, omega = 0
KAMM_TABLES = {
    1: [  # planar, Table 1
        (0.9797, 0.5500, 0.9699, 0.8620, 0.9159), (0.9420, 0.5400, 0.9157, 0.6662, 0.7917),
        (0.9013, 0.5300, 0.8598, 0.5159, 0.6922), (0.8565, 0.5200, 0.8017, 0.3981, 0.6119),
        (0.8050, 0.5100, 0.7390, 0.3020, 0.5458), (0.7419, 0.5000, 0.6677, 0.2201, 0.4905),
        (0.7029, 0.4950, 0.6263, 0.1823, 0.4661), (0.6553, 0.4900, 0.5780, 0.1453, 0.4437),
        (0.5925, 0.4850, 0.5173, 0.1075, 0.4230), (0.5396, 0.4820, 0.4682, 0.0826, 0.4112),
        (0.4912, 0.4800, 0.4244, 0.0641, 0.4037), (0.4589, 0.4790, 0.3957, 0.0535, 0.4001),
        (0.4161, 0.4780, 0.3580, 0.0415, 0.3964), (0.3480, 0.4770, 0.2988, 0.0263, 0.3929),
        (0.2810, 0.4765, 0.2410, 0.0153, 0.3911), (0.2320, 0.4763, 0.1989, 0.0095, 0.3905),
        (0.1680, 0.4762, 0.1440, 0.0042, 0.3901), (0.1040, 0.4762, 0.0891, 0.0013, 0.3900),
    ],
    2: [  # cylindrical, Table 2
        (0.9998, 0.4166, 0.9996, 0.9972, 0.9984), (0.9802, 0.4100, 0.9645, 0.7651, 0.8658),
        (0.9644, 0.4050, 0.9374, 0.6281, 0.7829), (0.9476, 0.4000, 0.9097, 0.5161, 0.7122),
        (0.9295, 0.3950, 0.8812, 0.4233, 0.6513), (0.9096, 0.3900, 0.8514, 0.3450, 0.5982),
        (0.8725, 0.3820, 0.7999, 0.2427, 0.5266), (0.8442, 0.3770, 0.7638, 0.1892, 0.4884),
        (0.8094, 0.3720, 0.7226, 0.1415, 0.4545), (0.7629, 0.3670, 0.6720, 0.0974, 0.4241),
        (0.7242, 0.3640, 0.6327, 0.0718, 0.4074), (0.6894, 0.3620, 0.5990, 0.0545, 0.3969),
        (0.6390, 0.3600, 0.5521, 0.0362, 0.3867), (0.5745, 0.3585, 0.4943, 0.0208, 0.3794),
        (0.5180, 0.3578, 0.4448, 0.0123, 0.3760), (0.4748, 0.3575, 0.4074, 0.0079, 0.3746),
        (0.4222, 0.3573, 0.3620, 0.0044, 0.3737), (0.3654, 0.3572, 0.3133, 0.0021, 0.3732),
        (0.3000, 0.3572, 0.2572, 0.0008, 0.3730), (0.2500, 0.3571, 0.2143, 0.0003, 0.3729),
        (0.2000, 0.3571, 0.1714, 0.0001, 0.3729), (0.1500, 0.3571, 0.1286, 0.0000, 0.3729),
        (0.1000, 0.3571, 0.0857, 0.0000, 0.3729),
    ],
    3: [  # spherical, Table 3
        (0.9913, 0.3300, 0.9814, 0.8388, 0.9116), (0.9773, 0.3250, 0.9529, 0.6454, 0.7992),
        (0.9622, 0.3200, 0.9238, 0.4984, 0.7082), (0.9342, 0.3120, 0.8745, 0.3248, 0.5929),
        (0.9080, 0.3060, 0.8335, 0.2275, 0.5238), (0.8747, 0.3000, 0.7872, 0.1508, 0.4674),
        (0.8359, 0.2950, 0.7398, 0.0968, 0.4273), (0.7950, 0.2915, 0.6952, 0.0620, 0.4021),
        (0.7493, 0.2890, 0.6497, 0.0379, 0.3857), (0.6788, 0.2870, 0.5844, 0.0174, 0.3732),
        (0.5794, 0.2860, 0.4971, 0.0052, 0.3672), (0.4560, 0.2857, 0.3909, 0.0009, 0.3656),
        (0.3600, 0.2857, 0.3086, 0.0001, 0.3655), (0.2960, 0.2857, 0.2537, 0.0000, 0.3655),
        (0.2000, 0.2857, 0.1714, 0.0000, 0.3655), (0.1040, 0.2857, 0.0891, 0.0000, 0.3655),
    ],
}


@pytest.mark.parametrize("j", [1, 2, 3])
def test_kamm_profile_tables(j):
    """f, g, h at Kamm's lambdas to his 4 digits (+ rounding of the tabulated lambda)."""
    table = np.array(KAMM_TABLES[j])
    s = SedovSolver(geometry=GEOMETRY[j])
    f, g, h = s.self_similar(table[:, 0])
    v = s.v2 * f / table[:, 0]  # V = u t / r
    for computed, column in zip((v, f, g, h), (1, 2, 3, 4)):
        np.testing.assert_allclose(computed, table[:, column], rtol=0, atol=1.5e-4)


# -------------------------------------- Kamm & Timmes Tables 4 and 5 (omega = 0)
KT_TABLE_4 = {  # j: (J1, J2, alpha) as printed; planar alpha for one side of the slab
    1: ("0.197928", "0.175834", "0.538548"),
    2: ("6.54053e-2", "4.95650e-2", "0.984041"),
    3: ("2.96269e-2", "2.11647e-2", "0.851060"),
}
KT_TABLE_5 = {  # j: (E0, rho2, u2, e2, p2) at t = 1; E0 for one side of the slab when planar
    1: ("0.0673185", "6.0", "2.77778e-1", "3.85802e-2", "9.25926e-2"),
    2: ("0.311357", "6.0", "3.12500e-1", "4.88281e-2", "1.17188e-1"),
    3: ("0.851072", "6.0", "3.33334e-1", "5.55559e-2", "1.33334e-1"),
}


@pytest.mark.parametrize("j", [1, 2, 3])
def test_kamm_timmes_table_4(j):
    s = SedovSolver(geometry=GEOMETRY[j])
    j1, j2, alpha = KT_TABLE_4[j]
    assert abs(s.j1 - float(j1)) <= half_unit(j1)
    # K&T's J2 carries their quadrature error at the centre (module docstring)
    assert s.j2 == pytest.approx(float(j2), rel=5e-4) and s.j2 > float(j2)
    one_side = s.alpha / 2.0 if j == 1 else s.alpha
    assert one_side == pytest.approx(float(alpha), rel=5e-4)


def test_spherical_alpha_is_the_standard_value():
    """alpha = 0.851072 (Kamm 2000, ExactPack): E0 = 0.851072 puts the shock at r = 1 at t = 1."""
    s = SedovSolver(energy=0.851072)
    assert s.alpha == pytest.approx(0.851072, abs=5e-7)
    assert s.shock_radius(1.0) == pytest.approx(1.0, abs=2e-7)


def test_spherical_similarity_constant_at_five_thirds():
    """xi0 = alpha^(-1/5) = 1.15167 for gamma = 5/3 (Ostriker & McKee 1988, Rev. Mod. Phys. 60, 1)."""
    assert SedovSolver(gamma=5.0 / 3.0).alpha ** -0.2 == pytest.approx(1.15167, abs=5e-6)


@pytest.mark.parametrize("j", [1, 2, 3])
def test_kamm_timmes_table_5_postshock_states(j):
    """Post-shock state at K&T's own shock radius, r2 = (E0 / alpha_KT)^(1/(j+2)) at t = 1.

    K&T's Table 5 is evaluated at their alpha (Table 4): r2 = 0.4999996, 0.750002,
    1.0000028 rather than 0.5, 0.75, 1 (hence u2 = 0.333334, not 1/3, for the sphere).
    """
    r2 = (float(KT_TABLE_5[j][0]) / float(KT_TABLE_4[j][2])) ** (1.0 / (j + 2))
    check_table_postshock(SedovSolver(geometry=GEOMETRY[j]), j, 0.0, r2, KT_TABLE_5[j][1:])
    # the profile at the shock is that state
    s = SedovSolver(geometry=GEOMETRY[j])
    info, sol = s.info(1.0), s([s.shock_radius(1.0)], 1.0)
    assert sol.density[0] == pytest.approx(info["postshock_density"], rel=1e-14)
    assert sol.velocity[0] == pytest.approx(info["postshock_velocity"], rel=1e-14)
    assert sol.pressure[0] == pytest.approx(info["postshock_pressure"], rel=1e-14)


# ------------------------------ Kamm & Timmes Tables 6-9: singular and vacuum
@pytest.mark.parametrize(
    "j, omega, alpha, r2, rho2, u2, e2, p2",
    [  # Tables 6 and 7 (singular); K&T print omega rounded: 1.66667 = 5/3, 2.33333 = 7/3
        (2, 5.0 / 3.0, "4.80856", 0.75, "9.69131", "5.35714e-1", "1.43495e-1", "5.56261e-1"),
        (3, 7.0 / 3.0, "4.90874", 1.0, "6.00000", "6.25000e-1", "1.95313e-1", "4.68750e-1"),
    ],
)
def test_kamm_timmes_singular_cases(j, omega, alpha, r2, rho2, u2, e2, p2):
    s = SedovSolver(geometry=GEOMETRY[j], omega=omega)
    assert s.case == SINGULAR and s.info(1.0)["case"] == 1.0
    # K&T print 4.90875 for the spherical case; their closed form (eq. 81), exact
    # here, is 8 pi (g+1) / ((g-1) 3 (3g-1)^2) = 4.908738...
    assert abs(s.alpha - float(alpha)) <= half_unit(alpha)
    closed = 2 * (4 * math.pi if j == 3 else 2 * math.pi) * 2.4 / (0.4 * j * (0.4 * j + 2) ** 2)
    assert s.alpha == pytest.approx(closed, rel=1e-14)
    check_table_postshock(s, j, omega, r2, (rho2, u2, e2, p2))
    # the singular profiles: u/u2 = lambda, rho/rho2 = lambda^(j-2), p/p2 = lambda^j
    lam = np.array([0.0, 0.1, 0.5, 0.9, 1.0])
    f, g, h = s.self_similar(lam)
    np.testing.assert_allclose(f, lam, rtol=1e-15)
    np.testing.assert_allclose(g, lam ** (j - 2), rtol=1e-15)
    np.testing.assert_allclose(h, lam**j, rtol=1e-15)


@pytest.mark.parametrize(
    "j, omega, j1, j2, alpha, r_v, r2, rho2, u2, e2, p2",
    [  # Tables 8 and 9 (vacuum).  K&T's cylindrical r_v entry, 0.154090, is
        # lambda_v (r_v = 0.75 lambda_v = 0.115568), as ExactPack's tests note.
        (2, 1.7, "0.856238", "0.158561", "5.18062", "0.115568", 0.75,
         "9.78469", "5.43478e-1", "1.47684e-1", "5.78018e-1"),
        (3, 2.4, "0.454265", "8.28391e-2", "5.45670", "0.272644", 1.0,
         "6.00000", "6.41026e-1", "2.05457e-1", "4.93097e-1"),
    ],
)
def test_kamm_timmes_vacuum_cases(j, omega, j1, j2, alpha, r_v, r2, rho2, u2, e2, p2):
    s = SedovSolver(geometry=GEOMETRY[j], omega=omega)
    assert s.case == VACUUM and s.info(1.0)["case"] == 2.0
    for value, printed in ((s.j1, j1), (s.j2, j2), (s.alpha, alpha)):
        assert abs(value - float(printed)) <= half_unit(printed), (value, printed)
    assert abs(s.lambda_vacuum * r2 - float(r_v)) <= half_unit(r_v)
    check_table_postshock(s, j, omega, r2, (rho2, u2, e2, p2))
    t_s = 1.0
    # vacuum inside lambda_v, gas outside
    rv, shock = s.jumps(t_s)["vacuum_boundary"], s.jumps(t_s)["shock"]
    sol = s(np.array([0.0, 0.5 * rv, 0.999 * rv, 1.001 * rv, 0.5 * (rv + shock)]), t_s)
    assert np.all(sol.density[:3] == 0) and np.all(sol.pressure[:3] == 0) and np.all(sol.velocity[:3] == 0)
    assert np.all(sol.density[3:] > 0) and np.all(sol.pressure[3:] > 0)


def check_table_postshock(s, j, omega, r2, printed_state):
    """Energy putting the shock at r2 at t = 1, then compare rho2, u2, e2, p2 with K&T."""
    s2 = SedovSolver(geometry=s.geometry, omega=omega, energy=s.alpha * r2 ** (j + 2 - omega))
    info = s2.info(1.0)
    assert info["shock_radius"] == pytest.approx(r2, rel=1e-14)
    computed = (info["postshock_density"], info["postshock_velocity"],
                info["postshock_pressure"] / (0.4 * info["postshock_density"]), info["postshock_pressure"])
    for value, printed in zip(computed, printed_state):
        assert abs(value - float(printed)) <= half_unit(printed), (value, printed)


# ------------------------------------------------ independent ODE integration
ODE_CASES = [(j, g, 0.0) for j in (1, 2, 3) for g in (1.2, 1.4, 5.0 / 3.0, 2.0, 3.0)]
ODE_CASES += [(3, 1.4, 1.8), (3, 1.4, 1.8 + 1e-7), (2, 1.4, 1.2), (1, 1.4, 0.5), (2, 1.4, 1.7), (3, 1.4, 2.4),
              (3, 2.0 + 1e-6, 0.0), (3, 8.0, 0.0), (3, 6.9, 0.0)]


@pytest.mark.parametrize("j, gamma, omega", ODE_CASES)
def test_against_ode_integration(j, gamma, omega):
    """Closed form vs. an ODE integration: profiles to 1e-8, J1 and J2 to 1e-10 (not vacuum).

    gamma = 2 (omega = 0) and omega = 1.8 (gamma = 1.4) are the degenerate
    omega_3 = j (2 - gamma) cases, where the exponents a4, a5 diverge and the
    regularised form is used.
    """
    s = SedovSolver(geometry=GEOMETRY[j], gamma=gamma, omega=omega)
    lam = np.array([0.9999, 0.99, 0.9, 0.7, 0.5, 0.3, 0.2, 0.1, 0.05])
    lam = lam[lam > 1.2 * s.lambda_vacuum]
    ode = sedov_ode(j, gamma, omega, lam_eval=lam, lam_min=max(0.04, 1.1 * s.lambda_vacuum))
    np.testing.assert_allclose(np.array(s.self_similar(lam)), np.exp(ode.y[:3]), rtol=1e-8)
    if s.case == VACUUM:
        return  # the ODE is singular at the vacuum boundary; J1, J2 are checked against K&T
    lam_min = 1e-4
    full = sedov_ode(j, gamma, omega, lam_min=lam_min)
    j1, j2 = full.y[3, -1], full.y[4, -1]
    # the centre below 1e-4: h ~ h(0) and g ~ 0
    j2 += 8.0 / ((j + 2 - omega) ** 2 * (gamma + 1)) * math.exp(full.y[2, -1]) * lam_min**j / j
    assert s.j1 == pytest.approx(j1, rel=1e-10)
    assert s.j2 == pytest.approx(j2, rel=1e-10)


# ----------------------------------------------------------- invariants
@pytest.mark.parametrize(
    "geometry, gamma, omega",
    [(g, gam, 0.0) for g in GEOMETRIES for gam in (1.4, 5.0 / 3.0, 2.0)]
    + [("spherical", 1.1, 0.0), ("spherical", 8.0, 0.0), ("cylindrical", 1.4, 1.7), ("spherical", 1.4, 2.4),
       ("spherical", 1.4, 1.0), ("planar", 3.0, 0.5)],
)
def test_energy_and_mass_of_the_profiles(geometry, gamma, omega):
    """Quadrature of the returned profiles over r: energy = E0, mass = swept-up mass."""
    s = SedovSolver(geometry=geometry, gamma=gamma, omega=omega, energy=2.5, rho0=0.7)
    t = 0.3
    energy, mass = total_energy_and_mass(s, t)
    r2 = s.shock_radius(t)
    j = s.nu + 1
    angle = 2.0 if s.nu == 0 else (2.0 * math.pi if s.nu == 1 else 4.0 * math.pi)
    assert energy == pytest.approx(2.5, rel=1e-10)
    assert mass == pytest.approx(angle * 0.7 * r2 ** (j - omega) / (j - omega), rel=1e-10)


@pytest.mark.parametrize("geometry, gamma, omega", [("planar", 1.4, 0.0), ("cylindrical", 5.0 / 3.0, 0.0),
                                                    ("spherical", 1.4, 0.0), ("spherical", 1.4, 2.4),
                                                    ("spherical", 7.0, 0.0), ("spherical", 3.0, 1.0)])
def test_rankine_hugoniot_at_the_shock(geometry, gamma, omega):
    """Mass, momentum and energy fluxes through the shock, cold gas ahead (strong shock)."""
    s = SedovSolver(geometry=geometry, gamma=gamma, omega=omega, energy=3.0, rho0=2.0)
    t = 0.7
    info = s.info(t)
    r2, speed = info["shock_radius"], info["shock_speed"]
    behind = s([r2], t)
    rho1 = 2.0 * r2 ** (-omega)
    ahead = s([r2 * (1 + 1e-12)], t)
    assert ahead.density[0] == pytest.approx(rho1, rel=1e-10) and ahead.pressure[0] == 0
    rho, u, p, e = behind.density[0], behind.velocity[0], behind.pressure[0], behind.specific_internal_energy[0]
    w = u - speed
    assert rho * w == pytest.approx(-rho1 * speed, rel=1e-13)
    assert rho * w * w + p == pytest.approx(rho1 * speed**2, rel=1e-13)
    assert rho * w * (e + p / rho + 0.5 * w * w) == pytest.approx(-rho1 * speed * 0.5 * speed**2, rel=1e-13)
    assert rho / rho1 == pytest.approx((gamma + 1) / (gamma - 1), rel=1e-14)
    # the shock moves as r2 ~ t^(2/J): speed = 2 r2 / (J t)
    dt = 1e-6 * t
    assert speed == pytest.approx((s.shock_radius(t + dt) - s.shock_radius(t - dt)) / (2 * dt), rel=1e-8)


@pytest.mark.parametrize("j, gamma", [(1, 1.4), (2, 1.4), (3, 1.4), (3, 5.0 / 3.0), (3, 1.05)])
def test_centre_asymptotics(j, gamma):
    """Near the centre: rho ~ lambda^(j/(gamma-1)), u/u2 -> (g+1)/(2g) lambda, p -> p(0), e -> inf."""
    s = SedovSolver(geometry=GEOMETRY[j], gamma=gamma)
    lam = np.array([1e-300, 1e-200, 1e-100, 1e-20])
    f, g, h = s.self_similar(lam)
    log_g = np.log(np.maximum(g, 1e-320))
    if np.all(g[2:] > 0):
        slope = (log_g[3] - log_g[2]) / (math.log(lam[3]) - math.log(lam[2]))
        assert slope == pytest.approx(j / (gamma - 1), rel=1e-10)
    np.testing.assert_allclose(f / lam, (gamma + 1) / (2 * gamma), rtol=1e-12)
    f0, g0, h0 = s.self_similar([0.0])
    assert f0[0] == 0 and g0[0] == 0 and 0 < h0[0] < 1
    np.testing.assert_allclose(h, h0[0], rtol=1e-12)
    # e ~ lambda^(-j/(gamma-1)): representable down to about lambda = 10^(-300 (gamma-1)/j)
    lam_e = 10.0 ** (-np.array([200.0, 50.0]) * (gamma - 1) / j)
    sol = s(np.concatenate([[0.0], lam_e]) * s.shock_radius(1.0), 1.0)
    assert sol.specific_internal_energy[0] == math.inf
    assert np.all(np.isfinite(sol.specific_internal_energy[1:])) and np.all(sol.specific_internal_energy[1:] > 0)
    assert np.all(np.diff(sol.specific_internal_energy[1:]) < 0)


def test_singular_and_vacuum_for_uniform_density():
    """omega = 0, spherical: standard below gamma = 7, singular at 7, vacuum above; continuous."""
    lam = np.array([0.2, 0.5, 0.8, 0.95])
    below, at, above = (SedovSolver(gamma=g) for g in (7.0 - 1e-6, 7.0, 7.0 + 1e-6))
    assert (below.case, at.case, above.case) == (STANDARD, SINGULAR, VACUUM)
    for other in (below, above):
        np.testing.assert_allclose(np.array(other.self_similar(lam)), np.array(at.self_similar(lam)), rtol=1e-5)
        assert other.alpha == pytest.approx(at.alpha, rel=1e-5)
    vac = SedovSolver(gamma=8.0)
    assert vac.case == VACUUM and 0.1 < vac.lambda_vacuum < 0.9
    assert set(vac.jumps(1.0)) == {"shock", "vacuum_boundary"}
    assert set(below.jumps(1.0)) == {"shock"}


def test_paper_set_up_shock_radius():
    """The paper's point explosion: rho 1, e = 1e7 in r < 0.1 (gamma 1.4), t = 0.5."""
    e0 = 1e7 * 4.0 / 3.0 * math.pi * 0.1**3
    s = SedovSolver(energy=e0)
    r_s = s.jumps(0.5)["shock"]
    assert r_s == pytest.approx((e0 * 0.25 / 0.851072) ** 0.2, rel=1e-7)
    assert r_s == pytest.approx(6.5768, abs=5e-5)
    assert r_s < 20.0  # inside the paper's wall
    assert s.info(0.5)["postshock_density"] == pytest.approx(6.0, rel=1e-14)


def test_planar_profiles_are_symmetric():
    s = SedovSolver(geometry="planar")
    x = np.linspace(0.05, 1.5, 30)
    right, left = s(x, 1.0), s(-x, 1.0)
    np.testing.assert_array_equal(left.density[::-1], right.density)
    np.testing.assert_array_equal(left.velocity[::-1], -right.velocity)
    with pytest.raises(ValueError):
        SedovSolver(geometry="spherical")([-0.1], 1.0)


def test_ambient_pressure_and_time_zero():
    s = SedovSolver(p0=1e-6)
    t = 1.0
    r2 = s.shock_radius(t)
    sol = s([0.5 * r2, 2.0 * r2], t)
    assert sol.pressure[1] == 1e-6 and sol.specific_internal_energy[1] == pytest.approx(2.5e-6)
    assert s.info(t)["ambient_to_postshock_pressure"] == pytest.approx(1e-6 / s.info(t)["postshock_pressure"])
    at_zero = s([0.0, 0.5], 0.0)
    np.testing.assert_array_equal(at_zero.density, [1.0, 1.0])
    assert s.jumps(0.0)["shock"] == 0.0
    with pytest.raises(ValueError):
        s([0.5], -1.0)


@pytest.mark.parametrize(
    "kwargs",
    [{"gamma": 1.0}, {"energy": 0.0}, {"energy": -1.0}, {"rho0": 0.0}, {"p0": -1.0}, {"omega": -0.5},
     {"omega": 3.0}, {"geometry": "planar", "omega": 1.0}, {"geometry": "conical"}, {"nu": 2},
     {"omega": (2 * 0.4 + 3) / 1.4}],  # the degenerate omega where 2(g-1) + j - g omega = 0
)
def test_bad_inputs_rejected(kwargs):
    with pytest.raises(ValueError):
        SedovSolver(**kwargs)
