"""railplot: the picture is exactly --width x --height in every mode (a
grid's panels share it; the default grows with the grid by the documented
rule, capped at 20000; panels too small are an error), and logarithmic axes
hide nothing silently (a curve with no positive value is left out of the
legend with a warning naming its file; the x axis covers the data, not only
the drawable points; --logy without -x is a usage error).  The inputs are
rail streams written here, so what can be drawn is known independently."""

import os
import re
import struct
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

import railtest
from railtest import Tap, block_text, run

tap = Tap()
railtest.plot_suppressions()
tmp = tempfile.mkdtemp(prefix="plot-size-")
NS = "{http://www.w3.org/2000/svg}"


def p(name):
    return os.path.join(tmp, name)


def block(table, record, cols, units, rows, meta=()):
    return block_text(table, record, cols, units, rows, meta)


def png_size(path):
    with open(path, "rb") as fh:
        h = fh.read(24)
    if h[:8] != b"\x89PNG\r\n\x1a\n" or h[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", h[16:24])


def svg_size(path):
    root = ET.parse(path).getroot()
    return tuple(float(root.get(a).replace("pt", "")) for a in ("width", "height"))


def desc_of(path):
    return ET.parse(path).getroot().find(NS + "desc").text


def psd_records(n, rows=50):
    f = np.linspace(0, 5000, rows)
    return "".join(block("psd", "r%d/ch1" % i, ["freq_hz", "psd"], ["Hz", "m2 s-4 Hz-1"],
                         np.c_[f, 1e-2 * (1 + i + f / 1000)], [("fs_hz", "10000")])
                   for i in range(n))


# --- 1. --width and --height are the picture's size in every mode --------
with open(p("three.txt"), "w") as fh:
    fh.write(psd_records(3))
with open(p("one.txt"), "w") as fh:
    fh.write(psd_records(1))

for args, want, what in [
        (["--grid", "--width", "800", "--height", "500"], (800, 500), "grid of 3, --width 800 --height 500"),
        (["--width", "800", "--height", "500"], (800, 500), "3 overlaid, --width 800 --height 500"),
        (["--grid", "--width", "640"], (640, round(650 * (0.7 * 2 + 0.3))),
         "grid of 3 (2 x 2), --width 640 only: width 640, height the grown default 650 x 1.7"),
        (["--grid"], (round(1000 * 1.7), round(650 * 1.7)),
         "grid of 3 (2 x 2), no size: the documented default 1000 x 1.7 by 650 x 1.7"),
        ([], (1000, 650), "3 overlaid, no size: 1000 x 650")]:
    out = p("s%d.png" % len(args))
    r = run(["railplot", "-o", out] + args + [p("three.txt")])
    size = png_size(out) if r.returncode == 0 else None
    tap.ok(r.returncode == 0 and size == want, "PNG %s: %s" % (what, want),
           "%s %s" % (size, r.stderr.decode()))

r = run(["railplot", "-o", p("g.svg"), "--grid", "--width", "800", "--height", "500",
         p("three.txt")])
tap.ok(r.returncode == 0 and svg_size(p("g.svg")) == (800, 500),
       "SVG grid of 3: 800 x 500 points", r.stderr.decode())
r = run(["railplot", "-o", p("g.pdf"), "--grid", "--width", "800", "--height", "500",
         p("three.txt")])
box = re.search(rb"/MediaBox\s*\[\s*([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s*\]",
                open(p("g.pdf"), "rb").read()) if r.returncode == 0 else None
tap.ok(box is not None and [float(v) for v in box.groups()] == [0, 0, 800, 500],
       "PDF grid of 3: MediaBox 0 0 800 500", box.groups() if box else r.stderr.decode())
r = run(["railplot", "-o", p("xy.png"), "-x", "freq_hz", "-y", "psd", "--width", "700",
         "--height", "300", p("one.txt")])
tap.ok(r.returncode == 0 and png_size(p("xy.png")) == (700, 300),
       "x-y picture: 700 x 300", r.stderr.decode())

# Panels smaller than 200 x 150 are an error that says the size needed;
# 200 x 150 itself is fine.
r = run(["railplot", "-o", p("tiny.png"), "--grid", "--width", "400", "--height", "300",
         p("three.txt")])
tap.ok(r.returncode == 0 and png_size(p("tiny.png")) == (400, 300),
       "grid of 3 in 400 x 300 (panels of 200 x 150): drawn", r.stderr.decode())
r = run(["railplot", "-o", p("small.png"), "--grid", "--width", "399", "--height", "300",
         p("three.txt")])
err = r.stderr.decode()
tap.ok(r.returncode == 1 and err.startswith("railplot: %s: " % p("small.png"))
       and "at least 400 x 300" in err and err.count("\n") == 1
       and not os.path.exists(p("small.png")),
       "grid of 3 in 399 x 300: exit 1, one message with the size needed, no picture", err)

# Many records with the default size: grown, capped at 20000 per side.
# 841 records: 29 x 29 panels; 1000 (0.7 29 + 0.3) = 20600 -> 20000, and
# 650 (0.7 29 + 0.3) = 13390.
with open(p("many.txt"), "w") as fh:
    fh.write(psd_records(841, rows=4))
r = run(["railplot", "-o", p("many.svg"), "--grid", p("many.txt")])
tap.ok(r.returncode == 0 and svg_size(p("many.svg")) == (20000, 13390),
       "grid of 841 records, no size: 20000 x 13390 (width capped at 20000)",
       "%s %s" % (svg_size(p("many.svg")) if r.returncode == 0 else None, r.stderr.decode()))
# 10001 records: 101 columns, 20000 / 101 < 200 even at the cap: an error.
with open(p("toomany.txt"), "w") as fh:
    fh.write(psd_records(10001, rows=2))
r = run(["railplot", "-o", p("toomany.svg"), "--grid", p("toomany.txt")])
err = r.stderr.decode()
tap.ok(r.returncode == 1 and "10001 panels" in err and "not 20000 x" in err
       and not os.path.exists(p("toomany.svg")),
       "grid of 10001 records: no default size fits, exit 1, said", err)
r = run(["railplot", "-o", p("w.png"), "--width", "20001", p("one.txt")])
tap.ok(r.returncode == 2 and b"--width" in r.stderr, "--width 20001: usage error 2",
       r.stderr.decode())

# --- 2. logarithmic axes --------------------------------------------------
# A long table like railmodel receptance's: freq_hz 50..2000, xi_m 0 and
# 2.5.  re(0) > 0 only up to 170 Hz; im(0) < 0 everywhere; re(2.5) > 0 on
# 190..1800 Hz only; im(2.5) > 0 up to 1590 Hz.  So the drawable points
# end at 1800 Hz while the data go to 2000 Hz.
f = np.arange(50, 2000.1, 10.0)
curves = {
    ("re", 0.0): 1e-8 * (170.5 - f) / 100,
    ("im", 0.0): -1e-9 * (1 + f / 1000),
    ("re", 2.5): np.where((f >= 190) & (f <= 1800), 1e-9 * (1.5 + np.sin(f / 50)), -1e-9),
    ("im", 2.5): 1e-9 * (1590.5 - f) / 100,
}
rows = [(fk, xi, curves[("re", xi)][k], curves[("im", xi)][k])
        for xi in (0.0, 2.5) for k, fk in enumerate(f)]
with open(p("rec.txt"), "w") as fh:
    fh.write(block("receptance", "model/receptance", ["freq_hz", "xi_m", "re", "im"],
                   ["Hz", "m", "m N-1", "m N-1"], rows))
args = ["-x", "freq_hz", "-y", "re,im", "--by", "xi_m", "--logy"]
r = run(["railplot", "-o", p("rec.svg")] + args + [p("rec.txt")])
err = r.stderr.decode()
tap.ok(r.returncode == 0 and err == "railplot: %s: curve im (xi_m 0): no positive values, "
       "not drawn on a log axis\n" % p("rec.txt"),
       "--logy: exit 0, one warning naming the file and the curve im (xi_m 0)", err)
d = desc_of(p("rec.svg")) if r.returncode == 0 else ""
leg = re.search(r"legend: ([^;]*);", d)
tap.ok(leg is not None and leg.group(1).split(", ") == ["re xi_m=0", "re xi_m=2.5", "im xi_m=2.5"],
       "legend: the three drawn curves, not im xi_m=0", d)
# Each legend entry has the colour of its curve; the curves take the
# colours by their place among all curves (re 0, re 2.5, im 0, im 2.5), so
# that each looks as on a linear axis: the third colour (44 160 44), that
# of the left-out im xi_m=0, is used by nothing.
svg = open(p("rec.svg")).read() if r.returncode == 0 else ""


def pct(rgb):
    return "rgb(%s)" % ",".join(("%f" % (100 * c / 255)).rstrip("0").rstrip(".") + "%" for c in rgb)


colours = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (148, 103, 189)]
used = [svg.count("stroke:" + pct(c)) for c in colours]
tap.ok(used[0] > 0 and used[1] > 0 and used[3] > 0 and used[2] == 0,
       "curve colours 1, 2 and 4 drawn, not the left-out curve's third", used)


