"""``hail-dask run DIR (--local N | --scheduler tcp://HOST:PORT)``."""

import argparse
import os
import sys

from .core import run_plan


def _parser():
    p = argparse.ArgumentParser(
        prog="hail-dask",
        description="Run the cases of a hail sweep/study plan (hail sweep ... --plan-only --out DIR) "
        "on a Dask cluster, then collect (hail sweep --collect DIR). Cases already completed are "
        "not run again.",
    )
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run every case of a plan not yet completed, then collect")
    r.add_argument("dir", help="the plan's folder (holds plan.json; on a file system every worker sees)")
    where = r.add_mutually_exclusive_group(required=True)
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="a running Dask scheduler")
    where.add_argument(
        "--local",
        type=int,
        metavar="N",
        help="start a LocalCluster of N worker processes, 1 thread each, on this machine",
    )
    r.add_argument("--hail", metavar="PATH", help="the hail binary (default: $HAIL_BIN, else hail on PATH)")
    r.add_argument(
        "--retries",
        type=int,
        default=2,
        help="times a case whose hail was killed or interrupted is run again, on any worker (default 2)",
    )
    r.add_argument(
        "--threads",
        type=int,
        metavar="T",
        help="RAYON_NUM_THREADS of each case (default with --local N: cores / N; else the worker's default)",
    )
    r.add_argument("--quiet", action="store_true", help="no progress lines")
    return p


def main(argv=None):
    args = _parser().parse_args(argv)
    if not os.path.isfile(os.path.join(args.dir, "plan.json")):
        print(
            f"hail-dask: {args.dir}: no plan.json (write one with `hail sweep SCENARIO --vary ... "
            f"--plan-only --out {args.dir}`)",
            file=sys.stderr,
        )
        return 2
    if args.retries < 0 or (args.local is not None and args.local < 1):
        print("hail-dask: --retries must be >= 0 and --local >= 1", file=sys.stderr)
        return 2
    from distributed import Client, LocalCluster

    threads = args.threads
    if args.local is not None:
        if threads is None:
            threads = max(1, (os.cpu_count() or 1) // args.local)
        cluster = LocalCluster(
            n_workers=args.local, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = Client(cluster)
    else:
        cluster = None
        client = Client(args.scheduler)
    try:
        return run_plan(
            args.dir, client, hail=args.hail, retries=args.retries, threads=threads, quiet=args.quiet
        )
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


if __name__ == "__main__":
    sys.exit(main())
