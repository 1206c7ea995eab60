#!/usr/bin/env bash
# Shared by demo.sh and test.sh: install missing Debian packages, configure, build.
# Idempotent: a second run only rebuilds what changed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

"$root/scripts/install-deps.sh"

build_type="${ECPD_BUILD_TYPE:-Release}"   # optimised; -DNDEBUG is stripped (CMakeLists.txt)
mkdir -p build
echo "[build] configuring build/ ($build_type)"
if ! cmake -S . -B build -DCMAKE_BUILD_TYPE="$build_type" >build/cmake.log 2>&1; then
  tail -30 build/cmake.log
  echo "[build] configuration failed (full log: build/cmake.log)" >&2
  exit 1
fi
echo "[build] compiling with $(nproc) jobs (log: build/build.log)"
if ! cmake --build build -j"$(nproc)" >build/build.log 2>&1; then
  grep -E 'error|Error' -A5 build/build.log | head -60
  echo "[build] failed (full log: build/build.log)" >&2
  exit 1
fi
[ -x build/ecpd ] || { echo "[build] build/ecpd was not produced" >&2; exit 1; }
echo "[build] build/ecpd ready"
