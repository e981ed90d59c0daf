"""Cell volumes of the grids, written without cancellation.

The volume per unit angle between radii a < b is int_a^b r^nu dr =
(b^(nu+1) - a^(nu+1)) / (nu + 1); evaluated as (b - a) times a positive
factor it keeps full relative precision for thin shells far from the centre:

    nu = 0: b - a,   nu = 1: (b - a)(a + b)/2,   nu = 2: (b - a)(a^2 + a b + b^2)/3.

The Courant width of a cell for the single-stage schemes (forward Euler,
Hancock) is w = (b - a + V / max(a^nu, b^nu)) / 2: it equals b - a in planar
geometry and far from the centre, and is 3/4 (cylinder) or 2/3 (sphere) of it
in the centre cell, where the small volume behind a large face makes the
acoustic modes stiffer.  (A linear stability analysis of the first-order
scheme at rest gives the forward-Euler limits 0.82 and 0.72 of dr / c there,
and runs of small perturbations confirm them; with w both are respected.)
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def shell(a, b, nu):
    """Volume per unit angle of the shell a < r < b (scalars, numba)."""
    if nu == 0:
        return b - a
    if nu == 1:
        return 0.5 * (b - a) * (a + b)
    return (b - a) * (a * a + a * b + b * b) / 3.0


@njit(cache=True, error_model="numpy")
def courant_width(a, b, nu):
    """Courant width of the cell a < r < b for single-stage schemes (see the module docstring)."""
    if nu == 0:
        return b - a
    return 0.5 * (b - a + shell(a, b, nu) / max(a**nu, b**nu))


def courant_widths(edges: np.ndarray, nu: int) -> np.ndarray:
    """:func:`courant_width` of every cell."""
    return np.array([courant_width(a, b, nu) for a, b in zip(edges[:-1], edges[1:])])


def cell_volumes(edges: np.ndarray, nu: int) -> np.ndarray:
    """Volumes per unit angle of the cells between consecutive ``edges`` (same formula as :func:`shell`)."""
    a = np.asarray(edges[:-1], dtype=float)
    b = np.asarray(edges[1:], dtype=float)
    if nu == 0:
        return b - a
    if nu == 1:
        return 0.5 * (b - a) * (a + b)
    return (b - a) * (a * a + a * b + b * b) / 3.0
