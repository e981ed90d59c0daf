"""Reproduce Zubov & Lebedev: every figure, the convergence table, and a report.

:func:`build_report` runs each of the paper's problems with sph1d's defaults
(``scale`` < 1 shrinks every particle count, for a quick look or a test),
draws the paper's kind of figure with a caption, and writes ``report.md``
and ``report.html`` (:mod:`sph1d.verify.report`): for each problem the
paper's statement or number beside the measured one, a comment where they
differ, the commands that repeat it with the time each took here, and the
version, machine, date and command that made the report.  The paper's
numbers are kept as data in :data:`PAPER`.  The runs of each problem go side
by side to one study executor (:mod:`sph1d.verify.executor`).  Given
``schemes`` (named schemes, :mod:`sph1d.schemes`), every problem runs with
each of them, and each table has a column of sph1d's values per scheme,
each figure one panel per scheme beside the others; a run a scheme cannot
finish is a result there (where and why it stopped, its last state drawn).
"""

from __future__ import annotations

import math
import shlex
import time
from contextlib import nullcontext
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

from sph1d import names
from sph1d.config import Config, ConfigError, apply_overrides
from sph1d.problems import load_config
from sph1d.verify.report import (
    NOT_RESOLVED, Command, Figure, Provenance, Row, Section, number, side_by_side, write_html, write_markdown,
)
from sph1d.verify.analysis import window_mean_error
from sph1d.verify.executor import make_executor
from sph1d.verify.studies import ReferenceAhead, convergence_study, resolutions, warm_up, write_convergence_csv

TITLE = "Zubov & Lebedev, reproduced by sph1d"
GRID_SCHEMES = ("godunov", "muscl", "ppm", "lagrange2")

# What the paper states, with its figure or table (Zubov & Lebedev, the sections of each problem)
PAPER = {
    "orders": (0.97, 0.92, 0.98, 0.96, 0.87),   # the table of practical orders, N = 250 ... 8000
    "order_range": (0.87, 0.98),                 # "approximately 0.87-0.98 on non-smooth solutions"
    "particles_per_cell": (2.0, 4.0),            # SPH needs 2-4 times more particles than Lagrangian cells
    "blast_sizes": (250, 8000),                  # Fig. 1
    "sod_n": 300,                                # Fig. 3
    "sedov_hot_particles": 100,                  # particles in the hot ball r < 0.1
    "sedov_energy_percent": 1.6,                 # the total-energy imbalance
    "noh_sizes": (500, 2500),                    # Fig. 5
    "guderley_times": (0.5958, 0.7895),          # focusing; the reflected shock at the piston
    "homothermal_times": (-0.4, 0.0),            # start; focusing
}
# LLNL Spheral's spherical Noh regression test (100 shells on [0, 1], gamma 5/3, t = 0.6): the mean of
# |rho - rho_exact| over 0.05 <= r <= 0.35, weighted by the spacing, is 2.69 there (not in the paper)
SPHERAL_NOH = {"n": 100, "window": (0.05, 0.35), "value": 2.69}
ORDER_TOLERANCE = 0.05  # a measured order further than this from the paper's is commented
NEAR_ONE = 0.75  # practical orders from here up are "nearly one rate" (first order at discontinuities)
SEDOV_SHOCK_FOOT = 1.5  # density that marks the foot of the point explosion's shock (1 ahead, 6 behind)
NOH_SHOCK_FOOT = 32.0   # ... of Noh's shock (16 ahead, 64 behind)
GUDERLEY_SHOCK_FOOT = 2.5  # ... of Guderley's converging shock (1 ahead, 4 behind)


def _scaled(config: Config, scale: float, n: int | None = None, floor: int = 20) -> Config:
    n = n or config.particles.n
    return apply_overrides(config, [f"particles.n={max(floor, int(round(n * scale)))}"])


def run_result(config: Config):
    """One run of the report (in a worker): its :class:`~sph1d.engine.simulation.RunResult`."""
    from sph1d.engine.simulation import Simulation

    return Simulation(config).run()


@dataclass
class StoppedRun:
    """A run of the report that went bad (a scheme that cannot finish the problem): why, where, its last state."""

    message: str
    t: float
    step: int
    last_state: object

    def said(self) -> str:
        """The cell of the run: that it stopped, where and why (the message says where if it can)."""
        if "t = " in self.message:
            return f"stopped: {self.message}"
        return f"stopped at t = {self.t:.4g}, step {self.step}: {self.message}"


def run_or_stop(config: Config):
    """:func:`run_result`, or the :class:`StoppedRun` of a run that went bad (a stop by a signal still raises)."""
    from sph1d.engine.simulation import RunInterrupted, SimulationError

    try:
        return run_result(config)
    except RunInterrupted:
        raise
    except SimulationError as err:
        return StoppedRun(str(err), err.t, err.step, err.last_state)


