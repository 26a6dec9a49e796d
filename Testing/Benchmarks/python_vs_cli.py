#!/usr/bin/env python3
"""The same volume through the Python package and through the CLI, alternated.

    PYTHONPATH=build/python python3 Testing/Benchmarks/python_vs_cli.py TUBEVOTE VOLUME.nrrd [REPEAT]

VOLUME is a raw or gzip NRRD mask (e.g. tree_512.nrrd from e2e_benchmark.sh). The Python side
reads the voxels into a numpy array first (not timed), then times tubevote.centerline() plus
write() into a folder; the CLI side times `tubevote centerline VOLUME -o folder -q` (which also
reads the file). Prints both wall times per round, their medians and ratio, and the Python
process's peak RSS growth during the call against the array's size (a copy of the volume would
add at least its size).
"""
import gzip
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import tubevote


def read_nrrd(path):
    raw = open(path, "rb").read()
    head, _, body = raw.partition(b"\n\n")
    header = head.decode()
    sizes = [int(v) for v in re.search(r"sizes: (\d+) (\d+) (\d+)", header).groups()]
    spacing = [float(v) for v in re.search(r"space directions: \(([^,]+),0,0\) \(0,([^,]+),0\) \(0,0,([^)]+)\)", header).groups()]
    origin = [float(v) for v in re.search(r"space origin: \(([^,]+),([^,]+),([^)]+)\)", header).groups()]
    data = gzip.decompress(body) if "gzip" in header else body
    array = np.frombuffer(data, dtype=np.uint8).reshape(sizes[2], sizes[1], sizes[0])
    return array, spacing, origin


def main():
    tv, volume = sys.argv[1], sys.argv[2]
    repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    array, spacing, origin = read_nrrd(volume)
    work = tempfile.mkdtemp(prefix="tv-python-vs-cli-")
    py, cli, growth = [], [], []
    for r in range(repeat):
        start = time.perf_counter()
        subprocess.run([tv, "centerline", volume, "-q", "-o", os.path.join(work, "cli%d" % r)], check=True)
        cli.append(time.perf_counter() - start)
        before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        start = time.perf_counter()
        result = tubevote.centerline(array, spacing=spacing, origin=origin)
        result.write(os.path.join(work, "py%d" % r))
        py.append(time.perf_counter() - start)
        growth.append((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before) / 1024.0)
        print("round %d: python %.2f s, cli %.2f s" % (r + 1, py[-1], cli[-1]), flush=True)
    print("median: python %.2f s, cli %.2f s, ratio %.3f" % (statistics.median(py), statistics.median(cli),
                                                            statistics.median(py) / statistics.median(cli)))
    print("peak RSS growth in the first call: %.0f MB for a %.0f MB array" % (growth[0], array.nbytes / 2**20))


if __name__ == "__main__":
    main()
