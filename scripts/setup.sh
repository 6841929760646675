#!/usr/bin/env bash
# Installs the Debian 12 packages ctamp needs, and only those that are missing.
# Idempotent; works as root or through sudo; needs no terminal and no standard input.
# `setup.sh fuzz` also installs clang and its sanitizer runtimes, for `make fuzz` only;
# `setup.sh cluster` Slurm and munge, for `make test-cluster` only.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev liburdfdom-dev libfcl-dev libassimp-dev libtinyxml2-dev libqhull-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  coinor-libclp-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev zlib1g-dev libxxhash-dev
  python3 python3-matplotlib graphviz
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest
)
if [[ ${1:-} == fuzz ]]; then
  packages+=(clang-14 libclang-rt-14-dev)
fi
if [[ ${1:-} == cluster ]]; then
  packages+=(slurmctld slurmd slurm-client munge)
fi
packages+=(chromium); command -v npm >/dev/null || packages+=(nodejs npm)  # viewer: npm may come with a non-Debian nodejs

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Abbrev}' "$p" 2>/dev/null || true)
  [[ "$status" == ii* ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "setup: installing missing Debian packages: ${missing[*]}" >&2
sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq </dev/null
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null
