"""Geometry of one-dimensional symmetric flow: names, the index nu, shell volumes.

The symmetry index nu is 0 for planar, 1 for cylindrical and 2 for spherical
flow.  Masses in sph1d are per unit area (planar), per radian and unit length
(cylindrical) or per steradian (spherical), so the mass of a shell between
radii a < b of density rho is ``rho * shell_volume(a, b, nu)`` with

    shell_volume(a, b, nu) = (b**(nu+1) - a**(nu+1)) / (nu + 1),

and the whole shell carries ``full_angle(nu)`` times that (1, 2*pi, 4*pi).
This module is a leaf: the exact and reference solvers may import it.
"""

from __future__ import annotations

import math

import numpy as np

GEOMETRIES = ("planar", "cylindrical", "spherical")


def geometry_index(geometry: str | int) -> int:
    """Return nu (0, 1, 2) for a geometry name or index; raise ValueError otherwise."""
    if isinstance(geometry, str):
        if geometry in GEOMETRIES:
            return GEOMETRIES.index(geometry)
        raise ValueError(
            f"geometry = {geometry!r} is not one of {', '.join(GEOMETRIES)} (or nu = 0, 1, 2)"
        )
    if isinstance(geometry, (int, np.integer)) and not isinstance(geometry, bool) and 0 <= geometry <= 2:
        return int(geometry)
    raise ValueError(f"nu = {geometry!r} is not one of 0 (planar), 1 (cylindrical), 2 (spherical)")


def geometry_name(geometry: str | int) -> str:
    """Return the name ('planar', 'cylindrical', 'spherical') for a name or index."""
    return GEOMETRIES[geometry_index(geometry)]


def full_angle(nu: int) -> float:
    """Measure of the full angle: 1 (planar), 2*pi (cylindrical), 4*pi (spherical)."""
    return (1.0, 2.0 * math.pi, 4.0 * math.pi)[nu]


def shell_volume(a, b, nu: int):
    """Volume per unit angle between radii a and b: (b^(nu+1) - a^(nu+1)) / (nu+1)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return (b ** (nu + 1) - a ** (nu + 1)) / (nu + 1)


def shell_width(r, volume, nu: int):
    """Width Delta of the shell centred on r that holds ``volume`` per unit angle.

    Solves shell_volume(r - Delta/2, r + Delta/2, nu) = volume.  Where that
    shell would reach past the centre (Delta/2 > r) the particle is a ball
    and its width is the ball's radius R, shell_volume(0, R, nu) = volume;
    both agree at r = R/2, where the shell is [0, R].  Far from the axis
    Delta = volume / r^nu (exactly so for nu = 0 and nu = 1).  For nu = 2 the
    cubic (2/3) a^3 + 2 r^2 a = V, a = Delta/2, is solved by Newton's method
    from above (the function is convex, so it converges monotonically).
    """
    r = np.asarray(r, dtype=float)
    volume = np.asarray(volume, dtype=float)
    if nu == 0:
        return volume.copy()
    ball = ((nu + 1) * volume) ** (1.0 / (nu + 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        if nu == 1:
            half = volume / (2.0 * r)
        else:
            half = np.minimum(volume / (2.0 * r * r), 0.5 * ball)
            for _ in range(8):
                half = half - ((2.0 / 3.0) * half**3 + 2.0 * r * r * half - volume) / (2.0 * half * half + 2.0 * r * r)
    return np.where(half > r, ball, 2.0 * half)
