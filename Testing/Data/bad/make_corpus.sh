#!/bin/sh
# Regenerates the bad-input corpus of the `tubevote centerline` end-to-end
# tests (Testing/CLI/tvCenterlineCLITest.cxx). Every file is tiny and
# written byte by byte here, so the corpus is reproducible and reviewable.
#   sh make_corpus.sh [OUTPUT_DIR]     (default: the script's folder)
# Each file is one broken input; cube.off is the one *valid* mesh, used by
# the option cases (--rmax -1, --rmax 0, --rmax 1e9, --threads -3, ...).
set -eu
out=${1:-$(dirname "$0")}
mkdir -p "$out"
cd "$out"

# A valid unit cube (8 vertices, 12 triangles, outward).
cube_body='8 12 0
0 0 0
1 0 0
1 1 0
0 1 0
0 0 1
1 0 1
1 1 1
0 1 1
3 0 2 1
3 0 3 2
3 4 5 6
3 4 6 7
3 0 1 5
3 0 5 4
3 1 2 6
3 1 6 5
3 2 3 7
3 2 7 6
3 3 0 4
3 3 4 7'
printf 'OFF\n%s\n' "$cube_body" > cube.off

# Empty files.
: > empty.off
: > empty.xyz

# Truncated meshes: headers announce more than the file holds.
printf 'OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n' > truncated.off
printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n' > truncated.ply
# Binary STL: 80-byte header, count = 10 triangles, data for one.
{
  printf 'binary stl of the TubeVote bad-input corpus'
  head -c 37 /dev/zero
  printf '\012\000\000\000'
  head -c 50 /dev/zero
} > truncated.stl

# Wrong magic.
printf 'FOO\n%s\n' "$cube_body" > wrong_magic.off
printf 'plx\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n' > wrong_magic.ply

# Non-finite coordinates.
printf 'OFF\n%s\n' "$cube_body" | sed '3s/.*/1 nan 0/' > nan.off
printf 'OFF\n%s\n' "$cube_body" | sed '3s/.*/1 inf 0/' > inf.off
printf '0 0 0\n1 0 0\nnan 1 0\n0 0 1\n1 1 1\n' > nan.xyz
printf '0 0 0\n1 0 0\ninf 1 0\n0 0 1\n1 1 1\n' > inf.xyz

# A face index out of range (vertex 9 of 8).
printf 'OFF\n%s\n' "$cube_body" | sed 's/^3 3 4 7$/3 3 4 9/' > face_out_of_range.off

# Every face degenerate: repeated and collinear vertices.
printf 'OFF\n4 3 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n3 0 1 2\n3 0 0 3\n3 3 3 3\n' > degenerate.off

# A single point.
printf '1 2 3\n' > one_point.xyz
printf 'OFF\n1 0 0\n0 0 0\n' > one_vertex.off

# Two tetrahedra of edge 1e6 mm, 1e12 mm apart (float coordinates near
# 1e12 are 65536 mm apart, and faces far smaller than the mean are dropped
# as degenerate, so both must be this size): the grid step (mean edge) is
# ~1.2e6 mm, and the grid would need ~5e17 voxels, exabytes.
printf 'OFF\n8 8 0\n0 0 0\n1e6 0 0\n0 1e6 0\n0 0 1e6\n1e12 1e12 1e12\n1.000001e12 1e12 1e12\n1e12 1.000001e12 1e12\n1e12 1e12 1.000001e12\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 4 6 5\n3 4 5 7\n3 4 7 6\n3 5 6 7\n' > huge_extent.off

# Volumes (hand-written NRRD headers, raw data).
nrrd() { # type dimension sizes byte-count fill-byte-octal
  printf 'NRRD0004\ntype: %s\ndimension: %s\nsizes: %s\nencoding: raw\nendian: little\n\n' "$1" "$2" "$3"
  head -c "$4" /dev/zero | tr '\000' "$5"
}
nrrd uchar 3 '6 6 6' 216 '\000' > empty_mask.nrrd
nrrd uchar 3 '6 6 6' 216 '\001' > full_mask.nrrd
nrrd uchar 2 '8 8' 64 '\001' > image2d.nrrd
nrrd uchar 4 '4 4 4 2' 128 '\001' > image4d.nrrd
nrrd float 3 '4 4 4' 256 '\000' > float_image.nrrd

# A file where the output folder should be.
printf 'not a folder\n' > output_is_a_file
