#!/usr/bin/env python3
"""Recall of an SWC skeleton by a tubevote graph, per radius bin, and why the
missed parts are missed (Documentation/Validation.md, case 5).

    recall_by_radius.py OUT_DIR REFERENCE.swc [BIN_EDGES...]

OUT_DIR is a `tubevote centerline` output folder (centerline.json and
confidence.nrrd are read). The skeleton is sampled every 2 units along its
segments, the radius interpolated; a sample is recalled when an edge of the
graph (sampled every 4 units) lies within one radius of it, as
tvCompareCenterline --tolerance 1 counts it (up to the sampling). For the
missed samples of each bin the script tells whether a confident voxel
(C >= 0.5) or any voxel with a vote (C > 0) lies within one radius: when
none does, the vote did not see that part and the graph could not recover
it. Needs numpy and scipy (Debian: python3-numpy, python3-scipy).
"""
import gzip
import json
import sys

import numpy as np
from scipy.spatial import cKDTree


def read_nrrd(path):
    raw = open(path, 'rb').read()
    split = raw.index(b'\n\n')
    fields = {}
    for line in raw[:split].decode().splitlines()[1:]:
        if ':' in line and not line.startswith('#'):
            key, value = line.split(':', 1)
            fields[key.strip()] = value.strip()
    sizes = [int(v) for v in fields['sizes'].split()]
    types = {'float': np.float32, 'unsigned int': np.uint32, 'uint': np.uint32}
    data = raw[split + 2:]
    if fields.get('encoding') == 'gzip':
        data = gzip.decompress(data)
    array = np.frombuffer(data, types[fields['type']]).reshape(sizes[::-1])
    origin = np.array([float(v) for v in fields['space origin'].strip('()').split(',')])
    directions = np.array([[float(v) for v in d.strip('()').split(',')]
                           for d in fields['space directions'].split(') (')])
    return array, origin, directions


def voxel_points(mask, origin, directions):
    z, y, x = np.nonzero(mask)
    return origin + np.stack([x, y, z], 1).astype(float) @ directions


def swc_samples(path, step=2.0):
    rows = np.loadtxt(path, ndmin=2)
    index = {int(r[0]): i for i, r in enumerate(rows)}
    points, radii = [], []
    for r in rows:
        parent = index.get(int(r[6]))
        if parent is None:
            continue
        a, b = r[2:5], rows[parent][2:5]
        n = max(1, int(np.linalg.norm(b - a) / step))
        for t in (np.arange(n) + 0.5) / n:
            points.append(a + (b - a) * t)
            radii.append(r[5] + (rows[parent][5] - r[5]) * t)
    return np.array(points), np.array(radii)


def graph_samples(path, step=4.0):
    graph = json.load(open(path))
    vertices = np.array([v['position'] for v in graph['vertices']])
    points = [vertices]
    for a, b in graph['edges']:
        n = max(1, int(np.linalg.norm(vertices[b] - vertices[a]) / step))
        t = np.linspace(0.0, 1.0, n + 1)[:, None]
        points.append(vertices[a] + (vertices[b] - vertices[a]) * t)
    return np.concatenate(points)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, reference = sys.argv[1], sys.argv[2]
    edges = [float(v) for v in sys.argv[3:]] or [0, 18, 25, 40, 60]
    edges.append(np.inf)
    samples, radius = swc_samples(reference)
    to_graph, _ = cKDTree(graph_samples(out + '/centerline.json')).query(samples)
    confidence, origin, directions = read_nrrd(out + '/confidence.nrrd')
    to_confident, _ = cKDTree(voxel_points(confidence >= 0.5, origin, directions)).query(samples)
    to_voted, _ = cKDTree(voxel_points(confidence > 0, origin, directions)).query(samples)
    hit = to_graph <= radius
    print('recall %.3f over %d samples' % (hit.mean(), len(samples)))
    print('%-12s %6s %7s | %13s %17s %13s' % ('radius', 'share', 'recall', 'missed share',
                                              'missed: C>=.5 in r', 'any vote in r'))
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = (radius >= lo) & (radius < hi)
        if not inside.any():
            continue
        missed = inside & ~hit
        frac = lambda d: (d[missed] <= radius[missed]).mean() if missed.any() else float('nan')
        print('%5g-%-6g %6.2f %7.2f | %13.2f %17.2f %13.2f' % (
            lo, hi, inside.mean(), hit[inside].mean(), missed.mean(), frac(to_confident), frac(to_voted)))


if __name__ == '__main__':
    main()
