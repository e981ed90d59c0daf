"""Test-session set-up: a fresh numba cache so edited modules never run stale code, a private
reference-solution cache, no display for figures, and, for a whole run on several workers, the
loops compiled once before the workers start (tests/warm_loops.py)."""

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

for variable, prefix in (("NUMBA_CACHE_DIR", "sph1d-numba-"), ("SPH1D_CACHE_DIR", "sph1d-cache-")):
    if variable not in os.environ:
        os.environ[variable] = tempfile.mkdtemp(prefix=prefix)
os.environ.setdefault("MPLBACKEND", "Agg")


def pytest_configure(config):
    """In the controller of a whole run on several workers (no paths or -k given): compile the loops' variants
    first, on as many processes as workers."""
    workers = getattr(config.option, "numprocesses", None)
    if hasattr(config, "workerinput") or not isinstance(workers, int) or workers < 2:
        return
    if config.args_source != pytest.Config.ArgsSource.TESTPATHS or config.option.keyword:
        return  # a selection: its tests compile what they need
    start = time.perf_counter()
    code = subprocess.call([sys.executable, str(Path(__file__).with_name("warm_loops.py")), str(workers)])
    print(f"compiled the loops in {time.perf_counter() - start:.0f} s on {workers} processes"
          + (f" (failed, exit {code}: the tests compile what they need)" if code else ""), flush=True)
