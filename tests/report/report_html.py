"""railreport -o FILE.html: the page parsed by Python's html.parser
(structure, no script, nothing fetched, every name escaped, the pictures'
contents counted from the SVG) and rendered by Debian's chromium headless
(a screenshot that is not blank, no console message).  The browser checks
are skipped, saying so, only where chromium is not installed."""

import html.parser
import os
import re
import shutil
import struct
import subprocess
import tempfile
import zlib

import h5py
import numpy as np

import campaign
import svgread
from railtest import Tap, program, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_html.", dir=os.environ.get("TMPDIR"))
# One pass-by whose file name holds every character HTML must escape.
ODD = "<i>&amp;\"q'"
passes = campaign.PASSES + [(ODD, "70km/h", [656.0, 520.0]),
                            ("pass06", "50km/h", [656.0])]
store, _ = campaign.make(d, passes)
out = os.path.join(d, "report.html")
run(["railreport", "-o", out, "--title", "Survey <2026> & co", store],
    expect=0)
page = open(out, encoding="utf-8").read()

VOID = {"meta", "br", "img", "link", "input", "hr", "col", "source", "wbr",
        "area", "base", "embed", "param", "track"}
# SVG elements written empty (<line .../>).
SVG_EMPTY = {"line", "rect", "polyline", "polygon", "path", "circle"}


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.errors, self.tags = [], [], []
        self.text = []       # (path of open tags, text)
        self.external = []
        self.doctype = None

    def handle_decl(self, decl):
        self.doctype = decl

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append((tag, a, list(self.stack)))
        for k, v in attrs:
            if k in ("src", "href", "xlink:href", "action", "data") and \
                    not (v or "").startswith("#"):
                self.external.append((tag, k, v))
            if k == "style" and "url(" in (v or ""):
                self.external.append((tag, k, v))
        if tag not in VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append("</%s> closes %s" % (tag, self.stack[-1:]))
            return
        self.stack.pop()

    def handle_data(self, data):
        if data.strip():
            self.text.append((list(self.stack), data))


pp = Page()
pp.feed(page)
pp.close()
t.ok(pp.doctype == "DOCTYPE html" and not pp.errors and not pp.stack,
     "well-formed: <!DOCTYPE html>, every element closed in order",
     pp.errors[:5] + pp.stack)
names = [tg for tg, _, _ in pp.tags]
t.ok(names.count("html") == names.count("head") == names.count("body") == 1
     and "script" not in names and "link" not in names and
     "img" not in names and "iframe" not in names and not pp.external and
     "@import" not in page and
     page.count("url(") == page.count('clip-path="url(#'),
     "self-contained: no script, no link, no image, nothing fetched (a "
     "url() only as a picture's clip path, a fragment of the page)",
     pp.external[:5])
titles = [x for p, x in pp.text if p[-1:] == ["title"] and "svg" not in p]
t.ok(titles == ["Survey <2026> & co"] and
     [x for p, x in pp.text if p[-2:] == ["h1", "bdi"]] ==
     ["Survey <2026> & co"],
     "the title, escaped, in <title> and <h1>", titles)

# The records as the store names them, through railstore ls.
ls = run(["railstore", "ls", store], expect=0).stdout.decode().splitlines()
stored = [x.split("\t")[0] for x in ls]
odd = [r for r in stored if "amp" in r]
# Each name in a <bdi> of its own (report_bidi.py).
h3 = [x for p, x in pp.text if p[-2:] == ["h3", "bdi"] and "section" in p]
t.ok(len(odd) == 1 and odd[0] in h3 and len(h3) == len(passes),
     "one section per record, the odd name read back whole", (h3, odd))
t.ok(not any(tg == "i" for tg, _, _ in pp.tags) and ODD in page.replace(
    "&lt;", "<").replace("&gt;", ">").replace("&quot;", '"').replace(
    "&#39;", "'").replace("&amp;", "&") and "<i>&amp;" not in page,
     "the name with < > & \" ' is escaped everywhere (no <i> element)")

# Tables: the summary (a row per prediction), recurring unexplained, a
# table per record with a row per peak.
def rows(cls):
    out, cur = [], None
    for tg, a, st in pp.tags:
        if tg == "table":
            cur = a.get("class")
        if tg == "tr" and cur == cls and "tbody" in st:
            out.append(a)
    return out


