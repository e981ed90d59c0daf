"""The registry of grid schemes: ``SCHEMES[name]`` describes each one.

A scheme is a frame (Eulerian grid at rest or Lagrangian grid moving with
the gas), a reconstruction of the face states (constant, linear, parabolic)
and a time stepping: single-stage (forward Euler; Hancock's half-step
predictor; PPM's characteristic tracing) or the two-stage SSP Runge-Kutta
method.  Tests are parametrised over this registry.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Scheme:
    """One grid scheme; ``default_cfl`` is the Courant number used when none is given."""

    name: str
    frame: str  # "eulerian" | "lagrangian"
    order: int  # formal order on smooth flow
    reconstruction: str  # "constant" | "linear" | "parabolic"
    time_stepping: str  # "euler" | "hancock" | "tracing" (single-stage) | "ssp-rk2" (two-stage)
    default_cfl: float
    default_riemann: str  # "hllc" | "exact"
    default_limiter: str  # slope limiter of the linear reconstructions (ignored by the others)
    description: str


SCHEMES: dict[str, Scheme] = {
    scheme.name: scheme
    for scheme in (
        Scheme("godunov", "eulerian", 1, "constant", "euler", 0.9, "hllc", "mc",
               "first-order Godunov scheme on a fixed grid"),
        Scheme("muscl", "eulerian", 2, "linear", "hancock", 0.8, "hllc", "mc",
               "MUSCL-Hancock: limited linear reconstruction, half-step predictor"),
        Scheme("ppm", "eulerian", 2, "parabolic", "tracing", 0.8, "hllc", "mc",
               "PPM (Colella-Woodward): parabolic reconstruction, flattening, characteristic tracing"),
        Scheme("lagrange1", "lagrangian", 1, "constant", "euler", 0.8, "exact", "mc",
               "first-order Lagrangian Godunov scheme (cells move with the gas)"),
        Scheme("lagrange2", "lagrangian", 2, "linear", "ssp-rk2", 0.8, "exact", "van_leer",
               "second-order Lagrangian Godunov scheme: limited linear reconstruction, SSP-RK2"),
    )
}

RIEMANN_SOLVERS = ("hllc", "exact")


def get_scheme(name: str) -> Scheme:
    """The scheme registered under ``name``; a ValueError lists the known ones otherwise."""
    try:
        return SCHEMES[name]
    except (KeyError, TypeError):
        raise ValueError(f"scheme = {name!r} is not one of {', '.join(SCHEMES)}") from None
