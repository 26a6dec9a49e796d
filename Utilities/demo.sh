#!/usr/bin/env bash
# Builds TubeVote into build/ and runs the main job on the bundled sample:
# the centerline of a one-sided, noisy, holed scan of a branching tube.
# Installs any missing Debian packages first.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=Utilities/packages.sh
source "$top/Utilities/packages.sh"
tubevote_setup
tubevote_build "$top/build" -DTubeVote_BUILD_TESTING=OFF -DTubeVote_BUILD_BENCHMARKS=OFF

sample="$top/Examples/Data/partial-scan-tree.off"
out="$top/build/demo/partial-scan-tree_tubevote"
echo
echo "== tubevote centerline on $(basename "$sample") (one-sided scan, holes, noise; r_max 4.8 mm)"
"$top/build/bin/tubevote" centerline "$sample" --rmax 4.8 --output-dir "$out" \
  --png "$out/centerline.png"
echo
echo "The result is in $out:"
echo "  centerline.vtp       polylines with Radius   -> ParaView: File > Open"
echo "  centerline.mrk.json  one curve per branch    -> 3D Slicer: drag and drop"
echo "  centerline.json      vertices, edges, radii, branches (for scripts)"
echo "  centerline.swc       tree for neuron/vessel tools"
echo "  confidence.nrrd, accumulation.nrrd, radius.nrrd  the maps -> ParaView or 3D Slicer"
echo "  thickness.vtp        the scan coloured by local thickness"
echo "  centerline.png       picture: the scan + centerline tubes coloured by radius"
echo "                       (redraw: build/bin/tubevote render $sample $out/centerline.vtp -o x.png --view iso)"
echo "The truth it should match: Examples/Data/partial-scan-tree.truth.json (3 junctions, 5 endpoints)."
