#!/usr/bin/env bash
# Set-up command 1 (CONTRACT.md): installs what is missing, builds, and shows ecpd at work on
# the bundled TALOS right arm. It grows with the closed loop, verification and tuning.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "$root"
mkdir -p out/model
echo
echo "[demo] the bundled TALOS right arm at the thesis's start pose q = (0, -1, 0, 0, 0, 0, 0):"
echo
build/ecpd model --q 0,-1,0,0,0,0,0
build/ecpd model --q 0,-1,0,0,0,0,0 --json >out/model/talos_start_pose.json.tmp
mv out/model/talos_start_pose.json.tmp out/model/talos_start_pose.json
echo
echo "[demo] the same as JSON: out/model/talos_start_pose.json"
