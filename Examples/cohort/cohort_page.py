#!/usr/bin/env python3
"""The cohort page of the workflow (Snakefile, rule cohort_page): one HTML file.

  cohort_page.py SUMMARY_CSV OUTPUT_HTML [--expected-components N] [--flag-ratio R]

One row per case of SUMMARY_CSV (rule summary) with a thumbnail of its
centerline (SVG, the two widest axes of its box, coloured by radius), its
figures, a link to its report (<case>/report.html, relative to the page) and
what looks wrong, plus bar plots of the total length, branch count and mean
radius. A case is flagged when it has more components than expected (N,
default 1), or when its total length or mean radius is more than R times
(default 1.5) above or below the cohort's median. The page needs no network
and no script library; a few lines of script fill #tv-test for the browser
test (Testing/Report/report_browser_check.py cohort).
"""
import argparse
import csv
import html
import json
import os
import statistics

VIRIDIS = [(68, 1, 84), (71, 44, 122), (59, 81, 139), (44, 113, 142), (33, 144, 141),
           (39, 173, 129), (92, 200, 99), (170, 220, 50), (253, 231, 37)]


def colour(t):
    t = min(1.0, max(0.0, t))
    x = t * (len(VIRIDIS) - 1)
    k = min(len(VIRIDIS) - 2, int(x))
    f = x - k
    return "rgb(%d,%d,%d)" % tuple(round(a + f * (b - a)) for a, b in zip(VIRIDIS[k], VIRIDIS[k + 1]))


def thumbnail(graph, size=140):
    """SVG of the centerline's edges projected on the two widest axes of its box."""
    vertices = graph["vertices"]
    if not vertices:
        return '<svg class="thumb" viewBox="0 0 %d %d"><text x="10" y="70">empty</text></svg>' % (size, size)
    points = [v["position"] for v in vertices]
    radii = [v["radius"] for v in vertices]
    lo = [min(p[k] for p in points) for k in range(3)]
    hi = [max(p[k] for p in points) for k in range(3)]
    a, b = sorted(range(3), key=lambda k: hi[k] - lo[k], reverse=True)[:2]
    scale = (size - 12) / max(hi[a] - lo[a], hi[b] - lo[b], 1e-9)
    rlo, rhi = min(radii), max(radii)

    def xy(i):
        p = points[i]
        return 6 + (p[a] - lo[a]) * scale, size - 6 - (p[b] - lo[b]) * scale

    lines = []
    for i, j in graph["edges"]:
        (x0, y0), (x1, y1) = xy(i), xy(j)
        r = 0.5 * (radii[i] + radii[j])
        t = (r - rlo) / (rhi - rlo) if rhi > rlo else 0.5
        lines.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="%s"/>' % (x0, y0, x1, y1, colour(t)))
    return ('<svg class="thumb" viewBox="0 0 %d %d" stroke-width="2.5" stroke-linecap="round">%s</svg>'
            % (size, size, "".join(lines)))


def bars(title, unit, cases, values, flagged):
    """A horizontal bar plot, one bar per case (flagged cases in red)."""
    width, row = 380, 18
    top = max(values) if values and max(values) > 0 else 1.0
    height = 24 + row * len(cases)
    parts = ['<svg viewBox="0 0 %d %d" width="%d" height="%d">' % (width, height, width, height),
             '<text x="4" y="14" class="title">%s</text>' % html.escape(title + (" (%s)" % unit if unit else ""))]
    for k, (case, v) in enumerate(zip(cases, values)):
        y = 22 + k * row
        w = (width - 170) * v / top
        parts.append('<text x="4" y="%d">%s</text>' % (y + 12, html.escape(case)))
        parts.append('<rect x="110" y="%d" width="%.1f" height="%d" fill="%s"/>'
                     % (y + 2, w, row - 4, "#c0392b" if case in flagged else "#3b518b"))
        parts.append('<text x="%.1f" y="%d">%s</text>' % (114 + w, y + 12, "%g" % round(v, 3)))
    parts.append("</svg>")
    return "".join(parts)


def flags(rows, expected_components, ratio):
    """case -> list of reasons it looks wrong."""
    length_median = statistics.median(float(r["length"]) for r in rows)
    radius_median = statistics.median(float(r["radius_mean"]) for r in rows)
    out = {}
    for r in rows:
        why = []
        if int(r["components"]) > expected_components:
            why.append("%s components (expected %d)" % (r["components"], expected_components))
        for key, median, name in (("length", length_median, "total length"),
                                  ("radius_mean", radius_median, "mean radius")):
            v = float(r[key])
            if median > 0 and (v > ratio * median or v < median / ratio):
                why.append("%s %g is far from the median %g" % (name, round(v, 3), round(median, 3)))
        out[r["case"]] = why
    return out


