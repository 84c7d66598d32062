"""railplot's legend in a small picture (railplot(1)): in a panel narrower
than 600 px (and 250 px high or more) it is set under the plot box, in
columns, its entries whole, so that the box keeps the width; elsewhere,
right of the box, a text too long is shortened in its middle with "..."
as titles are (never "95% ~dence").  A pass measured and analysed as in
the field: its PSD with confidence band, peaks and predicted lines."""
import os
import re
import tempfile

import railtest
from railtest import Tap, run

railtest.plot_suppressions()
t = Tap()
# The entries this picture's things make, whole (railplot(1)).
WHOLE = {"PSD", "95% confidence", "peak, explained", "peak, unexplained",
         "peak, fixed wavelength", "predicted", "predicted, no peak",
         "band 400-1000 Hz"}


def parts(path):
    s = open(path, encoding="utf-8").read()
    W, H = (float(v) for v in re.search(
        r'viewBox="0 0 ([\d.]+) ([\d.]+)"', s).groups())
    box = [float(v) for v in re.search(
        r'stroke-width:1;fill:none">.*?<rect x="([-\d.]+)" y="([-\d.]+)" '
        r'width="([-\d.]+)" height="([-\d.]+)"', s, re.S).groups()]
    g = re.search(r'<g class="legend">\s*<rect x="([-\d.]+)" y="([-\d.]+)" '
                  r'width="([-\d.]+)" height="([-\d.]+)".*?</g>', s, re.S)
    frame = [float(v) for v in g.groups()]
    texts = railtest.svg_texts(g.group(0))
    return W, H, box, frame, texts


with tempfile.TemporaryDirectory(prefix="plot_legend_small.") as d:
    store = railtest.one_pass_store(d)
    out = os.path.join(d, "l.svg")
    for w, h in ((300, 300), (400, 300), (500, 300)):
        run(["railplot", "-o", out, "--width", str(w), "--height", str(h),
             store, "pass2/ch1"], expect=0)
        W, H, box, fr, texts = parts(out)
        names = [x["text"] for x in texts]
        t.ok(len(names) >= 5 and set(names) <= WHOLE and
             {"95% confidence", "band 400-1000 Hz"} <= set(names),
             "%d x %d: every legend entry whole" % (w, h), names)
        t.ok(fr[1] > box[1] + box[3] and fr[0] >= 0 and
             fr[0] + fr[2] <= W and fr[1] + fr[3] <= H and
             box[2] >= 0.6 * W,
             "%d x %d: the legend under the box, inside the picture; the "
             "box %.0f px wide" % (w, h, box[2]), (box, fr, W, H))
        b = [railtest.text_box(x) for x in texts]
        over = [(names[i], names[j]) for i in range(len(b))
                for j in range(i + 1, len(b))
                if b[i][0] < b[j][1] and b[j][0] < b[i][1] and
                b[i][2] < b[j][3] and b[j][2] < b[i][3]]
        inside = all(fr[0] <= x0 and x1 <= fr[0] + fr[2] + 1 and
                     fr[1] <= y0 and y1 <= fr[1] + fr[3] + 1
                     for x0, x1, y0, y1 in b)
        t.ok(not over and inside, "%d x %d: its texts apart, in its frame" %
             (w, h), over)
    # Right of the box (a short picture, or a wide one): what is
    # shortened is shortened with "...".
    for w, h in ((400, 200), (1000, 650)):
        run(["railplot", "-o", out, "--width", str(w), "--height", str(h),
             store, "pass2/ch1"], expect=0)
        W, H, box, fr, texts = parts(out)
        names = [x["text"] for x in texts]
        cut = [n for n in names if n not in WHOLE and
               not re.match(r"^\+\d+ more$", n)]
        t.ok(fr[0] > box[0] + box[2] and fr[0] + fr[2] <= W and
             all("~" not in n for n in names) and
             all("..." in n for n in cut) and (w < 1000 or not cut),
             "%d x %d: the legend right of the box, shortened only with "
             "'...'" % (w, h), names)
t.done()
