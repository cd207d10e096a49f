#!/usr/bin/env bash
# Builds the benchmarks (bench/, Google Benchmark) with the command they time, into ./build (or
# $KICKSCOPE_BUILD_DIR); they are not part of the normal build or the test suite. Run them on an otherwise idle
# machine (see the README's performance table for the commands and figures).
# Usage: scripts/bench.sh [--release] [CMAKE_ARGS...]   (--release: the profile-guided build, as scripts/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh "$@" -DKICKSCOPE_BUILD_BENCH=ON
build_dir="${KICKSCOPE_BUILD_DIR:-build}"
mapfile -t targets < <(for f in bench/*.cpp; do echo "kickscope_bench_$(basename "$f" .cpp)"; done)
cmake --build "$build_dir" -j"$(nproc)" --target "${targets[@]}"
echo "benchmarks: $build_dir/bench/kickscope_bench_*"
