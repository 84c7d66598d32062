"""A large waterfall (60 records of 2049 bins: more cells than one <rect>
each can carry) is one PNG <image> in the SVG, sampled at the plot box's
pixels: the file stays small, and each record's row shows its own peak
where it is.  Record i has one strong peak at 300 + 40 i Hz and a flat
floor; in the decoded image (railtest.read_png, after base64), the
brightest pixel of each record's row band is found and mapped back to a
frequency through the box (its clip path) and the x range of <desc>: it
must lie within a pixel's width and a bin of the peak.  The PNG of the
same picture (librsvg) shows the same peaks, read the same way."""

import base64
import os
import re
import tempfile
import time

import numpy as np

import railtest
from railtest import Tap, block_text, run

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="plot_waterfall_image.",
                     dir=os.environ.get("TMPDIR"))
N, NB, FS = 60, 2049, 10000.0
f = np.arange(NB) * FS / (2 * (NB - 1))
peak = [300 + 40 * i for i in range(N)]
src = os.path.join(d, "wf.txt")
with open(src, "w") as fh:
    for i in range(N):
        p = np.full(NB, 1e-4)
        p[int(round(peak[i] / (FS / (2 * (NB - 1)))))] = 1e-1
        fh.write(block_text("psd", "r%02d/ch1" % i, ["freq_hz", "psd"],
                            ["Hz", "m2 s-4 Hz-1"], list(zip(f, p)),
                            [("speed_mps", str(10 + i))]))
svg = os.path.join(d, "wf.svg")
t0 = time.perf_counter()
run(["railplot", "--waterfall", "--xrange", "0:5000", "-o", svg, src],
    expect=0)
dt = time.perf_counter() - t0
s = open(svg, encoding="utf-8").read()
imgs = re.findall(r'<image x="([\d.]+)" y="([\d.]+)" width="([\d.]+)" '
                  r'height="([\d.]+)"[^>]* xlink:href="data:image/png;base64,'
                  r'([^"]+)"', s)
t.ok(len(imgs) == 1 and len(s) < 2 << 20 and "<rect" not in s[s.find("<image"):s.find("<image") + 10],
     "%d cells: one PNG image, an SVG of %d bytes (%.2f s)" % (N * (NB - 1),
                                                           len(s), dt))
xr = re.search(r"x range: (-?[\d.]+) to (-?[\d.]+) Hz", s)
x0, y0, w, h, b64 = imgs[0] if imgs else (0, 0, 1, 1, "")
x0, y0, w, h = map(float, (x0, y0, w, h))
png = os.path.join(d, "img.png")
open(png, "wb").write(base64.b64decode(b64))
px = railtest.read_png(png).astype(int)
t.ok(px.shape[0] == int(np.ceil(h)) and px.shape[1] == int(np.ceil(w)),
     "the image is the box's size in pixels (%s for %.0f x %.0f)" %
     (px.shape[:2], w, h))


def peaks_of(pix, left, top, width, height, lo, hi):
    """The frequency of the brightest column in each record's row band
    (rows from the bottom: the first record, by speed, lowest)."""
    out = []
    for i in range(N):
        ya = top + height * (N - 1 - i) / N
        rows = pix[int(ya + 0.3 * height / N):int(ya + 0.7 * height / N) + 1,
                   int(left):int(left + width)]
        bright = rows[..., 0] + rows[..., 1]          # yellow: R + G high
        c = np.argmax(bright.mean(axis=0))
        out.append(lo + (c + 0.5) / width * (hi - lo))
    return out


lo, hi = (float(xr.group(1)), float(xr.group(2))) if xr else (0, 1)
got = peaks_of(px, 0, 0, px.shape[1], px.shape[0], lo, hi)
tol = (hi - lo) / w + FS / (2 * (NB - 1))
bad = [(i, peak[i], round(g, 1)) for i, g in enumerate(got)
       if abs(g - peak[i]) > tol]
t.ok(xr is not None and not bad, "each record's peak in its row, within a "
     "pixel and a bin (%.1f Hz)" % tol, bad[:5])
# The same picture rendered to PNG by librsvg: the image in its box.
pngout = os.path.join(d, "wf.png")
run(["railplot", "--waterfall", "--xrange", "0:5000", "-o", pngout, src],
    expect=0)
full = railtest.read_png(pngout).astype(int)
got = peaks_of(full, x0, y0, w, h, lo, hi)
tol = 2 * (hi - lo) / w + FS / (2 * (NB - 1))
bad = [(i, peak[i], round(g, 1)) for i, g in enumerate(got)
       if abs(g - peak[i]) > tol]
t.ok(not bad, "the PNG of the picture: the same peaks in the box (within "
     "%.1f Hz)" % tol, bad[:5])
t.done()
