"""Initial particles from the regions of a configuration.

Particle i stands for the shell [a_i, b_i]; its mass per unit angle is the
exact integral of the initial density over the shell,

    m_i = sum_k rho_k * shell_volume(max(a_i, lo_k), min(b_i, hi_k), nu),

and its velocity and specific internal energy are the mass-weighted shell
averages, so the particles carry exactly the mass, momentum and energy of the
initial data.  Its density is m_i / shell_volume(a_i, b_i).  Shells are of
equal width (``uniform``) or equal mass (``equal-mass``); particle positions
are the shell midpoints.
"""

from __future__ import annotations

import numpy as np

from sph1d.config import Config
from sph1d.model.eos import EquationOfState
from sph1d.model.geometry import shell_volume
from sph1d.state import ParticleState


def region_table(config: Config, eos: EquationOfState) -> tuple[np.ndarray, ...]:
    """Arrays (lo, hi, rho, u, e) of the initial regions, e from pressure if given."""
    regions = config.initial.regions
    hi = np.array([reg["r_max"] for reg in regions], dtype=float)
    lo = np.concatenate(([config.geometry.r_min], hi[:-1]))
    rho = np.array([reg["density"] for reg in regions], dtype=float)
    u = np.array([reg.get("velocity", 0.0) for reg in regions], dtype=float)
    if eos.uses_energy:
        e = np.array(
            [
                reg["specific_internal_energy"]
                if "specific_internal_energy" in reg
                else float(eos.energy_from_pressure(reg["density"], reg["pressure"]))
                for reg in regions
            ],
            dtype=float,
        )
    else:
        e = np.zeros(len(regions))
    return lo, hi, rho, u, e


def shell_edges(config: Config, eos: EquationOfState) -> np.ndarray:
    """The n + 1 shell edges: equal widths, or equal masses of the initial density."""
    g, n = config.geometry, config.particles.n
    if config.particles.spacing == "uniform":
        return np.linspace(g.r_min, g.r_max, n + 1)
    lo, hi, rho, _, _ = region_table(config, eos)
    nu = g.nu
    region_mass = rho * shell_volume(lo, hi, nu)
    cumulative = np.concatenate(([0.0], np.cumsum(region_mass)))
    targets = cumulative[-1] * np.arange(n + 1) / n
    k = np.clip(np.searchsorted(cumulative, targets, side="right") - 1, 0, len(rho) - 1)
    # inside region k: (r^(nu+1) - lo^(nu+1)) / (nu+1) = (M - M_k) / rho_k
    edges = (lo[k] ** (nu + 1) + (nu + 1) * (targets - cumulative[k]) / rho[k]) ** (1.0 / (nu + 1))
    edges[0], edges[-1] = g.r_min, g.r_max
    return edges


def initial_state(config: Config, eos: EquationOfState) -> ParticleState:
    """Particles for the configuration's regions (h, p, c still to be set by the scheme)."""
    nu = config.geometry.nu
    edges = shell_edges(config, eos)
    a, b = edges[:-1], edges[1:]
    lo, hi, rho, u, e = region_table(config, eos)
    mass = np.zeros(a.size)
    momentum = np.zeros(a.size)
    energy = np.zeros(a.size)
    for k in range(rho.size):
        overlap = shell_volume(np.clip(a, lo[k], hi[k]), np.clip(b, lo[k], hi[k]), nu) * rho[k]
        mass += overlap
        momentum += overlap * u[k]
        energy += overlap * e[k]
    r = 0.5 * (a + b)
    volume = shell_volume(a, b, nu)
    zeros = np.zeros(a.size)
    state = ParticleState(
        t=config.time.t_start,
        r=r,
        u=momentum / mass,
        e=energy / mass,
        rho=mass / volume,
        p=zeros.copy(),
        c=zeros.copy(),
        m=mass,
        h=zeros.copy(),
    )
    return state
