#!/usr/bin/env bash
# Builds TubeVote into build/ and runs the whole test suite with CTest.
# Installs any missing Debian packages first. Exits non-zero on any failure.
#
#   Utilities/test.sh              the whole suite, Release build in build/
#   Utilities/test.sh --sanitize   the whole suite built with ASan + UBSan in build-sanitize/
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=Utilities/packages.sh
source "$top/Utilities/packages.sh"
tubevote_setup

build="$top/build"
extra=()
if [ "${1:-}" = "--sanitize" ]; then
  build="$top/build-sanitize"
  extra=(-DTubeVote_USE_SANITIZERS=ON -DTubeVote_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$top/Utilities/ubsan.supp
fi
tubevote_build "$build" "${extra[@]}"
cd "$build"
ctest --output-on-failure -j"$(nproc)"
