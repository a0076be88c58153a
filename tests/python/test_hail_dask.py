"""hail-dask (python/, docs/sweeps.md): a plan run on a Dask LocalCluster
gives the sweep.csv of `hail sweep --jobs 1` (every column but the wall
time: the runs are deterministic); a case whose hail is killed in the
middle of its run is not marked completed and collect reports it; a
resubmission runs only what is missing; a case stopped by SIGTERM (a
preempted job) is retried by Dask and resumes from its checkpoint, with the
same result as an uninterrupted run.

Cheap cases: the rigid wall at 6 mm spacing (304 particles), 60 us for the
6-case sweep, 0.8 ms for the two cases of the kill test (long enough to be
killed in the middle)."""

import csv
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import HAIL, ROOT, run_hail

SCENARIO = ROOT / "models/scenarios/rigid-wall.toml"
COARSE = ["--set", "projectile.spacing_m=0.006"]
SWEEP6 = [
    "--vary", "projectile.velocity_mps=40,70,100",
    "--vary", "projectile.diameter_m=0.04,0.05",
    *COARSE, "--set", "run.end_time_s=6e-5",
]
SWEEP2 = ["--vary", "projectile.velocity_mps=40,70", *COARSE, "--set", "run.end_time_s=8e-4"]


def hail_dask_bin():
    """The `hail-dask` entry point installed next to this Python (pip install ./python)."""
    exe = Path(sys.executable).parent / "hail-dask"
    if not exe.exists():
        pytest.fail(f"{exe} not found: pip install ./python into this environment (tests/run-all.sh does)")
    return exe


def hail_dask(*args, wait=True):
    cmd = [str(hail_dask_bin()), *map(str, args), "--hail", str(HAIL)]
    if not wait:
        return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)


def table(plan_dir):
    """sweep.csv rows without the wall_time_s column."""
    with open(Path(plan_dir) / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    wall = rows[0].index("wall_time_s")
    return [r[:wall] + r[wall + 1:] for r in rows]


def statuses(rows):
    return [r[rows[0].index("status")] for r in rows[1:]]


def test_local_cluster_equals_hail_sweep_jobs_1(tmp_path):
    ref = tmp_path / "ref"
    run_hail("sweep", SCENARIO, *SWEEP6, "--jobs", "1", "--out", ref)
    plan = tmp_path / "plan"
    run_hail("sweep", SCENARIO, *SWEEP6, "--plan-only", "--out", plan)
    p = hail_dask("run", plan, "--local", "2")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "6 of 6 cases to run" in p.stderr
    assert "6/6 done, 0 running, 0 failed" in p.stderr
    rows = table(plan)
    assert len(rows) == 7
    assert statuses(rows) == ["completed"] * 6
    assert rows == table(ref)
    # A resubmission of the completed plan runs nothing and collects the same.
    mtimes = {c: (c / "summary.json").stat().st_mtime_ns for c in plan.iterdir() if (c / "summary.json").exists()}
    p = hail_dask("run", plan, "--local", "1")
    assert p.returncode == 0, p.stderr
    assert "0 of 6 cases to run (6 already completed)" in p.stderr
    assert {c: (c / "summary.json").stat().st_mtime_ns for c in mtimes} == mtimes
    assert table(plan) == table(ref)


def our_hail_pids(plan_dir, k):
    """Pids of the `hail sweep --run-case PLAN K` processes this test
    started (through hail-dask), from /proc."""
    want = ["--run-case", str(plan_dir), str(k)]
    pids = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            argv = (d / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        argv = [a.decode(errors="replace") for a in argv if a]
        if len(argv) > 4 and Path(argv[0]).name == "hail" and argv[2:5] == want:
            pids.append(int(d.name))
    return pids


def kill_case_in_the_middle(proc, plan_dir, k, case_dir, sig=signal.SIGKILL):
    """Wait until case k's hail has run for a while, then send it `sig`."""
    deadline = time.time() + 120
    while time.time() < deadline:
        pids = our_hail_pids(plan_dir, k)
        if pids and (case_dir / "parameters.json").exists():
            time.sleep(0.4)  # in the middle of its run (set up, stepping): it takes seconds
            assert not (case_dir / "summary.json").exists(), "the case ended before it could be killed"
            for pid in pids:
                os.kill(pid, sig)
            return
        assert proc.poll() is None, proc.stdout.read()
        time.sleep(0.05)
    pytest.fail("case never started")


def test_killed_case_is_reported_then_retried_or_resubmitted(tmp_path):
    plan = tmp_path / "plan"
    w = run_hail("sweep", SCENARIO, *SWEEP2, "--plan-only", "--out", plan)
    assert "2 cases" in w.stderr
    case1 = plan / "01-projectile.velocity_mps=70"
    case0 = plan / "00-projectile.velocity_mps=40"

    # 1. No retries: the killed case is not completed, collect says so, exit 1.
    proc = hail_dask("run", plan, "--local", "2", "--retries", "0", wait=False)
    kill_case_in_the_middle(proc, plan, 1, case1)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 1, out
    assert "killed by signal 9" in out, out
    assert "incomplete: 01-projectile.velocity_mps=70" in out, out
    assert not (case1 / "summary.json").exists()
    assert (case0 / "summary.json").exists()
    assert statuses(table(plan)) == ["completed", "incomplete"]
    status = run_hail("sweep", "--status", plan, check=True).stdout
    assert "incomplete" in status and "completed" in status

    # 2. Resubmitted with retries: only case 1 runs. Stopped again, by
    #    SIGTERM this time (a preempted job): hail writes a checkpoint and
    #    exits 130, Dask runs the task once more, and --run-case resumes the
    #    case from its checkpoint to the end.
    before = (case0 / "summary.json").read_bytes()
    proc = hail_dask("run", plan, "--local", "2", "--retries", "1", wait=False)
    kill_case_in_the_middle(proc, plan, 1, case1, signal.SIGTERM)
    out, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0, out
    assert "1 of 2 cases to run (1 already completed)" in out, out
    assert "resumed from the checkpoint of its interrupted run" in out, out
    assert "FAILED" not in out, out
    assert not (case1 / "checkpoint").exists(), "a completed run deletes its checkpoint"
    assert "2/2 done, 0 running, 0 failed" in out, out
    assert (case0 / "summary.json").read_bytes() == before, "a completed case was run again"
    rows = table(plan)
    assert statuses(rows) == ["completed", "completed"]

    # The same as an uninterrupted local sweep.
    ref = tmp_path / "ref"
    run_hail("sweep", SCENARIO, *SWEEP2, "--jobs", "2", "--out", ref)
    assert rows == table(ref)
    shutil.rmtree(tmp_path, ignore_errors=True)
