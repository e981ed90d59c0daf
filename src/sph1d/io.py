"""Files: HDF5 snapshots of a run, CSV tables of particles and profiles, and the safe handling of a
run's files.

HDF5 layout (one file per run)::

    /                      attrs: code_version, problem, config (resolved TOML), status
    /provenance            attrs: the code, tools, machine, command and times of the run
                           (sph1d.provenance); subgroup previous: the provenance of the
                           file a restarted run continued from
    /inputs/<field>        a table the run read from a file (a piston's t,U CSV), attrs
                           source, sha256; the config holds it inline
    /snapshots/000000      attrs: t, step; datasets position, velocity, density,
                           pressure, specific_internal_energy, sound_speed, mass,
                           smoothing_length, viscosity_switch (arrays deflate-compressed,
                           COMPRESSION; a file without viscosity_switch reads as 1)
    /snapshots/000000/restart   what the run needs besides the particles to continue
                           bit for bit from the snapshot (sph1d.engine.restart.Checkpoint):
                           attrs stepper, steps, particle_steps, work, limits, left, right
                           (the ends' path state); datasets: the stepper's arrays
    /snapshots/000001 ...

Restart: ``sph1d run --restart FILE.h5 [--restart-time T0] [--t-end T]`` or
``Simulation.from_snapshot(FILE.h5, time=T0, t_end=T).run()`` continues the
run from a snapshot (by default the last): the result is bit for bit the one
of the uninterrupted run with an output at T0.  The new file starts with
the snapshots up to T0 of the old one, so that it reads as the whole run.

Provenance: ``/provenance`` records the sph1d version, the hash of the
package's sources and the git commit, the Python, numpy, numba, h5py and
scipy versions, the command line, host, CPU, threads, start and end time,
wall time, steps and warnings (:mod:`sph1d.provenance`); a table read from
a file is stored inline in ``config`` and in ``/inputs``, so the stored
configuration reruns, and restarts, without that file.

While a run goes on, its file is an index: ``/snapshots/<k>`` are HDF5
external links to one file per snapshot in a hidden folder beside it
(``.<stem>-<token>.snapshots/``, named by the attribute ``snapshot_folder``).
Each snapshot's file, and each new index, is written under a temporary name
and renamed into place, so another process can read the run's file at any
moment with HDF5's default settings and always finds it whole (no lock to
meet), and a write that fails leaves every snapshot before it readable.
When the run ends, the snapshots are copied into the file itself and the
folder removed (:class:`SnapshotWriter`).  ``status`` says ``running``,
``complete``, ``interrupted: ...`` or ``failed: ...``.

A run's files ``<name>.h5``, ``.csv`` and ``.png`` are written under
partial names (``<name>.partial.h5``, ...) and moved into place together
when the run ends (:class:`RunFiles`): an earlier run's files are never
destroyed unless the caller allows it, and then only when the new run ends;
two runs cannot write one name at once.
"""

from __future__ import annotations

import csv
import errno
import fcntl
import json
import logging
import os
import resource
import secrets
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from sph1d._version import __version__
from sph1d.config import Config, ConfigError, from_toml_text, to_toml
from sph1d.engine.restart import Checkpoint
from sph1d.provenance import Provenance, embed_tables
from sph1d.state import STANDARD_NAMES, ParticleState

log = logging.getLogger(__name__)

PARTICLE_COLUMNS = ("r", "rho", "u", "p", "e", "m", "h")
PROFILE_COLUMNS = ("r", "rho", "u", "p", "e")
PROFILE_FIELDS = ("position", "density", "velocity", "pressure", "specific_internal_energy")
RUN_SUFFIXES = (".h5", ".csv", ".png")
SNAPSHOT_FOLDER_SUFFIX = ".snapshots"  # a run's folder of snapshot files, while it writes them
READER_PATIENCE = 30.0  # seconds a run that ends waits for readers of its file's earlier versions
LINKED_FOLDER = "snapshot_folder"  # the attribute of a run's file that names that folder
COMPRESSION = {"compression": "gzip", "compression_opts": 1, "shuffle": True}  # of a snapshot's arrays
SNAPSHOT_OVERHEAD = 256 * 1024  # bytes of HDF5 metadata allowed for beyond a snapshot's data


class OutputError(OSError):
    """A file of a run could not be written (a full disk, a vanished directory, ...)."""


