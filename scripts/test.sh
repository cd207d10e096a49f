#!/usr/bin/env bash
# Builds kickscope and runs the whole test suite (what .ci/run calls): first the normal build, then the same
# tests built with AddressSanitizer and UndefinedBehaviorSanitizer (set KICKSCOPE_SANITIZERS=0 to skip those).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"

bash scripts/build.sh
# Headless Chromium for the report test that opens index.html (tests only; the tools do not need it).
if ! command -v chromium >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends chromium >/dev/null ||
    echo "test.sh: chromium could not be installed; the browser test will skip" >&2
fi
ctest --test-dir "${KICKSCOPE_BUILD_DIR:-build}" --output-on-failure -j"$jobs"

if [ "${KICKSCOPE_SANITIZERS:-1}" != 0 ]; then
  # The sanitizer pass covers the code that handles untrusted input and the allocation-free core: the log
  # container and decoders, CSV, wire codecs, control, firmware, referee statistics, and every fuzz corpus. The
  # simulator, analyzer and report suites run in the normal build only (their sanitizer build alone would take
  # longer than the CI budget allows).
  echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer" >&2
  bash scripts/setup.sh
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKICKSCOPE_SANITIZE=address,undefined \
    -DKICKSCOPE_BUILD_BENCH=OFF >/dev/null
  areas=(core control wire firmware importers refstats)
  targets=()
  for a in "${areas[@]}"; do targets+=("kickscope_test_$a"); done
  for f in tests/fuzz/fuzz_*.cpp; do n="$(basename "$f" .cpp)"; targets+=("kickscope_fuzz_replay_${n#fuzz_}"); done
  cmake --build build-asan -j"$jobs" --target "${targets[@]}"
  labels="$(IFS='|'; echo "${areas[*]}|fuzz")"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -L "^($labels)\$"
fi
