"""The command line, ``sph1d``: the only place that prints or exits.

    sph1d list [--schemes]              the built-in problems (the named schemes and their values)
    sph1d show-config PROBLEM [...]     its full annotated config (TOML), resolved as a run would
    sph1d run PROBLEM_OR_TOML [...]     run; write OUTDIR/<name>.h5, .csv, .png
    sph1d exact PROBLEM --t T [...]     the exact solution as a table
    sph1d converge PROBLEM [...]        L1(rho) and practical orders over resolutions
    sph1d paper [-o DIR]                every figure and table of the paper, and a report
    sph1d reference PROBLEM [...]       the grid reference solution as a table

Exit codes: 0 success, 2 bad input, 3 a run that went bad, 4 a file that
could not be written (or read), 128 + the signal's number for a run stopped by
SIGINT (130) or SIGTERM (143).
"""

from __future__ import annotations

import argparse
import logging
import signal
import sys
from pathlib import Path

from sph1d.jit_cache import nothing_compiled
from sph1d._version import __version__
from sph1d import names, schemes
from sph1d.config import SCHEME_FIELDS, ConfigError, to_toml
from sph1d.problems import PROBLEMS, load_config, parameter_docs

EXIT_BAD_INPUT = 2
EXIT_RUN_FAILED = 3
EXIT_OUTPUT_FAILED = 4


def _nu(text: str) -> int:
    if text not in ("0", "1", "2"):
        raise argparse.ArgumentTypeError(f"--nu {text!r}: expected 0 (planar), 1 (cylindrical) or 2 (spherical)")
    return int(text)


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None


