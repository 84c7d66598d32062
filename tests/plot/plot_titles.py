"""railplot's record titles fit their panel: whole when the panel has room
(a 3-column grid 2400 px wide: 800 px a panel for 44 characters), and
when it has not (900 px: 300 a panel) shortened in the name part only,
the speed and the sampling rate kept whole.  The titles are read from the
SVG's <desc>, their extent from their <text> elements measured with the
font's own advances (railtest.text_box).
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
    return tl, railtest.svg_texts(s)


tl, _ = titles(2400)
t.ok(tl == WANT, "800 px panels: each title whole (%s)" % tl[:1], tl)
tl, gl = titles(900)
tails = [", %d km/h, fs 10000 Hz" % v for v in SPEEDS]
ok = len(tl) == 6 and all(
    x.endswith(tail) and x.startswith("pass") and "..." in x and
    len(x) < len(w) for x, tail, w in zip(tl, tails, WANT))
t.ok(ok, "300 px panels: each title shortened in its name, its speed and "
     "rate whole (%s)" % tl[:1], tl)
# The title row: the texts highest in the picture, 3 titles a row.
top = min(x["y"] for x in gl)
row = [railtest.text_box(x) for x in gl if abs(x["y"] - top) < 1]
cols = [[b for b in row if 300 * k <= (b[0] + b[1]) / 2 < 300 * (k + 1)]
        for k in range(3)]
t.ok(len(row) == 3 and all(len(c) == 1 and c[0][1] <= 300 * (k + 1) and
                           c[0][0] >= 300 * k for k, c in enumerate(cols)),
     "each shortened title within its own panel (%s)" %
     ["%.0f-%.0f" % (c[0][0], c[0][1]) for c in cols if c])

# The waterfall's <title> is the title drawn.
wf = os.path.join(d, "wf.svg")
run(["railplot", "--waterfall", "-o", wf, src], expect=0)
s = open(wf, encoding="utf-8").read()
tt = re.search(r"<title>(.*?)</title>", s).group(1)
drawn = re.search(r"title: (.*?); ", s).group(1)
t.ok(tt == drawn == "6 records by speed, PSD in dB", "the waterfall's "
     "<title> is the title drawn (%r, %r)" % (tt, drawn))

# A --title too long for a 400 px picture: drawn shortened in its middle,
# whole in <title> (what a viewer's tab and a search show).
open(src.replace("six", "one"), "w").write(psd(1, 60))
LONG = ("Line 4 down, km 12.300 to 14.850, night possession 2026-03-14, "
        "grinding train before and after")
for args in ([], [src.replace("six", "one")]):
    out = os.path.join(d, "long.svg")
    run(["railplot", "-o", out, "--width", "400", "--height", "300",
         "--title", LONG] + (args or [src]), expect=0)
    s = open(out, encoding="utf-8").read()
    tt = re.search(r"<title>(.*?)</title>", s).group(1)
    drawn = [x["text"] for x in railtest.svg_texts(s) if "..." in x["text"]
             and x["text"].startswith("Line")]
    t.ok(tt == LONG and len(drawn) >= 1 and drawn[0].startswith("Line 4")
         and drawn[0].endswith("after"),
         "--title, %s: <title> whole, drawn shortened" %
         ("one record" if args else "a median of six"),
         (tt, drawn))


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
xs = [railtest.text_box(x)[1] for x in railtest.svg_texts(s)]
leg = re.search(r"legend: (.*?);", s).group(1)
# The legend's frame: the rectangle of its group.
fr = re.search(r'<g class="legend">\s*<rect x="([-\d.]+)" y="[-\d.]+" '
               r'width="([-\d.]+)"', s)
px = float(fr.group(1)) + float(fr.group(2)) if fr else W + 1
t.ok(xs and max(xs) <= W and px < W - 2 and "..." in leg,
     "a legend of CJK names shortened to stay inside the picture (last "
     "text to %.0f, the frame to %.0f of %.0f px): %s" %
     (max(xs), px, W, leg[:40]))
t.done()