def scheme_names(schemes) -> tuple[str, ...]:
    """The named schemes of a side-by-side report, checked: known (``sph1d list --schemes``) and each once."""
    chosen = tuple(schemes)
    for name in chosen:
        if name not in names.SCHEMES:
            raise ConfigError(f"--schemes {name!r}: no such scheme; the schemes are {', '.join(names.SCHEMES)}")
    if len(set(chosen)) != len(chosen) or not chosen:
        raise ConfigError(f"--schemes {' '.join(chosen) or '(none)'}: name each scheme once, at least one")
    return chosen


def scheme_overrides(problem: str, scheme: str | None, given=()) -> list[str]:
    """The overrides of ``problem`` run with the named ``scheme`` (None: as given): sph.scheme first, so the
    given ones win, and the global steps where the problem's block steps cannot take the scheme's
    integrator (the paper's Euler step)."""
    if scheme is None:
        return list(given)
    words = [f"sph.scheme={scheme}", *given]
    config = load_config(problem, overrides=words)
    if config.time.stepping == "block" and config.time.integrator != "leapfrog":
        words.insert(1, "time.stepping=global")
    return words


def _tagged(name: str, caption: str, tag: str | None) -> tuple[str, str]:
    """The file and caption of a figure of the scheme ``tag`` (None: the report's one scheme)."""
    if tag is None:
        return name, caption
    stem, dot, suffix = name.rpartition(".")
    return f"{stem}_{tag}{dot}{suffix}", f"{caption} Scheme {tag}."


def _command(words: list[str], overrides=()) -> str:
    return shlex.join(words + [w for o in overrides for w in ("--set", o)])


def _figure(outdir: Path, name: str, caption: str, states, references, fields=None, xlabel="r") -> Figure:
    from sph1d.plotting import profile_figure

    profile_figure(states, references, fields=fields, xlabel=xlabel).savefig(outdir / name)
    return Figure(name, caption)


def _scale_note(scale: float) -> str:
    return (f"Scale {scale:g}: every particle count is {scale:g} of the paper's, so these numbers are not the paper's "
            "and the comments compare only what does not depend on the size." if scale < 1.0 else "")


def _particles_per_cell(n: list[int], sph: list[float], grid: list[float]) -> list[float]:
    """For each SPH error, N_SPH / N_cells of the grid scheme with the same error (log-log interpolation in the
    grid's measured range; NaN outside it)."""
    log_n, log_e = np.log(np.asarray(n, float)), np.log(np.asarray(grid, float))
    order = np.argsort(log_e)
    ratios = []
    for k, error in enumerate(sph):
        if not log_e.min() <= math.log(error) <= log_e.max():
            ratios.append(float("nan"))
            continue
        cells = math.exp(float(np.interp(math.log(error), log_e[order], log_n[order])))
        ratios.append(n[k] / cells)
    return ratios


def blast_study(scale: float, overrides=(), levels=None) -> tuple[Config, int, int]:
    """The configuration, N0 and levels of the blast waves' convergence study (the paper's, scaled)."""
    from sph1d.problems import blast

    n0, paper_levels = blast.CONVERGENCE
    return load_config("blast", overrides=list(overrides)), max(20, int(round(n0 * scale))), levels or paper_levels


class _Known:
    """A study's reference already computed (by the study of the scheme before): what
    :class:`~sph1d.verify.studies.ReferenceAhead` gives, at once."""

    def __init__(self, label, profile):
        self._answer = (label, profile)

    def result(self):
        return self._answer

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def blast_section(outdir: Path, scale: float, grid_schemes: tuple[str, ...], overrides=(), levels=None,
                  executor=None, stages=None, reference: ReferenceAhead | None = None, schemes=(None,)) -> Section:
    """The convergence study of the blast waves with each of ``schemes`` (None: as configured), the grid
    schemes measured once, against one reference: Fig. 1 for each scheme, Fig. 2 with all of them."""
    from sph1d.engine.simulation import RunInterrupted, SimulationError
    from sph1d.plotting import error_figure

    parts, studies = [], []
    grid_errors = {}
    for scheme in schemes:
        words = scheme_overrides("blast", scheme, overrides)
        config, n0, levels_run = blast_study(scale, words, levels)
        t0 = time.perf_counter()
        try:
            study = convergence_study(config, n0=n0, levels=levels_run, against="reference",
                                      grid_schemes=grid_schemes if not studies else (), executor=executor,
                                      stages=stages, reference=reference)
        except RunInterrupted:
            raise
        except SimulationError as err:
            if scheme is None:
                raise
            part = Section("", "blast")
            part.rows.append(Row("convergence study", "—", f"stopped: {err}"))
            parts.append(part)
            continue
        if not studies:
            grid_errors = study.grid_errors
        study.grid_errors = grid_errors
        reference = _Known(study.reference_label, study.profile)
        studies.append((scheme, config, study))
        csv_name, _ = _tagged("convergence.csv", "", scheme)
        write_convergence_csv(outdir / csv_name, study)
        words_run = ["sph1d", "converge", "blast", "--n0", str(n0), "--levels", str(levels_run)]
        words_run += ["--grid-schemes", *grid_schemes] if grid_schemes and len(studies) == 1 else []
        part = _blast_rows(outdir, study, config, scheme)
        part.commands.append(Command(_command(words_run, words), time.perf_counter() - t0))
        parts.append(part)
    section = parts[0] if tuple(schemes) == (None,) else side_by_side(parts, list(schemes))
    section.title = "Woodward–Colella blast waves (Fig. 1, 2 and the table of orders)"
    if studies:
        _, config, study = studies[0]
        t = config.time.t_end
        errors = {"SPH" if scheme is None else f"SPH, {scheme}": s.l1 for scheme, _, s in studies}
        error_figure(study.spacing, {**errors, **grid_errors}, title="Woodward–Colella: L1(ρ) against the reference",
                     h_factor=config.sph.h_factor).savefig(outdir / "fig2_error_vs_h.png")
        section.figures.append(Figure(
            "fig2_error_vs_h.png",
            f"Fig. 2. L1 error of the density at t = {t:g} against the particle spacing 1/N, SPH"
            f"{'' if len(studies) == 1 else ' with each scheme'} and the grid schemes "
            f"({', '.join(grid_errors) or 'none'}) at the same N, all against the {study.reference_label}. "
            "The paper's Fig. 2 takes the Eulerian schemes' errors from a review; here each is measured."))
    if scale < 1.0:
        section.notes.append(_scale_note(scale))
    return section


