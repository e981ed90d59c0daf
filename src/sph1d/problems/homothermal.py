"""The homothermal converging shock, driven by the exact piston.

Homothermal gas, P = c(t)^2 rho with the temperature uniform in space and the
sound speed c(t) prescribed by the self-similar solution (docs/homothermal.md),
at rest with rho = 1 in r in [0, 1] at t = -0.4, compressed by the piston
that follows the gas particle at the shock at t = -0.4; the shock focuses at
t = 0.  Profiles at t = -0.1, -0.02 and -0.0008 (Zubov & Lebedev, Fig. 8).
The similarity exponent alpha (r_s ∝ (-t)^alpha) is a parameter; the paper
does not give it.
"""

from __future__ import annotations

from sph1d.config import Config
from sph1d.exact import Parameter
from sph1d.problems.guderley import tabulated_path

NAME = "homothermal"
DESCRIPTION = "homothermal (P = c(t)^2 rho) converging shock driven by the exact piston; focusing at t = 0"
GEOMETRIES = (2, 1)
PARAMETERS = {
    "alpha": Parameter(0.6, "similarity exponent of the exact solution, r_s ~ (-t)^alpha, 1/(nu+1) < alpha < 1",
                       lambda v: None if isinstance(v, (int, float)) and 0.0 < v < 1.0 else "must be in (0, 1)"),
}

TABLE_SPACING = 0.3992 / 199  # the time between the knots of the piston's table (200 knots from -0.4 to -0.0008)
TABLE_BLOCK = 40  # knots per call of the exact path
EXACT_CLOCK = "absolute"  # the exact solution starts at t0 = time.t_start and focuses at t = 0


def check(config: Config) -> str | None:
    """alpha must also exceed 1/(nu + 1): below it no regular sonic point exists."""
    alpha, nu = config.problem.params.get("alpha", PARAMETERS["alpha"].default), config.geometry.nu
    if not 1.0 / (nu + 1) < alpha < 1.0:
        return f"problem.alpha = {alpha!r} must be in (1/(nu + 1), 1) = ({1.0 / (nu + 1):.6g}, 1) for nu = {nu}"
    return None


def default_config(nu: int) -> Config:
    config = Config()
    config.problem.name = NAME
    config.problem.description = DESCRIPTION
    config.problem.params = {"alpha": PARAMETERS["alpha"].default}
    config.geometry.nu = nu
    config.geometry.r_min, config.geometry.r_max = 0.0, 1.0
    config.eos.kind = "isothermal"
    config.initial.regions = [{"r_max": 1.0, "density": 1.0, "velocity": 0.0}]
    config.particles.n = 400
    config.time.t_start = -0.4
    config.time.t_end = -0.0008
    config.time.outputs = [-0.1, -0.02]
    config.boundaries.left = "centre"
    config.boundaries.right = "piston"
    config.boundaries.right_velocity = "problem"
    return config


def _solver(config: Config):
    from sph1d.exact import HomothermalSolver

    return HomothermalSolver(geometry=config.geometry.nu, alpha=config.problem.params.get("alpha", PARAMETERS["alpha"].default),
                             rho0=config.initial.regions[0]["density"], r0=config.geometry.r_max, t0=config.time.t_start)


def exact_solution(config: Config, initial):
    if len(config.initial.regions) != 1:
        return None
    return _solver(config)


def sound_speed(config: Config):
    """The prescribed c(t) of the homothermal gas."""
    solver = _solver(config)
    return solver.sound_speed


def piston(config: Config, side: str):
    """(velocity, position) of the exact piston, tabulated once as a cubic Hermite spline."""
    return tabulated_path(_solver(config).piston, config.time.t_start, config.time.t_end, TABLE_SPACING, TABLE_BLOCK)
