"""The physical set-up of a configuration: its equation of state and its two ends.

:func:`physical_setup` resolves the prescribed functions of time that a
problem module provides (a piston's path, an isothermal c(t)); the SPH
engine, the reference solver and the exact solutions are all set up from it.
"""


from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from sph1d.config import Config
from sph1d.model.boundaries import Boundary, boundary_from_config
from sph1d.model.eos import EOS, EquationOfState


@dataclass
class Setup:
    """The equation of state and the two ends of a configuration."""

    eos: EquationOfState
    left: Boundary
    right: Boundary


def build_eos(config: Config, sound_speed: Callable[[float], float] | None = None) -> EquationOfState:
    """The EOS of a configuration; a prescribed c(t) comes from ``sound_speed`` or the problem's hook."""
    from sph1d.problems import get_problem

    problem = get_problem(config.problem.name)
    if sound_speed is None and hasattr(problem, "sound_speed") and config.eos.kind == "isothermal":
        sound_speed = problem.sound_speed(config)
    return EOS[config.eos.kind].from_config(config.eos, sound_speed)


def physical_setup(config: Config, *, left_velocity=None, right_velocity=None, sound_speed=None) -> Setup:
    """The EOS and the two boundaries of ``config``; the keywords override what the config or problem prescribes."""
    from sph1d.problems import get_problem

    problem = get_problem(config.problem.name)
    return Setup(
        eos=build_eos(config, sound_speed),
        left=boundary_from_config(config, "left", left_velocity, problem),
        right=boundary_from_config(config, "right", right_velocity, problem),
    )
