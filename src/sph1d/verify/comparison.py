"""What a run is compared with: its exact solution, or a grid reference solution.

:func:`comparison_for` asks the problem for an exact solution, valid for
the ends the problem defines (a periodic or free end is not the wall the
solution was derived for) and evaluated at the time since ``time.t_start``
(unless the problem's exact solution keeps absolute time, ``EXACT_CLOCK``);
where there is none (or the problem says ``compare = "reference"``) it sets up the
second-order Lagrangian grid solver of :mod:`sph1d.reference` on the same
regions, boundaries and EOS, computed once and cached on disk.  Both give
:class:`Profile` records with the standard field names, so SPH output,
exact and reference solutions line up field by field.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from sph1d.verify.analysis import l1_norm, smoothed
from sph1d.config import Config
from sph1d.problems import get_problem
from sph1d.state import ParticleState

log = logging.getLogger(__name__)

REFERENCE_SCHEME = "lagrange2"
REFERENCE_RIEMANN = "hllc"  # the faster Riemann solver, as accurate as the exact one here (docs/reference.md)


@dataclass
class Profile:
    """Fields on a grid at one time (exact or reference), standard names."""

    t: float
    position: np.ndarray
    density: np.ndarray
    velocity: np.ndarray
    pressure: np.ndarray
    specific_internal_energy: np.ndarray
    jumps: dict[str, float] = field(default_factory=dict)
    edges: np.ndarray | None = None  # cell faces, for a grid solution


class Comparison:
    """A solution to compare a run with; ``kind`` is 'exact' or 'reference'."""

    kind = ""
    label = ""

    def profiles(self, times) -> list[Profile]:
        raise NotImplementedError


class ExactComparison(Comparison):
    """An exact solver on a fine uniform grid between the two ends (which may move), at the time
    ``t - t0`` of the solution (``t0``: the run's time at the solution's t = 0)."""

    kind = "exact"

    def __init__(self, solver, boundaries, points: int, t0: float = 0.0):
        self.solver = solver
        self.left, self.right = boundaries
        self.points = points
        self.t0 = t0
        self.label = f"exact ({solver.name})"

    def profiles(self, times) -> list[Profile]:
        out = []
        for t in times:
            grid = np.linspace(self.left.position(t), self.right.position(t), self.points)
            s = self.solver(grid, t - self.t0)
            out.append(Profile(t, s.position, s.density, s.velocity, s.pressure, s.specific_internal_energy, dict(s.jumps)))
        return out


class ReferenceComparison(Comparison):
    """The grid reference solver on the run's set-up, cached on disk."""

    kind = "reference"

    def __init__(self, config: Config, simulation_boundaries, eos, cells: int, scheme: str = REFERENCE_SCHEME):
        self.config = config
        self.left, self.right = simulation_boundaries
        self.eos = eos
        self.cells = cells
        self.scheme = scheme
        self.label = f"reference ({scheme}, {cells} cells)"

    def _arguments(self) -> dict:
        from sph1d.reference import Piston, Region

        c = self.config
        regions = [Region(*values) for values in self._regions()]

        def boundary(b):
            if b.name == "piston":
                return Piston(velocity=b.velocity, position=b.position)
            return b.name

        gas = {"gamma": c.eos.gamma} if self.eos.name == "ideal" else {"isothermal_sound_speed": self.eos.sound_speed}
        return dict(
            geometry=c.geometry.nu, r_min=c.geometry.r_min, r_max=c.geometry.r_max, n_cells=self.cells,
            initial=regions, left=boundary(self.left), right=boundary(self.right), t_start=c.time.t_start, **gas,
        )

    def key(self, times) -> dict:
        """The cache key of the solution at ``times``: the physics it is a function of, and nothing else.

        That is the problem's name and parameters (which may set a piston's path or the sound speed c(t)),
        the geometry, the gas law (gamma of the ideal gas, c of the isothermal one), the initial regions
        (the pressure of the ideal gas resolved from its energy), the two ends (a piston with its velocity
        as configured), the start time, the output times (the last is the end), the grid scheme, its
        Riemann solver and the number of cells.  Left out is what only the SPH run or the comparison
        uses (``problem.compare``, ``description``, ``reference_cells``, ``particles``, ``sph``,
        ``engine``, ``output``, the SPH time step), so that ``sph1d run``, ``converge`` and ``paper``
        share one entry.  Numbers are written as floats (``1`` and ``1.0`` are one key).
        """
        c = self.config
        ends = {}
        for side, b in (("left", self.left), ("right", self.right)):
            ends[side] = {"piston": getattr(c.boundaries, f"{side}_velocity")} if b.name == "piston" else b.name
        gas = {"gamma": c.eos.gamma} if self.eos.name == "ideal" else {"sound_speed": c.eos.sound_speed}
        return _floats({
            "problem": c.problem.name, "params": c.problem.params, "nu": c.geometry.nu, "r_min": c.geometry.r_min,
            "r_max": c.geometry.r_max, "gas": gas, "initial": self._regions(), "ends": ends, "t_start": c.time.t_start,
            "times": [float(t) for t in times], "scheme": self.scheme, "riemann": self._riemann(), "cells": self.cells,
        })

    def _riemann(self) -> str | None:
        """The Riemann solver of the ideal gas's reference (None: the scheme's default for the isothermal gas)."""
        return REFERENCE_RIEMANN if self.eos.uses_energy else None

    def _regions(self) -> list[tuple]:
        """(r_max, density, velocity, pressure) of each initial region (pressure None for the isothermal gas)."""
        c = self.config
        out = []
        for region in c.initial.regions:
            rho = region["density"]
            p = None
            if self.eos.uses_energy:
                p = region.get("pressure")
                if p is None:
                    p = (c.eos.gamma - 1.0) * rho * region["specific_internal_energy"]
            out.append((region["r_max"], rho, region.get("velocity", 0.0), p))
        return out

    def solution(self, times, on_step=None):
        """The :class:`~sph1d.reference.GridSolution` with snapshots at ``times``, from the cache or computed
        (``on_step(t)`` after each grid step)."""
        from sph1d.reference import solve
        from sph1d.reference.cache import cached

        times = [float(t) for t in times]

        def compute():
            log.info("computing the %s", self.label)
            return solve(self.scheme, t_end=max(times), output_times=times, on_step=on_step, riemann=self._riemann(),
                         **self._arguments())

        return cached(self.key(times), compute)

    def profiles(self, times, on_step=None) -> list[Profile]:
        """The solution at ``times``, from the cache or computed (``on_step(t)`` after each grid step)."""
        times = [float(t) for t in times]
        solution = self.solution(times, on_step)
        out = []
        for snap in _snapshots(solution, times):
            out.append(Profile(snap.t, snap.position, snap.density, snap.velocity, snap.pressure,
                               snap.specific_internal_energy, edges=snap.edges))
        return out


