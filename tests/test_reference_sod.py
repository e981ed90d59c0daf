"""Planar Sod shock tube on every grid scheme against the exact Riemann solution.

The exact solution is computed here independently of the package (pressure
function root by bracketing, Toro 2009, ch. 4), and averaged over each cell
(the Lagrangian cells where they are at the final time) by a 32-point
midpoint rule.  The L1 errors measured at the time of writing (density,
length measure) are listed in docs/reference.md; the bounds below are
round numbers above them, and the errors must fall with resolution at the
rates expected on discontinuous solutions.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from sph1d.reference import SCHEMES, Region, solve

GAMMA = 1.4
LEFT = (1.0, 0.0, 1.0)
RIGHT = (0.125, 0.0, 0.1)
X0 = 0.5
T_END = 0.2


def exact_sod(x, t, left=LEFT, right=RIGHT, gamma=GAMMA, x0=X0):
    """Exact (rho, u, P) of the Riemann problem at points x, time t (no vacuum)."""
    (rl, ul, pl), (rr, ur, pr) = left, right
    cl, cr = np.sqrt(gamma * pl / rl), np.sqrt(gamma * pr / rr)

    def f(p, rk, pk, ck):
        if p > pk:
            a, b = 2 / ((gamma + 1) * rk), (gamma - 1) / (gamma + 1) * pk
            return (p - pk) * np.sqrt(a / (p + b))
        return 2 * ck / (gamma - 1) * ((p / pk) ** ((gamma - 1) / (2 * gamma)) - 1)

    ps = brentq(lambda p: f(p, rl, pl, cl) + f(p, rr, pr, cr) + ur - ul, 1e-12, 1e4, xtol=1e-15, rtol=1e-15)
    us = 0.5 * (ul + ur) + 0.5 * (f(ps, rr, pr, cr) - f(ps, rl, pl, cl))
    s = (np.asarray(x, dtype=float) - x0) / t
    rho, u, p = np.empty_like(s), np.empty_like(s), np.empty_like(s)
    g = (gamma - 1) / (gamma + 1)
    for side, (rk, uk, pk, ck), sign in ((s < us, (rl, ul, pl, cl), 1.0), (s >= us, (rr, ur, pr, cr), -1.0)):
        # mirror the right side onto a left-facing wave: x -> -x, u -> -u
        xi, uk_, us_ = sign * s[side], sign * uk, sign * us
        r_, v_, p_ = np.empty_like(xi), np.empty_like(xi), np.empty_like(xi)
        if ps > pk:
            shock = uk_ - ck * np.sqrt((gamma + 1) / (2 * gamma) * ps / pk + (gamma - 1) / (2 * gamma))
            ahead = xi < shock
            r_[ahead], v_[ahead], p_[ahead] = rk, uk_, pk
            r_[~ahead], v_[~ahead], p_[~ahead] = rk * (ps / pk + g) / (g * ps / pk + 1), us_, ps
        else:
            cs = ck * (ps / pk) ** ((gamma - 1) / (2 * gamma))
            head, tail = uk_ - ck, us_ - cs
            ahead, star = xi < head, xi > tail
            fan = ~ahead & ~star
            r_[ahead], v_[ahead], p_[ahead] = rk, uk_, pk
            r_[star], v_[star], p_[star] = rk * (ps / pk) ** (1 / gamma), us_, ps
            w = 2 / (gamma + 1) + (gamma - 1) / ((gamma + 1) * ck) * (uk_ - xi[fan])
            r_[fan] = rk * w ** (2 / (gamma - 1))
            v_[fan] = 2 / (gamma + 1) * (ck + (gamma - 1) / 2 * uk_ + xi[fan])
            p_[fan] = pk * w ** (2 * gamma / (gamma - 1))
        rho[side], u[side], p[side] = r_, sign * v_, p_
    return rho, u, p


def cell_average_error(solution, name, points=32):
    """L1 error (length measure) of a field against the exact cell averages."""
    a, b = solution.edges[:-1], solution.edges[1:]
    frac = (np.arange(points) + 0.5) / points
    x = a[:, None] + (b - a)[:, None] * frac[None, :]
    index = {"density": 0, "velocity": 1, "pressure": 2}[name]
    exact = exact_sod(x.ravel(), solution.t)[index].reshape(x.shape).mean(axis=1)
    return float(np.sum(np.abs(solution.field(name) - exact) * (b - a)))


def run_sod(scheme, n, riemann=None):
    return solve(scheme, geometry="planar", r_min=0.0, r_max=1.0, n_cells=n, riemann=riemann,
                 initial=[Region(X0, *LEFT), Region(1.0, *RIGHT)], gamma=GAMMA, t_end=T_END)


# L1 norms of the error at N = 200, by formal order of the scheme (values measured: docs/reference.md)
SOD_BOUNDS = {
    1: {"density": 0.013, "velocity": 0.022, "pressure": 0.014},
    2: {"density": 0.0035, "velocity": 0.0065, "pressure": 0.0032},
}
# on a solution with a contact the L1 error falls at least like N^(-1/2) (first order) or
# N^(-2/3) (second order): the contact spreads like (D t)^(1/2) with numerical diffusion D ~ h,
# or like (D3 t)^(1/3) with third-order dissipation D3 ~ h^2, and the error is proportional to it
MIN_RATE = {1: 0.5, 2: 2.0 / 3.0}


@pytest.mark.parametrize("riemann", ["hllc", "exact"])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_sod_errors_are_bounded(scheme, riemann):
    solution = run_sod(scheme, 200, riemann)
    for name, bound in SOD_BOUNDS[SCHEMES[scheme].order].items():
        assert cell_average_error(solution, name) < bound, name


@pytest.mark.parametrize("scheme", SCHEMES)
def test_sod_error_falls_with_resolution(scheme):
    errors = [cell_average_error(run_sod(scheme, n), "density") for n in (100, 200, 400)]
    assert errors[0] > errors[1] > errors[2]
    assert np.log2(errors[0] / errors[2]) / 2 > MIN_RATE[SCHEMES[scheme].order]


ISOTHERMAL_BOUNDS = {1: 0.007, 2: 0.0016}  # L1 density error at N = 400 (measured: docs/reference.md)


def isothermal_errors(scheme, c=1.0, left=(1.0, 0.0), right=(0.25, 0.0)):
    """L1 density errors at N = 100, 200, 400 of the isothermal shock tube, and the finest solution."""
    errors = []
    for n in (100, 200, 400):
        sol = solve(scheme, geometry="planar", r_min=0.0, r_max=1.0, n_cells=n, isothermal_sound_speed=c,
                    initial=[Region(X0, *left), Region(1.0, *right)], t_end=T_END)
        a, b = sol.edges[:-1], sol.edges[1:]
        x = a[:, None] + (b - a)[:, None] * ((np.arange(32) + 0.5) / 32)[None, :]
        exact = exact_isothermal(x.ravel(), T_END, left, right, c)[0].reshape(x.shape).mean(axis=1)
        errors.append(float(np.sum(np.abs(sol.density - exact) * (b - a))))
    return errors, sol


@pytest.mark.parametrize("scheme", SCHEMES)
def test_isothermal_shock_tube(scheme):
    """P = c^2 rho, (rho, u) = (1, 0) | (1/4, 0), c = 1: a fan to the left, a shock to the right."""
    errors, sol = isothermal_errors(scheme)
    assert np.allclose(sol.pressure, sol.density, rtol=1e-14)
    assert np.all(np.isnan(sol.specific_internal_energy))
    order = SCHEMES[scheme].order
    assert errors[-1] < ISOTHERMAL_BOUNDS[order]
    assert np.log2(errors[0] / errors[2]) / 2 > MIN_RATE[order]



TORO_STATES = [  # Toro (2009), Table 4.1, tests 1-5 (tests 2 and 4 have waves on both sides of x/t = 0)
    ((1.0, 0.75, 1.0), (0.125, 0.0, 0.1)),
    ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4)),
    ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01)),
    ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950)),
    ((1.0, -19.59745, 1000.0), (1.0, -19.59745, 0.01)),
]


@pytest.mark.parametrize("left, right", TORO_STATES)
def test_godunov_flux_is_the_physical_flux_of_the_exact_state_on_the_axis(left, right):
    from sph1d.reference.riemann import godunov_flux

    r, u, p = (float(q[0]) for q in exact_sod(np.array([X0]), 1.0, left, right))
    expected = (r * u, r * u * u + p, u * (p / (GAMMA - 1) + 0.5 * r * u * u + p))
    scale = max(q[2] + q[0] * q[1] ** 2 for q in (left, right))  # the flux terms cancel down to this size at most
    assert godunov_flux(*left, *right, GAMMA) == pytest.approx(expected, rel=1e-9, abs=1e-11 * scale)


def exact_isothermal(x, t, left, right, c, x0=X0):
    """Exact (rho, u) of the isothermal Riemann problem (no contact; shocks and fans)."""
    (rl, ul), (rr, ur) = left, right

    def f(rs, rk):  # u_K - u* across the wave of side K, as a function of rho*
        return c * (rs - rk) / np.sqrt(rs * rk) if rs > rk else c * np.log(rs / rk)

    rs = brentq(lambda q: f(q, rl) + f(q, rr) + ur - ul, 1e-12, 1e6, xtol=1e-15, rtol=1e-15)
    us = 0.5 * (ul + ur) + 0.5 * (f(rs, rr) - f(rs, rl))
    s = (np.asarray(x, dtype=float) - x0) / t
    rho, u = np.empty_like(s), np.empty_like(s)
    for side, (rk, uk), sign in ((s < us, left, 1.0), (s >= us, right, -1.0)):
        xi, uk_, us_ = sign * s[side], sign * uk, sign * us
        if rs > rk:
            ahead = xi < uk_ - c * np.sqrt(rs / rk)
            r_, v_ = np.where(ahead, rk, rs), np.where(ahead, uk_, us_)
        else:
            ahead, star = xi < uk_ - c, xi > us_ - c
            r_ = np.where(ahead, rk, np.where(star, rs, rk * np.exp((uk_ - xi - c) / c)))
            v_ = np.where(ahead, uk_, np.where(star, us_, xi + c))
        rho[side], u[side] = r_, sign * v_
    return rho, u


if __name__ == "__main__":  # print the measured errors quoted in docs/reference.md
    print("Sod, t = 0.2: L1 errors at N = 200 (density, velocity, pressure), then density at N = 100, 200, 400")
    for name in SCHEMES:
        for riemann in ("hllc", "exact"):
            sol = run_sod(name, 200, riemann)
            print(f"  {name:10s} {riemann:6s}", " ".join(f"{cell_average_error(sol, q):.3e}"
                                                      for q in ("density", "velocity", "pressure")))
        e = [cell_average_error(run_sod(name, n), "density") for n in (100, 200, 400)]
        print(f"  {name:10s} default", " ".join(f"{x:.3e}" for x in e), f"rate {np.log2(e[0] / e[2]) / 2:.2f}")
    print("isothermal shock tube: L1 density errors at N = 100, 200, 400")
    for name in SCHEMES:
        e, _ = isothermal_errors(name)
        print(f"  {name:10s}", " ".join(f"{x:.3e}" for x in e), f"rate {np.log2(e[0] / e[2]) / 2:.2f}")
