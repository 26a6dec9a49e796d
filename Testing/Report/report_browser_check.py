#!/usr/bin/env python3
"""Loads a TubeVote HTML page in headless Chromium and checks what it drew.

  report_browser_check.py run PAGE RUN_FOLDER SCREENSHOT [--surface KIND]
      the report of RUN_FOLDER (tubevote report / --report):
      - the page says it is ready and logged no console error;
      - its branch table has one row per row of RUN_FOLDER/branches.csv and
        its component table one per row of components.csv;
      - the WebGL canvas drew the centerline: at the pixels where the graph's
        vertices (from centerline.json) project with the page's camera, the
        colour is the radius colour (viridis, computed here from the radius)
        for at least 75 % of them, and a corner is the white background;
      - a click on the middle of the longest branch (the page's pickAt) selects that branch's
        row and highlights that branch alone;
      - the surface is of KIND (triangles | points | missing);
      and keeps a screenshot of the whole page.
  report_browser_check.py cohort PAGE CASES SCREENSHOT
      the cohort page: ready, no console error, CASES rows, every link to a
      case's report points to an existing file.

Chromium (Debian's `chromium`) runs with SwiftShader's software WebGL; the
page writes its self-check into #tv-test, which --dump-dom shows.
"""
import csv
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

VIRIDIS = [[68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
           [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37]]


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def chromium(page, profile, *extra):
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if not exe:
        fail("chromium is not installed (Debian package chromium; Utilities/test.sh installs it)")
    command = [exe, "--headless=new", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
               "--enable-logging=stderr", "--v=0", "--disable-gpu-sandbox", "--no-first-run",
               "--user-data-dir=" + profile, "--virtual-time-budget=20000", *extra,
               "file://" + os.path.abspath(page)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=120)
    return done.stdout, done.stderr


def console_messages(stderr):
    """The page's console messages in Chromium's log (INFO:CONSOLE lines),
    except the WebGL driver's performance notes ("GL Driver Message (OpenGL,
    Performance, ...): GPU stall due to ReadPixels"), which Chromium logs
    for the test's own pixel read on SwiftShader, once, and not always."""
    return [line for line in stderr.splitlines()
            if ":CONSOLE" in line and not ("GL Driver Message" in line and "Performance" in line)]


def page_state(dom):
    m = re.search(r'<pre id="tv-test"[^>]*>(.*?)</pre>', dom, re.S)
    if not m or not m.group(1).strip():
        status = re.search(r'<p id="tv-status"[^>]*>(.*?)</p>', dom, re.S)
        fail("the page did not finish drawing; its status: " + (status.group(1).strip() if status else "none"))
    return json.loads(html.unescape(m.group(1)))


def viridis(r, lo, hi):
    t = min(1.0, max(0.0, (r - lo) / (hi - lo))) if hi > lo else 0.5
    x = t * (len(VIRIDIS) - 1)
    k = min(len(VIRIDIS) - 2, int(x))
    f = x - k
    return [VIRIDIS[k][i] + f * (VIRIDIS[k + 1][i] - VIRIDIS[k][i]) for i in range(3)]


def project(m, p, w, h):
    """Column-major 4x4 (three.js Matrix4.elements) applied to point p -> pixel (origin bottom left)."""
    x, y, z = p
    cx = m[0] * x + m[4] * y + m[8] * z + m[12]
    cy = m[1] * x + m[5] * y + m[9] * z + m[13]
    cw = m[3] * x + m[7] * y + m[11] * z + m[15]
    return round((cx / cw + 1) / 2 * w - 0.5), round((cy / cw + 1) / 2 * h - 0.5)


def csv_rows(path):
    with open(path, newline="") as f:
        return len(list(csv.DictReader(f)))


def check_common(state, stderr):
    console = console_messages(stderr)
    if state.get("errors"):
        fail("the page reported errors: %s" % state["errors"])
    if console:
        fail("console messages (expected none):\n" + "\n".join(console))
    if state.get("state") != "ready":
        fail("page state %r" % state.get("state"))


def screenshot(page, profile, path, height):
    chromium(page, profile, "--window-size=1280,%d" % height, "--hide-scrollbars", "--screenshot=" + path)
    if not os.path.isfile(path) or os.path.getsize(path) < 10000:
        fail("no screenshot at " + path)
    print("screenshot: " + path)


def check_run(page, folder, shot, surface_kind):
    profile = tempfile.mkdtemp(prefix="tv-chromium-")
    try:
        dom, stderr = chromium(page, profile, "--window-size=1280,1800", "--dump-dom")
        state = page_state(dom)
        check_common(state, stderr)
        branches = csv_rows(os.path.join(folder, "branches.csv"))
        components = csv_rows(os.path.join(folder, "components.csv"))
        if state["branchRows"] != branches:
            fail("branch table: %d rows, branches.csv: %d" % (state["branchRows"], branches))
        if state["componentRows"] != components:
            fail("component table: %d rows, components.csv: %d" % (state["componentRows"], components))
        if surface_kind and state["surface"] != surface_kind:
            fail("surface %r, expected %r" % (state["surface"], surface_kind))

        graph = json.load(open(os.path.join(folder, "centerline.json")))
        vertices = graph["vertices"]
        radii = [v["radius"] for v in vertices]
        lo, hi = min(radii), max(radii)
        check = state["check"]
        w, h = check["buffer"]
        samples = check["samples"]
        if len(samples) < min(50, len(vertices)):
            fail("only %d vertices projected into the view" % len(samples))
        matched = 0
        for i, x, y, r, g, b in samples:
            px, py = project(check["matrix"], vertices[i]["position"], w, h)
            if abs(px - x) > 1 or abs(py - y) > 1:
                fail("vertex %d: the page read pixel (%d, %d), its projection is (%d, %d)" % (i, x, y, px, py))
            expected = viridis(radii[i], lo, hi)
            if max(abs(a - e) for a, e in zip((r, g, b), expected)) <= 24:
                matched += 1
        fraction = matched / len(samples)
        print("centerline pixels: %d of %d vertices show their radius colour (%.0f %%)"
              % (matched, len(samples), 100 * fraction))
        if fraction < 0.75:
            fail("the canvas does not show the centerline in its radius colours")
        if check["corner"] != [255, 255, 255]:
            fail("the corner of the view is %s, not the white background" % check["corner"])
        pick = state["pick"]
        if pick is not None:
            if not (pick["picked"] == pick["row"] == pick["expected"] and pick["highlighted"] == [pick["expected"]]):
                fail("a click on branch %s picked %s, selected row %s, highlighted %s"
                     % (pick["expected"], pick["picked"], pick["row"], pick["highlighted"]))
            print("pick: a click on branch %d selects its row and highlights it alone" % pick["expected"])
        if state["scrollY"] != 0:
            fail("the page scrolled by itself to %s (the screenshot would miss its top)" % state["scrollY"])
        print("tables: %d branch rows, %d component rows; surface: %s (%d shown)"
              % (branches, components, state["surface"], state["displayCells"]))
        screenshot(page, profile, shot, 2300)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def check_cohort(page, cases, shot):
    profile = tempfile.mkdtemp(prefix="tv-chromium-")
    try:
        dom, stderr = chromium(page, profile, "--window-size=1280,1600", "--dump-dom")
        state = page_state(dom)
        check_common(state, stderr)
        if state["caseRows"] != cases:
            fail("cohort table: %d rows, expected %d cases" % (state["caseRows"], cases))
        links = re.findall(r'<a [^>]*href="([^"]+report\.html)"', dom)
        if len(links) != cases:
            fail("%d links to case reports, expected %d" % (len(links), cases))
        for link in links:
            target = os.path.join(os.path.dirname(page), html.unescape(link))
            if not os.path.isfile(target):
                fail("the link %s points to no file" % link)
        if state["thumbnails"] != cases:
            fail("%d thumbnails drawn, expected %d" % (state["thumbnails"], cases))
        print("cohort: %d rows, %d report links, flagged: %s" % (cases, len(links), state["flagged"]))
        screenshot(page, profile, shot, 1400)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def main(argv):
    if len(argv) >= 5 and argv[1] == "run":
        kind = argv[argv.index("--surface") + 1] if "--surface" in argv else None
        check_run(argv[2], argv[3], argv[4], kind)
    elif len(argv) == 5 and argv[1] == "cohort":
        check_cohort(argv[2], int(argv[3]), argv[4])
    else:
        print(__doc__)
        return 2
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
