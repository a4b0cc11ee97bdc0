#!/usr/bin/env bash
# Installs every Debian package uavrelay needs. Idempotent and non-interactive:
# packages already present are skipped, so a second run does nothing.
#   --browser  also Chromium, its driver and Selenium: the browser test of the mission page
#              (tests/python/test_view_browser.py; `make test` passes it, `make run` does not)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  coinor-libipopt-dev       # Ipopt 3.11 (interior point NLP solver, with MUMPS)
  libsuitesparse-dev        # AMD ordering + LDL^T for the interior-point backend
  coinor-libcbc-dev         # CBC (MILP) for the upper bound of `uavrelay bound`
  nlohmann-json3-dev        # JSON reading and writing
  libcli11-dev              # command-line parsing
  libgtest-dev googletest   # unit tests
  libbenchmark-dev          # benchmarks
  python3 python3-matplotlib # plots
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest  # the Python module and its tests
)
for argument in "$@"; do
  case "$argument" in
    --browser) packages+=(chromium chromium-driver python3-selenium) ;;  # headless Chromium for the page test
    *) echo "install-deps: unknown option $argument (known: --browser)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${missing[*]}"
# Package lists may be missing on a fresh machine, or too old to know a package.
if ! $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; then
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
