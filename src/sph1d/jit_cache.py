"""Where numba keeps sph1d's compiled code, and why it is never stale.

numba's on-disk cache checks only the time stamp and size of the file in
which a function is defined.  Most of sph1d's compiled functions inline code
from other modules (every pair loop inlines the kernels of
:mod:`sph1d.sph.kernels` and :mod:`sph1d.sph.averaged`), so an edit or an upgrade
that changed only such a module could be served from the cache as the old
machine code.  sph1d therefore puts its cache in a directory named after its
version and a hash of the contents of all its source files:

    <base>/numba-<version>-<hash>/

where <base> is ``$NUMBA_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/sph1d``
(``~/.cache/sph1d``).  Any change to any source file, or a new version, is a
new directory and compiles afresh once; directories unused for 30 days are
removed.  numba's own keys (its version, the CPU and its features, the
function's signature) still apply inside the directory.

An index or data file there that cannot be read (truncated by a full disk
or a killed process, garbage) would make numba raise on every later run;
sph1d removes it with a warning and numba compiles the function again
(:func:`discard_corrupt_entries`, installed by :func:`configure` for when
numba's cache module is loaded).  From then on Python's cycle collector
also runs rarely while numba compiles (:func:`collect_rarely_while_compiling`).

This module is imported by ``sph1d/__init__.py`` before any compiled module.
It does not import numba: if numba is not loaded yet it sets
``NUMBA_CACHE_DIR`` for it (processes started from this one inherit it, and
recognise it as configured), else it sets ``numba.config.CACHE_DIR``.
"""

from __future__ import annotations

import gc
import hashlib
import importlib.abc
import importlib.util
import logging
import os
import shutil
import sys
import time
from functools import lru_cache
from pathlib import Path

from sph1d._version import __version__

PACKAGE = Path(__file__).resolve().parent
KEEP_DAYS = 30

log = logging.getLogger(__name__)


