#!/usr/bin/env bash
# End-to-end timing of `tubevote centerline` (Documentation/Performance.md):
#
#   Testing/Benchmarks/e2e_benchmark.sh
#
# Cases:
#   mesh   the branching tree phantom as a triangle mesh: tvMakePhantom tree
#          --scale 4.4 --edge 0.5, about 99k faces; r_max = 8.8 mm and the
#          grid step is the mean edge length (about 0.5 mm), so
#          r_max / h is about 17.
#   volume the same tree as a binary mask at 0.5 mm (--scale 6.5: 377 x 221 x
#          512 voxels), zero-padded to 512 x 512 x 512.
#   tree110 a Murray vessel tree mask whose foreground spans its box (issue
#          20): tvTreeBench make --kind murray --root 6.5, 480 x 424 x 548
#          voxels (111.5 M) at 0.5 mm, 299 branches, 90 k boundary voxels;
#          no --rmax (estimated), maps written.
# Each case runs REPEAT times (default 3) under /usr/bin/time -v; the table
# gives the wall time and the peak resident memory of every run.
#
# Environment:
#   BUILD_DIR  build folder with bin/tubevote and bin/tvMakePhantom
#              (default <source>/build-perf)
#   TUBEVOTE, MAKE_PHANTOM, TREE_BENCH  override the executables (e.g. an older build)
#   CASES      the cases to run (default "mesh volume tree110")
#   WORK_DIR   scratch folder (default /tmp/tubevote_e2e)
#   REPEAT     runs per case (default 3)
#   THREADS    passed as --threads when set
set -euo pipefail

SRC_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD_DIR="${BUILD_DIR:-${SRC_DIR}/build-perf}"
TUBEVOTE="${TUBEVOTE:-${BUILD_DIR}/bin/tubevote}"
MAKE_PHANTOM="${MAKE_PHANTOM:-${BUILD_DIR}/bin/tvMakePhantom}"
TREE_BENCH="${TREE_BENCH:-${BUILD_DIR}/bin/tvTreeBench}"
CASES="${CASES:-mesh volume tree110}"
WORK_DIR="${WORK_DIR:-/tmp/tubevote_e2e}"
REPEAT="${REPEAT:-3}"
mkdir -p "${WORK_DIR}"

if [[ ! -f "${WORK_DIR}/tree_mesh.off" ]]; then
  "${MAKE_PHANTOM}" tree "${WORK_DIR}/tree_mesh.off" --scale 4.4 --edge 0.5 > /dev/null
fi
if [[ ! -f "${WORK_DIR}/tree_512.nrrd" ]]; then
  "${MAKE_PHANTOM}" tree "${WORK_DIR}/tree_small.nrrd" --scale 6.5 --edge 0.5 > /dev/null
  # Zero-pad to 512^3 (centred), keeping the physical position of the tree.
  python3 - "${WORK_DIR}/tree_small.nrrd" "${WORK_DIR}/tree_512.nrrd" <<'EOF'
import gzip, re, sys, zlib
src, dst = sys.argv[1], sys.argv[2]
raw = open(src, 'rb').read()
head, _, body = raw.partition(b'\n\n')
header = head.decode()
sizes = [int(v) for v in re.search(r'sizes: (\d+) (\d+) (\d+)', header).groups()]
origin = [float(v) for v in re.search(r'space origin: \(([^,]+),([^,]+),([^)]+)\)', header).groups()]
spacing = [float(v) for v in re.search(r'space directions: \(([^,]+),0,0\) \(0,([^,]+),0\) \(0,0,([^)]+)\)', header).groups()]
data = zlib.decompress(body, 15 + 32) if 'gzip' in header else body
N = 512
off = [(N - s) // 2 for s in sizes]
nx, ny, nz = sizes
row0 = bytes(N)
out = bytearray(N * N * N)
for z in range(nz):
    for y in range(ny):
        src_i = (z * ny + y) * nx
        dst_i = ((z + off[2]) * N + (y + off[1])) * N + off[0]
        out[dst_i:dst_i + nx] = data[src_i:src_i + nx]
neworigin = [origin[k] - off[k] * spacing[k] for k in range(3)]
hdr = header
hdr = re.sub(r'sizes: .*', 'sizes: %d %d %d' % (N, N, N), hdr)
hdr = re.sub(r'space origin: .*', 'space origin: (%r,%r,%r)' % tuple(neworigin), hdr)
with open(dst, 'wb') as f:
    f.write(hdr.encode() + b'\n\n')
    f.write(gzip.compress(bytes(out), 1) if 'gzip' in header else bytes(out))
EOF
fi

if [[ ! -f "${WORK_DIR}/tree110.nrrd" ]]; then
  "${TREE_BENCH}" make --kind murray --root 6.5 --out "${WORK_DIR}/tree110" > /dev/null
fi

faces=$(awk 'NR==2 {print $2}' "${WORK_DIR}/tree_mesh.off")
extra=()
[[ -n "${THREADS:-}" ]] && extra+=(--threads "${THREADS}")

echo "tubevote: ${TUBEVOTE}"
echo "nproc: $(nproc), load average: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '| case | input | run | wall s | peak RSS MB |\n|---|---|---|---|---|\n'
run_case() { # run_case <name> <description> <args...>
  local name="$1" desc="$2"
  shift 2
  for r in $(seq 1 "${REPEAT}"); do
    local log="${WORK_DIR}/${name}_${r}.time"
    rm -rf "${WORK_DIR}/${name}_out"
    /usr/bin/time -v -o "${log}" "${TUBEVOTE}" centerline "$@" -o "${WORK_DIR}/${name}_out" -q "${extra[@]}" \
      > "${WORK_DIR}/${name}_${r}.log" 2>&1 || { echo "${name}: tubevote failed, see ${WORK_DIR}/${name}_${r}.log" >&2; }
    local wall kb
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,a,":"); s=0; for(i=1;i<=n;i++) s=s*60+a[i]; print s}' "${log}")
    kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "${log}")
    printf '| %s | %s | %d | %.2f | %.0f |\n' "${name}" "${desc}" "${r}" "${wall}" "$((kb / 1024))"
  done
}
for c in ${CASES}; do
  case "${c}" in
    mesh) run_case mesh "${faces}-face tree, r_max 8.8 mm, h ~ 0.5 mm" "${WORK_DIR}/tree_mesh.off" --rmax 8.8 ;;
    volume) run_case volume "512^3 tree mask, 0.5 mm" "${WORK_DIR}/tree_512.nrrd" ;;
    tree110) run_case tree110 "480 x 424 x 548 Murray tree mask, 0.5 mm" "${WORK_DIR}/tree110.nrrd" ;;
  esac
done
