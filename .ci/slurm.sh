#!/usr/bin/env bash
# CI: a one-node Slurm cluster on localhost (Debian's slurmctld, slurmd,
# slurm-client, munge), run as root; the example sweeps, shortened, run
# locally and as a Slurm job array, and their results tables compared
# (timing columns aside). Every daemon is stopped by its PID at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"
bin="$repo/target/release/trackdyn"

if [ "$(id -u)" -ne 0 ]; then
  echo "slurm.sh: needs root (it starts munged, slurmctld and slurmd)" >&2
  exit 1
fi
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    slurmctld slurmd slurm-client munge >/dev/null
fi

base="$(mktemp -d /tmp/trackdyn-slurm.XXXXXX)"
chmod 0755 "$base"
munge_dir="$base/munge"
mkdir -p "$munge_dir" "$base/state" "$base/spool" "$base/log" "$base/run"
export SLURM_CONF="$base/slurm.conf"

stop_pid_file() { # the daemon whose PID the file holds: TERM, then KILL
  local file="$1" pid
  [ -f "$file" ] || return 0
  pid="$(cat "$file")"
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid"
  fi
  rm -f "$file"
}
down() {
  stop_pid_file "$base/run/slurmd.pid"
  stop_pid_file "$base/run/slurmctld.pid"
  stop_pid_file "$munge_dir/munged.pid"
  rm -rf "$base"
}
trap down EXIT

chown munge:munge "$munge_dir"
chmod 0755 "$munge_dir"
dd if=/dev/urandom of="$munge_dir/munge.key" bs=1 count=1024 status=none
chown munge:munge "$munge_dir/munge.key"
chmod 0400 "$munge_dir/munge.key"

cpus="$(nproc)"
mem_mib=$(( $(awk '/MemTotal/{print $2}' /proc/meminfo) / 1024 - 512 ))
cat > "$SLURM_CONF" <<CONF
ClusterName=trackdyn-ci
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$munge_dir/munge.socket.2
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$base/state
SlurmdSpoolDir=$base/spool/%n
SlurmctldPidFile=$base/run/slurmctld.pid
SlurmdPidFile=$base/run/slurmd.pid
SlurmctldLogFile=$base/log/slurmctld.log
SlurmdLogFile=$base/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
InactiveLimit=0
KillWait=5
MinJobAge=300
NodeName=node0 NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus Sockets=1 CoresPerSocket=$cpus ThreadsPerCore=1 RealMemory=$mem_mib State=UNKNOWN
PartitionName=ci Nodes=node0 Default=YES MaxTime=INFINITE State=UP
CONF

runuser -u munge -- munged --socket="$munge_dir/munge.socket.2" --key-file="$munge_dir/munge.key" \
  --pid-file="$munge_dir/munged.pid" --log-file="$munge_dir/munged.log" --seed-file="$munge_dir/munged.seed"
for _ in $(seq 50); do [ -S "$munge_dir/munge.socket.2" ] && break; sleep 0.1; done
slurmctld -f "$SLURM_CONF" -i
for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.2; done
slurmd -f "$SLURM_CONF" -N node0
for _ in $(seq 100); do sinfo -h -N -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break; sleep 0.2; done
sinfo -h -N -o %t | grep -qE '^(idle|mix|alloc)' || { echo "slurm.sh: node0 not up, see $base/log" >&2; exit 1; }
echo "== one-node Slurm cluster up ($cpus CPUs)"

# The shipped sweeps, shortened for CI: fewer values and a short passage
# (their `set` and axes rewritten; the base scenario named absolutely).
work="$base/sweeps"
mkdir -p "$work"
python3 - "$repo" "$work" <<'PY'
import json, os, sys
repo, work = sys.argv[1], sys.argv[2]
def short(name, edit):
    path = os.path.join(repo, "sweeps", name)
    s = json.load(open(path))
    s["base"] = os.path.normpath(os.path.join(os.path.dirname(path), s["base"]))
    edit(s)
    json.dump(s, open(os.path.join(work, name), "w"), indent=2)
def turnout(s):
    # Two speeds by two frictions, the leading wheelset from the switch toe
    # (s = 60.8 m) through the crossing (s = 111 m).
    speed = s["axes"][0]
    keep = [1, 3]
    speed["values"] = [speed["values"][k] for k in keep]
    speed["with"] = {"run.duration_s": [3.0, 1.8]}
    s["set"]["run.start_s_m"] = 50.0
    s["axes"][1]["values"] = s["axes"][1]["values"][1::2]
short("turnout_speed_friction.json", turnout)
if os.path.exists(os.path.join(repo, "sweeps", "irregularity_monte_carlo.json")):
    def mc(s):
        s["axes"][0]["values"] = s["axes"][0]["values"][:3]
        s["set"]["run.duration_s"] = 0.5
    short("irregularity_monte_carlo.json", mc)
PY

status=0
for sweep in "$work"/*.json; do
  name="$(basename "$sweep" .json)"
  echo "== $name: local run"
  "$bin" sweep "$sweep" -o "$base/$name.local" --jobs 2 --quiet
  echo "== $name: Slurm job array"
  "$bin" sweep "$sweep" -o "$base/$name.slurm" --slurm --submit --time 00:10:00 --max-parallel 2
  collect="$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["collect_job_id"])' "$base/$name.slurm/slurm/jobs.json")"
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$collect" -o %i 2>/dev/null)" ] && break
    sleep 0.5
  done
  "$bin" sweep-status "$base/$name.slurm"
  if python3 - "$base/$name.local/results.csv" "$base/$name.slurm/results.csv" <<'PY'
import csv, sys
def table(path):
    rows = list(csv.reader(open(path)))
    drop = {k for k, c in enumerate(rows[0]) if c in ("wall_time_s", "real_time_factor")}
    return [[c for k, c in enumerate(r) if k not in drop] for r in rows]
a, b = table(sys.argv[1]), table(sys.argv[2])
ok = [r[1] for r in a[1:]]
print(f"{len(a) - 1} variants, statuses {sorted(set(ok))}; tables {'identical' if a == b else 'DIFFER'}")
sys.exit(0 if a == b and len(a) > 1 else 1)
PY
  then echo "$name: local and Slurm tables identical"
  else echo "FAILED: $name: local and Slurm tables differ (logs in $base/$name.slurm/slurm/logs)"; status=1
  fi
done
exit "$status"
