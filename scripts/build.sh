#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh) and builds the `kickscope` command into ./build (or
# $KICKSCOPE_BUILD_DIR): what `kickscope demo` and every other subcommand need, and nothing more (the tests are
# built by scripts/test.sh, the benchmarks by scripts/bench.sh).
#
# Usage: scripts/build.sh [--release] [CMAKE_ARGS...]
#   --release  optimises the import path with a profile of a training import of simulated matches
#              (scripts/pgo_train.sh; see KICKSCOPE_PGO in CMakeLists.txt): about 10 % less import time, for
#              about 4 more minutes of building. The profile is made again only when a source file, the
#              compiler, the build type or these scripts changed. Without it the build uses no profile.
set -euo pipefail
cd "$(dirname "$0")/.."
release=0
if [ "${1:-}" = --release ]; then
  release=1
  shift
fi
bash scripts/setup.sh
# shellcheck source=scripts/configure.sh
source scripts/configure.sh
build_dir="${KICKSCOPE_BUILD_DIR:-build}"

pgo=OFF
if [ "$release" = 1 ]; then
  pgo=USE
  inputs="$( (c++ --version; echo "${KICKSCOPE_BUILD_TYPE:-RelWithDebInfo}"
    find core importers analyzer cli CMakeLists.txt scripts/build.sh scripts/configure.sh scripts/pgo_train.sh \
      -type f | sort | xargs sha256sum) | sha256sum | cut -d' ' -f1)"
  stamp="$build_dir/pgo/inputs.sha256"
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$inputs" ]; then
    echo "build.sh: profile-guided build: instrumented import, training run, build with the profile" >&2
    rm -rf "$build_dir/pgo"
    kickscope_configure "$build_dir" -DKICKSCOPE_PGO=GENERATE "$@"
    cmake --build "$build_dir" -j"$(nproc)" --target kickscope
    bash scripts/pgo_train.sh "$build_dir/kickscope"
    echo "$inputs" >"$stamp"
  fi
fi
kickscope_configure "$build_dir" -DKICKSCOPE_PGO="$pgo" "$@"
cmake --build "$build_dir" -j"$(nproc)" --target kickscope
