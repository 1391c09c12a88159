#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the Debian 12 packages ergohand needs (only those missing). Uses sudo when not root.
set -euo pipefail

packages=(
  build-essential cmake ninja-build    # toolchain
  libeigen3-dev libnlopt-cxx-dev        # the library's dependencies
  catch2 nlohmann-json3-dev             # tests and the ergohand CLI
  libcli11-dev                          # the ergohand CLI's command line (header-only)
  libboost-math-dev                     # ergohand::stats: F, chi-squared, t, normal distributions (header-only)
  libbenchmark-dev                      # benchmarks
  libpugixml-dev                        # Xsens MVNX reader (examples/xsens)
  chromium                              # the browser test of ergohand report (tests/test_report_browser.cpp)
  libmujoco-dev libqhull-dev            # Panda sim backend (MuJoCo 2.2.2; its CMake target needs qhull's headers)
  libpoco-dev                           # libfranka 0.9.2's dependency (scripts/install-libfranka.sh)
  clang libclang-rt-14-dev              # the sanitizer suite's compiler; libFuzzer (scripts/fuzz.sh)
  lld                                   # the test suites' linker (scripts/test.sh): about 3x faster than ld.bfd
  clang-format-14 clang-tidy-14         # style checks (scripts/check-style.sh)
)
if [[ -n "${ERGOHAND_EXTRA_PACKAGES:-}" ]]; then
  read -r -a extra <<<"${ERGOHAND_EXTRA_PACKAGES}"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all Debian packages present"
  exit 0
fi

as_root=()
if [[ "$(id -u)" != 0 ]]; then as_root=(sudo); fi
echo "install-deps: installing ${missing[*]}"
"${as_root[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends \
  "${missing[@]}"
