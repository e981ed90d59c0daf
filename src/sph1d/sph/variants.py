"""The compiled loops of one run: its choices of code bound as constants, serially or with threads.

A run's geometry, kernel, formulation, energy update, pair-loop style and
whether it has the viscosity switch never change while it runs.  The loops
read them as the globals ``NU``, ``KERNEL``, ``FORMULATION``, ``ENERGY``,
``VECTOR`` and ``SWITCH`` (imported from here,
where they are unbound), and :func:`specialised` compiles a copy of a loop,
and of every compiled function it calls that reads them, with the run's
values bound to those names.  numba drops the branches of the other choices
before it types the code (a comparison of two constants is decided when
the function is read), so a run compiles only the path it takes: a planar
run never compiles the averaged kernels, a run without the compatible
energy update never compiles that update.  A function that reads none of
the constants is compiled once and shared by every run.

numba names its cache files after a function's qualified name and does not
look at its globals, so each copy is named after the constants it reads,
e.g. ``tile_rates__nu2_cubic_omang_standard_vector`` (and ``_switch`` with the
switch; without it the name stays).  The copies of one
function compute the same numbers bit for bit as long as they take the
same branches: every tile or chunk of a threaded loop writes only its own
entries, and what is summed over them is summed afterwards, in order.
"""

from __future__ import annotations

import types
from collections.abc import Mapping

from numba import njit
from numba.core.dispatcher import Dispatcher

from sph1d.names import ENERGIES, FORMULATIONS, KERNELS
from sph1d.sph.layout import Scheme

#: the loop constants, in the order of a copy's name
CONSTANTS = ("NU", "KERNEL", "FORMULATION", "ENERGY", "VECTOR", "SWITCH")


class _Unbound:
    """A loop constant outside :func:`specialised`: numba cannot type it, so compiling a loop without
    its constants fails at once instead of guessing."""

    def __repr__(self) -> str:
        return "<unbound loop constant>"


NU = KERNEL = FORMULATION = ENERGY = VECTOR = SWITCH = _Unbound()

PAPER = FORMULATIONS.code("paper")
COMPATIBLE = ENERGIES.code("compatible")
STANDARD = ENERGIES.code("standard")


def loop_constants(record) -> dict[str, int | bool]:
    """The loop constants of a :class:`~sph1d.sph.layout.Scheme` record (named or a plain tuple).

    Choices that make no difference are made equal so that runs share their
    code: a planar run has no formulation (every pair is classical), and
    every energy update but the compatible one is the standard one.  Without
    the viscosity switch (``switch_floor`` = 1) the pairs do not read the
    particles' factors s (all 1): the extra loads cost the sphere's averaged
    pairs with XSPH their SIMD code (8.7 against 24.5 ns a pair,
    ``benchmarks/bench_kernels.py``).
    """
    P = Scheme(*record)
    return {
        "NU": int(P.nu),
        "KERNEL": int(P.kernel),
        "FORMULATION": int(P.formulation) if P.nu > 0 else PAPER,
        "ENERGY": COMPATIBLE if P.energy == COMPATIBLE else STANDARD,
        "VECTOR": bool(P.vector),
        "SWITCH": bool(P.switch_floor < 1.0),
    }


def _code_names(code) -> set[str]:
    """The global names a code object (and the code objects nested in it) refers to."""
    found = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            found |= _code_names(const)
    return found


def _python(function):
    return function.py_func if isinstance(function, Dispatcher) else function


def _is_loop(value) -> bool:
    """A compiled function of sph1d (which may read the constants)."""
    return isinstance(value, Dispatcher) and value.py_func.__module__.startswith("sph1d.")


_READS: dict = {}


def reads(function) -> frozenset[str]:
    """The loop constants that ``function`` reads, itself or through the compiled functions it calls."""
    python = _python(function)
    if python not in _READS:
        found = set()
        for name in _code_names(python.__code__):
            value = python.__globals__.get(name)
            if name in CONSTANTS:
                found.add(name)
            elif _is_loop(value):
                found |= reads(value)
        _READS[python] = frozenset(found)
    return _READS[python]


def _label(name: str, bound: Mapping[str, int | bool]) -> str:
    """The qualified name of a copy: its name and the values of the constants it reads."""
    values = {
        "NU": lambda v: f"nu{v}",
        "KERNEL": KERNELS.name,
        "FORMULATION": FORMULATIONS.name,
        "ENERGY": ENERGIES.name,
        "VECTOR": lambda v: "vector" if v else "gather",
        "SWITCH": lambda v: "switch" if v else "",
    }
    parts = [values[c](bound[c]) for c in CONSTANTS if c in bound]
    return "__".join([name, "_".join(part for part in parts if part)]) if any(parts) else name


_COPIES: dict = {}


def specialised(function, constants: Mapping[str, int | bool], *, name: str | None = None, parallel: bool = False,
                **calls):
    """``function`` (a Python function or one of sph1d's compiled functions) compiled with numba for the
    loop ``constants`` (:func:`loop_constants`), with threads (``prange``) if ``parallel``.

    ``calls`` replaces globals of the copy (name=compiled function), e.g. the
    threaded variant of a function that it calls; ``name`` names the copy (default:
    the function's name).  A compiled function that reads no constant and
    needs no other change is returned as it is.  Copies are made once per
    process.
    """
    python = _python(function)
    options = dict(function.targetoptions) if isinstance(function, Dispatcher) else {"error_model": "numpy"}
    options.pop("nopython", None)
    if parallel:
        options["parallel"] = True
    used = reads(function).union(*(reads(f) for f in calls.values()))
    missing = sorted(used - set(constants))
    if missing:
        raise KeyError(f"{python.__qualname__} reads the loop constants {', '.join(missing)}, which were not given")
    bound = {c: constants[c] for c in CONSTANTS if c in used}
    if isinstance(function, Dispatcher) and not bound and not calls and name is None \
            and bool(options.get("parallel")) == bool(function.targetoptions.get("parallel")):
        return function
    label = _label(name or python.__name__.lstrip("_"), bound)
    key = (python, label, bool(options.get("parallel")), tuple(sorted((k, id(v)) for k, v in calls.items())))
    if key not in _COPIES:
        namespace = dict(python.__globals__, **bound)
        for global_name in _code_names(python.__code__):
            value = python.__globals__.get(global_name)
            if _is_loop(value) and reads(value):
                namespace[global_name] = specialised(value, constants)
        namespace.update(calls)
        copy = types.FunctionType(python.__code__, namespace, label, python.__defaults__, python.__closure__)
        copy.__qualname__ = label
        copy.__doc__ = python.__doc__
        copy.__module__ = python.__module__
        _COPIES[key] = njit(cache=True, **options)(copy)
    return _COPIES[key]
