"""A small waterfall (7 records of 181 bins: one <rect> a cell) shows no
seams: in railplot's PNG at its default size and at the report's, read
back with railtest.read_png, no pixel of the plot box or of the colour
bar is lighter than every cell drawn over it -- two neighbouring cells
blend only with each other, never with the white under them (the hairline
lines along the row and column edges that the cells' smoothed edges
left).  The cells' colours and places are read from the SVG of the same
picture; the records are written here, each a ramp of levels with a
peak, so that neighbouring cells differ."""

import os
import re
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.environ.get("RAIL_SRC", "."), "tests",
                                "report"))
import railtest  # noqa: E402
import svgread  # noqa: E402
from railtest import Tap, block_text, run  # noqa: E402

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="plot_waterfall_seams.",
                     dir=os.environ.get("TMPDIR"))
N, NB = 7, 181
f = np.linspace(0, 1800, NB)
src = os.path.join(d, "wf.txt")
with open(src, "w") as fh:
    for i in range(N):
        p = 1e-4 * 10 ** (3 * f / 1800) * (1 + 50 * np.exp(
            -((f - 400 - 120 * i) / 30) ** 2))
        fh.write(block_text("psd", "r%02d/ch1" % i, ["freq_hz", "psd"],
                            ["Hz", "m2 s-4 Hz-1"], list(zip(f, p)),
                            [("speed_mps", "%.3f" % (11.1 + 2.9 * i))]))


def pct(s):
    return sum(float(v) * 2.55 for v in re.findall(r"([\d.]+)%", s))


def seams(pic, png, area):
    """Pixels of area (x0, y0, x1, y1 px) lighter (R+G+B, by more than 15)
    than every rect drawn over any part of them."""
    img = railtest.read_png(png).astype(float)[..., :3].sum(axis=2)
    allow = np.full(img.shape, -1.0)
    for r in pic.rects:
        if r["legend"] or r["fill"] in (None, "none") or \
                r["width"] > 0.5 * pic.box[2]:
            continue
        xa, xb = int(np.floor(r["x"])), int(np.ceil(r["x"] + r["width"]))
        ya, yb = int(np.floor(r["y"])), int(np.ceil(r["y"] + r["height"]))
        allow[ya:yb, xa:xb] = np.maximum(allow[ya:yb, xa:xb], pct(r["fill"]))
    x0, y0, x1, y1 = (int(round(v)) for v in area)
    # Two pixels in from the frame, which is drawn over the cells.
    sub, al = img[y0 + 2:y1 - 2, x0 + 2:x1 - 2], allow[y0 + 2:y1 - 2,
                                                        x0 + 2:x1 - 2]
    return int(((sub - al > 15) & (al >= 0)).sum()), int((al >= 0).sum())


for size in ([], ["--width", "960", "--height", "380"]):
    base = os.path.join(d, "wf%d" % len(size))
    run(["railplot", "--waterfall", "-o", base + ".svg"] + size + [src],
        expect=0)
    run(["railplot", "--waterfall", "-o", base + ".png"] + size + [src],
        expect=0)
    pic = svgread.Picture(open(base + ".svg", encoding="utf-8").read())
    bx, by, bw, bh = pic.box
    cells = [r for r in pic.rects if bx - 1 <= r["x"] < bx + bw and
             r["width"] < 0.5 * bw and not r["legend"]]
    name = " ".join(size) or "default size"
    t.ok(len(cells) == N * (NB - 1), "%s: one <rect> a cell (%d)" %
         (name, len(cells)))
    bad, n = seams(pic, base + ".png", (bx, by, bx + bw, by + bh))
    t.ok(n > 0.9 * bw * bh and bad == 0,
         "%s: no seam between the cells (%d of %d pixels lighter than "
         "every cell over them)" % (name, bad, n))
    bar = [r for r in pic.rects if r["x"] > bx + bw and not r["legend"]
           and r["fill"] not in (None, "none")]
    if bar:
        area = (min(r["x"] for r in bar), min(r["y"] for r in bar),
                max(r["x"] + r["width"] for r in bar),
                max(r["y"] + r["height"] for r in bar))
        bad, n = seams(pic, base + ".png", area)
    t.ok(len(bar) >= 32 and n > 0 and bad == 0,
         "%s: no seam between the colour bar's steps (%d of %d pixels)" %
         (name, bad, n))
t.done()
