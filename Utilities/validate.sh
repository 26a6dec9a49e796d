#!/usr/bin/env bash
# Runs the real-data validation cases of Documentation/Validation.md through
# the tubevote command line and prints one table row per case.
#
#   Utilities/validate.sh [BUILD_DIR] [DATA_DIR]
#
# BUILD_DIR (default: build) must hold bin/tubevote and bin/tvCompareCenterline
# (and bin/tvTreeBench for the vessel-tree phantoms, which need no data)
# (cmake --build BUILD_DIR --target tubevote tvCompareCenterline).
# DATA_DIR defaults to <repo>/../shared/data (or $TUBEVOTE_SHARED_DATA).
# Outputs go to a temporary folder, removed at the end (KEEP=1 keeps it).
# EXTRA_OPTIONS (e.g. --no-refine) is added to every tubevote command line.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
data="${2:-${TUBEVOTE_SHARED_DATA:-$here/../shared/data}}"
tv="$build/bin/tubevote"
cmp="$build/bin/tvCompareCenterline"
for exe in "$tv" "$cmp"; do
  [[ -x "$exe" ]] || { echo "validate.sh: $exe not found (build the tubevote and tvCompareCenterline targets)" >&2; exit 2; }
done
[[ -d "$data" ]] || { echo "validate.sh: data folder $data not found" >&2; exit 2; }
work="$(mktemp -d "${TMPDIR:-/tmp}/tubevote-validate.XXXXXX")"
[[ "${KEEP:-0}" == 1 ]] || trap 'rm -rf "$work"' EXIT

printf '%-16s %7s %9s %7s %7s %7s %5s %5s %5s %5s %6s %s\n' case seconds precision recall r_err r_bias comp junc ends cyc tort note
row() { # name seconds "comparison line" note
  local name=$1 sec=$2 line=$3 note=${4:-}
  get() { awk -v k="$1" '{for (i = 1; i < NF; ++i) if ($i == k) print $(i + 1)}' <<<"$line"; }
  printf '%-16s %7s %9.3f %7.3f %7.3f %7.3f %5s %5s %5s %5s %6.3f %s\n' "$name" "$sec" "$(get precision)" \
    "$(get recall)" "$(get radius_error)" "$(get radius_bias)" "$(get components)" "$(get junctions)" \
    "$(get endpoints)" "$(get cycles)" "$(get tortuosity)" "$note"
}
# case name, input, tubevote options, reference ('-' for topology only), comparison options
run() {
  local name=$1 input=$2 options=$3 reference=$4 compare=$5 note=${6:-}
  if [[ ! -f "$data/$input" ]]; then printf '%-16s skipped: %s missing\n' "$name" "$input"; return; fi
  local start end sec line
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$tv" centerline "$data/$input" $options ${EXTRA_OPTIONS:-} -q -o "$work/$name"
  end=$(date +%s.%N)
  sec=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}')
  if [[ "$reference" == - ]]; then
    line=$("$cmp" --graph "$work/$name/centerline.json")
  else
    # shellcheck disable=SC2086
    line=$("$cmp" --graph "$work/$name/centerline.json" --reference "$data/$reference" $compare)
  fi
  row "$name" "$sec" "$line" "$note"
}

run aorta-surface  vmtk-test-data/aorta-surface-open-ends.stl "--rmax 9" \
  vmtk-test-data/aorta-centerline.vtp ""
run cerebral       gmsh-centerline-benchmarks/cerebral.stl "--rmax 3.5" \
  gmsh-centerline-benchmarks/centerlinesCEREBRAL.vtk ""
run section        cdcvam-samples/sectionS0.1.off "--rmax 8" - "" "topology only"
run section-0.4    cdcvam-samples/sectionS0.1.off "--rmax 8 --grid-step 0.4" - "" "topology only"
run knot           cgal-debian-data/knot1.off "--rmax 0.12" - "" "topology only"
run neuron         navis-hemibrain/754534424.ply "--rmax 60" \
  navis-hemibrain/754534424.swc "--tolerance 1 --precision-tolerance 1" "tolerance 1 r"
run neuron-10      navis-hemibrain/754534424.ply "--rmax 60 --grid-step 10 --orientation winding --max-memory 200G --no-maps" \
  navis-hemibrain/754534424.swc "--tolerance 1 --precision-tolerance 1" "tolerance 1 r, 10-unit grid"
