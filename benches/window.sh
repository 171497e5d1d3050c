#!/usr/bin/env bash
# The travelling track window's cost (issue 15, section 3): the straight
# coupled run on 2000 sleepers (1.2 km) for 30 s in a window of 100 sleepers
# (scenarios/straight_80kmh_coupled_long_line.json) against the shipped
# 200-sleeper run on the full track (scenarios/straight_80kmh_coupled.json,
# 4 s): wall time and recording size per simulated second, and peak RSS.
# Targets: wall time per simulated second at most 1.3x, recording size per
# simulated second at most 1.5x, memory flat. With --full-line it also runs
# the 2000 sleepers without the window for 1 s, for the contrast.
# Usage: benches/window.sh [--full-line]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/trackdyn
[ -x "$bin" ] || cargo build --release
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 - "$bin" "$work" "${1:-}" <<'PY'
import json, os, subprocess, sys
bin, work, extra = sys.argv[1], sys.argv[2], sys.argv[3]

def run(name, scenario):
    out, js = f"{work}/{name}.mcap", f"{work}/{name}.json"
    # Peak RSS of this run alone: measured by a fresh interpreter whose
    # only child it is.
    probe = ("import resource, subprocess, sys; subprocess.run(sys.argv[1:], check=True); "
             "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    rss_kb = int(subprocess.run(
        [sys.executable, "-c", probe, bin, "run", scenario, "-o", out, "--json", js, "--quiet"],
        check=True, capture_output=True, text=True).stdout.split()[-1])
    r = json.load(open(js))
    sim = r["simulated_time_s"]
    row = {
        "run": name,
        "simulated_s": sim,
        "setup_s": r["setup_time_s"],
        "wall_per_sim_s": r["wall_time_s"] / sim,
        "mb_per_sim_s": os.path.getsize(out) / 1e6 / sim,
        "peak_rss_mb": rss_kb / 1e3,
    }
    os.remove(out)
    print(f"{name:>22}: {sim:5.1f} s simulated, set-up {row['setup_s']:.2f} s, "
          f"{row['wall_per_sim_s']:.3f} s wall per simulated s, "
          f"{row['mb_per_sim_s']:.2f} MB per simulated s, peak RSS "
          f"{row['peak_rss_mb']:.0f} MB", flush=True)
    return row

short = run("200 sleepers, full", "scenarios/straight_80kmh_coupled.json")
def edited(name, edit):
    doc = json.load(open("scenarios/straight_80kmh_coupled_long_line.json"))
    edit(doc)
    doc["vehicle"] = os.path.abspath("scenarios/" + doc["vehicle"])
    doc.pop("$schema", None)
    path = f"{work}/{name}.json"
    json.dump(doc, open(path, "w"))
    return path

def short_line(doc):
    # The same window on the 200 sleepers of the shipped run, for its 4 s.
    doc["track"]["sleeper_count"] = 200
    doc["alignment"][0]["length_m"] = 120.0
    doc["run"]["duration_s"] = 4.0
    doc["run"]["recorded_sleepers"] = {"ids": [50, 100, 150]}

run("200 sleepers, window", edited("short_window", short_line))
long = run("2000 sleepers, window", "scenarios/straight_80kmh_coupled_long_line.json")
if extra == "--full-line":
    def full_line(doc):
        del doc["track"]["window"]
        doc["run"]["duration_s"] = 1.0
    path = edited("full_line", full_line)
    run("2000 sleepers, full", path)
wall = long["wall_per_sim_s"] / short["wall_per_sim_s"]
size = long["mb_per_sim_s"] / short["mb_per_sim_s"]
print(f"wall time per simulated s: {wall:.2f}x the 200-sleeper run (target at most 1.3x)")
print(f"recording per simulated s: {size:.2f}x (target at most 1.5x)")
print(f"peak RSS: {long['peak_rss_mb']:.0f} MB against {short['peak_rss_mb']:.0f} MB")
sys.exit(0 if wall <= 1.3 and size <= 1.5 else 1)
PY