def _blast_rows(outdir: Path, study, config: Config, scheme: str | None) -> Section:
    """The blast waves' rows, notes and Fig. 1 of one study (the scheme ``scheme``)."""
    section = Section("", "blast")
    coarse, fine = study.runs[0], study.runs[-1]
    paper_n = [PAPER["blast_sizes"][0] * 2 ** k for k in range(len(PAPER["orders"]) + 1)]
    t = config.time.t_end
    name, caption = _tagged(
        "fig1_blast.png",
        f"Fig. 1. Woodward–Colella blast waves at t = {t:g}: velocity, density, pressure and specific internal "
        f"energy; SPH with N = {coarse.n} and N = {fine.n} particles against the {study.reference_label}. "
        f"The paper: N = {PAPER['blast_sizes'][0]} and {PAPER['blast_sizes'][1]} against the Lagrangian code VOLNA.",
        scheme)
    section.figures.append(_figure(outdir, name, caption, [(coarse.final, f"SPH, N = {coarse.n}"),
                                                           (fine.final, f"SPH, N = {fine.n}")],
                                   [(study.profile, study.reference_label)], xlabel="x"))
    at_paper_sizes = study.n == paper_n[:len(study.n)]
    for k, order in enumerate(study.orders):
        quantity = f"α_{k + 1} (N = {study.n[k]} → {study.n[k + 1]})"
        if k >= len(PAPER["orders"]):
            section.rows.append(Row(quantity, "—", f"{order:.2f}"))
            continue
        paper = PAPER["orders"][k]
        paper_cell = f"{paper:.2f}" + ("" if at_paper_sizes else f" (N = {paper_n[k]} → {paper_n[k + 1]})")
        if not at_paper_sizes:
            comment = "other resolutions than the paper's: not comparable"
        elif abs(order - paper) > ORDER_TOLERANCE:
            comment = f"{order - paper:+.2f} against the paper: see the note below the table"
        else:
            comment = ""
        section.rows.append(Row(quantity, paper_cell, f"{order:.2f}", comment))
    low, high = PAPER["order_range"]
    measured = f"{min(study.orders):.2f}–{max(study.orders):.2f}"
    inside = low - ORDER_TOLERANCE <= min(study.orders) and max(study.orders) <= high + ORDER_TOLERANCE
    section.rows.append(Row("range of the practical orders", f"{low:.2f}–{high:.2f}", measured,
                            "other resolutions than the paper's" if not at_paper_sizes else
                            "" if inside else "outside the paper's range: see the note below the table"))
    for run, error in zip(study.runs, study.l1):
        section.rows.append(Row(f"L1(ρ), SPH, N = {run.n}", "Fig. 2 (a curve, no numbers)",
                                f"{error:.3e} ({run.steps} steps, {run.wall_time:.1f} s, energy {run.energy_imbalance:+.1e})"))
    for grid, values in study.grid_errors.items():
        section.rows.append(Row(f"L1(ρ), {grid}, {study.n[0]}…{study.n[-1]} cells", "Fig. 2",
                                ", ".join(f"{v:.2e}" for v in values)))
    eulerian = [s for s in study.grid_errors if not s.startswith("lagrange")]
    if eulerian:
        beaten = [s for s in eulerian if all(e_sph < e for e_sph, e in zip(study.l1, study.grid_errors[s]))]
        section.rows.append(Row("SPH against the Eulerian schemes", "not less accurate than most (Fig. 2)",
                                f"below {', '.join(beaten) or 'none'} at every N, of {', '.join(eulerian)}",
                                "" if 2 * len(beaten) > len(eulerian) else "below fewer than half of them"))
    if "lagrange2" in study.grid_errors:
        ratios = _particles_per_cell(study.n, study.l1, study.grid_errors["lagrange2"])
        finite = [r for r in ratios if math.isfinite(r)]
        low, high = PAPER["particles_per_cell"]
        if finite:
            cell = f"{min(finite):.1f}–{max(finite):.1f} (at {len(finite)} of {len(ratios)} N)"
            if not at_paper_sizes:
                comment = "other resolutions than the paper's"
            elif max(finite) > high:
                comment = "more than the paper's: this second-order Lagrangian grid scheme is more accurate than VOLNA was"
            elif min(finite) < low:
                comment = "fewer than the paper's"
            else:
                comment = ""
        else:
            cell, comment = NOT_RESOLVED, "the SPH errors lie outside the range of the grid scheme's"
        section.rows.append(Row("particles per Lagrangian cell for the same L1(ρ) (lagrange2)", f"{low:g}–{high:g}",
                                cell, comment))
    section.notes.append(
        f"Reference: the {study.reference_label}; the paper measures against VOLNA, a Lagrangian code of high order "
        "that sph1d does not have, and does not print its errors, so its absolute level cannot be compared.")
    if min(study.orders) >= NEAR_ONE:
        section.notes.append(
            "Where the orders differ: sph1d's errors fall at nearly one rate from the coarsest to the finest N, an order "
            "just below one, which is what a method of first order at discontinuities gives (the second-order Lagrangian "
            "grid scheme measures about one against the same reference); a stronger viscosity brings the orders nearer "
            "the paper's at larger errors (docs/reproduction.md, \"What still differs in the figures\").")
    else:
        why = (" docs/reproduction.md (\"The paper's scheme on the blast waves\") measures why: its first-order time "
               "step and its continuity density." if scheme == "paper" else "")
        section.notes.append(
            f"Where the orders differ: these errors fall far more slowly than at one rate (orders "
            f"{min(study.orders):.2f}–{max(study.orders):.2f}), and the energy imbalance is "
            f"{fine.energy_imbalance:+.1e} at N = {fine.n}.{why}")
    return section