run airways        chaste-lung-airways/airway_mask_0.5mm.nrrd "--rmax 10 --min-length 20" \
  chaste-lung-airways/TestSubject002MajorAirways.swc "--tolerance 1 --precision-tolerance 1 --min-radius 1" \
  "tolerance 1 r, r_ref >= 1 mm"
run airways-thin   chaste-lung-airways/airway_mask_0.5mm.nrrd "--rmax 10 --min-length 20" \
  chaste-lung-airways/TestSubject002MajorAirways.swc "--tolerance 1 --precision-tolerance 1 --max-radius 1" \
  "tolerance 1 r, r_ref < 1 mm"
run aorta-levelset vmtk-test-data/aorta-final-levelset.mha "--threshold 0 --inside below --rmax 9" \
  vmtk-test-data/aorta-centerline.vtp "--scale -1 -1 1" "reference RAS -> LPS"

# Vessel-tree phantoms (Documentation/Validation.md, "Vessel and airway
# trees"): seeded Murray's-law trees at 0.5 mm, 213-229 branches, root 8
# voxels, tips 1 voxel; made by tvTreeBench (no shared data needed).
bench="$build/bin/tvTreeBench"
if [[ -x "$bench" ]]; then
  printf '\n%-16s %7s %6s %9s %7s %6s %7s %6s %6s %9s %9s %5s\n' phantom seconds f1 precision recall "r<1.5" "1.5-2.5" "2.5-4" ">4" junctions endpoints comp
  tree() { # name, make options, tubevote options, eval options
    local name=$1 make=$2 options=${3:-} evaluation=${4:-} start end line
    # shellcheck disable=SC2086
    "$bench" make $make --out "$work/$name" >/dev/null
    local input="$work/$name.nrrd"
    [[ "$make" == *--mesh* ]] && input="$work/$name.off" # the mask's marching-cubes surface
    start=$(date +%s.%N)
    # shellcheck disable=SC2086
    "$tv" centerline "$input" $options ${EXTRA_OPTIONS:-} -q --no-maps -o "$work/$name-out"
    end=$(date +%s.%N)
    # shellcheck disable=SC2086
    line=$("$bench" eval --truth "$work/$name.truth.json" --graph "$work/$name-out/centerline.json" --mask "$work/$name.nrrd" $evaluation)
    get() { awk -v k="$1" '{for (i = 1; i < NF; ++i) if ($i == k) print $(i + 1)}' <<<"$line"; }
    printf '%-16s %7.1f %6.3f %9.3f %7.3f %6.3f %7.3f %6.3f %6.3f %4s/%-4s %4s/%-4s %2s/%-2s\n' "$name" \
      "$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')" "$(get f1)" "$(get precision)" "$(get recall)" \
      "$(get recall_lt1.5)" "$(get recall_1.5_2.5)" "$(get recall_2.5_4)" "$(get recall_gt4)" "$(get junctions)" \
      "$(get truth_junctions)" "$(get endpoints)" "$(get truth_endpoints)" "$(get components)" "$(get mask_components)"
  }
  for seed in 1 2; do
    tree "murray-$seed" "--seed $seed"
    tree "murray-$seed-noisy" "--seed $seed --noise 0.3"
    tree "murray-$seed-aniso" "--seed $seed --spacing 0.5 0.5 0.7 --rotate"
    tree "murray-$seed-mesh" "--seed $seed --mesh" "--rmax 4"
    tree "murray-$seed-mesh-noisy" "--seed $seed --noise 0.3 --mesh" "--rmax 4"
  done
  tree artery-vein-1vox "--kind artery-vein --gap 0.5"
  tree artery-vein-2vox "--kind artery-vein --gap 1"
  tree artery-vein-touch "--kind artery-vein --gap -0.5"
  tree right-angle "--kind right-angle"
  tree knots-1mm "--kind knots --spacing 1 1 1" "" "--voxel 1"
  printf '(knots-1mm: ends within 2 voxels of the pith and the cap: %s)\n' \
    "$("$bench" eval --truth "$work/knots-1mm.truth.json" --graph "$work/knots-1mm-out/centerline.json" --voxel 1 |
      awk '{for (i = 1; i < NF; ++i) if ($i == "tip_within2" || $i == "tip_max") printf "%s %s ", $i, $(i + 1)}')"
fi
