"""Property-based: no input of any shape gives a traceback.

Configs (``--set`` overrides), TOML files, command lines and piston tables
are drawn by hypothesis; every outcome must be exit code 0, 2 (bad input,
with a message) or 3 (a run that went bad, with a message).  The runs are
tiny (at most 40 particles, t_end at most 0.005, 400 steps, 20 s), and the
examples are drawn from a fixed seed (``derandomize``) so that CI is
deterministic (``SPH1D_FUZZ_EXAMPLES=2000`` searches longer, from a random seed).
"""

import contextlib
import dataclasses
import io
import math
import os
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sph1d.cli import main
from sph1d.config import SECTIONS, Config, _toml_value

EXAMPLES = int(os.environ.get("SPH1D_FUZZ_EXAMPLES", "0"))  # a longer, random search: SPH1D_FUZZ_EXAMPLES=2000
FUZZ = settings(max_examples=EXAMPLES or 25, deadline=None, derandomize=not EXAMPLES, database=None, print_blob=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
CAPS = ["time.max_steps=400", "time.max_wall_time=20", "problem.reference_cells=64"]  # last: they win

KEYS = [f"{name}.{f.name}" for name in SECTIONS for f in dataclasses.fields(getattr(Config(), name))]
numbers = st.one_of(st.integers(-10**12, 10**12), st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([0, 1, -1, 0.5, 1e-300, 1e300, 2]))
scalars = st.one_of(numbers, st.booleans(), st.text(max_size=12),
                    st.sampled_from(["sod", "sedov", "piston", "wall", "centre", "free", "periodic", "problem", "auto"]))
values = st.recursive(scalars, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                       st.dictionaries(st.text(max_size=8), inner, max_size=3)),
                      max_leaves=8)
tables = st.lists(st.lists(st.one_of(numbers, st.booleans()), min_size=0, max_size=3), max_size=6)


def literal(value) -> str:
    """A value as a TOML literal (inf, nan and odd strings included), or raw text when TOML cannot hold it."""
    try:
        return _toml_value(value)
    except TypeError:
        return str(value)


def run_cli(argv):
    """The exit code of the sph1d command and its stderr; no exception may escape."""
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as stop:  # argparse's usage errors
            code = stop.code
    return code, err.getvalue()


def check(code, err):
    assert code in (0, 2, 3), (code, err)
    if code:
        assert err.strip(), "a failure without a message"


def tiny_run(source, *extra, outdir):
    return ["run", source, "-q", "--no-plot", "--overwrite", "-o", outdir, *extra, "--set", "particles.n=40",
            "--set", "time.t_end=0.005", *(a for cap in CAPS for a in ("--set", cap))]


@FUZZ
@given(problem=st.sampled_from(["sod", "custom", "noh", "sedov"]),
       overrides=st.lists(st.tuples(st.one_of(st.sampled_from(KEYS), st.text(max_size=15)),
                                    st.one_of(values, st.floats(-2.0, 5.0), st.integers(0, 4))), max_size=3))
def test_overrides(problem, overrides):
    with tempfile.TemporaryDirectory() as out:
        sets = [a for key, value in overrides for a in ("--set", f"{key}={literal(value)}")]
        check(*run_cli(["show-config", problem, *sets]))
        check(*run_cli(tiny_run(problem, *sets, outdir=out)))


@FUZZ
@given(table=tables, as_file=st.booleans(), side=st.sampled_from(["left", "right"]))
def test_piston_tables(table, as_file, side):
    with tempfile.TemporaryDirectory() as out:
        setting = literal(table)
        if as_file:
            path = Path(out) / "piston.csv"
            path.write_text("t,U\n" + "\n".join(",".join(map(str, row)) for row in table))
            setting = str(path)
        check(*run_cli(tiny_run("custom", "--set", f"boundaries.{side}=piston",
                                "--set", f"boundaries.{side}_velocity={setting}", outdir=out)))


@FUZZ
@given(data=st.dictionaries(st.one_of(st.sampled_from(list(SECTIONS)), st.text(max_size=8)),
                            st.one_of(values, st.dictionaries(st.sampled_from(KEYS).map(lambda k: k.split(".")[1]), values,
                                                              max_size=3)), max_size=4),
       garbage=st.one_of(st.none(), st.binary(max_size=64)))
def test_toml_files(data, garbage):
    with tempfile.TemporaryDirectory() as out:
        path = Path(out) / "fuzz.toml"
        if garbage is not None:
            path.write_bytes(garbage)
        else:
            lines = []
            for section, content in data.items():
                if isinstance(content, dict):
                    lines.append(f"[{literal(section)}]")
                    lines.extend(f"{literal(k) if not k.isidentifier() else k} = {literal(v)}" for k, v in content.items())
                else:
                    lines.insert(0, f"{literal(section)} = {literal(content)}")
            path.write_text("\n".join(lines) + "\n")
        check(*run_cli(["show-config", str(path)]))
        check(*run_cli(tiny_run(str(path), outdir=out)))


@FUZZ
@given(command=st.sampled_from(["exact", "reference", "converge", "show-config", "list", "cache"]),
       problem=st.sampled_from(["sod", "noh", "sedov", "blast", "nothing", "guderley"]),
       numbers=st.lists(st.sampled_from(["-n", "--t", "--t-end", "--levels", "--n0", "--nu"]).flatmap(
           lambda flag: st.tuples(st.just(flag), st.one_of(numbers.map(str), st.text(max_size=6)))), max_size=3),
       words=st.lists(st.text(max_size=10), max_size=2))
def test_command_lines(command, problem, numbers, words):
    argv = [command, problem, *(["-n", "64"] if command == "reference" else [])]  # a later -n wins
    for flag, value in numbers:
        if command in ("reference", "exact") and flag == "-n":
            value = str(min(abs(int(float(value))), 64)) if _finite(value) else value  # tiny grids
        if command == "reference" and flag == "--t-end" and _finite(value):
            value = str(math.copysign(min(abs(float(value)), 1.0), float(value)))  # short grid runs
        argv += [flag, value]
    if command == "converge":
        argv += ["--levels", "1"]  # a study is never run here, only its arguments checked
    if command == "cache":
        argv = ["cache", "info"]
    check(*run_cli(argv + words))


def _finite(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False
