"""Riemann solvers at cell faces, for the grid solvers (numba; one face, or arrays of faces).

Two gas laws, chosen by an integer switch (:data:`IDEAL`, :data:`ISOTHERMAL`):
the ideal gas P = (gamma - 1) rho e, and the isothermal gas P = c^2 rho, whose
sound speed c may change in time (the homothermal gas) but is uniform in
space at any instant, so that it enters here as the number ``csq = c^2``.

Two kinds of answer are needed:

* the Eulerian solvers need the flux F = (rho u, rho u^2 + P, u (rho E + P))
  through a face at rest, and the pressure on it: :func:`face_fluxes`
  (the exact solution sampled at x/t = 0, or HLLC);
* the Lagrangian solvers need the velocity u* and pressure P* of the face,
  which moves with the contact: :func:`star_state`, :func:`hllc_stars`.

The exact solver follows Toro, *Riemann Solvers and Numerical Methods for
Fluid Dynamics*, 3rd ed. (2009), ch. 4 (pressure function, Newton iteration)
and, for the isothermal gas, the same construction with the shock relation
u_K - u* = c (rho* - rho_K) / sqrt(rho* rho_K) and the rarefaction relation
u_K - u* = c ln(rho*/rho_K).  HLLC is the three-wave solver of Toro, Spruce &
Speares (Shock Waves 4, 1994, 25) with the wave-speed bounds of Einfeldt
(SIAM J. Numer. Anal. 25, 1988, 294) as Batten et al. (SIAM J. Sci. Comput.
18, 1997, 1553) recommend; for the isothermal gas (no contact wave) it is
the two-wave HLL solver of Harten, Lax & van Leer (SIAM Rev. 25, 1983, 35).

All branches return exactly the common state when the two states are equal,
so that gas at rest stays exactly at rest.  The kernels use IEEE division
(``error_model="numpy"``: no Python zero-division checks), which lets the
branch-free HLLC loops vectorise.
"""

from __future__ import annotations

import math

from numba import njit

IDEAL = 0
"""Gas-law switch: ideal gas P = (gamma - 1) rho e."""
ISOTHERMAL = 1
"""Gas-law switch: isothermal gas P = c^2 rho (c may depend on time)."""

HLLC = 0
"""Riemann-solver switch: the approximate HLLC (HLL for the isothermal gas) solver."""
EXACT = 1
"""Riemann-solver switch: the exact (iterative) solver."""

_NEWTON_ITERATIONS = 60
_NEWTON_TOLERANCE = 1e-13
_TINY = 1e-300


# --------------------------------------------------------------------- ideal gas
@njit(cache=True, error_model="numpy")
def _pressure_function(p, pk, ak, bk, fan, inv_impedance, z):
    """Toro's f_K(P) and its derivative: the velocity jump across the K-wave.

    Shock (P > P_K):   f_K = (P - P_K) sqrt(A_K / (P + B_K)),
                       A_K = 2 / ((gamma + 1) rho_K), B_K = (gamma - 1) P_K / (gamma + 1);
    rarefaction:       f_K = 2 c_K / (gamma - 1) ((P / P_K)^z - 1),  z = (gamma - 1) / (2 gamma),
                       f_K' = (P / P_K)^(z - 1) / (rho_K c_K)
    (Toro 2009, eqs. 4.6-4.7, 4.37).  ``fan`` = 2 c_K / (gamma - 1), ``inv_impedance`` = 1 / (rho_K c_K).
    """
    if p > pk:
        q = math.sqrt(ak / (p + bk))
        return (p - pk) * q, q * (1.0 - 0.5 * (p - pk) / (p + bk))
    ratio = p / pk
    power = ratio**z
    return fan * (power - 1.0), inv_impedance * power / ratio