def runs(y):
    """Runs of positive values: lists of indices."""
    out, cur = [], []
    for k, v in enumerate(y):
        if v > 0:
            cur.append(k)
        elif cur:
            out.append(cur)
            cur = []
    if cur:
        out.append(cur)
    return out


def paths(svgtext, rgb, width="1"):
    """Point lists of the stroked lines of a colour and width: each
    subpath (from an M) of their paths."""
    root = ET.fromstring(svgtext)
    out = []
    for e in root.iter(NS + "path"):
        st = e.get("style") or ""
        if "stroke:" + pct(rgb) + ";" not in st or "stroke-width:%s;" % width not in st:
            continue
        for sub in re.split(r"(?=M)", e.get("d")):
            nums = [float(v) for v in re.findall(r"-?[\d.]+(?:e-?\d+)?", sub)]
            if nums:
                out.append(list(zip(nums[0::2], nums[1::2])))
    return out


# re(2.5) (orange): one path per run of positive values, with those points.
want = runs(curves[("re", 2.5)])
got = paths(svg, colours[1]) if svg else []
tap.ok([len(g) for g in got] == [len(w) for w in want],
       "re xi_m=2.5: one line per run of positive values (%d runs)" % len(want),
       "%s vs %s" % ([len(g) for g in got], [len(w) for w in want]))
