#!/usr/bin/env bash
# End-to-end run of the TubeVote pipeline benchmarks (Documentation/Performance.md).
#
#   Testing/Benchmarks/run_benchmarks.sh [extra Google Benchmark flags...]
#
# Environment:
#   BUILD_DIR  build folder (default: <source>/build-bench); configured in
#              Release without the applications and the tests if it has no
#              CMakeCache.txt yet, then the benchmark target is (re)built
#              incrementally.
#   JOBS       build parallelism (default 2).
#   OUT_DIR    where the JSON results and the time logs go (default: BUILD_DIR).
#
# Runs every benchmark with 3 repetitions (aggregates only: mean, median,
# stddev, cv), writes JSON next to the console output, and prints the peak
# resident memory measured by /usr/bin/time -v when it exists: for the whole
# run, and for one isolated run of accumulation + confidence on the 1M-point
# phantom. Without /usr/bin/time the peak_rss_MB counter (VmHWM) is the
# memory figure.
set -euo pipefail

SRC_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-${SRC_DIR}/build-bench}"
JOBS="${JOBS:-2}"
OUT_DIR="${OUT_DIR:-${BUILD_DIR}}"
BIN="${BUILD_DIR}/bin/tvPipelineBenchmark"

if [[ ! -f "${BUILD_DIR}/CMakeCache.txt" ]]; then
  cmake -S "${SRC_DIR}" -B "${BUILD_DIR}" -DCMAKE_BUILD_TYPE=Release \
    -DTubeVote_BUILD_APPLICATIONS=OFF -DTubeVote_BUILD_TESTING=OFF -DTubeVote_BUILD_BENCHMARKS=ON
fi
cmake --build "${BUILD_DIR}" --target tvPipelineBenchmark -j"${JOBS}"
if [[ ! -x "${BIN}" ]]; then
  echo "run_benchmarks.sh: ${BIN} was not built (is Google Benchmark installed?)" >&2
  exit 1
fi
mkdir -p "${OUT_DIR}"

echo "== machine"
echo "nproc: $(nproc)"
grep -m1 'model name' /proc/cpuinfo || true
grep -m1 MemTotal /proc/meminfo || true
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) (other processes share these cores)"

TIME_BIN=""
if [[ -x /usr/bin/time ]]; then
  TIME_BIN=/usr/bin/time
fi

run() { # run <log> <args...>
  local log="$1"
  shift
  if [[ -n "${TIME_BIN}" ]]; then
    "${TIME_BIN}" -v -o "${log}" "${BIN}" "$@"
  else
    "${BIN}" "$@"
  fi
}

peak() { # peak <log> <what>
  if [[ -n "${TIME_BIN}" && -f "$1" ]]; then
    local kb
    kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$1")
    echo "peak RSS (/usr/bin/time -v), $2: ${kb} kB = $((kb / 1024)) MB"
  else
    echo "peak RSS, $2: /usr/bin/time not available, see the peak_rss_MB counters"
  fi
}

echo "== all benchmarks, 3 repetitions"
run "${OUT_DIR}/time_all.log" \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_out="${OUT_DIR}/tvPipelineBenchmark.json" --benchmark_out_format=json "$@"

echo "== accumulation + confidence alone, 1M points, default threads (for the process peak memory)"
run "${OUT_DIR}/time_pipeline_1M.log" \
  --benchmark_filter='^BM_AccumulationConfidence/points:1000000/work_units:0/' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

echo "== peak memory"
peak "${OUT_DIR}/time_all.log" "whole run"
peak "${OUT_DIR}/time_pipeline_1M.log" "1M-point accumulation + confidence (includes building the phantom)"
echo "JSON results: ${OUT_DIR}/tvPipelineBenchmark.json"