@njit(cache=True, error_model="numpy")
def exact_star(rl, ul, pl, rr, ur, pr, gamma, guess=0.0):
    """Pressure and velocity of the star region of the ideal-gas Riemann problem.

    Solves f_L(P*) + f_R(P*) + (u_R - u_L) = 0 by Newton's method from
    ``guess`` if it is positive (e.g. the face's star pressure of the previous
    step), else from the primitive-variable guess (Toro 2009, sect. 4.3); f is
    increasing and concave, so the iteration converges from any positive start.
    It stops when the Newton step falls below 1e-13 P (that last step is
    applied, to P* and linearly to f_K); then u* = (u_L + u_R)/2 + (f_R(P*) - f_L(P*))/2.  If the states separate fast
    enough to leave a vacuum, P* = 0 and u* is the mean of the two vacuum fronts.

    Returns
    -------
    (p_star, u_star)
    """
    if rl == rr and ul == ur and pl == pr:
        return pl, ul
    cl = math.sqrt(gamma * pl / rl)
    cr = math.sqrt(gamma * pr / rr)
    du = ur - ul
    if 2.0 * (cl + cr) / (gamma - 1.0) <= du:
        return 0.0, 0.5 * (ul + ur) + (cl - cr) / (gamma - 1.0)
    z = 0.5 * (gamma - 1.0) / gamma
    g = 2.0 / (gamma + 1.0)
    h = (gamma - 1.0) / (gamma + 1.0)
    al, bl, fan_l, il = g / rl, h * pl, 2.0 * cl / (gamma - 1.0), 1.0 / (rl * cl)
    ar, br, fan_r, ir = g / rr, h * pr, 2.0 * cr / (gamma - 1.0), 1.0 / (rr * cr)
    # positive even when both pressures and du^2 underflow (a cold gas barely touched by a wave)
    p_floor = max(1e-14 * max(max(pl, pr), 0.25 * (rl + rr) * du * du), _TINY)
    p = guess if guess > 0.0 else 0.5 * (pl + pr) - 0.125 * du * (rl + rr) * (cl + cr)
    p = max(p, p_floor)
    fl = fr = dfl = dfr = step = 0.0
    for _ in range(_NEWTON_ITERATIONS):
        fl, dfl = _pressure_function(p, pl, al, bl, fan_l, il, z)
        fr, dfr = _pressure_function(p, pr, ar, br, fan_r, ir, z)
        step = (fl + fr + du) / (dfl + dfr)
        if abs(step) <= _NEWTON_TOLERANCE * p:
            break
        p = max(p - step, p_floor)
    # the last (small) Newton step, applied to P* and, to first order, to f_L and f_R
    return p - step, 0.5 * (ul + ur) + 0.5 * (fr - fl) - 0.5 * (dfr - dfl) * step


@njit(cache=True, error_model="numpy")
def _sample_exact(rl, ul, pl, rr, ur, pr, gamma):
    """State (rho, u, P) on the ray x/t = 0 of the exact ideal-gas Riemann solution.

    Wave structure and sampling as in Toro (2009), sect. 4.5: shock speeds
    S_K = u_K -+ sqrt(((gamma + 1) P* + (gamma - 1) P_K) / (2 rho_K)) (the form
    that stays finite on a cold gas), star densities from the Rankine-Hugoniot
    or isentropic relations, and the self-similar fan state in a rarefaction.
    The right state is handled as the mirror image of a left one.
    """
    ps, us = exact_star(rl, ul, pl, rr, ur, pr, gamma)
    g1 = (gamma - 1.0) / (gamma + 1.0)
    if us >= 0.0:  # the ray is left of the contact
        r, u, p, sign = rl, ul, pl, 1.0
    else:
        r, u, p, sign = rr, -ur, pr, -1.0  # mirror the right side onto the left
        us = -us
    # from here on the K-wave is a left-facing wave of the state (r, u, p)
    c = math.sqrt(gamma * p / r)
    if ps > p:  # shock: S = u - sqrt(((gamma + 1) P* + (gamma - 1) P) / (2 rho))
        if u - math.sqrt((0.5 * (gamma + 1.0) * ps + 0.5 * (gamma - 1.0) * p) / r) >= 0.0:
            return r, sign * u, p
        return r * (ps + g1 * p) / (g1 * ps + p), sign * us, ps
    if u - c >= 0.0:
        return r, sign * u, p
    if p <= 0.0:  # a cold gas leaving a vacuum behind it
        return 0.0, sign * us, 0.0
    if us - c * (ps / p) ** (0.5 * (gamma - 1.0) / gamma) <= 0.0:
        return r * (ps / p) ** (1.0 / gamma), sign * us, ps
    # inside the fan, on x/t = 0 (Toro 2009, eq. 4.56)
    factor = 2.0 / (gamma + 1.0) + (gamma - 1.0) / ((gamma + 1.0) * c) * u
    rf = r * factor ** (2.0 / (gamma - 1.0))
    uf = 2.0 / (gamma + 1.0) * (c + 0.5 * (gamma - 1.0) * u)
    pf = p * factor ** (2.0 * gamma / (gamma - 1.0))
    return rf, sign * uf, pf


