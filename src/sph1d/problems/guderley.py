"""Guderley's converging shock and its reflection, driven by the exact piston.

Cold ideal gas at rest, rho = 1, gamma = 5/3, in r in [0, 1], compressed by a
spherical (or cylindrical) piston that moves as the gas particle which the
self-similar converging shock meets at r = 1 at t = 0 (Zubov & Lebedev).  The
time scale of the exact solution is set by a post-shock pressure of 1 at
t = 0, which focuses the shock at t_f = 0.59615 (the paper prints 0.5958)
and brings the reflected shock to the piston at t = 0.78958 (the paper:
0.7895); see docs/exact_guderley.md.  Profiles at t = 0.5 and 0.7.
"""

from __future__ import annotations

import math

import numpy as np

from sph1d.config import Config
from sph1d.exact import Parameter

NAME = "guderley"
DESCRIPTION = "Guderley's converging shock (gamma 5/3) driven by the exact piston; focusing at t = 0.596"
GEOMETRIES = (2, 1)
PARAMETERS = {
    # None: the default time scale (post-shock pressure 1 at t = 0, focusing at 0.59615);
    # 0.5958 gives the paper's printed focusing time
    "t_focus": Parameter(None, "focusing time t_f of the exact solution (None: post-shock pressure 1 at t = 0)",
                         lambda v: None if v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)
                                                         and math.isfinite(v) and v > 0) else "must be a finite number > 0"),
}
EXACT_CLOCK = "absolute"  # the shock meets the piston at r = r_max at t = 0

TABLE_SPACING = 0.7 / 399  # the time between the knots of the piston's table (400 knots to t = 0.7)
TABLE_BLOCK = 100  # knots per call of the exact path


def default_config(nu: int) -> Config:
    config = Config()
    config.problem.name = NAME
    config.problem.description = DESCRIPTION
    config.geometry.nu = nu
    config.geometry.r_min, config.geometry.r_max = 0.0, 1.0
    config.eos.gamma = 5.0 / 3.0
    config.initial.regions = [{"r_max": 1.0, "density": 1.0, "velocity": 0.0, "specific_internal_energy": 0.0}]
    config.particles.n = 400
    config.time.t_end = 0.7
    config.time.outputs = [0.5]
    config.boundaries.left = "centre"
    config.boundaries.right = "piston"
    config.boundaries.right_velocity = "problem"
    return config


def _solver(config: Config):
    from sph1d.exact import GuderleySolver

    scale = {"t_focus": config.problem.params["t_focus"]} if config.problem.params.get("t_focus") is not None else {}
    return GuderleySolver(geometry=config.geometry.nu, gamma=config.eos.gamma,
                          rho0=config.initial.regions[0]["density"], r0=config.geometry.r_max, **scale)


def exact_solution(config: Config, initial):
    """The exact solution, if the gas at rest is its state at time.t_start (up to t = 0, when the shock forms)."""
    if config.eos.kind != "ideal" or len(config.initial.regions) != 1 or config.time.t_start > 0.0:
        return None
    return _solver(config)


def piston(config: Config, side: str):
    """(velocity, position) of the exact piston, tabulated once as a cubic Hermite spline."""
    return tabulated_path(_solver(config).piston, config.time.t_start, config.time.t_end, TABLE_SPACING, TABLE_BLOCK)


def tabulated_path(path, t_start: float, t_end: float, spacing: float, block: int):
    """A smooth path r(t) with r' = U(t) from its values at the knots t_start + k * spacing up to t_end or
    beyond (Hermite interpolation).  The knots do not depend on t_end, only their number, and ``path`` is
    called on fixed blocks of them (a solver's iterations may run over the whole array it is given), so a
    run continued to a later t_end moves its piston exactly as a run to that time did."""
    from scipy.interpolate import CubicHermiteSpline

    count = max(2, math.ceil((t_end - t_start) / spacing - 1e-9) + 1)
    times = t_start + spacing * np.arange(block * math.ceil(count / block))
    r, u = (np.concatenate(values) for values in zip(*(path(times[k:k + block]) for k in range(0, times.size, block))))
    spline = CubicHermiteSpline(times, r, u)
    velocity = spline.derivative()
    return (lambda t: float(velocity(t))), (lambda t: float(spline(t)))