ex = run(["railstore", "export", "--format", "csv", store, "matches"],
         expect=0).stdout.decode().splitlines()
npk = len(ex) - 1
t.ok(len(rows("peaks")) == npk, "a table row per peak of every record (%d)"
     % npk, len(rows("peaks")))
t.ok(len(rows("predictions")) == 5 and len(rows("unexplained")) == 1,
     "summary: 5 predictions, 1 recurring unexplained peak",
     (len(rows("predictions")), len(rows("unexplained"))))


# The pictures, one <svg> each: campaign pictures under "Campaign", a PSD
# per record, counted from their elements.
def svgs():
    out, cur = [], None
    for tg, a, st in pp.tags:
        if tg == "svg":
            cur = {"label": a.get("aria-label"), "els": [], "in": st}
            out.append(cur)
        elif cur is not None and "svg" in st:
            cur["els"].append((tg, a))
    return out


pics = svgs()
labels = [p["label"] for p in pics]
# The titles railplot gives them (the report's pictures are railplot's).
t.ok(labels[:3] == ["%d records" % len(passes),
                    "Peak frequency against speed",
                    "%d records by speed, PSD in dB" % len(passes)] and
     len(pics) == 3 + len(passes),
     "3 campaign pictures (median PSD with band, peaks against speed, "
     "waterfall), then one per record", labels)


# Each picture read back from its SVG (svgread.py: the engine's
# elements, found by the report's colours).
sv = svgread.pictures(page)
med = sv[0]
t.ok(len(med.curves(svgread.MEDIAN)) == 1 and
     len(med.fills(svgread.CONF)) >= 1 and
     not any(med.curves(c) for c in svgread.CURVES[1:]) and
     any(x.startswith("median of %d records" % len(passes))
         for x in med.legend),
     "more than a handful of records: the median and its band, no curve "
     "per record")
top, bot = med.box[1], med.box[1] + med.box[3]
legy = [x["y"] for x in med.texts if x["legend"]]
t.ok(len(legy) > 0 and all(top <= y <= bot + 4 for y in legy),
     "the legend's entries all lie within the height of the box (%d)" %
     len(legy), (top, bot, legy))
# The median and the 10-90 % band against numpy.percentile of the records'
# PSDs in dB (h5py), the SVG's points mapped back through its tick labels.
xt, yt = med.xticks(), med.yticks()
ax = np.polyfit([p for p, _ in xt], [v for _, v in xt], 1)
ay = np.polyfit([p for p, _ in yt], [v for _, v in yt], 1)
with h5py.File(store, "r") as f:
    recs = [r for r in stored]
    P = np.array([10 * np.log10(f["records/" + r + "/psd"]["psd"][()])
                  for r in recs])
    F = f["records/" + recs[0] + "/psd"]["freq_hz"][()]
want = {"median": np.percentile(P, 50, axis=0)}
q10, q90 = np.percentile(P, 10, axis=0), np.percentile(P, 90, axis=0)
err, npts = 0.0, 0
for c in med.curves(svgread.MEDIAN):
    for sub in c["pts"]:
        for px, py in sub:
            j = int(np.argmin(abs(F - np.polyval(ax, px))))
            err = max(err, abs(np.polyval(ay, py) - want["median"][j]))
            npts += 1
nb = 0
for band in med.fills(svgread.CONF):
    for bp in band["pts"]:
        half = len(bp) // 2
        nb += len(bp)
        for i, (px, py) in enumerate(bp):
            j = int(np.argmin(abs(F - np.polyval(ax, px))))
            ref = q90[j] if i < half else q10[j]
            err = max(err, abs(np.polyval(ay, py) - ref))
# dB per pixel: the points and the tick labels are written to 0.01 px, each
# off by up to 0.005 px (the y range, from the data, need not end on a
# tick); the tolerance is that of a tenth of a pixel, as before.
dbpx = abs(ay[0])
t.ok(npts > 100 and nb > 100 and err <= 0.1 * dbpx + 1e-6,
     "median and 10-90 %% band = numpy.percentile of the records' dB "
     "(%d + %d points, worst %.3f dB, %.3f dB a pixel)" % (npts, nb, err,
                                                          dbpx))