class ProfileRuns:
    """The runs of one problem at several sizes (each with every snapshot of its output times), handed to
    ``executor`` when made (side by side, each on one thread unless told otherwise); :meth:`results` gives
    them in the order of the sizes."""

    def __init__(self, problem, scale, executor, *, nu=None, sizes=None, floor=20, overrides=(), scheme=None):
        overrides = scheme_overrides(problem, scheme, overrides)
        base = load_config(problem, nu=nu, overrides=overrides)
        self.problem, self.nu, self.overrides, self.scheme = problem, nu, tuple(overrides), scheme
        self.sizes = sizes or [base.particles.n]
        self.configs = [_scaled(base, scale, n, floor) for n in self.sizes]
        shared = executor.workers > 1 and len(self.configs) > 1
        beside = [apply_overrides(c, ["engine.threads=1"]) if shared and c.engine.threads == 0 else c
                  for c in self.configs]
        # a named scheme's run may go bad: that is a result of the comparison (StoppedRun)
        run = run_result if scheme is None else run_or_stop
        self._batch = executor.submit(run, beside[::-1], label=problem)  # the longest first

    @property
    def ahead(self) -> bool:
        """Whether the runs started when handed over (on workers), not when asked for."""
        return self._batch.started

    def results(self) -> list:
        return self._batch.results()[::-1]


