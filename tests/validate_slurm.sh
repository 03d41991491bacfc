#!/bin/bash
# The Slurm plan on a real single-node Slurm: start munged, slurmctld and slurmd on this machine (private
# config, ports, sockets and spool under a temporary directory), submit the sweep.slurm that
# `thicket sweep --plan slurm` writes for a 4-point sweep, wait for the array, `thicket sweep --collect`,
# check that every point completed, and stop what was started. Needs root and Debian's slurm-wlm and munge
# (skipped, exit 77, without them). Label: validate.
# Usage: validate_slurm.sh THICKET_BINARY
set -u
thicket=$(readlink -f "$1")
for tool in munged slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" > /dev/null || { echo "SKIP: $tool not installed (apt-get install slurm-wlm munge)"; exit 77; }
done
[ "$(id -u)" = 0 ] || { echo "SKIP: the Slurm daemons need root"; exit 77; }
[ -r /etc/munge/munge.key ] || { echo "SKIP: no /etc/munge/munge.key"; exit 77; }

work=$(mktemp -d /tmp/thicket-slurm.XXXXXX)
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
  for p in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$p" 2> /dev/null
  done
  rm -rf "$work"
}
trap stop EXIT
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "== $f"; tail -20 "$f"; done; exit 1; }

host=$(hostname -s)
cpus=$(nproc)
port=$((20000 + RANDOM % 20000))
mkdir -p "$work/state" "$work/spool" "$work/sweep"
cat > "$work/slurm.conf" << EOF
ClusterName=thicket-validate
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=validate Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"

munged --socket="$work/munge.socket" --pid-file="$work/munged.pid" --log-file="$work/munged.log" \
  --seed-file="$work/munge.seed" --key-file=/etc/munge/munge.key --foreground --force > "$work/munged.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$work/munge.socket" ] && break; sleep 0.1; done
[ -S "$work/munge.socket" ] || fail "munged did not start"
slurmctld -D -f "$SLURM_CONF" > "$work/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" > "$work/slurmd.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  state=$(scontrol show node "$host" 2> /dev/null | grep -o 'State=[A-Z+]*' | head -1)
  case "$state" in *IDLE*) break ;; esac
  sleep 0.2
done
case "$state" in *IDLE*) ;; *) fail "the node did not come up (${state:-no answer})" ;; esac

cat > "$work/tiny.toml" << 'EOF'
[scene.system]
dimension = 2
n = 40
phi = 0.7
seed = 1
[scene.flow]
control = "stress"
[scene.run]
strain_end = 0.2
transient = 0.0
[grid]
"flow.stress" = [1.0, 3.0]
"contact.mu" = [0.1, 1.0]
EOF
"$thicket" sweep "$work/tiny.toml" --plan slurm --out "$work/sweep" || fail "--plan slurm"
job=$(sbatch --parsable "$work/sweep/sweep.slurm") || fail "sbatch refused the script"
echo "submitted array job $job"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$job" 2> /dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$job" 2> /dev/null)" ] || fail "array job $job still queued after 300 s"
tasks=$(ls "$work"/sweep/slurm-"${job}"_*.log 2> /dev/null | wc -l)
[ "$tasks" = 4 ] || fail "expected 4 array-task logs, found $tasks"

"$thicket" sweep --collect "$work/sweep" || fail "--collect"
/usr/bin/python3 - "$work/sweep/summary.csv" << 'EOF' || fail "summary.csv"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4, f"{len(rows)} rows, expected 4"
for r in rows:
    assert r["status"] == "completed", r
    assert math.isfinite(float(r["eta_r"])) and float(r["eta_r"]) > 1, r
assert sorted((float(r["mu"]), float(r["stress"])) for r in rows) == [(0.1, 1.0), (0.1, 3.0), (1.0, 1.0), (1.0, 3.0)]
print("collected 4 completed points:", ", ".join(f"{float(r['eta_r']):.1f}" for r in rows))
EOF
echo "PASS"
