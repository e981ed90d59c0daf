"""Convergence order on a smooth problem: a small acoustic pulse, planar and spherical.

Background rho0 = 1, P0 = 1/gamma (c = 1), u = 0; the isentropic pulse
rho = rho0 (1 + eps F(r)), P = P0 (1 + gamma eps F(r)), F = exp(-((r - r0)/s)^2).
For eps = 1e-6 the flow is linear to 1e-6 relative accuracy, and the exact
pressure perturbation is d'Alembert's solution, in the sphere for r P':

    planar:    P'(x, t) = (G(x - t) + G(x + t)) / 2,              G = gamma P0 eps F;
    spherical: r P'(r, t) = (H(r - t) + H(r + t)) / 2,            H(s) = s G(|s|)

(the odd extension of r P' makes the centre regular).  Errors are L1 norms
of the pressure perturbation against the exact cell averages (Gauss
quadrature in the cell's volume measure), relative to the pulse's own norm.
"""

import numpy as np
import pytest

from sph1d.reference import SCHEMES, solve

GAMMA = 1.4
EPS = 1e-6
R0, WIDTH = 0.5, 0.06
T_END = 0.25
RESOLUTIONS = (100, 200, 400, 800)
NODES, WEIGHTS = np.polynomial.legendre.leggauss(6)


def pulse(r):
    return np.exp(-(((r - R0) / WIDTH) ** 2))


def initial(r):
    f = pulse(r)
    return 1.0 + EPS * f, 0.0 * r, (1.0 + GAMMA * EPS * f) / GAMMA


def exact_pressure_perturbation(r, t, nu):
    amplitude = EPS  # gamma P0 eps with P0 = 1/gamma
    if nu == 0:
        return 0.5 * amplitude * (pulse(r - t) + pulse(r + t))
    h = lambda s: s * pulse(np.abs(s))  # noqa: E731
    return 0.5 * amplitude * (h(r - t) + h(r + t)) / r


def relative_error(solution, nu):
    a, b = solution.edges[:-1], solution.edges[1:]
    r = 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * NODES[None, :]
    w = 0.5 * (b - a)[:, None] * WEIGHTS[None, :] * r**nu
    exact = np.sum(w * exact_pressure_perturbation(r, solution.t, nu), axis=1) / np.sum(w, axis=1)
    numerical = solution.pressure - 1.0 / GAMMA
    return np.sum(np.abs(numerical - exact) * (b - a)) / np.sum(np.abs(exact) * (b - a))


def errors(scheme, nu):
    out = []
    for n in RESOLUTIONS:
        sol = solve(scheme, geometry=nu, r_min=0.0, r_max=1.0, n_cells=n, initial=initial, gamma=GAMMA,
                    t_end=T_END, left="centre" if nu else "wall")
        out.append(relative_error(sol, nu))
    return np.array(out)



@pytest.mark.parametrize("geometry", [0, 2], ids=["planar", "spherical"])
@pytest.mark.parametrize("scheme", SCHEMES)
def test_observed_order_on_a_smooth_pulse(scheme, geometry):
    e = errors(scheme, geometry)
    orders = np.log2(e[:-1] / e[1:])
    assert np.all(e[1:] < e[:-1])
    assert orders[-1] > SCHEMES[scheme].order - 0.15, orders


def restrict(fine):
    """Volume-weighted average of pairs of fine cells onto the coarse cells (nested uniform grids)."""
    volume = fine.cell_volumes()
    p = fine.pressure * volume
    return (p[0::2] + p[1::2]) / (volume[0::2] + volume[1::2])


@pytest.mark.parametrize("scheme", [name for name, s in SCHEMES.items() if s.frame == "eulerian"])
def test_self_convergence_order_in_the_cylinder(scheme):
    """Cylindrical pulse: the difference between N and 2N cells falls like N^-order (fixed grids nest)."""
    solutions = [solve(scheme, geometry="cylindrical", r_min=0.0, r_max=1.0, n_cells=n, initial=initial,
                       gamma=GAMMA, t_end=T_END, left="centre") for n in (100, 200, 400, 800)]
    differences = np.array([np.sum(np.abs(coarse.pressure - restrict(fine))) / coarse.n_cells / EPS
                            for coarse, fine in zip(solutions[:-1], solutions[1:])])
    orders = np.log2(differences[:-1] / differences[1:])
    assert orders[-1] > SCHEMES[scheme].order - 0.15, orders


if __name__ == "__main__":  # print the measured errors quoted in docs/reference.md
    for nu in (0, 2):
        for name in SCHEMES:
            e = errors(name, nu)
            print(f"nu = {nu} {name:10s}", " ".join(f"{x:.2e}" for x in e), "orders", np.round(np.log2(e[:-1] / e[1:]), 2))
