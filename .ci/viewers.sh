#!/usr/bin/env bash
# CI: the paper's coupled turnout recording in the real viewers, on a fresh
# machine (root, Debian, the npm registry and PyPI; no GPU, no browser download).
#   Foxglove: the web client of Foxglove Studio 1.48 (the prebuilt bundle of
#     @foxglove/studio-base, MPL-2.0), served on 127.0.0.1 and driven by
#     playwright-core in Debian's Chromium: tests/viewers/foxglove/check.cjs.
#   Rerun: rerun-sdk's viewer, headless, on Mesa's software Vulkan, opening the
#     .mcap itself and the .rrd of tools/mcap_to_rerun.py: tests/viewers/rerun_check.py.
# Needs target/release/trackdyn. Screenshots go to $VIEWER_ARTIFACTS (default
# target/viewer-artifacts).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
say() { echo "[viewers +$(( $(date +%s) - start ))s] $*"; }
artifacts="${VIEWER_ARTIFACTS:-$PWD/target/viewer-artifacts}"
mkdir -p "$artifacts"
work="$(mktemp -d)"
server=""
trap '[ -z "$server" ] || kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
port=$(( 20000 + RANDOM % 20000 ))

say "system packages: chromium, mesa-vulkan-drivers, node"
need=()
command -v chromium >/dev/null || need+=(chromium)
[ -e /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] || need+=(mesa-vulkan-drivers)
command -v node >/dev/null || need+=(nodejs npm)
if [ "${#need[@]}" -gt 0 ]; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need[@]}" >/dev/null
fi

say "npm: @foxglove/studio-base 1.48.0, react 17, playwright-core (no browser download)"
cat > "$work/package.json" <<'EOF'
{
  "name": "trackdyn-viewer-check",
  "private": true,
  "version": "0.0.0",
  "dependencies": {
    "@foxglove/studio-base": "1.48.0",
    "react": "17.0.2",
    "react-dom": "17.0.2",
    "playwright-core": "1.65.2"
  }
}
EOF
(cd "$work" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm install --no-audit --no-fund --loglevel=error >/dev/null)

say "pip: tools/requirements-rerun.txt into a venv"
python3 -m venv "$work/venv"
"$work/venv/bin/pip" install --quiet --disable-pip-version-check -r tools/requirements-rerun.txt
export PATH="$work/venv/bin:$PATH"   # the `rerun` viewer that rr.Viewer.spawn starts
rerun analytics disable >/dev/null 2>&1 || true

say "the paper's coupled turnout recording"
target/release/trackdyn run scenarios/paper_turnout_diverging_80kmh_coupled.json -o "$work/turnout.mcap" --quiet
node -e '
  const fs = require("fs");
  const [out, layout] = process.argv.slice(1);
  fs.writeFileSync(out, JSON.stringify([{ id: "trackdyn-paper-turnout", name: "trackdyn: the paper turnout",
    data: JSON.parse(fs.readFileSync(layout, "utf8")) }]));' "$work/layouts.json" examples/foxglove/paper_turnout_layout.json

failed=0
say "Rerun: the .mcap as it is"
python3_rr="$work/venv/bin/python"
"$python3_rr" tests/viewers/rerun_check.py "$work/turnout.mcap" "$artifacts/rerun_mcap.png" \
  --time 2.0 --time 3.8 --expect 3D,TextLog --port "$port" || failed=1
say "Rerun: tools/mcap_to_rerun.py's .rrd"
"$python3_rr" tools/mcap_to_rerun.py "$work/turnout.mcap" -o "$work/turnout.rrd"
"$python3_rr" tests/viewers/rerun_check.py "$work/turnout.rrd" "$artifacts/rerun_rrd.png" \
  --time 2.0 --time 3.8 --expect 3D,TimeSeries,BarChart,TextLog --port "$port" || failed=1

say "Foxglove Studio 1.48 in headless Chromium"
APP_DIR="$work" DATA_DIR="$work" PORT="$port" node tests/viewers/foxglove/server.cjs > "$work/server.log" 2>&1 &
server=$!
for _ in $(seq 50); do curl -sf -o /dev/null "http://127.0.0.1:$port/" && break; sleep 0.2; done
NODE_PATH="$work/node_modules" node tests/viewers/foxglove/check.cjs "http://127.0.0.1:$port" turnout.mcap \
  trackdyn-paper-turnout "$artifacts/foxglove" 2.0 3.8 || failed=1

say "screenshots in $artifacts"
[ "$failed" -eq 0 ] && say "viewers: all checks passed" || say "viewers: FAILED"
exit "$failed"
