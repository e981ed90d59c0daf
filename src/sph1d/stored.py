"""A run's stored file: what it holds (``sph1d info``) and its figures (``sph1d plot``).

A run's HDF5 file (:mod:`sph1d.io`) holds the resolved configuration and
every snapshot, so everything here is rebuilt from it alone: the problem's
exact or reference solution at each snapshot's time, the mass and energy
balance between the first and the last snapshot, and the figures.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sph1d.config import ConfigError

HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def is_run_file(path: str | Path) -> bool:
    """Whether ``path`` is an HDF5 file (by its signature, whatever its name)."""
    try:
        with open(path, "rb") as fh:
            return fh.read(len(HDF5_SIGNATURE)) == HDF5_SIGNATURE
    except OSError:
        return False


def refuse_run_file(source: str, *, restart: bool = False) -> None:
    """ConfigError if ``source`` (given where a problem or a TOML file is expected) is a run's HDF5 file."""
    if not is_run_file(source):
        return
    hint = f"`sph1d run --restart {source}` continues it; " if restart else ""
    raise ConfigError(f"{source} is a run's output file (HDF5), not a problem or a TOML file: "
                      f"`sph1d info {source}` describes it, `sph1d plot {source}` draws it; {hint}"
                      f"`sph1d info {source} --config > again.toml` gives its configuration to run again")


def read(path: str | Path):
    """:func:`sph1d.io.read_run`, with a ConfigError naming the file if it is missing or not a run's file."""
    from sph1d.io import read_run

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such file (sph1d run writes OUTDIR/<name>.h5)")
    if not is_run_file(path):
        raise ConfigError(f"{path} is not an HDF5 file; sph1d run writes its snapshots to OUTDIR/<name>.h5")
    try:
        return read_run(path)
    except KeyError as err:
        raise ConfigError(f"{path} is an HDF5 file but not a run of sph1d (no {err} in it)") from None


def balance(run):
    """The mass and energy balance between the first and the last snapshot (a :class:`Balance`).

    The work of moving ends is not stored: with a piston the energy
    imbalance includes it (:func:`describe` says so).
    """
    from sph1d.engine.simulation import Balance

    first, last = run.snapshots[0], run.snapshots[-1]
    return Balance(first.total_mass(), last.total_mass(), first.total_energy(), last.total_energy(), 0.0)


def describe(run, path: str | Path = "") -> str:
    """The text of ``sph1d info``: problem, configuration summary, snapshots, status and balance."""
    from sph1d.model.setup import physical_setup

    c = run.config
    s = c.sph
    setup = physical_setup(c)
    geometry = ("planar", "cylindrical", "spherical")[c.geometry.nu]
    lines = [
        f"{path or 'run'}: {c.name} (problem {c.problem.name}), sph1d {run.code_version}",
        f"  status       {run.status}",
        f"  geometry     nu = {c.geometry.nu} ({geometry}), r in [{c.geometry.r_min:g}, {c.geometry.r_max:g}], "
        f"ends {c.boundaries.left} and {c.boundaries.right}",
        f"  gas          {c.eos.kind}" + (f", gamma = {c.eos.gamma:g}" if setup.eos.uses_energy else ""),
        f"  particles    {c.particles.n} ({c.particles.spacing})",
        f"  scheme       {s.scheme}: {s.formulation}, {s.density} density, {s.viscosity} viscosity "
        f"(alpha {s.alpha:g}, beta {s.beta:g}), {s.kernel} kernel, energy {s.energy}, xsph {s.xsph:g}",
        f"  time         t = {c.time.t_start:g} to {c.time.t_end:g}, {c.time.integrator}, {c.time.stepping} steps, "
        f"courant {c.time.courant:g}",
        f"  snapshots    {len(run.snapshots)}:",
    ]
    steps = run.steps if run.steps else [None] * len(run.snapshots)
    for k, (state, step) in enumerate(zip(run.snapshots, steps)):
        at = f"  step {step}" if step is not None else ""
        lines.append(f"    {k:>4}  t = {state.t:<11g}{at}")
    if len(run.snapshots) > 1:
        b = balance(run)
        span = f"t = {run.snapshots[0].t:g} to {run.snapshots[-1].t:g}"
        lines.append(f"  mass change  {b.mass_change:.3e} ({span})")
        if setup.eos.uses_energy:
            moving = setup.left.moving or setup.right.moving
            note = " (includes the work of the moving ends, which the file does not hold)" if moving else ""
            lines.append(f"  energy       {b.energy_imbalance:+.3e} relative change{note}")
    lines.append(f"  (the whole configuration: sph1d info {path or 'FILE.h5'} --config)")
    return "\n".join(lines)


