"""A sweep on a SLURM cluster through dask-jobqueue.

    pip install 'sph1d[dask]' dask-jobqueue
    python examples/slurm_sweep.py /shared/scratch/blast_sweep

Each SLURM job starts worker processes of one thread each (a run is one
process; numba's code is loaded once per worker).  The output directory must
be on a file system that the compute nodes share: the workers write the
runs' .h5 files into DIR/runs/, this script writes DIR/sweep.csv and
DIR/sweep.png.  The workers need the same sph1d as this script (the same
environment, e.g. a virtual environment on the shared file system).
Adapt the queue, account, memory and walltime to your site.
"""

import sys

from dask_jobqueue import SLURMCluster
from distributed import Client

import sph1d


def main(outdir: str) -> None:
    cluster = SLURMCluster(
        queue="normal",                     # the partition
        account="my_project",
        cores=16,                           # per job: 16 worker processes of one thread each
        processes=16,
        memory="32GB",
        walltime="01:00:00",
        job_script_prologue=["source /shared/venvs/sph1d/bin/activate"],
    )
    cluster.scale(jobs=4)                   # 64 workers; or cluster.adapt(minimum_jobs=1, maximum_jobs=8)
    with Client(cluster) as client:
        client.wait_for_workers(16)
        rows = sph1d.sweep("blast", vary={"sph.alpha": [0.5, 1.0, 2.0], "sph.beta": [1.0, 2.0, 4.0],
                                          "n": [500, 1000, 2000, 4000, 8000]},
                           scheduler=cluster.scheduler_address, outdir=outdir)
    failed = [row for row in rows if row["status"] != "complete"]
    print(f"{len(rows)} runs, {len(failed)} failed; the table: {outdir}/sweep.csv")
    cluster.close()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "blast_sweep")
