"""Reproduce Zubov & Lebedev: every figure, the convergence table, and a report.

:func:`build_report` runs each of the paper's problems with sph1d's defaults
(``scale`` < 1 shrinks every particle count, for a quick look or a test),
draws the paper's kind of figure, and writes ``report.md`` and ``report.html``
with, for each problem, the paper's statement and number beside the measured
one and the command that reproduces it.  The runs of each problem go side by
side to one study executor (:mod:`sph1d.verify.executor`).
"""

from __future__ import annotations

import html
import time
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from sph1d.config import Config, apply_overrides
from sph1d.problems import load_config
from sph1d.verify.executor import make_executor
from sph1d.verify.studies import convergence_study, warm_up, write_convergence_csv


@dataclass
class Section:
    """One problem of the report: its rows (what, paper, sph1d), figures and command."""

    title: str
    command: str
    rows: list[tuple[str, str, str]] = field(default_factory=list)
    figures: list[str] = field(default_factory=list)
    notes: str = ""
    seconds: float = 0.0


def _scaled(config: Config, scale: float, n: int | None = None, floor: int = 20) -> Config:
    n = n or config.particles.n
    return apply_overrides(config, [f"particles.n={max(floor, int(round(n * scale)))}"])


def run_result(config: Config):
    """One run of the report (in a worker): its :class:`~sph1d.engine.simulation.RunResult`."""
    from sph1d.engine.simulation import Simulation

    return Simulation(config).run()


def _figure(outdir: Path, name: str, states, references, fields=None, xlabel="r") -> str:
    from sph1d.plotting import profile_figure

    profile_figure(states, references, fields=fields, xlabel=xlabel).savefig(outdir / name)
    return name


def blast_section(outdir: Path, scale: float, grid_schemes: tuple[str, ...], overrides=(), levels=None,
                  executor=None, stages=None) -> Section:
    from sph1d.plotting import error_figure
    from sph1d.problems import blast

    section = Section("Woodward–Colella blast waves (Fig. 1, 2 and the table)", "sph1d converge blast --grid-schemes")
    config = load_config("blast", overrides=list(overrides))
    n0, paper_levels = blast.CONVERGENCE
    levels = levels or paper_levels
    n0 = max(20, int(round(n0 * scale)))
    study = convergence_study(config, n0=n0, levels=levels, against="reference", grid_schemes=grid_schemes,
                              executor=executor, stages=stages)
    write_convergence_csv(outdir / "convergence.csv", study)
    coarse, fine = study.runs[0], study.runs[-1]
    profile = study.profile
    section.figures.append(_figure(outdir, "fig1_blast.png",
                                   [(coarse.final, f"SPH, N = {coarse.n}"), (fine.final, f"SPH, N = {fine.n}")],
                                   [(profile, study.reference_label)], xlabel="x"))
    fig = error_figure(study.spacing, {"SPH": study.l1, **study.grid_errors},
                       title="Woodward–Colella: L1(ρ) against the reference")
    fig.savefig(outdir / "fig2_error_vs_h.png")
    section.figures.append("fig2_error_vs_h.png")
    for k, order in enumerate(study.orders):
        paper = f"{blast.PAPER_ORDERS[k]:.2f}" if k < len(blast.PAPER_ORDERS) and scale == 1.0 else "—"
        section.rows.append((f"α_{k + 1} (N = {study.n[k]} → {study.n[k + 1]})", paper, f"{order:.2f}"))
    for run, error in zip(study.runs, study.l1):
        section.rows.append((f"L1(ρ), N = {run.n}", "—", f"{error:.3e} ({run.steps} steps, {run.wall_time:.1f} s, "
                                                           f"energy {run.energy_imbalance:+.1e})"))
    for scheme, values in study.grid_errors.items():
        section.rows.append((f"L1(ρ), {scheme}, {study.n[0]}…{study.n[-1]} cells", "Fig. 2",
                             ", ".join(f"{v:.2e}" for v in values)))
    section.notes = (f"Reference: the {study.reference_label}. The paper compares with the Lagrangian code VOLNA; "
                     "its Fig. 2 copies the Eulerian schemes' errors from a review, here they are measured.")
    return section


