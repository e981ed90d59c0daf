"""Riemann solvers of the grid solvers: published star states, jump conditions, consistency."""

import math

import numpy as np
import pytest

from sph1d.reference.riemann import (
    EXACT,
    HLLC,
    IDEAL,
    ISOTHERMAL,
    exact_star,
    face_fluxes,
    godunov_flux,
    hllc_star,
    isothermal_exact_star,
    star_state,
    wall_pressure,
)

# Toro (2009), Table 4.3 (gamma = 1.4): (rho, u, P) left and right, then P*, u*
TORO_TESTS = [
    ((1.0, 0.0, 1.0, 0.125, 0.0, 0.1), 0.30313, 0.92745),
    ((1.0, -2.0, 0.4, 1.0, 2.0, 0.4), 0.00189, 0.0),
    ((1.0, 0.0, 1000.0, 1.0, 0.0, 0.01), 460.894, 19.5975),
    ((1.0, 0.0, 0.01, 1.0, 0.0, 100.0), 46.0950, -6.19633),
    ((5.99924, 19.5975, 460.894, 5.99242, -6.19633, 46.0950), 1691.64, 8.68975),
]


def flux(eos, solver, gamma, csq, left, right, with_pressure=False):
    """Fluxes (and, if asked, the face pressure) of a single face through the array kernel."""
    arrays = [np.array([q], dtype=float) for q in (*left, *right)]
    out = [np.zeros(1) for _ in range(4)]
    face_fluxes(eos, solver, gamma, csq, *arrays, *out)
    values = tuple(float(q[0]) for q in out)
    return values if with_pressure else values[:3]


def physical_flux(r, u, p, gamma):
    return r * u, r * u * u + p, u * (p / (gamma - 1) + 0.5 * r * u * u + p)


@pytest.mark.parametrize("states, p_star, u_star", TORO_TESTS)
def test_exact_star_state_matches_toro(states, p_star, u_star):
    p, u = exact_star(*states, 1.4)
    assert p == pytest.approx(p_star, rel=2e-5, abs=1e-5)
    assert u == pytest.approx(u_star, rel=2e-5, abs=1e-5)


@pytest.mark.parametrize("states, p_star, u_star", TORO_TESTS)
def test_exact_star_state_does_not_depend_on_the_start(states, p_star, u_star):
    reference = exact_star(*states, 1.4)
    for guess in (1e-6, 0.5, 3e3):
        assert exact_star(*states, 1.4, guess) == pytest.approx(reference, rel=1e-12, abs=1e-14)


def test_cold_collision_gives_the_planar_noh_pressure():
    # two cold streams (P = 0) meeting at speed 1 each: a strong shock, P* = rho u (u_s + u) with u_s = (gamma-1)/2 u
    gamma = 5.0 / 3.0
    p, u = exact_star(1.0, 1.0, 0.0, 1.0, -1.0, 0.0, gamma)
    assert p == pytest.approx(4.0 / 3.0, rel=1e-12)
    assert u == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("left, right", [((1.0, 0.0, 0.1, 0.1), (0.3, 0.5, 0.1, 0.1)), ((2.0, 1.0, 1.0, 0.0), (1.0, -1.0, 1.0, 0.0))])