def source_hash(package: Path = PACKAGE) -> str:
    """Hash of the version and of every .py file of the package (relative path and contents)."""
    digest = hashlib.blake2b(digest_size=8)
    digest.update(__version__.encode())
    for path in sorted(package.rglob("*.py")):
        digest.update(str(path.relative_to(package)).encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


@lru_cache(maxsize=1)
def _name() -> str:
    """numba-<version>-<hash of this package's sources> (hashed once per process)."""
    return f"numba-{__version__}-{source_hash()}"


def cache_base() -> Path:
    """$NUMBA_CACHE_DIR (its parent if it is already this version's directory), else
    $XDG_CACHE_HOME/sph1d, else ~/.cache/sph1d."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        given = Path(os.environ["NUMBA_CACHE_DIR"])
        return given.parent if given.name == _name() else given
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "sph1d"


def cache_directory() -> Path:
    """The cache directory of this version and these sources."""
    return cache_base() / _name()


def configure() -> Path | None:
    """Point numba's cache at :func:`cache_directory` (before any compiled module is imported).

    Returns the directory, or None if it cannot be created (then numba
    falls back to its own locations, with its own staleness rules).
    """
    guard_loads()
    path = cache_directory()
    try:
        path.mkdir(parents=True, exist_ok=True)
        os.utime(path)
    except OSError:
        return None
    if "numba" in sys.modules:
        sys.modules["numba"].config.CACHE_DIR = str(path)
    else:
        os.environ["NUMBA_CACHE_DIR"] = str(path)
    _prune(path)
    return path


def nothing_compiled() -> bool:
    """True if this version's cache holds no compiled code yet (the next run compiles, once)."""
    import numba

    root = numba.config.CACHE_DIR
    return bool(root) and not any(Path(root).rglob("*.nbi"))


def _prune(current: Path) -> None:
    """Remove sibling cache directories of sph1d unused for KEEP_DAYS days."""
    cutoff = time.time() - KEEP_DAYS * 86400.0
    try:
        siblings = [p for p in current.parent.iterdir() if p.name.startswith("numba-") and p != current]
    except OSError:
        return
    for path in siblings:
        try:
            if path.is_dir() and path.stat().st_mtime < cutoff:
                shutil.rmtree(path, ignore_errors=True)
        except OSError:
            pass


# -- entries that cannot be read ---------------------------------------------------


def discard_corrupt_entries(caching) -> None:
    """Make numba's cache (the module ``numba.core.caching``) treat an index or data file that cannot be
    read as absent: it is removed with a warning, and the function is compiled and stored again."""
    files = getattr(caching, "IndexDataCacheFile", None)
    if files is None or not all(hasattr(files, name) for name in ("_load_index", "_load_data", "_data_path")):
        log.debug("numba %s: no IndexDataCacheFile to guard; damaged cache files are not repaired", caching.__name__)
        return
    if getattr(files, "_discards_corrupt_entries", False):
        return
    load_index, load_data = files._load_index, files._load_data

    def _load_index(self):
        try:
            return load_index(self)
        except Exception as err:  # a truncated or garbage pickle can fail in any way
            _discard(self._index_path, err)
            return {}

    def _load_data(self, name):
        try:
            return load_data(self, name)
        except OSError:
            raise
        except Exception as err:
            path = self._data_path(name)
            _discard(path, err)
            raise OSError(f"{path} was unreadable") from err  # numba's load() takes an OSError as a miss

    files._load_index, files._load_data = _load_index, _load_data
    files._discards_corrupt_entries = True


#: the cycle collector's thresholds where it is to run rarely: while numba compiles, and in the ``sph1d``
#: command (Python's defaults: 700, 10, 10)
RARE_COLLECTION = (100_000, 50, 100)

_collecting_rarely = False


def collect_rarely_while_compiling() -> None:
    """While numba compiles, Python's cycle collector runs rarely (:data:`RARE_COLLECTION`).

    numba's compiler makes many objects that live until it ends; with the
    default thresholds the collector walked them again and again: a first
    compile of the sphere's loops took 72 s, and 62 s with these (docs/speed.md
    section 4).  A listener of numba's ``numba:compile`` events raises the
    thresholds at the start of the outermost compile and puts back the ones
    it found at its end (compiles nest, one thread at a time: numba holds its
    compiler lock).  Installed once, with numba's cache module.
    """
    global _collecting_rarely
    if _collecting_rarely:
        return
    from numba.core import event

    class RareCollection(event.Listener):
        depth, saved = 0, None

        def on_start(self, ev):
            self.depth += 1
            if self.depth == 1:
                self.saved = gc.get_threshold()
                gc.set_threshold(*RARE_COLLECTION)

        def on_end(self, ev):
            self.depth -= 1
            if self.depth == 0:
                gc.set_threshold(*self.saved)

    event.register("numba:compile", RareCollection())
    _collecting_rarely = True


def _discard(path: str, err: Exception) -> None:
    log.warning("numba cache: %s cannot be read (%s: %s); discarded, compiling again", path, type(err).__name__, err)
    try:
        os.unlink(path)
    except OSError:
        pass


class _WhenNumbaCachingLoads(importlib.abc.MetaPathFinder):
    """Apply :func:`discard_corrupt_entries` as soon as ``numba.core.caching`` is imported (without importing
    numba before it is needed)."""

    NAME = "numba.core.caching"

    def find_spec(self, name, path, target=None):
        if name != self.NAME:
            return None
        sys.meta_path.remove(self)
        spec = importlib.util.find_spec(name)
        if spec is not None and spec.loader is not None:
            run = spec.loader.exec_module

            def exec_module(module):
                run(module)
                discard_corrupt_entries(module)
                collect_rarely_while_compiling()

            spec.loader.exec_module = exec_module
        return spec


def guard_loads() -> None:
    """Install :func:`discard_corrupt_entries` and :func:`collect_rarely_while_compiling` now if numba's cache
    module is loaded, else when it loads."""
    if _WhenNumbaCachingLoads.NAME in sys.modules:
        discard_corrupt_entries(sys.modules[_WhenNumbaCachingLoads.NAME])
        collect_rarely_while_compiling()
    elif not any(isinstance(finder, _WhenNumbaCachingLoads) for finder in sys.meta_path):
        sys.meta_path.insert(0, _WhenNumbaCachingLoads())
