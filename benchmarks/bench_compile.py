"""What a first run compiles: the compile time of each run's compiled paths, on a fresh numba cache.

    python benchmarks/bench_compile.py [--runs sod noh sedov blast] [--against COMMIT]

Each run is ``sph1d run PROBLEM --no-plot`` in a process of its own with an
empty numba cache (and an empty reference cache), as right after an
install.  Columns: the wall and CPU seconds of the whole process, the
seconds numba spent compiling (its ``numba:compile`` events, outermost
only), the number of compiled functions, and the three that took longest
(their own time, callees excluded).  The CPU seconds are the number to
compare on a busy machine: compiling is one thread.  With ``--against
COMMIT`` every run is repeated on that commit's sources (exported beside
this tree), the two alternating.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from trees import ROOT, environment, export

MEASURE = r"""
import collections, json, resource, sys, time
from numba.core import event
stack, own, outer = [], collections.Counter(), [0.0]
class Listener(event.Listener):
    def on_start(self, e):
        stack.append([e.data["dispatcher"].py_func.__qualname__, time.perf_counter(), 0.0])
    def on_end(self, e):
        name, start, inner = stack.pop()
        spent = time.perf_counter() - start
        own[name] += spent - inner
        if stack:
            stack[-1][2] += spent
        else:
            outer[0] += spent
event.register("numba:compile", Listener())
from sph1d.cli import main
try:
    main(["run", sys.argv[1], "--no-plot", "-q", "-o", sys.argv[2]])
except SystemExit:
    pass
usage = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({"compile": outer[0], "functions": len(own), "cpu": usage.ru_utime + usage.ru_stime,
                  "top": own.most_common(3)}))
"""


def measure(problem: str, env: dict, scratch: Path) -> dict:
    """One first run of ``problem`` in a fresh process on empty caches."""
    cache = Path(tempfile.mkdtemp(dir=scratch))
    env = {**env, "NUMBA_CACHE_DIR": str(cache / "numba"), "SPH1D_CACHE_DIR": str(cache / "reference")}
    start = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", MEASURE, problem, str(cache / "out")], env=env, check=True,
                         capture_output=True, text=True)
    row = json.loads(out.stdout.strip().splitlines()[-1])
    row["wall"] = time.perf_counter() - start
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", nargs="+", default=["sod", "noh", "sedov", "blast"])
    parser.add_argument("--against", help="also measure this commit, alternating with this tree")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch_name:
        scratch = Path(scratch_name)
        trees = {"this tree": ROOT}
        if args.against:
            trees[args.against] = export(args.against, scratch / "against")
        print(f"# first runs on empty caches; {os.cpu_count()} cores, Python {sys.version.split()[0]}")
        print(f"{'run':<8} {'tree':<12} {'wall s':>8} {'CPU s':>8} {'compile s':>10} {'functions':>9}  longest (own s)")
        for problem in args.runs:
            for label, tree in trees.items():
                row = measure(problem, environment(tree, scratch, label.replace(" ", "-")), scratch)
                top = ", ".join(f"{name} {seconds:.1f}" for name, seconds in row["top"])
                print(f"{problem:<8} {label[:12]:<12} {row['wall']:8.1f} {row['cpu']:8.1f} {row['compile']:10.1f} "
                      f"{row['functions']:9d}  {top}", flush=True)


if __name__ == "__main__":
    main()
