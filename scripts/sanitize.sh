#!/usr/bin/env bash
# The unit tests (`ctest -L unit`) under the sanitizers (issue 10, "Habits"): one build folder per
# sanitizer, build-asan (AddressSanitizer with LeakSanitizer, and UndefinedBehaviorSanitizer) and
# build-tsan (ThreadSanitizer), each configured with -DECPD_SANITIZE, without the Python module
# and the benchmarks, compiling only the unit tests' programs. A finding fails the run (exit 1).
# Our code is instrumented; Simbody, Ipopt, SUNDIALS, urdfdom and yaml-cpp are Debian's, not:
# what is suppressed in them is in tests/sanitizer/, each entry with its reason.
#   scripts/sanitize.sh            both sanitizers
#   scripts/sanitize.sh asan|tsan  one of them
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"
supp="$root/tests/sanitizer"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

run() {  # run NAME SANITIZERS
  local name="$1" sanitizers="$2" dir="$root/build-$1" start=$SECONDS
  mkdir -p "$dir"
  echo "[sanitize] $name (-fsanitize=$sanitizers): configuring $dir"
  if ! cmake -S "$root" -B "$dir" -DECPD_SANITIZE="$sanitizers" -DECPD_PYTHON=OFF -DECPD_BUILD_BENCHMARKS=OFF \
       "${launcher[@]}" >"$dir/cmake.log" 2>&1; then
    tail -30 "$dir/cmake.log"; echo "[sanitize] $name: configuration failed" >&2; return 1
  fi
  echo "[sanitize] $name: compiling the unit tests with $jobs jobs (log: $dir/build.log)"
  if ! cmake --build "$dir" --target ecpd_unit_tests -j"$jobs" >"$dir/build.log" 2>&1; then
    grep -E 'error|Error' -A5 "$dir/build.log" | head -60; echo "[sanitize] $name: build failed" >&2; return 1
  fi
  echo "[sanitize] $name: ctest -L unit"
  (cd "$dir" && ctest -L unit --output-on-failure -j"$jobs" --timeout 1200)
  echo "[sanitize] $name: clean ($((SECONDS - start)) s including the build)"
}

# halt_on_error / -fno-sanitize-recover: the first finding ends the test program, which fails.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp/tsan.supp"

which="${1:-all}"
case "$which" in
  asan) run asan address,undefined ;;
  tsan) run tsan thread ;;
  all) run asan address,undefined; run tsan thread ;;
  *) echo "usage: scripts/sanitize.sh [asan|tsan]" >&2; exit 2 ;;
esac
