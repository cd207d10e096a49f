#!/usr/bin/env bash
# Builds kickscope and runs the whole test suite (what .ci/run calls): the normal build's tests, then the suites
# that handle input built again with AddressSanitizer and UndefinedBehaviorSanitizer (KICKSCOPE_SANITIZERS=0
# skips those). After each pass it prints the ten slowest tests from CTest's JUnit file of that run.
# Every test carries the label fast or slow and a timeout from tests/test_times.txt (see tests/CMakeLists.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="$(nproc)"
build_dir="${KICKSCOPE_BUILD_DIR:-build}"
asan_dir="${KICKSCOPE_ASAN_BUILD_DIR:-build-asan}"

bash scripts/setup.sh
# shellcheck source=scripts/configure.sh
source scripts/configure.sh

# Headless Chromium for the report test that opens index.html (tests only; the tools do not need it). It is
# installed while the code compiles; a failure only makes that test skip.
chromium_pid=""
if ! command -v chromium >/dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  (DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends chromium >/dev/null 2>&1 ||
    echo "test.sh: chromium could not be installed; the browser test will skip" >&2) &
  chromium_pid=$!
fi

# Prints the ten slowest tests of a run from the JUnit file ctest wrote (`ctest --output-junit`).
slowest() {
  echo "== the ten slowest tests of $1 (seconds)"
  # awk reads to the end (head would close the pipe early, and with pipefail sort's SIGPIPE ended the script).
  sed -n 's/.*<testcase name="\([^"]*\)".* time="\([0-9.e+-]*\)".*/\2 \1/p' "$2" | sort -rn |
    awk 'NR <= 10 { printf "%8.2f  %s\n", $1, $2 }'
}

run_ctest() {
  local dir="$1"
  shift
  local junit="$PWD/$dir/ctest-junit.xml"
  local rc=0
  ctest --test-dir "$dir" --output-on-failure -j"$jobs" --output-junit "$junit" "$@" || rc=$?
  [ -f "$junit" ] && slowest "$dir" "$junit"
  return "$rc"
}

kickscope_configure "$build_dir" -DKICKSCOPE_BUILD_TESTS=ON
cmake --build "$build_dir" -j"$jobs"
[ -z "$chromium_pid" ] || wait "$chromium_pid"
run_ctest "$build_dir"

if [ "${KICKSCOPE_SANITIZERS:-1}" != 0 ]; then
  # The sanitizer pass runs every suite that handles untrusted input or allocates nothing by contract: the log
  # container and decoders, CSV, wire codecs, control, firmware, referee statistics, the analyzer and the
  # velocity analysis, the import pipeline through the command line, and every fuzz corpus. The simulator,
  # vision, report and SIGKILL (robustness) suites run in the normal build only. The libraries are built at
  # -O1 with line tables only (enough for the sanitizers' stack traces), the tests' own files at -O0
  # (tests/CMakeLists.txt); a test that simulates many matches runs fewer there (support/sanitized.h).
  echo "== tests under AddressSanitizer + UndefinedBehaviorSanitizer" >&2
  flags="-O1 -g1 -DNDEBUG"
  kickscope_configure "$asan_dir" -DKICKSCOPE_SANITIZE=address,undefined -DKICKSCOPE_BUILD_TESTS=ON \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=$flags" "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=$flags"
  areas=(core control wire firmware importers refstats analyzer pipeline velocity cli)
  targets=(kickscope)
  for a in "${areas[@]}"; do targets+=("kickscope_test_$a"); done
  for f in tests/fuzz/fuzz_*.cpp; do n="$(basename "$f" .cpp)"; targets+=("kickscope_fuzz_replay_${n#fuzz_}"); done
  cmake --build "$asan_dir" -j"$jobs" --target "${targets[@]}"
  labels="$(IFS='|'; echo "${areas[*]}|fuzz")"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run_ctest "$asan_dir" -L "^($labels)\$"
fi
