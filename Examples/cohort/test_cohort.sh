#!/bin/sh
# CTest of the cohort workflow: three tiny phantoms (two meshes, one mask)
# listed in a manifest, the Snakefile run locally, summary.csv checked, and
# the cohort page and two case reports (a mesh, a mask) loaded in headless
# Chromium (Testing/Report/report_browser_check.py; screenshots kept in
# WORK_DIR).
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

# The cohort page: one row per case, each linking to its report, the
# flagged cases those that the rule below flags; then two case reports.
check="python3 $here/../../Testing/Report/report_browser_check.py"
python3 - "$work/results/summary.csv" "$work/results/cohort.html" <<'PY'
import csv, re, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
page = open(sys.argv[2]).read()
length = statistics.median(float(r["length"]) for r in rows)
radius = statistics.median(float(r["radius_mean"]) for r in rows)
far = lambda v, m: v > 1.5 * m or v < m / 1.5
expected = sorted(r["case"] for r in rows if int(r["components"]) > 1 or far(float(r["length"]), length)
                  or far(float(r["radius_mean"]), radius))
flagged = sorted(re.findall(r'<tr data-case="([^"]+)" class="flagged"', page))
assert flagged == expected, (flagged, expected)
print("cohort.html flags:", flagged or "none")
PY
$check cohort "$work/results/cohort.html" 3 "$work/cohort.png"
$check run "$work/results/ybranch/report.html" "$work/results/ybranch" "$work/ybranch-report.png" --surface triangles
$check run "$work/results/bent/report.html" "$work/results/bent" "$work/bent-report.png" --surface triangles
echo "cohort page and reports: OK"
