#!/usr/bin/env bash
# Utilities/plot_performance.sh [BUILD_DIR]
# Run time and peak memory of `tubevote centerline` against the number of
# faces (10k to 2M): a branching tube mesh (tvMakePhantom tree, scale 4.4,
# r_max 8.8 mm) tessellated ever finer, on a fixed 0.5 mm grid, timed with
# /usr/bin/time -v. Writes Documentation/performance-vs-faces.tsv and
# Documentation/performance-vs-faces.png (gnuplot; installed when missing).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build}
# shellcheck source=Utilities/packages.sh
source "$top/Utilities/packages.sh"
tubevote_install gnuplot-nox time
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
tsv="$top/Documentation/performance-vs-faces.tsv"
printf "faces\tseconds\tpeak_MB\n" > "$tsv"
# Edge lengths giving about 10k, 30k, 100k, 300k, 1M and 2M faces (one-sided: half the tube).
for edge in 1.12 0.64 0.354 0.204 0.112 0.079; do
  mesh="$work/tree-$edge.off"
  "$build/bin/tvMakePhantom" tree "$mesh" --scale 4.4 --edge "$edge" --one-sided --noise "$(echo "$edge * 0.1" | bc -l)"
  faces=$(sed -n '2p' "$mesh" | awk '{print $2}')
  /usr/bin/time -v "$build/bin/tubevote" centerline "$mesh" --rmax 8.8 --grid-step 0.5 \
    -o "$work/out-$edge" --quiet 2> "$work/time-$edge.txt"
  seconds=$(awk -F': ' '/Elapsed \(wall clock\)/ {n=split($2,t,":"); s=0; for(i=1;i<=n;i++) s=s*60+t[i]; print s}' "$work/time-$edge.txt")
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$work/time-$edge.txt")
  printf "%s\t%s\t%.1f\n" "$faces" "$seconds" "$(echo "$kb / 1024" | bc -l)" | tee -a "$tsv"
done
gnuplot <<GP
set terminal pngcairo size 900,500 font ",11"
set output "$top/Documentation/performance-vs-faces.png"
set title "tubevote centerline: one-sided branching tube, r_max 8.8 mm, 0.5 mm grid" noenhanced
set logscale x
set xlabel "faces"
set ylabel "wall time (s)"
set y2label "peak memory (MB)"
set ytics nomirror
set y2tics
set key left top
set grid
plot "$tsv" using 1:2 skip 1 with linespoints lw 2 title "time (s)", \
     "$tsv" using 1:3 skip 1 axes x1y2 with linespoints lw 2 title "peak memory (MB)"
GP
echo "wrote $tsv and $top/Documentation/performance-vs-faces.png"
