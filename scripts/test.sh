#!/usr/bin/env bash
# Set-up command 2 (CONTRACT.md): installs what is missing, builds, runs the whole test suite.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
cd "$root/build"
echo "[test] ctest on $(nproc) cores"
ctest --output-on-failure -j"$(nproc)" --timeout 1200
# The unit tests under AddressSanitizer+UBSan and ThreadSanitizer (scripts/sanitize.sh): two
# more builds, so only where CI=true (CI services set it); ECPD_SANITIZE_TESTS=0 skips them.
if [ "${CI:-}" = "true" ] && [ "${ECPD_SANITIZE_TESTS:-1}" != "0" ]; then
  "$root/scripts/sanitize.sh"
fi
