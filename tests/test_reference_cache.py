"""The on-disk cache of reference solutions."""

import numpy as np
import pytest

from sph1d.reference import Region, solve
from sph1d.reference import cache as reference_cache

KEY = {"problem": "sod", "scheme": "muscl", "n_cells": 40, "parameters": {"gamma": 1.4}}


def compute_counting(calls):
    def compute():
        calls.append(1)
        return solve("muscl", geometry="planar", r_min=0.0, r_max=1.0, n_cells=40, t_end=0.1,
                     initial=[Region(0.5, 1.0, 0.0, 1.0), Region(1.0, 0.125, 0.0, 0.1)], output_times=[0.05])

    return compute


def test_computes_once_then_loads_the_same_solution(tmp_path):
    calls = []
    first = reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    second = reference_cache.cached(dict(reversed(list(KEY.items()))), compute_counting(calls), directory=tmp_path)
    assert len(calls) == 1
    assert len(list(tmp_path.glob("*.npz"))) == 1
    for name in ("edges", "position", "mass", "density", "velocity", "pressure", "specific_internal_energy"):
        assert np.array_equal(first.field(name), second.field(name))
    assert (second.scheme, second.geometry, second.t, second.steps) == (first.scheme, first.geometry, first.t, first.steps)
    assert second.parameters == first.parameters
    assert [s.t for s in second.snapshots] == [0.05]
    assert np.array_equal(second.snapshots[0].density, first.snapshots[0].density)


def test_the_key_includes_the_package_version(tmp_path, monkeypatch):
    calls = []
    reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    monkeypatch.setattr(reference_cache, "__version__", "999.0")
    reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    assert len(calls) == 2
    assert len(list(tmp_path.glob("*.npz"))) == 2


def test_a_different_key_is_a_different_entry(tmp_path):
    calls = []
    reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    reference_cache.cached({**KEY, "n_cells": 41}, compute_counting(calls), directory=tmp_path)
    assert len(calls) == 2


def test_directory_from_the_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("SPH1D_CACHE_DIR", str(tmp_path / "here"))
    assert reference_cache.cache_directory() == tmp_path / "here" / "reference"
    monkeypatch.delenv("SPH1D_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert reference_cache.cache_directory() == tmp_path / "xdg" / "sph1d" / "reference"
    calls = []
    monkeypatch.setenv("SPH1D_CACHE_DIR", str(tmp_path / "env"))
    reference_cache.cached(KEY, compute_counting(calls))
    assert len(list((tmp_path / "env" / "reference").glob("*.npz"))) == 1


def test_an_unreadable_entry_is_recomputed(tmp_path):
    calls = []
    reference_cache.cache_path(KEY, tmp_path).write_bytes(b"not an npz file")
    reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    assert len(calls) == 1
    reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    assert len(calls) == 1


def test_keys_must_be_json(tmp_path):
    with pytest.raises(ValueError, match="not JSON-serialisable"):
        reference_cache.cached({"velocity": lambda t: t}, compute_counting([]), directory=tmp_path)
    with pytest.raises(ValueError, match="must be a mapping"):
        reference_cache.cached(["sod"], compute_counting([]), directory=tmp_path)


def test_compute_must_return_a_grid_solution(tmp_path):
    with pytest.raises(TypeError, match="not a GridSolution"):
        reference_cache.cached(KEY, lambda: {"density": 1}, directory=tmp_path)


@pytest.mark.parametrize("damage", ["truncated", "garbage", "empty", "bad member"])
def test_a_damaged_entry_is_discarded_with_a_warning_and_recomputed(tmp_path, caplog, damage):
    calls = []
    first = reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    path = reference_cache.cache_path(KEY, tmp_path)
    data = path.read_bytes()
    damaged = {"truncated": data[: len(data) // 2], "garbage": bytes(range(256)) * 8, "empty": b"",
               "bad member": data[:200] + bytes(len(data) - 400) + data[-200:]}[damage]
    path.write_bytes(damaged)
    again = reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)
    assert len(calls) == 2
    assert f"reference cache: cannot read {path}" in caplog.text and "recomputing" in caplog.text
    assert np.array_equal(again.field("density"), first.field("density"))
    reference_cache.cached(KEY, compute_counting(calls), directory=tmp_path)  # the entry is whole again
    assert len(calls) == 2
