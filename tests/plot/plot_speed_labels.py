"""railplot's peak frequency against speed: the labels of the predicted
lines lie on no marker (the labels' <text>, measured with the font's own
advances, against the markers' outlines), one per prediction seen.  The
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
# Labels: the <text>s filled in the prediction colour, their boxes.
texts = [railtest.text_box(x) for x in railtest.svg_texts(s)
         if PRED_FILL in x["style"]]
# Markers: circles (explained) and diamonds (unexplained), their boxes.
boxes = []
for st, cx, cy, r in [(st, cx, cy, r) for cx, cy, r, st in re.findall(
        r'<circle cx="([-\d.]+)" cy="([-\d.]+)" r="([-\d.]+)" style="([^"]*)"',
        s)]:
    if any(f in st for f in MARKER_FILLS):
        cx, cy, r = float(cx), float(cy), float(r)
        boxes.append((cx - r, cx + r, cy - r, cy + r))
for st, dd in re.findall(r'<path style="([^"]*)" d="([^"]*)"', s):
    if not any(f in st for f in MARKER_FILLS):
        continue
    pts = [(float(a), float(b)) for a, b in re.findall(r"([-\d.]+) ([-\d.]+)", dd)]
    boxes.append((min(p[0] for p in pts), max(p[0] for p in pts),
                  min(p[1] for p in pts), max(p[1] for p in pts)))
labels = re.findall(r"label: ([^;]*);", s)
t.ok(len(labels) == 2 and len(texts) == 2 and len(boxes) >= 8,
     "two labels (the predictions seen), %d drawn, %d markers" %
     (len(texts), len(boxes)), labels)
hit = [(a, b) for a in texts for b in boxes
       if a[0] < b[1] and a[1] > b[0] and a[2] < b[3] and a[3] > b[2]]
t.ok(not hit, "no label over a marker", hit[:3])
t.ok("x: Speed (km/h)" in s and "y: Frequency (Hz)" in s,
     "the axes titled Speed (km/h) and Frequency (Hz)")
FAINT = "stroke:rgb(72.54902%,72.54902%,72.54902%)"    # COL_FAINT
PRED = "stroke:rgb(35.294118%,35.294118%,35.294118%)"  # COL_PRED


def dash_ratio(svg, colour):
    """Dash length over gap of the lines drawn in colour (their
    stroke-dasharray), or None when they are not all dashed alike."""
    ratios = set()
    for st in re.findall(r'<path style="([^"]*)" d="M [^"]*"', svg):
        if colour + ";" not in st or "fill:none" not in st:
            continue
        m = re.search(r"stroke-dasharray:([\d.]+),([\d.]+)", st)
        ratios.add(float(m.group(1)) / float(m.group(2)) if m else None)
    return ratios.pop() if len(ratios) == 1 else None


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
