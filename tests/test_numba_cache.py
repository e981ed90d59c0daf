"""The numba cache directory is keyed by the version and by every source file."""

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
