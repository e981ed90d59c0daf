"""Parameter sweeps: one problem over the Cartesian product (or the zip) of lists of config values.

A sweep varies any configuration keys (``section.key``, or ``n``, ``nu``,
``t_end`` for ``particles.n``, ``geometry.nu``, ``time.t_end``), each over a
list of values: every combination is one run (``zip``: the lists side by
side, the k-th value of each in run k).  The runs go to the study executor
(:mod:`sph1d.verify.executor`: local worker processes, or a Dask cluster).
Each run is keyed by a hash of its resolved configuration (:func:`run_key`).
With an output directory DIR:

- ``DIR/sweep.csv``: a row per run (:data:`COLUMNS`: the key, the varied values,
  L1(rho) against the exact or reference solution, the mass and energy balance,
  steps, wall time, status, message, the run's ``.h5``), rewritten atomically
  as each run ends, so a killed sweep keeps every finished row;
- ``DIR/runs/<key>.h5``: each run's snapshots and resolved configuration;
- ``DIR/sweep.png``: L1(rho) against each varied key (a panel a key, a line per
  combination of the others).

A sweep run again into the same DIR reuses the complete rows of runs whose
key it still has, and runs the failed and missing ones.  A sweep can be a
TOML file: a configuration with a ``[sweep]`` table (``zip``, and ``[sweep.vary]``
mapping keys to lists, e.g. ``sph.alpha = [0.5, 1.0, 2.0]``).
"""

from __future__ import annotations

import csv
import hashlib
import itertools
import math
import os
import tempfile
import tomllib
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

from sph1d.config import (Config, ConfigError, _toml_value, apply_overrides, parse_override, read_toml, to_toml,
                          update_from_dict)
from sph1d.problems import check, config_from_data, default_config, is_file_name
from sph1d.verify.executor import make_executor
from sph1d.verify.studies import warm_up

ALIASES = {"n": "particles.n", "nu": "geometry.nu", "t_end": "time.t_end"}
RESULTS = ("l1_rho", "mass_change", "energy_imbalance", "steps", "wall_time", "status", "message", "h5", "compared_with")
COLUMNS = ("key", "<the varied keys>", *RESULTS)
TABLE, FIGURE, RUNS = "sweep.csv", "sweep.png", "runs"
COMPLETE, FAILED = "complete", "failed"


@dataclass
class SweepRun:
    """One run of a sweep: its key, the values it was given, its resolved configuration."""

    key: str
    values: dict[str, Any]
    config: Config


@dataclass
class SweepTask:
    """What a worker is sent: the run's key, its configuration, where its ``.h5`` goes (or None)."""

    key: str
    config: Config
    runs_dir: str | None


def run_key(config: Config) -> str:
    """A hash of the resolved configuration (its TOML without comments): the run's name and identity."""
    return hashlib.blake2b(to_toml(config, comments=False).encode(), digest_size=8).hexdigest()


def canonical_key(key: str) -> str:
    """``n``, ``nu``, ``t_end`` as their ``section.key``; any other key as given."""
    return ALIASES.get(key, key)


def parse_vary(text: str) -> tuple[str, list]:
    """'KEY=V1,V2,...' -> (section.key, [values]); each value a TOML literal as in ``--set``
    (the list is read as one TOML array, so lists and quoted strings may hold commas)."""
    if "=" not in text:
        raise ConfigError(f"--vary {text!r}: expected KEY=V1,V2,...")
    key, raw = (part.strip() for part in text.split("=", 1))
    try:
        values = tomllib.loads(f"v = [{raw}]")["v"]
    except tomllib.TOMLDecodeError:
        values = [parse_override(f"{key}={part}")[1] for part in raw.split(",")]
    if not key or not values:
        raise ConfigError(f"--vary {text!r}: expected KEY=V1,V2,... with at least one value")
    return canonical_key(key), values


