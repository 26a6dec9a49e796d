#!/usr/bin/env python3
"""The radius along the longest branch of a tubular tree, plotted with matplotlib.

Loads a mask (any volume the command line reads: .nrrd, .nii.gz, .mha, ...; every non-zero voxel
is the object), runs TubeVote on it with the default parameters, takes the longest branch of the
branch table, and plots the radius of its vertices against the arc length from its first vertex.
The figure is saved as a PNG.

    PYTHONPATH=build/python python3 Examples/Python/radius_along_longest_branch.py MASK OUT.png

With ``--expect-radius LOW HIGH`` it exits with status 1 unless the median radius along the
branch lies in [LOW, HIGH] mm (the test runs it on a Y-branch mask of known radii).
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import tubevote


def radius_along_longest_branch(result):
    """(arc length, radius) arrays of the longest branch (mm), and its index."""
    longest = int(np.argmax(result.branch_table["length_mm"]))
    ids = np.asarray(result.branches[longest])
    points = result.vertices[ids]
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(steps)])
    return arc, result.radii[ids], longest


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mask")
    parser.add_argument("figure")
    parser.add_argument("--expect-radius", nargs=2, type=float, metavar=("LOW", "HIGH"))
    args = parser.parse_args()

    result = tubevote.centerline_file(args.mask)
    arc, radius, branch = radius_along_longest_branch(result)
    median = float(np.median(radius))

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(arc, radius, marker=".")
    ax.set_xlabel("arc length along branch %d (mm)" % branch)
    ax.set_ylabel("radius (mm)")
    ax.set_ylim(bottom=0.0)
    ax.set_title("%s: %d branches, %d junction(s)" % (args.mask.split("/")[-1], len(result.branches),
                                                       len(result.junctions)))
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.figure, dpi=100)

    print("longest branch %d: %d vertices, %.2f mm, median radius %.3f mm" % (branch, len(radius), arc[-1], median))
    if args.expect_radius and not (args.expect_radius[0] <= median <= args.expect_radius[1]):
        print("error: median radius %.3f mm outside [%g, %g]" % (median, *args.expect_radius), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
