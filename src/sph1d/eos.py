"""Equations of state P = P(rho, E) behind one interface.

Each EOS is a small class with a registry name, validated parameters, and an
integer ``code`` plus a parameter vector ``params(t)`` that the compiled
:func:`pressure_and_sound_speed` understands, so the hot path needs no Python
objects.  A new EOS adds a class here and a branch there.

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
from numba import njit

IDEAL = 0
ISOTHERMAL = 1
STIFFENED = 2


@njit(cache=True, error_model="numpy")
def pressure_and_sound_speed(code, params, rho, e):
    """Return (P, c) arrays for density rho and specific internal energy e."""
    p = np.empty(rho.size)
    c = np.empty(rho.size)
    eos_fill(code, params, rho, e, p, c)
    return p, c


@njit(cache=True, error_model="numpy")
def eos_fill(code, params, rho, e, p, c):
    """Write P and c for density rho and specific internal energy e into p and c."""
    n = rho.size
    if code == IDEAL:
        gm1 = params[0] - 1.0
        for i in range(n):
            p[i] = gm1 * rho[i] * e[i]
            c[i] = math.sqrt(max(params[0] * p[i] / rho[i], 0.0))
    elif code == ISOTHERMAL:
        for i in range(n):
            p[i] = params[0] * params[0] * rho[i]
            c[i] = params[0]
    else:
        gm1 = params[0] - 1.0
        for i in range(n):
            p[i] = gm1 * rho[i] * e[i] - params[0] * params[1]
            c[i] = math.sqrt(max(params[0] * (p[i] + params[1]) / rho[i], 0.0))


class EquationOfState:
    """Contract of an EOS.

    1. ``name``: registry key; ``code``: branch of :func:`pressure_and_sound_speed`;
    2. ``uses_energy``: False if P does not depend on E (then E is not evolved);
    3. ``params(t)``: float64 parameter vector at time t;
    4. ``energy_from_pressure(rho, p)``: E that gives pressure p at density rho
       (for initial conditions given by pressure).
    """

    name = ""
    code = -1
    uses_energy = True

    def params(self, t: float) -> np.ndarray:
        raise NotImplementedError

    def energy_from_pressure(self, rho, p):
        raise NotImplementedError

    def evaluate(self, rho, e, t: float = 0.0):
        """(P, c) at density rho and energy e, at time t."""
        rho = np.ascontiguousarray(rho, dtype=float)
        e = np.ascontiguousarray(e, dtype=float)
        return pressure_and_sound_speed(self.code, self.params(t), rho, e)


class IdealGas(EquationOfState):
    """Ideal gas, P = (gamma - 1) rho E."""

    name = "ideal"
    code = IDEAL

    def __init__(self, gamma: float = 1.4):
        if not (isinstance(gamma, (int, float)) and math.isfinite(gamma) and gamma > 1.0):
            raise ValueError(f"eos.gamma = {gamma!r} must be a number > 1")
        self.gamma = float(gamma)
        self._params = np.array([self.gamma])

    def params(self, t):
        return self._params

    def energy_from_pressure(self, rho, p):
        return np.asarray(p, dtype=float) / ((self.gamma - 1.0) * np.asarray(rho, dtype=float))


class StiffenedGas(EquationOfState):
    """Stiffened gas, P = (gamma - 1) rho E - gamma p_inf."""

    name = "stiffened"
    code = STIFFENED

    def __init__(self, gamma: float = 4.4, p_inf: float = 0.0):
        if not (isinstance(gamma, (int, float)) and math.isfinite(gamma) and gamma > 1.0):
            raise ValueError(f"eos.gamma = {gamma!r} must be a number > 1")
        if not (isinstance(p_inf, (int, float)) and math.isfinite(p_inf) and p_inf >= 0.0):
            raise ValueError(f"eos.p_inf = {p_inf!r} must be a number >= 0")
        self.gamma = float(gamma)
        self.p_inf = float(p_inf)
        self._params = np.array([self.gamma, self.p_inf])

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
    code = ISOTHERMAL
    uses_energy = False

    def __init__(self, sound_speed: float | Callable[[float], float] = 1.0):
        if callable(sound_speed):
            self.sound_speed = sound_speed
        else:
            if not (isinstance(sound_speed, (int, float)) and math.isfinite(sound_speed) and sound_speed > 0):
                raise ValueError(f"eos.sound_speed = {sound_speed!r} must be a number > 0")
            value = float(sound_speed)
            self.sound_speed = lambda t: value

    def params(self, t):
        c = float(self.sound_speed(t))
        if not (math.isfinite(c) and c > 0):
            raise ValueError(f"the prescribed sound speed c(t) = {c!r} at t = {t:g} must be > 0")
        return np.array([c])

    def energy_from_pressure(self, rho, p):
        return np.zeros_like(np.asarray(rho, dtype=float))


EOS = {cls.name: cls for cls in (IdealGas, Isothermal, StiffenedGas)}
