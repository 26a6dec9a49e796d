#!/usr/bin/env bash
# Utilities/fuzz.sh TARGET SECONDS
# Builds a libFuzzer target with clang (ASan + UBSan + coverage) into
# build-fuzz/ and runs it for SECONDS on the seed corpus in
# Testing/Fuzz/corpus/TARGET. New inputs go to build-fuzz/corpus/TARGET,
# crashes to build-fuzz/findings/TARGET/. Targets: tvFuzzMeshReader,
# tvFuzzPointCloudReader, tvFuzzPipeline, tvFuzzVolumeReader.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: Utilities/fuzz.sh TARGET SECONDS" >&2
  exit 2
fi
target=$1
seconds=$2
top=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=Utilities/packages.sh
source "$top/Utilities/packages.sh"
tubevote_setup
tubevote_install clang libclang-rt-14-dev
build="$top/build-fuzz"
CC=clang CXX=clang++ cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTubeVote_BUILD_FUZZERS=ON -DTubeVote_BUILD_TESTING=OFF -DTubeVote_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --target "$target" -j"$(nproc)"
work="$build/corpus/$target"
findings="$build/findings/$target"
mkdir -p "$work" "$findings"
cp -n "$top/Testing/Fuzz/corpus/$target/"* "$work/" 2>/dev/null || true
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:suppressions=$top/Utilities/ubsan.supp
export ASAN_OPTIONS=detect_leaks=1
export LSAN_OPTIONS=suppressions=$top/Utilities/lsan.supp
"$build/bin/$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3000 \
  -artifact_prefix="$findings/" -print_final_stats=1 "$work"
