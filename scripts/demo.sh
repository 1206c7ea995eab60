#!/usr/bin/env bash
# Set-up command 1 (CONTRACT.md): installs what is missing, builds, and shows ecpd at work on
# the bundled TALOS right arm. It grows with verification and tuning.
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
for s in sim-adaptive-30N sim-pd-30N; do
  echo
  echo "[demo] closed loop: scenarios/$s.yaml (8 s at 1 kHz)"
  build/ecpd simulate "scenarios/$s.yaml" --out "out/simulate/$s"
done
echo
echo "[demo] traces and summaries: out/simulate/<scenario>/{trace.csv,summary.json}"
echo
echo "[demo] the bundled verification campaign (23 scenarios, every property, findings and the thesis's claims; about 60 s):"
set +e
build/ecpd verify --out out/verify
rc=$?
set -e
echo "[demo] verdict table: out/verify/report.html; properties and evidence: out/verify/verification.json (exit $rc)"
echo "[demo] why the as-written runs exceed the limit (effort-limit sag, 1 kHz wrist limit cycle) and the"
echo "       thesis's figures beside ecpd's: docs/thesis-comparison.md"
echo
echo "[demo] falsification: the thesis's law over pushes of 5-50 N at links 3-7 (scenarios/falsify-thesis.yaml),"
echo "       a short run of 8 sampled runs and its 16 search evaluations (the full 48 runs: about 20 min on 2 cores):"
set +e
build/ecpd falsify scenarios/falsify-thesis.yaml --runs 8 --out out/falsify
rc=$?
set -e
echo "[demo] statement, histogram, worst case: out/falsify/report.html; counterexamples: out/falsify/counterexamples/ (exit $rc: 1 = a violation found)"
