"""The command line, ``sph1d``: the only place that prints or exits.

    sph1d list [--schemes]              the built-in problems (the named schemes and their values)
    sph1d show-config PROBLEM [...]     its full annotated config (TOML), resolved as a run would
    sph1d run PROBLEM_OR_TOML [...]     run; write OUTDIR/<name>.h5, .csv, .png
    sph1d run --restart FILE.h5 [...]   continue a run from a snapshot of its file
    sph1d exact PROBLEM --t T [...]     the exact solution as a table
    sph1d converge PROBLEM [...]        L1(rho) and practical orders over resolutions
    sph1d sweep PROBLEM_OR_TOML --vary KEY=V1,V2,... [...]   a run per combination; DIR/sweep.csv, .png
    sph1d paper [-o DIR]                every figure and table of the paper, and a report
    sph1d reference PROBLEM [...]       the grid reference solution as a table
    sph1d info FILE.h5                  what a run's file holds: problem, config, snapshots, status, balance
    sph1d plot FILE.h5 [...]            draw a run's file against its solution (or animate its snapshots)
    sph1d cache info|clear              where the caches are and how big; empty them

Exit codes: 0 success, 2 bad input, 3 a run that went bad, 4 a file that
could not be written (or read), 128 + the signal's number for a run stopped by
SIGINT (130) or SIGTERM (143).
"""

from __future__ import annotations

import argparse
import gc
import logging
import signal
import sys
import time
from pathlib import Path

from sph1d.jit_cache import RARE_COLLECTION, nothing_compiled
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


