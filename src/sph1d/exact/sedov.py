r"""Sedov-Taylor point explosion in planar, cylindrical and spherical geometry.

An energy :math:`E_0` released at :math:`r = 0`, :math:`t = 0` in a cold
ideal gas (:math:`p = (\gamma-1)\rho e`) of density
:math:`\rho_a(r) = \rho_0 r^{-\omega}` at rest drives a strong shock to

.. math::

    r_s(t) = \left(\frac{E_0 t^2}{\alpha \rho_0}\right)^{1/(j+2-\omega)},
    \qquad j = \nu + 1 = 1, 2, 3,

and the flow behind it is self-similar in :math:`\lambda = r/r_s`.  This
module follows J. R. Kamm and F. X. Timmes, "On efficient generation of
numerically robust Sedov solutions", LA-UR-07-2849 (2007) (after Sedov 1959
and Kamm, LA-UR-00-6055, 2000).

**Shock state** (strong shock, K&T eqs. 13-18): shock speed
:math:`U = \tfrac{2}{j+2-\omega} r_s/t`, pre-shock density
:math:`\rho_1 = \rho_0 r_s^{-\omega}`, post-shock
:math:`\rho_2 = \rho_1 (\gamma+1)/(\gamma-1)`, :math:`u_2 = 2U/(\gamma+1)`,
:math:`p_2 = 2\rho_1 U^2/(\gamma+1)`.

**Profiles** (K&T eqs. 29-47) are given parametrically by
:math:`V = ut/r` through four factors linear in :math:`V`, each equal to 1 at
the shock value :math:`V_2 = 4/((j+2-\omega)(\gamma+1))`:
:math:`x_1 = aV`, :math:`x_2 = b(cV - 1)`, :math:`x_3 = d(1 - eV)`,
:math:`x_4 = b(1 - \tfrac{j+2-\omega}{2}V)`, and

.. math::

    \lambda = x_1^{-a_0} x_2^{-a_2} x_3^{-a_1},\quad
    \frac{u}{u_2} = x_1\lambda,\quad
    \frac{\rho}{\rho_2} = x_1^{a_0\omega} x_2^{a_3 + a_2\omega}
        x_3^{a_4 + a_1\omega} x_4^{a_5},\quad
    \frac{p}{p_2} = x_1^{a_0 j} x_3^{a_4 + a_1(\omega - 2)} x_4^{1 + a_5}.

**Classification** (K&T sec. 2) by :math:`V_2` against
:math:`V_* = 2/((\gamma-1)j + 2)`, equivalently :math:`\omega` against
:math:`\omega_2 = (3j - 2 + \gamma(2-j))/(\gamma+1)`:

* case 0, *standard* (:math:`V_2 < V_*`, :math:`\omega < \omega_2`): :math:`V`
  runs from :math:`V_2` at the shock to :math:`V_0 = 2/((j+2-\omega)\gamma)`
  at the centre, where :math:`x_2 \to 0`, the density vanishes and the
  temperature diverges while the pressure stays finite;
* case 1, *singular* (:math:`V_2 = V_*`): :math:`u/u_2 = \lambda`,
  :math:`\rho/\rho_2 = \lambda^{j-2}`, :math:`p/p_2 = \lambda^j`;
* case 2, *vacuum centre* (:math:`V_2 > V_*`): :math:`V` runs from
  :math:`V_2` to :math:`V_v = 2/(j+2-\omega)`, where :math:`x_4 = 0`, reached
  at :math:`\lambda_v > 0`; inside :math:`\lambda_v` there is vacuum.

For uniform density (:math:`\omega = 0`) planar and cylindrical blasts are
always standard, spherical ones are standard for :math:`\gamma < 7`,
singular at 7, vacuum above.

**Energy integral** (K&T eqs. 56-60): with the full angle
:math:`A_j = 2, 2\pi, 4\pi`,

.. math::

    \alpha = A_j\left(\tfrac12 J_1 + \frac{J_2}{\gamma-1}\right),\quad
    J_1 = \frac{\gamma+1}{\gamma-1}\int_0^1 \frac{\rho}{\rho_2} V^2
          \lambda^{j+1}\,d\lambda,\quad
    J_2 = \frac{8}{(j+2-\omega)^2(\gamma+1)}\int_0^1 \frac{p}{p_2}
          \lambda^{j-1}\,d\lambda .

``energy`` is the TOTAL energy of the symmetric blast: the whole sphere
(:math:`\nu = 2`), per unit length of the whole cylinder (:math:`\nu = 1`),
per unit area of the whole slab, both sides of :math:`x = 0`
(:math:`\nu = 0`).  Kamm & Timmes's planar :math:`\alpha` (0.538548 for
:math:`\gamma = 1.4`) counts one side only, :math:`A_1 = 1`; here it is
doubled.

**Numerics.**  Every profile is evaluated in a parameter
:math:`\sigma = \ln s \le 0`, with
:math:`V = V_i + s (V_2 - V_i)` and :math:`V_i` the inner end
(:math:`V_0` or :math:`V_v`): the factor that vanishes there is formed as
:math:`\propto s` exactly and the others as
:math:`1 + \beta_k (V - V_2)` with :math:`V - V_2` from ``expm1``, all in
logarithms.  Radii down to :math:`\lambda \sim 10^{-300}` (far beyond where
:math:`V - V_0` underflows in double precision) therefore keep full relative
precision.  Near :math:`\omega_3 = j(2-\gamma)` (for uniform density:
:math:`\gamma = 2`) the exponents :math:`a_4, a_5` diverge while
:math:`x_3/x_4 \to 1`; the products are evaluated in a regularised form
(the divergent parts cancel analytically, see docs/exact_sedov.md), which is
exact at and near :math:`\gamma = 2`.  Near the other degenerate value
:math:`\omega = (2(\gamma-1) + j)/\gamma` (never reached for
:math:`\omega = 0`) the closed form is used as is and the window
:math:`|2(\gamma-1) + j - \gamma\omega| < 10^{-4}` is rejected.
:math:`\lambda(\sigma)` is inverted by a bracketed Newton iteration and the
integrals :math:`J_1, J_2` are evaluated by adaptive quadrature to 1e-13.

A nonzero ambient pressure ``p0`` only sets the state ahead of the shock: the
solution behind it is the strong-shock one, exact only for ``p0 = 0`` (the
error is of order ``p0 / p2``, reported in ``info`` as
``ambient_to_postshock_pressure``).
"""