@njit(cache=True, error_model="numpy", inline="always")
def _einfeldt_speeds(rl, ul, pl, rr, ur, pr, gamma):
    """Wave-speed bounds S_L = min(u_L - c_L, u~ - c~), S_R = max(u_R + c_R, u~ + c~).

    u~, H~ are Roe averages (weights sqrt(rho)), c~^2 = (gamma - 1)(H~ - u~^2/2)
    (Einfeldt 1988).  The Roe sound speed keeps the bounds open when a cold
    gas (c = 0) collides with itself.
    """
    cl = math.sqrt(gamma * pl / rl)
    cr = math.sqrt(gamma * pr / rr)
    wl = math.sqrt(rl)
    wr = math.sqrt(rr)
    hl = gamma / (gamma - 1.0) * pl / rl + 0.5 * ul * ul
    hr = gamma / (gamma - 1.0) * pr / rr + 0.5 * ur * ur
    ut = (wl * ul + wr * ur) / (wl + wr)
    ht = (wl * hl + wr * hr) / (wl + wr)
    ct = math.sqrt(max((gamma - 1.0) * (ht - 0.5 * ut * ut), 0.0))
    return min(ul - cl, ut - ct), max(ur + cr, ut + ct)


@njit(cache=True, error_model="numpy")
def hllc_fluxes(rl, ul, pl, rr, ur, pr, gamma, fm, fp, fe, pf):
    """HLLC fluxes (mass, momentum, energy) and face pressures, ideal gas, for arrays of face states.

    Contact speed S* = (P_R - P_L + rho_L u_L (S_L - u_L) - rho_R u_R (S_R - u_R))
    / (rho_L (S_L - u_L) - rho_R (S_R - u_R)); star states
    U*_K = rho_K (S_K - u_K)/(S_K - S*) (1, S*, E_K/rho_K + (S* - u_K)(S* + P_K/(rho_K (S_K - u_K))));
    the flux is F_K + S_K^- (U*_K - U_K) with K = L, S^- = min(S_L, 0) if S* >= 0
    and K = R, S^- = max(S_R, 0) otherwise (Toro 2009, sect. 10.4), which covers
    the supersonic cases too.  The face pressure ``pf`` is that of the state on
    the face: P*_K = P_K + rho_K (S_K - u_K)(S* - u_K) in a star region, P_K
    outside.  Written without branches (the denominators are kept away from
    zero by +-1e-300, which only matters on a cold gas, P = 0, whose star
    region is empty) so that the loop vectorises.
    """
    g1 = 1.0 / (gamma - 1.0)
    g2 = gamma * g1
    for f in range(fm.size):
        r_l = rl[f]
        u_l = ul[f]
        p_l = pl[f]
        r_r = rr[f]
        u_r = ur[f]
        p_r = pr[f]
        # Einfeldt bounds with Roe averages
        c_l = math.sqrt(gamma * p_l / r_l)
        c_r = math.sqrt(gamma * p_r / r_r)
        w_l = math.sqrt(r_l)
        w_r = math.sqrt(r_r)
        iw = 1.0 / (w_l + w_r)
        ut = (w_l * u_l + w_r * u_r) * iw
        ht = (w_l * (g2 * p_l / r_l + 0.5 * u_l * u_l) + w_r * (g2 * p_r / r_r + 0.5 * u_r * u_r)) * iw
        ct = math.sqrt(max((gamma - 1.0) * (ht - 0.5 * ut * ut), 0.0))
        sl = min(u_l - c_l, ut - ct)
        sr = max(u_r + c_r, ut + ct)
        ml = r_l * (sl - u_l)
        mr = r_r * (sr - u_r)
        ss = (p_r - p_l + ml * u_l - mr * u_r) / min(ml - mr, -_TINY)
        ss = min(max(ss, sl), sr)  # S_L <= S* <= S_R; decides the supersonic cold-gas case S_L = S_R
        left = ss >= 0.0
        r = r_l if left else r_r
        u = u_l if left else u_r
        p = p_l if left else p_r
        s = sl if left else sr
        sw = min(sl, 0.0) if left else max(sr, 0.0)
        su = min(s - u, -_TINY) if left else max(s - u, _TINY)
        sd = min(s - ss, -_TINY) if left else max(s - ss, _TINY)
        e = p * g1 + 0.5 * r * u * u
        factor = (s - u) / sd
        rs = r * factor
        es = factor * (e + (ss - u) * (r * ss + p / su))
        fm[f] = r * u + sw * (rs - r)
        fp[f] = r * u * u + p + sw * (rs * ss - r * u)
        fe[f] = u * (e + p) + sw * (es - e)
        pf[f] = p + (r * (s - u) * (ss - u) if sw != 0.0 else 0.0)


