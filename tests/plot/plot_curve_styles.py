"""railplot -x -y --by: every curve its own look and the same look in
every picture.  Ten curves (more than the palette's eight) are told apart
by colour and dash together; on a --logy axis, which leaves out a curve
with no positive value, every other curve keeps the colour and dash it has
on the linear axis.  The looks are read from the legend's swatches in the
SVG (stroke colour and dash of the line before each name)."""
import os
import re
import tempfile

import railtest
from railtest import Tap, block_text, run

railtest.plot_suppressions()
t = Tap()


def looks(path):
    s = open(path, encoding="utf-8").read()
    g = re.search(r'<g class="legend">(.*?)</g>', s, re.S)
    pairs = re.findall(r'<path style="([^"]*)"[^>]*/>\s*<text[^>]*>([^<]*)'
                       r'</text>', g.group(1) if g else "")
    return {name: re.sub(r"stroke-width:[\d.]+;?", "", style)
            for style, name in pairs}


with tempfile.TemporaryDirectory(prefix="plot_curve_styles.") as d:
    # A sweep logged at ten loads: the response at load 3 is a
    # zero-mean deviation (negative here), the rest are amplitudes.
    rows = []
    for load in range(10):
        for k in range(20):
            x = 10.0 + 5 * k
            y = -(1 + k) * 1e-3 if load == 3 else (1 + load) * 1e-3 * x
            rows.append((load, x, y))
    src = os.path.join(d, "sweep.txt")
    open(src, "w").write(block_text(
        "sweep", "rig/ch1", ["load_kn", "freq_hz", "resp"],
        ["kN", "Hz", "m s-2"], rows))
    out = os.path.join(d, "lin.svg")
    base = ["railplot", "-x", "freq_hz", "-y", "resp", "--by", "load_kn"]
    run(base + ["-o", out, src], expect=0)
    lin = looks(out)
    t.ok(len(lin) == 10 and len(set(lin.values())) == 10,
         "ten curves, ten looks (colour and dash)", lin)
    out = os.path.join(d, "log.svg")
    r = run(base + ["-o", out, "--logy", src], expect=0)
    log = looks(out)
    gone = [n for n in lin if n not in log]
    t.ok(gone == ["resp load_kn=3"] and
         all(log[n] == lin[n] for n in log),
         "--logy: the curve without positive values left out, every other "
         "one as on the linear axis", {n: (lin[n], log.get(n)) for n in lin})
t.done()
