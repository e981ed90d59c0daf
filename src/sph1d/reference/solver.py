"""``solve``: run a grid scheme from an initial state to a final time.

The time step is dt = cfl * (Courant limit of the scheme), never more than
1.1 times the previous step (so that a flow starting from rest is followed
smoothly; when nothing moves at all the first step is 1e-6 of the run), and
clipped to land exactly on the requested output times and the end.  A step
below 1e-9 of the run's duration is taken as a collapse and stops the run.
"""

from __future__ import annotations

import logging
import math
import numbers
from typing import Callable, Sequence

import numpy as np

from sph1d._version import __version__
from sph1d.model.geometry import geometry_index, geometry_name
from sph1d.reference._checks import real_number
from sph1d.reference.boundaries import Boundary, check_boundary, check_piston_start
from sph1d.reference.errors import ReferenceSolverError
from sph1d.reference.eulerian import EulerianGrid
from sph1d.reference.gas import SoundSpeed, gas_law
from sph1d.reference.initial import Initial, Region, cell_averages, check_initial, region_boundaries, snap_edges
from sph1d.reference.lagrangian import LagrangianGrid
from sph1d.reference.reconstruction import LIMITERS
from sph1d.reference.riemann import EXACT, HLLC
from sph1d.reference.schemes import RIEMANN_SOLVERS, get_scheme
from sph1d.reference.solution import GridSolution

logger = logging.getLogger(__name__)

MAX_GROWTH = 1.1
FIRST_STEP_AT_REST = 1e-6
COLLAPSE = 1e-9