def read_sweep_table(table: Any, source: str) -> tuple[dict[str, list], bool]:
    """The ``[sweep]`` table of a TOML file -> (vary, zip); nested tables of ``vary`` are dotted keys."""
    if not isinstance(table, dict):
        raise ConfigError(f"{source}: [sweep] must be a table")
    unknown = sorted(set(table) - {"vary", "zip"})
    if unknown:
        raise ConfigError(f"{source}: unknown key(s) sweep.{', sweep.'.join(unknown)}; [sweep] has: vary, zip")
    paired = table.get("zip", False)
    if not isinstance(paired, bool):
        raise ConfigError(f"{source}: sweep.zip = {paired!r}: expected true or false")
    vary: dict[str, list] = {}

    def flatten(prefix, values):
        if not isinstance(values, dict):
            raise ConfigError(f"{source}: sweep.vary must be a table of KEY = [values]")
        for key, value in values.items():
            dotted = f"{prefix}.{key}" if prefix else key
            if isinstance(value, dict):
                flatten(dotted, value)
            elif isinstance(value, list) and value:
                vary[canonical_key(dotted)] = value
            else:
                raise ConfigError(f"{source}: sweep.vary.{dotted} = {value!r}: expected a non-empty list of values")

    flatten("", table.get("vary", {}))
    return vary, paired


def load_sweep(source: str, *, nu=None, n=None, t_end=None, overrides=()) -> tuple[Config, dict[str, list], bool]:
    """A problem name or a TOML file (which may hold a ``[sweep]`` table) -> (base config, vary, zip),
    resolved as ``sph1d run`` resolves it: the problem, the file, then ``n``, ``t_end``, ``overrides``."""
    vary, paired = {}, False
    if is_file_name(source):
        data = read_toml(source)
        if "sweep" in data:
            vary, paired = read_sweep_table(data.pop("sweep"), source)
        config = config_from_data(data, source, nu)
    else:
        config = default_config(source, nu)
    extra = [f"particles.n={n}"] if n is not None else []
    extra += [f"time.t_end={t_end!r}"] if t_end is not None else []
    return _with_overrides(config, [*extra, *overrides]), vary, paired


def _with_overrides(config: Config, overrides) -> Config:
    config = apply_overrides(config, list(overrides))
    check(config)
    return config


def plan(config: Config, vary: dict[str, list], zip: bool = False) -> list[SweepRun]:
    """The runs of a sweep: each combination of the values (or their zip), resolved and checked.

    A key's values are set over ``config`` as one layer (a scheme named there first); an invalid
    value raises ConfigError naming the key and value, before anything runs.
    """
    if not vary:
        raise ConfigError("a sweep needs at least one --vary KEY=V1,V2,... (or a [sweep.vary] table)")
    keys = list(vary)
    lists = [list(vary[key]) for key in keys]
    if zip:
        lengths = {key: len(values) for key, values in vary.items()}
        if len(set(lengths.values())) > 1:
            raise ConfigError(f"--zip: the lists must have the same length, not {lengths}")
        combinations = list(map(tuple, itertools.zip_longest(*lists)))
    else:
        combinations = list(itertools.product(*lists))
    runs, seen = [], {}
    for combination in combinations:
        values = dict(itertools.zip_longest(keys, combination))
        nested: dict[str, dict] = {}
        for dotted, value in values.items():
            section, _, key = dotted.partition(".")
            nested.setdefault(section, {})[key] = value
        resolved = update_from_dict(config, nested, "--vary")
        check(resolved)
        key = run_key(resolved)
        if key in seen:
            raise ConfigError(f"the sweep has the same run twice: {seen[key]} and {values}")
        seen[key] = values
        runs.append(SweepRun(key, values, resolved))
    return runs


def run_row(task: SweepTask) -> dict[str, Any]:
    """One run of a sweep (in a worker): its results, its snapshots written to ``runs_dir/<key>.h5``."""
    from sph1d.engine.simulation import Simulation
    from sph1d.io import OutputError, RunFiles, SnapshotWriter

    simulation = Simulation(task.config)
    files = RunFiles(task.runs_dir, task.key, overwrite=True) if task.runs_dir else None
    try:
        writer = SnapshotWriter(files.h5, task.config) if files else None
        try:
            result = simulation.run(on_snapshot=writer.write if writer else None)
            compared = simulation.compare(result.final)
        except Exception as err:
            if writer:
                try:
                    writer.close(f"failed: {err}")
                except OutputError:
                    pass
            raise
        if writer:
            writer.close(COMPLETE)
    finally:
        if files:
            files.finish()
    balance = result.balance
    return {
        "l1_rho": compared[2] if compared else math.nan,
        "mass_change": balance.mass_change,
        "energy_imbalance": balance.energy_imbalance if result.energy_uses else math.nan,
        "steps": result.steps,
        "wall_time": result.wall_time,
        "compared_with": compared[0].label if compared else "",
    }


