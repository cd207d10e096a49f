#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh) and builds kickscope into ./build (or $KICKSCOPE_BUILD_DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build_dir="${KICKSCOPE_BUILD_DIR:-build}"
configure() { cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${KICKSCOPE_BUILD_TYPE:-RelWithDebInfo}" "$@" >/dev/null; }

# Profile-guided optimisation of the import path (KICKSCOPE_PGO=0 to skip; see CMakeLists.txt): the import code
# is built instrumented, scripts/pgo_train.sh imports simulated matches with it, and the build uses the profile.
# The profile is made again only when a source file, the compiler or these scripts changed.
pgo=OFF
if [ "${KICKSCOPE_PGO:-1}" != 0 ]; then
  pgo=USE
  inputs="$( (c++ --version; find core importers analyzer cli CMakeLists.txt scripts/build.sh scripts/pgo_train.sh \
    -type f | sort | xargs sha256sum) | sha256sum | cut -d' ' -f1)"
  stamp="$build_dir/pgo/inputs.sha256"
  if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$inputs" ]; then
    echo "build.sh: profile-guided build: instrumented import, training run, build with the profile" >&2
    rm -rf "$build_dir/pgo"
    configure -DKICKSCOPE_PGO=GENERATE "$@"
    cmake --build "$build_dir" -j"$(nproc)" --target kickscope
    bash scripts/pgo_train.sh "$build_dir/kickscope"
    echo "$inputs" >"$stamp"
  fi
fi
configure -DKICKSCOPE_PGO="$pgo" "$@"
cmake --build "$build_dir" -j"$(nproc)"
