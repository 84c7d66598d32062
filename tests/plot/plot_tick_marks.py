"""railplot: no tick mark crosses a label.  The labels of the predicted
lines stand upwards at the foot of the box, where a logarithmic axis
(--log) has its minor ticks: a mark under a label stops short of it (or is
left out).  Marks are read from the SVG's paths (M x y v d, M x y h d),
labels' boxes from their <text> elements with the font's own advances
(railtest.text_box).  A pass measured and analysed as in the field."""
import os
import re
import tempfile

import railtest
from railtest import Tap, run

railtest.plot_suppressions()
t = Tap()


def marks(s):
    out = []
    for x, y, k, dv in re.findall(r"M ([-\d.]+) ([-\d.]+) ([vh]) ([-\d.]+)",
                                  s):
        x, y, dv = float(x), float(y), float(dv)
        if abs(dv) > 8:
            continue        # lines and frames, not marks
        out.append((x, x, min(y, y + dv), max(y, y + dv)) if k == "v" else
                   (min(x, x + dv), max(x, x + dv), y, y))
    return out


with tempfile.TemporaryDirectory(prefix="plot_tick_marks.") as d:
    store = railtest.one_pass_store(d)
    out = os.path.join(d, "m.svg")
    for w, h in ((1000, 650), (800, 500), (600, 400)):
        for log in (["--log"], []):
            run(["railplot", "-o", out, "--width", str(w), "--height", str(h)]
                + log + [store, "pass2/ch1"], expect=0)
            s = open(out, encoding="utf-8").read()
            labels = [x for x in railtest.svg_texts(s) if x["rot"] == 90 and
                      x["text"].startswith("n=")]
            cross = [(x["text"], m) for x in labels for m in marks(s)
                     for b in [railtest.text_box(x)]
                     if m[0] <= b[1] and b[0] <= m[1] and m[2] < b[3] and
                     b[2] < m[3]]
            t.ok(labels and not cross,
                 "%d x %d%s: %d line labels, no tick mark across one" %
                 (w, h, " --log" if log else "", len(labels)), cross)
t.done()
