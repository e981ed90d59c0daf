"""Provenance of a run: which code, on which machine, from which command, when, and what it read.

Every HDF5 file of a run (:class:`sph1d.io.SnapshotWriter`) holds a
``/provenance`` group whose attributes are the record of :class:`Provenance`:

- the code: ``sph1d_version``, ``source_hash`` (of the package's source
  files, :func:`sph1d.jit_cache.source_hash`), ``git_commit`` and
  ``git_dirty`` where the package runs from a git work tree;
- the tools: ``python``, ``numpy``, ``numba``, ``h5py``, ``scipy`` versions;
- the machine and the command: ``host``, ``platform``, ``cpu``, ``threads``
  (the run's compiled loops), ``command`` (the command line);
- the run: ``start_time``, ``end_time`` (ISO 8601, UTC), ``wall_time`` (s),
  ``steps`` and ``warnings`` (every warning logged while the file was open);
- ``restarted_from``: the file and time a restarted run continued from
  (and the ``previous`` subgroup: that file's own provenance).

Tables a run reads from files (a piston's ``(t, U)`` CSV) are put into the
stored configuration as inline tables by :func:`embed_tables`, so that the
stored configuration reruns, and restarts, from anywhere.
"""

from __future__ import annotations

import copy
import datetime
import hashlib
import logging
import platform
import socket
import subprocess
import sys
import time
import warnings
from functools import lru_cache
from pathlib import Path

from sph1d._version import __version__
from sph1d.config import Config
from sph1d.jit_cache import PACKAGE, source_hash

TOOLS = ("numpy", "numba", "h5py", "scipy")


class Provenance:
    """The record of one run, started when made and finished by :meth:`finish`.

    Parameters
    ----------
    threads : int
        Threads of the run's compiled loops.
    command : sequence of str, optional
        The command line (default: ``sys.argv``).
    restarted_from : str, optional
        The file and time a restarted run continues from.

    While it is open (from here to :meth:`finish`) it collects every warning
    logged by sph1d or issued through :mod:`warnings`.
    """

    def __init__(self, threads: int = 1, command=None, restarted_from: str = ""):
        self.record: dict[str, str | int | float] = {
            "sph1d_version": __version__,
            "source_hash": _source_hash(),
            **git_state(PACKAGE),
            "python": platform.python_version(),
            **{name: _version_of(name) for name in TOOLS},
            "host": socket.gethostname(),
            "platform": platform.platform(),
            "cpu": cpu_model(),
            "threads": int(threads),
            "command": " ".join(sys.argv if command is None else command),
            "start_time": _now(),
            "restarted_from": restarted_from,
        }
        self.warnings: list[str] = []
        self._started = time.perf_counter()
        self._handler = _Collector(self.warnings)
        logging.getLogger("sph1d").addHandler(self._handler)
        self._showwarning = warnings.showwarning
        warnings.showwarning = self._show

    def _show(self, message, category, filename, lineno, file=None, line=None):
        self.warnings.append(f"{category.__name__}: {message}")
        self._showwarning(message, category, filename, lineno, file, line)

    def finish(self, steps: int) -> dict[str, str | int | float | list[str]]:
        """Stop collecting; the whole record with the end time, wall time, steps and warnings."""
        if self._handler is not None:
            logging.getLogger("sph1d").removeHandler(self._handler)
            if warnings.showwarning == self._show:
                warnings.showwarning = self._showwarning
            self._handler = None
            self.record.update(end_time=_now(), wall_time=time.perf_counter() - self._started, steps=int(steps))
        return {**self.record, "warnings": list(self.warnings)}


class _Collector(logging.Handler):
    """Keeps the text of every record of level WARNING or above."""

    def __init__(self, into: list[str]):
        super().__init__(logging.WARNING)
        self.into = into

    def emit(self, record):
        self.into.append(f"{record.levelname}: {record.getMessage()}")


@lru_cache(maxsize=1)
def _source_hash() -> str:
    return source_hash()


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def _version_of(module: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(module)
    except PackageNotFoundError:
        return "not installed"


@lru_cache(maxsize=4)
def git_state(path: Path = PACKAGE) -> dict[str, str]:
    """``git_commit`` of the work tree that holds ``path`` and ``git_dirty`` ('yes' if its sources differ
    from that commit); empty strings where it is not in a git work tree or git is missing."""
    def git(*args):
        done = subprocess.run(["git", "-C", str(path), *args], capture_output=True, text=True, timeout=10)
        return done.stdout.strip() if done.returncode == 0 else None

    try:
        commit = git("rev-parse", "HEAD")
        changed = git("status", "--porcelain", "--", ".") if commit else None
    except (OSError, subprocess.SubprocessError):
        commit = changed = None
    if not commit:
        return {"git_commit": "", "git_dirty": ""}
    return {"git_commit": commit, "git_dirty": "yes" if changed else "no"}


def cpu_model() -> str:
    """The CPU's model name (/proc/cpuinfo on Linux), else what the platform says."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def embed_tables(config: Config) -> tuple[Config, dict[str, dict]]:
    """A copy of ``config`` whose piston tables read from CSV files are inline ``[[t, U], ...]`` lists,
    and what was read: {field: {"source": absolute path, "sha256": of its bytes, "table": rows}}."""
    from sph1d.model.boundaries import boundary_from_config

    embedded = copy.deepcopy(config)
    tables = {}
    for side in ("left", "right"):
        setting = getattr(config.boundaries, f"{side}_velocity")
        if getattr(config.boundaries, side) != "piston" or not isinstance(setting, str) or setting == "problem":
            continue
        table = boundary_from_config(config, side).table
        setattr(embedded.boundaries, f"{side}_velocity", table)
        path = Path(setting)
        tables[f"boundaries.{side}_velocity"] = {"source": str(path.resolve()),
                                                 "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                                                 "table": table}
    return embedded, tables