def profile_section(title, anchor, work: ProfileRuns, outdir, scale, *, fields=None, statements=(), figure="",
                    caption="", paper_figure="") -> Section:
    """The runs of ``work`` against their solution: a figure of the profiles, the rows, the commands.

    ``caption(sizes, times)`` gives the figure's caption from the numbers of particles run and the times shown;
    each of ``statements(results)`` gives rows from the runs that finished, (config, simulation, result) each.
    A run that stopped (:class:`StoppedRun`) says where and why, and its last state is drawn against the
    solution at its time.
    """
    from sph1d.engine.simulation import Simulation

    problem, nu, overrides, sizes, configs = work.problem, work.nu, work.overrides, work.sizes, work.configs
    section = Section(title, anchor, ran_ahead=work.ahead)
    states, references, results = [], [], []
    runs = work.results()
    commands = []
    for n, config, result in zip(sizes, configs, runs):
        t0 = time.perf_counter()  # what `sph1d run` does after its steps: the solution at every output time
        simulation = Simulation(config)
        stopped = isinstance(result, StoppedRun)
        if not stopped:
            results.append((config, simulation, result))
        if stopped:  # its last good state, if the error kept one
            shown = [result.last_state] if result.last_state is not None else []
        else:
            shown = result.snapshots[1:]
        solved, cached = _solutions(simulation, [state.t for state in shown])
        for state, profile in zip(shown, solved or [None] * len(shown)):
            label = f"SPH, N = {config.particles.n}" + (f", t = {state.t:g}" if len(shown) > 1 else "")
            label += f", stopped at t = {state.t:.4g}" if stopped else ""
            states.append((state, label))
            compared = simulation.compare(state, profile) if profile is not None else None
            if compared is not None and (n == sizes[-1] or stopped):
                comparison, profile, error = compared
                at = f", t = {state.t:.4g}" if len(shown) > 1 or stopped else ""
                references.append((profile, comparison.label + at))
                if not stopped:
                    section.rows.append(Row(f"L1(ρ), N = {config.particles.n}, t = {state.t:g}",
                                            paper_figure + " (a figure, no numbers)" if paper_figure else "—",
                                            f"{error:.3e}"))
        words = ["sph1d", "run", problem] + (["--nu", str(nu)] if nu is not None else []) + ["-n", str(config.particles.n)]
        note = "the grid reference read from the cache" if cached else ""
        seconds = 0.0 if stopped else result.wall_time
        commands.append(Command(_command(words, overrides), seconds + time.perf_counter() - t0, note))
        if stopped:
            section.rows.append(Row(f"run, N = {config.particles.n}", "—", result.said()))
            continue
        energy = f", energy {result.balance.energy_imbalance:+.2e}" if result.energy_uses else ""
        section.rows.append(Row(f"run, N = {config.particles.n}", "—", f"{result.steps} steps, {result.wall_time:.1f} s{energy}"))
    for statement in statements if results else ():
        section.rows += statement(results)
    if results:
        times = [state.t for state in results[-1][2].snapshots[1:]]
    else:  # every run stopped: the times of their last states
        times = [state.t for state, _ in states] or [configs[-1].time.t_end]
    t0 = time.perf_counter()
    name, text = _tagged(figure, caption([c.particles.n for c in configs], _times(times)), work.scheme)
    section.figures.append(_figure(outdir, name, text, states, references, fields=fields))
    drawing = time.perf_counter() - t0
    if len(commands) == 1:  # the command draws this figure: its time is the whole command's
        commands[0].seconds += drawing
    else:  # each command draws its own run alone; this figure holds them all
        for command in commands:
            runs = "both runs" if len(commands) == 2 else f"all {len(commands)} runs"
            command.note = ", ".join(filter(None, [command.note, f"its figure left out: this section's, of {runs}, "
                                                                  f"took {drawing:.1f} s"]))
    section.commands += commands
    if scale < 1.0:
        section.notes.append(_scale_note(scale))
    return section


def _run_results(work: ProfileRuns) -> list:
    """(config, simulation, result) of each run of ``work``, as the statements of :func:`profile_section` take them."""
    from sph1d.engine.simulation import Simulation

    return [(config, Simulation(config), result) for config, result in zip(work.configs, work.results())]


def _solutions(simulation, times: list[float]):
    """The exact or reference profiles at ``times``, as ``sph1d run`` computes them (every time at once), and
    whether a grid reference came from the cache; ([], False) if there is nothing to compare with."""
    comparison = simulation.comparison()
    if comparison is None:
        return [], False
    if comparison.kind != "reference":
        return comparison.profiles(times), False
    steps = []
    profiles = comparison.profiles(times, on_step=steps.append)
    return profiles, not steps


def _times(times: list[float]) -> str:
    """'0.5', '0.5 and 0.7', '-0.1, -0.02 and -0.0008' (minus signs as such)."""
    text = [f"{t:g}".replace("-", "−") for t in times]
    return text[0] if len(text) == 1 else ", ".join(text[:-1]) + " and " + text[-1]


def _outermost_above(state, threshold: float) -> float:
    """Outermost position where the density exceeds ``threshold`` (the foot of an outgoing shock); NaN if none."""
    above = np.flatnonzero(state.rho > threshold)
    return float(state.r[above[-1]]) if above.size else float("nan")


def _innermost_above(state, threshold: float) -> float:
    """Innermost position where the density exceeds ``threshold`` (the foot of a converging shock); NaN if none."""
    above = np.flatnonzero(state.rho > threshold)
    return float(state.r[above[0]]) if above.size else float("nan")


def _exact(simulation, state):
    compared = simulation.compare(state)
    return compared[1] if compared is not None else None


def _unresolved(value: float, threshold: float) -> str:
    return f"{NOT_RESOLVED} (ρ ≤ {threshold:g} everywhere)" if not math.isfinite(value) else ""


def _shock_comment(measured: float, exact: float, threshold: float, spacing: float) -> str:
    """Why a measured shock position is not the exact one: not resolved, or how many particle spacings off."""
    if not math.isfinite(measured):
        return _unresolved(measured, threshold)
    if math.isfinite(exact) and abs(measured - exact) > 2.0 * spacing:
        return f"{abs(measured - exact) / spacing:.1f} initial particle spacings from the exact position"
    return ""


def _spacing(config: Config) -> float:
    return (config.geometry.r_max - config.geometry.r_min) / config.particles.n


