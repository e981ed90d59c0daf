"""The particle state: a struct of arrays, and the glossary of its short names.

Inside the compiled loops sph1d uses short names; files, the public API, the
exact and the reference solutions use the long standard names:

====== ============================ ==========================================
short  standard name                meaning
====== ============================ ==========================================
r      position                     radius (nu = 1, 2) or coordinate x (nu = 0)
u      velocity                     radial velocity U
e      specific_internal_energy     internal energy per unit mass E
rho    density                      density
p      pressure                     pressure (from the EOS)
c      sound_speed                  sound speed (from the EOS)
m      mass                         mass per unit area (nu = 0), per radian and
                                    unit length (nu = 1), per steradian (nu = 2)
h      smoothing_length             smoothing length; the kernel support is 2h
s      viscosity_switch             factor of the artificial viscosity, in [sph.switch_floor, 1]
                                    (1 everywhere without the switch)
mu     (linear mass)                m / r^nu, the mass of a planar slab
w      (flux variable)              r^nu u
t      time                         time
====== ============================ ==========================================
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

STANDARD_NAMES = {
    "r": "position",
    "u": "velocity",
    "e": "specific_internal_energy",
    "rho": "density",
    "p": "pressure",
    "c": "sound_speed",
    "m": "mass",
    "h": "smoothing_length",
    "s": "viscosity_switch",
}


@dataclass
class ParticleState:
    """Particles at one time; arrays are contiguous float64 of equal length."""

    t: float
    r: np.ndarray
    u: np.ndarray
    e: np.ndarray
    rho: np.ndarray
    p: np.ndarray
    c: np.ndarray
    m: np.ndarray
    h: np.ndarray
    s: np.ndarray | None = None  # None: 1 everywhere (no switch)

    def __post_init__(self):
        if self.s is None:
            self.s = np.ones(np.shape(self.r))

    @property
    def n(self) -> int:
        """Number of particles."""
        return self.r.size

    def copy(self) -> "ParticleState":
        """A deep copy."""
        return ParticleState(self.t, *(getattr(self, f.name).copy() for f in fields(self)[1:]))

    def as_dict(self) -> dict[str, np.ndarray]:
        """The arrays under their standard names."""
        return {long: getattr(self, short) for short, long in STANDARD_NAMES.items()}

    # standard names, so a state lines up field by field with exact solutions
    position = property(lambda self: self.r)
    velocity = property(lambda self: self.u)
    specific_internal_energy = property(lambda self: self.e)
    density = property(lambda self: self.rho)
    pressure = property(lambda self: self.p)
    sound_speed = property(lambda self: self.c)
    mass = property(lambda self: self.m)
    smoothing_length = property(lambda self: self.h)
    viscosity_switch = property(lambda self: self.s)

    def total_mass(self) -> float:
        """sum_i m_i (per unit angle)."""
        return float(np.sum(self.m))

    def kinetic_energy(self) -> float:
        """sum_i m_i u_i^2 / 2 (per unit angle)."""
        return float(0.5 * np.sum(self.m * self.u**2))

    def internal_energy(self) -> float:
        """sum_i m_i e_i (per unit angle)."""
        return float(np.sum(self.m * self.e))

    def total_energy(self) -> float:
        """Kinetic plus internal energy (per unit angle)."""
        return self.kinetic_energy() + self.internal_energy()
