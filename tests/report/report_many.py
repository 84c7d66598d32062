"""A campaign of 80 records in railreport -o FILE.html: its waterfall is
railplot's, which beyond 20000 cells is one PNG image inline in the SVG (a
data: URI), not a <rect> a cell.  The page stays self-contained (nothing
fetched: every reference a fragment of the page or that image's own
bytes), every picture is well-formed XML, and the image shows what the
records hold: each has a 15 dB resonance at 656 Hz on a flat floor, so in
every one of the 80 rows the brightest pixels lie around 656 Hz (to a
pixel and a bin), read back
from the PNG decoded here (railtest.read_png) through the picture's own
tick labels.  The records are written here as rail streams."""

import base64
import os
import re
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

import svgread
from railtest import Tap, block_text, read_png, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_many.", dir=os.environ.get("TMPDIR"))
N, F0 = 80, 656.0
F = np.arange(0, 5000, 2.44140625)
COLS = ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m", "eta_r_mag",
        "amplification", "prominence_db", "level_db", "significant",
        "pred_kind"]
inp = ""
for k in range(N):
    rng = np.random.default_rng(k)
    db = -12 + rng.normal(0, 0.7, F.size) + \
        15 * np.exp(-0.5 * ((F - F0) / 8.0) ** 2)
    meta = [("speed_mps", "%.4f" % (12 + 0.2 * k)), ("band_lo_hz", "400"),
            ("band_hi_hz", "1000"), ("param_b", "1.25")]
    name = "run%02d/ch1" % k
    inp += block_text("psd", name, ["freq_hz", "psd"],
                      ["Hz", "m2 s-4 Hz-1"],
                      np.column_stack([F, 10 ** (db / 10)]), meta)
    inp += block_text("matches", name, COLS, ["Hz"] + ["1"] * 10,
                      [[F0, F0, 0, 3, 2.5, 1e-3, 5, 15, 3, 1, 0]], meta)
out = os.path.join(d, "many.html")
run(["railreport", "-o", out], input=inp, expect=0, timeout=300)
page = open(out, encoding="utf-8").read()

refs = re.findall(r'(?:href|src)="([^"]*)"', page)
t.ok(page.count("url(") == page.count('clip-path="url(#') and
     all(r.startswith("#") or r.startswith("data:image/png;base64,")
         for r in refs) and "<img" not in page and "<script" not in page,
     "self-contained: every reference a fragment or an inline PNG",
     [r[:40] for r in refs if not r.startswith("#")][:3])
srcs = re.findall(r"<svg\b.*?</svg>", page, re.S)
bad = []
for s in srcs:
    try:
        ET.fromstring(s)
    except ET.ParseError as e:
        bad.append(str(e))
t.ok(len(srcs) == 3 + N and not bad,
     "3 campaign pictures and one per record, each well-formed XML",
     (len(srcs), bad[:3]))

wf = [p for p in svgread.pictures(page) if "by speed" in (p.label or "")]
t.ok(len(wf) == 1, "the waterfall", [p.label for p in svgread.pictures(
    page)][:3])
img = wf[0].root.find(".//" + svgread.NS + "image") if wf else None
href = img.get("{http://www.w3.org/1999/xlink}href") if img is not None \
    else ""
t.ok(href.startswith("data:image/png;base64,"),
     "beyond 20000 cells its rows are one inline PNG", href[:40])
png = os.path.join(d, "wf.png")
with open(png, "wb") as f:
    f.write(base64.b64decode(href.split(",", 1)[1]))
px = read_png(png)[:, :, :3].astype(float)
h, w = px.shape[:2]
# The image spans the box: a pixel column's frequency from the x ticks.
xt = wf[0].xticks()
ax = np.polyfit([p for p, _ in xt], [v for _, v in xt], 1)
x0 = float(img.get("x"))
colf = np.polyval(ax, x0 + (np.arange(w) + 0.5) * float(img.get("width"))
                  / w)
# Brightness on the ramp (dark violet to yellow): the sum of red and green.
bright = px[:, :, 0] + px[:, :, 1]
rows, worst = 0, 0.0
for j in range(N):
    y = int((j + 0.5) * h / N)
    # The colours stop at the 99.5th percentile: the top of the bump is
    # a run of the ramp's last colour; its middle.
    top = np.nonzero(bright[y] >= bright[y].max() - 1)[0]
    f = colf[int(round((top[0] + top[-1]) / 2))]
    worst = max(worst, abs(f - F0))
    rows += abs(f - F0) <= (colf[1] - colf[0]) + 2.5 and \
        top[-1] - top[0] < 10
t.ok(rows == N, "each of the %d rows brightest at %.0f Hz (%d rows, worst "
     "%.1f Hz off, %.1f Hz a pixel)" % (N, F0, rows, worst, colf[1] - colf[0]))
t.done()