def profile_section(title, problem, outdir, scale, *, nu=None, sizes=None, times=None, fields=None,
                    statements=(), figure="", floor=20, overrides=(), executor=None) -> Section:
    """Runs of one problem at several sizes (or snapshots at several times) against its solution."""
    from sph1d.engine.simulation import Simulation

    base = load_config(problem, nu=nu, overrides=list(overrides))
    command = f"sph1d run {problem}" + (f" --nu {nu}" if nu is not None else "")
    section = Section(title, command)
    states, references = [], []
    results = []
    configs = [_scaled(base, scale, n, floor) for n in sizes or [base.particles.n]]
    if executor is None:
        runs = [run_result(config) for config in configs]
    else:  # side by side, each run takes one thread (unless told otherwise)
        shared = executor.workers > 1 and len(configs) > 1
        side_by_side = [apply_overrides(c, ["engine.threads=1"]) if shared and c.engine.threads == 0 else c for c in configs]
        runs = executor.map(run_result, side_by_side[::-1], label=problem)[::-1]  # the longest first
    for n, config, result in zip(sizes or [base.particles.n], configs, runs):
        simulation = Simulation(config)
        results.append((config, simulation, result))
        wanted = times or [config.time.t_end]
        for t in wanted:
            state = result.at(t)
            label = f"SPH, N = {config.particles.n}" + (f", t = {t:g}" if len(wanted) > 1 else "")
            states.append((state, label))
            compared = simulation.compare(state)
            if compared is not None and (n == (sizes or [base.particles.n])[-1]):
                comparison, profile, error = compared
                references.append((profile, comparison.label + (f", t = {t:g}" if len(wanted) > 1 else "")))
                section.rows.append((f"L1(ρ), N = {config.particles.n}, t = {t:g}", "—", f"{error:.3e}"))
        energy = f", energy {result.balance.energy_imbalance:+.2e}" if result.energy_uses else ""
        section.rows.append((f"run, N = {config.particles.n}", "—", f"{result.steps} steps, {result.wall_time:.1f} s{energy}"))
    for statement in statements:
        section.rows.append(statement(results))
    section.figures.append(_figure(outdir, figure, states, references, fields=fields))
    return section


def _shock_position(state, threshold):
    """Outermost position where the density exceeds ``threshold`` (a shock's foot)."""
    above = np.flatnonzero(state.rho > threshold)
    return float(state.r[above[-1]]) if above.size else float("nan")


SECTIONS = 6  # the sections of the report, as build_report makes them


def build_report(outdir: str | Path, *, scale: float = 1.0, grid_schemes=("godunov", "muscl", "ppm", "lagrange2"),
                 overrides: dict[str, list[str]] | None = None, levels: int | None = None, sedov_floor: int = 2000,
                 scheduler: str | None = None, workers: int | None = None, progress: bool = True, stages=None):
    """Run everything and write the report; returns (sections, seconds).

    ``overrides`` maps a problem name to config overrides (for a quick or a
    different study); ``levels`` shortens the convergence study; the point
    explosion keeps at least ``sedov_floor`` particles (10 in the hot ball
    for the paper's set-up: fewer do not resolve the explosion).  The runs go
    to the executor of ``scheduler`` and ``workers``
    (:func:`~sph1d.verify.executor.make_executor`; ``progress``: its bar).
    ``stages(stage, done, total)`` is called as each section begins and
    ends and as each part of the convergence study ends (``done`` counts sections).
    """
    overrides = overrides or {}
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    warm = partial(warm_up, load_config("blast", overrides=list(overrides.get("blast", ()))))
    with make_executor(scheduler, workers, warm=warm, progress=progress) as executor:
        return _build_report(outdir, scale, grid_schemes, overrides, levels, sedov_floor, executor, stages)


