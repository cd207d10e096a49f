#!/usr/bin/env bash
# Writes tests/test_times.txt from the JUnit files of a test run (scripts/test.sh leaves them in
# build/ctest-junit.xml and build-asan/ctest-junit.xml): each test's measured time in milliseconds in the normal
# build and, where it ran there, under the sanitizers. CTest takes each test's label and timeout from it.
# Usage: scripts/test_times.sh [NORMAL_JUNIT [SANITIZED_JUNIT]]
set -euo pipefail
cd "$(dirname "$0")/.."
export LC_ALL=C
normal="${1:-build/ctest-junit.xml}"
sanitized="${2:-build-asan/ctest-junit.xml}"

times() {
  [ -f "$1" ] || return 0
  sed -n 's/.*<testcase name="\([^"]*\)".* time="\([0-9.e+-]*\)".*/\1 \2/p' "$1" |
    awk '{ printf "%s %d\n", $1, $2 * 1000 + 0.5 }' | sort
}

{
  echo "# Measured time of each test in milliseconds: in the normal build, then under the sanitizers where it runs"
  echo "# there (scripts/test_times.sh wrote this from a run of scripts/test.sh on the 2-core CI machine)."
  echo "# A test is labelled slow from 5 s; its timeout is three times its time, at least the floor in"
  echo "# tests/CMakeLists.txt. A test not listed counts as 0 ms."
  join -a 1 <(times "$normal") <(times "$sanitized")
} >tests/test_times.txt.new
mv tests/test_times.txt.new tests/test_times.txt
echo "wrote tests/test_times.txt ($(grep -vc '^#' tests/test_times.txt) tests)"
