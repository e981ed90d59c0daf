"""Sod's shock tube (planar) and the paper's curvilinear Riemann problem.

Planar (Sod 1978): x in [0, 1], walls at both ends, gamma = 1.4,
(rho, U, P) = (1, 0, 1) for x < 0.5 and (0.125, 0, 0.1) for x > 0.5, t = 0.2,
400 particles; compared with the exact Riemann solution (valid until the
first wave reaches a wall, t ~ 0.285).

Cylindrical and spherical (Zubov & Lebedev, after Omang et al. 2006):
r in [0, 2], the same states with the discontinuity at r = 1, centre and a
wall at r = 2, 300 uniformly spaced particles, t = 0.5; compared with the
high-resolution grid reference solution.
"""

from __future__ import annotations

from sph1d.config import Config

NAME = "sod"
DESCRIPTION = "Sod shock tube (planar); the paper's Riemann problem in a cylinder or sphere (--nu 1, 2)"
GEOMETRIES = (0, 1, 2)
PARAMETERS = {}

LEFT = {"density": 1.0, "velocity": 0.0, "pressure": 1.0}
RIGHT = {"density": 0.125, "velocity": 0.0, "pressure": 0.1}


def default_config(nu: int) -> Config:
    config = Config()
    config.problem.name = NAME
    config.problem.description = DESCRIPTION
    config.geometry.nu = nu
    config.eos.gamma = 1.4
    if nu == 0:
        config.geometry.r_min, config.geometry.r_max = 0.0, 1.0
        config.initial.regions = [{"r_max": 0.5, **LEFT}, {"r_max": 1.0, **RIGHT}]
        config.particles.n = 400
        config.time.t_end = 0.2
        config.boundaries.left = config.boundaries.right = "wall"
    else:
        config.geometry.r_min, config.geometry.r_max = 0.0, 2.0
        config.initial.regions = [{"r_max": 1.0, **LEFT}, {"r_max": 2.0, **RIGHT}]
        config.particles.n = 300
        config.time.t_end = 0.5
        config.boundaries.left, config.boundaries.right = "centre", "wall"
    return config


def exact_solution(config: Config, initial):
    """The exact Riemann solution for a planar two-state tube, else None."""
    from sph1d.exact import RiemannSolver

    if config.geometry.nu != 0 or len(config.initial.regions) != 2:
        return None
    left, right = config.initial.regions
    if "pressure" not in left or "pressure" not in right or config.eos.kind != "ideal":
        return None
    return RiemannSolver(
        rho_left=left["density"], u_left=left.get("velocity", 0.0), p_left=left["pressure"],
        rho_right=right["density"], u_right=right.get("velocity", 0.0), p_right=right["pressure"],
        gamma=config.eos.gamma, x0=left["r_max"],
    )