# Many pictures in one page: each id once, and each picture refers only
# to its own (a clip path of another picture would cut this one).
ids = re.findall(r' id="([^"]*)"', page)
refs_ok = all(set(re.findall(r'url\(#([^)]*)\)', x)) <=
              set(re.findall(r' id="([^"]*)"', x))
              for x in re.findall(r"<svg\b.*?</svg>", page, re.S))
t.ok(len(ids) == len(set(ids)) and len(ids) >= len(sv) and refs_ok,
     "every id of the page once (%d), each picture's references its own" %
     len(ids), sorted(i for i in ids if ids.count(i) > 1)[:5])
sp = sv[1]
nun = sum(1 for x in ex[1:] if x.split(",")[2] == "nan")


def shape(p):
    """A marker's shape from its path: arcs a circle, four corners a
    diamond, two strokes a cross, three corners a triangle."""
    d = p["d"]
    if p.get("shape") == "circle" or " A " in d:
        return "circle"
    if d.count("M") == 2:
        return "cross"
    return {4: "diamond", 3: "triangle"}.get(len(p["pts"][0]), "?")


dots = [shape(p) for p in sp.marks(svgread.PEAK)]
dia = [shape(p) for p in sp.marks(svgread.UNEXP)]
t.ok(dots == ["circle"] * (npk - nun) and dia == ["diamond"] * nun and
     not sp.marks(svgread.WL),
     "speed picture: a dot per explained peak, a diamond per unexplained "
     "(%d and %d)" % (npk - nun, nun), (dots, dia))
t.ok(len(sp.curves(svgread.PRED)) == 2 and
     len(sp.curves(svgread.FAINT)) == 3,
     "speed picture: the 2 predictions seen and the 3 not seen as lines "
     "over the speeds", (len(sp.curves(svgread.PRED)),
                         len(sp.curves(svgread.FAINT))))
wf = sv[2]
bx, by, bw, bh = wf.box
cells = [(r["y"], r["x"], r["width"], r["fill"]) for r in wf.rects
         if bx - 0.5 <= r["x"] < bx + bw and by - 0.5 <= r["y"] < by + bh
         and not r["legend"] and r["fill"] is not None]
rowsy = sorted(set(round(c[0], 1) for c in cells))
ok, why = len(rowsy) == len(passes), []
for y in rowsy:
    r = sorted(c for c in cells if round(c[0], 1) == y)
    # Across the box to within one cell, the cells side by side (each
    # ending where the next begins, to the hundredth of a px written),
    # none narrower than 2.2 px.
    span = r[-1][1] + r[-1][2] - r[0][1]
    ok &= abs(r[0][1] - bx) < 0.05 and abs(span - bw) < 4 and \
        all(abs(a[1] + a[2] - b[1]) < 0.015 for a, b in zip(r, r[1:]))
    ok &= all(c[2] >= 2.2 for c in r)
    why.append((y, len(r), span))
t.ok(ok, "waterfall: each record a row across the box in cells of about "
     "3 px (%d rects)" % len(cells), why[:3])
# A record's PSD: markers per peak, a line per prediction, each label once.
ok, why = True, []
byrec = svgread.records(page)
t.ok(sorted(byrec) == sorted(stored) and
     all(byrec[r].label.startswith(r + ", ") for r in byrec),
     "each record's section has its picture, titled with its name",
     sorted(byrec))
with h5py.File(store, "r") as f:
    for r, p in sorted(byrec.items()):
        g = f["records/" + r]
        nm = len(g["matches/freq_hz"])
        npred = len(g["predictions/freq_hz"])
        nobs = int(g["predictions/observed"][()].sum())
        mk = len(p.marks(svgread.PEAK)) + len(p.marks(svgread.UNEXP)) + \
            len(p.marks(svgread.WL))
        ln = len(p.curves(svgread.PRED)) + len(p.curves(svgread.FAINT))
        lab = p.labels()
        if mk != nm or ln != npred or len(p.curves(svgread.PRED)) != nobs \
                or len(lab) > nobs or len(p.fills(svgread.CONF)) < 1 or \
                len(p.curves(svgread.PSD)) < 1:
            ok = False
            why.append("%s: %d markers for %d peaks, %d lines for %d "
                       "predictions, %d labels" % (r, mk, nm, ln, npred,
                                                   len(lab)))
