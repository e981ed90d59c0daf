"""Pressure and sound speed of every equation of state, compiled: one branch per code of names.EOS.

- ``ideal``:      P = (gamma - 1) rho E,               c^2 = gamma P / rho        params [gamma]
- ``isothermal``: P = c(t)^2 rho (E unused),           c = c(t)                   params [c(t)]
- ``stiffened``:  P = (gamma - 1) rho E - gamma p_inf,  c^2 = gamma (P + p_inf) / rho   params [gamma, p_inf]

The Python side (:mod:`sph1d.model.eos`) gives the code and the parameter
vector at each time; an unknown code gives nan (which every check catches),
and cannot be configured.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sph1d.names import EOS
from sph1d.sph.layout import SC, SE, SP, SRHO

IDEAL = EOS.code("ideal")
ISOTHERMAL = EOS.code("isothermal")
STIFFENED = EOS.code("stiffened")


@njit(cache=True, error_model="numpy")
def fill_eos(code, params, rho, e, p, c):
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
    elif code == STIFFENED:
        gm1 = params[0] - 1.0
        for i in range(n):
            p[i] = gm1 * rho[i] * e[i] - params[0] * params[1]
            c[i] = math.sqrt(max(params[0] * (p[i] + params[1]) / rho[i], 0.0))
    else:
        for i in range(n):
            p[i] = np.nan
            c[i] = np.nan


@njit(cache=True, error_model="numpy")
def pressure_and_sound_speed(code, params, rho, e):
    """Return (P, c) arrays for density rho and specific internal energy e."""
    p = np.empty(rho.size)
    c = np.empty(rho.size)
    fill_eos(code, params, rho, e, p, c)
    return p, c


@njit(cache=True, error_model="numpy")
def eos_rows(P, params, S, lo, hi):
    """P and c of particles lo..hi-1 of a state array; E = P / rho = c^2 where P does not depend on E."""
    fill_eos(P.eos, params, S[SRHO, lo:hi], S[SE, lo:hi], S[SP, lo:hi], S[SC, lo:hi])
    if not P.uses_energy:
        for i in range(lo, hi):
            S[SE, i] = S[SC, i] * S[SC, i]
