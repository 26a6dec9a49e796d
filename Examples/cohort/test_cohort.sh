#!/bin/sh
# CTest of the cohort workflow: three tiny phantoms (two meshes, one mask)
# listed in a manifest, the Snakefile run locally, and summary.csv checked.
#   test_cohort.sh TUBEVOTE TVMAKEPHANTOM WORK_DIR
# Exit 77 (skipped) when snakemake is not installed.
set -eu
tubevote=$1
phantom=$2
work=$3
if ! command -v snakemake >/dev/null 2>&1; then
  echo "snakemake is not installed (Debian package snakemake): skipping"
  exit 77
fi
here=$(cd "$(dirname "$0")" && pwd)

rm -rf "$work"
mkdir -p "$work/cases"
"$phantom" cylinder "$work/cases/cylinder.off" --edge 0.5
"$phantom" ybranch "$work/cases/ybranch.off" --edge 0.5
"$phantom" bent "$work/cases/bent.nrrd" --edge 0.5
cat > "$work/cases.csv" <<CSV
case,input,rmax,label
cylinder,cases/cylinder.off,3,
ybranch,cases/ybranch.off,4,
bent,cases/bent.nrrd,,1
CSV

# Discovery from a folder (dry run: only the job list).
snakemake -s "$here/Snakefile" --directory "$work" -n --quiet \
  --config input_dir=cases rmax=4 tubevote="$tubevote" > "$work/dry-run.txt"
grep -q "centerline" "$work/dry-run.txt"

# The real run, from the manifest.
snakemake -s "$here/Snakefile" --directory "$work" --cores 2 \
  --config manifest=cases.csv tubevote="$tubevote" extra="--quiet"

python3 - "$work/results/summary.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(open(sys.argv[1]).read())
assert [r["case"] for r in rows] == ["bent", "cylinder", "ybranch"], rows
expected = {  # true axis length (mm) and tube radius range of each phantom
    "cylinder": (30.0, 2.0, 2.0), "ybranch": (None, 1.0, 3.0), "bent": (37.7, 2.0, 2.0)}
for r in rows:
    length, rlo, rhi = expected[r["case"]]
    assert int(r["vertices"]) >= 3 and int(r["branches"]) >= 1, r
    assert float(r["length"]) > 0 and float(r["time"]) >= 0, r
    if length:
        assert 0.5 * length < float(r["length"]) < 1.2 * length, r
    assert 0.6 * rlo < float(r["radius_mean"]) < 1.4 * rhi, r
    assert 0 < float(r["radius_min"]) <= float(r["radius_mean"]) <= float(r["radius_max"]), r
print("summary.csv: 3 plausible rows")
PY
