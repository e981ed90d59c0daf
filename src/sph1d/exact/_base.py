"""The contract every exact solver of :mod:`sph1d.exact` keeps.

An exact solver is a class with

1. ``name``: the solver's name, its key in ``sph1d.exact.SOLVERS`` (the
   problems of sph1d refer to their exact solution by it);
2. ``parameters``: a dict ``name -> Parameter(default, doc, check)``, the
   complete list of its physical parameters, each with a one-line doc;
3. a constructor that takes only those names as keywords, fills in the
   defaults, rejects unknown names and values that fail their check with a
   ``ValueError`` naming the parameter and the value;
4. ``_profiles(r, t)`` returning ``density, velocity, pressure,
   specific_internal_energy`` as arrays at the radii ``r`` (ascending);
5. ``jumps(t)``: a dict ``name -> position`` of the discontinuities and wave
   edges at time t (e.g. ``shock``, ``contact``, ``rarefaction_head``);
6. ``info(t)``: a dict of characteristic numbers (similarity constant or
   exponent, post-shock state, ...), all plain floats.

Calling the solver, ``solver(r, t)``, validates the arguments and returns an
:class:`ExactSolution` with the standard field names shared with the SPH
output and the reference solvers.  Nothing here imports the SPH core.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, ClassVar

import numpy as np

from sph1d.model.geometry import geometry_index

FIELDS = ("density", "velocity", "pressure", "specific_internal_energy")


@dataclass(frozen=True)
class Parameter:
    """A declared solver parameter: default value, one-line doc, validity check.

    ``check(value)`` returns an error phrase (e.g. ``"must be > 1"``) or None.
    """

    default: Any
    doc: str
    check: Callable[[Any], str | None] | None = None


def positive(value) -> str | None:
    """Check: a finite number > 0."""
    return None if _is_number(value) and value > 0 and math.isfinite(value) else "must be a finite number > 0"


def non_negative(value) -> str | None:
    """Check: a finite number >= 0."""
    return None if _is_number(value) and value >= 0 and math.isfinite(value) else "must be a finite number >= 0"


def finite(value) -> str | None:
    """Check: a finite number."""
    return None if _is_number(value) and math.isfinite(value) else "must be a finite number"


def greater_than(bound: float) -> Callable[[Any], str | None]:
    """Check factory: a finite number > bound."""

    def check(value):
        ok = _is_number(value) and math.isfinite(value) and value > bound
        return None if ok else f"must be a finite number > {bound:g}"

    return check


def one_of(*choices) -> Callable[[Any], str | None]:
    """Check factory: one of the given choices."""

    def check(value):
        return None if value in choices else f"must be one of {', '.join(map(repr, choices))}"

    return check


def geometry(value) -> str | None:
    """Check: a geometry name or index accepted by :func:`sph1d.model.geometry.geometry_index`."""
    try:
        geometry_index(value)
    except ValueError as err:
        return str(err)
    return None


def _is_number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool)


@dataclass
class ExactSolution:
    """Exact profiles at one time, in the standard field names of sph1d.

    ``jumps`` maps a wave name to its position; ``info`` holds the solver's
    characteristic numbers at that time.
    """

    t: float
    position: np.ndarray
    density: np.ndarray
    velocity: np.ndarray
    pressure: np.ndarray
    specific_internal_energy: np.ndarray
    jumps: dict[str, float] = field(default_factory=dict)
    info: dict[str, float] = field(default_factory=dict)

    def field(self, name: str) -> np.ndarray:
        """Return a field by its standard name."""
        if name not in ("position",) + FIELDS:
            raise KeyError(f"unknown field {name!r}; known: position, {', '.join(FIELDS)}")
        return getattr(self, name)


class ExactSolver:
    """Base class of the exact solvers; see the module docstring for the contract."""

    name: ClassVar[str] = ""
    parameters: ClassVar[dict[str, Parameter]] = {}

    def __init__(self, **kwargs):
        unknown = sorted(set(kwargs) - set(self.parameters))
        if unknown:
            raise ValueError(
                f"{type(self).__name__}: unknown parameter(s) {', '.join(unknown)}; "
                f"known: {', '.join(self.parameters)}"
            )
        values = {k: p.default for k, p in self.parameters.items()}
        values.update(kwargs)
        for key, value in values.items():
            check = self.parameters[key].check
            problem = check(value) if check is not None else None
            if problem:
                raise ValueError(f"{type(self).__name__}: {key} = {value!r} {problem}")
        self.params = values
        self._setup()

    def _setup(self) -> None:
        """Derive constants from ``self.params`` (override; called once)."""

    def __getattr__(self, key):
        params = self.__dict__.get("params", {})
        if key in params:
            return params[key]
        raise AttributeError(f"{type(self).__name__} has no attribute {key!r}")

    def __call__(self, r, t: float) -> ExactSolution:
        """Evaluate the profiles at radii ``r`` (sorted here) and time ``t``."""
        r = np.sort(np.atleast_1d(np.asarray(r, dtype=float)))
        if not np.all(np.isfinite(r)):
            raise ValueError("r must be finite")
        if not math.isfinite(t):
            raise ValueError(f"t = {t!r} must be finite")
        rho, u, p, e = self._profiles(r, float(t))
        return ExactSolution(
            t=float(t),
            position=r,
            density=np.asarray(rho, dtype=float),
            velocity=np.asarray(u, dtype=float),
            pressure=np.asarray(p, dtype=float),
            specific_internal_energy=np.asarray(e, dtype=float),
            jumps={k: float(v) for k, v in self.jumps(float(t)).items()},
            info={k: float(v) for k, v in self.info(float(t)).items()},
        )

    def _profiles(self, r: np.ndarray, t: float):
        raise NotImplementedError

    def jumps(self, t: float) -> dict[str, float]:
        """Positions of the discontinuities and wave edges at time t."""
        return {}

    def info(self, t: float) -> dict[str, float]:
        """Characteristic numbers of the solution at time t."""
        return {}

    @classmethod
    def describe(cls) -> str:
        """One line per parameter: name = default  # doc."""
        return "\n".join(f"{k} = {p.default!r}  # {p.doc}" for k, p in cls.parameters.items())
