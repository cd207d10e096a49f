#!/usr/bin/env bash
# Builds kickscope and runs the whole test suite (what .ci/run calls): first the normal build, then the same
# tests built with AddressSanitizer and UndefinedBehaviorSanitizer (set KICKSCOPE_SANITIZERS=0 to skip those).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"

bash scripts/build.sh
ctest --test-dir "${KICKSCOPE_BUILD_DIR:-build}" --output-on-failure -j"$jobs"

if [ "${KICKSCOPE_SANITIZERS:-1}" != 0 ]; then
  echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer" >&2
  KICKSCOPE_BUILD_DIR=build-asan bash scripts/build.sh -DKICKSCOPE_SANITIZE=address,undefined \
    -DKICKSCOPE_BUILD_BENCH=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs"
fi