t.ok(ok, "each record's PSD: curve, confidence band, a marker per peak, a "
     "line per prediction, at most one label per prediction seen",
     "\n".join(why))
# Titles fit: 0.6 em per character at 14 px in a 960 px picture.
tt = [x for st, x in pp.text if "svg" in st and st[-1] == "text"]
t.ok(all(len(x) * 14 * 0.6 <= 960 for x in tt), "every text of the pictures "
     "fits their width")

# A handful of records: each curve, its name in the legend.
few = os.path.join(d, "few.html")
run(["railreport", "-o", few, "-r", "runs/pass0[123]/*", store], expect=0)
first = svgread.pictures(open(few, encoding="utf-8").read())[0]
curves = [len(first.curves(c)) for c in svgread.CURVES]
names3 = ["runs/pass0%d/ch1" % i for i in (1, 2, 3)]
t.ok(first.label == "3 records" and curves == [1, 1, 1, 0, 0, 0, 0, 0] and
     all(n in first.legend for n in names3),
     "a handful (3 records): one curve each, each in the legend",
     (curves, first.legend))


# --- chromium -------------------------------------------------------------
def png_pixels(path):
    """(width, height, rows of bytes) of an 8-bit RGB or RGBA PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w = 8, b"", None
    while pos < len(data):
        n, typ = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if typ == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6)
            bpp = 3 if ctype == 2 else 4
        elif typ == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    out = []
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pr = a if pa <= pb and pa <= pc else b if pb <= pc else c
                line[i] = (line[i] + pr) & 255
        out.append(bytes(line))
        prev = line
    return w, h, bpp, out


def chromium(url_path, shot):
    """Render headless; (console lines, returncode)."""
    prof = tempfile.mkdtemp(prefix="chromium.", dir=d)
    p = subprocess.run(
        [exe, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync",
         "--user-data-dir=" + prof, "--enable-logging=stderr", "--v=0",
         "--hide-scrollbars", "--window-size=1100,1600",
         "--screenshot=" + shot, "file://" + os.path.abspath(url_path)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=240)
    shutil.rmtree(prof, ignore_errors=True)
    console = [x for x in p.stderr.decode(errors="replace").splitlines()
               if ":CONSOLE" in x]
    return console, p.returncode


# The page is checked in a real browser: without chromium this fails
# (railtest.program names the package) rather than skip.
exe = program("chromium")
# The console check can fail: a page that logs is caught.
neg = os.path.join(d, "neg.html")
open(neg, "w").write("<!DOCTYPE html><title>x</title><p>x<script>"
                     "console.error('boom')</script>\n")
console, _ = chromium(neg, os.path.join(d, "neg.png"))
t.ok(any("boom" in x for x in console),
     "chromium: a console message is seen (the check can fail)", console)
shot = os.path.join(d, "report.png")
console, rc = chromium(out, shot)
t.ok(rc == 0 and os.path.exists(shot) and not console,
     "chromium renders the report, no console message", console)
if os.path.exists(shot):
    w, h, bpp, px = png_pixels(shot)
    arr = np.frombuffer(b"".join(px), dtype=np.uint8).reshape(h, w, bpp)
    rgb = arr[:, :, :3].astype(int)
    white = np.all(rgb >= 250, axis=2).mean()
    colours = len(np.unique(rgb.reshape(-1, 3) // 16, axis=0))
    # The pictures' colours on screen: the band's yellow, the curves'
    # blue, the peaks' magenta.
    yellow = np.all(np.abs(rgb - [255, 244, 204]) <= 3, axis=2).mean()
    t.ok(w == 1100 and h == 1600 and 0.3 < white < 0.995 and
         colours > 20 and yellow > 0.005,
         "the screenshot is not blank: %.1f %% white, %d colours, the "
         "band's yellow on %.1f %%" % (100 * white, colours,
                                       100 * yellow))
t.done()
