"""sph1d: one-dimensional planar, cylindrical and spherical gas dynamics by SPH.

The public API::

    import sph1d
    config = sph1d.load_config("sod", nu=2, n=600, overrides=["sph.alpha=1.5"])
    config.sph.formulation = "paper"          # any field can be changed
    noh = sph1d.load_config("noh", nu=2, overrides=["sph.scheme=paper"])     # a whole set of fields by one name
    noh = sph1d.apply_overrides(noh, ["sph.scheme=classic", "sph.alpha=2"])  # after loading too; alpha wins
    simulation = sph1d.Simulation(config)
    result = simulation.run()                 # a RunResult: final state, snapshots, balance
    result.final.density, result.snapshots    # arrays, no files
    comparison, profile, l1 = simulation.compare(result.final)   # exact or reference, L1(rho)
    rows = sph1d.sweep(config, vary={"sph.alpha": [0.5, 1, 2], "n": [500, 1000]})   # a list of records, one per run
    more = sph1d.restart("out/sod.h5", t_end=0.4)   # a run continued from a snapshot of its file

A scheme (``sph.scheme``, :mod:`sph1d.schemes`) named in the overrides or in a TOML file sets its
fields (a field given beside it wins); assigning ``config.sph.scheme`` changes only the name.
"""

from __future__ import annotations

import importlib
import time
from typing import TYPE_CHECKING

_IMPORTED = time.perf_counter()  # where the process's own start is unknown, a run's time "in all" starts here

from sph1d import jit_cache  # noqa: E402
from sph1d._version import __version__  # noqa: E402

jit_cache.configure()  # before any compiled module: the numba cache of this version and these sources

from sph1d.config import Config, ConfigError, apply_overrides, to_toml  # noqa: E402
from sph1d.problems import PROBLEMS, default_config, load_config  # noqa: E402
from sph1d.state import ParticleState  # noqa: E402

# loaded on first use, so that importing sph1d loads neither numba nor h5py
_LAZY = {
    "RunInterrupted": "sph1d.engine.simulation",
    "RunResult": "sph1d.engine.simulation",
    "Simulation": "sph1d.engine.simulation",
    "SimulationError": "sph1d.engine.simulation",
    "run": "sph1d.engine.simulation",
    "restart": "sph1d.engine.restart",
    "read_run": "sph1d.io",
    "Comparison": "sph1d.verify.comparison",
    "Profile": "sph1d.verify.comparison",
    "comparison_for": "sph1d.verify.comparison",
    "sweep": "sph1d.verify.sweep",
}
_SUBPACKAGES = ("engine", "exact", "model", "reference", "sph", "verify")

if TYPE_CHECKING:
    from sph1d.engine.restart import restart
    from sph1d.engine.simulation import RunInterrupted, RunResult, Simulation, SimulationError, run
    from sph1d.io import read_run
    from sph1d.verify.comparison import Comparison, Profile, comparison_for
    from sph1d.verify.sweep import sweep


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    elif name in _SUBPACKAGES:
        value = importlib.import_module(f"sph1d.{name}")
    else:
        raise AttributeError(f"module 'sph1d' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY) | set(_SUBPACKAGES))


__all__ = [
    "__version__",
    "Comparison",
    "Config",
    "ConfigError",
    "PROBLEMS",
    "ParticleState",
    "Profile",
    "RunInterrupted",
    "RunResult",
    "Simulation",
    "SimulationError",
    "apply_overrides",
    "comparison_for",
    "default_config",
    "load_config",
    "read_run",
    "restart",
    "run",
    "sweep",
    "to_toml",
]
