#!/usr/bin/env bash
# CI: a run killed by SIGKILL after a few chunks is recovered by
# `trackdyn recover` into a recording the contract's checker accepts, with
# run.status = killed. Argument: a Python with mcap and mcap-protobuf-support.
set -euo pipefail
cd "$(dirname "$0")/.."
python="$1"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
target/release/trackdyn run scenarios/curve_r760_80kmh_moving_mass.json -o "$dir/run.mcap" --quiet &
pid=$!
leftover="$dir/.run.mcap.tmp-$pid"
# A chunk is about 3 MB in this file: wait for three.
for _ in $(seq 1 30000); do
  size="$(stat -c %s "$leftover" 2>/dev/null || echo 0)"
  [ "$size" -gt 10000000 ] && break
  kill -0 "$pid" 2>/dev/null || { echo "the run ended before it was killed"; exit 1; }
  sleep 0.01
done
kill -KILL "$pid"
wait "$pid" 2>/dev/null || true
target/release/trackdyn recover "$leftover"
"$python" tools/check-recording "$dir/run.recovered.mcap"
target/release/trackdyn inspect "$dir/run.recovered.mcap" --json | "$python" -c '
import json, sys
info = json.load(sys.stdin)
run = {m["name"]: m["entries"] for m in info["metadata"]}["run"]
print("recovered:", info["message_count"], "messages,", info["chunk_count"], "chunks, run.status =", run["status"])
sys.exit(0 if run["status"] == "killed" and info["read_from"] == "summary" and info["chunk_count"] >= 3 else 1)'
