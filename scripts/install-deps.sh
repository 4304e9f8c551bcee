#!/usr/bin/env bash
# Installs every Debian package deburr builds, tests, fuzzes, benchmarks and plots with.
# Idempotent: packages already present are left as they are, and apt's lists
# are refreshed only when something is missing.
set -euo pipefail

packages=(
  g++ cmake make pkg-config clang-format
  libeigen3-dev libomp-dev
  libnlopt-cxx-dev libsqlite3-dev sqlite3
  libspdlog-dev libfmt-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libfuzzer-14-dev
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib
  libcpp-httplib-dev libjs-dygraphs curl
  chromium chromium-driver python3-selenium
  libfuzzylite-dev fuzzylite
  pybind11-dev python3-dev python3-numpy python3-pytest python3-pandas python3-optuna python3-deap
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
