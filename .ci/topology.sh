#!/usr/bin/env bash
# The vehicle topologies' recordings against their contract (docs/vehicles.md,
# docs/recording-contract.md): each shipped scenario of a topology other than
# the two-bogie vehicle's is run and read by tools/check-recording, which
# requires the topics of exactly the bodies its metadata lists.
# Usage: .ci/topology.sh PYTHON   (a Python with mcap and mcap-protobuf-support)
set -euo pipefail
cd "$(dirname "$0")/.."
python="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
for scenario in quarter_car_80kmh_coupled single_wheelset_80kmh_coupled; do
  target/release/trackdyn run "scenarios/$scenario.json" -o "$out/$scenario.mcap" --quiet
  "$python" tools/check-recording "$out/$scenario.mcap"
  echo "$scenario: tools/check-recording passed"
done
