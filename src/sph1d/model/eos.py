"""Equations of state P = P(rho, E) behind one interface, in a registry bound to :data:`sph1d.names.EOS`.

Each EOS is a small class with a registry name, validated parameters, and
the integer ``code`` of its name plus a parameter vector ``params(t)`` that
the compiled :func:`sph1d.sph.eos.fill_eos` understands, so the hot path
needs no Python objects.  A new EOS is a name in :data:`sph1d.names.EOS`, a
class here and a branch there (docs/contributing.md).

- ``ideal``:      P = (gamma - 1) rho E,              c^2 = gamma P / rho
- ``isothermal``: P = c(t)^2 rho (E unused),          c = c(t), constant or a
  prescribed function of time (the homothermal gas: temperature uniform in
  space, varying in time)
- ``stiffened``:  P = (gamma - 1) rho E - gamma p_inf, c^2 = gamma (P + p_inf) / rho
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from sph1d import names


class EquationOfState:
    """Contract of an EOS.

    1. ``name``: registry key (its ``code`` follows from :data:`sph1d.names.EOS`);
    2. ``uses_energy``: False if P does not depend on E (then E is not evolved);
    3. ``params(t)``: float64 parameter vector at time t;
    4. ``energy_from_pressure(rho, p)``: E that gives pressure p at density rho
       (for initial conditions given by pressure);
    5. ``from_config(section, sound_speed)``: the EOS of an ``[eos]`` section
       (``sound_speed``: a prescribed c(t), for the EOS that take one).
    """

    name = ""
    code = -1
    uses_energy = True

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        cls.code = names.EOS.code(cls.name)

    @classmethod
    def from_config(cls, section, sound_speed: Callable[[float], float] | None = None) -> "EquationOfState":
        raise NotImplementedError

    def params(self, t: float) -> np.ndarray:
        raise NotImplementedError

    def energy_from_pressure(self, rho, p):
        raise NotImplementedError

    def evaluate(self, rho, e, t: float = 0.0):
        """(P, c) at density rho and energy e, at time t."""
        from sph1d.sph.eos import pressure_and_sound_speed

        rho = np.ascontiguousarray(rho, dtype=float)
        e = np.ascontiguousarray(e, dtype=float)
        return pressure_and_sound_speed(self.code, self.params(t), rho, e)


class IdealGas(EquationOfState):
    """Ideal gas, P = (gamma - 1) rho E."""

    name = "ideal"

    def __init__(self, gamma: float = 1.4):
        if not (isinstance(gamma, (int, float)) and math.isfinite(gamma) and gamma > 1.0):
            raise ValueError(f"eos.gamma = {gamma!r} must be a number > 1")
        self.gamma = float(gamma)
        self._params = np.array([self.gamma])

    @classmethod
    def from_config(cls, section, sound_speed=None):
        return cls(section.gamma)

    def params(self, t):
        return self._params

    def energy_from_pressure(self, rho, p):
        return np.asarray(p, dtype=float) / ((self.gamma - 1.0) * np.asarray(rho, dtype=float))


class StiffenedGas(EquationOfState):
    """Stiffened gas, P = (gamma - 1) rho E - gamma p_inf."""

    name = "stiffened"

    def __init__(self, gamma: float = 4.4, p_inf: float = 0.0):
        if not (isinstance(gamma, (int, float)) and math.isfinite(gamma) and gamma > 1.0):
            raise ValueError(f"eos.gamma = {gamma!r} must be a number > 1")
        if not (isinstance(p_inf, (int, float)) and math.isfinite(p_inf) and p_inf >= 0.0):
            raise ValueError(f"eos.p_inf = {p_inf!r} must be a number >= 0")
        self.gamma = float(gamma)
        self.p_inf = float(p_inf)
        self._params = np.array([self.gamma, self.p_inf])

    @classmethod
    def from_config(cls, section, sound_speed=None):
        return cls(section.gamma, section.p_inf)

    def params(self, t):
        return self._params

    def energy_from_pressure(self, rho, p):
        p = np.asarray(p, dtype=float)
        return (p + self.gamma * self.p_inf) / ((self.gamma - 1.0) * np.asarray(rho, dtype=float))


class Isothermal(EquationOfState):
    """Isothermal or homothermal gas, P = c(t)^2 rho; c a constant or a function of t.

    ``sound_speed`` is always a function of time.
    """

    name = "isothermal"
    uses_energy = False

    def __init__(self, sound_speed: float | Callable[[float], float] = 1.0):
        if callable(sound_speed):
            self.sound_speed = sound_speed
        else:
            if not (isinstance(sound_speed, (int, float)) and math.isfinite(sound_speed) and sound_speed > 0):
                raise ValueError(f"eos.sound_speed = {sound_speed!r} must be a number > 0")
            value = float(sound_speed)
            self.sound_speed = lambda t: value

    @classmethod
    def from_config(cls, section, sound_speed=None):
        return cls(sound_speed if sound_speed is not None else section.sound_speed)

    def params(self, t):
        c = float(self.sound_speed(t))
        if not (math.isfinite(c) and c > 0):
            raise ValueError(f"the prescribed sound speed c(t) = {c!r} at t = {t:g} must be > 0")
        return np.array([c])

    def energy_from_pressure(self, rho, p):
        return np.zeros_like(np.asarray(rho, dtype=float))


EOS = {cls.name: cls for cls in (IdealGas, Isothermal, StiffenedGas)}
names.EOS.require(EOS, "the equations of state of sph1d.model.eos")
