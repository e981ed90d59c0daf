"""One executor for every study: independent runs on local worker processes or on a Dask cluster.

``sph1d sweep``, ``sph1d converge`` and ``sph1d paper`` hand their runs to
an :class:`Executor` made by :func:`make_executor`:

- ``workers = 1``: :class:`InlineExecutor`, one run after another in this process;
- otherwise, with no scheduler: :class:`LocalExecutor`, worker processes on this
  machine (``concurrent.futures``), one per core unless told otherwise;
- with a scheduler address (the argument, else ``$SPH1D_SCHEDULER``):
  :class:`DaskExecutor`, the runs go to an existing Dask cluster
  (``distributed``, the optional extra ``sph1d[dask]``).

Each gives back an :class:`Outcome` per run as the runs finish (with a
progress bar on a terminal), or, through :meth:`Executor.submit`, starts
runs now and gives their values when asked (a :class:`Batch`), so that a
study can hand over the runs of its later parts before it works on its
first (``sph1d paper``: the point explosion's long run goes to a worker
while this process computes the blast waves' reference).  An exception
raised by a run comes back as a failed outcome with its type and message,
never as the end of the study.
Every worker calls ``warm`` once when it starts (a tiny run that loads or
compiles the numba code), not once per run.  Local workers are forked from
this process, which calls it first: they start with the code loaded (and an
empty numba cache is compiled once, not by each worker).  A local worker process that dies takes the pool with it: the
runs not finished are given to a new pool, each at most ``retries`` times
more.  On Dask, the scheduler itself gives the run of a worker that died to
another worker (``distributed.scheduler.allowed-failures`` times).
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import pickle
import sys
import uuid
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Sequence

from sph1d.config import ConfigError
from sph1d.jit_cache import nothing_compiled

log = logging.getLogger(__name__)

SCHEDULER_ENV = "SPH1D_SCHEDULER"
RETRIES = 2


@dataclass
class Outcome:
    """What came back of one run: ``value`` if it ended, else the ``error`` (when it could travel back),
    its type name ``kind`` and its ``message``."""

    index: int
    value: Any = None
    error: BaseException | None = None
    kind: str = ""
    message: str = ""

    @property
    def ok(self) -> bool:
        return not self.kind

    def unwrap(self):
        """The value, or the run's exception raised here (a RuntimeError with its message if it did not travel)."""
        if self.ok:
            return self.value
        if self.error is not None:
            raise self.error
        raise RuntimeError(f"{self.kind}: {self.message}")


def call(fn: Callable, item) -> Outcome:
    """``fn(item)`` as an :class:`Outcome` (runs in the worker): an exception becomes a failed outcome,
    carrying the exception itself if it can be pickled."""
    try:
        return Outcome(-1, value=fn(item))
    except Exception as err:  # noqa: BLE001 - every failure of a run is a row, never the end of the study
        try:
            pickle.dumps(err)
            error = err
        except Exception:  # noqa: BLE001
            error = None
        return Outcome(-1, error=error, kind=type(err).__name__, message=str(err))


def scheduler_address(scheduler: str | None = None) -> str | None:
    """The scheduler to use: ``scheduler`` if given, else ``$SPH1D_SCHEDULER``, else None (local)."""
    return scheduler or os.environ.get(SCHEDULER_ENV) or None


def make_executor(scheduler: str | None = None, workers: int | None = None,
                  warm: Callable[[], None] | None = None, progress: bool = True) -> "Executor":
    """The executor of a study: Dask if a scheduler is named (argument or ``$SPH1D_SCHEDULER``),
    else local worker processes (``workers``: default one per core; 1 runs them in this process)."""
    if workers is not None and workers < 1:
        raise ConfigError(f"--workers {workers}: at least 1 worker is needed")
    address = scheduler_address(scheduler)
    if address:
        return DaskExecutor(address, warm=warm, progress=progress)
    workers = workers or os.cpu_count() or 1
    if workers == 1:
        return InlineExecutor(warm=warm, progress=progress)
    return LocalExecutor(workers, warm=warm, progress=progress)


