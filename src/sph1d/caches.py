"""sph1d's two on-disk caches: where they are, how big, and emptying them (``sph1d cache info|clear``).

- the compiled SPH loops (numba), one directory per version and source
  hash under :func:`sph1d.jit_cache.cache_base`;
- the grid reference solutions, :func:`sph1d.reference.cache.cache_directory`.

Both repair themselves: an entry that cannot be read is discarded with a
warning and computed again.  Emptying them only costs the time to compute
them again (the loops compile again on the next run, a few minutes).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

from sph1d import jit_cache
from sph1d.reference import cache as reference_cache


@dataclass
class CacheInfo:
    """One cache: its name, its directory, the paths it owns there, their files and bytes."""

    name: str
    directory: Path
    entries: list[Path]
    note: str = ""

    @property
    def files(self) -> int:
        return sum(1 for path in self.entries for _ in _files(path))

    @property
    def size(self) -> int:
        return sum(f.stat().st_size for path in self.entries for f in _files(path))


def _files(path: Path):
    if path.is_dir():
        yield from (f for f in path.rglob("*") if f.is_file())
    elif path.is_file():
        yield path


def caches() -> list[CacheInfo]:
    """The compiled-loop cache and the reference-solution cache, as they are now."""
    base = jit_cache.cache_base()
    compiled = sorted(p for p in base.glob("numba-*") if p.is_dir()) if base.is_dir() else []
    reference = reference_cache.cache_directory()
    solutions = sorted(p for p in reference.iterdir() if p.suffix in (".npz", ".tmp")) if reference.is_dir() else []
    return [
        CacheInfo("compiled loops (numba)", base, compiled, f"this version: {jit_cache.cache_directory().name}"),
        CacheInfo("reference solutions", reference, solutions),
    ]


def clear() -> list[tuple[CacheInfo, int, int]]:
    """Remove every entry of both caches; -> (cache, files removed, bytes freed) for each."""
    done = []
    for cache in caches():
        files, size = cache.files, cache.size
        for path in cache.entries:
            if path.is_dir():
                shutil.rmtree(path, ignore_errors=True)
            else:
                path.unlink(missing_ok=True)
        done.append((cache, files, size))
    return done

