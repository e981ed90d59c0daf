"""The run configuration: a dataclass schema, TOML in and out, overrides, validation.

Every field has a default and a one-line description (``doc``); unknown keys
are errors; values are type-checked, never guessed from strings; the
resolved configuration is written into every output file so a run can be
repeated.  Command-line overrides are ``section.key=value`` with the value
parsed as a TOML literal (a bare word is taken as a string only where a
string is expected).

Schemes (``sph.scheme``, the mappings of :mod:`sph1d.schemes`): naming a
scheme sets every field of it.  Settings come in layers, each over the one
before: the problem's defaults, the TOML file, the command line (``n``,
``t_end`` and the overrides together).  Within a layer a scheme named there
is applied first, so a field given in the same layer or a later one wins
over the scheme, in any order; a scheme named on the command line sets its
fields over those of the file (which, when written by ``sph1d show-config``
or by a run, holds every field).  Assigning ``config.sph.scheme`` directly
changes only the name: name a scheme with :func:`apply_overrides`.  The
schema's defaults of the scheme's fields are those of the default scheme.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from sph1d import names, schemes


class ConfigError(ValueError):
    """A configuration that cannot be run; the message names the field and value."""


def option(default, doc: str, *, choices: tuple | None = None, kind: str | None = None):
    """A config field with a default, a one-line doc and optional allowed choices.

    ``kind`` overrides the type used for checking: 'float', 'int', 'str',
    'bool', 'list', 'table', 'float_list', 'velocity' (number, table or string).
    """
    meta = {"doc": doc, "choices": tuple(choices) if choices is not None else None, "kind": kind}
    if isinstance(default, (list, dict)):
        return field(default_factory=lambda: copy.deepcopy(default), metadata=meta)
    return field(default=default, metadata=meta)


def choice(registry: names.Names, default: str, what: str):
    """A field that names one entry of a registry of :mod:`sph1d.names`; its doc lists the entries."""
    listing = ", ".join(f"{name} ({doc})" for name, doc in registry.items())
    return option(default, f"{what}: {listing}", choices=tuple(registry))


SCHEME_KEY = "sph.scheme"
SCHEME_FIELDS = tuple(schemes.VALUES[schemes.DEFAULT])  # the fields that every scheme sets
_BY_DEFAULT = schemes.VALUES[schemes.DEFAULT]


@dataclass
class ProblemSection:
    """[problem]: which problem this is; problem-specific parameters follow."""

    name: str = option("custom", "problem name (sph1d list) or 'custom' for a problem described here")
    description: str = option("", "one line about the problem")
    compare: str = option("auto", "what to compare with: auto, exact, reference or none", choices=("auto", "exact", "reference", "none"))
    reference_cells: int = option(8192, "cells of the grid reference solution, where one is used")
    params: dict = option({}, "problem-specific parameters (declared by the problem)", kind="table")


@dataclass
class GeometrySection:
    """[geometry]: symmetry and domain."""

    nu: int = option(0, "symmetry index: 0 planar, 1 cylindrical, 2 spherical", choices=(0, 1, 2))
    r_min: float = option(0.0, "left end of the domain (the centre for nu > 0 if 0)")
    r_max: float = option(1.0, "right end of the domain")


@dataclass
class EosSection:
    """[eos]: equation of state."""

    kind: str = choice(names.EOS, "ideal", "equation of state")
    gamma: float = option(1.4, "adiabatic index (ideal, stiffened)")
    sound_speed: float = option(1.0, "isothermal sound speed c (isothermal; a problem may prescribe c(t))")
    p_inf: float = option(0.0, "stiffening pressure (stiffened)")


@dataclass
class InitialSection:
    """[initial]: the initial state as regions [r_left, r_max] with uniform values."""

    regions: list = option(
        [{"r_max": 1.0, "density": 1.0, "velocity": 0.0, "pressure": 1.0}],
        "list of {r_max, density, velocity, pressure or specific_internal_energy}, left to right",
        kind="list",
    )


@dataclass
class ParticlesSection:
    """[particles]: how many and how placed."""

    n: int = option(400, "number of particles (>= 10)")
    spacing: str = option("uniform", "uniform (equal spacing) or equal-mass", choices=("uniform", "equal-mass"))


@dataclass
class BoundariesSection:
    """[boundaries]: the two ends."""

    left: str = choice(names.BOUNDARIES, "wall", "left end")
    right: str = choice(names.BOUNDARIES, "wall", "right end")
    left_velocity: Any = option(0.0, "piston velocity: a number, a table [[t, U], ...], a CSV file (t,U), or 'problem'", kind="velocity")
    right_velocity: Any = option(0.0, "piston velocity: a number, a table [[t, U], ...], a CSV file (t,U), or 'problem'", kind="velocity")


@dataclass
class TimeSection:
    """[time]: interval, outputs and time stepping."""

    t_start: float = option(0.0, "start time")
    t_end: float = option(0.2, "end time")
    outputs: list = option([], "extra snapshot times between t_start and t_end (t_end is always written)", kind="float_list")
    integrator: str = choice(names.INTEGRATORS, _BY_DEFAULT["time.integrator"], "time integrator")
    courant: float = option(0.3, "Courant number of the signal-speed and compression limits")
    force_factor: float = option(0.25, "factor of the acceleration limit sqrt(h/|a|)")
    dt_max: float = option(math.inf, "largest allowed time step")
    dt_min: float = option(1e-12, "smallest allowed time step, as a fraction of t_end - t_start (collapse)")
    stepping: str = choice(names.STEPPINGS, "global", "time steps")
    block_size: int = option(256, "time.stepping = block: particles per chunk (each chunk has its own step)")
    max_steps: int = option(10_000_000, "stop the run (exit 3) after this many steps, or earlier if a shrinking step "
                            "would need more")
    max_wall_time: float = option(math.inf, "stop the run (exit 3) after this many seconds of wall time (inf: no limit)")


@dataclass
class SPHSection:
    """[sph]: the discretisation."""

    scheme: str = choice(names.SCHEMES, schemes.DEFAULT, "a named set of the choices marked [from scheme] "
                         "(a field set beside it or later wins)")
    formulation: str = choice(names.FORMULATIONS, _BY_DEFAULT["sph.formulation"], "formulation")
    kernel: str = choice(names.KERNELS, _BY_DEFAULT["sph.kernel"], "smoothing kernel of support 2h")
    density: str = choice(names.DENSITIES, _BY_DEFAULT["sph.density"], "density")
    h_factor: float = option(_BY_DEFAULT["sph.h_factor"], "h = h_factor * (local particle spacing)")
    smoothing: str = choice(names.SMOOTHINGS, _BY_DEFAULT["sph.smoothing"], "local spacing")
    viscosity: str = choice(names.VISCOSITIES, _BY_DEFAULT["sph.viscosity"], "artificial viscosity")
    energy: str = choice(names.ENERGIES, _BY_DEFAULT["sph.energy"], "internal energy update")
    alpha: float = option(_BY_DEFAULT["sph.alpha"], "linear viscosity coefficient")
    beta: float = option(_BY_DEFAULT["sph.beta"], "quadratic viscosity coefficient")
    eta: float = option(_BY_DEFAULT["sph.eta"], "viscosity softening eta (in units of h)")
    axis_factor: float = option(_BY_DEFAULT["sph.axis_factor"],
                                "paper formulation: averaged kernel where r < axis_factor * h (the paper: 2)")
    conductivity: float = option(_BY_DEFAULT["sph.conductivity"],
                                 "artificial conductivity coefficient (0 = off; Price 2008)")
    switch: str = choice(names.SWITCHES, _BY_DEFAULT["sph.switch"], "viscosity switch, where sph.switch_floor < 1")
    switch_floor: float = option(_BY_DEFAULT["sph.switch_floor"],
                                 "viscosity switch: the floor in (0, 1] to which each particle's factor of the "
                                 "viscosity decays away from shocks (1 = off)")
    switch_decay: float = option(_BY_DEFAULT["sph.switch_decay"],
                                 "viscosity switch: its decay rate, in units of c / h")
    xsph: float = option(0.0, "XSPH particle-motion factor epsilon (0 = off; the paper uses it for blast waves)")


@dataclass
class EngineSection:
    """[engine]: how the steps are computed (the results do not depend on it)."""

    path: str = choice(names.ENGINE_PATHS, "auto", "how a global step is computed")
    threads: int = option(0, "threads of the fused step and the block steps: 0 = all cores from engine.parallel_from particles up, else this many")
    parallel_from: int = option(10000, "with engine.threads = 0: the number of particles from which all cores are used")


@dataclass
class OutputSection:
    """[output]: file names."""

    name: str = option("", "base name of the output files (default: the problem name)")


@dataclass
class Config:
    """A complete, resolved run configuration."""

    problem: ProblemSection = field(default_factory=ProblemSection)
    geometry: GeometrySection = field(default_factory=GeometrySection)
    eos: EosSection = field(default_factory=EosSection)
    initial: InitialSection = field(default_factory=InitialSection)
    particles: ParticlesSection = field(default_factory=ParticlesSection)
    boundaries: BoundariesSection = field(default_factory=BoundariesSection)
    time: TimeSection = field(default_factory=TimeSection)
    sph: SPHSection = field(default_factory=SPHSection)
    engine: EngineSection = field(default_factory=EngineSection)
    output: OutputSection = field(default_factory=OutputSection)

    def copy(self) -> "Config":
        return copy.deepcopy(self)

    @property
    def name(self) -> str:
        """Base name of output files: output.name, else the problem name and, if curvilinear, the geometry."""
        if self.output.name:
            return self.output.name
        suffix = ("", "_cylindrical", "_spherical")[self.geometry.nu]
        return self.problem.name + suffix


SECTIONS = {f.name: f.type for f in dataclasses.fields(Config)}
REGION_KEYS = ("r_max", "density", "velocity", "pressure", "specific_internal_energy")
H_FACTOR_LEAST = 0.5  # below it the kernel's support 2h is shorter than the particle spacing



# -- typed assignment ------------------------------------------------------------


def _field_kind(section_cls, key: str) -> tuple[str, tuple | None]:
    """The checking kind and the allowed choices of a field."""
    f = {f.name: f for f in dataclasses.fields(section_cls)}[key]
    return f.metadata.get("kind") or f.type, f.metadata.get("choices")


def _coerce(where: str, kind: str, choices, value):
    """Return value checked against kind and choices, or raise ConfigError naming ``where``."""
    def fail(expected):
        raise ConfigError(f"{where} = {value!r}: expected {expected}")

    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            fail("an integer")
    elif kind == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            fail("a number")
        value = float(value)
    elif kind == "str":
        if not isinstance(value, str):
            fail("a string")
    elif kind == "bool":
        if not isinstance(value, bool):
            fail("true or false")
    elif kind == "float_list":
        if not isinstance(value, list) or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            fail("a list of numbers")
        value = [float(v) for v in value]
    elif kind == "list":
        if not isinstance(value, list):
            fail("a list")
    elif kind == "table":
        if not isinstance(value, dict):
            fail("a table")
    elif kind == "velocity":
        if isinstance(value, bool):
            fail("a number, a table [[t, U], ...] or a string")
        if isinstance(value, (int, float)):
            value = float(value)
        elif isinstance(value, list):
            if not all(isinstance(row, list) and len(row) == 2
                       and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in row) for row in value):
                fail("a table [[t, U], ...] of numbers")
        elif not isinstance(value, str):
            fail("a number, a table [[t, U], ...] or a string")
    if choices is not None and value not in choices:
        raise ConfigError(f"{where} = {value!r} is not one of {', '.join(map(repr, choices))}")
    return value


def set_value(config: Config, dotted: str, value) -> None:
    """Set ``section.key`` (or ``problem.<param>``) to ``value``, type-checked; ``sph.scheme`` sets its fields too."""
    parts = dotted.split(".")
    if len(parts) != 2 or not all(parts):
        raise ConfigError(f"{dotted!r}: expected section.key (sections: {', '.join(SECTIONS)})")
    section, key = parts
    if section not in SECTIONS:
        raise ConfigError(f"unknown section [{section}] in {dotted!r}; known: {', '.join(SECTIONS)}")
    target = getattr(config, section)
    names = [f.name for f in dataclasses.fields(target)]
    if section == "problem" and key not in names:
        config.problem.params[key] = value  # checked by the problem (validate)
        return
    if key not in names or (section == "problem" and key == "params"):
        known = [n for n in names if n != "params"]
        raise ConfigError(f"unknown key {dotted!r}; [{section}] has: {', '.join(known)}")
    kind, choices = _field_kind(type(target), key)
    value = _coerce(dotted, kind, choices, value)
    if dotted == SCHEME_KEY:
        for field_key, field_value in schemes.VALUES[value].items():
            set_value(config, field_key, field_value)
    setattr(target, key, value)


def _set_layer(config: Config, pairs: list[tuple[str, Any]]) -> Config:
    """A copy of ``config`` with one layer of (section.key, value) set, a scheme named in it first:
    every field of the layer wins over the scheme, whatever the order."""
    config = config.copy()
    for dotted, value in sorted(pairs, key=lambda pair: pair[0] != SCHEME_KEY):
        set_value(config, dotted, value)
    return config


def check_schemes(values: dict[str, dict[str, Any]]) -> None:
    """Raise RuntimeError unless ``values`` holds a mapping for every name of :data:`sph1d.names.SCHEMES`,
    each setting the fields of the default scheme to values of the field's type and choices (an import-time check)."""
    names.SCHEMES.require(values, "the schemes of sph1d.schemes")
    config = Config()
    for name, mapping in values.items():
        missing, extra = set(SCHEME_FIELDS) - set(mapping), set(mapping) - set(SCHEME_FIELDS)
        if missing or extra:
            raise RuntimeError(f"scheme {name!r} does not set the fields of {schemes.DEFAULT!r}: "
                               f"missing {sorted(missing) or 'none'}, extra {sorted(extra) or 'none'}")
        for dotted, value in mapping.items():
            try:
                set_value(config, dotted, value)
            except ConfigError as err:
                raise RuntimeError(f"scheme {name!r}: {err}") from None
            section, key = dotted.split(".")
            typed = getattr(getattr(config, section), key)
            if type(typed) is not type(value):
                raise RuntimeError(f"scheme {name!r}: {dotted} = {value!r} must be written as {typed!r}")


