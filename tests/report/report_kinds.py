"""railreport and railplot on a campaign whose peaks have every kind of
explanation: an interference (656 Hz, n = 3 of the 2.5 m wheelbase), the
pinned-pinned resonance of the rail between its fasteners (near 1070 Hz)
and a fixed wavelength (f = V / 0.03 m at each speed, as a corrugation
makes), with railfit's fit stored beside the summary.  The report's words
and numbers are checked against the tables the store holds (the
predictions read by h5py, the summary and the fit as railstore exports
them) and against what the recordings were made of."""

import html.parser
import os
import re
import subprocess
import tempfile

import h5py
import numpy as np

import campaign
import svgread
import railtest
from railtest import Tap, parse_stream, run

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="report_kinds.", dir=os.environ.get("TMPDIR"))
LAMBDA = 0.03
SPEEDS = [45, 55, 75, 85]          # km/h: V/lambda 417, 509, 694, 787 Hz
passes = [("pass%02d" % (i + 1), "%dkm/h" % v,
           [656.0, 1070.0, v / 3.6 / LAMBDA]) for i, v in enumerate(SPEEDS)]
store, stream = campaign.make(d, passes, ["--band", "400:1300"])
campaign.summary(d, store)
peaks = run(["railstore", "export", "-a", store, "peaks"], expect=0).stdout
fit = run(["railfit", "--fit", "s", "-o", store], input=peaks, expect=0)
fitb = [b for b in parse_stream(fit.stdout) if b.table == "fit"][0]
summ = parse_stream(run(["railstore", "export", "--format", "stream", store,
                         "summary"], expect=0).stdout)[0]
names = ["runs/%s/ch1" % p[0] for p in passes]

# --- The predictions table: each prediction's own kind ---------------------
with h5py.File(store, "r") as f:
    pk, mk = [], []
    for n in names:
        p = f["records/" + n + "/predictions"]
        m = f["records/" + n + "/matches"]
        pk.append((p["kind"][()], p["freq_hz"][()], p["spacing_m"][()],
                   p["observed"][()]))
        mk.append((m["freq_hz"][()], m["pred_hz"][()], m["pred_kind"][()],
                   m["spacing_m"][()]))
ok = True
for k, fr, sp, ob in pk:
    pp = k == 3
    ok &= pp.sum() == 1 and abs(fr[pp][0] - 1070) < 30 and \
        abs(sp[pp][0] - 0.6) < 1e-12 and ob[pp][0] == 1
    ok &= set(k[~pp]) == {0.0}
t.ok(ok, "stored predictions: one pinned-pinned row (kind 3, d = 0.6 m, "
     "observed) per record, the rest kind 0", [list(x[0]) for x in pk])

# --- Text -------------------------------------------------------------------
text = run(["railreport", store], expect=0).stdout.decode()
lines = text.split("\n")
ok, why = True, []
for n, (fr, ph, kd, sp) in zip(names, mk):
    sec = text.split(n + "\n", 1)[1].split("\n\n", 1)[0]
    for i in np.nonzero(kd == 3)[0]:
        want = "pinned-pinned resonance, d = %.2f m, predicted %.1f Hz" % (
            sp[i], ph[i])
        row = [x for x in sec.split("\n") if x.strip().startswith(
            "%.1f " % fr[i])]
        if not row or not row[0].endswith(want):
            ok = False
            why.append((n, want, row))
    if (kd == 3).sum() != 1:
        ok, _ = False, why.append((n, "no pinned-pinned peak", list(kd)))
t.ok(ok, "text: each record's peak near 1070 Hz explained as the "
     "pinned-pinned resonance, d and the predicted frequency from the store",
     why)

kinds = summ.col("kind")
pp = np.nonzero(kinds == 3)[0]
srow = [x for x in lines if "pinned-pinned 0.60 m" in x]
t.ok(len(pp) == 1 and len(srow) == 1 and
     float(srow[0].split()[0]) == round(summ.col("pred_hz")[pp[0]], 1) and
     re.search(r"\b4 of 4\b", srow[0]) is not None,
     "text summary: the pinned-pinned row, its frequency, seen in 4 of 4",
     srow)

wl = np.nonzero(kinds == 2)[0]
wlines = [x for x in lines if x.startswith("  lambda ")]
got = [float(x.split()[1]) for x in wlines]
t.ok(len(wl) == 1 and "Fixed wavelengths" in text and len(wlines) == 1 and
     abs(got[0] - summ.col("wavelength_mean_m")[wl[0]]) < 1e-4 and
     abs(got[0] - LAMBDA) < 0.03 * LAMBDA,
     "text: one fixed wavelength, %.4f m as the summary says and within "
     "3 %% of the %.2f m the recordings were made with" % (
         got[0] if got else float("nan"), LAMBDA), wlines)
# Kind 2 peaks are not listed among the unexplained fixed frequencies.
un = text.split("Recurring unexplained peaks", 1)[1].split("Fit", 1)[0]
t.ok(all(abs(float(m) - s / 3.6 / LAMBDA) > 10
         for m in re.findall(r"^ +(\d+\.\d) Hz", un, re.M) for s in SPEEDS),
     "text: the fixed-wavelength peaks are not recurring unexplained peaks",
     un)

fl = [x for x in lines if x.startswith("  s = ")]
# (A fit of one line of peaks has no upper bound: railfit(1), Fit.)
vals = [float(v) for v in re.findall(r"[-+]?(?:\d+(?:\.\d*)?(?:e[-+]?\d+)?|inf)", fl[0])] if fl else []
fs, flo, fhi = (float(fitb.meta[k]) for k in ("fit_s", "fit_s_lo",
                                              "fit_s_hi"))