def sedov_rows(results) -> list[Row]:
    """The point explosion: particles in the hot ball, energy balance, shock radius and peak density."""
    config, simulation, result = results[-1]
    hot = int(np.count_nonzero(simulation.initial.e > 0.0))
    rows = [Row("particles in the hot ball r < 0.1", str(PAPER["sedov_hot_particles"]), str(hot),
                "" if hot == PAPER["sedov_hot_particles"] else "scaled down with N")]
    imbalance = 100.0 * result.balance.energy_imbalance
    paper = PAPER["sedov_energy_percent"]
    if abs(imbalance) < 0.5 * paper:
        comment = (f"{paper / max(abs(imbalance), 1e-12):.0f} times smaller: the averaged kernels everywhere conserve "
                   "energy (sph.formulation = omang; the paper's formulation: docs/reproduction.md)")
    else:
        comment = "larger than the paper's" if abs(imbalance) > 2.0 * paper else ""
    rows.append(Row("total-energy imbalance", f"{paper:g} %", f"{imbalance:+.2g} %", comment))
    profile = _exact(simulation, result.final)
    exact_shock = profile.jumps.get("shock", float("nan")) if profile is not None else float("nan")
    shock = _outermost_above(result.final, SEDOV_SHOCK_FOOT)
    rows.append(Row(f"shock radius at t = {result.final.t:g}", "“with sufficient accuracy” (Fig. 4)",
                    f"{number(shock, '.3f')} (exact {number(exact_shock, '.3f', '—')})",
                    _shock_comment(shock, exact_shock, SEDOV_SHOCK_FOOT, _spacing(config))))
    if profile is not None:
        peak = float(np.max(result.final.rho))
        rows.append(Row("peak density behind the shock", "“with sufficient accuracy” (Fig. 4)",
                        f"{peak:.2f} (exact {float(np.max(profile.density)):.2f})",
                        "a particle method smooths the peak over a few h" if peak < 0.8 * np.max(profile.density) else ""))
    return rows


def noh_rows(results) -> list[Row]:
    """Noh's problem: the shock position and the density behind it at each N."""
    rows = []
    for config, simulation, result in results:
        final = result.final
        profile = _exact(simulation, final)
        shock = _outermost_above(final, NOH_SHOCK_FOOT)
        window = final.rho[(final.r > 0.05) & (final.r < 0.15)]
        behind = float(np.median(window)) if window.size else float("nan")
        exact = (f" (exact {number(profile.jumps.get('shock', float('nan')), '.3f', '—')}, {float(np.max(profile.density)):.0f})"
                 if profile is not None else "")
        exact_shock = profile.jumps.get("shock", float("nan")) if profile is not None else float("nan")
        comment = (_shock_comment(shock, exact_shock, NOH_SHOCK_FOOT, _spacing(config))
                   or ("" if window.size else "no particle in 0.05 < r < 0.15"))
        rows.append(Row(f"N = {config.particles.n}: shock position; median ρ in 0.05 < r < 0.15", "converges with N (Fig. 5)",
                        f"{number(shock, '.3f')}; {number(behind, '.1f', 'none')}{exact}", comment))
    return rows


def spheral_noh_rows(results, spheral_size) -> list[Row]:
    """Noh's problem on Spheral's measure (:data:`SPHERAL_NOH`): the run of ``spheral_size`` (one, at Spheral's
    size) beside Spheral's value, then the runs of ``results`` (the paper's sizes)."""
    r_min, r_max = SPHERAL_NOH["window"]
    quantity = f"mean |ρ − ρ_exact| over {r_min:g} ≤ r ≤ {r_max:g} (weighted by the spacing)"

    def measure(simulation, result) -> float:
        final, comparison = result.final, simulation.comparison()
        exact = comparison.solver(final.r, final.t - comparison.t0).density
        return window_mean_error(final.r, final.rho, exact, r_min, r_max)

    (config, simulation, result), = spheral_size
    n, theirs, stopped = config.particles.n, SPHERAL_NOH["value"], isinstance(result, StoppedRun)
    own = float("nan") if stopped else measure(simulation, result)
    if stopped:
        comment = ""
    elif n != SPHERAL_NOH["n"]:
        comment = f"N = {n}, not Spheral's {SPHERAL_NOH['n']}: not comparable"
    elif own > theirs:
        comment = (f"{own / theirs:.1f} times Spheral's, whose set-up differs (Wendland C4 with about four particles "
                   "per h, a viscosity of the centre, the compatible energy update); sph1d's scheme `sharp` measures "
                   "below it (docs/engine.md §7.2; `sph1d paper --schemes best sharp` puts the two side by side)")
    else:
        comment = ""
    rows = [Row(f"{quantity}, N = {n} (Spheral's regression test)", f"LLNL Spheral: {theirs:g} (not in the paper)",
                result.said() if stopped else number(own, ".3g"), comment)]
    rows += [Row(f"{quantity}, N = {config.particles.n}", "—", number(measure(simulation, result), ".3g"))
             for config, simulation, result in results]
    return rows


