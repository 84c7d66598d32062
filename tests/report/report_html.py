"""railreport -o FILE.html: the page parsed by Python's html.parser
(structure, no script, nothing fetched, every name escaped, the pictures'
contents counted from the SVG) and rendered by Debian's chromium headless
(a screenshot that is not blank, no console message).  The browser checks
are skipped, saying so, only where chromium is not installed."""

import html.parser
import os
import shutil
import struct
import subprocess
import tempfile
import zlib

import h5py
import numpy as np

import campaign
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
     "@import" not in page and "url(" not in page,
     "self-contained: no script, no link, no image, nothing fetched",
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
t.ok(labels[:3] == ["Median PSD of %d records, 10-90 %% band" % len(passes),
                    "Peak frequency against speed",
                    "Waterfall: records by speed"] and
     len(pics) == 3 + len(passes),
     "3 campaign pictures (median PSD with band, peaks against speed, "
     "waterfall), then one per record", labels)


def cls(p, tag, c):
    return sum(1 for tg, a in p["els"] if tg == tag and a.get("class") == c)


texts = {}
for p in pics:
    texts[p["label"]] = [x for st, x in pp.text if "svg" in st]
med = pics[0]
t.ok(cls(med, "polyline", "median") >= 1 and cls(med, "polygon", "q") >= 1 and
     cls(med, "polyline", "c0") == 0,
     "more than a handful of records: the median and its band, no curve "
     "per record")