class Executor:
    """Runs ``fn(item)`` for independent items; a context manager (closing it ends its workers).

    ``workers`` is how many runs go side by side (what a study uses to give each run one thread).
    """

    name = ""
    workers = 1

    def __init__(self, warm: Callable[[], None] | None = None, progress: bool = True):
        self.warm = warm
        self.progress = progress

    def outcomes(self, fn: Callable, items: Sequence, label: str = "runs") -> Iterator[Outcome]:
        """An :class:`Outcome` for each item as it finishes (``index``: its place in ``items``)."""
        items = list(items)
        with self._bar(len(items), label) as bar:
            for outcome in self._outcomes(fn, items):
                bar.update(1)
                yield outcome

    def map(self, fn: Callable, items: Sequence, label: str = "runs") -> list:
        """``[fn(item) for item in items]``, run side by side; once all have ended, the first failure is raised here."""
        outcomes = sorted(self.outcomes(fn, items, label), key=lambda o: o.index)
        return [outcome.unwrap() for outcome in outcomes]

    def submit(self, fn: Callable, items: Sequence, label: str = "runs") -> "Batch":
        """Start ``fn(item)`` for every item now, beside whatever runs already (here: when asked)."""
        return Batch(self, fn, list(items), label)

    def _outcomes(self, fn, items) -> Iterator[Outcome]:
        raise NotImplementedError

    def _bar(self, total: int, label: str):
        from tqdm import tqdm

        return tqdm(total=total, desc=f"{label} ({self.name})", unit="run", file=sys.stderr,
                    disable=None if self.progress else True, delay=1.0)

    def close(self) -> None:
        """End the workers (if any)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class Batch:
    """Runs handed to an executor ahead of their use: :meth:`results` is ``executor.map(fn, items)``.

    This base runs them when asked (one process has nothing to put beside
    the work of the moment); the pools start them at once (``started``).
    """

    started = False

    def __init__(self, executor: Executor, fn: Callable, items: list, label: str):
        self.executor, self.fn, self.items, self.label = executor, fn, items, label

    def results(self, done: Callable[[int], None] | None = None) -> list:
        """The values in the order of the items; the first failure is raised here, once all have ended.

        ``done(index)`` is called as each item ends (a progress report).
        """
        outcomes = {}
        for outcome in self.executor.outcomes(self.fn, self.items, self.label):
            outcomes[outcome.index] = outcome
            if done is not None:
                done(outcome.index)
        return [outcomes[index].unwrap() for index in range(len(self.items))]


class _PoolBatch(Batch):
    """Runs submitted to a local process pool when the batch is made."""

    started = True

    def __init__(self, executor: "LocalExecutor", fn, items, label):
        super().__init__(executor, fn, items, label)
        self._pool = executor._start()
        self._futures = [self._pool.submit(call, fn, item) for item in items]

    def results(self, done=None) -> list:
        from concurrent.futures import CancelledError, as_completed

        outcomes, lost = {}, []
        index_of = {future: index for index, future in enumerate(self._futures)}
        for future in as_completed(self._futures):
            index = index_of[future]
            try:
                outcomes[index] = future.result()
            except (BrokenProcessPool, CancelledError):  # a worker died (here or in a study that shared the pool)
                lost.append(index)
                continue
            if done is not None:
                done(index)
        if lost:  # again, with the retries of Executor.map on a new pool
            lost.sort()
            log.warning("a worker process died; %d submitted runs run again", len(lost))
            if self.executor._pool is self._pool:  # not yet replaced by the study that saw it break
                self.executor._discard_broken_pool()
            again = self.executor.outcomes(self.fn, [self.items[k] for k in lost], self.label)
            for outcome in again:
                outcomes[lost[outcome.index]] = outcome
                if done is not None:
                    done(lost[outcome.index])
        return [outcomes[index].unwrap() for index in range(len(self.items))]


class _DaskBatch(Batch):
    """Runs submitted to the Dask cluster when the batch is made."""

    started = True

    def __init__(self, executor: "DaskExecutor", fn, items, label):
        super().__init__(executor, fn, items, label)
        executor._warm_workers()
        batch = uuid.uuid4().hex[:8]
        self._futures = [executor.client.submit(call, fn, item, key=f"sph1d-run-{batch}-{index}", pure=False)
                         for index, item in enumerate(items)]

    def results(self, done=None) -> list:
        outcomes = []
        for future in self._futures:  # in the order of the items (done reports them so)
            try:
                outcomes.append(future.result())
            except Exception as err:  # noqa: BLE001 - KilledWorker and the like: the run failed
                outcomes.append(Outcome(len(outcomes), kind=type(err).__name__, message=str(err)))
            if done is not None:
                done(len(outcomes) - 1)
        return [outcome.unwrap() for outcome in outcomes]


class InlineExecutor(Executor):
    """One run after another in this process."""

    name = "this process"

    def _outcomes(self, fn, items):
        if items and self.warm is not None:
            _warm(self.warm)
            self.warm = None
        from sph1d.engine.simulation import RunInterrupted

        for index, item in enumerate(items):
            outcome = call(fn, item)
            if isinstance(outcome.error, RunInterrupted):  # Ctrl-C here stops the study, not only this run
                raise outcome.error
            outcome.index = index
            yield outcome


def initialise(warm) -> None:
    """A worker's start: the warm-up run (whose failure only costs the time: the runs report their own errors)."""
    _warm(warm)


