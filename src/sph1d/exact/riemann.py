r"""Exact solution of the Riemann problem (planar shock tube) for an ideal gas.

The Euler equations of planar gas dynamics with the ideal-gas law
:math:`p = (\gamma - 1)\rho e` and the initial data

.. math::

    (\rho, u, p)(x, 0) = (\rho_L, u_L, p_L) \text{ for } x < x_0, \qquad
                         (\rho_R, u_R, p_R) \text{ for } x > x_0

have a self-similar solution in :math:`S = (x - x_0)/t`: a left wave (shock
or rarefaction), a contact moving at :math:`u_*`, and a right wave, with the
constant "star" states between them (Toro 2009, ch. 4).

**Star pressure.**  :math:`p_*` is the root of the pressure function
(Toro eq. 4.5)

.. math::

    f(p) = f_L(p) + f_R(p) + u_R - u_L, \qquad
    f_K(p) = \begin{cases}
        (p - p_K)\sqrt{A_K / (p + B_K)} & p > p_K \text{ (shock)}\\
        \dfrac{2 c_K}{\gamma - 1}\left[(p/p_K)^{(\gamma-1)/2\gamma} - 1\right]
            & p \le p_K \text{ (rarefaction)}
    \end{cases}

with :math:`A_K = 2/((\gamma+1)\rho_K)`, :math:`B_K = p_K(\gamma-1)/(\gamma+1)`,
and :math:`u_* = \tfrac12(u_L + u_R) + \tfrac12(f_R(p_*) - f_L(p_*))`
(eq. 4.9).  :math:`f` is monotone increasing and concave, so the root is
unique.  It is found by Newton's method (eq. 4.44) from Toro's adaptive
initial guess (PVRS, two-rarefaction or two-shock, sec. 9.5.1), safeguarded
by a bracket that always contains the root (a Newton step that leaves it is
replaced by bisection), and stopped when the relative change
:math:`2|p_{k+1} - p_k| / (p_{k+1} + p_k)` falls below ``tol`` (1e-12), not
after a fixed number of passes; failure to converge raises.

**Vacuum** (Toro sec. 4.6).  A side with :math:`\rho_K = 0` (then
:math:`p_K` must be 0) is vacuum: the other side expands into it through a
rarefaction whose tail is the vacuum front, moving at
:math:`u_K \pm 2c_K/(\gamma-1)`.  If the pressure positivity condition
:math:`\Delta u_{crit} = 2(c_L + c_R)/(\gamma-1) > u_R - u_L` (eq. 4.40)
fails, two rarefactions generate a vacuum between them.

**Sampling** (Toro sec. 4.5): the shock speeds
:math:`S_L = u_L - Q_L/\rho_L`, :math:`S_R = u_R + Q_R/\rho_R` with the mass
fluxes :math:`Q_K = \sqrt{(p_* + B_K)/A_K}` (valid for a cold gas
:math:`p_K = 0` too), the shocked densities (eq. 4.50), the rarefaction
heads :math:`u_K \mp c_K`, tails :math:`u_* \mp c_{*K}` with
:math:`c_{*K} = c_K (p_*/p_K)^{(\gamma-1)/2\gamma}`, and inside a left fan
(eq. 4.56)

.. math::

    \rho = \rho_L\left[\frac{2}{\gamma+1} + \frac{\gamma-1}{(\gamma+1)c_L}
           (u_L - S)\right]^{2/(\gamma-1)},\quad
    u = \frac{2}{\gamma+1}\left[c_L + \frac{\gamma-1}{2}u_L + S\right],\quad
    p = p_L\left[\cdots\right]^{2\gamma/(\gamma-1)},

and symmetrically on the right (eq. 4.63).

References
----------
E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd
ed., Springer 2009, chapter 4 (tests of Table 4.1, star values of Table 4.2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sph1d.exact._base import ExactSolver, Parameter, finite, greater_than, non_negative
from sph1d.model.geometry import geometry_index

#: Default relative tolerance on the pressure change of the Newton iteration.
PRESSURE_TOLERANCE = 1e-12
#: Hard cap on Newton/bisection steps; reaching it raises instead of returning.
MAX_ITERATIONS = 200


@dataclass(frozen=True)
class StarState:
    """The star region of a Riemann problem.

    ``left_wave`` and ``right_wave`` are ``"shock"``, ``"rarefaction"`` or
    ``"none"`` (that side is vacuum).  With a vacuum (``vacuum`` True) the star
    region is empty: ``p_star`` and ``rho_star_*`` are 0, and ``u_star`` is the
    vacuum front's speed when one side is vacuum, NaN when the two rarefactions
    generate the vacuum.  ``iterations`` counts the Newton steps.
    """

    p_star: float
    u_star: float
    rho_star_left: float
    rho_star_right: float
    left_wave: str
    right_wave: str
    vacuum: bool = False
    iterations: int = 0


class RiemannSolver(ExactSolver):
    """Exact solution of the planar Riemann problem for one ideal gas (Toro, ch. 4).

    Parameters are the two initial states, ``gamma`` and the interface
    position ``x0``; the defaults are Sod's shock tube.  A vacuum side is
    given by density 0 and pressure 0 (its velocity is then ignored).  The
    solver is planar only: there is no geometry parameter, and passing
    ``geometry`` or ``nu`` other than planar raises ``ValueError``.

    ``solver(x, t)`` samples the self-similar solution at positions ``x``;
    ``star_state()`` gives the star region, ``jumps(t)`` the wave positions.
    """

    name = "riemann"
    parameters = {
        "rho_left": Parameter(1.0, "density left of the interface (0: vacuum)", non_negative),
        "u_left": Parameter(0.0, "velocity left of the interface", finite),
        "p_left": Parameter(1.0, "pressure left of the interface (0 with density 0: vacuum)", non_negative),
        "rho_right": Parameter(0.125, "density right of the interface (0: vacuum)", non_negative),
        "u_right": Parameter(0.0, "velocity right of the interface", finite),
        "p_right": Parameter(0.1, "pressure right of the interface (0 with density 0: vacuum)", non_negative),
        "gamma": Parameter(1.4, "ratio of specific heats, > 1", greater_than(1.0)),
        "x0": Parameter(0.5, "initial position of the interface", finite),
    }

    def __init__(self, **kwargs):
        for key in ("geometry", "nu"):
            if key in kwargs:
                value = kwargs.pop(key)
                if geometry_index(value) != 0:
                    raise ValueError(
                        f"RiemannSolver: {key} = {value!r}: the exact Riemann solver is planar only"
                    )
        super().__init__(**kwargs)

    # ------------------------------------------------------------------ setup
    def _setup(self) -> None:
        g = self.gamma
        for side in ("left", "right"):
            rho, p = self.params[f"rho_{side}"], self.params[f"p_{side}"]
            if rho == 0 and p != 0:
                raise ValueError(
                    f"RiemannSolver: p_{side} = {p!r} with rho_{side} = 0: a vacuum must have zero pressure"
                )
        if self.rho_left == 0 and self.rho_right == 0:
            raise ValueError("RiemannSolver: rho_left = rho_right = 0: both sides are vacuum")
        self._c_left = math.sqrt(g * self.p_left / self.rho_left) if self.rho_left > 0 else 0.0
        self._c_right = math.sqrt(g * self.p_right / self.rho_right) if self.rho_right > 0 else 0.0
        self._star = self._solve_star()
        self._waves = self._wave_speeds()

    # ------------------------------------------------------- pressure function
    def _f_side(self, p: float, rho_k: float, p_k: float, c_k: float) -> tuple[float, float]:
        """Toro eqs. 4.6-4.7 and their derivative 4.37: (f_K(p), f_K'(p))."""
        g = self.gamma
        if p > p_k:  # shock
            a_k = 2.0 / ((g + 1.0) * rho_k)
            b_k = (g - 1.0) / (g + 1.0) * p_k
            root = math.sqrt(a_k / (p + b_k))
            return (p - p_k) * root, root * (1.0 - 0.5 * (p - p_k) / (p + b_k))
        # rarefaction (p_k > 0 here since p >= 0 and p <= p_k; p = p_k = 0 gives 0)
        if p_k == 0.0:
            return 0.0, math.inf
        ratio = p / p_k
        value = 2.0 * c_k / (g - 1.0) * (ratio ** ((g - 1.0) / (2.0 * g)) - 1.0)
        slope = ratio ** (-(g + 1.0) / (2.0 * g)) / (rho_k * c_k) if p > 0 else math.inf
        return value, slope

    def _pressure_function(self, p: float) -> tuple[float, float, float, float]:
        """(f, f', f_L, f_R) at pressure p (Toro eq. 4.5)."""
        fl, dfl = self._f_side(p, self.rho_left, self.p_left, self._c_left)
        fr, dfr = self._f_side(p, self.rho_right, self.p_right, self._c_right)
        return fl + fr + (self.u_right - self.u_left), dfl + dfr, fl, fr

    def _initial_guess(self) -> float:
        """Toro's adaptive guess (sec. 9.5.1): PVRS, else two-rarefaction or two-shock."""
        g = self.gamma
        rl, ul, pl, cl = self.rho_left, self.u_left, self.p_left, self._c_left
        rr, ur, pr, cr = self.rho_right, self.u_right, self.p_right, self._c_right
        p_min, p_max = min(pl, pr), max(pl, pr)
        p_pv = 0.5 * (pl + pr) - 0.125 * (ur - ul) * (rl + rr) * (cl + cr)
        p_pv = max(0.0, p_pv)
        if p_max / max(p_min, 1e-300) <= 2.0 and p_min <= p_pv <= p_max:
            return p_pv
        if p_pv < p_min and pl > 0 and pr > 0:  # two-rarefaction guess (eq. 4.46)
            z = (g - 1.0) / (2.0 * g)
            num = cl + cr - 0.5 * (g - 1.0) * (ur - ul)
            den = cl / pl**z + cr / pr**z
            return max((num / den) ** (1.0 / z), 0.0)
        # two-shock guess (eq. 4.47) around the PVRS value
        p0 = max(p_pv, 1e-6 * max(p_max, 1e-300))
        gl = math.sqrt(2.0 / ((g + 1.0) * rl) / (p0 + (g - 1.0) / (g + 1.0) * pl))
        gr = math.sqrt(2.0 / ((g + 1.0) * rr) / (p0 + (g - 1.0) / (g + 1.0) * pr))
        return max((gl * pl + gr * pr - (ur - ul)) / (gl + gr), 0.0)

    def _solve_star(self) -> StarState:
        g = self.gamma
        rl, ul, pl, cl = self.rho_left, self.u_left, self.p_left, self._c_left
        rr, ur, pr, cr = self.rho_right, self.u_right, self.p_right, self._c_right
        if rr == 0.0:  # right vacuum: left rarefaction into vacuum (Toro 4.6.1)
            return StarState(0.0, ul + 2.0 * cl / (g - 1.0), 0.0, 0.0, "rarefaction", "none", True)
        if rl == 0.0:  # left vacuum (Toro 4.6.2)
            return StarState(0.0, ur - 2.0 * cr / (g - 1.0), 0.0, 0.0, "none", "rarefaction", True)
        if 2.0 * (cl + cr) / (g - 1.0) <= ur - ul:  # vacuum generated (eq. 4.40 fails)
            return StarState(0.0, math.nan, 0.0, 0.0, "rarefaction", "rarefaction", True)

        # Bracket [lo, hi] with f(lo) < 0 <= f(hi); f(0) < 0 by the positivity condition.
        lo, hi = 0.0, max(pl, pr, 1e-300)
        while self._pressure_function(hi)[0] < 0.0:
            lo, hi = hi, 2.0 * hi
            if not math.isfinite(hi):
                raise RuntimeError("RiemannSolver: cannot bracket the star pressure")
        p = min(max(self._initial_guess(), lo), hi)
        if p <= lo:
            p = 0.5 * (lo + hi)
        for iteration in range(1, MAX_ITERATIONS + 1):
            f, df, _, _ = self._pressure_function(p)
            if f == 0.0:
                p_new = p
            else:
                if f < 0.0:
                    lo = p
                else:
                    hi = p
                p_new = p - f / df if math.isfinite(df) and df > 0 else 0.5 * (lo + hi)
                if not (lo < p_new < hi):  # Newton left the bracket: bisect
                    p_new = 0.5 * (lo + hi)
            change = 2.0 * abs(p_new - p) / (p_new + p) if p_new + p > 0 else 0.0
            p = p_new
            if change <= PRESSURE_TOLERANCE or hi - lo <= 4e-16 * hi:
                break
        else:
            raise RuntimeError(
                f"RiemannSolver: star pressure not converged after {MAX_ITERATIONS} iterations"
            )
        _, _, fl, fr = self._pressure_function(p)
        u = 0.5 * (ul + ur) + 0.5 * (fr - fl)
        return StarState(
            p_star=p,
            u_star=u,
            rho_star_left=self._star_density(p, rl, pl),
            rho_star_right=self._star_density(p, rr, pr),
            left_wave="shock" if p > pl else "rarefaction",
            right_wave="shock" if p > pr else "rarefaction",
            vacuum=False,
            iterations=iteration,
        )

    def _star_density(self, p: float, rho_k: float, p_k: float) -> float:
        """Shocked density (Toro eqs. 4.50, 4.57) or isentropic (4.53, 4.60)."""
        g = self.gamma
        if p > p_k:
            return rho_k * (p * (g + 1.0) + p_k * (g - 1.0)) / (p * (g - 1.0) + p_k * (g + 1.0))
        return rho_k * (p / p_k) ** (1.0 / g)

    def _mass_flux(self, p: float, rho_k: float, p_k: float) -> float:
        """Shock mass flux Q_K = sqrt((p + B_K)/A_K) (Toro eq. 4.20)."""
        g = self.gamma
        return math.sqrt(0.5 * rho_k * ((g + 1.0) * p + (g - 1.0) * p_k))

    # ------------------------------------------------------------ wave speeds
    def _wave_speeds(self) -> dict[str, float]:
        """Speeds of every wave edge, keyed as in :meth:`jumps`."""
        g = self.gamma
        s = self._star
        out: dict[str, float] = {}
        if s.left_wave == "shock":
            out["left_shock"] = self.u_left - self._mass_flux(s.p_star, self.rho_left, self.p_left) / self.rho_left
        elif s.left_wave == "rarefaction":
            out["left_rarefaction_head"] = self.u_left - self._c_left
            if s.vacuum:
                out["left_rarefaction_tail"] = self.u_left + 2.0 * self._c_left / (g - 1.0)
            else:
                c_star = self._c_left * (s.p_star / self.p_left) ** ((g - 1.0) / (2.0 * g))
                out["left_rarefaction_tail"] = s.u_star - c_star
        if not s.vacuum:
            out["contact"] = s.u_star
        if s.right_wave == "rarefaction":
            if s.vacuum:
                out["right_rarefaction_tail"] = self.u_right - 2.0 * self._c_right / (g - 1.0)
            else:
                c_star = self._c_right * (s.p_star / self.p_right) ** ((g - 1.0) / (2.0 * g))
                out["right_rarefaction_tail"] = s.u_star + c_star
            out["right_rarefaction_head"] = self.u_right + self._c_right
        elif s.right_wave == "shock":
            out["right_shock"] = self.u_right + self._mass_flux(s.p_star, self.rho_right, self.p_right) / self.rho_right
        return out

    # ----------------------------------------------------------------- public
    def star_state(self) -> StarState:
        """The star region: p_star, u_star, rho_star_left/right and the wave types."""
        return self._star

    def jumps(self, t: float) -> dict[str, float]:
        """Positions at time t of the wave edges.

        Keys: ``left_shock`` or ``left_rarefaction_head``/``_tail``,
        ``contact`` (absent when a vacuum separates the waves),
        ``right_shock`` or ``right_rarefaction_tail``/``_head``.  A
        rarefaction tail next to a vacuum is the vacuum front.
        """
        return {k: self.x0 + v * t for k, v in self._waves.items()}

    def info(self, t: float) -> dict[str, float]:
        """Star state (p_star, u_star, rho_star_left, rho_star_right), vacuum flag (0/1),
        the wave types coded 1 = shock, -1 = rarefaction, 0 = none, and the speeds."""
        s = self._star
        code = {"shock": 1.0, "rarefaction": -1.0, "none": 0.0}
        out = {
            "p_star": s.p_star,
            "u_star": s.u_star,
            "rho_star_left": s.rho_star_left,
            "rho_star_right": s.rho_star_right,
            "vacuum": float(s.vacuum),
            "left_wave": code[s.left_wave],
            "right_wave": code[s.right_wave],
        }
        out.update({f"speed_{k}": v for k, v in self._waves.items()})
        return out

    def sample(self, s):
        """The self-similar solution (rho, u, p) at speeds ``s = (x - x0)/t`` (Toro sec. 4.5)."""
        s = np.asarray(s, dtype=float)
        g = self.gamma
        rho = np.empty_like(s)
        u = np.empty_like(s)
        p = np.empty_like(s)
        star = self._star
        w = self._waves
        left = (self.rho_left, self.u_left, self.p_left, self._c_left)
        right = (self.rho_right, self.u_right, self.p_right, self._c_right)

        def fill(mask, values):
            rho[mask], u[mask], p[mask] = values

        def fan(mask, state, sign):
            # sign = +1 for a left fan, -1 for a right fan (Toro eqs. 4.56, 4.63)
            r_k, u_k, p_k, c_k = state
            if c_k == 0.0:  # a cold gas has a fan of zero width
                fill(mask, (r_k, u_k, p_k))
                return
            base = 2.0 / (g + 1.0) + sign * (g - 1.0) / ((g + 1.0) * c_k) * (u_k - s[mask])
            base = np.maximum(base, 0.0)
            rho[mask] = r_k * base ** (2.0 / (g - 1.0))
            u[mask] = 2.0 / (g + 1.0) * (sign * c_k + 0.5 * (g - 1.0) * u_k + s[mask])
            p[mask] = p_k * base ** (2.0 * g / (g - 1.0))

        # left and right of the contact, or of the vacuum (velocity reported as 0 there)
        if star.vacuum:
            split_left = w.get("left_rarefaction_tail", -math.inf)
            split_right = w.get("right_rarefaction_tail", math.inf)
        else:
            split_left = split_right = star.u_star
        is_left = s <= split_left
        is_right = s > split_right
        fill(~is_left & ~is_right, (0.0, 0.0, 0.0))

        if star.left_wave == "shock":
            ahead = is_left & (s < w["left_shock"])
            fill(ahead, (left[0], left[1], left[2]))
            fill(is_left & ~ahead, (star.rho_star_left, star.u_star, star.p_star))
        elif star.left_wave == "rarefaction":
            head, tail = w["left_rarefaction_head"], w["left_rarefaction_tail"]
            ahead = is_left & (s < head)
            behind = is_left & (s > tail)
            fill(ahead, (left[0], left[1], left[2]))
            fill(behind, (star.rho_star_left, star.u_star, star.p_star))
            fan(is_left & ~ahead & ~behind, left, +1.0)

        if star.right_wave == "shock":
            ahead = is_right & (s > w["right_shock"])
            fill(ahead, (right[0], right[1], right[2]))
            fill(is_right & ~ahead, (star.rho_star_right, star.u_star, star.p_star))
        elif star.right_wave == "rarefaction":
            head, tail = w["right_rarefaction_head"], w["right_rarefaction_tail"]
            ahead = is_right & (s > head)
            behind = is_right & (s < tail)
            fill(ahead, (right[0], right[1], right[2]))
            fill(behind, (star.rho_star_right, star.u_star, star.p_star))
            fan(is_right & ~ahead & ~behind, right, -1.0)
        return rho, u, p

    def _profiles(self, r: np.ndarray, t: float):
        if t < 0:
            raise ValueError(f"t = {t!r} must be >= 0")
        g = self.gamma
        if t == 0:
            left = r <= self.x0
            rho = np.where(left, self.rho_left, self.rho_right)
            u = np.where(left, self.u_left, self.u_right)
            p = np.where(left, self.p_left, self.p_right)
            u = np.where(rho > 0, u, 0.0)
        else:
            rho, u, p = self.sample((r - self.x0) / t)
        e = np.where(rho > 0, p / ((g - 1.0) * np.where(rho > 0, rho, 1.0)), 0.0)
        return rho, u, p, e