def solution_profiles(config, initial, times, on_step=None):
    """(label, profiles at ``times``) of what ``config`` is compared with, or ("", []) if nothing.

    ``on_step(t)`` follows a grid reference solver's steps (none when it comes from the cache).
    """
    from sph1d.model.setup import physical_setup
    from sph1d.verify.comparison import comparison_for

    setup = physical_setup(config)
    comparison = comparison_for(config, initial, (setup.left, setup.right), setup.eos)
    if comparison is None:
        return "", []
    if comparison.kind == "reference":
        return comparison.label, comparison.profiles(times, on_step=on_step)
    return comparison.label, comparison.profiles(times)


def pick(run, times=None) -> list:
    """The snapshots nearest to ``times`` (default: every snapshot after the first, as ``sph1d run`` draws)."""
    if not times:
        return run.snapshots[1:] or run.snapshots
    return [min(run.snapshots, key=lambda s: abs(s.t - t)) for t in times]


def run_figure(config, states, profiles, label: str):
    """The figure of a run: its states (several times on one plot) against their profiles."""
    from sph1d.plotting import profile_figure

    several = len(states) > 1
    n = config.particles.n
    drawn = [(s, f"SPH, N = {n}" + (f", t = {s.t:g}" if several else "")) for s in states]
    references = [(p, label + (f", t = {p.t:g}" if several else "")) for p in profiles]
    title = config.name if several else f"{config.name}, t = {states[0].t:g}"
    return profile_figure(drawn, references, title=title, xlabel="x" if config.geometry.nu == 0 else "r")


def plot(run, target: str | Path, *, times=None, reference: bool = True, on_step=None) -> Path:
    """Draw the snapshots nearest to ``times`` against their solution into ``target`` (PNG)."""
    states = pick(run, times)
    label, profiles = "", []
    if reference:
        label, profiles = solution_profiles(run.config, run.snapshots[0], [s.t for s in states], on_step)
    fig = run_figure(run.config, states, profiles, label)
    target = Path(target)
    fig.savefig(target)
    return target


def animate(run, target: str | Path, *, reference: bool = True, on_step=None, fps: float = 5.0) -> Path:
    """An animation of every snapshot against its solution: ``.gif`` (Pillow) or ``.mp4`` (ffmpeg)."""
    from sph1d.plotting import animation

    target = Path(target)
    states = run.snapshots
    if len(states) < 2:
        raise ConfigError(f"the run holds {len(states)} snapshot; an animation needs two or more "
                          "(run with --outputs T1,T2,...)")
    label, profiles = "", []
    if reference:
        label, profiles = solution_profiles(run.config, states[0], [s.t for s in states], on_step)
    xlabel = "x" if run.config.geometry.nu == 0 else "r"
    animation(target, states, profiles, particle_label=f"SPH, N = {run.config.particles.n}", reference_label=label,
              title=run.config.name, xlabel=xlabel, fps=fps)
    return target


def finite_points(solution):
    """(solution without the points where a field is not finite, comment lines naming them).

    The Sedov solution's specific internal energy grows without bound at the
    centre (the density goes to 0 at a finite pressure), so its point r = 0
    has E = inf: a table leaves such points out and says so.
    """
    import dataclasses

    fields = ("position", "density", "velocity", "pressure", "specific_internal_energy")
    values = {name: np.asarray(getattr(solution, name), dtype=float) for name in fields}
    keep = np.logical_and.reduce([np.isfinite(v) for v in values.values()])
    if keep.all():
        return solution, []
    dropped = [f"r = {r:g} ({', '.join(f'{name} = {values[name][i]:g}' for name in fields[1:] if not np.isfinite(values[name][i]))})"
               for i, r in zip(np.flatnonzero(~keep), values["position"][~keep])]
    comments = [f"  omitted (not finite: the solution's limit there is infinite): {'; '.join(dropped)}"]
    return dataclasses.replace(solution, **{name: v[keep] for name, v in values.items()}), comments