def guderley_rows(results) -> list[Row]:
    """Guderley: the focusing and arrival times of the exact solution, the converging shock's position."""
    from sph1d.problems import guderley

    config, simulation, result = results[-1]
    solver = guderley.exact_solution(config, simulation.initial)
    focus, arrival = solver.info(0.0)["t_focus"], solver.reflected_shock_arrival(config.geometry.r_max)
    paper_focus, paper_arrival = PAPER["guderley_times"]
    rows = [Row("focusing; reflected shock at the piston", f"{paper_focus}; {paper_arrival}", f"{focus:.4f}; {arrival:.4f}",
                "the exact solution's: no time scale gives both printed values (their ratio is not the self-similar one, "
                "docs/exact_guderley.md, section 8)")]
    before = [s for s in result.snapshots[1:] if s.t < focus]
    if before:
        state = before[0]
        profile = _exact(simulation, state)
        exact = profile.jumps.get("shock", float("nan")) if profile is not None else float("nan")
        shock = _innermost_above(state, GUDERLEY_SHOCK_FOOT)
        rows.append(Row(f"converging shock at t = {state.t:g}", "agrees with the exact solution (Fig. 6)",
                        f"{number(shock, '.4f')} (exact {number(exact, '.4f', '—')})",
                        _shock_comment(shock, exact, GUDERLEY_SHOCK_FOOT, _spacing(config))))
    return rows


def homothermal_rows(results) -> list[Row]:
    """The homothermal shock: its start and focusing times."""
    config, simulation, result = results[-1]
    start, focus = PAPER["homothermal_times"]
    return [Row("start; focusing", f"{start:g}; {focus:g}", f"{config.time.t_start:g}; {focus:g} (exact solution)")]


def _command_line(outdir, scale, grid_schemes, overrides, levels, sedov_floor, schemes) -> str:
    """The command that makes this report: ``sph1d paper`` where the arguments are its own, else the Python call."""
    if tuple(grid_schemes) == GRID_SCHEMES and not overrides and levels is None and sedov_floor == 2000:
        return shlex.join(["sph1d", "paper", "-o", str(outdir)] + (["--scale", f"{scale:g}"] if scale != 1.0 else [])
                          + (["--schemes", *schemes] if schemes else []))
    arguments = [repr(str(outdir)), f"scale={scale!r}", f"grid_schemes={tuple(grid_schemes)!r}", f"overrides={overrides!r}",
                 f"levels={levels!r}", f"sedov_floor={sedov_floor!r}"] + ([f"schemes={tuple(schemes)!r}"] if schemes else [])
    return f"python: sph1d.verify.paper.build_report({', '.join(arguments)})"


def build_report(outdir: str | Path, *, scale: float = 1.0, grid_schemes=GRID_SCHEMES,
                 overrides: dict[str, list[str]] | None = None, levels: int | None = None, sedov_floor: int = 2000,
                 scheduler: str | None = None, workers: int | None = None, progress: bool = True, stages=None,
                 schemes=None):
    """Run everything and write the report; returns (sections, seconds).

    ``overrides`` maps a problem name to config overrides (for a quick or a
    different study); ``levels`` shortens the convergence study; the point
    explosion keeps at least ``sedov_floor`` particles (10 in the hot ball
    for the paper's set-up: fewer do not resolve the explosion).  The runs go
    to the executor of ``scheduler`` and ``workers``
    (:func:`~sph1d.verify.executor.make_executor`; ``progress``: its bar).
    ``stages(stage, done, total)`` is called as each section begins and
    ends and as each part of the convergence study ends (``done`` counts sections).
    ``schemes`` (names of :mod:`sph1d.schemes`, e.g. ``("paper", "best")``):
    every problem with each of them, side by side (:func:`side_by_side`);
    None: each problem as configured, one column.
    """
    overrides = overrides or {}
    schemes = scheme_names(schemes) if schemes is not None else None
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    provenance = Provenance.here(_command_line(outdir, scale, grid_schemes, overrides, levels, sedov_floor, schemes))
    variants = schemes or (None,)

    def given(problem, scheme):  # a problem's overrides for one scheme
        return scheme_overrides(problem, scheme, overrides.get(problem, ()))

    warm = partial(warm_up, load_config("blast", overrides=given("blast", variants[0])))
    executor = make_executor(scheduler, workers, warm=warm, progress=progress)
    # the blast waves' reference, the longest computation, starts first, beside the workers' warm-up
    blast_config, n0, blast_levels = blast_study(scale, given("blast", variants[0]), levels)
    ahead = (ReferenceAhead(blast_config, "reference", resolutions(n0, blast_levels)[-1]) if executor.workers > 1
             else nullcontext())
    with executor, ahead as reference:
        return _build_report(outdir, scale, grid_schemes, overrides, levels, sedov_floor, provenance, executor, stages,
                             reference, variants)


