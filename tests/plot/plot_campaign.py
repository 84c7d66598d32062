"""railplot on a campaign (many records at several speeds, made by
tests/report/campaign.py): the median PSD with its 10-90 % band beyond a
handful of records, the legend never listing more than fits, one label per
prediction, the y range from the data, titles that fit, peak frequency
against speed (-x speed_mps -y freq_hz) and the waterfall (--waterfall,
--order).  The pictures' structure is read from their SVG: the <desc>
railplot writes and the fill colours of the
markers; the reference numbers from the store read by h5py."""

import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.environ.get("RAIL_SRC", "."), "tests",
                                "report"))
import campaign  # noqa: E402
import railtest  # noqa: E402
from railtest import Tap, block_text, parse_stream, read_png, run  # noqa: E402

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="plot_campaign.", dir=os.environ.get("TMPDIR"))
# 12 passes from 40 to 106 km/h: the wheelbase's n=3 in all, the car gap's
# n=4 in every other, an unexplained 520 Hz in every third.
PASSES = [("run%02d" % (i + 1), "%dkm/h" % (40 + 6 * i),
           [656.0] + ([598.0] if i % 2 == 0 else []) +
           ([520.0] if i % 3 == 0 else [])) for i in range(12)]
store, _ = campaign.make(d, PASSES)
NS = "{http://www.w3.org/2000/svg}"
EXPLAINED_FILL = "fill:rgb(80%,0%,40%)"          # RAIL_PLOT_PEAK_RGB
UNEXPLAINED_FILL = "fill:rgb(87.843137%,31.372549%,0%)"  # RAIL_PLOT_UNEXP_RGB


def plot(name, args, expect=0):
    out = os.path.join(d, name)
    p = run(["railplot", "-o", out] + args, expect=expect)
    if p.returncode != 0 or not name.endswith(".svg"):
        return p, "", ""
    svg = open(out, encoding="utf-8").read()
    return p, ET.fromstring(svg).find(NS + "desc").text, svg


def legend(desc):
    m = re.search(r"legend: (.*?); ", desc)
    return [] if m is None else m.group(1).split(", ")


def h5(table):
    with h5py.File(store, "r") as f:
        out = {}
        for r in ("runs/%s/ch1" % p[0] for p in PASSES):
            g = f["records/" + r]
            out[r] = ({k: g[table][k][()] for k in g[table]},
                      dict(g.attrs))
        return out


# --- the median PSD --------------------------------------------------------
p, desc, svg = plot("med.svg", [store])
t.ok("median of 12 records; 10-90% band" in desc and "record: " not in desc
     and "peaks: 0" in desc,
     "12 records: the median PSD and its band, no curve per record", desc)
leg = legend(desc)
t.ok(leg == ["median of 12 records", "10-90 % of records", "predicted",
             "predicted", "no peak", "band 400-1000 Hz"],
     "its legend: median, band, predicted, not observed, the band of "
     "interest; no record names", leg)
labels = re.findall(r"predicted: [\d.]+ Hz (n=\d+ [\d.]+ m);", desc)
t.ok(len(labels) == len(set(labels)) == 2 and
     sorted(labels) == ["n=3 2.50 m", "n=4 3.55 m"],
     "each prediction seen is labelled once (12 records predicted each)",
     labels)
# The y range from the data: numpy's percentiles of every record's PSD in
# dB, over the x range drawn.
psd = h5("psd")
f0 = next(iter(psd.values()))[0]["freq_hz"]
dbm = np.array([10 * np.log10(v[0]["psd"]) for v in psd.values()])
xr = re.search(r"x range: (-?[\d.]+) to (-?[\d.]+) Hz", desc)
inx = (f0 >= float(xr.group(1))) & (f0 <= float(xr.group(2)))
q10 = np.percentile(dbm, 10, axis=0)[inx]
q90 = np.percentile(dbm, 90, axis=0)[inx]
yr = re.search(r"y range: (-?[\d.]+) to (-?[\d.]+) dB", desc)
y0, y1 = float(yr.group(1)), float(yr.group(2))
# Above the data: 1 dB, 8 % of the range for the markers, then up to the
# next 5 dB.
room = 1 + 0.08 * (q90.max() + 1 - y0) + 5
t.ok(y1 >= q90.max() and y1 - q90.max() <= room and y0 <= q10.min() and
     q10.min() - y0 <= 20,
     "y range %g to %g dB: at most %.1f dB above the band's top (%.1f) and "
     "20 dB below its bottom (%.1f)" % (y0, y1, room, q90.max(), q10.min()))