check_schemes(schemes.VALUES)


def parse_override(text: str) -> tuple[str, Any]:
    """Split 'section.key=value' and parse value as a TOML literal (bare words stay strings)."""
    if "=" not in text:
        raise ConfigError(f"override {text!r}: expected section.key=value")
    key, raw = text.split("=", 1)
    key, raw = key.strip(), raw.strip()
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def apply_overrides(config: Config, overrides: list[str]) -> Config:
    """Return a copy of ``config`` with 'section.key=value' overrides applied, as one layer:
    a scheme named among them first, then the other keys in order."""
    return _set_layer(config, [parse_override(text) for text in overrides])


def update_from_dict(config: Config, data: dict, source: str = "config") -> Config:
    """Return a copy of ``config`` updated with a nested dict (as read from TOML), as one layer:
    a scheme named in it first, then the other keys in order."""
    pairs = []
    for section, values in data.items():
        if section not in SECTIONS:
            raise ConfigError(f"{source}: unknown section [{section}]; known: {', '.join(SECTIONS)}")
        if not isinstance(values, dict):
            raise ConfigError(f"{source}: [{section}] must be a table, not {values!r}")
        for key, value in values.items():
            if section == "problem" and key == "params":
                raise ConfigError(f"{source}: write problem parameters directly in [problem], not in problem.params")
            pairs.append((f"{section}.{key}", value))
    return _set_layer(config, pairs)


