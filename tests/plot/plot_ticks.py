"""railplot's tick labels never touch: at 300, 400 and 500 px the tick
step follows the labels' widths, on every axis (x and y, linear and
logarithmic, the waterfall's colour bar).  The labels are read from the
SVG's <text> elements and measured with the font's own advances
(railtest.text_box, DejaVu Sans): the boxes of neighbouring labels of an
axis must not overlap, and each axis keeps at least two labels."""
import os
import re
import tempfile

import numpy as np

import railtest
from railtest import Tap, block_text, run

railtest.plot_suppressions()
t = Tap()
NUM = re.compile(r"^-?[\d.]+(e[-+]?\d+)?$")


def axes(svg):
    """The tick labels of each axis: x (centred, one baseline), y (ending
    at one x) and the colour bar's (starting at one x)."""
    tx = [x for x in railtest.svg_texts(svg) if NUM.match(x["text"]) and
          x["rot"] == 0]
    groups = {}
    for x in tx:
        key = (x["anchor"], round(x["y"] if x["anchor"] == "middle"
                                  else x["x"], 1))
        groups.setdefault(key, []).append(x)
    return groups


def touching(labels):
    """Pairs of labels of one axis whose boxes overlap."""
    b = [railtest.text_box(x) for x in labels]
    return [(labels[i]["text"], labels[j]["text"])
            for i in range(len(b)) for j in range(i + 1, len(b))
            if b[i][0] < b[j][1] and b[j][0] < b[i][1] and
            b[i][2] < b[j][3] and b[j][2] < b[i][3]]


def check(svg, what, kinds, least):
    """No two labels of an axis touch, and each of kinds has at least
    least labels (a plot box of 130 px at 300 px holds one 6-digit one)."""
    g = axes(open(svg, encoding="utf-8").read())
    bad = {k: touching(v) for k, v in g.items() if touching(v)}
    t.ok(not bad, "%s: no two tick labels of an axis touch" % what, bad)
    have = [k[0] for k, v in g.items() if len(v) >= least]
    t.ok(all(k in have for k in kinds),
         "%s: at least %d labels on each axis" % (what, least),
         {k: [x["text"] for x in v] for k, v in g.items()})


with tempfile.TemporaryDirectory(prefix="plot_ticks.") as d:
    # A pass measured and analysed as in the field: PSD to 1500 Hz (the
    # peaks' band 400-1000 Hz), peaks and predictions, a full legend.
    store = railtest.one_pass_store(d)
    for w in (300, 400, 500):
        for log in ([], ["--log"]):
            out = os.path.join(d, "psd.svg")
            run(["railplot", "-o", out, "--width", str(w), "--height", "300"]
                + log + [store, "pass2/ch1"], expect=0)
            check(out, "PSD %d x 300%s" % (w, " --log" if log else ""),
                  ["middle", "end"], 1 if w < 400 else 2)
    # A short picture: the y labels' heights set the step.
    out = os.path.join(d, "short.svg")
    run(["railplot", "-o", out, "--width", "400", "--height", "150", store,
         "pass2/ch1"], expect=0)
    check(out, "PSD 400 x 150", ["middle", "end"], 2)
    # An x-y picture over five decades of y (--logy) and of a large x.
    f = np.linspace(2000.0, 150000.0, 300)
    src = os.path.join(d, "xy.txt")
    open(src, "w").write(block_text(
        "mobility", "beam/ch1", ["pos_m", "amp"], ["m", "m s-1 N-1"],
        np.column_stack([f, 1e-7 * (1 + (f / 1500.0) ** 2.5)])))
    for w in (300, 400, 500):
        for logy in ([], ["--logy"]):
            out = os.path.join(d, "xy.svg")
            run(["railplot", "-o", out, "--width", str(w), "--height", "300",
                 "-x", "pos_m", "-y", "amp"] + logy + [src], expect=0)
            check(out, "x-y %d x 300%s" % (w, " --logy" if logy else ""),
                  ["middle", "end"], 1 if w < 400 else 2)
    # A waterfall of three records in a short picture: its colour bar.
    lv = os.path.join(d, "lv.txt")
    fr = np.arange(5.0, 2000.0, 5.0)
    open(lv, "w").write("".join(block_text(
        "psd", "lv%d/ch1" % k, ["freq_hz", "psd"], ["Hz", "m2 s-4 Hz-1"],
        np.column_stack([fr, g / (1 + (fr / 300.0) ** 2)]),
        [("speed_mps", str(10 + k))]) for k, g in enumerate((1e-6, 1e-2,
                                                            1e2))))
    for w in (300, 400, 500):
        out = os.path.join(d, "wf.svg")
        run(["railplot", "-o", out, "--width", str(w), "--height", "200",
             "--waterfall", lv], expect=0)
        check(out, "waterfall %d x 200" % w, ["middle", "start"],
              1 if w < 400 else 2)
    run(["railplot", "-o", out, "--width", "400", "--height", "150",
         "--waterfall", lv], expect=0)
    check(out, "waterfall 400 x 150", ["middle", "start"], 1)
t.done()
