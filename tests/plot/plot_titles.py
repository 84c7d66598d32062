"""railplot's record titles fit their panel: whole when the panel has room
(a 3-column grid 2400 px wide: 800 px a panel for 44 characters), and
when it has not (1200 px: 400 a panel) shortened in the name part only,
the speed and the sampling rate kept whole.  The titles are read from the
SVG's <desc>, their extent from the glyphs cairo places (<use x= y=>).
The legend of records named in CJK characters (twice as wide as most
Latin ones) stays inside the picture."""

import os
import re
import tempfile

import railtest
from railtest import Tap, block_text, run

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="plot_titles.", dir=os.environ.get("TMPDIR"))
SPEEDS = [77, 73, 69, 65, 61, 57]


def psd(k, v):
    f = [5.0 * i for i in range(301)]
    p = [1e-2 * (1 + 30 * (abs(x - 656) < 8)) for x in f]
    return block_text("psd", "pass%d/ch1" % k, ["freq_hz", "psd"],
                      ["Hz", "m2 s-4 Hz-1"], list(zip(f, p)),
                      [("source", "/data/pass%d.flac" % k),
                       ("speed_mps", repr(v / 3.6)), ("fs_hz", "10000")])


src = os.path.join(d, "six.stream")
with open(src, "w") as f:
    f.write("".join(psd(k + 1, v) for k, v in enumerate(SPEEDS)))
WANT = ["pass%d/ch1, pass%d.flac, %d km/h, fs 10000 Hz" % (k + 1, k + 1, v)
        for k, v in enumerate(SPEEDS)]


def titles(width):
    out = os.path.join(d, "g%d.svg" % width)
    run(["railplot", "--grid", "--width", str(width), "-o", out, src],
        expect=0)
    s = open(out, encoding="utf-8").read()
    desc = re.search(r"<desc>(.*?)</desc>", s, re.S).group(1)
    tl = re.findall(r"title: (.*?); x: ", desc)
    glyphs = [(float(x), float(y)) for x, y in re.findall(
        r'<use xlink:href="#glyph[^"]*" x="([-\d.]+)" y="([-\d.]+)"', s)]
    return tl, glyphs


tl, _ = titles(2400)
t.ok(tl == WANT, "800 px panels: each title whole (%s)" % tl[:1], tl)
tl, gl = titles(1200)
tails = [", %d km/h, fs 10000 Hz" % v for v in SPEEDS]
ok = len(tl) == 6 and all(
    x.endswith(tail) and x.startswith("pass") and "..." in x and
    len(x) < len(w) for x, tail, w in zip(tl, tails, WANT))
t.ok(ok, "400 px panels: each title shortened in its name, its speed and "
     "rate whole (%s)" % tl[:1], tl)
# The title row: the glyphs highest in the picture, 3 titles a row.
top = min(y for _, y in gl)
row = [x for x, y in gl if abs(y - top) < 1]
cols = [[x for x in row if 400 * k <= x < 400 * (k + 1)] for k in range(3)]
# A glyph's x is where it begins: the last one needs about 10 px more.
t.ok(all(c and max(c) + 10 <= 400 * (k + 1) and min(c) >= 400 * k
         for k, c in enumerate(cols)) and sum(map(len, cols)) == len(row),
     "each shortened title within its own panel (%s)" %
     ["%.0f-%.0f" % (min(c), max(c)) for c in cols if c])

# The waterfall's <title> is the title drawn.
wf = os.path.join(d, "wf.svg")
run(["railplot", "--waterfall", "-o", wf, src], expect=0)
s = open(wf, encoding="utf-8").read()
tt = re.search(r"<title>(.*?)</title>", s).group(1)
drawn = re.search(r"title: (.*?); ", s).group(1)
t.ok(tt == drawn == "6 records by speed, PSD in dB", "the waterfall's "
     "<title> is the title drawn (%r, %r)" % (tt, drawn))


# --- A legend of wide characters ---------------------------------------------
CJK = "鉄道振動測定"
src = os.path.join(d, "cjk.stream")
with open(src, "w", encoding="utf-8") as f:
    for k in range(3):
        f.write(psd(k + 1, 60).replace(
            "pass%d/ch1" % (k + 1), CJK * 6 + "%d/ch1" % (k + 1)))
out = os.path.join(d, "cjk.svg")
run(["railplot", "-o", out, src], expect=0)
s = open(out, encoding="utf-8").read()
W = float(re.search(r'viewBox="0 0 ([\d.]+) ', s).group(1))
xs = [float(x) for x in re.findall(
    r'<use xlink:href="#glyph[^"]*" x="([-\d.]+)"', s)]
leg = re.search(r"legend: (.*?);", s).group(1)
# The legend's frame among the paths (absolute coordinates, x first).
px = [float(n[0]) for dd in re.findall(r'<path[^>]* d="([^"]*)"', s)
      for n in re.findall(r"([-\d.]+)[ ,]([-\d.]+)", dd)]
t.ok(xs and max(xs) + 12 <= W and max(px) < W - 2 and "~" in leg,
     "a legend of CJK names shortened to stay inside the picture (last "
     "glyph at %.0f, the frame to %.0f of %.0f px): %s" %
     (max(xs), max(px), W, leg[:40]))
t.done()