def test_isothermal_star_state_satisfies_the_wave_relations(left, right):
    """Across an isothermal shock the Rankine-Hugoniot conditions hold; across a fan u + c ln(rho) is constant."""
    csq = 0.7
    c = math.sqrt(csq)
    (rl, ul, *_), (rr, ur, *_) = left, right
    rs, us = isothermal_exact_star(rl, ul, rr, ur, csq)
    for rk, uk, side in ((rl, ul, -1), (rr, ur, 1)):
        if rs > rk:  # shock: mass and momentum flux continuous in its frame
            speed = (rs * us - rk * uk) / (rs - rk)
            assert rk * (uk - speed) == pytest.approx(rs * (us - speed), rel=1e-12)
            assert rk * (uk - speed) ** 2 + csq * rk == pytest.approx(rs * (us - speed) ** 2 + csq * rs, rel=1e-12)
        else:  # rarefaction: the Riemann invariant of the other family
            assert uk - side * c * math.log(rk) == pytest.approx(us - side * c * math.log(rs), rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("eos, solver", [(IDEAL, HLLC), (IDEAL, EXACT), (ISOTHERMAL, HLLC), (ISOTHERMAL, EXACT)])
def test_equal_states_give_the_physical_flux_exactly(eos, solver):
    gamma, csq = 1.4, 0.81
    for r, u, p in ((1.3, 0.0, 0.7), (0.4, 2.5, 0.3), (2.0, -3.0, 1.1)):
        if eos == ISOTHERMAL:
            p = csq * r
        expected = physical_flux(r, u, p, gamma)
        if eos == ISOTHERMAL:
            expected = (expected[0], expected[1], 0.0)
        got = flux(eos, solver, gamma, csq, (r, u, p), (r, u, p))
        if u == 0.0:
            assert got == expected  # gas at rest: bit for bit
        else:
            assert got == pytest.approx(expected, rel=1e-14)


def test_hllc_fluxes_agree_with_the_exact_flux_on_weak_waves():
    """For nearly equal states all consistent solvers agree to second order in the jump."""
    gamma = 1.4
    base = np.array([1.0, 0.3, 1.0])
    for eps in (1e-2, 1e-3):
        left = tuple(base)
        right = tuple(base * (1 + eps * np.array([1.0, -2.0, 1.5])))
        exact = np.array(godunov_flux(*left, *right, gamma))
        hllc = np.array(flux(IDEAL, HLLC, gamma, 0.0, left, right))
        assert np.max(np.abs(hllc - exact)) < 10 * eps**2


@pytest.mark.parametrize("eos, solver", [(IDEAL, HLLC), (IDEAL, EXACT), (ISOTHERMAL, HLLC), (ISOTHERMAL, EXACT)])
def test_wall_pressure_is_the_mirror_problem_and_moves_with_the_wall(eos, solver):
    gamma, csq = 1.4, 0.5
    r, u, p = 1.2, 0.4, 0.9 if eos == IDEAL else 0.5 * 1.2
    for wall in (0.0, 0.3, -0.8):
        ps = wall_pressure(eos, solver, gamma, csq, r, u, p, wall, 1)
        ps_mirror, us = star_state(eos, solver, gamma, csq, r, u, p, r, 2 * wall - u, p)
        assert ps == ps_mirror
        assert us == pytest.approx(wall, abs=1e-12)
        # gas moving into the wall is compressed, gas leaving it expands
        assert (ps > p) == (u > wall)


def test_hllc_star_is_exact_for_equal_pressures_and_velocities():
    """A contact at rest or in uniform motion is a fixed point of the acoustic HLLC form."""
    for u in (0.0, 1.7):
        p, us = hllc_star(1.0, u, 0.6, 0.2, u, 0.6, 1.4)
        assert us == u and p == 0.6


@pytest.mark.parametrize("eos, solver", [(IDEAL, HLLC), (IDEAL, EXACT), (ISOTHERMAL, HLLC), (ISOTHERMAL, EXACT)])
def test_face_pressure_is_the_star_pressure_of_a_stagnant_face(eos, solver):
    """Colliding or separating mirror states: the face state is at rest, its pressure the wall pressure."""
    gamma, csq = 1.4, 0.5
    for u in (0.6, -0.3):
        r, p = 1.2, (0.9 if eos == IDEAL else csq * 1.2)
        fm, fp, fe, pf = flux(eos, solver, gamma, csq, (r, u, p), (r, -u, p), with_pressure=True)
        wall = wall_pressure(eos, solver, gamma, csq, r, u, p, 0.0, 1)
        assert fm == pytest.approx(0.0, abs=1e-12)
        assert pf == pytest.approx(wall, rel=1e-12)
        assert fp == pytest.approx(pf, rel=1e-12)  # no momentum is carried across, only pressure
