#!/usr/bin/env python3
"""Crop of the hemibrain neuron (navis-hemibrain/754534424.ply and .swc), for
Documentation/Validation.md, case 5: the faces whose centroid lies in the box
[lo, lo + size]^3 grown by margin (written as OFF), and the skeleton nodes
inside the box (SWC; a parent outside becomes -1).

  hemibrain_crop.py LO_X LO_Y LO_Z SIZE MARGIN OUT_STEM [DATA_DIR]

writes OUT_STEM.off and OUT_STEM.swc. Pure Python (binary little-endian PLY
with float vertices and uchar-count int faces, as navis writes it).
"""
import math
import struct
import sys

data_dir = sys.argv[7] if len(sys.argv) > 7 else '../shared/data/navis-hemibrain'
ply = data_dir + '/754534424.ply'
swc = data_dir + '/754534424.swc'
lo = [float(v) for v in sys.argv[1:4]]; size = float(sys.argv[4]); margin = float(sys.argv[5]); out = sys.argv[6]
hi = [l + size for l in lo]
data = open(ply, 'rb').read()
hend = data.index(b'end_header\n') + len('end_header\n')
header = data[:hend].decode()
nv = nf = 0
for l in header.splitlines():
    if l.startswith('element vertex'): nv = int(l.split()[2])
    if l.startswith('element face'): nf = int(l.split()[2])
off = hend
verts = [struct.unpack_from('<3f', data, off + 12 * i) for i in range(nv)]
off += 12 * nv
faces = []
for i in range(nf):
    n = data[off]; idx = struct.unpack_from('<%di' % n, data, off + 1); off += 1 + 4 * n
    faces.append(idx)
keep = []
for f in faces:
    c = [sum(verts[i][k] for i in f) / len(f) for k in range(3)]
    if all(lo[k] - margin <= c[k] <= hi[k] + margin for k in range(3)): keep.append(f)
used = sorted({i for f in keep for i in f}); remap = {v: j for j, v in enumerate(used)}
with open(out + '.off', 'w') as o:
    o.write('OFF\n%d %d 0\n' % (len(used), len(keep)))
    for v in used: o.write('%g %g %g\n' % verts[v])
    for f in keep: o.write('%d %s\n' % (len(f), ' '.join(str(remap[i]) for i in f)))
rows = [l.split() for l in open(swc) if l.strip() and not l.startswith('#')]
inside = lambda r: all(lo[k] <= float(r[2 + k]) <= hi[k] for k in range(3))
kept = {r[0] for r in rows if inside(r)}
L = 0; thin = 0
byid = {r[0]: r for r in rows}
with open(out + '.swc', 'w') as o:
    for r in rows:
        if r[0] in kept:
            p = r[6] if r[6] in kept else '-1'
            o.write(' '.join(r[:6] + [p]) + '\n')
            if p != '-1':
                q = byid[p]; l = math.dist([float(x) for x in r[2:5]], [float(x) for x in q[2:5]]); L += l
                if float(r[5]) < 25: thin += l
print('faces', len(keep), 'swc nodes', len(kept), 'length', round(L), 'thin frac', round(thin / max(L, 1), 2))
