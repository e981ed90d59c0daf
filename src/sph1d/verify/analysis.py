"""Particles to fields on a grid, error norms, practical convergence orders.

The smooth SPH approximation of a particle field at any point x (Zubov &
Lebedev, after eq. 6):

    <f(x)> = sum_i (m_i / rho_i) f_i W(x - x_i; h_i)                   (nu = 0)
    <f(r)> = sum_i (m_i / rho_i) f_i K(r, r_i; h_i)                    (nu = 1, 2)

with K the shell- or ring-averaged kernel of :mod:`sph1d.sph.averaged`; far from
the axis K(r, r_i) -> W(r - r_i)/r^nu, the paper's form with linear masses
m_i / r_i^nu, and at the axis it stays finite where m_i / r_i^nu does not.
Mirror images of the particles beyond walls (and, for nu = 0, a symmetry
plane) are included, so the approximation does not sag at the ends
(velocities are mirrored as 2 U_w - u, every other field as is).  The L1 error of a field against a
reference given on a grid x_k is the trapezoidal integral
sum |<f>(x) - f_ref(x)| dx over the grid (plain dr, not r^nu dr), and the
practical order between resolutions N_k and N_{k+1} = 2 N_k is

    alpha_k = log2( ||f_k - f_ref||_L1 / ||f_{k+1} - f_ref||_L1 )     (eq. 6)
"""

from __future__ import annotations

import numpy as np
from numba import njit

from sph1d.names import KERNELS
from sph1d.sph.averaged import averaged_kernel
from sph1d.sph.kernels import w1
from sph1d.sph.variants import KERNEL, NU, specialised
from sph1d.state import ParticleState


@njit(cache=True, error_model="numpy")
def _smooth_sum(x, r, weight, values, h):
    """sum_i weight_i values_i W(x - r_i; h_i) (NU = 0) or K(x, r_i; h_i), for sorted x and r (the kernel
    KERNEL; both loop constants, sph.variants)."""
    out = np.zeros(x.size)
    h_max = h.max()
    lo = 0
    for k in range(x.size):
        while lo < r.size and r[lo] < x[k] - 2.0 * h_max:
            lo += 1
        i = lo
        total = 0.0
        while i < r.size and r[i] < x[k] + 2.0 * h_max:
            if NU == 0:
                total += weight[i] * values[i] * w1(KERNEL, x[k] - r[i], h[i])
            else:
                total += weight[i] * values[i] * averaged_kernel(NU, KERNEL, x[k], r[i], h[i])[0]
            i += 1
        out[k] = total
    return out


FIELDS = {
    "density": "rho",
    "velocity": "u",
    "pressure": "p",
    "specific_internal_energy": "e",
}


def smoothed(state: ParticleState, x, field: str = "density", *, nu: int = 0,
             left: tuple[str, float, float] | None = None, right: tuple[str, float, float] | None = None,
             kernel: str = "cubic") -> np.ndarray:
    """<f(x)> of a particle field at the points x (any order).

    ``left``/``right``: (kind, position, velocity) of a mirroring end
    ('wall', 'piston', 'centre'); other kinds add no images.
    """
    if field not in FIELDS:
        raise ValueError(f"unknown field {field!r}; known: {', '.join(FIELDS)}")
    x = np.asarray(x, dtype=float)
    values = getattr(state, FIELDS[field])
    weight = state.m / state.rho
    parts_r, parts_w, parts_f, parts_h = [state.r], [weight], [values], [state.h]
    for end in (left, right):
        if end is None or end[0] not in ("wall", "piston", "centre") or (nu > 0 and end[0] == "centre"):
            continue
        _, x_w, u_w = end
        near = np.abs(state.r - x_w) < 2.0 * state.h.max()
        image_f = 2.0 * u_w - values[near] if field == "velocity" else values[near]
        parts_r.append(2.0 * x_w - state.r[near])
        parts_w.append(weight[near])
        parts_f.append(image_f)
        parts_h.append(state.h[near])
    r = np.concatenate(parts_r)
    order = np.argsort(r, kind="stable")
    sorted_x = np.argsort(x, kind="stable")
    out = np.empty(x.size)
    smooth_sum = specialised(_smooth_sum, {"NU": nu, "KERNEL": KERNELS.code(kernel)})
    out[sorted_x] = smooth_sum(
        np.ascontiguousarray(np.abs(x[sorted_x]) if nu else x[sorted_x]), np.ascontiguousarray(r[order]),
        np.concatenate(parts_w)[order], np.concatenate(parts_f)[order], np.concatenate(parts_h)[order],
    )
    return out


def l1_norm(x, f) -> float:
    """Trapezoidal integral of |f| over the sorted points x."""
    x = np.asarray(x, dtype=float)
    f = np.abs(np.asarray(f, dtype=float))
    return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))


def window_mean_error(r, values, exact, r_min: float, r_max: float) -> float:
    """Mean of |f_i - f_exact(r_i)| over the particles with r_min <= r_i <= r_max, each weighted by its
    spacing (numpy's gradient of r): LLNL Spheral's measure of Noh's problem, there with f = rho on
    0.05 <= r <= 0.35; NaN if no particle lies in the window."""
    r = np.asarray(r, dtype=float)
    width = np.gradient(r)
    inside = (r >= r_min) & (r <= r_max)
    if not inside.any():
        return float("nan")
    deviation = np.abs(np.asarray(values, dtype=float) - np.asarray(exact, dtype=float))
    return float(np.sum(deviation[inside] * width[inside]) / np.sum(width[inside]))


def practical_orders(errors) -> np.ndarray:
    """alpha_k = log2(e_k / e_{k+1}) for errors at resolutions doubling from one to the next."""
    errors = np.asarray(errors, dtype=float)
    return np.log2(errors[:-1] / errors[1:])


def crossing(r, f, level: float, near: float) -> float:
    """Where the particle field f(r) crosses ``level`` (linear in between), nearest to ``near``.

    With level half-way between the states on the two sides of a shock this
    is the SPH shock position; nan if f never crosses the level.
    """
    r = np.asarray(r, dtype=float)
    f = np.asarray(f, dtype=float) - level
    k = np.flatnonzero(np.sign(f[:-1]) * np.sign(f[1:]) < 0)
    if k.size == 0:
        return float("nan")
    positions = r[k] - f[k] * (r[k + 1] - r[k]) / (f[k + 1] - f[k])
    return float(positions[np.argmin(np.abs(positions - near))])
