"""Another commit of sph1d beside this tree, for the benchmarks that compare two versions in one run.

``export(commit, into)`` unpacks ``git archive commit`` into a directory;
``environment(tree, scratch, label)`` is the environment that runs that
tree's sources (its own ``PYTHONPATH`` and numba cache).
"""

from __future__ import annotations

import os
import subprocess
import tarfile
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def export(commit: str, into: Path) -> Path:
    """The source tree of ``commit`` (git archive), unpacked under ``into``."""
    data = subprocess.run(["git", "-C", str(ROOT), "archive", commit], check=True, capture_output=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(into, filter="data")
    return into


def environment(tree: Path, scratch: Path, label: str) -> dict:
    """os.environ with ``tree``'s sources first on the path and a numba cache of its own."""
    return {**os.environ, "PYTHONPATH": str(tree / "src"), "NUMBA_CACHE_DIR": str(scratch / f"numba-{label}"),
            "MPLBACKEND": "Agg"}