# The x axis: fit the picture's x of those points against their frequency,
# then read the frequencies of the box's left and right edges (the box is
# the rectangle its curves are clipped to).
if len(got) == len(want) and got:
    fx = np.array([f[k] for w in want for k in w])
    px = np.array([pt[0] for g in got for pt in g])
    a, b = np.polyfit(fx, px, 1)
    clip = next(ET.fromstring(svg).iter(NS + "clipPath")).find(NS + "rect")
    left = float(clip.get("x"))
    right = left + float(clip.get("width"))
    lo, hi = (left - b) / a, (right - b) / a
    resid = np.max(np.abs(a * fx + b - px))
else:
    lo = hi = resid = float("nan")
tap.ok(abs(lo - 50) < 2 and abs(hi - 2000) < 2 and resid < 0.5,
       "x axis from the picture: 50 to 2000 Hz, the data's range (not 1800 Hz)",
       "%.2f..%.2f Hz (fit residual %.3g px)" % (lo, hi, resid))
tap.ok("x range: 50 to 2000 Hz;" in d, "<desc>: x range 50 to 2000 Hz, with its unit", d)
# The points left out of the drawn curves are counted in <desc>.
for (name, xi), y in curves.items():
    npos = int(np.sum(y > 0))
    if npos == 0:
        tap.ok("not drawn (no value for the log axis): %s xi_m=%g;" % (name, xi) in d,
               "<desc>: %s xi_m=%g not drawn" % (name, xi), d)
    else:
        tap.ok("curve: %s xi_m=%g (%d of %d values <= 0 not drawn)" % (name, xi, len(y) - npos, len(y))
               in d, "<desc>: %s xi_m=%g, %d of %d values <= 0 not drawn" % (name, xi, len(y) - npos, len(y)), d)

