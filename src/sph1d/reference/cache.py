"""On-disk cache of reference solutions: compute once, load afterwards.

``cached(key, compute)`` returns the solution stored under ``key`` or calls
``compute()`` and stores its result.  The file name is the SHA-256 of the
canonical JSON of ``{"key": key, "version": sph1d.__version__}`` (sorted keys,
no whitespace), so a new package version never reuses old results; the key
is stored in the file too and checked on loading.  A file that cannot be
read (truncated, garbage) is removed with a warning and the solution
computed again.  Files are compressed ``.npz``, written atomically, in

    $SPH1D_CACHE_DIR/reference    if SPH1D_CACHE_DIR is set,
    $XDG_CACHE_HOME/sph1d/reference or ~/.cache/sph1d/reference otherwise.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
import zipfile
import zlib
from pathlib import Path
from typing import Callable, Mapping

import numpy as np

from sph1d._version import __version__
from sph1d.reference.solution import GridSolution

logger = logging.getLogger(__name__)

#: what reading a damaged .npz can raise (a truncated zip, a bad member, a stored array of the wrong shape)
UNREADABLE = (OSError, ValueError, KeyError, TypeError, EOFError, zipfile.BadZipFile, zlib.error)


def cache_directory() -> Path:
    """The directory of the reference cache (not created here)."""
    root = os.environ.get("SPH1D_CACHE_DIR")
    if root:
        return Path(root) / "reference"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "sph1d" / "reference"


def cache_key(key: Mapping) -> str:
    """Stable hex digest of the key mapping and the package version."""
    return hashlib.sha256(_canonical(key).encode()).hexdigest()


def cache_path(key: Mapping, directory: str | os.PathLike | None = None) -> Path:
    """Where the solution for ``key`` is (or would be) stored."""
    return Path(directory or cache_directory()) / f"{cache_key(key)}.npz"


def cached(key: Mapping, compute: Callable[[], GridSolution],
           directory: str | os.PathLike | None = None) -> GridSolution:
    """The stored solution for ``key``, or ``compute()``'s result, stored for next time.

    Parameters
    ----------
    key : JSON-serialisable mapping naming everything the solution depends on
        (problem, parameters, scheme, resolution, ...).
    compute : called without arguments when nothing is stored yet.
    directory : overrides :func:`cache_directory`.
    """
    if not isinstance(key, Mapping):
        raise ValueError(f"key = {key!r} must be a mapping")
    canonical = _canonical(key)
    path = cache_path(key, directory)
    if path.exists():
        try:
            with np.load(path, allow_pickle=False) as stored:
                if str(stored["cache_key"]) == canonical:
                    logger.debug("reference cache hit: %s", path)
                    return GridSolution.from_arrays(stored)
                logger.warning("reference cache: %s holds another key; recomputing", path)
        except UNREADABLE as err:
            logger.warning("reference cache: cannot read %s (%s: %s); removed, recomputing", path, type(err).__name__, err)
            path.unlink(missing_ok=True)
    solution = compute()
    if not isinstance(solution, GridSolution):
        raise TypeError(f"compute() returned {type(solution).__name__}, not a GridSolution")
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as stream:
            np.savez_compressed(stream, cache_key=np.array(canonical), **solution.to_arrays())
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise
    logger.debug("reference cache: stored %s", path)
    return solution


def _canonical(key: Mapping) -> str:
    try:
        return json.dumps({"key": key, "version": __version__}, sort_keys=True, separators=(",", ":"),
                          allow_nan=False)
    except (TypeError, ValueError) as err:
        raise ValueError(f"cache key {key!r} is not JSON-serialisable: {err}") from None
