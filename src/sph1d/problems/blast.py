"""Woodward & Colella's interacting blast waves (J. Comput. Phys. 54, 1984).

x in [0, 1], gamma = 1.4, rho = 1, U = 0 and P = 1000 on (0, 0.1],
0.01 on (0.1, 0.9), 100 on [0.9, 1); reflecting walls at both ends;
t = 0.038.  As in Zubov & Lebedev: uniformly spaced particles (spacing 1/N)
and XSPH particle motion.  No exact solution: compared with the
high-resolution grid reference solution.  Block time steps by default.
"""

from __future__ import annotations

from sph1d.config import Config

NAME = "blast"
DESCRIPTION = "Woodward-Colella interacting blast waves (planar, walls at both ends)"
GEOMETRIES = (0,)
PARAMETERS = {}
CONVERGENCE = (250, 6)  # the paper's study: N = 250 ... 8000
PAPER_ORDERS = (0.97, 0.92, 0.98, 0.96, 0.87)


def default_config(nu: int) -> Config:
    config = Config()
    config.problem.name = NAME
    config.problem.description = DESCRIPTION
    config.geometry.nu = 0
    config.geometry.r_min, config.geometry.r_max = 0.0, 1.0
    config.eos.gamma = 1.4
    config.initial.regions = [
        {"r_max": 0.1, "density": 1.0, "velocity": 0.0, "pressure": 1000.0},
        {"r_max": 0.9, "density": 1.0, "velocity": 0.0, "pressure": 0.01},
        {"r_max": 1.0, "density": 1.0, "velocity": 0.0, "pressure": 100.0},
    ]
    config.particles.n = 1000
    config.time.t_end = 0.038
    # the gas between the blasts waits for most of the run: half the time of one global step at
    # N = 8000, the same solution (L1 difference 4e-5) and a smaller energy error (docs/speed.md)
    config.time.stepping = "block"
    config.boundaries.left = config.boundaries.right = "wall"
    config.sph.xsph = 0.5
    return config


def exact_solution(config: Config, initial):
    return None