def _floats(value):
    """``value`` with every number (not a bool) as a float and tuples as lists, for a canonical key."""
    if isinstance(value, dict):
        return {str(k): _floats(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_floats(v) for v in value]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    return value


def _snapshots(solution, times):
    """The reference solution at each requested time."""
    snaps = list(getattr(solution, "snapshots", None) or [])
    by_time = {round(s.t, 12): s for s in snaps}
    by_time[round(solution.t, 12)] = solution
    return [by_time[min(by_time, key=lambda k: abs(k - t))] for t in times]


def supports_reference(config: Config, boundaries, eos) -> bool:
    """Whether the grid reference solver can run this set-up."""
    kinds = {"wall", "centre", "piston"}
    return eos.name in ("ideal", "isothermal") and all(b.name in kinds for b in boundaries)


def comparison_for(config: Config, initial: ParticleState, boundaries, eos) -> Comparison | None:
    """The exact solution if the problem has one valid up to t_end, else the reference, else None."""
    mode = config.problem.compare
    if mode == "none":
        return None
    problem = get_problem(config.problem.name)
    exact = None if mode == "reference" or not _problem_ends(config, problem) else problem.exact_solution(config, initial)
    t0 = config.time.t_start if getattr(problem, "EXACT_CLOCK", "start") == "start" else 0.0
    if exact is not None and _valid(exact, config, t0):
        points = max(8 * config.particles.n, 4000)
        return ExactComparison(exact, boundaries, points, t0)
    if mode == "exact":
        return None
    if supports_reference(config, boundaries, eos):
        return ReferenceComparison(config, boundaries, eos, config.problem.reference_cells)
    return None


def why_not_compared(config: Config, boundaries, eos) -> str:
    """Why :func:`comparison_for` found nothing to compare with (for the run's summary)."""
    if config.problem.compare == "none":
        return "problem.compare = 'none'"
    kinds = [b.name for b in boundaries]
    ends = kinds[0] if kinds[0] == kinds[1] else " and ".join(kinds)
    return f"neither an exact nor a grid reference solution for this set-up ({ends} ends, {eos.name} gas)"


def _problem_ends(config: Config, problem) -> bool:
    """Whether the ends are of the kinds the problem defines (those its exact solution is derived for)."""
    ends = problem.default_config(config.geometry.nu).boundaries
    return (config.boundaries.left, config.boundaries.right) == (ends.left, ends.right)


def _valid(solver, config: Config, t0: float) -> bool:
    """An unbounded exact solution is valid while its waves stay inside the domain."""
    g = config.geometry
    jumps = solver.jumps(config.time.t_end - t0)
    return all(g.r_min <= x <= g.r_max for x in jumps.values() if np.isfinite(x))


def l1_density_error(state: ParticleState, profile: Profile, config: Config, left=None, right=None) -> float:
    """L1 norm over the profile's grid of <rho>(x) - rho_ref(x) (the paper's measure)."""
    approx = smoothed(state, profile.position, "density", nu=config.geometry.nu, left=left, right=right,
                      kernel=config.sph.kernel)
    return l1_norm(profile.position, approx - profile.density)