from __future__ import annotations

import logging
import math

import numpy as np
from scipy import integrate

from sph1d.exact._base import ExactSolver, Parameter, geometry, greater_than, non_negative, positive
from sph1d.model.geometry import full_angle, geometry_index

log = logging.getLogger(__name__)

#: Case codes reported as ``info["case"]``.
STANDARD, SINGULAR, VACUUM = 0, 1, 2

#: |J(gamma+1) - 2E| / (J(gamma+1)) below which the blast is treated as singular.
SINGULAR_TOLERANCE = 1e-12
#: |2(gamma-1) + j - gamma omega| below which the parameters are rejected.
DENOM2_TOLERANCE = 1e-4
#: Quadrature and inversion tolerances.
QUAD_RTOL = 1e-13
NEWTON_TOL = 4e-16


def _log1p_over(z):
    """log1p(z)/z, continuous through z = 0."""
    z = np.asarray(z, dtype=float)
    small = np.abs(z) < 1e-4
    zs = np.where(small, z, 0.0)
    safe = np.where(small, 1.0, z)
    return np.where(small, 1.0 - zs / 2.0 + zs * zs / 3.0 - zs**3 / 4.0, np.log1p(safe) / safe)


class SedovSolver(ExactSolver):
    """Sedov-Taylor blast wave for nu = 0, 1, 2, any gamma > 1, density rho0 r^-omega.

    See the module docstring for the equations; ``info(t)`` gives ``alpha``,
    the shock radius and speed, the post-shock state and the ``case`` code
    (0 standard, 1 singular, 2 vacuum centre).  In planar geometry negative
    x are accepted (the slab is symmetric; the velocity is odd).  The paper's set-up is
    ``SedovSolver(energy=1e7 * 4/3 * pi * 0.1**3)`` (spherical, gamma 1.4,
    rho0 1) at t = 0.5.
    """

    name = "sedov"
    parameters = {
        "geometry": Parameter("spherical", "planar, cylindrical or spherical (or nu = 0, 1, 2)", geometry),
        "gamma": Parameter(1.4, "ratio of specific heats, > 1", greater_than(1.0)),
        "energy": Parameter(
            1.0,
            "total blast energy: whole sphere / per unit length of the whole cylinder / "
            "per unit area of the whole slab (both sides of x = 0)",
            positive,
        ),
        "rho0": Parameter(1.0, "ambient density coefficient: rho = rho0 r^-omega", positive),
        "p0": Parameter(0.0, "ambient pressure ahead of the shock (the solution is exact for 0)", non_negative),
        "omega": Parameter(0.0, "ambient density exponent, 0 <= omega < nu + 1", non_negative),
    }

    # ------------------------------------------------------------------ setup
    def _setup(self) -> None:
        nu = geometry_index(self.geometry)
        j = nu + 1
        w = float(self.omega)
        g = float(self.gamma)
        if not w < j:
            raise ValueError(f"SedovSolver: omega = {w!r} must be < nu + 1 = {j} (finite mass at the centre)")
        self.nu, self.j = nu, j
        J = j + 2.0 - w  # the similarity exponent denominator, K&T "xg2"
        E = 2.0 + j * (g - 1.0)
        D2 = 2.0 * (g - 1.0) + j - g * w
        D3 = j * (2.0 - g) - w
        if abs(D2) < DENOM2_TOLERANCE:
            raise ValueError(
                f"SedovSolver: omega = {w!r} is within {DENOM2_TOLERANCE:g} of the degenerate value "
                f"(2(gamma-1) + j)/gamma = {(2 * (g - 1) + j) / g!r}, where the closed form is "
                "ill-conditioned; move omega away from it"
            )
        self._J, self._D3 = J, D3
        self.v2 = 4.0 / (J * (g + 1.0))  # V at the shock; V* = 2/E decides the case
        sing = J * (g + 1.0) - 2.0 * E  # > 0 standard, = 0 singular, < 0 vacuum
        if abs(sing) <= SINGULAR_TOLERANCE * J * (g + 1.0):
            self.case = SINGULAR
        elif sing > 0:
            self.case = STANDARD
        else:
            self.case = VACUUM

        # exponents (K&T eqs. 42-47), a1 and a4 + a5 in forms regular at D3 = 0
        self._a0 = 2.0 / J
        self._a2 = -(g - 1.0) / D2
        self._a1 = 2.0 * D3 / (E * J) + J * g * (g - 1.0) / (E * D2)
        self._a3 = (j - w) / D2
        self._s45 = self._sum_a4_a5(j, w, g, J, E, D2)  # a4 + a5
        b = (g + 1.0) / (g - 1.0)
        # slopes of x_k = 1 + beta_k (V - V2)
        self._beta = np.array([J * (g + 1.0) / 4.0, b * J * g / 2.0, 0.0, -b * J / 2.0])
        if self.case != SINGULAR:
            d = J * (g + 1.0) / sing
            self._beta[2] = -d * E / 2.0
            # beta3 - beta4 = D3 * K, computed without cancellation
            self._K = (g + 1.0) ** 2 * J / (2.0 * (g - 1.0) * sing)
        if self.case == STANDARD:
            self._v_inner, self._vanishing = 2.0 / (J * g), 1  # x2 -> 0 at V0
        elif self.case == VACUUM:
            self._v_inner, self._vanishing = 2.0 / J, 3  # x4 -> 0 at Vv
        if self.case != SINGULAR:
            self._delta = self.v2 - self._v_inner
            self._log_vanishing_slope = math.log(self._beta[self._vanishing] * self._delta)

        self.lambda_vacuum = 0.0
        if self.case != SINGULAR:
            self._build_table()
        if self.case == VACUUM:
            self.lambda_vacuum = math.exp(float(self._self_similar(np.array([-np.inf]))[0][0]))  # x4 = 0
        self._energy_integrals()

    @staticmethod
    def _sum_a4_a5(j, w, g, J, E, D2):
        """a4 + a5 = N / D3 with N = 0 at D3 = 0, as 2(j-w)/E - Q(gamma)/(j E D2).

        N E D2 = J^2 (j-w) g (g-1) + (w(g+1) - 2j)(2 + j(g-1))(2(g-1) + j - g w) is a
        cubic in g that vanishes at g* = (2j - w)/j, where D3 = j (g* - g) = 0; Q is
        its quadratic quotient by (g - g*) (synthetic division), see docs/exact_sedov.md.
        """
        p, q, r, s = w, w - 2.0 * j, 2.0 - j, 2.0 - w
        c3 = p * j * s
        c2 = p * r * (s - j) + q * j * s + J * J * (j - w)
        c1 = -p * r * r + q * r * (s - j) - J * J * (j - w)
        g_star = (2.0 * j - w) / j
        q1 = c2 + c3 * g_star
        q0 = c1 + g_star * q1
        return 2.0 * (j - w) / E - (c3 * g * g + q1 * g + q0) / (j * E * D2)

    # ------------------------------------------------------- similarity core
    def _self_similar(self, sigma):
        """ln(lambda), ln(u/u2), ln(rho/rho2), ln(p/p2) and d ln(lambda)/d sigma at sigma = ln s.

        sigma = -inf is the inner end (V0 or Vv); zeros come out as -inf logarithms.
        """
        sigma = np.asarray(sigma, dtype=float)
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            s = np.exp(sigma)
            dv = self._delta * np.expm1(sigma)  # V - V2, exact near the shock
            logs, dlogs = [], []
            for k in range(4):
                if k == self._vanishing:  # this factor is proportional to s
                    logs.append(self._log_vanishing_slope + sigma)
                    dlogs.append(np.ones_like(sigma))
                else:
                    x = 1.0 + self._beta[k] * dv
                    logs.append(np.log(x))
                    dlogs.append(self._beta[k] * self._delta * s / x)
            L1, L2, L3, L4 = logs
            # R = (L3 - L4)/D3 without dividing by a small D3: x3/x4 = 1 + D3 K (V - V2)/x4
            kz = self._K * dv / np.exp(L4)
            if abs(self._D3) > 1e-3:
                R = (L3 - L4) / self._D3
            else:
                R = kz * _log1p_over(self._D3 * kz)
            w, j = float(self.omega), self.j
            a0, a1, a2, a3 = self._a0, self._a1, self._a2, self._a3
            c4 = self._J * (j - w) * a1  # a4 = c4 / D3
            diff = self._D3 * R  # L3 - L4
            log_lam = -a0 * L1 - a2 * L2 - a1 * L3
            log_f = L1 + log_lam
            log_g = a0 * w * L1 + (a3 + a2 * w) * L2 + c4 * R + a1 * w * diff + (self._s45 + a1 * w) * L4
            log_h = a0 * j * L1 + c4 * R + a1 * (w - 2.0) * diff + (self._s45 + a1 * (w - 2.0) + 1.0) * L4
            dlog_lam = -a0 * dlogs[0] - a2 * dlogs[1] - a1 * dlogs[2]
        return log_lam, log_f, log_g, log_h, dlog_lam

    def _build_table(self) -> None:
        """A monotone table (ln lambda_k, sigma_k) for brackets and first guesses of the inversion."""
        span = 1.0
        while self._self_similar(np.array([-span]))[0][0] > -800.0 and span < 1e300:
            if self.case == VACUUM and span >= 800.0:
                break
            span *= 2.0
        # nodes dense near the shock and spread geometrically towards the centre
        sigma = -np.expm1(np.linspace(0.0, math.log1p(span), 2000))
        sigma[0] = 0.0
        self._table_sigma = sigma[::-1]
        self._table_log_lam = self._self_similar(self._table_sigma)[0]

    def _invert(self, log_lam_target):
        """sigma with ln(lambda(sigma)) = target, by Newton's method inside table brackets."""
        target = np.asarray(log_lam_target, dtype=float)
        ts, tl = self._table_sigma, self._table_log_lam
        k = np.clip(np.searchsorted(tl, target), 1, len(tl) - 1)
        lo, hi = ts[k - 1].copy(), ts[k].copy()
        beyond = target < tl[0]  # below the table (only for extreme lambda): widen by doubling
        while np.any(beyond):
            lo = np.where(beyond, 2.0 * lo - 1.0, lo)
            beyond = beyond & (self._self_similar(lo)[0] > target) & np.isfinite(lo)
        with np.errstate(invalid="ignore", divide="ignore"):
            frac = (target - tl[k - 1]) / (tl[k] - tl[k - 1])
        x = np.where(np.isfinite(frac) & (frac > 0) & (frac < 1), lo + frac * (hi - lo), 0.5 * (lo + hi))
        x = np.where(target < tl[0], 0.5 * (lo + hi), x)
        active = np.arange(target.size)
        for _ in range(200):
            f, *_, df = self._self_similar(x[active])
            res = f - target[active]
            lo[active] = np.where(res < 0, x[active], lo[active])
            hi[active] = np.where(res > 0, x[active], hi[active])
            with np.errstate(divide="ignore", invalid="ignore"):
                new = x[active] - res / df
            bad = ~np.isfinite(new) | (new <= lo[active]) | (new >= hi[active])
            new = np.where(bad, 0.5 * (lo[active] + hi[active]), new)
            scale = 1.0 + np.abs(new)
            done = (res == 0) | (np.abs(new - x[active]) <= NEWTON_TOL * scale)
            done |= hi[active] - lo[active] <= NEWTON_TOL * scale
            x[active] = new
            active = active[~done]
            if active.size == 0:
                return x
        raise RuntimeError("SedovSolver: similarity parameter not converged")

    def _log_profiles(self, lam):
        """ln(u/u2), ln(rho/rho2), ln(p/p2) at lambda in [0, 1] (-inf where a field is 0)."""
        lam = np.asarray(lam, dtype=float)
        out = [np.full_like(lam, -np.inf) for _ in range(3)]
        with np.errstate(divide="ignore"):
            log_lam = np.log(lam)
        if self.case == SINGULAR:  # K&T eqs. 88-92
            log_g = (self.j - 2.0) * log_lam if self.j != 2 else np.zeros_like(lam)
            return log_lam, log_g, self.j * log_lam
        pos = lam > self.lambda_vacuum
        if np.any(pos):
            sigma = self._invert(log_lam[pos])
            _, lf, lg, lh, _ = self._self_similar(sigma)
            out[0][pos], out[1][pos], out[2][pos] = lf, lg, lh
        if self.case == STANDARD:  # the centre: finite pressure, u = rho = 0
            out[2][lam == 0] = self._self_similar(np.array([-np.inf]))[3][0]
        return tuple(out)

    def self_similar(self, lam):
        """Dimensionless profiles (u/u2, rho/rho2, p/p2) at lambda = r/r_s in [0, 1].

        Kamm's f, g, h.  In the vacuum case all three are 0 for lambda < lambda_v.
        """
        lam = np.atleast_1d(np.asarray(lam, dtype=float))
        if np.any((lam < 0) | (lam > 1)):
            raise ValueError("lambda must lie in [0, 1]")
        return tuple(np.exp(x) for x in self._log_profiles(lam))

    # ------------------------------------------------------ energy integral
    def _energy_integrals(self) -> None:
        """J1, J2 (K&T's eval1, eval2) and alpha."""
        g, j = float(self.gamma), self.j
        b = (g + 1.0) / (g - 1.0)
        z = 8.0 / (self._J**2 * (g + 1.0))
        if self.case == SINGULAR:  # K&T eqs. 80-81, by hand
            e2 = (g + 1.0) / (j * ((g - 1.0) * j + 2.0) ** 2)
            self.j1, self.j2 = 2.0 / (g - 1.0) * e2, e2
        else:
            # integrate over sigma: dlambda = lambda dlnlambda/dsigma dsigma
            def integrand(sigma, which):
                ll, _, lg, lh, dl = (float(v[0]) for v in self._self_similar(np.array([sigma])))
                lam = math.exp(ll)
                if which == 1:
                    v = self._v_inner + math.exp(sigma) * self._delta
                    return b * math.exp(lg) * v * v * lam ** (j + 2) * dl
                return z * math.exp(lh) * lam**j * dl

            # breakpoints where lambda - lambda_in = (1 - lambda_in) e^-k: the integrand
            # changes on these scales; below the last one it is negligible (standard:
            # ~lambda^j) or decays like a power of s (vacuum, whose tail is in sigma)
            lam_in = self.lambda_vacuum
            targets = lam_in + (1.0 - lam_in) * np.exp(-np.arange(0.5, 46.0, 1.5) / j)
            targets = targets[targets > lam_in * (1.0 + 1e-9)]
            bounds = self._invert(np.log(targets))
            lower = float(bounds[-1]) if self.case == STANDARD else float(bounds[-1]) - 200.0
            pts = sorted(set(float(p) for p in bounds if lower < p < 0))
            self.j1 = self._quad(integrand, lower, pts, 1)
            self.j2 = self._quad(integrand, lower, pts, 2)
        # full angle: both sides of the slab, the whole cylinder, the whole sphere
        angle = 2.0 if self.nu == 0 else full_angle(self.nu)
        self.alpha = angle * (0.5 * self.j1 + self.j2 / (g - 1.0))

    @staticmethod
    def _quad(f, lower, points, which):
        """Adaptive quadrature over [lower, 0] split at ``points``; raises if inaccurate."""
        edges = [lower] + list(points) + [0.0]
        total, error = 0.0, 0.0
        for a, c in zip(edges[:-1], edges[1:]):
            val, err, *_ = integrate.quad(
                f, a, c, args=(which,), epsabs=0.0, epsrel=QUAD_RTOL, limit=200, full_output=1
            )
            total, error = total + val, error + err
        if not error <= 1e-11 * abs(total):
            raise RuntimeError(f"SedovSolver: energy integral inaccurate ({error:.2g} on {total:.6g})")
        return total

    # ----------------------------------------------------------------- public
    def shock_radius(self, t: float) -> float:
        """r_s(t) = (E0 t^2 / (alpha rho0))^(1/(j+2-omega))."""
        return (self.energy * t * t / (self.alpha * self.rho0)) ** (1.0 / self._J)

    def _shock_state(self, t: float):
        g = self.gamma
        r2 = self.shock_radius(t)
        speed = 2.0 / self._J * r2 / t if t > 0 else math.inf
        rho1 = self.rho0 * r2 ** (-float(self.omega)) if r2 > 0 else (self.rho0 if self.omega == 0 else math.inf)
        return r2, speed, rho1 * (g + 1.0) / (g - 1.0), 2.0 * speed / (g + 1.0), 2.0 * rho1 * speed**2 / (g + 1.0)

    def jumps(self, t: float) -> dict[str, float]:
        """``shock`` at r_s(t); ``vacuum_boundary`` at lambda_v r_s(t) in the vacuum case."""
        r2 = self.shock_radius(t)
        out = {"shock": r2}
        if self.case == VACUUM:
            out["vacuum_boundary"] = self.lambda_vacuum * r2
        return out

    def info(self, t: float) -> dict[str, float]:
        """alpha, the energy integrals, shock radius/speed, post-shock state, case code."""
        r2, speed, rho2, u2, p2 = self._shock_state(t)
        return {
            "alpha": self.alpha,
            "energy_integral_kinetic": self.j1,
            "energy_integral_thermal": self.j2,
            "case": float(self.case),
            "shock_radius": r2,
            "shock_speed": speed,
            "postshock_density": rho2,
            "postshock_velocity": u2,
            "postshock_pressure": p2,
            "lambda_vacuum": self.lambda_vacuum,
            "ambient_to_postshock_pressure": self.p0 / p2 if p2 > 0 else math.inf,
        }

    def _profiles(self, r: np.ndarray, t: float):
        if t < 0:
            raise ValueError(f"t = {t!r} must be >= 0")
        sign = np.ones_like(r)
        if self.nu == 0:  # the slab is symmetric about x = 0: evaluate at |x|, u odd
            sign = np.where(r < 0, -1.0, 1.0)
            r = np.abs(r)
        elif np.any(r < 0):
            raise ValueError("radii must be >= 0 in cylindrical and spherical geometry")
        g = self.gamma
        w = float(self.omega)
        with np.errstate(divide="ignore"):
            rho = self.rho0 * r ** (-w) if w else np.full_like(r, self.rho0)
        u = np.zeros_like(r)
        p = np.full_like(r, float(self.p0))
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.where(rho > 0, p / ((g - 1.0) * rho), 0.0)
        if t == 0:
            return rho, u, p, e
        r2, _, rho2, u2, p2 = self._shock_state(t)
        if self.p0 > 1e-3 * p2:
            log.warning("SedovSolver: p0/p2 = %.3g; the strong-shock solution is not exact", self.p0 / p2)
        inside = r <= r2
        lf, lg, lh = self._log_profiles(r[inside] / r2)
        rho[inside], u[inside], p[inside] = rho2 * np.exp(lg), u2 * np.exp(lf), p2 * np.exp(lh)
        # e = p/((g-1) rho) from the logarithms: finite where rho underflows, +inf at a
        # standard centre, 0 in a vacuum and at a singular centre
        with np.errstate(invalid="ignore", over="ignore"):
            e_in = np.exp(math.log(p2 / ((g - 1.0) * rho2)) + lh - lg)
        e[inside] = np.where(np.isnan(e_in), 0.0, e_in)
        return rho, sign * u, p, e