def sweep(config: Config | str, vary: dict[str, list] | None = None, *, zip: bool = False, scheduler: str | None = None,
          workers: int | None = None, outdir: str | Path | None = None, overrides=(), plot: bool = True,
          progress: bool = True) -> list[dict[str, Any]]:
    """Run a sweep; returns its table: a list of records (dicts), one per run in the sweep's order.

    Parameters
    ----------
    config : Config, or a problem name or TOML file (whose ``[sweep]`` table is read, ``vary`` adding to it)
    vary : {key: [values]}; a key is ``section.key`` or ``n``, ``nu``, ``t_end``
    zip : the lists side by side instead of their Cartesian product
    scheduler : a Dask scheduler address (default ``$SPH1D_SCHEDULER``); None: local worker processes
    workers : local worker processes (default one per core; 1 runs them one after another in this process)
    outdir : DIR for sweep.csv, sweep.png and runs/ (None: no files, nothing resumed)
    overrides : 'section.key=value' settings over a problem or file given by name

    Each record holds ``key``, the varied values under their keys, and
    ``l1_rho``, ``mass_change``, ``energy_imbalance``, ``steps``, ``wall_time``,
    ``status`` ('complete' or 'failed'), ``message``, ``h5`` (relative to DIR)
    and ``compared_with``.
    """
    file_vary, paired = {}, zip
    if isinstance(config, str):
        config, file_vary, file_zip = load_sweep(config, overrides=overrides)
        paired = zip or file_zip
    elif overrides:
        config = _with_overrides(config, overrides)
    vary = {**file_vary, **{canonical_key(k): list(v) for k, v in (vary or {}).items()}}
    runs = plan(config, vary, paired)
    keys = list(vary)
    directory = Path(outdir) if outdir is not None else None
    rows: dict[str, dict] = {}
    if directory is not None:
        (directory / RUNS).mkdir(parents=True, exist_ok=True)
        earlier = read_table(directory / TABLE)
        rows = {run.key: earlier[run.key] for run in runs if earlier.get(run.key, {}).get("status") == COMPLETE}
    todo = sorted((run for run in runs if run.key not in rows), key=_cost, reverse=True)  # the longest first
    if todo:
        with make_executor(scheduler, workers or min(len(todo), os.cpu_count() or 1),
                           warm=partial(warm_up, todo[0].config), progress=progress) as executor:
            runs_dir = str(directory / RUNS) if directory is not None else None
            tasks = [SweepTask(run.key, _worker_config(run.config, executor.workers, len(todo)), runs_dir)
                     for run in todo]
            for outcome in executor.outcomes(run_row, tasks, label="sweep"):
                run = todo[outcome.index]
                rows[run.key] = _result(run.key, outcome, directory)
                if directory is not None:
                    write_table(directory / TABLE, _records(runs, rows), keys)
    records = _records(runs, rows)
    if directory is not None:
        unchanged = not todo and list(earlier) == [run.key for run in runs] and (directory / FIGURE).exists()
        write_table(directory / TABLE, records, keys)
        if plot and not unchanged:  # a resumed sweep with nothing to run keeps its chart
            sweep_figure(records, keys, title=config.name).savefig(directory / FIGURE)
    return records


def _cost(run: SweepRun) -> float:
    """A run's expected cost, to send the longest first: particles x simulated time."""
    return run.config.particles.n * (run.config.time.t_end - run.config.time.t_start)


def _worker_config(config: Config, workers: int, runs: int) -> Config:
    """Side by side, a run takes one thread unless told otherwise (the results do not depend on it)."""
    if workers > 1 and runs > 1 and config.engine.threads == 0:
        config = config.copy()
        config.engine.threads = 1
    return config


