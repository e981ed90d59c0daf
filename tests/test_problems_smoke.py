"""Every registered problem in every geometry it supports runs a few steps."""

import numpy as np
import pytest
import tomllib

import sph1d
from sph1d.config import to_toml
from sph1d.problems import PROBLEMS

CASES = [(name, nu) for name, module in PROBLEMS.items() for nu in module.GEOMETRIES]
#: the block-stepped point explosion in a cylinder, with -m slow: it alone would compile the cylinder's block
#: steps for the default run (37 s on a 2 GHz core); tests/test_block_steps.py runs them there with -m slow too
RUNS = [pytest.param(name, nu, marks=pytest.mark.slow) if (name, nu) == ("sedov", 1) else (name, nu)
        for name, nu in CASES]


@pytest.mark.parametrize("name,nu", RUNS)
def test_problem_runs_a_few_steps(name, nu):
    config = sph1d.load_config(name, nu=nu, overrides=["problem.compare=none"])
    config.particles.n = max(20, config.particles.n // 50)
    simulation = sph1d.Simulation(config)
    steps = []
    span = config.time.t_end - config.time.t_start

    class Enough(Exception):
        pass

    def stop_after_five(state, dt, step):
        steps.append(dt)
        assert np.all(np.isfinite(state.rho)) and np.all(np.isfinite(state.u))
        if step >= 5:
            raise Enough

    try:
        simulation.run(on_step=stop_after_five)
    except Enough:
        pass
    assert len(steps) >= 1 and all(0.0 < dt <= span for dt in steps)


@pytest.mark.parametrize("name,nu", CASES)
def test_default_config_is_complete_and_round_trips(name, nu):
    config = sph1d.default_config(name, nu)
    text = to_toml(config)
    tomllib.loads(text)
    assert sph1d.config.from_toml_text(text) == config
