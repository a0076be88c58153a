"""hail-dask: run the cases of a hail sweep or study plan on a Dask cluster.

A plan is the folder ``hail sweep ... --plan-only --out DIR`` (or ``hail
study ... --plan-only``) writes: ``DIR/plan.json`` lists every case, the
FMUs are built once into ``DIR/fmus/``. Each case runs as one Dask task
that calls ``hail sweep --run-case DIR K`` in a subprocess, so the case
runs through exactly the code of ``hail run``; the folder must be on a
file system every worker sees (as on a cluster). Then
``hail sweep --collect DIR`` builds the table and the plots.

- Cases already completed (by ``hail sweep --status DIR --json``) are not
  submitted, and ``--run-case`` of a completed case is a no-op, so a plan
  resubmitted after a crash runs only what is missing.
- A task whose ``hail`` was killed or interrupted (a signal, exit 130: the
  worker's node went away, the job was preempted) raises, and Dask runs it
  again elsewhere (``retries``); an interrupted case resumes from its
  checkpoint. A case that failed on its own (exit 1: the run failed while
  stepping; exit 2: its input was refused) is a result, not retried: it
  would fail the same way anywhere.
- Progress (cases done / running / failed, ETA) is printed and written to
  ``DIR/progress.json`` (temporary file + rename) in the form ``hail
  sweep`` writes.

Command line: ``hail-dask run DIR --local N`` or ``--scheduler
tcp://HOST:PORT`` (see ``hail-dask run --help``). From Python, with any
Dask client (e.g. on a dask-jobqueue ``SLURMCluster``)::

    from distributed import Client
    from dask_jobqueue import SLURMCluster
    import hail_dask

    cluster = SLURMCluster(cores=1, processes=1, job_cpu=2, memory="4GB", walltime="01:00:00")
    cluster.scale(jobs=4)
    with Client(cluster) as client:
        code = hail_dask.run_plan("out/velocity", client, hail="/shared/hail/target/release/hail", threads=2)
"""

from .core import (  # noqa: F401
    CaseError,
    case_running,
    find_hail,
    plan_status,
    run_case,
    run_plan,
    write_progress,
)

__all__ = ["CaseError", "case_running", "find_hail", "plan_status", "run_case", "run_plan", "write_progress"]
