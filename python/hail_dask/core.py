"""The plan runner of hail-dask: one Dask task per case not yet completed."""

import json
import os
import shutil
import socket
import subprocess
import sys
import time
import uuid

#: Exit codes of ``hail sweep --run-case`` that are the case's own result
#: (retrying elsewhere would give the same): 0 completed (or already
#: completed), 1 failed while stepping, 2 input refused.
RESULT_CODES = {0: "completed", 1: "failed", 2: "failed"}


class CaseError(RuntimeError):
    """A case's ``hail`` did not finish (killed by a signal, interrupted,
    or an unexpected exit code): raised in the task so that Dask retries
    it on another worker."""


def find_hail(path=None):
    """The ``hail`` binary: ``path``, else ``$HAIL_BIN``, else ``hail`` on
    ``PATH``. Returned absolute, so that workers with another working
    directory find it (on a shared file system)."""
    cand = path or os.environ.get("HAIL_BIN") or shutil.which("hail")
    if not cand:
        raise SystemExit(
            "hail-dask: the hail binary was not found: pass --hail PATH, set HAIL_BIN, "
            "or put hail on PATH (cargo build --release -p hail: target/release/hail)"
        )
    cand = os.path.abspath(cand)
    if not (os.path.isfile(cand) and os.access(cand, os.X_OK)):
        raise SystemExit(f"hail-dask: {cand}: not an executable file (--hail / HAIL_BIN)")
    return cand


