#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Builds and installs libfranka 0.9.2 (the last libfranka release for the Franka Emika Panda;
# docs/panda.md §8) so that find_package(Franka 0.9.2 EXACT) finds it.
#
#   scripts/install-libfranka.sh SOURCE [PREFIX]
#
# SOURCE is one of
#   * a libfranka 0.9.2 source tree (with its `common` submodule filled in),
#   * a tarball of such a tree (.tar.gz / .tgz / .tar.xz / .tar),
#   * the word `clone`: `git clone --recursive --branch 0.9.2` of the official repository
#     (needs a network; override the address with LIBFRANKA_GIT_URL).
# PREFIX is the install prefix (default: ${XDG_CACHE_HOME:-$HOME/.cache}/ergohand/libfranka-0.9.2).
# Configure ergohand with -DCMAKE_PREFIX_PATH=PREFIX (or -DFranka_DIR=PREFIX/lib/cmake/Franka).
#
# A complete install is marked by PREFIX/.ergohand-libfranka-complete (it holds the version and
# the source it was built from); when the marker is there the script does nothing, so a cache
# can be reused across runs. Release build, shared library, no tests (they would download
# googletest), no examples. Needs the Debian packages libpoco-dev and libeigen3-dev (installed
# when missing: scripts/install-deps.sh lists them) and cmake, a C++14 compiler and ninja or make.
set -euo pipefail

version=0.9.2
usage() {
  echo "usage: $0 SOURCE [PREFIX]   (SOURCE: a libfranka $version tree, a tarball, or 'clone')" >&2
  exit 2
}
(($# >= 1 && $# <= 2)) || usage
source_arg="$1"
prefix="${2:-${XDG_CACHE_HOME:-${HOME:-$PWD}/.cache}/ergohand/libfranka-$version}"
marker="$prefix/.ergohand-libfranka-complete"

if [[ -f "$marker" && -f "$prefix/lib/cmake/Franka/FrankaConfig.cmake" ]]; then
  echo "install-libfranka: libfranka $version already installed in $prefix"
  exit 0
fi

# Debian dependencies (only those missing).
missing=()
for p in libpoco-dev libeigen3-dev cmake; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} > 0)); then
  as_root=()
  if [[ "$(id -u)" != 0 ]]; then as_root=(sudo); fi
  echo "install-libfranka: installing ${missing[*]}"
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/ergohand-libfranka.XXXXXX")"
trap 'rm -rf "$work"' EXIT

# Find the source tree.
if [[ "$source_arg" == clone ]]; then
  url="${LIBFRANKA_GIT_URL:-https://github.com/frankaemika/libfranka.git}"
  echo "install-libfranka: cloning $url at tag $version"
  git clone --quiet --recursive --depth 1 --branch "$version" "$url" "$work/libfranka"
  src="$work/libfranka"
elif [[ -d "$source_arg" ]]; then
  src="$(cd "$source_arg" && pwd)"
elif [[ -f "$source_arg" ]]; then
  echo "install-libfranka: unpacking $source_arg"
  mkdir "$work/unpacked"
  tar -xf "$source_arg" -C "$work/unpacked"
  src="$work/unpacked"
  if [[ ! -f "$src/CMakeLists.txt" ]]; then  # one top-level directory, as GitHub's tarballs
    src="$(find "$work/unpacked" -mindepth 1 -maxdepth 1 -type d -print -quit)"
  fi
else
  echo "install-libfranka: SOURCE '$source_arg' is neither a directory, a file nor 'clone'" >&2
  exit 2
fi

# Check that it is libfranka 0.9.2 with its submodule.
if [[ ! -f "$src/CMakeLists.txt" ]] ||
  ! grep -q "set(libfranka_VERSION $version)" "$src/CMakeLists.txt"; then
  echo "install-libfranka: $source_arg is not a libfranka $version source tree" \
    "(no 'set(libfranka_VERSION $version)' in CMakeLists.txt)" >&2
  exit 1
fi
if [[ ! -f "$src/common/CMakeLists.txt" ]]; then
  echo "install-libfranka: $src/common is empty: the libfranka-common submodule is missing" \
    "(git submodule update --init)" >&2
  exit 1
fi

generator=()
if command -v ninja >/dev/null; then generator=(-G Ninja); fi
jobs="${LIBFRANKA_JOBS:-$(nproc)}"
start=$SECONDS
echo "install-libfranka: building libfranka $version from $src into $prefix ($jobs jobs)"
cmake -S "$src" -B "$work/build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DBUILD_TESTS=OFF -DBUILD_EXAMPLES=OFF -DBUILD_DOCUMENTATION=OFF \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; exit 1; }
cmake --build "$work/build" -j "$jobs"
rm -f "$marker"
cmake --install "$work/build" >/dev/null
printf 'libfranka %s\nsource %s\n' "$version" "$source_arg" >"$marker"
echo "install-libfranka: done in $((SECONDS - start)) s; use -DCMAKE_PREFIX_PATH=$prefix"
