#!/usr/bin/env bash
# Builds kickscope and runs the whole test suite (what .ci/run calls).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir "${KICKSCOPE_BUILD_DIR:-build}" --output-on-failure -j"$(nproc)"