def read_toml(path: str | Path) -> dict:
    """Read a TOML file; a missing or malformed file raises ConfigError."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {str(path)!r} does not exist")
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"config file {str(path)!r} is not valid TOML: {err}") from None
    except UnicodeDecodeError as err:
        raise ConfigError(f"config file {str(path)!r} is not UTF-8 text (as TOML must be): {err}") from None


# -- validation ------------------------------------------------------------------


def validate(config: Config) -> None:
    """Raise ConfigError if the configuration cannot be run (physics and numerics)."""
    g, e, t, s, p, b = config.geometry, config.eos, config.time, config.sph, config.particles, config.boundaries

    def need(ok: bool, message: str):
        if not ok:
            raise ConfigError(message)

    need(g.nu in (0, 1, 2), f"geometry.nu = {g.nu!r} is not one of 0, 1, 2")
    need(math.isfinite(g.r_min) and math.isfinite(g.r_max), f"geometry.r_min, r_max = {g.r_min!r}, {g.r_max!r} must be finite")
    need(g.r_max > g.r_min, f"geometry.r_max = {g.r_max!r} must be > geometry.r_min = {g.r_min!r}")
    need(g.nu == 0 or g.r_min >= 0.0, f"geometry.r_min = {g.r_min!r} must be >= 0 for nu = {g.nu}")
    need(e.gamma > 1.0 and math.isfinite(e.gamma), f"eos.gamma = {e.gamma!r} must be > 1")
    need(e.sound_speed > 0.0 and math.isfinite(e.sound_speed), f"eos.sound_speed = {e.sound_speed!r} must be > 0")
    need(e.p_inf >= 0.0 and math.isfinite(e.p_inf), f"eos.p_inf = {e.p_inf!r} must be >= 0")
    need(config.problem.reference_cells >= 10, f"problem.reference_cells = {config.problem.reference_cells!r} must be >= 10")
    need(p.n >= 10, f"particles.n = {p.n!r} is too few: at least 10 particles are needed")
    need(math.isfinite(t.t_start) and math.isfinite(t.t_end), f"time.t_start, t_end = {t.t_start!r}, {t.t_end!r} must be finite")
    need(t.t_end > t.t_start, f"time.t_end = {t.t_end!r} must be > time.t_start = {t.t_start!r}")
    for out in t.outputs:
        need(t.t_start <= out <= t.t_end, f"time.outputs contains {out!r}, outside [t_start, t_end] = [{t.t_start!r}, {t.t_end!r}]")
    for name in ("courant", "force_factor"):
        value = getattr(t, name)
        need(0.0 < value <= 1.0, f"time.{name} = {value!r} must be in (0, 1]")
    need(t.dt_max > 0.0, f"time.dt_max = {t.dt_max!r} must be > 0")
    need(t.block_size >= 1, f"time.block_size = {t.block_size!r} must be >= 1")
    need(0.0 < t.dt_min < 1.0, f"time.dt_min = {t.dt_min!r} must be in (0, 1)")
    need(t.max_steps >= 1, f"time.max_steps = {t.max_steps!r} must be >= 1")
    need(t.max_wall_time > 0.0, f"time.max_wall_time = {t.max_wall_time!r} must be > 0 (inf: no limit)")
    need(s.scheme in names.SCHEMES, f"sph.scheme = {s.scheme!r} is not one of {names.SCHEMES.listing()}")
    _validate_smoothing(s.h_factor, p.n)
    for name in ("alpha", "beta", "eta", "conductivity", "xsph"):
        value = getattr(s, name)
        need(value >= 0.0 and math.isfinite(value), f"sph.{name} = {value!r} must be >= 0")
    need(s.axis_factor > 0.0, f"sph.axis_factor = {s.axis_factor!r} must be > 0")
    need(0.0 < s.switch_floor <= 1.0, f"sph.switch_floor = {s.switch_floor!r} must be in (0, 1] (1: no switch)")
    need(s.switch_decay > 0.0 and math.isfinite(s.switch_decay),
         f"sph.switch_decay = {s.switch_decay!r} must be > 0 and finite")
    need(config.engine.threads >= 0, f"engine.threads = {config.engine.threads!r} must be >= 0 (0: automatic)")
    if config.engine.threads > 1:
        import numba  # only here: listing and showing configs need no compiler

        most = numba.config.NUMBA_NUM_THREADS
        need(config.engine.threads <= most, f"engine.threads = {config.engine.threads!r}: at most {most} here "
                                            "(numba's NUMBA_NUM_THREADS)")
    name = config.output.name
    need(name == "" or (name not in (".", "..") and not set(name) & set("/\\\0")),
         f"output.name = {name!r} must be a plain file name (no directory, no '/')")
    need(config.engine.parallel_from >= 1, f"engine.parallel_from = {config.engine.parallel_from!r} must be >= 1")
    _validate_regions(config)
    # boundaries
    need(b.right != "centre", "boundaries.right = 'centre': the centre can only be the left end")
    if b.left == "centre":
        need(g.nu > 0, "boundaries.left = 'centre' needs geometry.nu = 1 or 2 (use 'wall' for a planar symmetry plane)")
        need(g.r_min == 0.0, f"boundaries.left = 'centre' needs geometry.r_min = 0, not {g.r_min!r}")
    elif g.nu > 0 and g.r_min == 0.0:
        raise ConfigError(f"boundaries.left = {b.left!r} at r = 0 for nu = {g.nu}: the left end is the symmetry centre, use 'centre'")
    need((b.left == "periodic") == (b.right == "periodic"), "boundaries: 'periodic' must be set on both ends")
    need(b.left != "periodic" or g.nu == 0, f"boundaries: 'periodic' is planar only, not nu = {g.nu}")


def _validate_smoothing(h_factor: float, n: int) -> None:
    """h = h_factor x the particle spacing must let the kernel (support 2h) see neighbours, and not the whole domain."""
    if not math.isfinite(h_factor):
        raise ConfigError(f"sph.h_factor = {h_factor!r} must be finite")
    widest = 0.5 * n  # the kernel's support 2h as wide as the domain at the mean spacing
    if h_factor < H_FACTOR_LEAST:
        raise ConfigError(f"sph.h_factor = {h_factor!r}: the kernel (support 2h) would reach no neighbour at the "
                          f"particle spacing; use {H_FACTOR_LEAST} to {widest:g}")
    if h_factor >= widest:
        raise ConfigError(f"sph.h_factor = {h_factor!r}: the kernel (support 2h) would be wider than the domain "
                          f"with particles.n = {n}; use {H_FACTOR_LEAST} to {widest:g}")


def _validate_regions(config: Config) -> None:
    regions = config.initial.regions
    g = config.geometry
    if not regions:
        raise ConfigError("initial.regions is empty: give at least one region")
    previous = g.r_min
    for k, region in enumerate(regions):
        where = f"initial.regions[{k}]"
        if not isinstance(region, dict):
            raise ConfigError(f"{where} = {region!r} must be a table")
        unknown = sorted(set(region) - set(REGION_KEYS))
        if unknown:
            raise ConfigError(f"{where}: unknown key(s) {', '.join(unknown)}; known: {', '.join(REGION_KEYS)}")
        for key, value in region.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ConfigError(f"{where}.{key} = {value!r} must be a finite number")
        for key in ("r_max", "density"):
            if key not in region:
                raise ConfigError(f"{where} needs {key}")
        if region["r_max"] <= previous:
            raise ConfigError(f"{where}.r_max = {region['r_max']!r} must exceed the previous bound {previous!r}")
        previous = region["r_max"]
        if region["density"] <= 0.0:
            raise ConfigError(f"{where}.density = {region['density']!r} must be > 0")
        has_p = "pressure" in region
        has_e = "specific_internal_energy" in region
        if config.eos.kind != "isothermal":
            if has_p == has_e:
                raise ConfigError(f"{where} needs exactly one of pressure and specific_internal_energy")
            if has_p and region["pressure"] < 0.0:
                raise ConfigError(f"{where}.pressure = {region['pressure']!r} must be >= 0")
            if has_e and region["specific_internal_energy"] < 0.0:
                raise ConfigError(f"{where}.specific_internal_energy = {region['specific_internal_energy']!r} must be >= 0")
    if abs(previous - g.r_max) > 1e-12 * max(1.0, abs(g.r_max)):
        raise ConfigError(f"initial.regions end at r = {previous!r}, but geometry.r_max = {g.r_max!r}: they must cover the domain")


# -- TOML output -----------------------------------------------------------------


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {value!r} to TOML")


def to_toml(config: Config, *, comments: bool = True, param_docs: dict[str, str] | None = None) -> str:
    """The configuration as TOML; with ``comments``, every key carries its one-line doc, and each field of
    the scheme says whether it has the scheme's value."""
    lines = []
    scheme = config.sph.scheme
    if comments:
        names.SCHEMES.code(scheme)  # an unknown name raises ValueError here
    if comments and config.problem.description:
        lines.append(f"# {config.problem.name}: {config.problem.description}")
        lines.append("")
    for section_field in dataclasses.fields(Config):
        section = getattr(config, section_field.name)
        lines.append(f"[{section_field.name}]")
        for f in dataclasses.fields(section):
            if f.name == "params":
                for key, value in section.params.items():
                    doc = (param_docs or {}).get(key, "problem parameter")
                    lines.append(_line(key, value, doc, comments))
                continue
            value = getattr(section, f.name)
            if f.name == "regions":
                lines.append(f"{f.name} = [" + ("  # " + f.metadata["doc"] if comments else ""))
                for region in value:
                    lines.append(f"    {_toml_value(region)},")
                lines.append("]")
                continue
            doc = f.metadata["doc"]
            dotted = f"{section_field.name}.{f.name}"
            if comments and dotted in SCHEME_FIELDS:
                by_scheme = schemes.VALUES[scheme][dotted]
                tag = f'from scheme "{scheme}"' if value == by_scheme else f'overrides scheme "{scheme}": {_toml_value(by_scheme)}'
                doc = f"[{tag}] {doc}"
            lines.append(_line(f.name, value, doc, comments))
        lines.append("")
    return "\n".join(lines)


def _line(key, value, doc, comments) -> str:
    text = f"{key} = {_toml_value(value)}"
    return f"{text:<40} # {doc}" if comments else text


def from_toml_text(text: str, base: Config | None = None, source: str = "config") -> Config:
    """Parse TOML text onto ``base`` (default: the schema defaults)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(f"{source} is not valid TOML: {err}") from None
    return update_from_dict(base or Config(), data, source)
