#!/usr/bin/env bash
# Installs what fsw needs, builds everything and runs the whole test suite (CTest).
#   bash scripts/test.sh              Release build in build/
#   bash scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
#   bash scripts/test.sh --tsan       ThreadSanitizer in build-tsan/: the thread-rule tests only
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
build="$root/build"
extra=()
repeat=()
if [ "${1:-}" = "--tsan" ]; then
  # Distinct renderers on distinct threads (tests/api/test_api.cpp), each rendering on its own
  # thread: the shared caches (FFTW and clFFT plans, OpenCL contexts and programs) are what
  # ThreadSanitizer checks here. TBB's scheduler is not instrumented, so the multi-threaded
  # frames are left to the other builds.
  build="$root/build-tsan"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFSW_SANITIZE_THREAD=ON \
    -DFSW_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" -j"$(nproc)" --target fsw_tests
  cd "$build"
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$root/scripts/tsan.supp" \
    ctest --output-on-failure -R "RendererApi.*Concurrently"
  exit 0
fi
if [ "${1:-}" = "--sanitize" ]; then
  build="$root/build-asan"
  extra=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DFSW_SANITIZE=ON -DFSW_BUILD_BENCH=OFF
         -DFSW_BUILD_PYTHON=OFF   # a Python interpreter does not load an ASan library
         -DFSW_BUILD_MPI=OFF)     # OpenMPI's own allocations read as leaks; tests/api covers bricks
  # use_sigaltstack=0: GCC 12's ASan runtime fails a CHECK ("unable to unmap") unmapping a
  # thread's alternate signal stack when the viewer server's threads exit (ViewerServer.*);
  # with it off those tests pass clean (stack overflows are then reported as plain SEGVs).
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:use_sigaltstack=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
  # A failed test runs once more (a real failure fails both times; ctest lists the retries).
  repeat=(--repeat until-pass:2)
else
  extra=(-DCMAKE_BUILD_TYPE=Release)
fi
cmake -S "$root" -B "$build" "${extra[@]}" >/dev/null
cmake --build "$build" -j"$(nproc)"
cd "$build"
if [ "${1:-}" = "--sanitize" ]; then
  # LeakSanitizer's exit-time tracer crashes (signal 11) now and then after a passing OpenCL
  # test, with PoCL's worker threads still alive: once in an earlier session, and for five
  # OpenCL tests twice in a row on 2026-12-15 (every test itself had passed). So the OpenCL
  # tests run under AddressSanitizer and UBSan without the leak check; all others with it.
  # The browser test (label browser) measures frame rates and a cancellation latency that an
  # instrumented server cannot keep; the viewer's server runs under the sanitizers in its own
  # tests (fsw_viewer_tests, over loopback).
  ctest --output-on-failure -j"$(nproc)" "${repeat[@]}" -E OpenCL -LE browser
  ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}" \
    ctest --output-on-failure -j"$(nproc)" "${repeat[@]}" -R OpenCL
else
  ctest --output-on-failure -j"$(nproc)"
fi