# --- a handful: one curve each, each named --------------------------------
few = ["runs/run01/ch1", "runs/run02/ch1", "runs/run03/ch1"]
p, desc, svg = plot("few.svg", [store] + few)
mt = h5("matches")
npk = sum(len(mt[r][0]["freq_hz"]) for r in few)
nun3 = sum(int(np.isnan(mt[r][0]["pred_hz"]).sum()) for r in few)
t.ok([x for x in legend(desc) if x.startswith("runs/")] == few and
     desc.count("record: ") == 3 and svg.count(EXPLAINED_FILL) ==
     npk - nun3 and svg.count(UNEXPLAINED_FILL) == nun3 and nun3 > 0,
     "3 records: three curves, three names in the legend, a marker per "
     "peak (%d, %d of them unexplained: orange)" % (npk, nun3), desc)

# --- the legend never lists more than fits ---------------------------------
p, desc, svg = plot("many.svg", ["-x", "freq_hz", "-y", "psd_lo", "--logy",
                                 "--height", "200", store])
leg = legend(desc)
t.ok(desc.count("curve: ") == 12 and 0 < len(leg) < 12 and
     re.fullmatch(r"\+\d+ more", leg[-1]) and
     int(leg[-1][1:].split()[0]) + len(leg) - 1 == 12,
     "12 curves in 200 px: the legend lists what fits and '+N more'", leg)
# --- titles fit ------------------------------------------------------------
long = "Viaduct survey " + "with a very long title " * 12
p, desc, svg = plot("title.svg", ["--title", long, "--width", "600", store,
                                  few[0]])
title = re.search(r"title: (.*?); ", desc).group(1)
head_, _, tail_ = title.partition("...")
t.ok("..." in title and long.startswith(head_) and long.endswith(tail_) and
     len(tail_) >= len(head_) > 0 and len(title) < len(long),
     "a title too long for 600 px is shortened with ... in its middle "
     "(its end, the pass and the speed, kept)", title)

# --- peak frequency against speed -------------------------------------------
p, desc, svg = plot("speed.svg", ["-x", "speed_mps", "-y", "freq_hz", store])
nex = sum(int(np.isfinite(v[0]["pred_hz"]).sum()) for v in mt.values())
nun = sum(int(np.isnan(v[0]["pred_hz"]).sum()) for v in mt.values())
t.ok(svg.count(EXPLAINED_FILL) == nex and svg.count(UNEXPLAINED_FILL) == nun
     and "points: %d explained, %d unexplained" % (nex, nun) in desc,
     "a marker per peak: %d explained, %d unexplained (apart, by colour)" %
     (nex, nun), (svg.count(EXPLAINED_FILL), svg.count(UNEXPLAINED_FILL)))
pr = h5("predictions")
# The lines expected: per spacing, the predicted frequencies of all records
# fall in clusters (one interference moves by a fraction of a percent over
# the speeds, two of one spacing lie tens of percent apart); split where a
# gap passes 5 %, and check that the choice is unambiguous (every cluster
# narrower than 1 %).
groups = []
allp = sorted((sp, fr) for v in pr.values()
              for fr, sp in zip(v[0]["freq_hz"], v[0]["spacing_m"]))
for sp in sorted(set(round(x[0], 6) for x in allp)):
    fs = sorted(fr for s_, fr in allp if abs(s_ - sp) < 1e-9)
    cl = [[fs[0]]]
    for a, b in zip(fs, fs[1:]):
        if b > 1.05 * a:
            cl.append([])
        cl[-1].append(b)
    groups += [(c[0], sp) for c in cl]
    t.ok(all(c[-1] <= 1.01 * c[0] for c in cl),
         "the %.2f m predictions fall in clusters narrower than 1 %%" % sp)
