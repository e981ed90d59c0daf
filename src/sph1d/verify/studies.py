"""Convergence studies: a problem at N_k = N0 2^(k-1) particles against one reference.

Each SPH solution is interpolated onto the reference grid with the paper's
smooth approximation <f(x)>, the L1 norm of the density error is taken over
that grid, and the practical order between successive resolutions is
alpha_k = log2(e_k / e_{k+1}) (Zubov & Lebedev, eq. 6).  The runs are
independent and go to the study executor (:mod:`sph1d.verify.executor`:
local worker processes, one per core, or a Dask cluster).  The grid schemes of
:mod:`sph1d.reference` can be measured against the same reference at the
same N (cells), for the paper's error-versus-h chart.
"""

from __future__ import annotations

import csv
import multiprocessing
import os
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from functools import partial

from sph1d.engine.preflight import check_memory
from sph1d.verify.analysis import l1_norm, practical_orders, smoothed
from sph1d.verify.comparison import ExactComparison, Profile, ReferenceComparison, comparison_for
from sph1d.config import Config, ConfigError, apply_overrides
from sph1d.verify.executor import call, make_executor
from sph1d.state import ParticleState


@dataclass
class RunSummary:
    """What a study keeps of one SPH run."""

    n: int
    final: ParticleState
    steps: int
    wall_time: float
    energy_imbalance: float
    ends: list


@dataclass
class ConvergenceResult:
    """Errors and practical orders of a sequence of resolutions."""

    n: list[int]
    l1: list[float]
    orders: list[float]
    reference_label: str
    spacing: list[float]
    profile: Profile | None = None
    runs: list[RunSummary] = field(default_factory=list)
    grid_errors: dict[str, list[float]] = field(default_factory=dict)


def resolutions(n0: int, levels: int) -> list[int]:
    """N_k = n0 * 2^(k-1), k = 1..levels."""
    if levels < 2:
        raise ConfigError(f"--levels {levels}: a convergence study needs at least 2 levels")
    if n0 < 10:
        raise ConfigError(f"--n0 {n0}: at least 10 particles are needed")
    ns = [n0 * 2**k for k in range(levels)]
    try:
        check_memory(ns[-1], 2, "particles.n")
    except ConfigError as err:
        raise ConfigError(f"--n0 {n0}, --levels {levels}: the finest level, {err}") from None
    return ns


def level_configs(config: Config, ns: list[int], workers: int) -> list[Config]:
    """The configuration of each level.  Side by side (workers > 1) each run takes one thread unless told
    otherwise, but for the finest, which outlasts the others: it keeps the automatic choice, from any number
    of particles, and so takes the cores the others leave as they end (sph1d.engine.threads)."""
    def threads(n: int) -> list[str]:
        if workers == 1 or config.engine.threads != 0:
            return []
        return ["engine.parallel_from=1"] if n == max(ns) else ["engine.threads=1"]

    return [apply_overrides(config, [f"particles.n={n}", "problem.compare=none", *threads(n)]) for n in ns]


def run_one(config: Config) -> RunSummary:
    """One SPH run of a study (a top-level function, so a process pool can call it)."""
    from sph1d.engine.simulation import RunInterrupted, Simulation, SimulationError

    simulation = Simulation(config)
    try:
        result = simulation.run()
    except RunInterrupted:
        raise
    except SimulationError as err:  # say which level
        raise SimulationError(f"particles.n = {config.particles.n}: {err}", t=err.t, step=err.step) from None
    t = result.final.t
    ends = [(b.name, b.position(t), b.velocity(t)) for b in (simulation.scheme.left, simulation.scheme.right)]
    return RunSummary(config.particles.n, result.final, result.steps, result.wall_time,
                      result.balance.energy_imbalance, ends)


def warm_up(config: Config) -> None:
    """A tiny run of ``config`` (a few hundredths of its time, more than one chunk of block steps) that
    loads or compiles the numba code its runs use: a worker's warm-up."""
    g = config.time
    n = max(min(config.particles.n, 100), 3 * g.block_size if g.stepping == "block" else 0)
    t_end = g.t_start + 0.02 * (g.t_end - g.t_start)
    tiny = apply_overrides(config, [f"particles.n={n}", f"time.t_end={t_end!r}", "time.outputs=[]",
                                    "problem.compare=none"])
    run_one(tiny)


