#!/usr/bin/env bash
# Micro-CT-sized knot mask end to end (issue 20; Documentation/Performance.md):
#
#   Testing/Benchmarks/microct_benchmark.sh
#
# Makes (once, not stored in the repo) a 2048 x 2048 x 1024 uint8 knot mask
# of a log at 0.25 mm, 4.3 G voxels, 40 knots (tvTreeBench make --kind log:
# gzip NRRD written 64 slices at a time, about 22 MB), runs `tubevote
# centerline` on it with the maps written and --reference-axis 0,0,1 under
# /usr/bin/time, and scores the knots against the phantom's truth
# (knot_log_score.py: knots found, insertion-angle errors, length shortfall).
# Prints the wall time, the peak resident memory, the run's estimate and the
# score. Needs about 6 GB of memory and 1 GB of disk for the maps.
#
# Environment:
#   BUILD_DIR  build folder with bin/tubevote and bin/tvTreeBench (default <source>/build)
#   WORK_DIR   scratch folder (default /tmp/tubevote_e2e)
#   SIZE       grid size (default "2048 2048 1024"); SPACING (default 0.25)
set -euo pipefail

SRC_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-${SRC_DIR}/build}"
WORK_DIR="${WORK_DIR:-/tmp/tubevote_e2e}"
SIZE="${SIZE:-2048 2048 1024}"
SPACING="${SPACING:-0.25}"
mkdir -p "${WORK_DIR}"
prefix="${WORK_DIR}/log_${SIZE// /x}"
if [[ ! -f "${prefix}.nrrd" ]]; then
  # shellcheck disable=SC2086
  "${BUILD_DIR}/bin/tvTreeBench" make --kind log --size ${SIZE} --spacing "${SPACING}" "${SPACING}" "${SPACING}" \
    --out "${prefix}"
fi
out="${prefix}_out"
rm -rf "${out}"
/usr/bin/time -f "wall_s %e user_s %U system_s %S peak_kb %M" -o "${prefix}.time" \
  "${BUILD_DIR}/bin/tubevote" centerline "${prefix}.nrrd" --reference-axis 0,0,1 -o "${out}" > "${prefix}.log" 2>&1
estimate=$(sed -n 's/.*estimated peak \([0-9]*\) bytes.*/\1/p' "${prefix}.log")
echo "case log ${SIZE// /x} at ${SPACING} mm: $(cat "${prefix}.time") estimate_kb $((estimate / 1024))"
grep "time:" "${prefix}.log"
python3 "${SRC_DIR}/Testing/Benchmarks/knot_log_score.py" "${prefix}.truth.json" "${out}/centerline.json"
