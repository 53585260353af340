#!/usr/bin/env bash
# Installs what fsw needs, builds everything and runs the whole test suite (CTest).
#   bash scripts/test.sh              Release build in build/
#   bash scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
build="$root/build"
extra=()
repeat=()
if [ "${1:-}" = "--sanitize" ]; then
  build="$root/build-asan"
  extra=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DFSW_SANITIZE=ON -DFSW_BUILD_BENCH=OFF)
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
  # LeakSanitizer's exit-time tracer has crashed (signal 11) once after a passing OpenCL test
  # on a loaded machine, with PoCL's worker threads still alive: a failed test runs once more.
  # A real failure fails both times; ctest lists the retried tests.
  repeat=(--repeat until-pass:2)
else
  extra=(-DCMAKE_BUILD_TYPE=Release)
fi
cmake -S "$root" -B "$build" "${extra[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)"
cd "$build"
ctest --output-on-failure -j"$(nproc)" "${repeat[@]}"