@njit(cache=True, error_model="numpy")
def godunov_flux(rl, ul, pl, rr, ur, pr, gamma):
    """Godunov's flux: the physical flux of the exact solution on x/t = 0, ideal gas."""
    return _physical_flux(*_sample_exact(rl, ul, pl, rr, ur, pr, gamma), gamma)


@njit(cache=True, error_model="numpy")
def _physical_flux(r, u, p, gamma):
    """F = (rho u, rho u^2 + P, u (rho E + P)) of the ideal gas."""
    return r * u, r * u * u + p, u * (p / (gamma - 1.0) + 0.5 * r * u * u + p)


@njit(cache=True, error_model="numpy", inline="always")
def hllc_star(rl, ul, pl, rr, ur, pr, gamma):
    """Star pressure and velocity of HLLC, in the Lagrangian (acoustic) form.

    With the Lagrangian wave impedances C_L = rho_L (u_L - S_L), C_R = rho_R (S_R - u_R)
    of the Einfeldt bounds, HLLC's contact gives
    u* = u_L + (C_R (u_R - u_L) + P_L - P_R) / (C_L + C_R),  P* = P_L - C_L (u* - u_L)
    (the same star state as :func:`hllc_fluxes`).  A negative P* (vacuum) is
    set to 0; without impedance (cold gas separating) P* = 0, u* = (u_L + u_R)/2.
    Branch-free, so that loops over faces vectorise.
    """
    sl, sr = _einfeldt_speeds(rl, ul, pl, rr, ur, pr, gamma)
    cl = rl * (ul - sl)
    cr = rr * (sr - ur)
    impedance = cl + cr
    us = ul + (cr * (ur - ul) + pl - pr) / max(impedance, _TINY)
    us = us if impedance > 0.0 else 0.5 * (ul + ur)
    ps = max(pl - cl * (us - ul), 0.0) if impedance > 0.0 else 0.0
    return ps, us


@njit(cache=True, error_model="numpy")
def hllc_stars(rl, ul, pl, rr, ur, pr, gamma, ps, us):
    """:func:`hllc_star` for arrays of face states (a loop that vectorises)."""
    for f in range(ps.size):
        ps[f], us[f] = hllc_star(rl[f], ul[f], pl[f], rr[f], ur[f], pr[f], gamma)


# --------------------------------------------------------------- isothermal gas
@njit(cache=True, error_model="numpy")
def _isothermal_wave(s):
    """g(s) and g'(s) with s = ln(rho*/rho_K): the velocity jump across a wave is c g(s).

    Rarefaction (s <= 0): g = s; shock (s > 0): g = (x - 1)/sqrt(x) = 2 sinh(s/2), x = e^s.
    """
    if s <= 0.0:
        return s, 1.0
    return 2.0 * math.sinh(0.5 * s), math.cosh(0.5 * s)


