#!/usr/bin/env bash
# Set-up, Release build and every test through CTest; then the same tests in an
# AddressSanitizer + UndefinedBehaviorSanitizer build (RelWithDebInfo, no benchmarks).
# --no-sanitizers skips the second pass (a quicker local run; CI always runs both).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
if [[ "${1:-}" != "--no-sanitizers" ]]; then
  cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMORPHFQ_SANITIZE=ON \
        -DMORPHFQ_BUILD_BENCH=OFF
  cmake --build build-sanitize -j"$jobs"
  # The install test builds a consumer project outside the sanitizer flags: label no_sanitize.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -LE no_sanitize
fi