def solve(
    scheme: str,
    *,
    geometry: str | int,
    r_min: float,
    r_max: float,
    n_cells: int,
    initial: Initial,
    t_end: float,
    gamma: float | None = None,
    isothermal_sound_speed: SoundSpeed | None = None,
    left: Boundary = "wall",
    right: Boundary = "wall",
    t_start: float = 0.0,
    cfl: float | None = None,
    output_times: Sequence[float] | None = None,
    riemann: str | None = None,
    limiter: str | None = None,
    max_dt: float | None = None,
    on_step: Callable[[float], None] | None = None,
) -> GridSolution:
    """Solve the gas-dynamics equations of symmetry index nu on a grid.

    Parameters
    ----------
    scheme : a key of :data:`sph1d.reference.SCHEMES`
        (``godunov``, ``muscl``, ``ppm`` on a fixed grid; ``lagrange1``,
        ``lagrange2`` on a grid moving with the gas).
    geometry : "planar", "cylindrical", "spherical" or nu = 0, 1, 2.
    r_min, r_max : the domain (r_min >= 0 unless planar).
    n_cells : number of cells (uniform in r at the start).
    initial : list of :class:`Region` (uniform states on consecutive
        intervals, averaged exactly into the cells) or a function
        ``r -> (rho, u, P)`` of an array of radii (averaged by quadrature).
    t_end : final time.
    gamma : ratio of specific heats of the ideal gas (default 1.4).
    isothermal_sound_speed : c or a function c(t): the isothermal gas P = c^2 rho
        instead of the ideal gas (no energy equation).
    left, right : boundaries: "wall", "centre" (left, r_min = 0, nu > 0),
        "outflow" or :class:`Inflow` (Eulerian), :class:`Piston` (Lagrangian).
    t_start : initial time.
    cfl : Courant number (default: the scheme's ``default_cfl``).
    output_times : times in [t_start, t_end] at which snapshots are kept.
    riemann : "hllc" (HLL for the isothermal gas) or "exact"
        (default: the scheme's ``default_riemann``).
    limiter : slope limiter of muscl and lagrange2: "minmod", "van_leer", "mc"
        (default: the scheme's ``default_limiter``).
    max_dt : optional upper bound of the time step.
    on_step : optional ``on_step(t)`` after every step (a progress bar).

    Returns
    -------
    GridSolution at t_end, with ``snapshots`` at the output times.

    Raises
    ------
    ValueError : a parameter is invalid (the message names it).
    ReferenceSolverError : the run went bad (the message says where and when).
    """
    spec = get_scheme(scheme)
    nu = geometry_index(geometry)
    r_min = real_number("r_min", r_min, at_least=0.0 if nu > 0 else None)
    r_max = real_number("r_max", r_max, above=r_min)
    if not isinstance(n_cells, numbers.Integral) or isinstance(n_cells, bool) or n_cells < 4:
        raise ValueError(f"n_cells = {n_cells!r} must be an integer >= 4")
    n_cells = int(n_cells)
    t_start = real_number("t_start", t_start)
    t_end = real_number("t_end", t_end, above=t_start)
    cfl = spec.default_cfl if cfl is None else real_number("cfl", cfl, above=0.0)
    if cfl > 1.0:
        raise ValueError(f"cfl = {cfl!r} must be <= 1")
    riemann = spec.default_riemann if riemann is None else riemann
    if riemann not in RIEMANN_SOLVERS:
        raise ValueError(f"riemann = {riemann!r} is not one of {', '.join(RIEMANN_SOLVERS)}")
    limiter = spec.default_limiter if limiter is None else limiter
    if limiter not in LIMITERS:
        raise ValueError(f"limiter = {limiter!r} is not one of {', '.join(LIMITERS)}")
    if max_dt is not None:
        max_dt = real_number("max_dt", max_dt, above=0.0)
    times = _output_times(output_times, t_start, t_end)
    gas = gas_law(gamma, isothermal_sound_speed)
    gas.sound_speed_squared(t_start)
    left_spec = check_boundary(left, "left", nu, r_min, spec.frame)
    right_spec = check_boundary(right, "right", nu, r_max, spec.frame)
    check_piston_start(left_spec, t_start, r_min, r_max - r_min)
    check_piston_start(right_spec, t_start, r_max, r_max - r_min)
    check_initial(initial, r_min, r_max, gas, t_start)

    edges = r_min + (r_max - r_min) * np.arange(n_cells + 1) / n_cells
    edges[-1] = r_max
    grid_class = EulerianGrid if spec.frame == "eulerian" else LagrangianGrid
    if spec.frame == "lagrangian":
        edges = snap_edges(edges, region_boundaries(initial, r_min, r_max))
    averages = cell_averages(initial, edges, nu, gas)
    grid = grid_class(spec, nu, edges, gas, left_spec, right_spec, averages,
                      EXACT if riemann == "exact" else HLLC, LIMITERS[limiter])
    parameters = {
        "scheme": spec.name, "geometry": geometry_name(nu), "r_min": r_min, "r_max": r_max, "n_cells": n_cells,
        "initial": _describe_initial(initial), **gas.describe(),
        "left": left_spec.describe(), "right": right_spec.describe(), "t_start": t_start, "t_end": t_end,
        "cfl": cfl, "riemann": riemann, "limiter": limiter, "max_dt": max_dt, "output_times": times,
        "version": __version__,
    }
    logger.debug("solve: %s", parameters)

    def record(t: float, steps: int) -> GridSolution:
        return GridSolution(scheme=spec.name, geometry=geometry_name(nu), t=t, steps=steps,
                            parameters=parameters, **grid.fields(t))

    snapshots = []
    t = t_start
    steps = 0
    previous = None
    span = t_end - t_start
    for stop in sorted(set(times) | {t_end}):
        while t < stop:
            limit = cfl * grid.stable_dt(t)
            dt = limit
            if previous is not None:
                dt = min(dt, MAX_GROWTH * previous)
            elif math.isinf(dt):
                dt = FIRST_STEP_AT_REST * span
            if max_dt is not None:
                dt = min(dt, max_dt)
            if not dt >= COLLAPSE * span:
                raise ReferenceSolverError(
                    f"{spec.name}: the time step collapsed to {dt:.3g} at t = {t:.9g} after {steps} steps "
                    f"(run duration {span:.3g})"
                )
            previous = dt
            if t + dt >= stop:
                dt = stop - t
            grid.advance(t, dt)
            t = stop if t + dt >= stop else t + dt
            steps += 1
            if on_step is not None:
                on_step(t)
        if stop in times:
            snapshots.append(record(t, steps))
    logger.debug("solve: %s reached t = %g in %d steps", spec.name, t, steps)
    solution = record(t, steps)
    solution.snapshots = snapshots
    return solution


def _output_times(output_times, t_start: float, t_end: float) -> list[float]:
    if output_times is None:
        return []
    try:
        values = [real_number("output_times", value) for value in output_times]
    except TypeError:
        raise ValueError(f"output_times = {output_times!r} must be a list of times") from None
    for value in values:
        if not t_start <= value <= t_end:
            raise ValueError(f"output_times: {value!r} lies outside [t_start, t_end] = [{t_start!r}, {t_end!r}]")
    return sorted(set(values))


def _describe_initial(initial) -> list | str:
    if callable(initial):
        return "function of r"
    regions = [initial] if isinstance(initial, Region) else list(initial)
    return [{"r_max": float(region.r_max), "density": float(region.density), "velocity": float(region.velocity),
             "pressure": None if region.pressure is None else float(region.pressure)} for region in regions]