def _config_args(parser: argparse.ArgumentParser, n_help: str) -> None:
    parser.add_argument("-n", type=_integer, help=n_help)
    parser.add_argument("--nu", type=_nu, help="geometry: 0 planar, 1 cylindrical, 2 spherical")
    parser.add_argument("--t-end", type=float, help="end time")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a config value (repeatable), e.g. --set sph.alpha=1.5")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sph1d", description="1D planar, cylindrical and spherical gas dynamics by SPH")
    parser.add_argument("--version", action="version", version=f"sph1d {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    listing = sub.add_parser("list", help="list the built-in problems")
    listing.add_argument("--schemes", action="store_true", help="list the named schemes (sph.scheme) and their values instead")

    show = sub.add_parser("show-config", help="print the annotated configuration of a problem or a TOML file, resolved")
    show.add_argument("source", metavar="PROBLEM_OR_TOML")
    _config_args(show, "number of particles")

    run = sub.add_parser("run", help="run a problem or a TOML file")
    run.add_argument("source", metavar="PROBLEM_OR_TOML")
    _config_args(run, "number of particles")
    run.add_argument("-o", "--outdir", default="out", help="output directory (default: out)")
    run.add_argument("--no-plot", action="store_true", help="do not draw the PNG figure")
    run.add_argument("--overwrite", action="store_true",
                     help="replace an earlier run's files of the same name (when this run ends)")
    run.add_argument("-q", "--quiet", action="store_true", help="no progress bar, summary only")

    exact = sub.add_parser("exact", help="write the exact solution of a problem as a table r,rho,u,p,e")
    exact.add_argument("problem")
    exact.add_argument("--t", type=float, required=True, help="time")
    exact.add_argument("--nu", type=_nu, help="geometry")
    exact.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="config override")
    exact.add_argument("-n", "--points", type=_integer, default=1000, help="number of points (default 1000)")
    exact.add_argument("-o", "--output", help="CSV file (default: stdout)")

    conv = sub.add_parser("converge", help="a convergence study: L1(rho) and practical orders at N0 * 2^(k-1)")
    conv.add_argument("problem", metavar="PROBLEM_OR_TOML")
    conv.add_argument("--levels", type=_integer, help="number of resolutions K (default: the problem's, else 4)")
    conv.add_argument("--n0", type=_integer, help="coarsest number of particles (default: the problem's)")
    conv.add_argument("--against", choices=("auto", "exact", "reference"), default="auto",
                      help="compare with the exact solution or the grid reference (default: whichever exists)")
    conv.add_argument("--nu", type=_nu, help="geometry")
    conv.add_argument("--t-end", type=float, help="end time")
    conv.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="config override")
    conv.add_argument("--grid-schemes", nargs="*", metavar="SCHEME",
                      help="also measure these grid schemes at the same N (no name: all)")
    conv.add_argument("-o", "--outdir", default="out", help="output directory (default: out)")

    paper = sub.add_parser("paper", help="reproduce every figure and table of Zubov & Lebedev; write report.md/.html")
    paper.add_argument("-o", "--outdir", default="paper", help="output directory (default: paper)")
    paper.add_argument("--scale", type=float, default=1.0, help="multiply every particle count (e.g. 0.1 for a quick look)")

    ref = sub.add_parser("reference", help="write the grid reference solution of a problem as a table r,rho,u,p,e")
    ref.add_argument("problem")
    _config_args(ref, "number of cells (default: problem.reference_cells)")
    ref.add_argument("--scheme", default="lagrange2", help="godunov, muscl, ppm, lagrange1 or lagrange2 (default lagrange2)")
    ref.add_argument("-o", "--output", help="CSV file (default: stdout)")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``sph1d`` command."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s: %(message)s")
    if args.command in COMPILING and nothing_compiled():
        print("sph1d: first run of this version: compiling the SPH loops (once, about a minute) ...",
              file=sys.stderr, flush=True)
    previous = signal.signal(signal.SIGTERM, _terminate) if _main_thread() else None
    try:
        return COMMANDS[args.command](args)
    except ConfigError as err:
        print(f"sph1d: error: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader of stdout went away (sph1d show-config sod | head): stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error at exit
        return 128 + int(signal.SIGPIPE)
    except OSError as err:  # a file that could not be written or read (io.OutputError among them)
        print(f"sph1d: error: {err}", file=sys.stderr)
        return EXIT_OUTPUT_FAILED
    except RuntimeError as err:  # a run of a study (converge, paper) that went bad or was stopped
        from sph1d.engine.simulation import RunInterrupted, SimulationError

        if isinstance(err, RunInterrupted):
            print(f"sph1d: {err}", file=sys.stderr)
            return 128 + int(getattr(signal, err.signal, signal.SIGINT))
        if isinstance(err, SimulationError):
            print(f"sph1d: a run went bad: {err}", file=sys.stderr)
            return EXIT_RUN_FAILED
        raise
    except KeyboardInterrupt as stop:
        number = stop.args[0] if stop.args else signal.SIGINT
        print(f"sph1d: stopped by {signal.Signals(number).name}", file=sys.stderr)
        return 128 + int(number)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _terminate(number, frame):
    """SIGTERM outside a run's own handling: stop as Ctrl-C does, through the same clean-up."""
    raise KeyboardInterrupt(signal.SIGTERM)


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


# -- commands ----------------------------------------------------------------------


def cmd_list(args) -> int:
    if args.schemes:
        return _list_schemes()
    width = max(map(len, PROBLEMS))
    for name, module in PROBLEMS.items():
        geometries = ",".join(map(str, module.GEOMETRIES))
        print(f"{name:<{width}}  nu={geometries:<6} {module.DESCRIPTION}")
    return 0


def _list_schemes() -> int:
    """Each scheme with its doc, then a table of the values it sets: a field a row, a scheme a column."""
    width = max(map(len, names.SCHEMES))
    print(f"{names.SCHEMES.key} (default {schemes.DEFAULT}; a field set beside it or later wins):")
    for name, doc in names.SCHEMES.items():
        print(f"  {name:<{width}}  {doc}")
    rows = [["field", *names.SCHEMES]] + [[key, *(str(schemes.VALUES[name][key]) for name in names.SCHEMES)]
                                          for key in SCHEME_FIELDS]
    widths = [max(len(row[k]) for row in rows) for k in range(len(rows[0]))]
    print()
    for row in rows:
        print("  " + "  ".join(f"{cell:<{w}}" for cell, w in zip(row, widths)).rstrip())
    return 0


def cmd_show_config(args) -> int:
    config = load_config(args.source, nu=args.nu, n=args.n, t_end=args.t_end, overrides=args.set)
    print(to_toml(config, param_docs=parameter_docs(config.problem.name)))
    return 0


def cmd_run(args) -> int:
    from sph1d.io import RunFiles

    config = load_config(args.source, nu=args.nu, n=args.n, t_end=args.t_end, overrides=args.set)
    files = RunFiles(args.outdir, config.name, overwrite=args.overwrite)  # checked before anything compiles
    try:
        code, message = _run_into(files, config, args)
    finally:
        placed = files.finish()
    if placed:
        print(f"  wrote        {', '.join(map(str, placed))}", file=sys.stdout if code == 0 else sys.stderr)
    if message:
        print(f"sph1d: {message}", file=sys.stderr)
    return code


def _run_into(files, config, args) -> tuple[int, str]:
    """Run ``config``, writing its snapshots, CSV and figure under the partial names of ``files``;
    -> (exit code, message for stderr)."""
    from sph1d.engine.simulation import RunInterrupted, Simulation, SimulationError
    from sph1d.io import OutputError, SnapshotWriter, write_particles_csv

    simulation = Simulation(config)
    writer = SnapshotWriter(files.h5, config)
    progress = _Progress(config, quiet=args.quiet)
    try:
        result = simulation.run(on_snapshot=writer.write, on_step=progress.step)
    except RunInterrupted as err:
        progress.close()
        number = 128 + int(getattr(signal, err.signal, signal.SIGINT))
        try:
            state = err.last_state
            if state.t > writer.last_t:
                writer.write(state, err.step)
            write_particles_csv(files.partial[".csv"], state)
            writer.close(f"interrupted: {err}")
        except (OutputError, OSError) as failed:
            files.partial[".csv"].unlink(missing_ok=True)  # never a truncated table
            return number, f"{err}; then {failed}"
        return number, f"{err}; the snapshots and the state of that step are kept"
    except KeyboardInterrupt:  # a second Ctrl-C: at once
        progress.close()
        writer.close("interrupted: stopped by SIGINT during a step")
        raise
    except SimulationError as err:
        progress.close()
        writer.close(f"failed: {err}")
        return EXIT_RUN_FAILED, f"the run went bad: {err}; the snapshots written before are kept"
    except OutputError as err:
        progress.close()
        try:
            writer.close(f"failed: {err}")
        except OutputError:
            pass
        return EXIT_OUTPUT_FAILED, f"{err}; the snapshots written before are kept"
    progress.close()
    final = result.final
    try:
        write_particles_csv(files.partial[".csv"], final)
    except OSError as err:
        files.partial[".csv"].unlink(missing_ok=True)  # never a truncated table
        writer.close(f"failed: could not write the CSV: {err.strerror or err}")
        return EXIT_OUTPUT_FAILED, f"could not write {files.final['.csv']}: {err.strerror or err}"
    writer.close("complete")
    try:
        _summary(simulation, result, config, files, draw=not args.no_plot)
    except OSError as err:
        return EXIT_OUTPUT_FAILED, f"could not write {files.final['.png']}: {err.strerror or err}"
    return 0, ""


def _summary(simulation, result, config, files, draw: bool) -> None:
    """Print the run's summary and its errors against the exact or reference solution; draw the figure."""
    comparison = simulation.comparison()
    shown = result.snapshots[1:]  # every output time, as the paper draws several times on one plot
    profiles = comparison.profiles([s.t for s in shown]) if comparison is not None else []
    final, b = result.final, result.balance
    print(f"{config.name}: {config.particles.n} particles, nu = {config.geometry.nu}, t = {final.t:g}")
    s = config.sph
    print(f"  scheme       {s.scheme}: {s.formulation}, {s.viscosity} viscosity, conductivity {s.conductivity:g}, "
          f"{simulation.energy_update} energy update")
    print(f"  steps        {result.steps}")
    print(f"  wall time    {result.wall_time:.2f} s")
    print(f"  mass change  {b.mass_change:.3e}")
    if result.energy_uses:
        work = f" (boundary work {b.work:.6g})" if b.work else ""
        print(f"  energy       {b.energy_imbalance:+.3e} relative imbalance{work}")
    for state, profile in zip(shown, profiles):
        error = simulation.compare(state, profile)[2]
        at = f" at t = {state.t:g}" if len(shown) > 1 else ""
        print(f"  L1(rho)      {error:.4e} against the {comparison.label}{at}")
    if draw:
        from sph1d.plotting import profile_figure

        several = len(shown) > 1
        states = [(s, f"SPH, N = {config.particles.n}" + (f", t = {s.t:g}" if several else "")) for s in shown]
        references = [(p, comparison.label) for p in profiles]
        fig = profile_figure(states, references, title=f"{config.name}, t = {final.t:g}" if not several else config.name,
                             xlabel="x" if config.geometry.nu == 0 else "r")
        fig.savefig(files.partial[".png"])


def cmd_exact(args) -> int:
    import numpy as np

    from sph1d.io import write_profile_csv
    from sph1d.model.initial import initial_state
    from sph1d.model.setup import build_eos
    from sph1d.problems import get_problem

    config = load_config(args.problem, nu=args.nu, overrides=args.set)
    solver = get_problem(config.problem.name).exact_solution(config, initial_state(config, build_eos(config)))
    if solver is None:
        raise ConfigError(f"problem {config.problem.name!r} (nu = {config.geometry.nu}) has no exact solution; try 'sph1d reference'")
    if args.points < 2:
        raise ConfigError(f"-n {args.points}: at least 2 points are needed")
    g = config.geometry
    solution = solver(np.linspace(g.r_min, g.r_max, args.points), args.t)
    write_profile_csv(args.output or sys.stdout, solution)
    print(f"# exact {solver.name} solution at t = {args.t:g}", file=sys.stderr)
    for key, value in solution.jumps.items():
        print(f"#   {key:<24} r = {value:.10g}", file=sys.stderr)
    for key, value in solution.info.items():
        print(f"#   {key:<24} {value:.10g}", file=sys.stderr)
    return 0


def cmd_converge(args) -> int:
    from sph1d.problems import get_problem
    from sph1d.verify.studies import convergence_study, write_convergence_csv

    config = load_config(args.problem, nu=args.nu, t_end=args.t_end, overrides=args.set)
    problem = get_problem(config.problem.name)
    n0_default, levels_default = getattr(problem, "CONVERGENCE", (max(10, config.particles.n // 4), 4))
    n0 = args.n0 or n0_default
    levels = args.levels or levels_default
    schemes = ()
    if args.grid_schemes is not None:
        from sph1d.reference import SCHEMES

        schemes = tuple(args.grid_schemes) or tuple(SCHEMES)
        unknown = [s for s in schemes if s not in SCHEMES]
        if unknown:
            raise ConfigError(f"--grid-schemes: unknown {', '.join(unknown)}; known: {', '.join(SCHEMES)}")
    result = convergence_study(config, n0=n0, levels=levels, against=args.against, grid_schemes=schemes)
    outdir = Path(args.outdir)
    write_convergence_csv(outdir / "convergence.csv", result)
    from sph1d.plotting import error_figure

    errors = {"SPH": result.l1, **result.grid_errors}
    fig = error_figure(result.spacing, errors, title=f"{config.name}: L1(ρ) against the {result.reference_label}")
    fig.savefig(outdir / "convergence.png")
    print(f"{config.name}: L1(rho) against the {result.reference_label}")
    print(f"  {'N':>7} {'L1(rho)':>12} {'order':>7} {'steps':>8} {'wall s':>8} {'energy':>10}")
    for k, run in enumerate(result.runs):
        order = f"{result.orders[k]:7.3f}" if k < len(result.orders) else " " * 7
        print(f"  {run.n:>7} {result.l1[k]:>12.4e} {order} {run.steps:>8} {run.wall_time:>8.2f} {run.energy_imbalance:>+10.2e}")
    for scheme, values in result.grid_errors.items():
        print(f"  {scheme:<10} " + " ".join(f"{v:.3e}" for v in values))
    print(f"  wrote {outdir / 'convergence.csv'}, {outdir / 'convergence.png'}")
    return 0


def cmd_paper(args) -> int:
    from sph1d.verify.paper import build_report

    if not 0.0 < args.scale <= 1.0:
        raise ConfigError(f"--scale {args.scale!r} must be in (0, 1]")
    sections, total = build_report(args.outdir, scale=args.scale)
    for section in sections:
        print(f"{section.title}  ({section.seconds:.0f} s)")
        for what, paper, ours, comment in section.rows:
            print(f"  {what:<44} paper: {paper:<26} sph1d: {ours}" + (f"  ({comment})" if comment else ""))
    print(f"wrote {Path(args.outdir) / 'report.md'}, {Path(args.outdir) / 'report.html'} in {total:.0f} s")
    return 0


def cmd_reference(args) -> int:
    from sph1d.io import write_profile_csv
    from sph1d.model.setup import physical_setup
    from sph1d.verify.comparison import ReferenceComparison, supports_reference

    config = load_config(args.problem, nu=args.nu, t_end=args.t_end, overrides=args.set)
    setup = physical_setup(config)
    bounds = (setup.left, setup.right)
    if not supports_reference(config, bounds, setup.eos):
        raise ConfigError("the grid reference solver supports walls, the centre and pistons with an ideal or isothermal gas")
    cells = args.n or config.problem.reference_cells
    profile = ReferenceComparison(config, bounds, setup.eos, cells, args.scheme).profiles([config.time.t_end])[0]
    write_profile_csv(args.output or sys.stdout, profile)
    print(f"# reference solution ({args.scheme}, {cells} cells) at t = {profile.t:g}", file=sys.stderr)
    return 0


class _Progress:
    """A progress bar over simulated time (tqdm, shown after 1 s, on a terminal only)."""

    def __init__(self, config, quiet: bool):
        self.bar = None
        if quiet or not sys.stderr.isatty():
            return
        from tqdm import tqdm

        self.bar = tqdm(total=config.time.t_end - config.time.t_start, delay=1.0, unit="t", file=sys.stderr,
                        bar_format="{l_bar}{bar}| t {n:.4g}/{total:.4g} [{elapsed}<{remaining}{postfix}]")

    def step(self, state, dt, step) -> None:
        if self.bar is not None:
            self.bar.update(dt)
            if step % 50 == 0:
                self.bar.set_postfix_str(f"steps {step}, dt {dt:.2e}", refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


COMMANDS = {
    "list": cmd_list,
    "show-config": cmd_show_config,
    "run": cmd_run,
    "exact": cmd_exact,
    "converge": cmd_converge,
    "paper": cmd_paper,
    "reference": cmd_reference,
}
COMPILING = ("run", "converge", "paper", "reference")  # the commands that run compiled loops


if __name__ == "__main__":
    sys.exit(main())
