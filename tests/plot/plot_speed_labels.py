"""railplot's peak frequency against speed: the labels of the predicted
lines lie on no marker (the labels' glyphs, read from the SVG cairo
writes, against the markers' outlines), one per prediction seen.  The
campaign of tests/report/campaign.py: its fastest pass has peaks on the
lines' right ends, where the labels used to go.  And, as railplot(1)
says, the predicted lines matched by a peak are dashed, those without
dotted (dashes about as long as their gaps; dots much shorter than
theirs), in the speed picture and in a record's PSD; the axes titled in
words."""

import os
import re
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ.get("RAIL_SRC", "."), "tests",
                                "report"))
import campaign  # noqa: E402
import railtest  # noqa: E402
from railtest import Tap, run  # noqa: E402

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="plot_speed_labels.",
                     dir=os.environ.get("TMPDIR"))
store, _ = campaign.make(d)
out = os.path.join(d, "speed.svg")
run(["railplot", "-x", "speed_mps", "-y", "freq_hz", "-o", out, store],
    expect=0)
s = open(out, encoding="utf-8").read()
PRED_FILL = "fill:rgb(35.294118%,35.294118%,35.294118%)"  # COL_PRED
MARKER_FILLS = ("fill:rgb(80%,0%,40%)", "fill:rgb(87.843137%,31.372549%,0%)")
# Label glyphs: the <use>s of the groups filled in the prediction colour.
glyphs = []
for g in re.findall(r'<g style="%s[^"]*">(.*?)</g>' % re.escape(PRED_FILL),
                    s, re.S):
    glyphs += [(float(x), float(y)) for x, y in re.findall(
        r'<use xlink:href="#glyph[^"]*" x="([-\d.]+)" y="([-\d.]+)"', g)]
# Markers: their outlines' bounding boxes (y flipped by the transform).
boxes = []
for st, dd, tr in re.findall(
        r'<path style="([^"]*)" d="([^"]*)" transform="matrix\(1,0,0,-1,0,'
        r'([\d.]+)\)"', s):
    if not any(f + ";" in st for f in MARKER_FILLS):
        continue
    pts = [(float(a), float(tr) - float(b))
           for a, b in re.findall(r"([-\d.]+) ([-\d.]+)", dd)]
    boxes.append((min(p[0] for p in pts), max(p[0] for p in pts),
                  min(p[1] for p in pts), max(p[1] for p in pts)))
labels = re.findall(r"label: ([^;]*);", s)
t.ok(len(labels) == 2 and len(glyphs) >= 12 and len(boxes) >= 8,
     "two labels (the predictions seen), their %d glyphs, %d markers" %
     (len(glyphs), len(boxes)), labels)
# A glyph at (x, y): its advance right of x, its height above the
# baseline y (0.7 of the tick labels' size: about 9 px by 11).
hit = [(gx, gy, b) for gx, gy in glyphs for b in boxes
       if gx < b[1] and gx + 9 > b[0] and gy - 11 < b[3] and gy + 2 > b[2]]
t.ok(not hit, "no label glyph over a marker", hit[:3])
t.ok("x: Speed (m/s)" in s and "y: Frequency (Hz)" in s,
     "the axes titled Speed (m/s) and Frequency (Hz)")
FAINT = "stroke:rgb(72.54902%,72.54902%,72.54902%)"    # COL_FAINT
PRED = "stroke:rgb(35.294118%,35.294118%,35.294118%)"  # COL_PRED


def dash_ratio(svg, colour):
    """Median dash length over median gap of the straight lines PLplot
    drew dashed in colour (each dash a two-point path)."""
    runs = {}
    for st, x0, y0, x1, y1 in re.findall(
            r'<path style="([^"]*)" d="M ([-\d.]+) ([-\d.]+) L ([-\d.]+) '
            r'([-\d.]+) "', svg):
        if colour + ";" not in st:
            continue
        x0, y0, x1, y1 = map(float, (x0, y0, x1, y1))
        if abs(x0 - x1) < 0.01:
            runs.setdefault(("v", round(x0, 1)), []).append(
                tuple(sorted((y0, y1))))
        elif abs(y0 - y1) < 0.01:
            runs.setdefault(("h", round(y0, 1)), []).append(
                tuple(sorted((x0, x1))))
    segs, gaps = [], []
    for r in runs.values():
        r.sort()
        segs += [b - a for a, b in r]
        gaps += [c[0] - p[1] for p, c in zip(r, r[1:]) if c[0] > p[1]]
    if len(segs) < 10 or len(gaps) < 10:
        return None
    return statistics.median(segs) / statistics.median(gaps)


names = run(["railstore", "ls", store], expect=0).stdout.decode().split()
one = os.path.join(d, "one.svg")
run(["railplot", "-o", one, store, [n for n in names if "/" in n][0]],
    expect=0)
for what, svg in (("speed picture", s),
                  ("a record's PSD", open(one, encoding="utf-8").read())):
    rp, rf = dash_ratio(svg, PRED), dash_ratio(svg, FAINT)
    t.ok(rp is not None and rf is not None and 0.5 <= rp <= 2 and rf < 0.4,
         "%s: matched predictions dashed (dash/gap %s), the others dotted "
         "(%s)" % (what, rp and "%.2f" % rp, rf and "%.2f" % rf))
t.done()
