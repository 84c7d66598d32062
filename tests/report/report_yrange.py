"""The y range of railreport's PSD pictures comes from the data, by
railplot's rule (the report's pictures are railplot's): its top 8 % of the
data's span above the highest curve value, in whole 5 dB (no room reserved
across the whole box for the prediction labels), and yet no label over a
curve (each stands at the foot of its line, where the curves in its
column leave it room).  Records made in the test: a
floor with two peaks at predicted frequencies, 6 records (the median
picture) and one alone (its PSD)."""

import os
import tempfile

import numpy as np

import svgread
from railtest import Tap, block_text, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_yrange.", dir=os.environ.get("TMPDIR"))
F = np.arange(0, 1500.1, 5.0)
MCOLS = ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m", "eta_r_mag",
         "amplification", "prominence_db", "level_db", "significant",
         "pred_kind"]
nan = float("nan")


def record(name, k):
    """A PSD (floor about -12 dB, peaks at 656 and 966 Hz near +3 dB, a
    low-frequency dip to -26 dB) and its matches."""
    rng = np.random.default_rng(k)
    db = -12 + rng.normal(0, 0.7, F.size)
    for f0 in (656.0, 966.0):
        db += 15 * np.exp(-0.5 * ((F - f0) / 8.0) ** 2)
    db[F < 30] = -26
    p = 10 ** (db / 10)
    meta = [("speed_mps", "%.6f" % (15 + k)), ("confidence", "0.95"),
            ("band_lo_hz", "400"), ("band_hi_hz", "1000"),
            ("param_b", "1.25")]
    psd = block_text("psd", name, ["freq_hz", "psd", "psd_lo", "psd_hi"],
                     ["Hz"] + ["m2 s-4 Hz-1"] * 3,
                     np.column_stack([F, p, p / 1.25, p * 1.25]), meta)
    rows = [[656.0, 656.0, 0, 3, 2.5, 1e-3, 5, 15, 3, 1, 0],
            [966.0, 965.9, 0.1, 4, 2.5, 1e-3, 3, 15, 3, 1, 0]]
    return psd + block_text("matches", name, MCOLS, ["1"] * len(MCOLS),
                            rows, meta), db


def check(pic, dbmax, dbmin, what):
    bx, top, bw, h = pic.box
    yt = pic.yticks()
    ay = np.polyfit([p for p, _ in yt], [v for _, v in yt], 1)
    y1, y0 = np.polyval(ay, top), np.polyval(ay, top + h)
    span = dbmax - dbmin
    # railplot's rule (plot_psd.c psd_yrange), worked here from the data:
    # the top 8 % of the span above the data, up to whole 5 dB; the
    # bottom under the data in whole 10 dB, lower where the labels, which
    # stand at the foot of their lines, need room under the curves of
    # their columns (so the lowest label starts at the box's foot).
    want = 5 * np.ceil((dbmax + 0.08 * span) / 5)
    feet = [a["y"] for a in pic.labels()]
    t.ok(abs(y1 - want) < 0.05 and y0 < dbmin and
         abs(y0 / 10 - round(y0 / 10)) < 0.005 and feet and
         top + h - 2 * pic.labels()[0]["size"] <= max(feet) <= top + h,
         "%s: y range %.1f to %.1f dB, the data %.1f to %.1f dB (8 %% of "
         "the span above, in whole 5 dB; whole 10 dB below, the labels "
         "from the box's foot)" % (what, y0, y1, dbmin, dbmax), feet)
    # The curves' points (curves and bands) against each label's box:
    # text turned to read upwards from its (x, y), 0.6 em a character
    # along y, its glyphs from 0.8 em left of its x to 0.25 em right.
    pts = [q for c in pic.paths if not c["legend"] and c["tip"] is None and
           (c["stroke"] in (svgread.PSD, svgread.MEDIAN) or
            c["fill"] == svgread.CONF) for sub in c["pts"] for q in sub]
    labs = pic.labels()
    hits = []
    for a in labs:
        lx, ly, n = a["x"], a["y"], len(a["text"]) * 0.6 * a["size"]
        hits += [(a["text"], p) for p in pts
                 if lx - 0.8 * a["size"] <= p[0] <= lx + 0.25 * a["size"]
                 and ly - n <= p[1] <= ly]
    t.ok(len(labs) == 2 and all(a["rot"] == -90 for a in labs) and
         not hits, "%s: the %d prediction labels clear of every curve" %
         (what, len(labs)), hits[:5])


inp, dbs = "", []
for k in range(6):
    s, db = record("r%d/ch1" % k, k)
    inp += s
    dbs.append(db)
out = os.path.join(d, "six.html")
run(["railreport", "-o", out], input=inp, expect=0)
sv = svgread.pictures(open(out, encoding="utf-8").read())
P = np.array(dbs)
q10, q90 = np.percentile(P, 10, axis=0), np.percentile(P, 90, axis=0)
check(sv[0], q90.max(), q10.min(), "median of 6 records")
one, db = record("solo/ch1", 9)
out = os.path.join(d, "one.html")
run(["railreport", "-o", out], input=one, expect=0)
sv = svgread.pictures(open(out, encoding="utf-8").read())
rec = svgread.records(open(out, encoding="utf-8").read())["solo/ch1"]
t.ok(sv[0].label.startswith("solo/ch1"), "one record: its campaign "
     "picture titled with its name, %r" % sv[0].label)
check(rec, db.max() + 10 * np.log10(1.25), db.min() - 10 * np.log10(1.25),
      "one record's PSD and its confidence band")
t.done()
