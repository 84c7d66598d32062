"""railplot's peak frequency against speed: the labels of the predicted
lines lie on no marker (the labels' glyphs, read from the SVG cairo
writes, against the markers' outlines), one per prediction seen.  The
campaign of tests/report/campaign.py: its fastest pass has peaks on the
lines' right ends, where the labels used to go."""

import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ.get("RAIL_SRC", "."), "tests",
                                "report"))
import campaign  # noqa: E402
from railtest import Tap, run  # noqa: E402

t = Tap()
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
t.done()
