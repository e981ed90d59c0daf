"""The automatic thread count is made again as a run goes (sph1d.engine.threads.ThreadChoice), and a run
whose count changes gives the numbers of one thread bit for bit."""

import numba
import numpy as np
import pytest

import sph1d
from sph1d.engine import threads


def _machine(monkeypatch, busy_now, later):
    """A 2-core machine with ``busy_now`` cores busy elsewhere at the start and then, look by look, ``later``
    (a list, consumed); every call of ThreadChoice.now() looks."""
    monkeypatch.setattr(threads, "RECHECK", 0.0)
    monkeypatch.setattr(threads, "usable_cores", lambda: 2)
    monkeypatch.setattr(threads, "busy_cores", lambda sample=0.0: busy_now)
    looks = []

    def busy_between(first, second):
        looks.append(second)
        return later.pop(0) if later else None

    monkeypatch.setattr(threads, "_busy_between", busy_between)
    return looks


def test_the_automatic_choice_gives_up_a_shared_core_and_takes_it_back(monkeypatch):
    _machine(monkeypatch, 0.0, [1.0, 0.9, 0.0, None])
    choice = threads.ThreadChoice(0, 20_000, 10_000, 2)
    assert choice.threads == 2
    assert [choice.now() for _ in range(4)] == [1, 1, 2, 2]  # None (unknown): no change
    assert choice.changes == 2


def test_a_set_count_or_a_small_run_never_looks_again(monkeypatch):
    looks = _machine(monkeypatch, 0.0, [1.0] * 10)
    for choice in (threads.ThreadChoice(2, 20_000, 10_000, 2), threads.ThreadChoice(1, 20_000, 10_000, 2),
                   threads.ThreadChoice(0, 5_000, 10_000, 2), threads.ThreadChoice(0, 20_000, 10_000, 1)):
        first = choice.threads
        assert [choice.now() for _ in range(3)] == [first] * 3
    assert looks == []


def test_the_first_look_at_a_machine_half_busy_takes_one_thread(monkeypatch):
    _machine(monkeypatch, 1.0, [0.0])
    choice = threads.ThreadChoice(0, 20_000, 10_000, 2)
    assert choice.threads == 1 and choice.now() == 2


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two threads")
@pytest.mark.parametrize("problem,nu,n,overrides", [
    ("sod", 0, 3000, ["time.stepping=global", "time.t_end=0.01"]),    # six tiles of 512 on two threads
    ("sedov", 2, 2000, ["time.stepping=block", "time.t_end=0.004"]),  # several chunks a thread
])
def test_a_run_whose_thread_count_changes_gives_the_numbers_of_one_thread(monkeypatch, problem, nu, n, overrides):
    def run(threads_setting):
        config = sph1d.load_config(problem, nu=nu, n=n, overrides=[
            "problem.compare=none", "engine.parallel_from=100", f"engine.threads={threads_setting}", *overrides])
        simulation = sph1d.Simulation(config)
        seen = []
        now = simulation.stepper.choice.now
        simulation.stepper.choice.now = lambda: seen.append(now()) or seen[-1]
        return simulation.run(), seen

    one, _ = run(1)
    _machine(monkeypatch, 0.0, [1.0, 0.0] * 100_000)  # two cores, then one, two, one, ...
    changing, seen = run(0)
    assert seen.count(1) >= 3 and seen.count(2) >= 3  # (a call per step, or per batch of block substeps)
    for name in ("r", "u", "e", "rho", "p", "h"):
        assert np.array_equal(getattr(one.final, name), getattr(changing.final, name)), name
    assert one.steps == changing.steps and one.balance.energy_imbalance == changing.balance.energy_imbalance