class RunFiles:
    """The files OUTDIR/<name>.h5, .csv, .png of one run, written under partial names and moved into
    place by :meth:`finish`.

    Refuses (ConfigError, before anything is written) an output directory
    that is a file or cannot be created or written, a name whose file is a
    directory, and, unless ``overwrite``, any earlier file of that name
    (a partial file left by a killed run included).  Holds an exclusive lock
    (``OUTDIR/.<name>.lock``) from here to :meth:`finish`, so that a second
    run of the same name stops at once with a message.
    """

    def __init__(self, outdir: str | Path, name: str, *, overwrite: bool = False):
        self.outdir = Path(outdir)
        _writable_directory(self.outdir)
        self.final = {suffix: self.outdir / f"{name}{suffix}" for suffix in RUN_SUFFIXES}
        self.partial = {suffix: self.outdir / f"{name}.partial{suffix}" for suffix in RUN_SUFFIXES}
        for path in (*self.final.values(), *self.partial.values()):
            if path.is_dir():
                raise ConfigError(f"output file {path} is a directory; choose another -o or output.name")
        self._lock_path = self.outdir / f".{name}.lock"
        self._lock = _exclusive_lock(self._lock_path, f"another run is writing {self.final['.h5']}")
        earlier = [p for p in (*self.final.values(), *self.partial.values()) if p.exists()]
        if earlier and not overwrite:
            self._unlock()
            raise ConfigError(f"{', '.join(map(str, earlier))} exist (an earlier run); --overwrite replaces them "
                              "when this run ends, or choose another -o or output.name")
        for path in self.partial.values():
            remove_run_file(path)

    @property
    def h5(self) -> Path:
        """Where the snapshots go while the run writes them."""
        return self.partial[".h5"]

    def finish(self) -> list[Path]:
        """Move the partial files into place and release the lock; returns the files now in place.

        If the run wrote its HDF5 file, its files replace the earlier run's
        as a set (an earlier CSV or figure with no new one is removed);
        if it wrote nothing, nothing changes.
        """
        placed = []
        try:
            if self.partial[".h5"].exists():
                earlier = linked_folder(self.final[".h5"]) if self.final[".h5"].is_file() else None
                for suffix in RUN_SUFFIXES:
                    if self.partial[suffix].exists():
                        os.replace(self.partial[suffix], self.final[suffix])
                        placed.append(self.final[suffix])
                    else:
                        self.final[suffix].unlink(missing_ok=True)
                if earlier is not None:
                    shutil.rmtree(earlier, ignore_errors=True)
        finally:
            self._unlock()
        return placed

    def _unlock(self) -> None:
        if self._lock is not None:
            self._lock_path.unlink(missing_ok=True)  # while still holding it: see _exclusive_lock
            os.close(self._lock)
            self._lock = None


