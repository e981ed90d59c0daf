"""The Dask worker plugin of :class:`sph1d.verify.executor.DaskExecutor` (imports ``distributed``)."""

from __future__ import annotations

import asyncio

from distributed.diagnostics.plugin import WorkerPlugin

from sph1d.verify.executor import initialise


class WarmUp(WorkerPlugin):
    """Runs the executor's warm-up once on every worker that joins, in a thread beside its event loop."""

    def __init__(self, warm):
        self.warm = warm

    async def setup(self, worker):
        await asyncio.get_running_loop().run_in_executor(None, initialise, self.warm)