t.ok("lines: %d;" % len(groups) in desc and
     desc.count("predicted (not observed)") == len(groups) - 2 and
     sorted(re.findall(r"label: (n=\d+ [\d.]+ m);", desc)) ==
     ["n=3 2.50 m", "n=4 3.55 m"],
     "a line per prediction over the speeds (%d), the two seen labelled "
     "once" % len(groups), desc[-600:])
xs = [float(x) for x in re.findall(r"point: ([\d.]+) ", desc)]
# The speed axis in km/h, as the HTML report's (the column stays speed_mps).
speeds = [3.6 * v[1]["speed_mps"] for v in mt.values()]
t.ok(np.allclose(sorted(set(np.round(xs, 3))),
                 sorted(set(np.round(speeds, 3))), atol=2e-3) and
     "x: Speed (km/h)" in desc and "y: Frequency (Hz)" in desc,
     "points at the records' speed_mps in km/h (metadata as a column), the "
     "axes titled in words as the HTML report's: Speed (km/h), Frequency (Hz)")
# The x range in <desc> with its unit (it was "x range: 200-300", no unit).
sx = re.search(r"x range: (-?[\d.]+) to (-?[\d.]+) km/h;", desc)
t.ok(sx is not None and float(sx.group(1)) <= min(speeds) and
     float(sx.group(2)) >= max(speeds),
     "<desc>: the speed axis's x range in km/h, 'LO to HI km/h', holding "
     "every record's speed", desc[:300])
# Peaks alone (no matches): points, called peaks, no lines.
pk = os.path.join(d, "peaks.txt")
open(pk, "wb").write(run(["railstore", "export", "-a", store, "peaks"],
                         expect=0).stdout)
p, desc, svg = plot("speed-peaks.svg", ["-x", "speed_mps", "-y", "freq_hz",
                                        pk])
t.ok(legend(desc) == ["peak"] and "lines: 0;" in desc and
     svg.count(EXPLAINED_FILL) == nex + nun,
     "peaks without matches: every peak a point, no explanation claimed",
     legend(desc))

# --- the waterfall ------------------------------------------------------------
p, desc, svg = plot("wf.svg", ["--waterfall", store])
rows = re.findall(r"row \d+: (\S+) (\d+) km/h;", desc)
t.ok("waterfall: 12 records ordered by speed_mps" in desc and
     [int(v) for _, v in rows] == sorted(int(v) for _, v in rows) and
     len(rows) >= 6, "waterfall: 12 rows ordered by speed", rows)
p, desc, svg = plot("wft.svg", ["--waterfall", "--order", "start_s", store])
rows = re.findall(r"row \d+: (\S+) ", desc)
ps = h5("psd")
key = sorted(ps, key=lambda r: (float(ps[r][1]["start_s"]), r))
t.ok("ordered by start_s" in desc and rows == key[:len(rows)] and
     len(rows) >= 6,
     "--order start_s: the rows by start_s, then by name", (rows, key))
# The rows' labels and the axis with the key's unit (they were "24.7" and
# "records by start_s"); a speed's in km/h.
lab = re.findall(r"row \d+: (\S+) ([-\d.e+]+) s;", desc)
t.ok(len(lab) == len(rows) and
     all(v == "%.4g" % float(ps[r][1]["start_s"]) for r, v in lab) and
     ">records by start (s)<" in svg,
     "--order start_s: row labels 'VALUE s' (the records' start_s), the "
     "axis 'records by start (s)'", (lab, desc[:400]))
wf = open(os.path.join(d, "wf.svg")).read()
t.ok(">records by speed (km/h)<" in wf, "waterfall by speed: the axis "
     "'records by speed (km/h)'")
# Records of the same speed: by name as railreport orders them (pass2
# before pass10), not by bytes.
one = run(["railstore", "export", store, "runs/run01/ch1", "psd"],
          expect=0).stdout.decode()
three = "".join(one.replace("runs/run01/ch1", n)
                for n in ("pass10/ch1", "pass2/ch1", "pass9/ch1"))
tie = os.path.join(d, "tie.txt")
open(tie, "w").write(three)
p, desc, svg = plot("wf-tie.svg", ["--waterfall", tie])
t.ok(re.findall(r"row \d+: (\S+) ", desc) ==
     ["pass2/ch1", "pass9/ch1", "pass10/ch1"],
     "waterfall: equal speeds by name, digits as numbers", desc)