def _writable_directory(path: Path) -> None:
    """Create the output directory if need be; ConfigError if it is a file, cannot be made or written."""
    if path.exists() and not path.is_dir():
        raise ConfigError(f"output directory {path} is a file, not a directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise ConfigError(f"output directory {path} cannot be created: {err.strerror or err}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise ConfigError(f"output directory {path} is not writable")


def _exclusive_lock(path: Path, busy: str) -> int:
    """An exclusive, non-blocking flock on ``path`` (created if need be); ConfigError(busy) if held.

    The holder removes the file before releasing it, so a process that
    locked a file no longer at ``path`` retries on the new one.
    """
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as err:
            holder = os.read(fd, 32).decode(errors="replace").strip()
            os.close(fd)
            if err.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise ConfigError(f"{busy} (process {holder})" if holder.isdigit() else busy) from None
            raise
        try:
            same = os.fstat(fd).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            same = False
        if same:
            os.write(fd, f"{os.getpid()}\n".encode())
            return fd
        os.close(fd)


class SnapshotWriter:
    """Write snapshots of one run to an HDF5 file as they come (a context manager).

    While the run goes on, each snapshot is a file of its own in a hidden
    folder beside the run's file (``.<stem>-<token>.snapshots/000003.h5``),
    written under a temporary name, renamed into place and never opened for
    writing again; the run's file itself is rewritten whole for each
    snapshot, under a temporary name renamed over it, as an index of HDF5
    external links to them.  So a reader, with HDF5's default settings,
    always opens a complete file and never meets a lock, and a write that
    fails (a full disk) cannot damage a snapshot written before it.
    :meth:`close` copies the snapshots into the run's file (again renamed
    into place) and removes the folder.

    Parameters
    ----------
    path : path
        The file (created; an existing one is replaced).
    config : Config
        The run's configuration (stored with its file tables inline, :func:`sph1d.provenance.embed_tables`).
    provenance : Provenance, optional
        The run's record (default: one made here, one thread); finished and stored by :meth:`close`.
    continues : (RunFile, int), optional
        A restarted run: the file it continues and the index of the snapshot; the snapshots up to it
        are copied first, and that file's provenance is kept as ``/provenance/previous``.
    """

    def __init__(self, path: str | Path, config: Config, *, provenance: Provenance | None = None,
                 continues: tuple[RunFile, int] | None = None):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.count = 0
        self.last_t = -np.inf
        self.last_step = 0
        self.closed = False
        self.provenance = provenance if provenance is not None else Provenance()
        self._record = self.provenance.record
        self._previous = continues[0].provenance if continues is not None else {}
        stored, self._tables = embed_tables(config)
        self._config = to_toml(stored, comments=False)
        self._problem = config.problem.name
        self._status = "running"
        self._folder = self.path.parent / f".{self.path.stem}-{secrets.token_hex(4)}{SNAPSHOT_FOLDER_SUFFIX}"
        self._bytes = 0  # bytes of the snapshots so far: what gathering them into the run's file will take
        self._replaced: list[int] = []  # descriptors of the versions of the run's file replaced so far
        try:
            self._folder.mkdir()
            self._write_index(linked=True)
        except OSError as err:
            raise OutputError(f"could not create {self.path}: {err.strerror or err}") from None
        if continues is not None:
            earlier, last = continues
            for k in range(last + 1):
                self.write(earlier.snapshots[k], earlier.steps[k], earlier.checkpoints[k])

    def write(self, state: ParticleState, step: int, checkpoint: Checkpoint | None = None) -> None:
        """Append one snapshot (and what a restart from it needs); it is on disk when this returns
        (OutputError if it cannot be).

        The room is checked first, for the snapshot's own file and for the
        run's file that :meth:`close` gathers them into: a run stops with a
        message before a snapshot that could not be kept, not at its end.
        """
        arrays = [*state.as_dict().values(), *(checkpoint.arrays.values() if checkpoint is not None else ())]
        part = sum(np.asarray(v).nbytes for v in arrays) + SNAPSHOT_OVERHEAD
        whole = self._bytes + part + SNAPSHOT_OVERHEAD  # the gathered file, this snapshot included
        free, largest = _room(self.path.parent)
        need, room = part + whole, min(free, largest + part)  # room < need: no room on disk, or for one file
        if room < need:
            raise OutputError(f"could not write snapshot {self.count} (t = {state.t:.6g}) to "
                              f"{self.path}: no room (about {need / 1e6:.2g} MB needed, {room / 1e6:.2g} MB left)")
        k = self.count
        try:
            _write_anew(self._part(k), lambda fh: _write_snapshot(fh, state, step, checkpoint))
            self.count = k + 1
            self._write_index(linked=True)
        except OSError as err:
            self.count = k
            raise OutputError(f"could not write snapshot {k} (t = {state.t:.6g}) to {self.path}: "
                              f"{err.strerror or err}") from None
        self._bytes += part
        self.last_t = state.t
        self.last_step = step

    def close(self, status: str = "complete", steps: int | None = None) -> None:
        """Record the final status and the provenance's end, then gather the snapshots into the run's file
        (once); ``steps`` default: the last snapshot's.

        If gathering fails (the disk filled since the last snapshot), the
        file stays an index of its folder's snapshots, complete and readable
        as it is, and OutputError says so.
        """
        if self.closed:
            return
        self.closed = True
        self._record = self.provenance.finish(self.last_step if steps is None else steps)
        self._status = status
        try:
            self._write_index(linked=True)
        except OSError as err:
            raise OutputError(f"could not record the status of {self.path}: {err.strerror or err}") from None
        try:
            self._write_index(linked=False)
        except OSError as err:
            raise OutputError(f"the snapshots could not be copied into the run's file ({err.strerror or err}); "
                              f"it links to them in {self._folder}, which must stay beside it") from None
        self._wait_for_readers()
        shutil.rmtree(self._folder, ignore_errors=True)

    def _write_index(self, linked: bool) -> None:
        """Write the run's file anew (:meth:`_fill`), keeping a descriptor of the version it replaces:
        a reader may still hold that one open, and follow its links to the snapshots' files."""
        self._replaced = [fd for fd in self._replaced if not _release_if_unread(fd)]  # replaced by earlier calls
        try:
            held = os.open(self.path, os.O_RDONLY)
        except FileNotFoundError:
            held = None
        try:
            size = None if linked else self._gathered_size()
            _write_anew(self.path, lambda fh: self._fill(fh, linked), reserve=size)
        except BaseException:
            if held is not None:
                os.close(held)
            raise
        if held is not None:
            self._replaced.append(held)

    def _wait_for_readers(self) -> None:
        """Wait (up to READER_PATIENCE seconds) until no reader holds a replaced version of the run's file
        open: each holds HDF5's shared lock on it while open (HDF5's default)."""
        deadline = time.monotonic() + READER_PATIENCE
        while True:
            self._replaced = [fd for fd in self._replaced if not _release_if_unread(fd)]
            if not self._replaced or time.monotonic() > deadline:
                break
            time.sleep(0.05)
        if self._replaced:
            log.warning("a reader still holds an earlier version of %s open after %g s; its links to the "
                        "snapshots' files end now", self.path, READER_PATIENCE)
        for fd in self._replaced:
            os.close(fd)
        self._replaced = []

    def _part(self, k: int) -> Path:
        return self._folder / f"{k:06d}.h5"

    def _gathered_size(self) -> int:
        """Bytes ample for the run's file with its snapshots copied in: the index and the snapshots' files,
        and a margin for the metadata the copies add."""
        files = [self.path, *(self._part(k) for k in range(self.count))]
        size = sum(path.stat().st_size for path in files)
        return size + size // 8 + SNAPSHOT_OVERHEAD

    def _fill(self, fh: h5py.File, linked: bool) -> None:
        """The run's file: its attributes, provenance and inputs, and its snapshots, as external links to
        their files (``linked``) or copied from them."""
        fh.attrs["code_version"] = __version__
        fh.attrs["problem"] = self._problem
        fh.attrs["config"] = self._config
        fh.attrs["status"] = self._status
        if linked:
            fh.attrs[LINKED_FOLDER] = self._folder.name
        _write_record(fh.create_group("provenance"), self._record)
        if self._previous:
            _write_record(fh["provenance"].create_group("previous"), self._previous)
        inputs = fh.create_group("inputs")
        for name, table in self._tables.items():
            data = inputs.create_dataset(name, data=np.array(table["table"], dtype=float))
            data.attrs["source"], data.attrs["sha256"] = table["source"], table["sha256"]
        snapshots = fh.create_group("snapshots")
        for k in range(self.count):
            if linked:
                snapshots[f"{k:06d}"] = h5py.ExternalLink(f"{self._folder.name}/{self._part(k).name}", "/")
            else:
                with h5py.File(self._part(k), "r") as part:
                    snapshots.copy(part["/"], f"{k:06d}")

    def __enter__(self):
        return self

    def __exit__(self, kind, error, trace):
        self.close("complete" if error is None else f"failed: {error}")
        return False


def _write_snapshot(fh: h5py.File, state: ParticleState, step: int, checkpoint: Checkpoint | None) -> None:
    fh.attrs["t"] = state.t
    fh.attrs["step"] = step
    for name, values in state.as_dict().items():
        _write_array(fh, name, values)
    if checkpoint is not None:
        _write_checkpoint(fh.create_group("restart"), checkpoint)


def _release_if_unread(fd: int) -> bool:
    """Close ``fd`` (a replaced version of a run's file) if no reader holds it open: True if closed."""
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as err:
        if err.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
            return False
    os.close(fd)
    return True


def _write_anew(path: Path, fill, reserve: int | None = None) -> None:
    """Write an HDF5 file by ``fill(file)`` under a temporary name, then rename it to ``path``: whoever opens
    ``path`` finds the old file or the new one, whole (OSError, and ``path`` untouched, if it fails).
    ``reserve``: bytes to reserve on the disk and fill in place (:func:`_write_reserved`); else the file is
    built in memory (:func:`_write_h5`)."""
    temporary = path.with_name(f".{path.name}.tmp")
    try:
        if reserve is None:
            _write_h5(temporary, fill)
        else:
            _write_reserved(temporary, fill, reserve)
        os.replace(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def _write_h5(path: Path, fill) -> None:
    """An HDF5 file filled by ``fill(file)``, built in memory (HDF5's core driver) and then written out
    by Python: HDF5 itself never writes to the disk, so a full disk is an OSError of that write, where
    a failed write of HDF5's own can crash the process (HDF5 2.0: a segmentation fault as it closes)."""
    with h5py.File(path.name, "w", driver="core", backing_store=False) as fh:
        fill(fh)
        fh.flush()
        image = fh.id.get_file_image()
    with open(path, "wb") as out:
        out.write(image)


def _write_reserved(path: Path, fill, size: int) -> None:
    """An HDF5 file filled by ``fill(file)`` in place on the disk, in ``size`` bytes reserved for it first
    (posix_fallocate, where the system has it): a full disk fails the reservation, cleanly, before HDF5
    writes anything, and HDF5's writes fall within it (it trims what is left over as it closes)."""
    _write_h5(path, lambda fh: None)
    if hasattr(os, "posix_fallocate"):
        with open(path, "r+b") as out:
            os.posix_fallocate(out.fileno(), 0, size)
    with h5py.File(path, "r+") as fh:
        fill(fh)


def linked_folder(path: Path) -> Path | None:
    """The folder of snapshots that the run's file ``path`` links to (a run still going, killed, or whose
    snapshots could not be gathered into it); None for a file that holds its snapshots, or no run's file."""
    try:
        with h5py.File(path, "r") as fh:
            name = fh.attrs.get(LINKED_FOLDER)
    except OSError:
        return None
    if isinstance(name, bytes):
        name = name.decode(errors="replace")
    if not isinstance(name, str) or not name.startswith(".") or not name.endswith(SNAPSHOT_FOLDER_SUFFIX) \
            or "/" in name or os.sep in name:
        return None
    return path.parent / name


def remove_run_file(path: Path) -> None:
    """Remove a run's file and the folder of snapshots it links to, if any."""
    folder = linked_folder(path) if path.is_file() else None
    path.unlink(missing_ok=True)
    if folder is not None:
        shutil.rmtree(folder, ignore_errors=True)


@dataclass
class RunFile:
    """The contents of a run's HDF5 file: ``steps[k]`` is the step of ``snapshots[k]``, ``checkpoints[k]``
    what a restart from it needs (None in a file of an earlier version); ``provenance`` the record of
    :mod:`sph1d.provenance` (``previous``: that of the file a restart continued); ``inputs`` the tables read."""

    config: Config
    snapshots: list[ParticleState]
    code_version: str
    status: str
    steps: list[int] = field(default_factory=list)
    checkpoints: list[Checkpoint | None] = field(default_factory=list)
    provenance: dict = field(default_factory=dict)
    inputs: dict[str, np.ndarray] = field(default_factory=dict)


def read_run(path: str | Path, wait: float = 5.0) -> RunFile:
    """Read every snapshot and the resolved configuration of a run file (also of a run still writing it).

    If ``<name>.h5`` does not exist but ``<name>.partial.h5`` does (a first run still going, or killed),
    that is read; its status says ``running``.  A file that another process holds open for writing
    is waited for, up to ``wait`` seconds; a file replaced while it was read (a run that wrote its
    next snapshot, or ended) is read again.
    """
    path = Path(path)
    for attempt in (1, 2, 3):
        partial = path.with_name(f"{path.stem}.partial{path.suffix}")
        chosen = partial if not path.exists() and partial.exists() else path
        before = _identity(chosen)
        try:
            with _open_h5(chosen, "r", wait) as fh:
                return _read_open_run(fh, chosen)
        except (OSError, KeyError):
            if attempt == 3 or _identity(chosen) == before:
                raise


def _identity(path: Path) -> tuple[int, int] | None:
    try:
        status = path.stat()
    except OSError:
        return None
    return status.st_ino, status.st_mtime_ns


def _read_open_run(fh: h5py.File, path: Path) -> RunFile:
    config = from_toml_text(fh.attrs["config"], source=str(path))
    snapshots, steps, checkpoints = [], [], []
    for key in sorted(fh["snapshots"]):
        group = fh["snapshots"][key]
        arrays = {short: np.array(group[long]) for short, long in STANDARD_NAMES.items()
                  if short != "s" or long in group}  # files older than the viscosity switch: s = 1
        snapshots.append(ParticleState(t=float(group.attrs["t"]), **arrays))
        steps.append(int(group.attrs["step"]))
        checkpoints.append(_read_checkpoint(group["restart"]) if "restart" in group else None)
    provenance = _read_record(fh["provenance"]) if "provenance" in fh else {}
    inputs = {name: np.array(data) for name, data in fh["inputs"].items()} if "inputs" in fh else {}
    return RunFile(config, snapshots, str(fh.attrs["code_version"]), str(fh.attrs["status"]), steps, checkpoints,
                   provenance, inputs)


def _write_checkpoint(group: h5py.Group, checkpoint: Checkpoint) -> None:
    group.attrs["stepper"] = checkpoint.stepper
    group.attrs["steps"] = checkpoint.steps
    group.attrs["particle_steps"] = checkpoint.particle_steps
    group.attrs["work"] = checkpoint.work
    group.attrs["limits"] = json.dumps(checkpoint.limits)
    for side, values in checkpoint.boundaries.items():
        group.attrs[side] = np.array(values, dtype=float)
    for name, values in checkpoint.arrays.items():
        _write_array(group, name, values)


def _write_array(group: h5py.Group, name: str, values) -> None:
    """An array as a dataset, compressed (COMPRESSION: deflate, which every HDF5 reader has, after a
    byte shuffle) unless a scalar."""
    values = np.asarray(values)
    group.create_dataset(name, data=values, **(COMPRESSION if values.size > 1 else {}))


def _read_checkpoint(group: h5py.Group) -> Checkpoint:
    a = group.attrs
    return Checkpoint(str(a["stepper"]), {name: np.array(data) for name, data in group.items()}, int(a["steps"]),
                      int(a["particle_steps"]), float(a["work"]), json.loads(a["limits"]),
                      {side: tuple(float(v) for v in a[side]) for side in ("left", "right") if side in a})


def _write_record(group: h5py.Group, record: dict) -> None:
    """A dict as attributes (a list of strings as a string array), a dict in it as a subgroup."""
    for key, value in record.items():
        if isinstance(value, dict):
            _write_record(group.require_group(key), value)
        elif isinstance(value, list):
            group.attrs[key] = np.array(value, dtype=h5py.string_dtype())
        else:
            group.attrs[key] = value


def _read_record(group: h5py.Group) -> dict:
    record = {}
    for key, value in group.attrs.items():
        if isinstance(value, np.ndarray):
            record[key] = [v.decode() if isinstance(v, bytes) else str(v) for v in value]
        elif isinstance(value, bytes):
            record[key] = value.decode()
        else:
            record[key] = value.item() if isinstance(value, np.generic) else value
    for key, sub in group.items():
        record[key] = _read_record(sub)
    return record


def _room(directory: Path) -> tuple[int, int]:
    """(bytes free on the file system of ``directory``, the largest file this process may write there:
    its file-size limit, RLIMIT_FSIZE)."""
    free = shutil.disk_usage(directory).free
    limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    return free, (free if limit == resource.RLIM_INFINITY else limit)


def _open_h5(path: Path, mode: str, wait: float) -> h5py.File:
    """h5py.File(path, mode), retried for up to ``wait`` seconds while another process holds the file
    (HDF5's file lock: a run writing a snapshot, a reader reading it)."""
    deadline = time.monotonic() + wait
    while True:
        try:
            return h5py.File(path, mode)
        except BlockingIOError:
            if time.monotonic() > deadline:
                raise
        except OSError as err:
            if "lock" not in str(err) or time.monotonic() > deadline:
                raise
        time.sleep(0.05)


def write_particles_csv(target, state: ParticleState) -> None:
    """One row per particle, header exactly r,rho,u,p,e,m,h; ``target`` a path or a text stream."""
    columns = (state.r, state.rho, state.u, state.p, state.e, state.m, state.h)
    _write_table(target, PARTICLE_COLUMNS, columns)


def write_profile_csv(target, profile, comments=()) -> None:
    """A profile (exact or reference) with header exactly r,rho,u,p,e, r ascending; a path or a stream.

    ``comments`` are written first, each line led by ``# `` (numpy.loadtxt and
    pandas.read_csv(comment="#") skip them).
    """
    columns = [np.asarray(getattr(profile, name), dtype=float) for name in PROFILE_FIELDS]
    order = np.argsort(columns[0], kind="stable")
    _write_table(target, PROFILE_COLUMNS, [c[order] for c in columns], comments)


def _write_table(target, header, columns, comments=()) -> None:
    if hasattr(target, "write"):
        _write_rows(target, header, columns, comments)
        return
    path = Path(target)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        _write_rows(fh, header, columns, comments)


def _write_rows(stream, header, columns, comments=()) -> None:
    for line in comments:
        stream.write(f"# {line}\n")
    writer = csv.writer(stream, lineterminator="\n")
    writer.writerow(header)
    for row in zip(*columns):
        writer.writerow([repr(float(v)) for v in row])
