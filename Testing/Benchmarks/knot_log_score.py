#!/usr/bin/env python3
# TubeVote: centerline detection by confidence vote in accumulation map.
# Licensed under the Apache License, Version 2.0.
"""Scores a knot centerline against the log phantom's truth (issue 20).

    knot_log_score.py PREFIX.truth.json OUT/centerline.json

Each truth knot is a straight cone from the pith (branch points[0]) out
(points[1]). Each component's longest branch is a found knot; a truth knot
is found when a component's branch vertices lie within the knot's base radius
of its axis on average, each component matching one knot at most. For each
found knot: the insertion angle (between the chord of the branch and the pith
axis, +z) against the truth's, and the length of the chord.

Prints one "key value" line: knots, found, components, angle errors (mean,
max, degrees) and the chord's shortfall against the truth length (mean, max,
percent). Standard library only (no numpy on the build machines).
"""
import json
import math
import sys


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def norm(a):
    return math.sqrt(dot(a, a))


def segment_distance(p, a, b):
    ab = sub(b, a)
    t = max(0.0, min(1.0, dot(sub(p, a), ab) / dot(ab, ab)))
    return norm(sub(p, [a[i] + t * ab[i] for i in range(3)]))


def angle_to_z(d):
    return math.degrees(math.acos(min(1.0, abs(d[2]) / norm(d))))


def main():
    truth = json.load(open(sys.argv[1]))
    graph = json.load(open(sys.argv[2]))
    position = {v["id"]: v["position"] for v in graph["vertices"]}
    # The longest branch of each component.
    longest = {}
    for branch, m in zip(graph["branches"], graph["branchMeasurements"]):
        c = m["component"]
        if c not in longest or m["length"] > longest[c][1]["length"]:
            longest[c] = (branch, m)
    knots = []
    for b in truth["branches"]:
        start, end = b["points"][0], b["points"][1]
        knots.append((start[:3], end[:3], end[3]))
    # Candidate pairs (mean distance of the branch's vertices to the axis).
    pairs = []
    for k, (a, b, base) in enumerate(knots):
        for c, (branch, _) in longest.items():
            d = sum(segment_distance(position[v], a, b) for v in branch) / len(branch)
            if d < base:
                pairs.append((d, k, c))
    pairs.sort()
    matched_knot, matched_component, errors, shortfalls = set(), set(), [], []
    for d, k, c in pairs:
        if k in matched_knot or c in matched_component:
            continue
        matched_knot.add(k)
        matched_component.add(c)
        a, b, _ = knots[k]
        branch = longest[c][0]
        p, q = position[branch[0]], position[branch[-1]]
        errors.append(abs(angle_to_z(sub(q, p)) - angle_to_z(sub(b, a))))
        shortfalls.append(100.0 * (1.0 - norm(sub(q, p)) / norm(sub(b, a))))
    found = len(matched_knot)
    mean = lambda x: sum(x) / len(x) if x else float("nan")
    print("knots %d found %d components %d angle_error_mean %.2f angle_error_max %.2f "
          "length_shortfall_mean %.1f length_shortfall_max %.1f"
          % (len(knots), found, len(graph["components"]), mean(errors), max(errors, default=float("nan")),
             mean(shortfalls), max(shortfalls, default=float("nan"))))


if __name__ == "__main__":
    main()