def _warm(warm) -> None:
    if warm is not None:
        try:
            warm()
        except Exception as err:  # noqa: BLE001
            log.info("the warm-up run failed (%s); the runs load the compiled code themselves", err)


class LocalExecutor(Executor):
    """Worker processes on this machine (a process pool kept for the executor's life)."""

    name = "local processes"

    def __init__(self, workers: int, warm=None, progress: bool = True, retries: int = RETRIES):
        super().__init__(warm, progress)
        self.workers = workers
        self.retries = retries
        self._pool = None
        self._warm_here = multiprocessing.get_start_method() == "fork" or nothing_compiled()

    def _start(self) -> ProcessPoolExecutor:
        if self._pool is None:
            if self.warm is not None and self._warm_here:
                _warm(self.warm)  # once here: forked workers start with the code loaded (or compiled once, not by each)
                self._warm_here = False
            self._pool = ProcessPoolExecutor(max_workers=self.workers, initializer=initialise, initargs=(self.warm,))
        return self._pool

    def submit(self, fn, items, label="runs") -> Batch:
        return _PoolBatch(self, fn, list(items), label)

    def _discard_broken_pool(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def _outcomes(self, fn, items):
        if len(items) == 1:  # nothing goes beside it: here, where its code is loaded, not in a worker that loads it again
            yield from InlineExecutor(progress=False)._outcomes(fn, items)
            return
        waiting = dict(enumerate(items))
        attempts = dict.fromkeys(waiting, 0)
        while waiting:
            pool = self._start()
            futures = {pool.submit(call, fn, item): index for index, item in waiting.items()}
            broken = False
            pending = set(futures)
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    index = futures[future]
                    try:
                        outcome = future.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    outcome.index = index
                    del waiting[index]
                    yield outcome
            if broken:
                self._discard_broken_pool()
                for index in list(waiting):
                    attempts[index] += 1
                    if attempts[index] > self.retries:
                        del waiting[index]
                        yield Outcome(index, kind="WorkerDied",
                                      message=f"a worker process died during this run ({attempts[index]} times)")
                log.warning("a worker process died; %d runs go to a new pool", len(waiting))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class DaskExecutor(Executor):
    """The runs of a study on an existing Dask cluster (``distributed.Client`` to its scheduler).

    The warm-up is a worker plugin: every worker runs it when it joins, a
    worker started later (or restarted after a failure) too.
    """

    name = "dask"

    def __init__(self, address: str, warm=None, progress: bool = True, timeout: float = 30.0):
        super().__init__(warm, progress)
        try:
            from distributed import Client
        except ImportError:
            raise ConfigError(f"--scheduler {address}: Dask's 'distributed' is not installed "
                              "(pip install 'sph1d[dask]')") from None
        self.address = address
        try:
            self.client = Client(address, timeout=timeout)
        except OSError as err:
            raise ConfigError(f"--scheduler {address}: cannot reach the Dask scheduler: {err}") from None
        self.workers = max(1, sum(self.client.nthreads().values()))
        self._plugin = None

    def submit(self, fn, items, label="runs") -> Batch:
        return _DaskBatch(self, fn, list(items), label)

    def _warm_workers(self) -> None:
        if self.warm is not None and self._plugin is None:
            from sph1d.verify._dask_plugin import WarmUp

            self._plugin = WarmUp(self.warm)
            try:
                self.client.register_plugin(self._plugin, name=f"sph1d-warm-up-{uuid.uuid4().hex[:8]}")
            except OSError as err:  # a worker lost while it warmed up (distributed's CommClosedError)
                log.warning("the warm-up of the Dask workers failed (%s); the runs compile what they need", err)

    def _outcomes(self, fn, items):
        from distributed import as_completed

        if not items:
            return
        self._warm_workers()
        batch = uuid.uuid4().hex[:8]
        futures = {self.client.submit(call, fn, item, key=f"sph1d-run-{batch}-{index}", pure=False): index
                   for index, item in enumerate(items)}
        try:
            for future in as_completed(futures):
                index = futures[future]
                try:
                    outcome = future.result()
                except Exception as err:  # noqa: BLE001 - KilledWorker and the like: the run is a failed row
                    outcome = Outcome(index, kind=type(err).__name__, message=str(err))
                outcome.index = index
                yield outcome
        finally:
            self.client.cancel([f for f in futures if not f.done()])

    def close(self) -> None:
        self.client.close()