def plan_status(hail, plan_dir):
    """Every case of the plan with its state, from ``hail sweep --status
    DIR --json``: ``{"total": N, "cases": [{"index", "name", "dir",
    "state", "detail"}]}``; state is one of completed, failed, interrupted,
    incomplete, corrupt, not-run."""
    p = subprocess.run(
        [hail, "sweep", "--status", plan_dir, "--json"], capture_output=True, text=True
    )
    if p.returncode != 0:
        raise SystemExit(f"hail-dask: {p.stderr.strip() or 'hail sweep --status failed'}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def run_case(hail, plan_dir, k, threads=None):
    """Run case ``k`` of the plan in ``plan_dir``: ``hail sweep --run-case
    DIR K`` in a subprocess (the Dask task). Returns a dict with
    ``index``, ``status`` ("completed" / "failed"), ``resumed`` (it
    continued an interrupted run from its checkpoint), ``exit_code``,
    ``wall_s``, ``host``, ``message`` (the last lines hail printed).
    Raises :class:`CaseError` when hail was killed or interrupted, so
    that Dask runs the case again (``retries``)."""
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    t0 = time.time()
    p = subprocess.run(
        [hail, "sweep", "--run-case", plan_dir, str(k), "--quiet"],
        capture_output=True,
        text=True,
        env=env,
    )
    host = socket.gethostname()
    message = " | ".join(p.stderr.strip().splitlines()[-3:])
    if p.returncode not in RESULT_CODES:
        how = (
            f"killed by signal {-p.returncode}"
            if p.returncode < 0
            else f"exit code {p.returncode}"
        )
        raise CaseError(f"case {k} on {host}: hail {how}: {message}")
    return {
        "index": k,
        "status": RESULT_CODES[p.returncode],
        "resumed": "resumed from the checkpoint" in p.stderr,
        "exit_code": p.returncode,
        "wall_s": time.time() - t0,
        "host": host,
        "message": message,
    }


def write_progress(plan_dir, progress):
    """Write ``DIR/progress.json`` through a temporary file and a rename."""
    path = os.path.join(plan_dir, "progress.json")
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w") as f:
        json.dump(progress, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def eta_text(t):
    """``42 s``, ``3 min 20 s``, ``2 h 05 min`` (as hail prints it)."""
    s = int(round(max(t, 0.0)))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {(s % 3600) // 60:02d} min"


class _Book:
    """Counts of a running plan, in the form of hail's progress.json."""

    def __init__(self, plan_dir, total, completed_before):
        self.plan_dir = plan_dir
        self.total = total
        self.completed = completed_before
        self.failed = []
        self.finished_here = 0
        self.running = []
        self.start = time.time()

    def snapshot(self):
        left = self.total - self.completed - len(self.failed)
        elapsed = time.time() - self.start
        eta = elapsed / self.finished_here * left if self.finished_here else None
        return {
            "writer": "hail-dask",
            "total": self.total,
            "completed": self.completed,
            "running": len(self.running),
            "failed": len(self.failed),
            "pending": max(left - len(self.running), 0),
            "elapsed_s": elapsed,
            "eta_s": eta,
            "finished": left == 0,
            "running_cases": list(self.running),
            "failed_cases": list(self.failed),
        }

    def line(self):
        p = self.snapshot()
        eta = f", ETA {eta_text(p['eta_s'])}" if p["eta_s"] is not None and not p["finished"] else ""
        return f"{p['completed']}/{p['total']} done, {p['running']} running, {p['failed']} failed{eta}"


def case_running(plan_dir, case_dir):
    """``True`` when a process runs the case now: ``hail sweep --run-case``
    holds an exclusive lock (flock) on ``DIR/<case>/run.lock`` while it
    runs (what ``hail sweep --status`` reports as "running")."""
    import fcntl

    try:
        f = open(os.path.join(plan_dir, case_dir, "run.lock"), "rb")
    except OSError:
        return False
    with f:
        try:
            fcntl.flock(f, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError:
            return True
        fcntl.flock(f, fcntl.LOCK_UN)
        return False


def _running(plan_dir, dirs, indices):
    return [dirs[k] for k in sorted(indices) if case_running(plan_dir, dirs[k])]


def _is_timeout(e):
    return "timeout" in type(e).__name__.lower()


def run_plan(plan_dir, client, hail=None, retries=2, threads=None, quiet=False, collect=True):
    """Run every case of the plan in ``plan_dir`` that has not completed,
    one Dask task per case on ``client``, then ``hail sweep --collect``.
    Returns the exit code of the collect (0: every case completed), or 1
    when ``collect`` is False and a case is not completed.

    ``retries``: how many more times a case whose hail was killed or
    interrupted is run (on any worker). ``threads``: ``RAYON_NUM_THREADS``
    of each case (None: the worker machine's default)."""
    from distributed import wait

    hail = find_hail(hail)
    plan_dir = os.path.abspath(plan_dir)
    say = (lambda *a: None) if quiet else (lambda *a: print(*a, file=sys.stderr, flush=True))
    status = plan_status(hail, plan_dir)
    cases = status["cases"]
    todo = [c for c in cases if c["state"] != "completed"]
    names = {c["index"]: c["name"] for c in cases}
    dirs = {c["index"]: c["dir"] for c in cases}
    book = _Book(plan_dir, len(cases), len(cases) - len(todo))
    say(
        f"hail-dask: {len(todo)} of {len(cases)} cases to run"
        + (f" ({len(cases) - len(todo)} already completed)" if len(todo) < len(cases) else "")
        + f" on {client.scheduler.address if client.scheduler else client}"
    )
    token = uuid.uuid4().hex[:8]
    futures = {}
    for c in todo:
        f = client.submit(
            run_case,
            hail,
            plan_dir,
            c["index"],
            threads,
            key=f"hail-case-{c['index']}-{token}",
            retries=retries,
            pure=False,
        )
        futures[f.key] = (f, c["index"])
    write_progress(plan_dir, book.snapshot())
    pending = {f for f, _ in futures.values()}
    last_line = None
    while pending:
        try:
            done, pending = wait(pending, timeout=2.0, return_when="FIRST_COMPLETED")
        except Exception as e:  # noqa: BLE001: dask's TimeoutError differs between versions
            if not _is_timeout(e):
                raise
            done = set()
        for f in done:
            k = futures[f.key][1]
            book.finished_here += 1
            try:
                r = f.result()
                if r["status"] == "completed":
                    book.completed += 1
                else:
                    book.failed.append({"name": names[k], "state": "failed", "detail": r["message"]})
                resumed = ", resumed from the checkpoint of its interrupted run" if r.get("resumed") else ""
                tail = f"{r['status']} on {r['host']} ({r['wall_s']:.0f} s{resumed})"
                if r["status"] != "completed":
                    tail += f": {r['message']}"
            except Exception as e:  # noqa: BLE001: the task's error is the case's outcome
                book.failed.append({"name": names[k], "state": "failed", "detail": str(e)})
                tail = f"FAILED after {retries + 1} attempt(s): {e}"
            book.running = _running(plan_dir, dirs, [futures[f.key][1] for f in pending])
            say(f"[{book.line()}] {names[k]}: {tail}")
        book.running = _running(plan_dir, dirs, [futures[f.key][1] for f in pending])
        write_progress(plan_dir, book.snapshot())
        line = book.line()
        if not done and line != last_line and not quiet:
            say(f"[{line}]")
        last_line = line
    if not collect:
        return 0 if not book.failed else 1
    p = subprocess.run([hail, "sweep", "--collect", plan_dir])
    return p.returncode