class Svg(html.parser.HTMLParser):
    """Each <svg>: its elements with their attributes, and each <text>
    with its attributes and its text."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.pics, self.cur, self.intext, self.g = [], None, None, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "svg":
            self.cur = {"els": [], "texts": []}
            self.pics.append(self.cur)
        elif self.cur is not None:
            if tag == "g":
                self.g = a.get("class")
            a["_g"] = self.g
            self.cur["els"].append((tag, a))
            if tag == "text":
                self.intext = [a, ""]
                self.cur["texts"].append(self.intext)

    def handle_endtag(self, tag):
        if tag == "svg":
            self.cur = None
        if tag == "text":
            self.intext = None
        if tag == "g":
            self.g = None

    def handle_data(self, data):
        if self.intext is not None:
            self.intext[1] += data


sv = Svg()
sv.feed(page)
m0 = sv.pics[0]
frame = [a for tg, a in m0["els"] if tg == "rect" and a.get("class") ==
         "frame"][0]
top, bot = float(frame["y"]), float(frame["y"]) + float(frame["height"])
legy = [float(a["y"]) for a, _ in m0["texts"] if a.get("_g") == "legend"]
t.ok(len(legy) > 0 and all(top <= y <= bot + 4 for y in legy),
     "the legend's entries all lie within the height of the box (%d)" %
     len(legy), (top, bot, legy))
# The median and the 10-90 % band against numpy.percentile of the records'
# PSDs in dB (h5py), the SVG's points mapped back through its tick labels.
xt = [(float(a["x"]), float(x)) for a, x in m0["texts"]
      if a.get("class") == "tick" and a.get("text-anchor") == "middle"]
yt = [(float(a["y"]) - 4, float(x)) for a, x in m0["texts"]
      if a.get("class") == "tick" and a.get("text-anchor") == "end"]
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
for tg, a in m0["els"]:
    if tg == "polyline" and a.get("class") == "median":
        for q in a["points"].split():
            px, py = map(float, q.split(","))
            j = int(np.argmin(abs(F - np.polyval(ax, px))))
            err = max(err, abs(np.polyval(ay, py) - want["median"][j]))
            npts += 1
bp = [tuple(map(float, q.split(","))) for tg, a in m0["els"]
      if tg == "polygon" and a.get("class") == "q" for q in a["points"].split()]
half = len(bp) // 2
for i, (px, py) in enumerate(bp):
    j = int(np.argmin(abs(F - np.polyval(ax, px))))
    ref = q90[j] if i < half else q10[j]
    err = max(err, abs(np.polyval(ay, py) - ref))
# dB per pixel: the points and the tick labels are written to 0.1 px, each
# off by up to 0.05 px (the y range, from the data, need not end on a tick).
dbpx = abs(ay[0])
t.ok(npts > 100 and len(bp) > 100 and err <= 0.1 * dbpx + 1e-6,
     "median and 10-90 %% band = numpy.percentile of the records' dB "
     "(%d + %d points, worst %.3f dB, %.3f dB a pixel)" % (npts, len(bp), err,
                                                          dbpx))
sp = pics[1]
nun = sum(1 for x in ex[1:] if x.split(",")[2] == "nan")
t.ok(cls(sp, "circle", "peak") == npk - nun and cls(sp, "path", "unexp") ==
     nun, "speed picture: a dot per explained peak, a cross per unexplained "
     "(%d and %d)" % (npk - nun, nun),
     (cls(sp, "circle", "peak"), cls(sp, "path", "unexp")))
t.ok(cls(sp, "polyline", "pred") == 2 and cls(sp, "polyline", "faint") == 3,
     "speed picture: the 2 predictions seen and the 3 not seen as lines "
     "over the speeds")
wf = pics[2]
cells = [(float(a["y"]), float(a["x"]), float(a["width"]), a["fill"])
         for tg, a in wf["els"] if tg == "rect" and "fill" in a]
wfr = [a for tg, a in wf["els"] if tg == "rect" and a.get("class") == "frame"]
# The cells inside the frame (the colour scale's boxes lie right of it).
cells = [c for c in cells if wfr and c[1] < float(wfr[0]["x"]) +
         float(wfr[0]["width"])]
rowsy = sorted(set(round(c[0], 1) for c in cells))
ok, why = len(wfr) >= 1, []  # the box first, then the scale's frame
for y in rowsy[:len(passes)]:
    r = sorted(c for c in cells if round(c[0], 1) == y)
    span = sum(c[2] for c in r) - 0.3 * (len(r) - 1)
    # Across the box to within one cell (3 px; the last may lack data).
    ok &= abs(span - (float(wfr[0]["width"]) + 0.3)) < 4 and \
        all(a[3] != b[3] for a, b in zip(r, r[1:])) and \
        all(abs(a[1] + a[2] - 0.3 - b[1]) < 0.2 for a, b in zip(r, r[1:]))
    why.append((y, len(r), span))
t.ok(ok and len(rowsy) >= len(passes),
     "waterfall: each record a row across the box, one <rect> per run of "
     "one colour (%d rects)" % len(cells), why[:3])
# A record's PSD: markers per peak, a line per prediction, each label once.
ok, why = True, []
with h5py.File(store, "r") as f:
    for p in pics[3:]:
        r = p["label"]
        g = f["records/" + r]
        nm = len(g["matches/freq_hz"])
        npred = len(g["predictions/freq_hz"])
        nobs = int(g["predictions/observed"][()].sum())
        mk = cls(p, "path", "peak") + cls(p, "path", "unexp")
        ln = cls(p, "line", "pred") + cls(p, "line", "faint")
        lab = [a for tg, a in p["els"] if tg == "text" and
               a.get("class") == "plab"]
        if mk != nm or ln != npred or cls(p, "line", "pred") != nobs or \
                len(lab) > nobs or cls(p, "polygon", "conf") < 1 or \
                cls(p, "polyline", "psd") < 1:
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
fp = Page()
fp.feed(open(few, encoding="utf-8").read())
first = []
for tg, a, st in fp.tags:
    if tg == "svg" and first:
        break
    if tg == "svg" or first:
        first.append((tg, a))
curves = [a.get("class") for tg, a in first if tg == "polyline"]
keys = [a.get("class") for tg, a in first if tg == "line" and
        (a.get("class") or "").endswith(" key")]
t.ok(first[0][1].get("aria-label") == "PSD of the 3 records" and
     sorted(curves) == ["c0", "c1", "c2"] and
     sum(k in ("c0 key", "c1 key", "c2 key") for k in keys) == 3,
     "a handful (3 records): one curve each, each in the legend",
     (curves, keys))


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
