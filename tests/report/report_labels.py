"""No text of the report's pictures sits on another (issue 25): in the
picture of the peaks against speed a prediction's label at the right end
of its line went under the legend's text ("n=2 2.50 m" at x 750, y 262.8
against the legend's 786, 258 and 276).  Here the lowest prediction of
the metro, n = 3 of the 3.55 m gap between cars (403 Hz), is seen in every
pass-by, so its line and its label end at the bottom of the box, beside
the legend.  Each <text> is measured as a box from its position, anchor,
rotation and font size (0.6 em a character, the glyphs 0.8 em over the
baseline and 0.25 em under it), and no two boxes of a picture meet."""

import html.parser
import os
import re
import tempfile

import campaign
from railtest import Tap, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_labels.", dir=os.environ.get("TMPDIR"))
passes = [("pass%02d" % (i + 1), "%dkm/h" % v, [656.0, 403.3])
          for i, v in enumerate([40, 60, 80, 100])]
store, _ = campaign.make(d, passes)
out = os.path.join(d, "r.html")
run(["railreport", "-o", out, store], expect=0)
page = open(out, encoding="utf-8").read()

# Font sizes of the page's classes (its <style>), 12 px by default.
SIZES = {c: float(px) for c, px in re.findall(
    r"svg \.(\w+)\{[^}]*font-size:([0-9.]+)px", page)}


class Texts(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.pics, self.cur, self.text = [], None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "svg":
            self.cur = {"label": a.get("aria-label"), "texts": []}
            self.pics.append(self.cur)
        elif tag == "text" and self.cur is not None:
            self.text = [a, ""]
            self.cur["texts"].append(self.text)

    def handle_endtag(self, tag):
        if tag == "text":
            self.text = None
        if tag == "svg":
            self.cur = None

    def handle_data(self, data):
        if self.text is not None:
            self.text[1] += data


def box(a, s):
    """(x0, y0, x1, y1) of text s with attributes a, px."""
    size = a.get("font-size")
    size = float(size.rstrip("px")) if size else \
        SIZES.get((a.get("class") or "").split(" ")[0], 12.0)
    x, y = float(a.get("x", 0)), float(a.get("y", 0))
    w = 0.6 * size * len(s)
    anchor = a.get("text-anchor", "start")
    x0 = x - (w if anchor == "end" else w / 2 if anchor == "middle" else 0)
    b = (x0, y - 0.8 * size, x0 + w, y + 0.25 * size)
    m = re.search(r"rotate\(\s*(-?[0-9.]+)", a.get("transform", ""))
    if m and abs(float(m.group(1)) + 90) < 1e-9:
        # Turned a quarter left about (x, y): along the text is up.
        b = (x + (b[1] - y), y - (b[2] - x), x + (b[3] - y), y - (b[0] - x))
    elif m and float(m.group(1)) != 0:
        raise ValueError("rotation %s" % m.group(1))
    return b


def meet(p, q):
    return p[0] < q[2] and q[0] < p[2] and p[1] < q[3] and q[1] < p[3]


tx = Texts()
tx.feed(page)
sp = [p for p in tx.pics if p["label"] == "Peak frequency against speed"]
t.ok(len(sp) == 1, "the picture of the peaks against speed")
labs = [x for _, x in sp[0]["texts"]] if sp else []
t.ok("n=3 3.55 m" in labs,
     "its label of the 403 Hz line seen in every record, drawn", labs)
for p in tx.pics[:3]:
    b = [(box(a, s), s) for a, s in p["texts"]]
    hits = [(s, u, bp, bq) for i, (bp, s) in enumerate(b)
            for bq, u in b[i + 1:] if meet(bp, bq)]
    t.ok(not hits, "%s: no two of its %d texts meet" % (p["label"], len(b)),
         "\n".join("%r %s and %r %s" % (s, tuple(round(v, 1) for v in bp), u,
                                        tuple(round(v, 1) for v in bq))
                   for s, u, bp, bq in hits[:6]))
t.done()