def _reference(config: Config, against: str, finest: int) -> tuple[str, Profile]:
    """The label and the profile at the end time of the exact or high-resolution grid reference."""
    comparison = reference_comparison(config, against, finest)
    return comparison.label, comparison.profiles([config.time.t_end])[0]


def reference_comparison(config: Config, against: str, finest: int):
    """The exact solution (16 points per particle of the finest run) or the grid reference (at least 4 cells
    per particle) that a study measures against, nothing computed yet; a ConfigError if there is none."""
    from sph1d.model.initial import initial_state
    from sph1d.model.setup import physical_setup

    setup = physical_setup(config)
    bounds = (setup.left, setup.right)
    probe = config.copy()
    probe.problem.compare = {"auto": "auto", "exact": "exact", "reference": "reference"}[against]
    comparison = comparison_for(probe, initial_state(config, setup.eos), bounds, setup.eos)
    if comparison is None:
        raise ConfigError(f"problem {config.problem.name!r} has nothing to compare with ({against})")
    if isinstance(comparison, ExactComparison):
        comparison.points = max(comparison.points, 16 * finest)
    elif isinstance(comparison, ReferenceComparison):
        comparison.cells = max(config.problem.reference_cells, 2 ** int(np.ceil(np.log2(4 * finest))))
        comparison.label = f"reference ({comparison.scheme}, {comparison.cells} cells)"
    return comparison


def _reference_item(item) -> tuple[str, Profile]:
    return _reference(*item)


def _send_reference(connection, config: Config, against: str, finest: int) -> None:
    """In the process of a :class:`ReferenceAhead`: the reference's outcome, sent back."""
    connection.send(call(_reference_item, (config, against, finest)))
    connection.close()


class ReferenceAhead:
    """The reference of a convergence study, computed in a process of its own from now on (it lands in the
    reference cache too): a fresh cache's long grid reference then runs beside the compiling and the runs
    of this process and its workers.  :meth:`result` waits for it; :meth:`close` ends the process."""

    def __init__(self, config: Config, against: str, finest: int):
        context = multiprocessing.get_context()
        self._receive, send = context.Pipe(duplex=False)
        self._process = context.Process(target=_send_reference, args=(send, config, against, finest), daemon=True,
                                        name="sph1d reference")
        self._process.start()
        send.close()

    def result(self) -> tuple[str, Profile]:
        """(label, profile) of the reference; its error is raised here."""
        try:
            outcome = self._receive.recv()
        except EOFError:
            self._process.join()
            raise RuntimeError(f"the process computing the reference ended without an answer "
                               f"(exit code {self._process.exitcode})") from None
        self._process.join()
        return outcome.unwrap()

    def close(self) -> None:
        if self._process.is_alive():
            self._process.terminate()
        self._process.join()
        self._receive.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def convergence_study(config: Config, *, n0: int, levels: int, against: str = "auto",
                      grid_schemes: tuple[str, ...] = (), workers: int | None = None,
                      scheduler: str | None = None, executor=None, progress: bool = True,
                      stages: Callable[[str, int, int], None] | None = None,
                      reference: ReferenceAhead | None = None) -> ConvergenceResult:
    """Run ``config`` at N_k = n0 2^(k-1) and measure L1(rho) against one reference.

    The runs go to ``executor`` if given, else to one made by
    :func:`~sph1d.verify.executor.make_executor` from ``scheduler`` and ``workers``
    (by default local worker processes, no more than the levels; ``progress``:
    its bar).  The levels and the grid schemes need the reference only for
    their errors: they are handed to the executor first and run beside it.
    On more than one worker the reference is computed in a process of its
    own (:class:`ReferenceAhead`, or the one given as ``reference``, started
    earlier), beside the workers' warm-up and runs.
    ``stages(stage, done, total)`` is called before the reference and as each
    part ends (the reference, each level, each grid scheme).
    """
    ns = resolutions(n0, levels)
    reference_comparison(config, against, ns[-1])  # that there is one, before any run starts
    total = 1 + len(ns) + len(grid_schemes)
    done = [0]

    def ended(stage: str) -> None:
        done[0] += 1
        if stages is not None:
            stages(stage, done[0], total)

    own = executor is None
    if own:
        executor = make_executor(scheduler, workers or min(len(ns), os.cpu_count() or 1), warm=partial(warm_up, config),
                                 progress=progress)
    if reference is None and executor.workers > 1:
        reference = ReferenceAhead(config, against, ns[-1])
    with executor if own else nullcontext(executor), reference or nullcontext():
        # the levels and the grid schemes need the reference only for their errors: they go to the workers
        # first, to run beside it
        configs = level_configs(config, ns, executor.workers)[::-1]  # the longest first
        levels = executor.submit(run_one, configs, label=f"{config.name} levels")
        grids = executor.submit(grid_scheme_profile, [(config, scheme, n) for scheme in grid_schemes for n in ns],
                                label=f"{config.name} grid schemes")
        if stages is not None:
            beside = " (the levels run beside it)" if levels.started else ""
            stages(f"the reference solution, under way{beside}", 0, total)
        label, profile = reference.result() if reference else _reference(config, against, ns[-1])
        ended(f"the {label}")
        runs = levels.results(done=lambda k: ended(f"N = {configs[k].particles.n}"))[::-1]
        grid_profiles = grids.results()
    errors = [density_error(run.final, profile, config, run.ends) for run in runs]
    width = config.geometry.r_max - config.geometry.r_min
    result = ConvergenceResult(
        n=ns, l1=errors, orders=list(practical_orders(errors)), reference_label=label,
        spacing=[width / n for n in ns], profile=profile, runs=runs,
    )
    for k, scheme in enumerate(grid_schemes):
        sizes = grid_profiles[k * len(ns):(k + 1) * len(ns)]
        result.grid_errors[scheme] = [grid_scheme_error(grid, profile) for grid in sizes]
        ended(f"grid scheme {scheme}")
    return result


