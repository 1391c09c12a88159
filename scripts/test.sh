#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the dependencies, then builds and runs the whole test suite twice: a Release build
# with warnings as errors, and a Debug build under AddressSanitizer + UndefinedBehaviorSanitizer
# (ergohand_panda under ThreadSanitizer), with the style checks (scripts/check-style.sh) beside
# the first build; prints how many tests each suite skipped.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/install-deps.sh"
jobs="$(nproc)"
# Both suites link with LLVM's lld: the ~130 programs link about three times faster than with
# GNU ld (docs/performance.md, "CI build time").
lld=(-DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld -DCMAKE_SHARED_LINKER_FLAGS=-fuse-ld=lld
  -DCMAKE_MODULE_LINKER_FLAGS=-fuse-ld=lld)

run_suite() {
  local name="$1"
  shift
  local build="$root/build/$name"
  echo "=== ergohand test suite: $name ==="
  cmake -S "$root" -B "$build" -G Ninja -DERGOHAND_WERROR=ON "${lld[@]}" "$@"
  cmake --build "$build" -j "$jobs"
  finish_style_checks
  local log="$build/ctest.log"
  # One test more than cores: the end-to-end handover tests sleep through most of their wall
  # time (in the Release suite 78 s of wall time for 14 s of CPU), so a third slot keeps both
  # cores busy (docs/performance.md, "CI build time").
  (cd "$build" && ctest --output-on-failure -j "$((jobs + 1))") 2>&1 | tee "$log"
  report_skipped "$name" "$log"
}

# Tests that ctest did not run because they asked to be skipped (SKIP_RETURN_CODE, e.g. no
# Xsens recordings) or are disabled: their number and names, after each suite.
report_skipped() {
  local name="$1" log="$2"
  local skipped
  skipped="$(grep -E '^[[:space:]]*[0-9]+ - .* \((Skipped|Disabled)\)$' "$log" || true)"
  if [[ -z "$skipped" ]]; then
    echo "=== ergohand test suite $name: 0 tests skipped ==="
  else
    echo "=== ergohand test suite $name: $(wc -l <<<"$skipped") tests skipped ==="
    echo "$skipped"
  fi
}

# The style checks (about 90 s, nearly all of it clang-tidy on one core) run beside the first
# build, which has the other core and the rest of the machine; their output is printed, and a
# finding fails the run, before that suite's tests start (which must not share the machine).
style_log="$(mktemp)"
bash "$root/scripts/check-style.sh" >"$style_log" 2>&1 &
style_pid=$!
trap '[[ -z "$style_pid" ]] || kill "$style_pid" 2>/dev/null || true' EXIT
finish_style_checks() {
  [[ -n "$style_pid" ]] || return 0
  local status=0
  wait "$style_pid" || status=$?
  style_pid=""
  cat "$style_log"
  rm -f "$style_log"
  if ((status != 0)); then
    echo "=== ergohand: the style checks failed (scripts/check-style.sh) ==="
    exit "$status"
  fi
}
# The franka backend needs libfranka 0.9.2: built from the vendored source into a cache that
# later runs reuse (scripts/install-libfranka.sh; docs/panda.md §8), for the Release suite only.
franka_args=()
franka_tarball="$root/../shared/vendor/libfranka-0.9.2.tar.gz"
if [[ -f "$franka_tarball" ]]; then
  franka_prefix="${XDG_CACHE_HOME:-${HOME:-$root/build}/.cache}/ergohand/libfranka-0.9.2"
  bash "$root/scripts/install-libfranka.sh" "$franka_tarball" "$franka_prefix"
  franka_args=(-DCMAKE_PREFIX_PATH="$franka_prefix")
else
  echo "=== ergohand: no libfranka 0.9.2 source ($franka_tarball): the franka backend is skipped ==="
fi
run_suite release -DCMAKE_BUILD_TYPE=Release -DERGOHAND_BUILD_BENCHMARKS=ON "${franka_args[@]}"
# The sanitizer suite is built by Clang (so CI compiles everything with two compilers; Clang
# compiles this Debug code about 2.5 times faster than GCC), with line tables only (-g1:
# reports keep file:line), and leaves out what is a property of the sources rather than of the
# build, which the Release suite covers: the package tests, the source checks (no allocation,
# ODR, every header alone) and the example programs. The multi-threaded ergohand_panda (receiver, control loop, log writer)
# runs under ThreadSanitizer instead, in its end-to-end tests (docs/online.md §5).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  TSAN_OPTIONS=halt_on_error=1 \
  run_suite sanitize -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
  -DERGOHAND_SANITIZE=address,undefined -DERGOHAND_SANITIZE_THREADS=thread \
  -DERGOHAND_BUILD_PACKAGE_TESTS=OFF -DERGOHAND_SOURCE_CHECKS=OFF \
  -DERGOHAND_BUILD_EXAMPLE_PROGRAMS=OFF -DCMAKE_CXX_FLAGS_DEBUG=-g1
"$root/build/release/examples/quickstart/ergohand_quickstart" >/dev/null
bash "$root/scripts/fuzz.sh"
echo "=== ergohand: all suites passed ==="
