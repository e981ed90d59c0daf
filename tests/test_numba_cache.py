"""The numba cache directory is keyed by the version and by every source file; numba compiles with the cycle
collector made rare."""

import shutil

import numba

import sph1d
from sph1d import jit_cache


def test_numba_uses_the_directory_of_this_version_and_these_sources():
    assert numba.config.CACHE_DIR == str(jit_cache.cache_directory())
    assert f"numba-{sph1d.__version__}-{jit_cache.source_hash()}" in numba.config.CACHE_DIR


def test_any_change_of_any_source_file_is_a_new_directory(tmp_path):
    """sph/kernels.py is inlined into every pair loop: an edit there must not reuse code compiled from tiles.py."""
    copy = tmp_path / "sph1d"
    shutil.copytree(jit_cache.PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = jit_cache.source_hash(copy)
    assert before == jit_cache.source_hash(jit_cache.PACKAGE)
    kernels = copy / "sph" / "kernels.py"
    kernels.write_text(kernels.read_text().replace("return 0.25 * a * a * a - b * b * b", "return 0.25 * a * a * a - 1.0 * b * b * b"))
    edited = jit_cache.source_hash(copy)
    assert edited != before
    (copy / "sph" / "new_module.py").write_text("X = 1\n")
    assert jit_cache.source_hash(copy) not in (before, edited)


def test_old_directories_are_pruned(tmp_path):
    current = tmp_path / "numba-9.9-current"
    old = tmp_path / "numba-0.0-old"
    recent = tmp_path / "numba-0.0-recent"
    other = tmp_path / "reference"  # not ours
    for path in (current, old, recent, other):
        path.mkdir()
    long_ago = 1e9  # 2001
    import os

    os.utime(old, (long_ago, long_ago))
    os.utime(other, (long_ago, long_ago))
    jit_cache._prune(current)
    assert current.exists() and recent.exists() and other.exists()
    assert not old.exists()


def test_the_first_run_says_it_compiles(tmp_path, monkeypatch, capsys):
    from sph1d.cli import main

    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    assert jit_cache.nothing_compiled()
    assert main(["list"]) == 0
    assert "compiling" not in capsys.readouterr().err  # list runs nothing compiled
    main(["run", "sod", "-n", "10", "--no-plot", "-q", "-o", str(tmp_path / "out"), "--set", "problem.compare=none"])
    assert "first run of this version: compiling" in capsys.readouterr().err
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "f.nbi").write_bytes(b"")
    assert not jit_cache.nothing_compiled()


LOOPS = """
import numba


@numba.njit(cache=True)
def twice(x):
    return 2.0 * x


@numba.njit(cache=True)
def thrice(x):
    return 3.0 * x
"""


def _load_and_call(path):
    """Import the module at ``path`` afresh (new dispatchers, so numba reads its cache) and call both functions."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("loops", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert (module.twice(21.0), module.thrice(14.0)) == (42.0, 42.0)


def test_a_damaged_numba_cache_file_is_discarded_and_compiled_again(tmp_path, monkeypatch, caplog):
    """A truncated index (of twice), a garbage data file (of thrice): each is removed with a warning,
    and the next load reads the cache again."""
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "cache"))
    path = tmp_path / "loops.py"
    path.write_text(LOOPS)
    _load_and_call(path)  # compiles and stores
    index = next((tmp_path / "cache").rglob("loops.twice-*.nbi"))
    data = next((tmp_path / "cache").rglob("loops.thrice-*.nbc"))
    index.write_bytes(index.read_bytes()[:20])
    data.write_bytes(b"\x80\x04garbage")
    _load_and_call(path)
    for damaged in (index, data):
        assert f"numba cache: {damaged} cannot be read" in caplog.text and "compiling again" in caplog.text
    caplog.clear()
    _load_and_call(path)
    assert "cannot be read" not in caplog.text  # stored whole again
    assert index.stat().st_size > 20


def test_cache_info_and_clear_say_where_and_empty_both_caches(tmp_path, monkeypatch, capsys):
    from sph1d.cli import main
    from sph1d.reference import cache as reference_cache

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba"))
    monkeypatch.setenv("SPH1D_CACHE_DIR", str(tmp_path / "sph1d"))
    compiled = tmp_path / "numba" / "numba-0.0-old" / "sph"
    compiled.mkdir(parents=True)
    (compiled / "f.nbi").write_bytes(b"x" * 1000)
    (compiled / "f.1.nbc").write_bytes(b"y" * 2000)
    (tmp_path / "numba" / "unrelated.txt").write_text("not ours")
    reference_cache.cache_directory().mkdir(parents=True)
    (reference_cache.cache_directory() / "abc.npz").write_bytes(b"z" * 500_000)
    assert main(["cache", "info"]) == 0
    out = capsys.readouterr().out
    assert str(tmp_path / "numba") in out and str(reference_cache.cache_directory()) in out
    assert "1 entries, 2 files, 0.0 MB" in out and "1 entries, 1 files, 0.5 MB" in out
    assert main(["cache", "clear"]) == 0
    assert "removed 2 files" in capsys.readouterr().out
    assert not (tmp_path / "numba" / "numba-0.0-old").exists() and not any(reference_cache.cache_directory().iterdir())
    assert (tmp_path / "numba" / "unrelated.txt").exists()
    main(["cache", "info"])
    assert capsys.readouterr().out.count("0 entries, 0 files") == 2


def test_the_cycle_collector_runs_rarely_while_numba_compiles_and_as_before_after():
    import gc

    from numba import njit
    from numba.core import event

    seen = []

    class Probe(event.Listener):  # registered after sph1d's listener, so it sees what that one set
        def on_start(self, ev):
            seen.append(gc.get_threshold())

        def on_end(self, ev):
            seen.append(gc.get_threshold())

    before = gc.get_threshold()
    probe = Probe()
    event.register("numba:compile", probe)
    try:
        njit(lambda x: x + 1)(1)  # a new function: compiled here
    finally:
        event.unregister("numba:compile", probe)
    assert seen[0] == jit_cache.RARE_COLLECTION != before
    assert seen[-1] == before == gc.get_threshold()
