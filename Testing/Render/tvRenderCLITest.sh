#!/usr/bin/env bash
# End-to-end test of the pictures: tvMakePhantom -> tubevote centerline
# --png, then tubevote render. Exit 77 (CTest: skipped) only when no OpenGL
# context can be created at all.
# Usage: tvRenderCLITest.sh TUBEVOTE TVMAKEPHANTOM WORKDIR
set -u
tubevote=$1 phantom=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
is_png() { [ -s "$1" ] && [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }

"$phantom" ybranch "$work/y.off" || fail "tvMakePhantom"

"$tubevote" centerline "$work/y.off" --rmax 3 -o "$work/out" --png "$work/pictures/y.png" --quiet \
  2>"$work/centerline.err"
rc=$?
if [ $rc -ne 0 ]; then
  cat "$work/centerline.err" >&2
  if grep -q "cannot render" "$work/centerline.err"; then echo "SKIP: no OpenGL context"; exit 77; fi
  fail "centerline --png exited $rc"
fi
is_png "$work/pictures/y.png" || fail "centerline --png wrote no PNG"
[ -s "$work/out/centerline.json" ] || fail "no centerline.json"
ls -A "$work/pictures" "$work/out" | grep -q '^\.tvtmp-' && fail "temporary files left"

"$tubevote" render "$work/y.off" "$work/out/centerline.json" -o "$work/r.png" --size 640x480 --view +y --quiet \
  || fail "render exited $?"
is_png "$work/r.png" || fail "render wrote no PNG"
"$tubevote" render "$work/out/centerline.vtp" -o "$work/c.png" --view iso --quiet || fail "render (centerline only)"
is_png "$work/c.png" || fail "render (centerline only) wrote no PNG"

# Bad usage: exit 2, one line, no file.
"$tubevote" render "$work/y.off" "$work/out/centerline.json" -o "$work/bad.png" --size 12by5 2>"$work/bad.err"
[ $? -eq 2 ] || fail "--size 12by5 should exit 2"
[ ! -e "$work/bad.png" ] || fail "bad usage wrote a file"
"$tubevote" render "$work/y.off" "$work/missing.json" -o "$work/bad.png" 2>"$work/bad.err"
[ $? -eq 2 ] || fail "a missing centerline should exit 2"
"$tubevote" centerline "$work/y.off" --rmax 3 -o "$work/out2" --png "$work/bad.png" --png-size 0x0 --quiet 2>"$work/bad.err"
[ $? -eq 2 ] || fail "--png-size 0x0 should exit 2"
echo "OK"
