"""The cache key of the grid reference: a function of the physics only, so that run, converge and paper share it."""

import pytest

import sph1d
from sph1d.model.setup import physical_setup
from sph1d.reference import cache as reference_cache
from sph1d.verify import studies
from sph1d.verify.comparison import ReferenceComparison

CELLS = 32768


def comparison(source="blast", overrides=(), cells=CELLS, nu=None):
    config = sph1d.load_config(source, nu=nu, overrides=list(overrides))
    setup = physical_setup(config)
    return ReferenceComparison(config, (setup.left, setup.right), setup.eos, cells)


def path(source="blast", overrides=(), cells=CELLS, times=(0.038,), nu=None):
    return reference_cache.cache_path(comparison(source, overrides, cells, nu).key(times))


@pytest.mark.parametrize("overrides", [
    ["problem.compare=reference"], ["problem.compare=exact"], ["problem.description='another'"],
    ["problem.reference_cells=1024"], ["particles.n=8000", "particles.spacing=equal-mass"],
    ["sph.scheme=paper"], ["sph.alpha=2.0", "sph.xsph=0.0", "sph.kernel=quintic"], ["engine.threads=1"],
    ["output.name=other"], ["time.courant=0.2", "time.stepping=global"],
    ["initial.regions=[{r_max = 0.1, density = 1, pressure = 1000}, {r_max = 0.9, density = 1, pressure = 0.01}, "
     "{r_max = 1, density = 1, velocity = 0, pressure = 100}]"],  # integers and an omitted velocity: the same state
])
def test_fields_of_the_sph_run_or_the_comparison_leave_the_key(overrides):
    assert path(overrides=overrides) == path()


@pytest.mark.parametrize("overrides, cells, times", [
    (["eos.gamma=1.6"], CELLS, (0.038,)),
    (["initial.regions=[{r_max = 0.1, density = 1.0, pressure = 999.0}, {r_max = 0.9, density = 1.0, pressure = 0.01}, "
      "{r_max = 1.0, density = 1.0, pressure = 100.0}]"], CELLS, (0.038,)),
    (["geometry.r_min=-0.5"], CELLS, (0.038,)),
    (["boundaries.right=piston", "boundaries.right_velocity=-0.5"], CELLS, (0.038,)),
    (["time.t_start=0.001", "time.t_end=0.039"], CELLS, (0.038,)),
    ([], 16384, (0.038,)),
    ([], CELLS, (0.03,)),
    ([], CELLS, (0.03, 0.038)),
])
def test_a_change_of_physics_or_grid_is_another_entry(overrides, cells, times):
    assert path(overrides=overrides, cells=cells, times=times) != path()


def test_the_gas_law_enters_with_its_own_parameters():
    isothermal = ["eos.kind=isothermal", "initial.regions=[{r_max = 0.5, density = 1.0}, {r_max = 1.0, density = 0.25}]"]
    base = path("sod", isothermal, times=(0.2,))
    assert path("sod", isothermal + ["eos.gamma=1.6"], times=(0.2,)) == base  # no gamma in an isothermal gas
    assert path("sod", isothermal + ["eos.sound_speed=2.0"], times=(0.2,)) != base
    assert path("sod", ["eos.sound_speed=2.0"], times=(0.2,)) == path("sod", times=(0.2,))  # nor c in an ideal one


class Looked(Exception):
    """Raised by the stand-in of the cache once it has seen the key."""


def test_converge_and_paper_ask_the_cache_for_one_entry(monkeypatch):
    """``sph1d converge blast`` (compare = auto) and ``sph1d paper`` (against the reference) look up the
    same file; nothing is computed."""
    asked = []

    def look(key, compute, directory=None):
        asked.append(reference_cache.cache_path(key, directory))
        raise Looked

    monkeypatch.setattr(reference_cache, "cached", look)
    config = sph1d.load_config("blast")
    for against in ("auto", "reference"):
        with pytest.raises(Looked):
            studies._reference(config, against, 8000)
    assert len(asked) == 2 and asked[0] == asked[1]