@njit(cache=True, error_model="numpy")
def isothermal_exact_star(rl, ul, rr, ur, csq, guess=0.0):
    """Star density and velocity of the isothermal Riemann problem (P = c^2 rho).

    Solves c g(ln(rho*/rho_L)) + c g(ln(rho*/rho_R)) + (u_R - u_L) = 0 for ln rho*
    by Newton's method from ln ``guess`` if it is positive, else from the
    acoustic estimate (the function is increasing and convex, so Newton
    converges from any start), then
    u* = (u_L + u_R)/2 + c (g_R - g_L)/2.  There is no contact and no vacuum.

    Returns
    -------
    (rho_star, u_star)
    """
    if rl == rr and ul == ur:
        return rl, ul
    c = math.sqrt(csq)
    xl = math.log(rl)
    xr = math.log(rr)
    du = ur - ul
    x = math.log(guess) if guess > 0.0 else 0.5 * (xl + xr) - 0.5 * du / c
    for _ in range(_NEWTON_ITERATIONS):
        gl, dgl = _isothermal_wave(x - xl)
        gr, dgr = _isothermal_wave(x - xr)
        step = (gl + gr + du / c) / (dgl + dgr)
        x -= step
        if abs(step) <= _NEWTON_TOLERANCE * (1.0 + abs(x)):
            break
    gl, _ = _isothermal_wave(x - xl)
    gr, _ = _isothermal_wave(x - xr)
    return math.exp(x), 0.5 * (ul + ur) + 0.5 * c * (gr - gl)


@njit(cache=True, error_model="numpy")
def _isothermal_sample(rl, ul, rr, ur, csq):
    """State (rho, u) on the ray x/t = 0 of the exact isothermal Riemann solution."""
    rs, us = isothermal_exact_star(rl, ul, rr, ur, csq)
    c = math.sqrt(csq)
    if us >= 0.0:
        r, u, sign = rl, ul, 1.0
    else:
        r, u, sign = rr, -ur, -1.0
        us = -us
    if rs > r:  # shock, speed u - c sqrt(rho*/rho)
        if u - c * math.sqrt(rs / r) >= 0.0:
            return r, sign * u
        return rs, sign * us
    if u - c >= 0.0:
        return r, sign * u
    if us - c <= 0.0:
        return rs, sign * us
    # inside the fan: u = c on the ray, rho from u - c ln(rho/rho_K) invariance
    return r * math.exp(u / c - 1.0), sign * c


@njit(cache=True, error_model="numpy")
def _isothermal_speeds(rl, ul, rr, ur, c):
    """Einfeldt bounds for the isothermal gas: c~ = c, u~ the Roe average."""
    wl = math.sqrt(rl)
    wr = math.sqrt(rr)
    ut = (wl * ul + wr * ur) / (wl + wr)
    return min(ul - c, ut - c), max(ur + c, ut + c)


@njit(cache=True, error_model="numpy")
def hll_isothermal_fluxes(rl, ul, rr, ur, csq, fm, fp, pf):
    """HLL fluxes (mass, momentum) and face pressures of the isothermal gas, for arrays of states.

    F = (S_R F_L - S_L F_R + S_L S_R (U_R - U_L)) / (S_R - S_L) for S_L < 0 < S_R
    (Harten, Lax & van Leer 1983), written as F_L + S_L^- (S_R^+ dU - dF) / (S_R^+ - S_L^-)
    with S_L^- = min(S_L, 0), S_R^+ = max(S_R, 0), which also covers the
    supersonic cases and gives exactly F_L for equal states.  The face
    pressure is the one the momentum flux implies for the HLL state U* between
    the waves, F_momentum - (rho u*)^2 / rho*, and c^2 rho_K outside them
    (so that on a stagnant face it is the momentum flux, as with HLLC).
    """
    c = math.sqrt(csq)
    for f in range(fm.size):
        r_l = rl[f]
        u_l = ul[f]
        r_r = rr[f]
        u_r = ur[f]
        w_l = math.sqrt(r_l)
        w_r = math.sqrt(r_r)
        ut = (w_l * u_l + w_r * u_r) / (w_l + w_r)
        s_l = min(u_l - c, ut - c)
        s_r = max(u_r + c, ut + c)
        sl = min(s_l, 0.0)
        sr = max(s_r, 0.0)
        fml = r_l * u_l
        fmr = r_r * u_r
        fpl = r_l * u_l * u_l + csq * r_l
        fpr = r_r * u_r * u_r + csq * r_r
        w = sl / (sr - sl)
        fm[f] = fml + w * (sr * (r_r - r_l) - (fmr - fml))
        fp[f] = fpl + w * (sr * (fmr - fml) - (fpr - fpl))
        # the HLL state between the waves, and the pressure its momentum flux implies
        density = r_l + (s_r * (r_r - r_l) - (fmr - fml)) / (s_r - s_l)
        momentum = fml + (s_r * (fmr - fml) - (fpr - fpl)) / (s_r - s_l)
        between = fp[f] - momentum * momentum / density
        pf[f] = csq * r_l if s_l >= 0.0 else (csq * r_r if s_r <= 0.0 else between)


