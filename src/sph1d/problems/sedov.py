"""The point explosion (Sedov–Taylor), the paper's set-up.

Spherical (Zubov & Lebedev, after Omang et al. 2006): r in [0, 20], rho = 1,
U = 0, specific internal energy 1e7 for r < 0.1 and 0 outside, a rigid wall
at r = 20, 20 000 uniformly spaced particles (100 in the hot ball),
gamma = 1.4 (the paper does not state gamma), t = 0.5.  The same deposit in
the planar and cylindrical geometries drives the shock faster; there t_end is
chosen so that the shock stands at about two thirds of the domain (t = 0.035
for nu = 0, 0.3 for nu = 1).  Compared with the exact Sedov solution for the
energy actually deposited in the particles.  Block time steps by default
(the gas at rest ahead of the shock is not stepped).
"""

from __future__ import annotations

from sph1d.config import Config
from sph1d.model.geometry import full_angle

NAME = "sedov"
DESCRIPTION = "point explosion (Sedov-Taylor): 1e7 in r < 0.1, wall at r = 20, 20 000 particles"
GEOMETRIES = (2, 0, 1)
PARAMETERS = {}

END_TIME = {0: 0.035, 1: 0.3, 2: 0.5}


def default_config(nu: int) -> Config:
    config = Config()
    config.problem.name = NAME
    config.problem.description = DESCRIPTION
    config.geometry.nu = nu
    config.geometry.r_min, config.geometry.r_max = 0.0, 20.0
    config.eos.gamma = 1.4
    config.initial.regions = [
        {"r_max": 0.1, "density": 1.0, "velocity": 0.0, "specific_internal_energy": 1e7},
        {"r_max": 20.0, "density": 1.0, "velocity": 0.0, "specific_internal_energy": 0.0},
    ]
    config.particles.n = 20000
    config.time.t_end = END_TIME[nu]
    config.time.stepping = "block"  # the cold gas the shock has not reached costs nothing (docs/speed.md)
    config.boundaries.left = "centre" if nu > 0 else "wall"
    config.boundaries.right = "wall"
    return config


def exact_solution(config: Config, initial):
    """Sedov's solution for the energy of the initial particles and the ambient density.

    The particles carry energy per unit angle; the whole explosion has
    full_angle(nu) times that, and the planar slab both sides of the wall.
    """
    from sph1d.exact import SedovSolver

    if config.eos.kind != "ideal" or len(config.initial.regions) != 2:
        return None
    nu = config.geometry.nu
    energy = initial.total_energy() * (2.0 if nu == 0 else full_angle(nu))
    ambient = config.initial.regions[-1]
    return SedovSolver(geometry=nu, gamma=config.eos.gamma, energy=energy, rho0=ambient["density"])
