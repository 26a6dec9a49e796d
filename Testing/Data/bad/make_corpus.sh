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

# Volumes whose data is not all there, or whose geometry is absurd
# (Robustness.md, "Bad volumes"). The voxels: a 6 x 6 x 6 uchar mask.
zeros() { head -c "$1" /dev/zero; }
mha() { # header-lines (with \n) byte-count [ElementDataFile]
  printf 'ObjectType = Image\nNDims = 3\nDimSize = 6 6 6\n%bElementType = MET_UCHAR\nElementDataFile = %s\n' "$1" "${3:-LOCAL}"
  zeros "$2"
}
unit='ElementSpacing = 1 1 1\n'
mha "$unit" 100 > truncated.mha
mha "$unit" 300 > overlong.mha
# Detached raw data, cut short.
mha "$unit" 0 truncated_data.raw > truncated.mhd
zeros 100 > truncated_data.raw
# zlib data (a stored block of 216 zero bytes, Adler-32 0x00d80001), cut in
# the middle, and with a wrong checksum.
zlib216() {
  printf '\170\001\001\330\000\047\377'
  zeros 216
  printf '\000\330\000\001'
}
{ mha "${unit}CompressedData = True\n" 0; zlib216 | head -c 120; } > truncated_zlib.mha
{ mha "${unit}CompressedData = True\n" 0; zlib216 | head -c 223; printf '\000\330\000\002'; } > corrupt_zlib.mha

# Geometry: zero, NaN and infinite spacing, a singular and a NaN direction,
# an origin at 1e12 mm and at NaN (complete data, 216 bytes).
mha 'ElementSpacing = 1 0 1\n' 216 > zero_spacing.mha
mha 'ElementSpacing = 1 nan 1\n' 216 > nan_spacing.mha
mha 'ElementSpacing = 1 inf 1\n' 216 > inf_spacing.mha
mha 'TransformMatrix = 1 0 0 1 0 0 0 0 1\n' 216 > singular_direction.mha
mha 'TransformMatrix = 1 0 0 0 nan 0 0 0 1\n' 216 > nan_direction.mha
mha 'Offset = 0 1e12 0\n' 216 > huge_origin.mha
mha 'Offset = 0 nan 0\n' 216 > nan_origin.mha

# NIfTI-1, 6 x 6 x 6 uchar, vox_offset 352, pixdim 1: the 348-byte header,
# the 4-byte extension flag, then the data.
nifti_header() {
  printf '\134\001\000\000'; zeros 36
  printf '\003\000\006\000\006\000\006\000\001\000\001\000\001\000\001\000'; zeros 14
  printf '\002\000\010\000\000\000'
  printf '\000\000\200\077\000\000\200\077\000\000\200\077\000\000\200\077'; zeros 16
  printf '\000\000\260\103'; zeros 232
  printf 'n+1\000\000\000\000\000'
}
{ nifti_header; zeros 100; } > truncated.nii
{ nifti_header; zeros 300; } > overlong.nii
{ nifti_header; zeros 100; } | gzip -n -c > truncated.nii.gz
{ nifti_header; zeros 216; } | gzip -n -c | head -c 40 > cut_stream.nii.gz
{ nifti_header; zeros 216; } | gzip -n -c > corrupt.nii.gz
# Flip a byte of the CRC-32 (the gzip trailer's first byte).
size=$(wc -c < corrupt.nii.gz)
{ head -c $((size - 8)) corrupt.nii.gz; printf '\377'; tail -c 7 corrupt.nii.gz; } > corrupt.tmp && mv corrupt.tmp corrupt.nii.gz

# NRRD: raw data cut, detached raw and gzip data cut, a missing data file,
# and sizes whose product overflows 64 bits.
nrrd uchar 3 '6 6 6' 100 '\000' > truncated.nrrd
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 6 6\nencoding: raw\ndata file: truncated_nhdr.raw\n' > truncated.nhdr
zeros 100 > truncated_nhdr.raw
{ printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 6 6\nencoding: gzip\n\n'; zeros 216 | gzip -n -c | head -c 20; } > truncated_gzip.nrrd
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 6 6 6\nencoding: raw\ndata file: no_such_data.raw\n' > missing_data.nhdr
nrrd uchar 3 '4294967296 4294967296 4294967296' 216 '\000' > size_overflow.nrrd