def _result(key: str, outcome, directory: Path | None) -> dict[str, Any]:
    h5 = f"{RUNS}/{key}.h5"
    has_file = directory is not None and (directory / h5).exists()
    if outcome.ok:
        return {**outcome.value, "status": COMPLETE, "message": "", "h5": h5 if has_file else ""}
    return {"l1_rho": math.nan, "mass_change": math.nan, "energy_imbalance": math.nan, "steps": 0,
            "wall_time": math.nan, "status": FAILED, "message": f"{outcome.kind}: {outcome.message}",
            "h5": h5 if has_file else "", "compared_with": ""}


def _records(runs: list[SweepRun], rows: dict[str, dict]) -> list[dict[str, Any]]:
    return [{"key": run.key, **run.values, **{name: rows[run.key][name] for name in RESULTS}}
            for run in runs if run.key in rows]


# -- the table -----------------------------------------------------------------------------


def _cell(value) -> str:
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, dict, bool)):
        return _toml_value(value)
    return str(value)


def write_table(path: Path, records: list[dict], keys: list[str]) -> None:
    """DIR/sweep.csv: header key, the varied keys, then :data:`RESULTS`; written to a temporary file
    beside it and moved into place, so that a reader never sees half a table."""
    header = ["key", *keys, *RESULTS]
    fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            writer = csv.writer(fh, lineterminator="\n")
            writer.writerow(header)
            for record in records:
                writer.writerow([_cell(record[name]) for name in header])
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def read_table(path: Path) -> dict[str, dict[str, Any]]:
    """The result columns of an earlier sweep.csv, by run key ({} if there is none)."""
    if not path.is_file():
        return {}
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        if reader.fieldnames is None or not {"key", *RESULTS} <= set(reader.fieldnames):
            raise ConfigError(f"{path} is not a sweep table (columns key, ..., {', '.join(RESULTS)})")
        rows = {}
        for row in reader:
            result = {name: row[name] for name in RESULTS}
            for name in ("l1_rho", "mass_change", "energy_imbalance", "wall_time"):
                result[name] = float(result[name])
            result["steps"] = int(result["steps"])
            rows[row["key"]] = result
        return rows


# -- the chart -----------------------------------------------------------------------------


def _short(key: str) -> str:
    return {"particles.n": "N", "geometry.nu": "ν", "sph.alpha": "α", "sph.beta": "β"}.get(key, key.split(".")[-1])


def sweep_figure(records: list[dict], keys: list[str], *, title: str = ""):
    """L1(rho) against each varied key: a panel a key, a line per combination of the other keys' values."""
    from sph1d.plotting import COLOURS, MARKERS, REFERENCE_DASHES, style

    with style() as Figure:
        fig = Figure(figsize=(4.2 * len(keys), 3.8))
        axes = fig.subplots(1, len(keys), squeeze=False)[0]
        for ax, key in zip(axes, keys):
            values = list(dict.fromkeys(_hashable(r[key]) for r in records))
            numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)
            position = {v: (float(v) if numeric else k) for k, v in enumerate(values)}
            others = [k for k in keys if k != key]
            groups: dict[tuple, list] = {}
            for record in records:
                groups.setdefault(tuple(_hashable(record[k]) for k in others), []).append(record)
            for g, (group, members) in enumerate(groups.items()):
                points = sorted((position[_hashable(r[key])], r["l1_rho"]) for r in members
                                if r["status"] == COMPLETE and math.isfinite(r["l1_rho"]))
                if not points:
                    continue
                label = ", ".join(f"{_short(k)} = {v}" for k, v in zip(others, group)) or "L1(ρ)"
                ax.plot(*zip(*points), marker=MARKERS[g % len(MARKERS)], linestyle=REFERENCE_DASHES[g % len(REFERENCE_DASHES)],
                        color=COLOURS[g % len(COLOURS)], label=label)
            if numeric and len(values) > 1 and min(values) > 0 and max(values) / min(values) >= 8:
                ax.set_xscale("log")
            if not numeric:
                ax.set_xticks(range(len(values)), [str(v) for v in values])
            if any(line.get_ydata().size for line in ax.get_lines()):
                ax.set_yscale("log")
                ax.legend(loc="best", fontsize="x-small")
            ax.set_xlabel(_short(key) if _short(key) != key else key)
            ax.set_ylabel("L1 error of ρ")
        if title:
            fig.suptitle(title)
        fig.tight_layout()
        return fig


def _hashable(value):
    return tuple(map(_hashable, value)) if isinstance(value, list) else value