SCRIPT = """
(function () {
  var rows = document.querySelectorAll('#cases tbody tr');
  var flagged = [];
  rows.forEach(function (tr) { if (tr.classList.contains('flagged')) flagged.push(tr.dataset.case); });
  document.getElementById('tv-test').textContent = JSON.stringify({
    state: 'ready', caseRows: rows.length, flagged: flagged, errors: [],
    thumbnails: Array.prototype.filter.call(document.querySelectorAll('#cases svg.thumb'), function (s) {
      return s.querySelector('line') !== null; }).length });
  document.querySelectorAll('#cases th').forEach(function (th, k) {
    th.addEventListener('click', function () {
      var body = document.querySelector('#cases tbody');
      var list = Array.prototype.slice.call(body.rows);
      var up = th.dataset.up !== '1'; th.dataset.up = up ? '1' : '0';
      list.sort(function (a, b) {
        var x = a.cells[k].dataset.v || a.cells[k].textContent, y = b.cells[k].dataset.v || b.cells[k].textContent;
        var d = isNaN(x) || isNaN(y) ? String(x).localeCompare(String(y)) : x - y;
        return up ? d : -d; });
      list.forEach(function (tr) { body.appendChild(tr); });
    });
  });
})();
"""

STYLE = """
body { font: 14px/1.4 system-ui, sans-serif; margin: 0 1.5em 2em; color: #222; background: #fafafa; }
table { border-collapse: collapse; background: #fff; }
th, td { padding: 3px 8px; border-bottom: 1px solid #eee; text-align: right; vertical-align: middle; }
th { background: #eef; cursor: pointer; }
td.case, td.why { text-align: left; }
tr.flagged td { background: #fdecea; }
td.why { color: #b03020; max-width: 22em; }
svg.thumb { width: 140px; height: 140px; background: #fff; }
svg text { font: 11px system-ui, sans-serif; fill: #333; }
svg text.title { font-weight: bold; }
.plots { display: flex; flex-wrap: wrap; gap: 1.5em; margin-top: 1em; }
footer { margin-top: 2em; color: #777; font-size: 12px; }
"""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("summary")
    parser.add_argument("output")
    parser.add_argument("--expected-components", type=int, default=1)
    parser.add_argument("--flag-ratio", type=float, default=1.5)
    args = parser.parse_args()
    with open(args.summary, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit("cohort_page.py: %s has no case" % args.summary)
    folder = os.path.dirname(os.path.abspath(args.summary))
    page_folder = os.path.dirname(os.path.abspath(args.output))
    why = flags(rows, args.expected_components, args.flag_ratio)
    flagged = {c for c, w in why.items() if w}

    body = []
    for r in rows:
        case = r["case"]
        with open(os.path.join(folder, case, "centerline.json")) as f:
            graph = json.load(f)
        report = os.path.relpath(os.path.join(folder, case, "report.html"), page_folder)
        cells = [
            '<td class="case" data-v="%s"><a href="%s">%s</a></td>' % (html.escape(case), html.escape(report), html.escape(case)),
            "<td>%s</td>" % thumbnail(graph),
        ]
        for key in ("branches", "components", "length", "radius_mean", "radius_min", "radius_max", "time"):
            cells.append('<td data-v="%s">%s</td>' % (r[key], html.escape(r[key])))
        cells.append('<td class="why">%s</td>' % html.escape("; ".join(why[case])))
        body.append('<tr data-case="%s"%s>%s</tr>' % (html.escape(case), ' class="flagged"' if case in flagged else "",
                                                      "".join(cells)))
    cases = [r["case"] for r in rows]
    plots = [
        bars("Total length", "mm", cases, [float(r["length"]) for r in rows], flagged),
        bars("Branches", "", cases, [float(r["branches"]) for r in rows], flagged),
        bars("Mean radius", "mm", cases, [float(r["radius_mean"]) for r in rows], flagged),
    ]
    page = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>TubeVote cohort: %(n)d cases</title><style>%(style)s</style></head>
<body>
<h1>TubeVote cohort: %(n)d cases, %(f)d flagged</h1>
<p>Flagged: more than %(ec)d component(s), or a total length or mean radius more than %(ratio)g&times; from the
cohort's median. Click a case for its report, a column to sort.</p>
<table id="cases"><thead><tr><th>case</th><th>centerline</th><th>branches</th><th>components</th><th>length (mm)</th>
<th>mean radius (mm)</th><th>min radius (mm)</th><th>max radius (mm)</th><th>time (s)</th><th>looks wrong</th></tr></thead>
<tbody>%(rows)s</tbody></table>
<div class="plots">%(plots)s</div>
<footer>Written by Examples/cohort/cohort_page.py from %(summary)s.</footer>
<pre id="tv-test" hidden></pre>
<script>%(script)s</script>
</body></html>
""" % {"n": len(rows), "f": len(flagged), "ec": args.expected_components, "ratio": args.flag_ratio,
       "style": STYLE, "rows": "\n".join(body), "plots": "".join(plots),
       "summary": html.escape(os.path.basename(args.summary)), "script": SCRIPT}
    tmp = args.output + ".tmp"
    with open(tmp, "w") as f:
        f.write(page)
    os.replace(tmp, args.output)


if __name__ == "__main__":
    main()
