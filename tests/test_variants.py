"""The loops compiled for a run's choices of code (sph.variants): what is bound, what is shared, and that a
run compiles only its own path."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from numba import njit
from numba.core.errors import TypingError

from sph1d import load_config
from sph1d.engine.simulation import Simulation
from sph1d.sph import fused, gather, ghosts, tiles, variants
from sph1d.sph.layout import XH, XR

PLANAR = {"NU": 0, "KERNEL": 0, "FORMULATION": variants.PAPER, "ENERGY": variants.STANDARD, "VECTOR": True,
          "SWITCH": False}


def test_what_each_loop_reads():
    assert variants.reads(tiles.tile_rates) == set(variants.CONSTANTS)
    assert variants.reads(gather.gather_density) == {"NU", "KERNEL", "FORMULATION"}
    assert variants.reads(ghosts.pack) == {"NU"}
    assert variants.reads(fused.spacing_lengths) == set()


def test_a_loop_that_reads_no_constant_is_shared_and_copies_are_made_once():
    assert variants.specialised(fused.spacing_lengths, PLANAR) is fused.spacing_lengths
    first = variants.specialised(gather.gather_density, PLANAR)
    assert first is variants.specialised(gather.gather_density, dict(PLANAR))
    assert first is not gather.gather_density


def test_copies_are_named_after_the_constants_they_read():
    # numba's cache files are named after the qualified name: two sets of constants, two names
    sphere = dict(PLANAR, NU=2, FORMULATION=variants.FORMULATIONS.code("omang"))
    names = {variants.specialised(gather.gather_density, c).py_func.__qualname__ for c in (PLANAR, sphere)}
    assert names == {"gather_density__nu0_cubic_paper", "gather_density__nu2_cubic_omang"}
    # the viscosity switch adds to the name of what reads it, its absence nothing
    switched = {variants.specialised(gather.gather_rates, dict(sphere, SWITCH=on)).py_func.__qualname__
                for on in (0, 1)}
    assert switched == {"gather_rates__nu2_cubic_omang_standard", "gather_rates__nu2_cubic_omang_standard_switch"}
    # a constant it does not read is not in the name: the ghosts are the same for every kernel
    assert variants.specialised(ghosts.pack, dict(PLANAR, KERNEL=3)) is variants.specialised(ghosts.pack, PLANAR)


def test_a_missing_constant_is_named():
    with pytest.raises(KeyError, match="ENERGY"):
        variants.specialised(gather.gather_rates, {"NU": 0, "KERNEL": 0, "FORMULATION": 0})


def test_a_loop_compiled_without_its_constants_fails_at_once():
    X = np.zeros((12, 4))
    X[XR] = np.arange(4.0)
    X[XH] = 1.0
    with pytest.raises(TypingError, match="NU"):
        njit(gather.gather_density.py_func)(X, 0, 4, None)


def test_choices_that_make_no_difference_share_their_code():
    config = load_config("sod")
    record = Simulation(config).scheme.record
    planar = variants.loop_constants(record)
    omang = record._replace(formulation=variants.FORMULATIONS.code("omang"))
    assert planar["FORMULATION"] == variants.loop_constants(omang)["FORMULATION"]
    auto = variants.loop_constants(record._replace(energy=variants.ENERGIES.code("auto")))
    assert auto["ENERGY"] == variants.STANDARD


TYPED = r"""
import json, sys
import sph1d
from numba.core.dispatcher import Dispatcher
from sph1d.engine.simulation import Simulation
from sph1d.sph import averaged, compatible, variants
config = sph1d.load_config("sod", n=60, overrides=["problem.compare=none", "time.t_end=0.001", "time.outputs=[]"])
Simulation(config).run()
typed = []
for module in (averaged, compatible):
    typed += [name for name, f in vars(module).items() if isinstance(f, Dispatcher) and f.signatures]
typed += [f.py_func.__qualname__ for f in variants._COPIES.values() if f.signatures]
print(json.dumps(typed))
"""


def test_a_planar_run_never_types_the_averaged_kernels_or_the_compatible_update():
    out = subprocess.run([sys.executable, "-c", TYPED], capture_output=True, text=True, env=os.environ.copy(),
                         check=True)
    typed = json.loads(out.stdout.strip().splitlines()[-1])
    assert any(name.startswith("fused_step__nu0") for name in typed)  # the run did compile (or load) its step
    assert not [name for name in typed if "averaged" in name or "shell" in name or "ring" in name], typed
    assert not [name for name in typed if name in ("finish", "powers", "gathers", "shifts", "ghost_shifts")], typed
    assert not [name for name in typed if "nu1" in name or "nu2" in name or "compatible" in name], typed