# From stdin the warning names "-".  A picture of the PNG too.
r = run(["railplot", "-o", p("rec.png")] + args, input=open(p("rec.txt")).read())
tap.ok(r.returncode == 0 and r.stderr.decode() == "railplot: -: curve im (xi_m 0): no positive "
       "values, not drawn on a log axis\n" and png_size(p("rec.png")) == (1000, 650),
       "from stdin: the warning names -", r.stderr.decode())

# Only curves with nothing positive: an error, after the warnings.
r = run(["railplot", "-o", p("none.png"), "-x", "freq_hz", "-y", "im", "--by", "xi_m",
         "--logy", "--xrange", "1600:2000", p("rec.txt")])
err = r.stderr.decode()
tap.ok(r.returncode == 1 and err.count("\n") == 3 and "curve im (xi_m 0)" in err
       and "curve im (xi_m 2.5)" in err and "railplot: %s: no curve has" % p("rec.txt") in err
       and not os.path.exists(p("none.png")),
       "no curve with a positive value (im over 1600-2000 Hz): two warnings, exit 1, no picture",
       err)

# A value alone between gaps is drawn (as a dot), so the curve is in the
# legend and nothing is said: y = (-1)^k, positive at every other point.
with open(p("alt.txt"), "w") as fh:
    fh.write(block("t", "alt", ["x", "y"], ["Hz", "m"],
                   [(k, (-1.0) ** k) for k in range(1, 21)]))
r = run(["railplot", "-o", p("alt.svg"), "-x", "x", "-y", "y", "--logy", p("alt.txt")])
alt = open(p("alt.svg")).read() if r.returncode == 0 else ""
dots = ET.fromstring(alt).iter(NS + "circle") if alt else []
ndots = sum(1 for g in dots if "fill:" + pct(colours[0]) in (g.get("style") or ""))
tap.ok(r.returncode == 0 and r.stderr == b"" and ndots == 10,
       "alternating signs: the 10 positive points drawn as dots, no warning",
       "%d dots %s" % (ndots, r.stderr.decode()))

# --log (x) likewise: a curve whose x are all <= 0.
with open(p("negx.txt"), "w") as fh:
    fh.write(block("t", "a", ["x", "y"], ["Hz", "m"], [(k, k) for k in range(1, 11)])
             + block("t", "b", ["x", "y"], ["Hz", "m"], [(-k, k) for k in range(1, 11)]))
r = run(["railplot", "-o", p("negx.svg"), "-x", "x", "-y", "y", "--log", p("negx.txt")])
err = r.stderr.decode()
d = desc_of(p("negx.svg")) if r.returncode == 0 else ""
tap.ok(r.returncode == 0 and err == "railplot: %s: curve y (b): no positive x values, not drawn "
       "on a log x axis\n" % p("negx.txt") and "legend: a y;" in d,
       "--log: a curve with no positive x is warned about and left out of the legend",
       err + d)

# --logy is for x-y pictures; on a PSD picture (in dB) it is a usage error.
r = run(["railplot", "-o", p("l.png"), "--logy", p("one.txt")])
tap.ok(r.returncode == 2 and r.stderr.startswith(b"railplot: --logy needs -x")
       and not os.path.exists(p("l.png")),
       "--logy without -x: usage error 2", r.stderr.decode())
r = run(["railplot", "-o", p("l.png"), "-x", "freq_hz", "-y", "psd", "--logy",
         "--yrange", "0:1", p("one.txt")])
tap.ok(r.returncode == 2 and b"--yrange" in r.stderr,
       "--logy with --yrange 0:1: usage error 2", r.stderr.decode())
r = run(["railplot", "-o", p("l.svg"), "-x", "freq_hz", "-y", "psd", "--logy",
         "--yrange", "1e-3:1", p("one.txt")])
tap.ok(r.returncode == 0 and r.stderr == b"", "--logy --yrange 1e-3:1: drawn",
       r.stderr.decode())
tap.done()
