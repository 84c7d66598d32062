"""railplot's peak frequency against speed: the labels of the predicted
lines lie on no marker (the labels' <text>, measured with the font's own
advances, against the markers' outlines), one per prediction seen.  The
campaign of tests/report/campaign.py: its fastest pass has peaks on the
lines' right ends, where the labels used to go.  And, as railplot(1)
says, the predicted lines matched by a peak are dashed, those without
dotted (dashes about as long as their gaps; dots much shorter than
theirs), in the speed picture and in a record's PSD; the axes titled in
words.  The labels keep a margin inside the plot box (their text boxes
against the box's clip rectangle, at three sizes).  In the PNG at the
default size, the dotted lines can be seen (the pixels along them, read
with railtest.read_png) and are lighter than the dashed ones."""

import os
import re
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.join(os.environ.get("RAIL_SRC", "."), "tests",
                                "report"))
import campaign  # noqa: E402
import numpy as np  # noqa: E402
import railtest  # noqa: E402
import svgread  # noqa: E402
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
FAINT = "stroke:rgb(50.980392%,50.980392%,50.980392%)"  # COL_FAINT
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

# The labels' text boxes at least 0.3 em inside the plot box, each side,
# at the default size, the report's and a small one.
for size in ([], ["--width", "960", "--height", "380"],
             ["--width", "600", "--height", "400"]):
    path = os.path.join(d, "speed%d.svg" % len(size))
    run(["railplot", "-x", "speed_mps", "-y", "freq_hz", "-o", path] + size +
        [store], expect=0)
    pic = svgread.Picture(open(path, encoding="utf-8").read())
    bx, by, bw, bh = pic.box
    gaps = []
    for lab in pic.labels():
        x0, x1, y0, y1 = railtest.text_box(lab)
        gaps.append((lab["text"], min(x0 - bx, bx + bw - x1, y0 - by,
                                      by + bh - y1) / lab["size"]))
    t.ok(len(gaps) == 2 and all(g >= 0.3 for _, g in gaps),
         "%s: the labels at least 0.3 em inside the plot box" %
         (" ".join(size) or "default size"),
         ["%s: %.2f em" % g for g in gaps])


def darkness(grey, p):
    """How much ink the polyline p puts on the white: at each px along it,
    the darkness (255 - grey) summed over the 3 px across it (wherever the
    line falls between pixels), its 90th percentile (a dotted line is
    mostly gaps)."""
    vals = []
    for sub in p["pts"]:
        for (x0, y0), (x1, y1) in zip(sub, sub[1:]):
            n = int(max(abs(x1 - x0), abs(y1 - y0)))
            flat = abs(y1 - y0) <= abs(x1 - x0)
            for k in range(2, n - 2):
                r = int(y0 + (y1 - y0) * k / n)
                c = int(x0 + (x1 - x0) * k / n)
                win = grey[r - 1:r + 2, c] if flat else grey[r, c - 1:c + 2]
                vals.append(float((255 - win).sum()))
    return float(np.percentile(vals, 90)) if vals else 0.0


for what, args in (("speed picture", ["-x", "speed_mps", "-y", "freq_hz",
                                      store]),
                   ("a record's PSD", [store, [n for n in names
                                               if "/" in n][0]])):
    base = os.path.join(d, "look%d" % len(args))
    run(["railplot", "-o", base + ".svg"] + args, expect=0)
    run(["railplot", "-o", base + ".png"] + args, expect=0)
    pic = svgread.Picture(open(base + ".svg", encoding="utf-8").read())
    img = railtest.read_png(base + ".png").astype(float)
    grey = img[..., :3].mean(axis=2)
    faint = [darkness(grey, p) for p in pic.curves(svgread.FAINT)]
    pred = [darkness(grey, p) for p in pic.curves(svgread.PRED)]
    t.ok(faint and pred and min(faint) >= 100 and max(faint) < min(pred),
         "%s PNG: the dotted lines are seen (ink %s) and "
         "lighter than the dashed ones (%s)" % (what, [round(x) for x in faint],
                                             [round(x) for x in pred]))
t.done()
