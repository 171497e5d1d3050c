#!/usr/bin/env bash
# Sweep throughput: the same sweep of short runs on one job and on two,
# the runs per second of each, their ratio, and the sweep's overhead per run
# (its wall time on its cores less the runs' own set-up, done in the
# up-front checks, and simulation time, per run).
# Target (issue 16): two jobs on 2 cores at least 1.9x one job's rate, an
# overhead under 50 ms a run; and the machine's own two-process rate as
# controls. Usage: benches/sweep_throughput.sh [RUNS]
# (TRACKDYN=path/to/trackdyn measures another build, e.g. an older one;
# TMPDIR=/dev/shm writes the sweeps' recordings to a memory file system,
# to tell the disk apart).
# Each sweep's line says how many cores it kept busy (its CPU time, user
# and system, over its wall time) and its CPU time per run. A sweep's run
# is one thread (its recording compressed and written on it, its tables
# searched on it), so one job keeps one core busy and "two jobs / one job"
# can reach 2 (before, a run's recording had a writer thread of its own and
# one job kept about 1.4 cores busy, which bounded the ratio at about 1.4).
# The control "the one-job sweep on one core" (taskset) is the rate each of
# two jobs would have if the runs did not slow each other: two jobs
# reaching twice it use both cores fully.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-8}"
bin="${TRACKDYN:-target/release/trackdyn}"
[ -x "$bin" ] || cargo build --release
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 - "$(pwd)" "$work/sweep.json" "$runs" <<'PY'
import json, sys
repo, out, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
json.dump({
    "base": f"{repo}/scenarios/straight_80kmh_moving_mass.json",
    "set": {"run.duration_s": 3.0},
    "mode": "zip",
    "axes": [{"field": "contact.friction", "values": [0.3 + 0.001 * k for k in range(n)]}],
}, open(out, "w"))
PY
# timed OUT COMMAND...: runs COMMAND (stdout dropped, stderr to OUT.log) and
# writes its wall time and its CPU time (user + system, every thread) to OUT.
timed() {
  python3 -c 'import resource, subprocess, sys, time
out, cmd = sys.argv[1], sys.argv[2:]
t0 = time.monotonic()
subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=open(out + ".log", "w"))
wall = time.monotonic() - t0
r = resource.getrusage(resource.RUSAGE_CHILDREN)
open(out, "w").write(f"{wall} {r.ru_utime + r.ru_stime}")' "$@"
}
for jobs in 1 2; do
  timed "$work/j$jobs.time" "$bin" sweep "$work/sweep.json" -o "$work/j$jobs" --jobs "$jobs"
  python3 - "$work/j$jobs" "$work/j$jobs.time" "$jobs" "$work/j$jobs.time.log" <<'PY'
import glob, json, re, sys
d, timing, jobs, log = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
wall, cpu = map(float, open(timing).read().split())
runs = [json.load(open(p)) for p in glob.glob(f"{d}/runs/*.json")]
own = sum(r["wall_time_s"] + r["setup_time_s"] for r in runs)
# The up-front checks (every variant built and prepared before any run)
# build each variant's model, its contact tables and its static
# equilibrium; a run whose check kept its model starts from it, so for
# those runs the checks' CPU time is the runs' own set-up, done earlier.
# The overhead is the rest: the sweep's wall time on `jobs` cores less the
# runs' own set-up and simulation time and that CPU time of the checks
# (what the checks cost beyond it, their cores left idle, is overhead).
text = open(log).read()
m = re.search(r"built and checked .* in ([0-9.]+) s \(CPU ([0-9.]+) s\)", text)
checks, checks_cpu = (float(m.group(1)), float(m.group(2))) if m else (0.0, 0.0)
m = re.search(r"(\d+) of the checked models kept", text)
kept = int(m.group(1)) if m else 0
setup_in_checks = checks_cpu * kept / len(runs)
over = (wall * jobs - own - setup_in_checks) / len(runs) * 1e3
over_with_checks = (wall * jobs - own) / len(runs) * 1e3
setup = sum(r["setup_time_s"] for r in runs) / len(runs) * 1e3
print(f"jobs {jobs}: {len(runs)} runs in {wall:.2f} s = {len(runs) / wall:.3f} runs/s; "
      f"overhead {over:.0f} ms per run; "
      f"the runs' set-up {setup_in_checks / len(runs) * 1e3:.0f} ms each in the checks ({kept} models kept; "
      f"checks {checks:.2f} s, CPU {checks_cpu:.2f} s) and {setup:.0f} ms in the run; "
      f"overhead counting the checks' wall time as overhead {over_with_checks:.0f} ms; "
      f"cores busy {cpu / wall:.2f}, CPU {cpu / len(runs) * 1e3:.0f} ms per run")
open(f"{d}/rate", "w").write(str(len(runs) / wall))
PY
done
python3 -c "import sys; a=float(open('$work/j1/rate').read()); b=float(open('$work/j2/rate').read()); print(f'two jobs / one job: {b / a:.2f}x')"
# The one-job sweep held to one core: what each of two jobs would run at if
# the runs did not slow each other.
timed "$work/pinned.time" taskset -c 0 "$bin" sweep "$work/sweep.json" -o "$work/pinned" --jobs 1
python3 - "$work/pinned.time" "$runs" "$work/j2/rate" <<'PY'
import sys
wall, cpu = map(float, open(sys.argv[1]).read().split())
runs, two = int(sys.argv[2]), float(open(sys.argv[3]).read())
print(f"control, the one-job sweep on one core (taskset -c 0): {runs / wall:.3f} runs/s, "
      f"CPU {cpu / runs * 1e3:.0f} ms per run; two jobs / it: {two * wall / runs:.2f}x")
PY
# Two controls say what the machine itself allows two processes, each
# alone and then two copies at once: a loop that touches no memory (awk's
# arithmetic), and the one-job sweep above as two separate processes. If
# the arithmetic's two-copy rate is under 2x, the two cores are not two
# whole cores (a virtual machine's CPUs sharing physical cores, or other
# load); if the two one-job sweeps reach what the two-job sweep does not,
# the sweep's own parallel part is at fault, else two runs compete for
# caches or memory bandwidth.
pair_rate() { # label command... -> the rate of two copies at once over one alone
  local label="$1"; shift
  local t0 t1 t2
  t0=$(date +%s.%N); "$@" >/dev/null 2>&1; t1=$(date +%s.%N)
  "$@" >/dev/null 2>&1 & "$@" >/dev/null 2>&1; wait; t2=$(date +%s.%N)
  python3 -c 'import sys
label, t0, t1, t2 = sys.argv[1], *map(float, sys.argv[2:])
one, two = t1 - t0, t2 - t1
print(f"control, {label}: one alone {one:.2f} s, two at once {two:.2f} s: {2 * one / two:.2f}x")' \
    "$label" "$t0" "$t1" "$t2"
}
pair_rate "arithmetic only (awk)" awk 'BEGIN { s = 0; for (i = 0; i < 3e7; i++) s += i * 0.5; print s }'
one_job_sweep() { "$bin" sweep "$work/sweep.json" -o "$work/control-$BASHPID" --jobs 1; rm -rf "$work/control-$BASHPID"; }
pair_rate "the one-job sweep" one_job_sweep
