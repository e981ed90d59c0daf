"""Initial state of a grid: piecewise-constant regions or a profile, as exact cell averages.

A finite-volume cell holds averages of the conserved densities over its
volume V_j = int r^nu dr (per unit angle):

    rho_j = (1/V_j) int rho dV,  (rho u)_j = (1/V_j) int rho u dV,
    (rho E)_j = (1/V_j) int (P/(gamma-1) + rho u^2/2) dV.

For :class:`Region` lists the averages are exact: each region contributes its
value times the fraction of the cell's volume it fills, which is exactly 1
for a cell inside one region (so a uniform region gives exactly equal cells).
A profile ``r -> (rho, u, P)`` is integrated with a 5-point Gauss-Legendre
rule per cell, exact for polynomial integrands of degree 9.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence, Union

import numpy as np

from sph1d.model.geometry import shell_volume
from sph1d.reference._checks import real_number
from sph1d.reference.gas import IdealGas, IsothermalGas


@dataclass(frozen=True)
class Region:
    """Uniform gas (density, velocity, pressure) on (previous region's r_max, r_max].

    For an isothermal gas the pressure may be omitted; if given it must equal
    c(t_start)^2 density.
    """

    r_max: float
    density: float
    velocity: float = 0.0
    pressure: float | None = None

    def __post_init__(self):
        real_number("Region r_max", self.r_max)
        real_number("Region density", self.density, above=0.0)
        real_number("Region velocity", self.velocity)
        if self.pressure is not None:
            real_number("Region pressure", self.pressure, at_least=0.0)


Initial = Union[Sequence[Region], Callable[[np.ndarray], tuple]]

_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(5)


def check_initial(initial: Initial, r_min: float, r_max: float, gas, t_start: float) -> None:
    """Check that ``initial`` is a callable or an ordered list of regions covering the domain."""
    if callable(initial):
        return
    if isinstance(initial, Region):
        initial = [initial]
    try:
        regions = list(initial)
    except TypeError:
        raise ValueError(f"initial = {initial!r} must be a list of Region or a function r -> (rho, u, p)") from None
    if not regions or not all(isinstance(region, Region) for region in regions):
        raise ValueError(f"initial = {initial!r} must be a non-empty list of Region or a function r -> (rho, u, p)")
    bounds = [region.r_max for region in regions]
    if any(b >= a for a, b in zip(bounds[1:], bounds[:-1])):
        raise ValueError(f"initial: the regions' r_max {bounds} must increase")
    if bounds[-1] < r_max - 1e-12 * (r_max - r_min):
        raise ValueError(f"initial: the last region ends at r_max = {bounds[-1]!r}, before the domain end {r_max!r}")
    for region in regions:
        if isinstance(gas, IdealGas) and region.pressure is None:
            raise ValueError(f"initial: {region} needs a pressure (ideal gas)")
        if isinstance(gas, IsothermalGas) and region.pressure is not None:
            expected = gas.sound_speed_squared(t_start) * region.density
            if not np.isclose(region.pressure, expected, rtol=1e-12, atol=0.0):
                raise ValueError(
                    f"initial: {region} has pressure {region.pressure!r}, but the isothermal gas "
                    f"fixes P = c^2 rho = {expected!r} (omit the pressure)"
                )


def region_boundaries(initial: Initial, r_min: float, r_max: float) -> list[float]:
    """Interior discontinuities of a region list (none for a profile)."""
    if callable(initial):
        return []
    regions = [initial] if isinstance(initial, Region) else list(initial)
    return [region.r_max for region in regions[:-1] if r_min < region.r_max < r_max]


def snap_edges(edges: np.ndarray, discontinuities: Sequence[float]) -> np.ndarray:
    """Move the interior face nearest to each discontinuity onto it.

    Used by the Lagrangian grid, whose faces then carry the contact for ever
    instead of starting it in a mixed cell.  A face moves by at most half a
    cell; two discontinuities nearest to the same face leave the second one
    in a mixed cell.
    """
    edges = edges.copy()
    moved = set()
    for r in discontinuities:
        k = int(np.argmin(np.abs(edges[1:-1] - r))) + 1
        if k not in moved:
            edges[k] = r
            moved.add(k)
    return edges


def cell_averages(initial: Initial, edges: np.ndarray, nu: int, gas):
    """Volume averages of density, momentum density and total-energy density per cell.

    Returns
    -------
    density, momentum, energy : arrays of length ``len(edges) - 1``; energy is
    zero for an isothermal gas (it has no energy equation).
    """
    if callable(initial):
        return _profile_averages(initial, edges, nu, gas)
    regions = [initial] if isinstance(initial, Region) else list(initial)
    n = len(edges) - 1
    density = np.zeros(n)
    momentum = np.zeros(n)
    energy = np.zeros(n)
    volume = shell_volume(edges[:-1], edges[1:], nu)
    lower = edges[0]
    for region in regions:
        a = np.clip(edges[:-1], lower, region.r_max)
        b = np.clip(edges[1:], lower, region.r_max)
        fraction = shell_volume(a, b, nu) / volume
        density += region.density * fraction
        momentum += region.density * region.velocity * fraction
        if isinstance(gas, IdealGas):
            energy += (region.pressure / (gas.gamma - 1.0) + 0.5 * region.density * region.velocity**2) * fraction
        lower = max(lower, region.r_max)
    return density, momentum, energy


def _profile_averages(profile, edges: np.ndarray, nu: int, gas):
    half = 0.5 * (edges[1:] - edges[:-1])
    centre = 0.5 * (edges[1:] + edges[:-1])
    r = centre[:, None] + half[:, None] * _GAUSS_NODES[None, :]
    weight = half[:, None] * _GAUSS_WEIGHTS[None, :] * r**nu
    rho, u, p = (np.broadcast_to(np.asarray(q, dtype=float), r.shape) for q in profile(r))
    if not (np.all(np.isfinite(rho)) and np.all(rho > 0)):
        raise ValueError("initial: the profile's density must be finite and > 0 on the domain")
    if not np.all(np.isfinite(u)):
        raise ValueError("initial: the profile's velocity must be finite on the domain")
    volume = np.sum(weight, axis=1)
    density = np.sum(weight * rho, axis=1) / volume
    momentum = np.sum(weight * rho * u, axis=1) / volume
    if isinstance(gas, IdealGas):
        if not (np.all(np.isfinite(p)) and np.all(p >= 0)):
            raise ValueError("initial: the profile's pressure must be finite and >= 0 on the domain")
        energy = np.sum(weight * (p / (gas.gamma - 1.0) + 0.5 * rho * u**2), axis=1) / volume
    else:
        energy = np.zeros_like(density)
    return density, momentum, energy
