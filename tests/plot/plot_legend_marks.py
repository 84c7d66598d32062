"""The legend shows a marker as the panel draws it: a PSD picture's peaks
are triangles pointing down at the peak, and the legend's "peak" sample
was a triangle pointing up.  In the SVG, the panel's peak marker (the path
with the peak's <title>) and the legend's sample (the filled path in
<g class="legend">) are each three points; the one apart from the other
two in y is the tip, and it must lie below them (SVG's y runs down) in
both, the legend's sample centred on its row as the line sample is."""

import os
import re
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

import railtest
from railtest import Tap, block_text, run

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="plot_legend_marks.", dir=os.environ.get("TMPDIR"))
NS = "{http://www.w3.org/2000/svg}"
f = np.arange(0, 2001) * 1.0
p = 1e-3 * (1 + 40 / (1 + ((f - 640) / 10) ** 2))
src = os.path.join(d, "pk.txt")
with open(src, "w") as fh:
    fh.write(block_text("psd", "r1/ch1", ["freq_hz", "psd"],
                        ["Hz", "m2 s-4 Hz-1"], np.c_[f, p],
                        [("fs_hz", "4000")]))
    fh.write(block_text("peaks", "r1/ch1", ["freq_hz", "psd", "level_db"],
                        ["Hz", "m2 s-4 Hz-1", "dB"],
                        [(640, 41e-3, 10 * np.log10(41e-3))],
                        [("band_lo_hz", "400"), ("band_hi_hz", "1000")]))
svg = os.path.join(d, "pk.svg")
run(["railplot", "-o", svg, src], expect=0)
root = ET.parse(svg).getroot()


def triangle(path):
    v = [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?", path.get("d"))]
    return list(zip(v[0::2], v[1::2])) if len(v) == 6 else None


def tip_below(tri):
    """The tip (the vertex whose y differs from the other two) below the
    base: a triangle pointing down."""
    ys = sorted(y for _, y in tri)
    if abs(ys[0] - ys[1]) < 1e-6:
        return ys[2] > ys[0]
    return False


marker = [e for e in root.iter(NS + "path")
          if (e.findtext(NS + "title") or "").startswith("peak 640 Hz")]
legend = root.find(".//%sg[@class='legend']" % NS)
samples = [e for e in legend.iter(NS + "path")
           if "fill:none" not in (e.get("style") or "")] if legend is not None else []
mt = triangle(marker[0]) if marker else None
lt = [triangle(e) for e in samples if triangle(e)]
t.ok(mt is not None and tip_below(mt),
     "the panel's peak marker is a triangle pointing down", mt)
t.ok(len(lt) == 1 and tip_below(lt[0]),
     "the legend's peak sample is a triangle pointing down too", lt)
# Centred on its row as the PSD's line sample is on its own: the middle
# of the triangle's height as far above its text's baseline as the line.
kids = list(legend) if legend is not None else []


def text_y(word):
    e = [k for k in kids if k.tag == NS + "text" and (k.text or "") == word]
    return float(e[0].get("y")) if e else None


line = [k for k in kids if k.tag == NS + "path" and "fill:none" in (k.get("style") or "")]
ly = float(re.findall(r"-?\d+(?:\.\d+)?", line[0].get("d"))[1]) if line else None
pb, lb = text_y("peak"), text_y("PSD")
if lt and None not in (ly, pb, lb):
    ys = [y for _, y in lt[0]]
    mid = (min(ys) + max(ys)) / 2
    t.ok(abs((pb - mid) - (lb - ly)) < 1,
         "the sample is centred on its row as the line sample is (%.2f px "
         "above its text's baseline, the line %.2f)" % (pb - mid, lb - ly))
else:
    t.ok(False, "the legend's samples and texts are found", (ly, pb, lb))
t.done()