rms = float(fitb.meta["residual_rms_hz"])
head = [x for x in lines if x.startswith("Fit (railfit)")]
t.ok(len(fl) == 1 and len(vals) >= 4 and
     np.allclose(vals[:1] + vals[2:4], [fs / 1e6, flo / 1e6, fhi / 1e6],
                 rtol=5e-4) and fl[0].count("MN/m²") == 2 and
     fitb.meta["fit_s_status"] in fl[0] and head and
     abs(float(re.search(r"rms ([0-9.]+) Hz", head[0]).group(1)) - rms)
     <= 0.005 + 1e-9,
     "text: the fit of s in MN/m², its 95 %% interval and the residual rms "
     "as railfit stored them (s = %.4g, %.4g to %.4g N/m²)" % (fs, flo, fhi),
     (fl, head))

# --- HTML -------------------------------------------------------------------
out = os.path.join(d, "r.html")
run(["railreport", "-o", out, store], expect=0)
page = open(out, encoding="utf-8").read()


class P(html.parser.HTMLParser):
    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.cells, self.row, self.tables = [], [], None, []
        self.svg = None
        self.svgs = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.tables.append((a.get("class"), []))
        if tag == "tr":
            self.row = []
            self.tables[-1][1].append((a.get("class"), self.row))
        if tag == "svg":
            self.svg = {"label": a.get("aria-label"), "els": [],
                        "titles": []}
            self.svgs.append(self.svg)
        elif self.svg is not None:
            self.svg["els"].append((tag, a, list(self.stack)))
        if tag not in ("meta", "line", "rect", "polyline", "polygon",
                       "path", "circle"):
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in ("meta", "line", "rect", "polyline", "polygon",
                       "path", "circle"):
            self.stack.pop()

    def handle_endtag(self, tag):
        if self.stack and self.stack[-1] == tag:
            self.stack.pop()
        if tag == "svg":
            self.svg = None

    def handle_data(self, data):
        if self.stack and self.stack[-1] in ("td", "th") and \
                self.row is not None:
            self.row.append(data)
        if self.svg is not None and self.stack and \
                self.stack[-1] == "title":
            self.svg["titles"].append(data)


h = P()
h.feed(page)
tab = dict((c, rows) for c, rows in h.tables if c)
pred = [r for c, r in tab.get("predictions", []) if c == "kind3"]
t.ok(len(pred) == 1 and pred[0][2] == "pinned-pinned 0.60 m" and
     float(pred[0][0]) == round(summ.col("pred_hz")[pp[0]], 1) and
     pred[0][3] == "4 of 4",
     "HTML summary: one pinned-pinned row, its frequency, 4 of 4", pred)
pk_rows = [r for c, rows in h.tables if c == "peaks" for _, r in rows
           if len(r) == 4 and r[3].startswith("pinned-pinned resonance")]
t.ok(len(pk_rows) == 4 and all("d = 0.60 m" in r[3] for r in pk_rows),
     "HTML: each record's table explains its pinned-pinned peak",
     pk_rows)
wrows = [r for _, r in tab.get("wavelengths", [])][1:]
t.ok(len(wrows) == 1 and abs(float(wrows[0][0]) -
                             summ.col("wavelength_mean_m")[wl[0]]) < 1e-4,
     "HTML: the fixed wavelength in a table of its own", wrows)
# The parameters' rows (under each, its notes: report_fit_notes.py).
frows = [r for c, r in tab.get("fit", []) if c not in ("alt", "assumes")][1:]
t.ok(len(frows) == 1 and frows[0][0] == "s" and
     np.allclose([1e6 * float(x if x != "-" else "inf")
                  for x in frows[0][1:4]], [fs, flo, fhi],
                 rtol=5e-4) and frows[0][4] == "MN/m²" and
     frows[0][5] == fitb.meta["fit_s_status"],
     "HTML: the fit table, s with its interval in MN/m² and status", frows)
sp = [s for s in h.svgs if s["label"] == "Peak frequency against speed"]
# The engine's SVG of that picture (svgread.py): its lines by colour, the
# line's words in the picture's <desc>.
spic = [x for x in svgread.pictures(page)
        if x.label == "Peak frequency against speed"]
wl_lines = spic[0].curves(svgread.WL) if spic else []
wtitles = re.findall(r"fixed wavelength: ([0-9.e+-]+) m", spic[0].desc) \
    if spic else []
t.ok(len(wl_lines) == 1 and len(wtitles) == 1 and
     abs(float(wtitles[0]) - LAMBDA) < 0.03 * LAMBDA,
     "HTML speed picture: one line f = V / lambda of the fixed wavelength",
     (len(wl_lines), wtitles))

# --- railplot: the same lines in the scatter --------------------------------
svg = os.path.join(d, "speed.svg")
run(["railplot", "-x", "speed_mps", "-y", "freq_hz", "-o", svg, store],
    expect=0)
desc = open(svg, encoding="utf-8").read()
m = re.findall(r"fixed wavelength: ([0-9.e+-]+) m;", desc)
t.ok(len(m) == 1 and abs(float(m[0]) - summ.col("wavelength_mean_m")[wl[0]])
     < 1e-5 * LAMBDA and "fixed wavelength" in desc,  # %g: 6 digits
     "railplot speed scatter: the summary's fixed wavelength drawn, in "
     "its legend", m)
t.done()
