#!/usr/bin/env bash
# Builds TubeVote and runs the whole test suite with CTest, twice: a Release
# build in build/, then a build with AddressSanitizer + UndefinedBehavior-
# Sanitizer in build-sanitize/ (zero reports allowed: any report fails its
# test). Installs any missing Debian packages first. Exits non-zero on any
# failure. This is what CI runs (.ci/run).
#
#   Utilities/test.sh                  Release suite, then the sanitizer suite
#   Utilities/test.sh --release-only   the Release suite only (quick iteration)
#   Utilities/test.sh --sanitize       the sanitizer suite only
#
# On the 2-core machines the Release part takes about 10 minutes from
# scratch and the sanitizer part about 30 more (its build dominates).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=Utilities/packages.sh
source "$top/Utilities/packages.sh"
tubevote_setup
tubevote_install "${TUBEVOTE_TEST_PACKAGES[@]}"

mode=${1:-all}
case "$mode" in
  all | --release-only | --sanitize) ;;
  *)
    echo "usage: Utilities/test.sh [--release-only | --sanitize]" >&2
    exit 2
    ;;
esac

release_suite() {
  tubevote_build "$top/build"
  (cd "$top/build" && ctest --output-on-failure -j"$(nproc)")
}

sanitizer_suite() {
  tubevote_build "$top/build-sanitize" -DTubeVote_USE_SANITIZERS=ON -DTubeVote_BUILD_BENCHMARKS=OFF
  (
    cd "$top/build-sanitize"
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
    export LSAN_OPTIONS=suppressions=$top/Utilities/lsan.supp
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$top/Utilities/ubsan.supp
    ctest --output-on-failure -j"$(nproc)"
  )
}

if [ "$mode" != --sanitize ]; then
  echo "== Release build and test suite (build/)"
  release_suite
fi
if [ "$mode" != --release-only ]; then
  echo "== ASan + UBSan build and test suite (build-sanitize/)"
  sanitizer_suite
fi
