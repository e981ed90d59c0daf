"""The names of sph1d's registries, each with a one-line doc: what a configuration can choose.

This module imports nothing of sph1d and no numba, so that the configuration
stays light.  A registry's integer code (what the compiled loops dispatch
on) is its position here.  Each implementation binds itself to these names
when it is imported (:meth:`Names.code` raises for a name that is not here,
:meth:`Names.require` for a name left unimplemented), and
``tests/test_names.py`` checks every registry against its implementations
and against the configuration's choices.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping


class Names(Mapping):
    """An ordered registry of names with a one-line doc each; ``code(name)`` is the name's position.

    Parameters
    ----------
    key : str
        The configuration key that chooses among the names (for messages).
    docs : dict
        name -> one-line description, in code order.
    """

    def __init__(self, key: str, docs: dict[str, str]):
        self.key = key
        self._docs = dict(docs)
        self._codes = {name: code for code, name in enumerate(self._docs)}

    def __getitem__(self, name: str) -> str:
        return self._docs[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._docs)

    def __len__(self) -> int:
        return len(self._docs)

    def __repr__(self) -> str:
        return f"Names({self.key!r}: {', '.join(self._docs)})"

    def code(self, name: str) -> int:
        """The integer code of ``name``; ValueError naming the key and the known names if unknown."""
        try:
            return self._codes[name]
        except (KeyError, TypeError):
            raise ValueError(f"{self.key} = {name!r} is not one of {self.listing()}") from None

    def name(self, code: int) -> str:
        """The name of an integer code; ValueError if there is none."""
        names = list(self._docs)
        if isinstance(code, bool) or not isinstance(code, int) or not 0 <= code < len(names):
            raise ValueError(f"{self.key}: {code!r} is not the code of any of {self.listing()}")
        return names[code]

    def listing(self) -> str:
        """'a, b or c'."""
        names = list(self._docs)
        return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]

    def described(self) -> str:
        """'a (doc of a), b (doc of b) or c (doc of c)'."""
        parts = [f"{name} ({doc})" for name, doc in self._docs.items()]
        return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " or " + parts[-1]

    def require(self, implemented: Iterable[str], what: str) -> None:
        """Raise RuntimeError unless ``implemented`` holds exactly these names (an import-time check)."""
        have = set(implemented)
        missing = [name for name in self._docs if name not in have]
        extra = sorted(have - set(self._docs))
        if missing or extra:
            raise RuntimeError(f"{what} does not match the names of {self.key}: "
                               f"not implemented {missing or 'none'}, not named {extra or 'none'}")


EOS = Names("eos.kind", {
    "ideal": "P = (gamma - 1) rho E",
    "isothermal": "P = c^2 rho, c constant or prescribed c(t); E unused",
    "stiffened": "P = (gamma - 1) rho E - gamma p_inf",
})

BOUNDARIES = Names("boundaries", {
    "wall": "rigid wall",
    "piston": "wall moving at a prescribed velocity",
    "centre": "the symmetry centre r = 0, left end, nu > 0",
    "free": "facing vacuum",
    "periodic": "planar, both ends",
})

INTEGRATORS = Names("time.integrator", {
    "euler": "the paper's explicit step",
    "leapfrog": "kick-drift-kick, second order",
    "rk2": "Heun's predictor-corrector",
})

STEPPINGS = Names("time.stepping", {
    "global": "one time step for all particles",
    "block": "power-of-two steps per chunk of particles",
})

FORMULATIONS = Names("sph.formulation", {
    "paper": "Zubov & Lebedev: classical pairs, averaged kernels near the axis",
    "omang": "averaged kernels everywhere, energy-conserving",
})

VISCOSITIES = Names("sph.viscosity", {
    "paper": "mu from the jump of w = r^nu u: also acts on a uniform flow converging to the axis",
    "radial": "mu from the jump of u: acts on radial velocity jumps only",
})

ENERGIES = Names("sph.energy", {
    "standard": "de/dt of the pair terms at each rate evaluation",
    "compatible": "the pairs' work with time-centred velocities: total energy to round-off (Owen 2014)",
    "auto": "compatible where the fused global steps run, standard elsewhere (block steps, the plain path)",
})

SWITCHES = Names("sph.switch", {
    "morris_monaghan": "driven by the compression -div u (Morris & Monaghan 1997)",
    "cullen_dehnen": "driven by the rate of compression -D(div u)/Dt, which sees a shock coming (Cullen & Dehnen 2010)",
})

KERNELS = Names("sph.kernel", {
    "cubic": "M4 B-spline",
    "quintic": "M6 B-spline",
    "wendland_c2": "Wendland C2",
    "wendland_c4": "Wendland C4",
})

DENSITIES = Names("sph.density", {
    "continuity": "the paper's eq. 2",
    "summation": "a sum over the neighbours",
})

SMOOTHINGS = Names("sph.smoothing", {
    "spacing": "harmonic mean of the distances to the neighbours",
    "mass": "the width m / (r^nu rho)",
})

SCHEMES = Names("sph.scheme", {
    "paper": "Zubov & Lebedev as published, for reproduction",
    "classic": "sph1d's measured choices: Omang's kernels, summation density, leapfrog",
    "best": "the best measured choices: classic with the radial viscosity",
    "sharp": "best with Wendland C4 (h = 1.6 spacings), a softer viscosity (beta 0.5, eta 0.3) and the "
             "viscosity switch (floor 0.1): sharper shocks, less robust; not yet the default",
    "implosion": "sharp with the artificial conductivity 0.5: for implosions (Noh's centre 51 of 64 at N = 2500, "
                 "Guderley 16 % closer); it smears contacts (Sod 37 % further, the blast waves 3.7 times)",
})

ENGINE_PATHS = Names("engine.path", {
    "auto": "fused where supported",
    "fused": "one compiled call per step",
    "plain": "the readable reference path",
})