for args, why in ((["--order", "speed_mps", store], "--order needs"),
                  (["--waterfall", "-x", "a", "-y", "b", store],
                   "--waterfall excludes")):
    p = run(["railplot", "-o", os.path.join(d, "x.svg")] + args)
    t.ok(p.returncode == 2 and why.encode() in p.stderr,
         "railplot %s: usage error" % " ".join(args[:2]), p.stderr)
# Every record a row of its own: three records 20 dB apart make three
# bands of colour down a column of the picture (read back by read_png).
blk = parse_stream(one)[0]
ci = blk.columns.index("psd")
lv = ""
for n, g in (("lv1/ch1", 1.0), ("lv2/ch1", 1e2), ("lv3/ch1", 1e4)):
    rows_ = [list(r) for r in blk.rows]
    for r in rows_:
        r[ci] *= g
    lv += block_text("psd", n, blk.columns, blk.units, rows_,
                     [(k, v) for k, v in blk.meta.items()
                      if k not in ("table", "record", "speed_mps")] +
                     [("speed_mps", str(10 * g ** 0.25))])
lvf = os.path.join(d, "lv.txt")
open(lvf, "w").write(lv)
plot("wf-rows.png", ["--waterfall", lvf])
img = read_png(os.path.join(d, "wf-rows.png"))
# read_png is the tests' own decoder: ImageMagick, an independent one,
# must see the same pixels.
ppm = subprocess.run([railtest.program("convert"), os.path.join(d, "wf-rows.png"),
                      "-depth", "8", "-compress", "none", "ppm:-"],
                     stdout=subprocess.PIPE, check=True).stdout.split()
t.ok(ppm[:4] == [b"P3", b"%d" % img.shape[1], b"%d" % img.shape[0], b"255"]
     and (np.array(ppm[4:], dtype=int).reshape(img.shape[0], img.shape[1], 3)
          == img[:, :, :3]).all(),
     "read_png and ImageMagick's convert decode the waterfall alike", ppm[:4])
px = img[:650, 500, :3].astype(int)
grey = (px.max(axis=1) - px.min(axis=1)) < 16
bands, prev, length = [], None, 0
for c, gr in zip(map(tuple, px), grey):
    if gr:
        c = None
    if c == prev:
        length += 1
        continue
    if prev is not None and length >= 20:
        bands.append(prev)
    prev, length = c, 1
if prev is not None and length >= 20:
    bands.append(prev)
t.ok(len(bands) == 3 and len(set(bands)) == 3,
     "waterfall PNG: three records, three rows of colour", bands)
# An --order key that no record has as a number: said, rows by name.
for key in ("nokey", "source"):
    p = run(["railplot", "-o", os.path.join(d, "wf-nokey.svg"), "--waterfall",
             "--order", key, tie], expect=0)
    t.ok(("--order %s: no record has a number" % key).encode() in p.stderr,
         "--order %s: a warning that it orders nothing" % key, p.stderr)
# A grid of the three records 20 dB apart: each panel its own y range
# (railplot(1)), its top the data's: above each record's highest (plus the
# 1 dB and 8 % for the markers, up to a whole 5 dB), not the loudest's.
p, desc, svg = plot("grid-lv.svg", ["--grid", lvf])
yr = [(float(a), float(b)) for a, b in
      re.findall(r"y range: (-?[\d.]+) to (-?[\d.]+) dB", desc)]
top0 = 10 * np.log10(max(r[ci] for r in blk.rows))
tops = [top0 + 20 * i for i in range(3)]
t.ok(len(yr) == 3 and all(top + 1 <= hi <= top + 1 + 0.08 * (top + 1 - lo) + 5
                          for (lo, hi), top in zip(yr, tops)),
     "--grid: each panel's y range up to its own record's top", (yr, tops))
# PNG at the default size too.
p, _, _ = plot("wf.png", ["--waterfall", store])
png = open(os.path.join(d, "wf.png"), "rb").read()
t.ok(png[:8] == b"\x89PNG\r\n\x1a\n" and
     int.from_bytes(png[16:20], "big") == 1000 and
     int.from_bytes(png[20:24], "big") == 650, "waterfall PNG 1000 x 650")
t.done()