def _build_report(outdir, scale, grid_schemes, overrides, levels, sedov_floor, executor, stages):
    started = time.perf_counter()
    sections = []

    def timed(make):
        if stages is not None:
            stages(f"section {len(sections) + 1} of {SECTIONS}, under way", len(sections), SECTIONS)
        t0 = time.perf_counter()
        section = make()
        section.seconds = time.perf_counter() - t0
        sections.append(section)
        if stages is not None:
            stages(section.title, len(sections), SECTIONS)

    def study_part(stage, done, total):
        if stages is not None:
            stages(f"{stage} (convergence study, {done} of {total} parts)", len(sections), SECTIONS)

    timed(lambda: blast_section(outdir, scale, tuple(grid_schemes), overrides.get("blast", ()), levels, executor,
                                study_part))
    timed(lambda: profile_section("Spherical Riemann problem (Fig. 3)", "sod", outdir, scale, nu=2,
                                  figure="fig3_sod_spherical.png", overrides=overrides.get("sod", ()), executor=executor))

    def sedov_energy(results):
        result = results[-1][2]
        return ("total-energy imbalance", "1.6 %", f"{100 * result.balance.energy_imbalance:+.2g} %")

    def sedov_shock(results):
        config, simulation, result = results[-1]
        exact = simulation.compare(result.final)[1].jumps.get("shock", float("nan"))
        return ("shock radius at t = 0.5", "“with sufficient accuracy”",
                f"{_shock_position(result.final, 1.5):.3f} (exact {exact:.3f})")

    timed(lambda: profile_section("Point explosion (Fig. 4)", "sedov", outdir, scale, statements=(sedov_energy, sedov_shock),
                                  figure="fig4_sedov.png", floor=sedov_floor, overrides=overrides.get("sedov", ()),
                                  executor=executor))

    def noh_shock(results):
        cells = []
        for config, simulation, result in results:
            cells.append(f"N = {config.particles.n}: shock {_shock_position(result.final, 32.0):.3f}, "
                         f"ρ behind {np.median(result.final.rho[(result.final.r > 0.05) & (result.final.r < 0.15)]):.1f}")
        return ("shock at r = 0.2, ρ = 64 behind it", "converges with N", "; ".join(cells))

    timed(lambda: profile_section("Noh's problem (Fig. 5)", "noh", outdir, scale, sizes=[500, 2500],
                                  fields=("velocity", "density"), statements=(noh_shock,), figure="fig5_noh.png",
                                  overrides=overrides.get("noh", ()), executor=executor))

    def guderley_times(results):
        config, simulation, result = results[-1]
        from sph1d.problems import guderley

        solver = guderley.exact_solution(config, simulation.initial)
        return ("focusing; reflected shock at the piston", "0.5958; 0.7895",
                f"{solver.info(0.0)['t_focus']:.4f}; {solver.reflected_shock_arrival(config.geometry.r_max):.4f} "
                "(exact solution; no time scale gives both printed values, see docs/exact_guderley.md)")

    timed(lambda: profile_section("Adiabatic converging shock (Fig. 6, 7)", "guderley", outdir, scale,
                                  times=[0.5, 0.7], fields=("velocity", "density"), statements=(guderley_times,),
                                  figure="fig6_7_guderley.png", overrides=overrides.get("guderley", ()), executor=executor))
    timed(lambda: profile_section("Homothermal converging shock (Fig. 8)", "homothermal", outdir, scale,
                                  times=[-0.1, -0.02, -0.0008], fields=("velocity", "density"),
                                  figure="fig8_homothermal.png", overrides=overrides.get("homothermal", ()), executor=executor))
    total = time.perf_counter() - started
    write_markdown(outdir / "report.md", sections, total, scale)
    write_html(outdir / "report.html", sections, total, scale)
    return sections, total


def write_markdown(path: Path, sections, total: float, scale: float) -> None:
    lines = ["# Zubov & Lebedev, reproduced by sph1d", "",
             f"Every number below was measured by `sph1d paper` (scale {scale:g}) in {total:.0f} s.", ""]
    for s in sections:
        lines += [f"## {s.title}", "", f"Reproduce: `{s.command}` ({s.seconds:.0f} s here)", "",
                  "| quantity | paper | sph1d |", "|---|---|---|"]
        lines += [f"| {a} | {b} | {c} |" for a, b, c in s.rows]
        lines.append("")
        if s.notes:
            lines += [s.notes, ""]
        lines += [f"![{name}]({name})" for name in s.figures]
        lines.append("")
    path.write_text("\n".join(lines))


def write_html(path: Path, sections, total: float, scale: float) -> None:
    e = html.escape
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>sph1d: Zubov & Lebedev reproduced</title>",
             "<style>body{font-family:serif;max-width:60em;margin:auto}table{border-collapse:collapse}"
             "td,th{border:1px solid #999;padding:2px 8px}img{max-width:100%}</style></head><body>",
             "<h1>Zubov &amp; Lebedev, reproduced by sph1d</h1>",
             f"<p>Every number below was measured by <code>sph1d paper</code> (scale {scale:g}) in {total:.0f} s.</p>"]
    for s in sections:
        parts.append(f"<h2>{e(s.title)}</h2><p>Reproduce: <code>{e(s.command)}</code> ({s.seconds:.0f} s here)</p>")
        parts.append("<table><tr><th>quantity</th><th>paper</th><th>sph1d</th></tr>")
        parts += [f"<tr><td>{e(a)}</td><td>{e(b)}</td><td>{e(c)}</td></tr>" for a, b, c in s.rows]
        parts.append("</table>")
        if s.notes:
            parts.append(f"<p>{e(s.notes)}</p>")
        parts += [f"<p><img src='{e(name)}' alt='{e(name)}'></p>" for name in s.figures]
    parts.append("</body></html>")
    path.write_text("\n".join(parts))
