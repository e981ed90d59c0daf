"""The built-in problems, one module each, in one registry.

Contract of a problem module:

1. ``NAME`` (registry key), ``DESCRIPTION`` (one line), ``GEOMETRIES``
   (the nu it supports) and ``PARAMETERS``: a dict name -> Parameter of its
   own ``[problem]`` keys (may be empty);
2. ``default_config(nu) -> Config``: the complete default configuration for
   geometry nu, every region, boundary and numerical choice explicit;
3. ``exact_solution(config, initial) -> ExactSolver | None``: the exact
   solution to compare with (``initial`` is the initial ParticleState, e.g.
   for the blast energy actually deposited), or None;
4. optional hooks for prescribed functions of time that a TOML file cannot
   hold: ``piston(config, side) -> (velocity, position)`` callables of t
   (used where the config says ``boundaries.<side>_velocity = "problem"``)
   and ``sound_speed(config) -> callable`` (an isothermal gas with c(t));
5. optional ``check(config) -> str | None``: what is wrong with a config
   that the parameters' own checks cannot see (e.g. a parameter whose range
   depends on the geometry), as a message naming the field and value;
6. optional ``EXACT_CLOCK = "absolute"``: the exact solution's time is the
   run's time (default ``"start"``: it counts from ``time.t_start``, the
   moment of the initial state).

A TOML file whose ``problem.name`` is a registered problem starts from that
problem's defaults; ``custom`` starts from the schema defaults.  The name
cannot be changed afterwards (``--set problem.name=sedov`` on ``sod`` would
compare sod's gas with Sedov's solution).  A new end time (``--t-end``)
drops the output times of the problem or file that fall after it, with a
warning; output times given beside it must lie inside the run.
"""

from __future__ import annotations

import logging
from pathlib import Path
from types import ModuleType

from sph1d.config import Config, ConfigError, apply_overrides, read_toml, update_from_dict, validate
from sph1d.problems import blast, custom, guderley, homothermal, noh, sedov, sod

PROBLEMS: dict[str, ModuleType] = {m.NAME: m for m in (sod, blast, sedov, noh, guderley, homothermal, custom)}

log = logging.getLogger(__name__)


def get_problem(name: str) -> ModuleType:
    """The problem module registered under ``name``; unknown names list the known ones."""
    try:
        return PROBLEMS[name]
    except KeyError:
        raise ConfigError(f"unknown problem {name!r}; known problems: {', '.join(PROBLEMS)}") from None


def default_config(name: str, nu: int | None = None) -> Config:
    """The default configuration of a built-in problem (nu: its first geometry if None)."""
    problem = get_problem(name)
    if nu is None:
        nu = problem.GEOMETRIES[0]
    if nu not in problem.GEOMETRIES:
        raise ConfigError(
            f"problem {name!r} does not support nu = {nu!r}; it supports nu = {', '.join(map(str, problem.GEOMETRIES))}"
        )
    return problem.default_config(nu)


def load_config(
    source: str,
    *,
    nu: int | None = None,
    n: int | None = None,
    t_end: float | None = None,
    overrides: list[str] | tuple[str, ...] = (),
) -> Config:
    """Resolve a problem name or a TOML file, then -n, --t-end and key=value overrides, and validate.

    Order: the problem's defaults for geometry ``nu`` (or the file's
    ``geometry.nu``), then the file, then ``n``/``t_end``, then ``overrides``.
    """
    if is_file_name(source):
        config = config_from_data(read_toml(source), source, nu)
    else:
        config = default_config(source, nu)
    extra = list(overrides)
    if n is not None:
        extra.insert(0, f"particles.n={n}")
    if t_end is not None:
        extra.insert(0, f"time.t_end={t_end!r}")
    base = config
    config = apply_overrides(config, extra)
    if config.problem.name != base.problem.name:
        raise ConfigError(f"problem.name = {config.problem.name!r}: the set-up is that of {base.problem.name!r}; run "
                          f"{config.problem.name!r} itself, or a TOML file with [problem] name = {config.problem.name!r}")
    _drop_outputs_outside(config, base)
    check(config)
    return config


def is_file_name(source: str) -> bool:
    """Whether ``source`` names a TOML file rather than a built-in problem."""
    return source.endswith(".toml") or bool(Path(source).suffix) or "/" in source


def config_from_data(data: dict, source: str, nu: int | None = None) -> Config:
    """The configuration of a TOML file's contents (not yet validated): the defaults of its problem
    for geometry ``nu`` (or the file's ``geometry.nu``), then the file."""
    for section in ("problem", "geometry"):
        if not isinstance(data.get(section, {}), dict):
            raise ConfigError(f"{source}: [{section}] must be a table, not {data[section]!r}")
    problem_name = data.get("problem", {}).get("name", "custom")
    if not isinstance(problem_name, str):
        raise ConfigError(f"{source}: problem.name = {problem_name!r}: expected a string")
    file_nu = data.get("geometry", {}).get("nu")
    base = default_config(problem_name, nu if nu is not None else file_nu if isinstance(file_nu, int) else None)
    config = update_from_dict(base, data, source)
    if nu is not None:
        config.geometry.nu = nu
    return config


def _drop_outputs_outside(config: Config, base: Config) -> None:
    """Output times of the problem or file outside a new [t_start, t_end] are dropped, with a warning."""
    t = config.time
    if t.outputs != base.time.outputs or (t.t_start, t.t_end) == (base.time.t_start, base.time.t_end):
        return
    drop_outputs_outside(t)


def drop_outputs_outside(t) -> None:
    """The output times of ``t`` (a config's [time]) outside its [t_start, t_end] dropped, with a warning."""
    dropped = [s for s in t.outputs if not t.t_start <= s <= t.t_end]
    if dropped:
        t.outputs = [s for s in t.outputs if t.t_start <= s <= t.t_end]
        log.warning("time.outputs: dropped %s, outside the run's [t_start, t_end] = [%g, %g]",
                    ", ".join(f"{s:g}" for s in dropped), t.t_start, t.t_end)


def check(config: Config) -> None:
    """Validate the generic fields and the problem's own parameters."""
    problem = get_problem(config.problem.name)
    if config.geometry.nu not in problem.GEOMETRIES:
        raise ConfigError(
            f"problem {problem.NAME!r} does not support nu = {config.geometry.nu}; "
            f"it supports nu = {', '.join(map(str, problem.GEOMETRIES))}"
        )
    declared = problem.PARAMETERS
    unknown = sorted(set(config.problem.params) - set(declared))
    if unknown:
        known = ", ".join(declared) if declared else "none"
        raise ConfigError(f"unknown key(s) problem.{', problem.'.join(unknown)}; {problem.NAME!r} parameters: {known}")
    for key, value in config.problem.params.items():
        verdict = declared[key].check(value) if declared[key].check else None
        if verdict:
            raise ConfigError(f"problem.{key} = {value!r} {verdict}")
    verdict = problem.check(config) if hasattr(problem, "check") else None
    if verdict:
        raise ConfigError(verdict)
    validate(config)


def parameter_docs(name: str) -> dict[str, str]:
    """One-line docs of a problem's own parameters (for annotated TOML)."""
    return {key: p.doc for key, p in get_problem(name).PARAMETERS.items()}
