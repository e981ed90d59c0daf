"""Noh's implosion (J. Comput. Phys. 72, 1987), the paper's set-up.

Cold ideal gas, gamma = 5/3, rho = 1, P = 0, U = -1 (toward the centre) in
r in [0, 1]; the outer boundary moves inward with the gas at U = -1 (a
piston); 500 particles (the paper: 500 and 2500), t = 0.6.  The exact
solution has the shock at r = t/3 = 0.2 and rho = 4^(nu+1) behind it
(64 for the sphere).  For nu = 0 the centre is a wall at x = 0.
"""

from __future__ import annotations

from sph1d.config import Config

NAME = "noh"
DESCRIPTION = "Noh's implosion: cold gas flowing to the centre at U = -1 (gamma 5/3, t = 0.6)"
GEOMETRIES = (2, 0, 1)
PARAMETERS = {}


def default_config(nu: int) -> Config:
    config = Config()
    config.problem.name = NAME
    config.problem.description = DESCRIPTION
    config.geometry.nu = nu
    config.geometry.r_min, config.geometry.r_max = 0.0, 1.0
    config.eos.gamma = 5.0 / 3.0
    config.initial.regions = [{"r_max": 1.0, "density": 1.0, "velocity": -1.0, "specific_internal_energy": 0.0}]
    config.particles.n = 500
    config.time.t_end = 0.6
    config.boundaries.left = "centre" if nu > 0 else "wall"
    config.boundaries.right = "piston"
    config.boundaries.right_velocity = -1.0
    return config


def exact_solution(config: Config, initial):
    from sph1d.exact import NohSolver

    regions = config.initial.regions
    if config.eos.kind != "ideal" or len(regions) != 1 or regions[0].get("velocity", 0.0) >= 0.0:
        return None
    return NohSolver(geometry=config.geometry.nu, gamma=config.eos.gamma, rho0=regions[0]["density"],
                     u0=-regions[0]["velocity"])