def _times(text: str) -> list[float]:
    try:
        return [float(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of times, e.g. 0.1,0.2") from None


def _source_arg(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("source", metavar="PROBLEM_OR_TOML",
                        help="a built-in problem (sph1d list) or a TOML file (start from sph1d show-config custom)")


def _config_args(parser: argparse.ArgumentParser, n_help: str) -> None:
    parser.add_argument("-n", type=_integer, help=n_help)
    parser.add_argument("--nu", type=_nu, help="geometry: 0 planar, 1 cylindrical, 2 spherical")
    parser.add_argument("--t-end", type=float, help="end time")
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a config value (repeatable), e.g. --set sph.alpha=1.5")


EXAMPLES = {
    "": """examples:
  sph1d run sod --nu 2                 the spherical Riemann problem against its reference
  sph1d info out/sod_spherical.h5      what the run's file holds
  sph1d plot out/sod_spherical.h5 --animate sod.gif
  sph1d <command> -h                   the options and examples of a command""",
    "list": "examples:\n  sph1d list\n  sph1d list --schemes",
    "show-config": """examples:
  sph1d show-config sod --nu 2 > sod.toml     a file to edit, then: sph1d run sod.toml
  sph1d show-config noh --set sph.scheme=paper
  sph1d show-config my_problem.toml -n 4000""",
    "run": """examples:
  sph1d run sod                             writes out/sod.h5, .csv, .png
  sph1d run sod --nu 2 -n 600 --outputs 0.1,0.3
  sph1d run blast --set sph.xsph=0 --threads 2
  sph1d run my_problem.toml -o results -q""",
    "exact": """examples:
  sph1d exact sod --t-end 0.2 -o exact.csv   the table, and the wave positions on stdout
  sph1d exact sedov -n 200                   at the problem's end time""",
    "converge": """examples:
  sph1d converge sod --n0 100 --levels 4
  sph1d converge blast --grid-schemes         the paper's study, with the grid schemes""",
    "paper": ("examples:\n  sph1d paper --scale 0.1 -o quick     a quick look\n  sph1d paper -o paper\n"
              "  sph1d paper --schemes paper best -o both   the paper's scheme beside sph1d's best"),
    "sweep": """examples:
  sph1d sweep blast --vary sph.alpha=0.5,1,2 --vary n=500,1000 -o alpha_sweep
  sph1d sweep examples/blast_sweep.toml --scheduler tcp://127.0.0.1:8786""",
    "reference": """examples:
  sph1d reference sod --nu 2 -n 4000 -o ref.csv
  sph1d reference blast --scheme ppm > ppm.csv""",
    "info": "examples:\n  sph1d info out/sod.h5\n  sph1d info out/sod.h5 --config > again.toml   (then: sph1d run again.toml)",
    "plot": """examples:
  sph1d plot out/sod.h5                        every output time, to out/sod.plot.png
  sph1d plot out/sod.h5 --time 0.1 -o early.png
  sph1d plot out/sod.h5 --animate sod.gif      every snapshot (.gif, or .mp4 with ffmpeg)""",
}


def _executor_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="run on this Dask scheduler (tcp://host:port; default $SPH1D_SCHEDULER, else local processes)")
    parser.add_argument("--workers", type=_integer, help="local worker processes (default: one per core; 1: in this process)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="sph1d", description="1D planar, cylindrical and spherical gas dynamics by SPH",
                                     epilog=EXAMPLES[""], formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("-V", "--version", action="version", version=f"sph1d {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    listing = sub.add_parser("list", help="list the built-in problems")
    listing.add_argument("--schemes", action="store_true", help="list the named schemes (sph.scheme) and their values instead")

    show = sub.add_parser("show-config", help="print the annotated configuration of a problem or a TOML file, resolved")
    _source_arg(show)
    _config_args(show, "number of particles")

    run = sub.add_parser("run", help="run a problem or a TOML file")
    run.add_argument("source", metavar="PROBLEM_OR_TOML", nargs="?",
                     help="a built-in problem (sph1d list) or a TOML file (start from sph1d show-config custom)")
    _config_args(run, "number of particles")
    run.add_argument("--outputs", type=_times, metavar="T1,T2,...", help="output times (time.outputs), e.g. 0.1,0.2")
    run.add_argument("--threads", type=_integer, metavar="K", help="threads (engine.threads; 0: all cores from "
                     "engine.parallel_from particles)")
    run.add_argument("--restart", metavar="FILE.h5", help="continue the run of FILE.h5 from its last snapshot "
                     "(or --restart-time); --t-end may take it further")
    run.add_argument("--restart-time", type=float, metavar="T0", help="with --restart: the snapshot at time T0")
    run.add_argument("-o", "--outdir", help="output directory (default: out; with --restart: FILE's directory)")
    run.add_argument("--no-plot", action="store_true", help="do not draw the PNG figure")
    run.add_argument("--overwrite", action="store_true",
                     help="replace an earlier run's files of the same name (when this run ends)")
    run.add_argument("-q", "--quiet", action="store_true", help="no progress bar, summary only")

    exact = sub.add_parser("exact", help="write the exact solution of a problem as a table r,rho,u,p,e")
    exact.add_argument("problem", help="a built-in problem with an exact solution (sod, sedov, noh, guderley, ...)")
    exact.add_argument("--t-end", "--t", dest="t", type=float, metavar="T", help="time (default: the problem's end time)")
    exact.add_argument("--nu", type=_nu, help="geometry")
    exact.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="config override")
    exact.add_argument("-n", "--points", type=_integer, default=1000, help="number of points (default 1000)")
    exact.add_argument("-o", "--output", help="CSV file (default: stdout)")

    conv = sub.add_parser("converge", help="a convergence study: L1(rho) and practical orders at N0 * 2^(k-1)")
    conv.add_argument("problem", metavar="PROBLEM_OR_TOML", help="a built-in problem or a TOML file")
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
    _executor_args(conv)

    sweep = sub.add_parser("sweep", help="run a problem over combinations of config values; write DIR/sweep.csv, .png")
    sweep.add_argument("source", metavar="PROBLEM_OR_TOML", help="a problem, or a TOML file (with a [sweep] table)")
    sweep.add_argument("--vary", action="append", default=[], metavar="KEY=V1,V2,...",
                       help="values of a key (repeatable; n, nu, t_end or section.key; each value a TOML literal)")
    sweep.add_argument("--zip", action="store_true", help="the lists side by side, not their Cartesian product")
    _config_args(sweep, "number of particles (unless varied)")
    sweep.add_argument("-o", "--outdir", default="sweep", help="output directory (default: sweep); a rerun resumes")
    sweep.add_argument("--no-plot", action="store_true", help="do not draw sweep.png")
    sweep.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    _executor_args(sweep)

    paper = sub.add_parser("paper", help="reproduce every figure and table of Zubov & Lebedev; write report.md/.html")
    paper.add_argument("-o", "--outdir", default="paper", help="output directory (default: paper)")
    paper.add_argument("--scale", type=float, default=1.0, help="multiply every particle count (e.g. 0.1 for a quick look)")
    paper.add_argument("--schemes", nargs="+", metavar="SCHEME",
                       help="run every problem with each of these named schemes, side by side in every table and figure "
                            "(e.g. paper best; sph1d list --schemes); default: the problems' own configuration")
    _executor_args(paper)

    ref = sub.add_parser("reference", help="write the grid reference solution of a problem as a table r,rho,u,p,e")
    ref.add_argument("problem", metavar="PROBLEM_OR_TOML", help="a built-in problem or a TOML file")
    _config_args(ref, "number of cells (default: problem.reference_cells)")
    ref.add_argument("--scheme", default="lagrange2", help="godunov, muscl, ppm, lagrange1 or lagrange2 (default lagrange2)")
    ref.add_argument("-o", "--output", help="CSV file (default: stdout, its header comment included)")

    info = sub.add_parser("info", help="describe a run's file: problem, configuration, snapshots, status, balance")
    info.add_argument("file", metavar="FILE.h5", help="a run's HDF5 file (sph1d run writes OUTDIR/<name>.h5)")
    info.add_argument("--config", action="store_true", help="print the run's whole configuration as TOML instead")

    plot = sub.add_parser("plot", help="draw a run's file against its exact or reference solution")
    plot.add_argument("file", metavar="FILE.h5", help="a run's HDF5 file (sph1d run writes OUTDIR/<name>.h5)")
    plot.add_argument("--time", type=float, action="append", metavar="T",
                      help="draw the snapshot nearest to T (repeatable; default: every output time)")
    plot.add_argument("-o", "--output", metavar="PNG", help="figure file (default: FILE.plot.png beside FILE.h5)")
    plot.add_argument("--animate", metavar="OUT.gif|mp4", help="write an animation of every snapshot instead")
    plot.add_argument("--no-reference", action="store_true", help="draw the particles alone")

    cache = sub.add_parser("cache", help="where the caches (compiled loops, reference solutions) are and how big; empty them")
    cache.add_argument("action", choices=("info", "clear"), help="info: where and how big; clear: remove every entry")
    for name, command in sub.choices.items():
        command.epilog, command.formatter_class = EXAMPLES.get(name), argparse.RawDescriptionHelpFormatter
    return parser


def command() -> None:
    """The ``sph1d`` command: :func:`main` in a process of its own, and its exit code.

    The process lives for one command, so Python's cycle collector is made
    to run rarely (it walked numba's many objects again and again while the
    compiled loops loaded) and to skip, at exit, what is still alive
    (``gc.freeze``): together 0.2-0.3 s of a later ``sph1d run sod
    --no-plot`` (docs/speed.md section 4).  :func:`main` leaves the collector
    as it is: the tests call it in their own process.
    """
    gc.set_threshold(*RARE_COLLECTION)
    code = main()
    gc.freeze()
    sys.exit(code)


def main(argv: list[str] | None = None) -> int:
    """The commands of ``sph1d``: parse ``argv``, run the command, return its exit code."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s: %(message)s")
    args.cold = args.command in COMPILING and nothing_compiled()
    if args.cold:
        print("sph1d: first run of this version: compiling the SPH loops (once; a few minutes, cached afterwards) ...",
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
        from sph1d.reference.errors import ReferenceSolverError

        if isinstance(err, ReferenceSolverError):
            print(f"sph1d: the grid reference solution went bad: {err}", file=sys.stderr)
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
    from sph1d.stored import refuse_run_file

    refuse_run_file(args.source)
    config = load_config(args.source, nu=args.nu, n=args.n, t_end=args.t_end, overrides=args.set)
    print(to_toml(config, param_docs=parameter_docs(config.problem.name)))
    return 0


def cmd_run(args) -> int:
    from sph1d.io import RunFiles
    from sph1d.progress import CompileWatch
    from sph1d.stored import refuse_run_file

    started = time.perf_counter()
    restart = None
    if args.restart is not None:
        config, restart = _restart_point(args)
        outdir = args.outdir or Path(args.restart).parent
    elif args.source is None:
        raise ConfigError("sph1d run: give a problem, a TOML file or --restart FILE.h5")
    elif args.restart_time is not None:
        raise ConfigError("--restart-time needs --restart FILE.h5")
    else:
        refuse_run_file(args.source, restart=True)
        extra = ([f"time.outputs=[{','.join(map(repr, args.outputs))}]"] if args.outputs is not None else []) + \
                ([f"engine.threads={args.threads}"] if args.threads is not None else [])
        config = load_config(args.source, nu=args.nu, n=args.n, t_end=args.t_end, overrides=extra + args.set)
        outdir = args.outdir or "out"
    files = RunFiles(outdir, config.name, overwrite=args.overwrite)  # checked before anything compiles
    try:
        with CompileWatch(notice=not args.cold) as watch:
            code, message = _run_into(files, config, args, watch, started, restart)
    finally:
        placed = files.finish()
    if placed:
        print(f"  wrote        {', '.join(map(str, placed))}", file=sys.stdout if code == 0 else sys.stderr)
    if message:
        print(f"sph1d: {message}", file=sys.stderr)
    return code


def _restart_point(args):
    """-> (config, (RunFile, index of the snapshot)) for ``--restart FILE.h5`` (ConfigError if it cannot be)."""
    from sph1d.engine.restart import snapshot_index
    from sph1d.io import read_run

    given = [flag for flag, value in (("a problem", args.source), ("-n", args.n), ("--nu", args.nu), ("--set", args.set),
                                      ("--outputs", args.outputs), ("--threads", args.threads)) if value]
    if given:
        raise ConfigError(f"--restart takes the configuration from its file; {', '.join(given)} cannot be given with it "
                          "(--t-end can)")
    if not Path(args.restart).is_file():
        raise ConfigError(f"--restart {args.restart}: no such file")
    run_file = read_run(args.restart)
    k = snapshot_index(run_file, args.restart_time)
    config = run_file.config
    if args.t_end is not None:
        config.time.t_end = args.t_end
    return config, (run_file, k)


def _run_into(files, config, args, watch, started: float, restart=None) -> tuple[int, str]:
    """Run ``config`` (or continue ``restart``, a run file and the index of a snapshot), writing its
    snapshots, CSV and figure under the partial names of ``files``; -> (exit code, message for stderr)."""
    from sph1d.engine.simulation import RunInterrupted, Simulation, SimulationError
    from sph1d.io import OutputError, SnapshotWriter, write_particles_csv
    from sph1d.progress import RunBar
    from sph1d.provenance import Provenance

    if restart is None:
        simulation, origin = Simulation(config), ""
    else:
        run_file, k = restart
        simulation = Simulation.from_snapshot(run_file, time=run_file.snapshots[k].t, t_end=args.t_end)
        origin = f"{Path(args.restart).resolve()} at t = {run_file.snapshots[k].t!r}"
    provenance = Provenance(threads=simulation.stepper.threads, restarted_from=origin)
    writer = SnapshotWriter(files.h5, simulation.config, provenance=provenance, continues=restart)
    progress = RunBar(simulation.config.time.t_start if restart is None else run_file.snapshots[k].t,
                      simulation.config.time.t_end, quiet=args.quiet, watch=watch)
    compiled_before = watch.seconds
    setting_up = time.perf_counter() - started - compiled_before  # reading, checking, loading compiled code

    def on_snapshot(state, step):
        writer.write(state, step, simulation.checkpoint())

    try:
        result = simulation.run(on_snapshot=on_snapshot, on_step=progress.step)
    except RunInterrupted as err:
        progress.close()
        number = 128 + int(getattr(signal, err.signal, signal.SIGINT))
        try:
            state = err.last_state
            if state.t > writer.last_t:
                writer.write(state, err.step, simulation.checkpoint())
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
        except OutputError as also:
            return EXIT_OUTPUT_FAILED, f"{err}; then {also}"
        return EXIT_OUTPUT_FAILED, f"{err}; the snapshots written before are kept"
    progress.close(result.steps)
    stepping = result.wall_time - (watch.seconds - compiled_before)  # the SPH steps, their compile left out
    final = result.final
    try:
        write_particles_csv(files.partial[".csv"], final)
    except OSError as err:
        files.partial[".csv"].unlink(missing_ok=True)  # never a truncated table
        writer.close(f"failed: could not write the CSV: {err.strerror or err}")
        return EXIT_OUTPUT_FAILED, f"could not write {files.final['.csv']}: {err.strerror or err}"
    try:
        writer.close("complete")
        kept = None
    except OutputError as err:  # the snapshots are all there, in the folder beside the file
        kept = err
    failed = _summary(simulation, result, config, files, draw=not args.no_plot, quiet=args.quiet,
                      clock=(started, setting_up, stepping, watch))
    if kept is not None:
        return EXIT_OUTPUT_FAILED, str(kept)
    if failed is not None:
        return EXIT_OUTPUT_FAILED, f"could not write {files.final['.png']}: {failed.strerror or failed}"
    return 0, ""


def _summary(simulation, result, config, files, draw: bool, quiet: bool, clock) -> OSError | None:
    """Compare with the exact or reference solution, draw the figure, print the run's summary;
    returns the error of a figure that could not be written."""
    from sph1d.progress import TimeBar, process_age
    from sph1d.reference.errors import ReferenceSolverError
    from sph1d.verify.comparison import why_not_compared

    started, setting_up, stepping, watch = clock
    comparison = simulation.comparison()
    shown = result.snapshots[1:]  # every output time, as the paper draws several times on one plot
    compiled, t0 = watch.seconds, time.perf_counter()
    ends = (simulation.scheme.left, simulation.scheme.right)
    uncompared = "" if comparison is not None else why_not_compared(config, ends, simulation.eos)
    profiles, solving = [], ""
    try:
        if comparison is not None and comparison.kind == "reference":
            bar = TimeBar(config.time.t_start, max(s.t for s in shown), comparison.label, quiet=quiet)
            try:
                profiles = comparison.profiles([s.t for s in shown], on_step=bar)
            finally:
                bar.close()
            solving = "reference solution" + ("" if bar.steps else " (from the cache)")
        elif comparison is not None:
            profiles = comparison.profiles([s.t for s in shown])
            solving = "exact solution"
    except (ReferenceSolverError, ValueError) as err:  # the run is good; only its yardstick failed
        comparison, profiles, uncompared = None, [], f"the reference solution failed: {err}"
    errors = [simulation.compare(state, profile)[2] for state, profile in zip(shown, profiles)]
    comparing = time.perf_counter() - t0 - (watch.seconds - compiled)
    failed = None
    if draw:
        from sph1d.stored import run_figure

        try:
            run_figure(config, shown, profiles, comparison.label if comparison else "").savefig(files.partial[".png"])
        except OSError as err:
            failed = err
    command = time.perf_counter() - started
    total = process_age()
    final, b = result.final, result.balance
    print(f"{config.name}: {config.particles.n} particles, nu = {config.geometry.nu}, t = {final.t:g}")
    if result.snapshots[0].t > config.time.t_start:
        print(f"  restarted    from t = {result.snapshots[0].t:g}")
    s = config.sph
    print(f"  scheme       {s.scheme}: {s.formulation}, {s.viscosity} viscosity, conductivity {s.conductivity:g}, "
          f"{simulation.energy_update} energy update")
    print(f"  steps        {result.steps}")
    parts = [f"start-up {total - command:.1f} s"]
    parts += [f"compiling {watch.seconds:.1f} s"] if watch.seconds >= 0.05 else []
    parts += [f"{solving} {comparing:.1f} s"] if solving else []
    parts.append(f"set-up {setting_up:.1f} s")
    parts.append(f"files{' and figure' if draw else ''} {command - setting_up - stepping - watch.seconds - comparing:.1f} s")
    print(f"  wall time    {stepping:.2f} s of SPH steps; {total:.2f} s in all ({', '.join(parts)})")
    print(f"  mass change  {b.mass_change:.3e}")
    if result.energy_uses:
        work = f" (boundary work {b.work:.6g})" if b.work else ""
        print(f"  energy       {b.energy_imbalance:+.3e} relative imbalance{work}")
    for state, error in zip(shown, errors):
        at = f" at t = {state.t:g}" if len(shown) > 1 else ""
        print(f"  L1(rho)      {error:.4e} against the {comparison.label}{at}")
    if uncompared:
        print(f"  L1(rho)      no comparison: {uncompared}")
    return failed


def cmd_exact(args) -> int:
    import numpy as np

    from sph1d.io import write_profile_csv
    from sph1d.model.initial import initial_state
    from sph1d.model.setup import build_eos
    from sph1d.problems import get_problem
    from sph1d.stored import finite_points

    config = load_config(args.problem, nu=args.nu, overrides=args.set)
    _output_file(args.output)
    solver = get_problem(config.problem.name).exact_solution(config, initial_state(config, build_eos(config)))
    if solver is None:
        raise ConfigError(f"problem {config.problem.name!r} (nu = {config.geometry.nu}) has no exact solution; try 'sph1d reference'")
    if args.points < 2:
        raise ConfigError(f"-n {args.points}: at least 2 points are needed")
    g = config.geometry
    t = config.time.t_end if args.t is None else args.t
    try:
        solution, omitted = finite_points(solver(np.linspace(g.r_min, g.r_max, args.points), t))
    except ValueError as err:  # a time the solution does not have
        raise ConfigError(f"--t {t!r}: {err}") from None
    lines = [f"exact {solver.name} solution at t = {t:g}"]
    lines += [f"  {key:<29} r = {value:.10g}" for key, value in solution.jumps.items()]
    lines += [f"  {key:<29} {value:.10g}" for key, value in solution.info.items()]
    lines += omitted
    write_profile_csv(args.output or sys.stdout, solution, comments=lines)
    if args.output:
        print("\n".join(lines))
        print(f"wrote {args.output}")
    return 0


def cmd_converge(args) -> int:
    from sph1d.problems import get_problem
    from sph1d.verify.studies import convergence_study, write_convergence_csv

    config = load_config(args.problem, nu=args.nu, t_end=args.t_end, overrides=args.set)
    problem = get_problem(config.problem.name)
    n0_default, levels_default = getattr(problem, "CONVERGENCE", (max(10, config.particles.n // 4), 4))
    n0 = n0_default if args.n0 is None else args.n0
    levels = levels_default if args.levels is None else args.levels
    schemes = ()
    if args.grid_schemes is not None:
        from sph1d.reference import SCHEMES

        schemes = tuple(args.grid_schemes) or tuple(SCHEMES)
        unknown = [s for s in schemes if s not in SCHEMES]
        if unknown:
            raise ConfigError(f"--grid-schemes: unknown {', '.join(unknown)}; known: {', '.join(SCHEMES)}")
    from sph1d.progress import StageBar

    progress = StageBar(f"converge {config.name}")
    try:
        result = convergence_study(config, n0=n0, levels=levels, against=args.against, grid_schemes=schemes,
                                   scheduler=args.scheduler, workers=args.workers, progress=False, stages=progress)
    finally:
        progress.close()
    outdir = Path(args.outdir)
    write_convergence_csv(outdir / "convergence.csv", result)
    from sph1d.plotting import error_figure

    errors = {"SPH": result.l1, **result.grid_errors}
    fig = error_figure(result.spacing, errors, title=f"{config.name}: L1(ρ) against the {result.reference_label}",
                       h_factor=config.sph.h_factor)
    fig.savefig(outdir / "convergence.png")
    print(f"{config.name}: L1(rho) against the {result.reference_label}")
    print(f"  {'N':>7} {'L1(rho)':>12} {'order':>7} {'steps':>8} {'wall s':>8} {'energy':>10}")
    for k, run in enumerate(result.runs):
        order = f"{result.orders[k]:7.3f}" if k < len(result.orders) else " " * 7
        print(f"  {run.n:>7} {result.l1[k]:>12.4e} {order} {run.steps:>8} {run.wall_time:>8.2f} {run.energy_imbalance:>+10.2e}")
    if result.grid_errors:
        from sph1d.verify.analysis import practical_orders

        print("  grid schemes at the same N (cells): L1(rho) and order")
        print(f"  {'N':>7} " + " ".join(f"{scheme:>19}" for scheme in result.grid_errors))
        grid_orders = {scheme: list(practical_orders(values)) for scheme, values in result.grid_errors.items()}
        for k, n in enumerate(result.n):
            cells = []
            for scheme, values in result.grid_errors.items():
                order = f"{grid_orders[scheme][k]:7.3f}" if k < len(grid_orders[scheme]) else " " * 7
                cells.append(f"{values[k]:>11.4e} {order}")
            print(f"  {n:>7} " + " ".join(cells))
    print(f"  wrote {outdir / 'convergence.csv'}, {outdir / 'convergence.png'}")
    return 0


def cmd_paper(args) -> int:
    from sph1d.verify.paper import build_report

    if not 0.0 < args.scale <= 1.0:
        raise ConfigError(f"--scale {args.scale!r} must be in (0, 1]")
    from sph1d.progress import StageBar

    progress = StageBar("paper")
    try:
        sections, total = build_report(args.outdir, scale=args.scale, scheduler=args.scheduler, workers=args.workers,
                                       progress=False, stages=progress, schemes=args.schemes)
    finally:
        progress.close()
    for section in sections:
        print(f"{section.title}  ({section.seconds:.0f} s)")
        for row in section.rows:
            quantity, paper, *ours, comment = row.cells()
            values = "; ".join(f"{name}: {value}" for name, value in zip(section.columns, ours))
            print(f"  {quantity:<44} paper: {paper:<26} {values}" + (f"  ({comment})" if comment else ""))
    print(f"wrote {Path(args.outdir) / 'report.md'}, {Path(args.outdir) / 'report.html'} in {total:.0f} s")
    return 0


def cmd_sweep(args) -> int:
    from sph1d.verify.sweep import FIGURE, TABLE, load_sweep, parse_vary, sweep

    config, vary, paired = load_sweep(args.source, nu=args.nu, n=args.n, t_end=args.t_end, overrides=args.set)
    vary.update(parse_vary(text) for text in args.vary)
    rows = sweep(config, vary, zip=paired or args.zip, scheduler=args.scheduler, workers=args.workers,
                 outdir=args.outdir, plot=not args.no_plot, progress=not args.quiet)
    keys = list(vary)
    print(f"{config.name}: {len(rows)} runs")
    print("  " + " ".join(f"{k:>14}" for k in keys) + f" {'L1(rho)':>11} {'energy':>10} {'steps':>7} {'wall s':>7}  status")
    for row in rows:
        print("  " + " ".join(f"{str(row[k]):>14}" for k in keys) + f" {row['l1_rho']:>11.4e} {row['energy_imbalance']:>+10.2e}"
              f" {row['steps']:>7} {row['wall_time']:>7.2f}  {row['status']} {row['message']}".rstrip())
    outdir = Path(args.outdir)
    print(f"  wrote {outdir / TABLE}" + ("" if args.no_plot else f", {outdir / FIGURE}") + f", {outdir / 'runs'}/")
    failed = sum(row["status"] != "complete" for row in rows)
    if failed:
        print(f"sph1d: {failed} of {len(rows)} runs failed (their rows say why); a rerun redoes them", file=sys.stderr)
        return EXIT_RUN_FAILED
    return 0


def cmd_reference(args) -> int:
    from sph1d.engine.preflight import check_ends_apart, check_grid_steps
    from sph1d.io import write_profile_csv
    from sph1d.model.setup import physical_setup
    from sph1d.reference import SCHEMES
    from sph1d.verify.comparison import ReferenceComparison, supports_reference

    config = load_config(args.problem, nu=args.nu, t_end=args.t_end, overrides=args.set)
    _output_file(args.output)
    if args.scheme not in SCHEMES:
        raise ConfigError(f"--scheme {args.scheme!r} is not one of {', '.join(SCHEMES)}")
    cells = config.problem.reference_cells if args.n is None else args.n
    if cells < 10:
        raise ConfigError(f"-n {cells}: at least 10 cells are needed")
    setup = physical_setup(config)
    bounds = (setup.left, setup.right)
    if not supports_reference(config, bounds, setup.eos):
        raise ConfigError("the grid reference solver supports walls, the centre and pistons with an ideal or isothermal gas")
    from sph1d.progress import TimeBar

    check_ends_apart(config, setup.left, setup.right)
    check_grid_steps(config, cells)
    comparison = ReferenceComparison(config, bounds, setup.eos, cells, args.scheme)
    bar = TimeBar(config.time.t_start, config.time.t_end, comparison.label)
    try:
        profile = comparison.profiles([config.time.t_end], on_step=bar)[0]
    finally:
        bar.close()
    comment = f"reference solution ({args.scheme}, {cells} cells) of {config.name} at t = {profile.t:g}"
    write_profile_csv(args.output or sys.stdout, profile, comments=[comment])
    if args.output:
        print(f"{comment}\nwrote {args.output}")
    return 0


def cmd_cache(args) -> int:
    from sph1d import caches

    if args.action == "info":
        for cache in caches.caches():
            note = f"  ({cache.note})" if cache.note else ""
            print(f"{cache.name:<24} {cache.directory}{note}")
            print(f"{'':<24} {len(cache.entries)} entries, {cache.files} files, {cache.size / 1e6:.1f} MB")
        return 0
    for cache, files, size in caches.clear():
        print(f"{cache.name:<24} {cache.directory}: removed {files} files, {size / 1e6:.1f} MB")
    return 0


def _output_file(path: str | None) -> None:
    """Refuse (ConfigError) an -o that is a directory or lies in no directory."""
    if path is None:
        return
    if Path(path).is_dir():
        raise ConfigError(f"-o {path}: is a directory; give a file name")
    if not Path(path).parent.is_dir():
        raise ConfigError(f"-o {path}: {Path(path).parent} is not a directory")


def cmd_info(args) -> int:
    from sph1d.stored import describe, read

    run = read(args.file)
    if args.config:
        print(to_toml(run.config, param_docs=parameter_docs(run.config.problem.name)))
    else:
        print(describe(run, args.file))
    return 0


def cmd_plot(args) -> int:
    from sph1d.progress import CompileWatch, TimeBar
    from sph1d.stored import animate, plot, read

    run = read(args.file)
    if args.animate and (args.time or args.output):
        raise ConfigError("--animate draws every snapshot into its own file: give it without --time and -o")
    bar = TimeBar(run.config.time.t_start, run.snapshots[-1].t, "grid reference solution")
    with CompileWatch(notice=not args.cold):
        try:
            if args.animate:
                target = animate(run, args.animate, reference=not args.no_reference, on_step=bar)
            else:
                target = args.output or str(Path(args.file).with_suffix(".plot.png"))
                plot(run, target, times=args.time, reference=not args.no_reference, on_step=bar)
        finally:
            bar.close()
    print(f"wrote {target}")
    return 0


COMMANDS = {
    "list": cmd_list,
    "show-config": cmd_show_config,
    "run": cmd_run,
    "exact": cmd_exact,
    "converge": cmd_converge,
    "paper": cmd_paper,
    "reference": cmd_reference,
    "info": cmd_info,
    "plot": cmd_plot,
    "sweep": cmd_sweep,
    "cache": cmd_cache,
}
COMPILING = ("run", "converge", "paper", "reference", "sweep")  # the commands that run compiled loops


if __name__ == "__main__":
    sys.exit(main())