@njit(cache=True, error_model="numpy")
def hll_isothermal_star(rl, ul, rr, ur, csq):
    """Face velocity and pressure of HLL for the isothermal gas, Lagrangian form.

    The same acoustic formulas as :func:`hllc_star` with the isothermal Einfeldt
    bounds; HLL in mass coordinates has exactly this intermediate state.
    """
    sl, sr = _isothermal_speeds(rl, ul, rr, ur, math.sqrt(csq))
    cl = rl * (ul - sl)
    cr = rr * (sr - ur)
    us = ul + (cr * (ur - ul) + csq * (rl - rr)) / (cl + cr)
    return max(csq * rl - cl * (us - ul), 0.0), us


# ------------------------------------------------------------------ dispatchers
@njit(cache=True, error_model="numpy")
def face_fluxes(eos, solver, gamma, csq, rl, ul, pl, rr, ur, pr, fm, fp, fe, pf):
    """Fluxes (mass, momentum, energy; energy 0 if isothermal) through faces at rest, and face pressures."""
    if eos == IDEAL:
        if solver == EXACT:
            for f in range(fm.size):
                r, u, p = _sample_exact(rl[f], ul[f], pl[f], rr[f], ur[f], pr[f], gamma)
                fm[f], fp[f], fe[f] = _physical_flux(r, u, p, gamma)
                pf[f] = p
        else:
            hllc_fluxes(rl, ul, pl, rr, ur, pr, gamma, fm, fp, fe, pf)
        return
    if solver == EXACT:
        for f in range(fm.size):
            r, u = _isothermal_sample(rl[f], ul[f], rr[f], ur[f], csq)
            fm[f] = r * u
            fp[f] = r * u * u + csq * r
            pf[f] = csq * r
    else:
        hll_isothermal_fluxes(rl, ul, rr, ur, csq, fm, fp, pf)
    fe[:] = 0.0


@njit(cache=True, error_model="numpy")
def star_state(eos, solver, gamma, csq, rl, ul, pl, rr, ur, pr, guess=0.0):
    """Velocity-continuous face state (P*, u*) for a Lagrangian face.

    ``guess``, if positive, starts the exact solvers' iteration (a star pressure).
    """
    if eos == IDEAL:
        if solver == EXACT:
            return exact_star(rl, ul, pl, rr, ur, pr, gamma, guess)
        return hllc_star(rl, ul, pl, rr, ur, pr, gamma)
    if solver == EXACT:
        rs, us = isothermal_exact_star(rl, ul, rr, ur, csq, guess / csq)
        return csq * rs, us
    return hll_isothermal_star(rl, ul, rr, ur, csq)


@njit(cache=True, error_model="numpy")
def wall_pressure(eos, solver, gamma, csq, r, u, p, wall_velocity, side):
    """Pressure on a wall moving at ``wall_velocity`` next to the state (r, u, P).

    The wall is the symmetry plane of the Riemann problem between the state and
    its mirror image (r, 2 U_wall - u, P), whose star velocity is U_wall.
    ``side`` is -1 if the wall is on the left of the gas, +1 if on its right.
    """
    mirror = 2.0 * wall_velocity - u
    if side < 0:
        ps, _ = star_state(eos, solver, gamma, csq, r, mirror, p, r, u, p)
    else:
        ps, _ = star_state(eos, solver, gamma, csq, r, u, p, r, mirror, p)
    return ps
