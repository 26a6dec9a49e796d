#!/bin/sh
# CTest of `tubevote report` and `centerline --report` (issue 23), end to
# end: real runs, the page loaded in headless Chromium (report_browser_check.py).
#   report_test.sh sample   TUBEVOTE SAMPLE_MESH WORK_DIR   --report on the bundled sample
#   report_test.sh missing  TUBEVOTE SAMPLE_MESH WORK_DIR   `report` after the input is gone
#   report_test.sh errors   TUBEVOTE SAMPLE_MESH WORK_DIR   bad folders: one-line error, exit 2
#   report_test.sh labels   TUBEVOTE SAMPLE_MESH WORK_DIR TVMAKEPHANTOM
#                                                 --label all --report on a mask: the merged page
#                                                 shows the mask's boundary, each label its own
set -eu
mode=$1
tubevote=$2
sample=$3
work=$4
here=$(cd "$(dirname "$0")" && pwd)
check="python3 $here/report_browser_check.py"
rm -rf "$work"
mkdir -p "$work"

case "$mode" in
  sample)
    "$tubevote" centerline "$sample" --rmax 4.8 -o "$work/run" --report --quiet
    test -s "$work/run/report.html"
    # The page is one of the run's files: named in the folder's manifest.
    grep -q "report.html" "$work/run/.tubevote-run"
    $check run "$work/run/report.html" "$work/run" "$work/sample-report.png" --surface triangles
    ;;
  labels)
    "$5" bent "$work/bent.nrrd" --edge 0.5
    "$tubevote" centerline "$work/bent.nrrd" --label all -o "$work/run" --report --quiet
    test -s "$work/run/label-1/report.html"
    $check run "$work/run/report.html" "$work/run" "$work/label-all-report.png" --surface triangles
    ;;
  missing)
    cp "$sample" "$work/moved.off"
    "$tubevote" centerline "$work/moved.off" --rmax 4.8 -o "$work/run" --quiet
    rm "$work/moved.off"
    "$tubevote" report "$work/run" -o "$work/report.html" --quiet
    grep -q "is no longer there" "$work/report.html"
    $check run "$work/report.html" "$work/run" "$work/missing-input-report.png" --surface missing
    ;;
  errors)
    expect_error() { # expected message, then the command's arguments
      message=$1
      shift
      if "$tubevote" "$@" > "$work/out.txt" 2> "$work/err.txt"; then
        echo "FAIL: tubevote $* succeeded"
        exit 1
      else
        code=$?
      fi
      if [ "$code" != 2 ]; then
        echo "FAIL: tubevote $*: exit code $code, expected 2"
        cat "$work/err.txt"
        exit 1
      fi
      if [ "$(wc -l < "$work/err.txt")" != 1 ] || ! grep -q "^tubevote: error: .*$message" "$work/err.txt"; then
        echo "FAIL: tubevote $*: expected one line 'tubevote: error: ...$message', got:"
        cat "$work/err.txt"
        exit 1
      fi
      echo "ok: tubevote $* -> $(cat "$work/err.txt")"
    }
    expect_error "no such folder" report "$work/nowhere"
    mkdir "$work/empty"
    expect_error "holds no centerline.json" report "$work/empty"
    mkdir "$work/corrupt"
    printf '{"vertices": [1, 2' > "$work/corrupt/centerline.json"
    expect_error "is not valid JSON" report "$work/corrupt"
    printf '{"format": "other"}' > "$work/corrupt/centerline.json"
    expect_error "has no \"vertices\" array" report "$work/corrupt"
    expect_error "give a .html name" report "$work/corrupt" -o "$work/report.png"
    # Nothing was left behind.
    if ls -A "$work/empty" "$work/corrupt" | grep -q tvtmp; then
      echo "FAIL: temporary files left"
      exit 1
    fi
    ;;
  *)
    echo "usage: report_test.sh sample|missing|errors TUBEVOTE SAMPLE_MESH WORK_DIR" >&2
    exit 2
    ;;
esac
echo "OK"
