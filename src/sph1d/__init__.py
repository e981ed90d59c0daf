"""sph1d: one-dimensional planar, cylindrical and spherical gas dynamics by SPH.

The public API::

    import sph1d
    config = sph1d.load_config("sod", nu=2, n=600, overrides=["sph.alpha=1.5"])
    config.sph.formulation = "paper"          # any field can be changed
    simulation = sph1d.Simulation(config)
    result = simulation.run()                 # a RunResult: final state, snapshots, balance
    result.final.density, result.snapshots    # arrays, no files
    comparison, profile, l1 = simulation.compare(result.final)   # exact or reference, L1(rho)
"""

from sph1d import _cache
from sph1d._version import __version__

_cache.configure()  # before any compiled module: the numba cache of this version and these sources

from sph1d.comparison import Comparison, Profile, comparison_for
from sph1d.config import Config, ConfigError, apply_overrides, to_toml
from sph1d.io import read_run
from sph1d.problems import PROBLEMS, default_config, load_config
from sph1d.simulation import RunResult, Simulation, SimulationError, run
from sph1d.state import ParticleState

__all__ = [
    "__version__",
    "Comparison",
    "Config",
    "ConfigError",
    "PROBLEMS",
    "ParticleState",
    "Profile",
    "RunResult",
    "Simulation",
    "SimulationError",
    "apply_overrides",
    "comparison_for",
    "default_config",
    "load_config",
    "read_run",
    "run",
    "to_toml",
]
