"""Boundary conditions at the two ends of the domain.

- ``wall``: a rigid wall ("no flow") fixed at the domain end (mirror ghosts);
- ``piston``: a wall moving with a prescribed velocity U_w(t), given as a
  constant (e.g. the Noh problem's outer boundary, U = -1), a table of (t, U)
  rows (linear in between) or a Python callable; its position is the exact
  integral of the velocity (or a given callable);
- ``centre``: the symmetry centre r = 0 for nu = 1, 2 (no ghosts: the
  near-axis kernels of Omang et al. carry the geometry);
- ``free``: a free end facing vacuum (no ghosts, zero outside pressure);
- ``periodic``: planar only, both ends together.

Each boundary knows its ghost kind for :mod:`sph1d.sph.ghosts` and its
position and velocity at any time.  The registry ``BOUNDARIES`` is bound to
the names of :data:`sph1d.names.BOUNDARIES`; :func:`boundary_from_config`
builds an end from the ``[boundaries]`` section.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Callable

import numpy as np

from sph1d import names
from sph1d.config import Config, ConfigError
from sph1d.sph.layout import MIRROR, NO_GHOSTS, PERIODIC


class Boundary:
    """Contract of a boundary.

    1. ``name``: registry key; ``ghosts``: ghost kind (NO_GHOSTS, MIRROR, PERIODIC);
    2. ``moving``: True if the boundary does work on the gas;
    3. ``position(t)``, ``velocity(t)``;
    4. ``check(nu, side)`` raises ValueError if it cannot be used there;
    5. ``path_state()``: the numbers its position depends on besides t (a tuple of floats, empty for most),
       ``restore_path(values)`` sets them (a restart continues the same path).
    """

    name = ""
    ghosts = NO_GHOSTS
    moving = False

    def __init__(self, x0: float):
        self.x0 = float(x0)

    def position(self, t: float) -> float:
        return self.x0

    def velocity(self, t: float) -> float:
        return 0.0

    def check(self, nu: int, side: str) -> None:
        """Raise ValueError if this boundary is not allowed on ``side`` for geometry nu."""

    def path_state(self) -> tuple[float, ...]:
        return ()

    def restore_path(self, values) -> None:
        """Set what :meth:`path_state` returned."""

    def __repr__(self):
        return f"{type(self).__name__}(x0={self.x0:g})"


class Wall(Boundary):
    """Rigid wall at a fixed position."""

    name = "wall"
    ghosts = MIRROR

    def check(self, nu, side):
        if nu > 0 and side == "left" and self.x0 <= 0.0:
            raise ValueError(
                "boundaries.left = 'wall' at r = 0 in curvilinear geometry: use 'centre' for the symmetry centre"
            )


class Centre(Boundary):
    """Symmetry centre (axis) at r = 0."""

    name = "centre"

    def check(self, nu, side):
        if side != "left":
            raise ValueError(f"boundaries.{side} = 'centre': the centre can only be the left end")
        if nu == 0:
            raise ValueError("boundaries.left = 'centre' needs nu = 1 or 2 (use 'wall' for a planar symmetry plane)")
        if self.x0 != 0.0:
            raise ValueError(f"boundaries.left = 'centre' needs geometry.r_min = 0, not {self.x0!r}")


class Free(Boundary):
    """Free end facing vacuum: no ghosts."""

    name = "free"


class Periodic(Boundary):
    """Periodic end (both ends must be periodic; planar only)."""

    name = "periodic"
    ghosts = PERIODIC

    def check(self, nu, side):
        if nu != 0:
            raise ValueError(f"boundaries.{side} = 'periodic' is planar only, not nu = {nu}")


class Piston(Boundary):
    """A wall moving with prescribed velocity U_w(t).

    Parameters
    ----------
    x0 : float
        Position at time ``t0``.
    velocity : float, sequence of (t, U) rows, or callable t -> U
        The prescribed velocity.
    t0 : float
        Time at which the piston is at ``x0``.
    position : callable t -> x, optional
        The exact path, if known (it must agree with ``velocity``); otherwise
        the velocity is integrated exactly (constant, table) or by adaptive
        quadrature (callable).
    """

    name = "piston"
    ghosts = MIRROR
    moving = True

    def __init__(self, x0: float, velocity=0.0, t0: float = 0.0, position: Callable[[float], float] | None = None):
        super().__init__(x0)
        self.t0 = float(t0)
        self._path = position
        if callable(velocity):
            self._u = velocity
            self._table = None
        elif isinstance(velocity, (int, float)):
            value = float(velocity)
            if not math.isfinite(value):
                raise ValueError(f"piston velocity = {velocity!r} must be finite")
            self._u = lambda t: value
            self._table = np.array([[self.t0, value], [self.t0 + 1.0, value]])
        else:
            table = np.asarray(velocity, dtype=float)
            if table.ndim != 2 or table.shape[1] != 2 or table.shape[0] < 2:
                raise ValueError("piston velocity table must have rows (t, U), at least two")
            if not np.all(np.isfinite(table)):
                raise ValueError("piston velocity table: entries must be finite")
            if not np.all(np.diff(table[:, 0]) > 0):
                raise ValueError("piston velocity table: times must increase strictly")
            self._table = table
            self._u = lambda t: float(np.interp(t, table[:, 0], table[:, 1]))
        self._last = (self.t0, self.x0)

    def velocity(self, t):
        return float(self._u(t))

    @property
    def table(self) -> list[list[float]] | None:
        """The (t, U) rows of a tabulated velocity (None for a callable)."""
        return None if self._table is None else self._table.tolist()

    def path_state(self):
        """(t, x): the last point of the quadrature of a callable velocity (each position continues from it)."""
        return self._last

    def restore_path(self, values):
        self._last = (float(values[0]), float(values[1]))

    def position(self, t):
        if self._path is not None:
            return float(self._path(t))
        if self._table is not None:
            return self.x0 + _integral_of_linear_table(self._table, self.t0, t)
        from scipy.integrate import quad

        t_last, x_last = self._last
        if t == t_last:
            return x_last
        x = x_last + quad(self._u, t_last, t, limit=200)[0]
        self._last = (t, x)
        return x


def _integral_of_linear_table(table: np.ndarray, a: float, b: float) -> float:
    """Exact integral from a to b of the piecewise-linear interpolant (constant beyond the ends)."""
    ts, us = table[:, 0], table[:, 1]
    lo, hi = (a, b) if b >= a else (b, a)
    knots = np.concatenate(([lo], ts[(ts > lo) & (ts < hi)], [hi]))
    values = np.interp(knots, ts, us)
    area = float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(knots)))
    return area if b >= a else -area


BOUNDARIES = {cls.name: cls for cls in (Wall, Piston, Centre, Free, Periodic)}
names.BOUNDARIES.require(BOUNDARIES, "the boundaries of sph1d.model.boundaries")


def boundary_from_config(config: Config, side: str, velocity=None, problem=None) -> Boundary:
    """The boundary at one end (side 'left' or 'right') of a configuration.

    A piston's velocity comes from ``velocity`` (a callable of t), else from
    ``boundaries.<side>_velocity``: a number, a [[t, U], ...] table, a CSV
    file of (t, U) rows, or 'problem' (the ``piston`` hook of the problem
    module ``problem``).
    """
    b, g = config.boundaries, config.geometry
    kind = getattr(b, side)
    x0 = g.r_min if side == "left" else g.r_max
    setting = getattr(b, f"{side}_velocity")
    if kind != "piston":
        if velocity is not None or setting not in (0, 0.0):
            raise ConfigError(f"boundaries.{side}_velocity = {setting!r} is set, but boundaries.{side} = {kind!r} is not a piston")
        boundary = BOUNDARIES[kind](x0)
    elif velocity is not None:
        boundary = Piston(x0, velocity, t0=config.time.t_start)
    elif setting == "problem":
        if problem is None or not hasattr(problem, "piston"):
            name = config.problem.name
            raise ConfigError(f"boundaries.{side}_velocity = 'problem', but problem {name!r} prescribes no piston")
        velocity, position = problem.piston(config, side)
        boundary = Piston(x0, velocity, t0=config.time.t_start, position=position)
    else:
        try:
            boundary = Piston(x0, _piston_table(side, setting), t0=config.time.t_start)
        except ConfigError:  # names the field already
            raise
        except ValueError as err:
            raise ConfigError(f"boundaries.{side}_velocity = {setting!r}: {err}") from None
    try:
        boundary.check(g.nu, side)
    except ValueError as err:
        raise ConfigError(str(err)) from None
    return boundary


def _piston_table(side: str, setting):
    """A constant, a [[t, U], ...] table, or the table in a CSV file."""
    if isinstance(setting, (int, float, list)):
        return setting
    path = Path(setting)
    if not path.is_file():
        raise ConfigError(f"boundaries.{side}_velocity = {setting!r}: no such table file (CSV with columns t,U)")
    try:
        with path.open() as fh:
            rows = [row for row in csv.reader(fh) if row and not row[0].lstrip().startswith("#")]
    except (UnicodeDecodeError, csv.Error) as err:
        raise ConfigError(f"boundaries.{side}_velocity = {setting!r}: not a text table (CSV with columns t,U): {err}") from None
    try:
        if rows and not _is_number(rows[0][0]):
            rows = rows[1:]
        return [[float(t), float(u)] for t, u, *rest in rows]
    except ValueError:
        raise ConfigError(f"boundaries.{side}_velocity = {setting!r}: rows must be 't,U' numbers") from None


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
