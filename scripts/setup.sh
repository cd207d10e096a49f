#!/usr/bin/env bash
# Installs the Debian 12 packages kickscope needs to build, test and run (idempotent, quick when all are present).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libpng-dev libturbojpeg0-dev
  libsqlite3-dev sqlite3
  libboost-program-options-dev libboost-iostreams-dev
  libprotobuf-dev protobuf-compiler
  zlib1g-dev libisal-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libcsv-dev libssl-dev
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo=sudo
  echo "setup: installing ${missing[*]}" >&2
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
