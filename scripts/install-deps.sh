#!/usr/bin/env bash
# Installs isubd's build and test dependencies from Debian 12 packages. Idempotent: it
# calls apt-get only when a package is missing. Run as root.
set -euo pipefail

packages=(
    build-essential cmake pkg-config clang-format
    libosd-dev libopenmesh-dev libglfw3-dev libosmesa6-dev libegl-dev libegl-mesa0
    libgtest-dev libbenchmark-dev libpng-dev libboost-dev
    libcli11-dev nlohmann-json3-dev libeigen3-dev clang libclang-rt-14-dev
    python3-glad xvfb xauth
    clang-tidy cppcheck
    pybind11-dev python3-dev python3-numpy python3-scipy python3-pytest python3-jsonschema
    blender
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} packages already installed"
    exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: missing packages (${missing[*]}); run as root to install them" >&2
    exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: installed ${#missing[@]} package(s)"
