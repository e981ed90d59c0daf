"""The result of a grid run, and the L1 distance between piecewise-constant solutions.

A :class:`GridSolution` holds cell averages on cells with faces ``edges``
(cell centres in ``position``), in the standard field names of sph1d.  Read
as piecewise-constant functions, two solutions on any two grids have the
exact L1 distance

    || f_a - f_b ||_1 = int |f_a(r) - f_b(r)| w(r) dr,   w = 1 ("length") or r^nu ("volume"),

over the overlap of their domains, computed on the union of their faces.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from sph1d.model.geometry import geometry_index, shell_volume

FIELDS = ("density", "velocity", "pressure", "specific_internal_energy", "sound_speed")
ARRAYS = ("edges", "position", "mass") + FIELDS


@dataclass
class GridSolution:
    """Cell averages of a grid run at time ``t``.

    Attributes
    ----------
    scheme, geometry : names of the scheme and the geometry
    t : time
    edges : faces, length n + 1 (they move with the gas on a Lagrangian grid)
    position : cell centres (mid-points of the faces), length n
    mass : mass of each cell per unit angle
    density, velocity, pressure, specific_internal_energy, sound_speed : cell values
        (the specific internal energy is NaN for the isothermal gas, which has none)
    steps : time steps taken from the start
    parameters : JSON-ready description of the run (inputs, resolved defaults)
    snapshots : solutions at the requested output times (without snapshots of their own)
    """

    scheme: str
    geometry: str
    t: float
    edges: np.ndarray
    position: np.ndarray
    mass: np.ndarray
    density: np.ndarray
    velocity: np.ndarray
    pressure: np.ndarray
    specific_internal_energy: np.ndarray
    sound_speed: np.ndarray
    steps: int = 0
    parameters: dict = field(default_factory=dict)
    snapshots: list["GridSolution"] = field(default_factory=list)

    @property
    def nu(self) -> int:
        """Geometry index."""
        return geometry_index(self.geometry)

    @property
    def n_cells(self) -> int:
        """Number of cells."""
        return self.position.size

    def field(self, name: str) -> np.ndarray:
        """A field by its standard name."""
        if name not in ARRAYS:
            raise KeyError(f"unknown field {name!r}; known: {', '.join(ARRAYS)}")
        return getattr(self, name)

    def cell_volumes(self) -> np.ndarray:
        """Volume of each cell per unit angle."""
        return shell_volume(self.edges[:-1], self.edges[1:], self.nu)

    def total_mass(self) -> float:
        """Sum of the cell masses (per unit angle)."""
        return float(np.sum(self.mass))

    def total_energy(self) -> float:
        """Internal plus kinetic energy per unit angle (ideal gas)."""
        return float(np.sum(self.mass * (self.specific_internal_energy + 0.5 * self.velocity**2)))

    def sample(self, name: str, r) -> np.ndarray:
        """The field as a piecewise-constant function, evaluated at radii ``r`` inside the grid."""
        r = np.asarray(r, dtype=float)
        if np.any(r < self.edges[0]) or np.any(r > self.edges[-1]):
            raise ValueError(f"r must lie in [{self.edges[0]!r}, {self.edges[-1]!r}]")
        cell = np.clip(np.searchsorted(self.edges, r, side="right") - 1, 0, self.n_cells - 1)
        return self.field(name)[cell]

    # -------------------------------------------------------------- storage
    def to_arrays(self) -> dict[str, np.ndarray]:
        """Flat dict of arrays (snapshots prefixed ``snapshot<k>/``) for np.savez."""
        out = {name: np.asarray(getattr(self, name)) for name in ARRAYS}
        out["meta"] = np.array(json.dumps(self._meta()))
        for k, snap in enumerate(self.snapshots):
            for key, value in snap.to_arrays().items():
                out[f"snapshot{k}/{key}"] = value
        return out

    @classmethod
    def from_arrays(cls, arrays) -> "GridSolution":
        """Inverse of :meth:`to_arrays`."""
        return cls._from(arrays, "")

    @classmethod
    def _from(cls, arrays, prefix: str) -> "GridSolution":
        meta = json.loads(str(arrays[prefix + "meta"]))
        snapshots = []
        k = 0
        while f"{prefix}snapshot{k}/meta" in arrays:
            snapshots.append(cls._from(arrays, f"{prefix}snapshot{k}/"))
            k += 1
        return cls(
            scheme=meta["scheme"],
            geometry=meta["geometry"],
            t=meta["t"],
            steps=meta["steps"],
            parameters=meta["parameters"],
            snapshots=snapshots,
            **{name: np.array(arrays[prefix + name]) for name in ARRAYS},
        )

    def _meta(self) -> dict:
        return {"scheme": self.scheme, "geometry": self.geometry, "t": self.t, "steps": self.steps,
                "parameters": self.parameters}


def l1_distance(a: GridSolution, b: GridSolution, name: str = "density", measure: str = "length") -> float:
    """Exact L1 distance of field ``name`` between two piecewise-constant solutions.

    Parameters
    ----------
    a, b : the solutions (any two grids; the integral runs over the overlap)
    name : field name
    measure : "length" (dr) or "volume" (r^nu dr, per unit angle)
    """
    if measure not in ("length", "volume"):
        raise ValueError(f"measure = {measure!r} is not one of 'length', 'volume'")
    lower = max(a.edges[0], b.edges[0])
    upper = min(a.edges[-1], b.edges[-1])
    if not upper > lower:
        raise ValueError("the two solutions' domains do not overlap")
    cuts = np.union1d(a.edges, b.edges)
    cuts = cuts[(cuts >= lower) & (cuts <= upper)]
    middle = 0.5 * (cuts[:-1] + cuts[1:])
    difference = np.abs(a.sample(name, middle) - b.sample(name, middle))
    if measure == "length":
        weight = np.diff(cuts)
    else:
        weight = shell_volume(cuts[:-1], cuts[1:], a.nu)
    return float(np.sum(difference * weight))