def density_error(state: ParticleState, profile: Profile, config: Config, ends) -> float:
    """L1 over the reference grid of <rho>(x) - rho_ref(x)."""
    approx = smoothed(state, profile.position, "density", nu=config.geometry.nu, left=ends[0], right=ends[1],
                      kernel=config.sph.kernel)
    return l1_norm(profile.position, approx - profile.density)


def grid_scheme_profile(item: tuple[Config, str, int]) -> Profile:
    """The solution at the end time of ``config`` by the grid scheme of ``item = (config, scheme, cells)``."""
    from sph1d.engine.simulation import Simulation

    config, scheme, cells = item
    simulation = Simulation(config)
    bounds = (simulation.scheme.left, simulation.scheme.right)
    return ReferenceComparison(config, bounds, simulation.eos, cells, scheme).profiles([config.time.t_end])[0]


def grid_scheme_error(grid: Profile, profile: Profile) -> float:
    """L1(rho) of a grid solution against the reference profile: the cell averages as a piecewise-constant
    function sampled on the reference grid (each reference point takes the value of its cell)."""
    cells = grid.density.size
    index = np.clip(np.searchsorted(grid.edges, profile.position) - 1, 0, cells - 1)
    return l1_norm(profile.position, grid.density[index] - profile.density)


def write_convergence_csv(path: str | Path, result: ConvergenceResult) -> None:
    """Columns n,l1_rho,order first, then spacing, steps, wall_s, energy_imbalance of the SPH runs, then
    l1_rho_<scheme>,order_<scheme> for each grid scheme; an order is empty on the last row."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    grid_orders = {scheme: list(practical_orders(values)) for scheme, values in result.grid_errors.items()}

    def order(values, k):
        return f"{values[k]:.4f}" if k < len(values) else ""

    with path.open("w", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(["n", "l1_rho", "order", "spacing", "steps", "wall_s", "energy_imbalance",
                         *(f"{what}_{scheme}" for scheme in result.grid_errors for what in ("l1_rho", "order"))])
        for k, (n, error) in enumerate(zip(result.n, result.l1)):
            run = result.runs[k] if k < len(result.runs) else None
            sph = [repr(float(result.spacing[k])), run.steps if run else "", f"{run.wall_time:.3f}" if run else "",
                   repr(float(run.energy_imbalance)) if run else ""]
            grid = [cell for scheme, values in result.grid_errors.items()
                    for cell in (repr(float(values[k])), order(grid_orders[scheme], k))]
            writer.writerow([n, repr(float(error)), order(result.orders, k), *sph, *grid])
