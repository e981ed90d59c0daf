"""The numba cache: compiled once, fast afterwards, never stale after an edit or upgrade.

    python benchmarks/check_cache.py

1. numba's own cache is stale across modules: a function that inlines code
   from another file keeps its old machine code when only that file changes
   (shown with two throw-away modules).
2. sph1d's cache (sph1d/jit_cache.py) is keyed by the version and a hash of all
   sources: a copy of the package is run three times in fresh processes (the
   first compiles, the second loads the cache), then only sph/kernels.py is
   edited (the cubic kernel scaled by 1.001), and the next run compiles again
   and computes with the new kernel.

Prints the wall time of each process and what it computed.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PACKAGE = HERE.parent / "src" / "sph1d"

RUN = """
import time
t0 = time.perf_counter()
import sph1d
config = sph1d.load_config("sod", n=200, overrides=["problem.compare=none", "time.t_end=0.02"])
result = sph1d.run(config)
print(f"{time.perf_counter() - t0:.2f} {result.final.rho.sum():.15e} {result.steps}")
"""


def _python(code: str, env: dict, cwd: Path) -> str:
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=cwd, capture_output=True, text=True, check=True)
    return out.stdout.strip()


def numba_alone(tmp: Path) -> None:
    tmp.mkdir()
    (tmp / "mod_b.py").write_text("from numba import njit\n@njit(cache=True)\ndef g(x):\n    return 2.0 * x\n")
    (tmp / "mod_a.py").write_text("from numba import njit\nfrom mod_b import g\n@njit(cache=True)\ndef f(x):\n    return g(x) + 1.0\n")
    env = {**os.environ, "PYTHONPATH": str(tmp), "NUMBA_CACHE_DIR": str(tmp / "cache")}
    code = "from mod_a import f; print(f(1.0))"
    first = _python(code, env, tmp)
    time.sleep(1.1)  # a new time stamp for mod_b.py
    (tmp / "mod_b.py").write_text("from numba import njit\n@njit(cache=True)\ndef g(x):\n    return 3.0 * x\n")
    second = _python(code, env, tmp)
    fresh = _python("from mod_b import g; print(g(1.0) + 1.0)", env, tmp)
    print("1. numba alone: f(1) = g(1) + 1 with g(x) = 2x, then g edited to 3x")
    print(f"   before the edit f(1) = {first}; after it f(1) = {second} (the right answer is {fresh}):"
          f" {'STALE' if second != fresh else 'fresh'}")


def sph1d_cache(tmp: Path) -> None:
    copy = tmp / "src" / "sph1d"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env.update(PYTHONPATH=str(tmp / "src"), XDG_CACHE_HOME=str(tmp / "xdg"))
    print("2. sph1d: a fresh process each time (Sod, 200 particles; wall time includes the import)")
    rows = []
    for label in ("first run", "second run", "third run"):
        rows.append((label, *_python(RUN, env, tmp).split()))
    kernels = copy / "sph" / "kernels.py"
    text = kernels.read_text()
    edited = text.replace("return 0.25 * a * a * a - b * b * b", "return 1.001 * (0.25 * a * a * a - b * b * b)")
    assert edited != text, "the cubic kernel's line was not found"
    kernels.write_text(edited)
    rows.append(("sph/kernels.py edited", *_python(RUN, env, tmp).split()))
    rows.append(("again", *_python(RUN, env, tmp).split()))
    print(f"   {'':<18} {'wall s':>7}  {'sum of rho':>22}  steps")
    for label, wall, total, steps in rows:
        print(f"   {label:<18} {float(wall):7.2f}  {total:>22}  {steps}")
    dirs = sorted(p.name for p in (tmp / "xdg" / "sph1d").iterdir())
    print(f"   cache directories: {', '.join(dirs)}")
    verdict = rows[3][2] != rows[0][2] and rows[0][2] == rows[1][2] == rows[2][2] and rows[3][2] == rows[4][2]
    print(f"   the edit compiled afresh and changed the result: {'yes' if verdict else 'NO'}")


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="sph1d-cache-") as tmp:
        numba_alone(Path(tmp) / "a")
    with tempfile.TemporaryDirectory(prefix="sph1d-cache-") as tmp:
        sph1d_cache(Path(tmp))


if __name__ == "__main__":
    main()
