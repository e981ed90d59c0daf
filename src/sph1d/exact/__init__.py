"""Exact solutions of the problems of sph1d, independent of the SPH core.

Each solver keeps the contract of :mod:`sph1d.exact._base`: parameters
declared as data and validated, ``solver(r, t)`` returning an
:class:`ExactSolution` with the standard field names and the jump locations.
``SOLVERS`` maps a solver name to its class.

The solvers are imported on first use (PEP 562), so that importing sph1d does
not import scipy's integrators (start-up time of the command line).
"""

from importlib import import_module

from sph1d.exact._base import ExactSolution, ExactSolver, Parameter

_HOMES = {
    "GuderleySolver": "guderley",
    "HomothermalSolver": "homothermal",
    "NohSolver": "noh",
    "RiemannSolver": "riemann",
    "StarState": "riemann",
    "SedovSolver": "sedov",
}

__all__ = ["SOLVERS", "ExactSolution", "ExactSolver", "Parameter", *_HOMES]


def __getattr__(name):
    if name in _HOMES:
        value = getattr(import_module(f"sph1d.exact.{_HOMES[name]}"), name)
    elif name == "SOLVERS":
        solvers = [__getattr__(n) for n in _HOMES if n != "StarState"]
        value = {cls.name: cls for cls in solvers}
    else:
        raise AttributeError(f"module 'sph1d.exact' has no attribute {name!r}")
    globals()[name] = value
    return value