def _build_report(outdir, scale, grid_schemes, overrides, levels, sedov_floor, provenance, executor, stages, reference,
                  variants):
    started = time.perf_counter()
    sections, makers = [], []  # the sections made, and what makes each (filled below, then run in order)

    def timed(make):
        if stages is not None:
            stages(f"section {len(sections) + 1} of {len(makers)}, under way", len(sections), len(makers))
        t0 = time.perf_counter()
        section = make()
        section.seconds = time.perf_counter() - t0
        sections.append(section)
        if stages is not None:
            stages(section.title, len(sections), len(makers))

    def study_part(stage, done, total):
        if stages is not None:
            stages(f"{stage} (convergence study, {done} of {total} parts)", len(sections), len(makers))

    def runs(problem, **options):  # the runs of a problem with each scheme, handed to the workers now
        return [ProfileRuns(problem, scale, executor, overrides=overrides.get(problem, ()), scheme=scheme, **options)
                for scheme in variants]

    def section(works, title, anchor, *, statements=(), **options):
        """The section of each scheme's runs ``works``, side by side; ``statements``: the rows' makers, or a
        function of the scheme's index that gives them."""
        parts = [profile_section(title, anchor, work, outdir, scale,
                                 statements=statements(k) if callable(statements) else statements, **options)
                 for k, work in enumerate(works)]
        return parts[0] if variants == (None,) else side_by_side(parts, list(variants))

    def spheral(runs):  # Spheral's measure of the scheme's run at Spheral's size, beside the paper's sizes
        return lambda results: spheral_noh_rows(results, _run_results(runs))

    # every later section's runs go to the workers first (the point explosion's, the longest, before the rest), to
    # run beside the blast waves' study (its reference started before them, in a process of its own; its levels
    # and grid schemes queue behind them)
    sedov = runs("sedov", floor=sedov_floor)
    sod = runs("sod", nu=2)
    noh = runs("noh", sizes=list(PAPER["noh_sizes"]))
    noh_spheral = runs("noh", sizes=[SPHERAL_NOH["n"]])
    guderley = runs("guderley")
    homothermal = runs("homothermal")
    makers.append(lambda: blast_section(outdir, scale, tuple(grid_schemes), overrides.get("blast", ()), levels, executor,
                                        study_part, reference, variants))
    makers.append(lambda: section(
        sod, "Spherical Riemann problem (Fig. 3)", "sod", figure="fig3_sod_spherical.png",
        caption=lambda ns, t: (f"Fig. 3. The spherical Riemann problem at t = {t}: velocity, density, pressure and specific "
                            f"internal energy; SPH with N = {ns[0]} against the grid reference solution. The paper: "
                            f"N = {PAPER['sod_n']} against VOLNA."),
        paper_figure="Fig. 3"))
    makers.append(lambda: section(
        sedov, "Point explosion (Fig. 4)", "sedov", statements=(sedov_rows,), figure="fig4_sedov.png",
        caption=lambda ns, t: (f"Fig. 4. The point explosion at t = {t}: velocity, density, pressure and specific internal "
                            f"energy; SPH with N = {ns[0]} against the exact Sedov solution for the energy deposited. "
                            "The paper: N = 20 000, 100 particles in the hot ball."),
        paper_figure="Fig. 4"))
    makers.append(lambda: section(
        noh, "Noh's problem (Fig. 5)", "noh", fields=("velocity", "density"),
        statements=lambda k: (noh_rows, spheral(noh_spheral[k])),
        figure="fig5_noh.png",
        caption=lambda ns, t: (f"Fig. 5. Noh's problem in a sphere at t = {t}: velocity and density; SPH with N = "
                            f"{' and '.join(map(str, ns))} against the exact solution (at t = 0.6: the shock at r = 0.2, ρ = 64 behind it). "
                            f"The paper: N = {PAPER['noh_sizes'][0]} and {PAPER['noh_sizes'][1]}."),
        paper_figure="Fig. 5"))
    makers.append(lambda: section(
        guderley, "Adiabatic converging shock (Fig. 6, 7)", "guderley", fields=("velocity", "density"),
        statements=(guderley_rows,), figure="fig6_7_guderley.png",
        caption=lambda ns, t: (f"Fig. 6 and 7. Guderley's converging shock, driven by the exact piston: velocity and "
                               f"density at t = {t} (before and after focusing); SPH with N = {ns[0]} against the exact "
                            "self-similar solution."),
        paper_figure="Fig. 6, 7"))
    makers.append(lambda: section(
        homothermal, "Homothermal converging shock (Fig. 8)", "homothermal", fields=("velocity", "density"),
        statements=(homothermal_rows,), figure="fig8_homothermal.png",
        caption=lambda ns, t: (f"Fig. 8. The homothermal converging shock (P = c(t)² ρ), driven by the exact piston: "
                               f"velocity and density at t = {t}, before focusing at t = 0; SPH with N = {ns[0]} "
                            "against the exact self-similar solution."),
        paper_figure="Fig. 8"))
    for make in makers:
        timed(make)
    total = time.perf_counter() - started
    intro = ("Every number below was measured by this run. The paper's column holds what Zubov & Lebedev print: a number, "
             "or the figure in which they show the quantity; the comment says why sph1d's value differs where it does.")
    write_markdown(outdir / "report.md", TITLE, intro, sections, provenance, total)
    write_html(outdir / "report.html", TITLE, intro, sections, provenance, total)
    return sections, total
