#!/usr/bin/env bash
# A hail sweep plan on a real Slurm cluster of one node (this machine), two
# ways, each compared with the same sweep run locally (`hail sweep --jobs 1`):
#   1. Dask: hail-dask's run_plan on a dask-jobqueue SLURMCluster (each
#      Slurm job one Dask worker; docs/sweeps.md shows the lines);
#   2. a Slurm job array of `hail sweep --run-case DIR $SLURM_ARRAY_TASK_ID`,
#      then `hail sweep --collect DIR`.
#
# It starts its own munged (own key and socket) and a slurmctld + slurmd
# listening on this machine only, with a configuration written into a
# temporary directory, and stops them (by their pids) at the end. Needs root
# (slurmd), Debian's slurm-wlm and munge, and the hail-dask environment:
#
#   apt-get update && apt-get install -y slurm-wlm munge
#   cargo build --release --workspace
#   python3 -m venv .venv && .venv/bin/pip install ./python dask-jobqueue
#   bash scripts/slurm-sweep.sh            # from the repository root
#
# Environment: PY (default .venv/bin/python), HAIL (default
# target/release/hail), KEEP=1 keeps the temporary directory.
# Output: the comparison lines; exit 0 when both Slurm runs equal the local
# sweep in every column of sweep.csv but the wall time.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
PY=${PY:-$root/.venv/bin/python}
HAIL=${HAIL:-$root/target/release/hail}
for b in slurmctld slurmd munged sbatch "$HAIL" "$PY"; do
    command -v "$b" >/dev/null || { echo "slurm-sweep: $b not found (see the header of $0)" >&2; exit 2; }
done
"$PY" -c 'import hail_dask, dask_jobqueue' 2>/dev/null || {
    echo "slurm-sweep: $PY lacks hail_dask / dask_jobqueue: $PY -m pip install ./python dask-jobqueue" >&2
    exit 2
}

T=$(mktemp -d /tmp/hail-slurm.XXXXXX)
chmod 755 "$T"
host=$(hostname -s)
cleanup() {
    set +e
    [ -n "${SLURM_CONF:-}" ] && scontrol shutdown >/dev/null 2>&1
    # Then each daemon this script started, by its pid: wait for it to
    # exit (SIGTERM after 10 s).
    for f in "$T/slurmctld.pid" "$T/slurmd.pid" "$T/munged.pid"; do
        [ -s "$f" ] || continue
        p=$(cat "$f")
        [ "$f" = "$T/munged.pid" ] && kill "$p" 2>/dev/null
        for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.2; done
        kill "$p" 2>/dev/null
    done
    if [ "${KEEP:-0}" = 1 ]; then echo "kept $T"; else rm -rf "$T" || { sleep 2; rm -rf "$T"; }; fi
}
trap cleanup EXIT

echo "== munged (own key and socket in $T)"
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge.key"
munged --force --key-file="$T/munge.key" --socket="$T/munge.socket" \
    --pid-file="$T/munged.pid" --log-file="$T/munged.log" --seed-file="$T/munged.seed"
for _ in $(seq 50); do [ -S "$T/munge.socket" ] && break; sleep 0.1; done

echo "== slurmctld + slurmd on $host (127.0.0.1 only), configuration in $T/slurm.conf"
mkdir -p "$T/state" "$T/spool"
cpus=$(nproc)
mem=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
cat >"$T/slurm.conf" <<EOF
ClusterName=hailtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge.socket
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=60 State=UP
EOF
cat >"$T/cgroup.conf" <<EOF
CgroupPlugin=autodetect
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
    sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
    sleep 0.2
done
sinfo

SWEEP=(models/scenarios/rigid-wall.toml --vary projectile.velocity_mps=40,70,100
    --vary projectile.diameter_m=0.04,0.05 --set projectile.spacing_m=0.006 --set run.end_time_s=2e-4)
echo "== local: hail sweep ${SWEEP[*]} --jobs 1"
"$HAIL" sweep "${SWEEP[@]}" --jobs 1 --out "$T/local" 2>&1 | tail -1

echo "== Dask on Slurm: hail_dask.run_plan on a dask-jobqueue SLURMCluster"
"$HAIL" sweep "${SWEEP[@]}" --plan-only --out "$T/dask"
"$PY" - "$T/dask" "$HAIL" "$T" <<'EOF'
import sys
from dask_jobqueue import SLURMCluster
from distributed import Client
import hail_dask

plan, hail, tmp = sys.argv[1:4]
# One Dask worker per Slurm job, 1 task at a time, 1 CPU each (the node has 2).
cluster = SLURMCluster(
    cores=1, processes=1, memory="2GB", walltime="00:20:00", queue="debug",
    scheduler_options={"host": "127.0.0.1"}, worker_extra_args=["--host", "127.0.0.1"],
    log_directory=f"{tmp}/dask-logs", python=sys.executable,
)
print("job script of each worker:\n    " + "\n    ".join(cluster.job_script().strip().splitlines()), file=sys.stderr)
cluster.scale(jobs=2)
with Client(cluster) as client:
    client.wait_for_workers(1, timeout=120)
    code = hail_dask.run_plan(plan, client, hail=hail, threads=1)
cluster.close()
sys.exit(code)
EOF

echo "== Slurm job array: sbatch --array=0-5 hail sweep --run-case, then --collect"
"$HAIL" sweep "${SWEEP[@]}" --plan-only --out "$T/array"
n=$("$HAIL" sweep --status "$T/array" --json | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["total"])')
sbatch --wait --array=0-$((n - 1)) --cpus-per-task=1 --output="$T/array-%a.log" \
    --export=ALL,RAYON_NUM_THREADS=1 \
    --wrap "$HAIL sweep --run-case $T/array \$SLURM_ARRAY_TASK_ID --quiet"
"$HAIL" sweep --collect "$T/array"

echo "== comparison with the local sweep (sweep.csv, every column but wall_time_s)"
"$PY" - "$T" <<'EOF'
import csv, sys
t = sys.argv[1]
def rows(d):
    with open(f"{t}/{d}/sweep.csv", newline="") as f:
        r = list(csv.reader(f))
    w = r[0].index("wall_time_s")
    return [x[:w] + x[w + 1:] for x in r]
ref = rows("local")
ok = True
for d in ("dask", "array"):
    same = rows(d) == ref
    ok &= same
    done = sum(1 for x in rows(d)[1:] if x[ref[0].index("status")] == "completed")
    print(f"{d}: {done}/{len(ref) - 1} cases completed; sweep.csv {'identical to' if same else 'DIFFERS from'} the local sweep's")
sys.exit(0 if ok else 1)
EOF
