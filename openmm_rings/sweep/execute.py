"""Running a sweep on Dask: a LocalCluster, an existing scheduler, or a jobqueue cluster.

One task per run. A task opens its run directory (creating it, or resuming from its
checkpoint), holds an exclusive lock on it for the duration, and returns the run's
status. A worker that dies mid-run loses nothing but the steps after the last
checkpoint: Dask reschedules the task (up to ``distributed.scheduler.allowed-failures``
times) and the new attempt resumes. A task that raises is retried ``retries`` times.
Re-running the sweep command skips finished runs and resumes unfinished ones.
"""

import time
from pathlib import Path

import yaml

from openmm_rings.io import atomic_write_text, run_lock
from openmm_rings.io.layout import PROTOCOL_FILE, SWEEP_FILE
from openmm_rings.io.rundir import is_done, read_protocol, read_status
from openmm_rings.protocol.runner import Run
from openmm_rings.sweep.summary import write_summary


class _Silent:
    """A progress sink for runs inside workers (the sweep shows its own progress)."""

    def update(self, row):
        """Ignore a step."""

    def leg_done(self, row):
        """Ignore a turning point."""

    def close(self):
        """Nothing to close."""


def run_task(protocol, directory, platform=None):
    """Run or resume one protocol in its directory (the function each task executes).

    Parameters
    ----------
    protocol : dict
        Resolved protocol.
    directory : str
        Run directory.
    platform : str, optional

    Returns
    -------
    dict
        The run's final status.
    """
    directory = Path(directory)
    with run_lock(directory):
        stored = directory / PROTOCOL_FILE
        if stored.exists() and read_protocol(directory) != protocol:
            raise RuntimeError(f"{stored} holds another protocol; refusing to mix runs")
        run = Run(protocol, directory, platform)
        if run.complete:
            return read_status(directory)
        return run.execute(progress=_Silent(), lock=False)


def make_client(cluster, scheduler=None, workers=None):
    """A ``distributed.Client`` for the sweep.

    Parameters
    ----------
    cluster : dict
        The sweep's ``cluster`` section: ``kind`` (local, slurm, pbs), ``workers``,
        ``gpus_per_worker`` and, for jobqueue clusters, keyword arguments of
        ``dask_jobqueue.SLURMCluster`` / ``PBSCluster`` (cores, memory, walltime,
        queue, account, job_extra_directives, ...).
    scheduler : str, optional
        Address of a running scheduler; overrides ``cluster``.
    workers : int, optional
        Overrides ``cluster.workers``.

    Returns
    -------
    distributed.Client
    """
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler)
    n_workers = workers or cluster["workers"]
    gpus = cluster["gpus_per_worker"]
    resources = {"GPU": gpus} if gpus else None
    if cluster["kind"] == "local":
        return Client(
            LocalCluster(
                n_workers=n_workers,
                threads_per_worker=1,
                processes=True,
                resources=resources,
                dashboard_address=None,
            )
        )
    import dask_jobqueue

    options = {k: v for k, v in cluster.items() if k not in ("kind", "workers", "gpus_per_worker")}
    options.setdefault("cores", 1)
    options.setdefault("memory", "4GB")
    options.setdefault("processes", 1)
    if resources:
        options.setdefault("worker_extra_args", []).append(f"--resources GPU={gpus}")
    kind = {"slurm": dask_jobqueue.SLURMCluster, "pbs": dask_jobqueue.PBSCluster}[cluster["kind"]]
    job_cluster = kind(**options)
    job_cluster.scale(jobs=n_workers)
    return Client(job_cluster)


def run_sweep(sweep, directory, client, platform=None, stream=None):
    """Submit every unfinished run and wait for all of them.

    Parameters
    ----------
    sweep : openmm_rings.sweep.spec.Sweep
    directory : str or Path
        Sweep directory; each run lives in ``directory / run.name``.
    client : distributed.Client
    platform : str, optional
    stream : file, optional
        Where progress lines go (default stderr).

    Returns
    -------
    list of dict
        Summary rows (also written to ``directory / summary.csv``).
    """
    import sys

    from distributed import as_completed

    stream = stream if stream is not None else sys.stderr
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    atomic_write_text(
        directory / SWEEP_FILE,
        yaml.safe_dump(
            {
                "name": sweep.name,
                "axes": list(sweep.axes),
                "runs": [{"name": r.name, "parameters": r.parameters} for r in sweep.runs],
            },
            sort_keys=False,
        ),
    )
    pending = [r for r in sweep.runs if not is_done(directory / r.name)]
    done_before = len(sweep.runs) - len(pending)
    stream.write(
        f"sweep {sweep.name}: {len(sweep.runs)} runs, {done_before} already done, "
        f"{len(pending)} to run (each run's step: openmm-rings status {directory})\n"
    )
    resources = {"GPU": 1} if sweep.cluster["gpus_per_worker"] else None
    futures = {
        client.submit(
            run_task,
            r.protocol,
            str(directory / r.name),
            platform,
            key=f"run-{sweep.name}-{r.name}",
            retries=sweep.retries,
            resources=resources,
            pure=False,
        ): r
        for r in pending
    }
    start, finished, failed = time.monotonic(), 0, 0
    for future in as_completed(futures):
        run = futures[future]
        if future.status == "error":
            failed += 1
            stream.write(f"  {run.name}: FAILED ({future.exception()})\n")
        else:
            finished += 1
        elapsed = time.monotonic() - start
        left = len(pending) - finished - failed
        eta = elapsed / (finished + failed) * left
        stream.write(
            f"  {done_before + finished} done, {left} running or queued, "
            f"{failed} failed, ETA {eta:.0f} s\n"
        )
        stream.flush()
    return write_summary(sweep, directory)

