"""Where a run's time goes, by compiled function: a sampling profile with Linux ``perf``.

    python benchmarks/profile_phases.py [PROBLEM] [--nu NU] [--n N] [--set KEY=VALUE ...] [--rate HZ]

The run (default: ``sedov`` as ``sph1d run sedov`` runs it, on one thread)
goes in a child process under ``perf record``; after it, the child writes
where numba put every compiled function (the start address of each symbol
in its execution engine), and each sample is given to the function that
starts last below it.  numba's machine code has no symbol table that perf
can read, hence this.  Functions that the loops inline are counted in the
function they are inlined into.  Columns: share of the samples, function
(module.name; a loop's variant suffix names its constants).  Needs ``perf``
and a warm compiled-code cache (compile first with any short run of the
same variant, or the compiling is profiled too).
"""

from __future__ import annotations

import argparse
import bisect
import collections
import gc
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def child(args) -> None:
    """Run the problem, then write {symbol: address} of every compiled function to ``args.addresses``."""
    from numba.core.dispatcher import Dispatcher

    import sph1d

    config = sph1d.load_config(args.problem, nu=args.nu, n=args.n,
                               overrides=["engine.threads=1", "problem.compare=none", *args.set])
    result = sph1d.Simulation(config).run()
    addresses = {}
    for obj in gc.get_objects():
        if not isinstance(obj, Dispatcher):
            continue
        for compiled in obj.overloads.values():
            library = compiled.library
            engine = library._codegen._engine
            for module in (getattr(library, "_final_module", None), getattr(library, "_shared_module", None)):
                for function in module.functions if module is not None else ():
                    address = 0 if function.is_declaration else engine.get_function_address(function.name)
                    if address:
                        addresses[function.name] = address
    Path(args.addresses).write_text(json.dumps({"steps": result.steps, "addresses": addresses}))


def readable(symbol: str) -> str:
    """module.function of a numba symbol (_ZN5sph1d3sph5tiles15_averaged_offsetB...: tiles._averaged_offset)."""
    match = re.match(r"(?:cfunc\.)?_ZN(?:7cpython)?((?:\d+\w+?)+?)B\d", symbol)
    if not match:
        return symbol[:60]
    parts, rest = [], match.group(1)
    while rest:
        length = re.match(r"\d+", rest)
        if length is None:  # a part without a length prefix (numba's mangling of some closures): the rest as is
            parts.append(rest)
            break
        size, rest = int(length.group()), rest[length.end():]
        parts.append(rest[:size])
        rest = rest[size:]
    return ".".join(parts[-2:])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problem", nargs="?", default="sedov")
    parser.add_argument("--nu", type=int)
    parser.add_argument("--n", type=int)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--rate", type=int, default=499, help="samples per second")
    parser.add_argument("--rows", type=int, default=20)
    parser.add_argument("--child", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        args.addresses = args.child
        return child(args)
    if shutil.which("perf") is None:
        sys.exit("profile_phases: needs Linux perf (e.g. the Debian package linux-perf)")
    with tempfile.TemporaryDirectory() as scratch:
        record, addresses = Path(scratch) / "perf.data", Path(scratch) / "addresses.json"
        subprocess.run(["perf", "record", "-q", "-F", str(args.rate), "-o", str(record), "--",
                        sys.executable, __file__, *sys.argv[1:], "--child", str(addresses)], check=True)
        found = json.loads(addresses.read_text())
        samples = subprocess.run(["perf", "script", "-i", str(record), "-F", "ip,dso"], capture_output=True,
                                 text=True, check=True).stdout.splitlines()
    starts = sorted((address, name) for name, address in found["addresses"].items())
    keys = [address for address, _ in starts]
    shares = collections.Counter()
    for line in samples:
        fields = line.split()
        if not fields:
            continue
        jit = "perf-" in line or "JIT" in line or "unknown" in line
        k = bisect.bisect_right(keys, int(fields[0], 16)) - 1 if jit else -1
        shares[readable(starts[k][1]) if k >= 0 else f"(outside compiled code: {Path(fields[-1].strip('()')).name})"] += 1
    total = sum(shares.values())
    print(f"# {args.problem}: {found['steps']} steps, {total} samples at {args.rate} Hz, one thread")
    print(f"{'share':>7}  function")
    for name, count in shares.most_common(args.rows):
        print(f"{100 * count / total:6.1f}%  {name}")


if __name__ == "__main__":
    main()
