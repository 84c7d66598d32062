"""railplot: the files it writes are valid PNG/SVG/PDF, and their content is
what was asked (axis labels, one marker per peak, predicted lines); error
paths.  The inputs are rail streams written here by hand, so the expected
peaks and predictions are known independently of the other tools."""

import os
import struct
import subprocess
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

import railtest
from railtest import Tap, block_text, run

tap = Tap()

railtest.plot_suppressions()
tmp = tempfile.mkdtemp(prefix="plot-")
PEAK_FILL = "fill:rgb(80%,0%,40%)"     # RAIL_PLOT_PEAK_RGB, 204 0 102
UNEXP_FILL = "fill:rgb(87.843137%,31.372549%,0%)"  # RAIL_PLOT_UNEXP_RGB


def marks(root, fill):
    return sum(1 for e in root.iter("{http://www.w3.org/2000/svg}path")
               if fill in (e.get("style") or ""))


def p(name):
    return os.path.join(tmp, name)


def block(table, record, meta, cols, units, rows):
    return block_text(table, record, cols, units, rows, meta)


f = np.arange(0, 5000.1, 5.0)
psd = 1e-2 * (1 + 20 * np.exp(-((f - 620) / 15) ** 2) + 8 * np.exp(-((f - 880) / 15) ** 2))
meta = [("source", "runs/run01.wav"), ("channel", "1"), ("fs_hz", "10000"),
        ("speed_mps", "16.666666666666668")]
psd_txt = block("psd", "run01/ch1", meta, ["freq_hz", "psd", "psd_lo", "psd_hi"],
                ["Hz", "m2 s-4 Hz-1"] * 1 + ["m2 s-4 Hz-1"] * 2,
                np.c_[f, psd, 0.8 * psd, 1.25 * psd])
peaks = [(620.0, 10 * np.log10(psd[124])), (880.0, 10 * np.log10(psd[176])),
         (700.0, -17.0)]
peaks_txt = block("peaks", "run01/ch1", meta + [("band_lo_hz", "400"), ("band_hi_hz", "1000")],
                  ["freq_hz", "bin", "psd", "level_db", "prominence_db"],
                  ["Hz", "1", "m2 s-4 Hz-1", "dB", "dB"],
                  [(a, a / 5, 10 ** (b / 10), b, 10) for a, b in peaks])
matches_txt = block("matches", "run01/ch1", meta,
                    ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m"],
                    ["Hz", "Hz", "Hz", "1", "m"],
                    [(620, 618.5, 1.5, 3, 2.5), (880, 884.0, -4, 4, 2.5),
                     (700, float("nan"), float("nan"), float("nan"), float("nan"))])
with open(p("all.txt"), "w") as fh:
    fh.write(psd_txt + peaks_txt + matches_txt)

# PNG: signature, IHDR chunk and the size asked for.
r = run(["railplot", "-o", p("a.png"), "--width", "800", "--height", "500",
         p("all.txt")])
tap.ok(r.returncode == 0 and r.stdout == b"" and r.stderr == b"",
       "PNG written, nothing on stdout nor stderr",
       r.stderr.decode())
data = open(p("a.png"), "rb").read() if os.path.exists(p("a.png")) else b""
tap.ok(data[:8] == b"\x89PNG\r\n\x1a\n", "PNG signature")
tap.ok(data[12:16] == b"IHDR" and struct.unpack(">II", data[16:24]) == (800, 500),
       "PNG IHDR: 800 x 500", data[12:24])

# SVG: parses, carries the labels, one marker per peak, predicted lines.
r = run(["railplot", "-o", p("a.svg"), p("all.txt")])
tap.ok(r.returncode == 0, "SVG written", r.stderr.decode())
svg = open(p("a.svg")).read()
root = ET.fromstring(svg)
ns = "{http://www.w3.org/2000/svg}"
tap.ok(root.tag == ns + "svg", "SVG parses with xml.etree, root <svg>")
title = root.find(ns + "title")
desc = root.find(ns + "desc")
tap.ok(title is not None and "run01/ch1" in title.text and "60 km/h" in title.text,
       "SVG title from the metadata (record, speed)", title.text if title is not None else None)
tap.ok(desc is not None and "Frequency (Hz)" in desc.text and "PSD (dB re 1 m2 s-4 Hz-1)" in desc.text,
       "SVG carries the axis labels", desc.text if desc is not None else None)
nmark = marks(root, PEAK_FILL), marks(root, UNEXP_FILL)
tap.ok(nmark == (2, 1), "one marker per peak (3 filled triangles): the 2 "
       "matched in the peak colour, 700 Hz (no pred_hz) orange",
       "found %d, %d" % nmark)
tap.ok("n=3 2.50 m" in desc.text and "n=4 2.50 m" in desc.text and desc.text.count("predicted:") == 2,
       "two labelled predicted lines (the NaN prediction skipped)", desc.text)
tap.ok("band: 400 to 1000 Hz" in desc.text and "confidence band" in desc.text,
       "band shaded, confidence band drawn")

# Peaks outside --xrange are not drawn.
run(["railplot", "-o", p("b.svg"), "--xrange", "650:1000", p("all.txt")], expect=0)
root = ET.parse(p("b.svg")).getroot()
nmark = marks(root, PEAK_FILL) + marks(root, UNEXP_FILL)
tap.ok(nmark == 2, "--xrange 650:1000 keeps 2 of the 3 markers", "found %d" % nmark)

# Two records: overlaid (markers of both), and as a grid; PDF header.
with open(p("two.txt"), "w") as fh:
    fh.write(psd_txt + peaks_txt + psd_txt.replace("run01/ch1", "run02/ch1")
             + peaks_txt.replace("run01/ch1", "run02/ch1"))
r = run(["railplot", "-o", p("two.svg"), "--log", p("two.txt")])
root = ET.parse(p("two.svg")).getroot()
nmark = sum(1 for e in root.iter(ns + "path") if PEAK_FILL in (e.get("style") or ""))
d = root.find(ns + "desc").text
tap.ok(r.returncode == 0 and nmark == 6 and "record: run01/ch1" in d and "record: run02/ch1" in d,
       "two records overlaid: 6 markers, both named", "%d %s" % (nmark, d[:300]))
r = run(["railplot", "-o", p("two.pdf"), "--grid", p("two.txt")])
tap.ok(r.returncode == 0 and open(p("two.pdf"), "rb").read(5) == b"%PDF-",
       "grid as PDF: %PDF- header", r.stderr.decode())
r = run(["railplot", "-o", p("stdin.png")], input=psd_txt)
tap.ok(r.returncode == 0 and os.path.getsize(p("stdin.png")) > 1000, "PSD from stdin")

# x-y plot of a long-format table with --by.
xs = np.arange(0, 100.0, 1.0)
rows = [(x, w, np.sin(x / 10 + w), np.cos(x / 10 * w)) for w in (1, 2, 3) for x in xs]
with open(p("long.txt"), "w") as fh:
    fh.write(block("forces", "model", [], ["freq_hz", "wheel", "re", "im"],
                   ["Hz", "1", "m N-1", "m N-1"], rows))
r = run(["railplot", "-o", p("xy.svg"), "-x", "freq_hz", "-y", "re", "--by", "wheel",
         p("long.txt")])
d = ET.parse(p("xy.svg")).getroot().find(ns + "desc").text if r.returncode == 0 else ""
tap.ok(r.returncode == 0 and d.count("curve:") == 3 and "x: freq_hz (Hz)" in d
       and "y: re (m N\u207b\u00b9)" in d, "x-y plot, --by wheel: 3 curves, labels with units",
       r.stderr.decode() + d)
r = run(["railplot", "-o", p("xy2.png"), "-x", "freq_hz", "-y", "re,im", p("long.txt")])
tap.ok(r.returncode == 0, "x-y plot of two columns")
r = run(["railplot", "-o", p("xy3.png"), "-x", "freq_hz", "-y", "nope", p("long.txt")])
tap.ok(r.returncode == 1 and b"nope" in r.stderr, "x-y with a missing column: exit 1",
       r.stderr.decode())

# Error paths.
r = run(["railplot", "-o", p("a.gif"), p("all.txt")])
tap.ok(r.returncode == 2 and r.stderr.startswith(b"railplot: "),
       "unknown extension: usage error 2", r.stderr.decode())
r = run(["railplot", p("all.txt")])
tap.ok(r.returncode == 2, "no -o: usage error 2")
r = run(["railplot", "-o", os.path.join(tmp, "no", "such", "dir.png"), p("all.txt")])
tap.ok(r.returncode == 1 and b"dir.png" in r.stderr and r.stderr.startswith(b"railplot: "),
       "unwritable output: exit 1, message names it", r.stderr.decode())
open(p("empty.txt"), "w").close()
r = run(["railplot", "-o", p("e.png"), p("empty.txt")])
tap.ok(r.returncode == 1 and b"no tables" in r.stderr, "empty input: exit 1",
       r.stderr.decode())
r = run(["railplot", "-o", p("e.png")], input="")
tap.ok(r.returncode == 1, "empty stdin: exit 1")
with open(p("bad.txt"), "w") as fh:
    fh.write("# rail-stream 1\n# table: psd\n# record: x\n# columns: freq_hz\tpsd\n1\tx\n")
r = run(["railplot", "-o", p("e.png"), p("bad.txt")])
tap.ok(r.returncode == 1 and b"line 5" in r.stderr, "malformed stream: exit 1, line number",
       r.stderr.decode())
r = run(["railplot", "-o", p("e.png"), p("long.txt")])
tap.ok(r.returncode == 1 and b"psd" in r.stderr, "no psd table without -x: exit 1",
       r.stderr.decode())
r = run(["railplot", "-o", p("e.png"), p("missing.txt"), p("all.txt")])
tap.ok(r.returncode == 1 and b"missing.txt" in r.stderr and os.path.getsize(p("e.png")) > 1000,
       "a missing input: said, the others still drawn, exit 1", r.stderr.decode())
r = run(["railplot", "--help"])
tap.ok(r.returncode == 0 and r.stdout.startswith(b"usage: railplot"), "--help on stdout")
# From a store: railsynth -> railwelch -o store; all records, or named ones.
run(["railsynth", "--resonance", "650:30:2", "--noise", "0.2", "--full-scale", "50",
     "-d", "5s", p("r1.wav")], expect=0)
run(["railwelch", "-o", p("s.h5"), p("r1.wav")], expect=0)
r = run(["railplot", "-o", p("store.svg"), p("s.h5")])
root = ET.parse(p("store.svg")).getroot() if r.returncode == 0 else None
tap.ok(r.returncode == 0 and "r1/ch1" in root.find(ns + "title").text,
       "from a store: the record drawn, titled", r.stderr.decode())
r = run(["railplot", "-o", p("store2.png"), p("s.h5"), "nosuch/ch1"])
tap.ok(r.returncode == 1 and b"nosuch/ch1" in r.stderr, "a record missing from the store: exit 1",
       r.stderr.decode())

# A whole store holding a record without psd (railmatch --summary stores
# "campaign" with only a summary table): every psd record drawn, the other
# passed over; named explicitly, it is an error given once, the store named
# once.
w = run(["railwelch", "--meta", "speed=60km/h", "-o", p("s2.h5"), p("r1.wav")], expect=0)
pk = run(["railpeaks"], input=w.stdout, expect=0)
run(["railmatch", "--summary"], input=pk.stdout, expect=0)
r = run(["railplot", "-o", p("whole.svg"), p("s2.h5")])
root = ET.parse(p("whole.svg")).getroot() if r.returncode == 0 else None
tap.ok(r.returncode == 0 and r.stderr == b"" and "r1/ch1" in root.find(ns + "title").text,
       "whole store with a campaign record: exit 0, silent, the psd record drawn",
       r.stderr.decode())
r = run(["railplot", "-o", p("camp.png"), p("s2.h5"), "campaign"])
tap.ok(r.returncode == 1 and r.stderr.decode() == "railplot: %s: campaign: no psd table\n" % p("s2.h5"),
       "named record without psd: exit 1, 'railplot: STORE: campaign: no psd table'",
       r.stderr.decode())
r = run(["railplot", "-o", p("camp.png"), p("s2.h5"), "nosuch/ch1"])
tap.ok(r.returncode == 1 and r.stderr.decode().count(p("s2.h5")) == 1
       and r.stderr.decode().count("\n") == 1,
       "missing record: one message, the store named once", r.stderr.decode())

# No partial picture after a failure, no temporary file left, and an
# existing file of that name untouched.
tap.ok(not os.path.exists(p("camp.png")), "failed runs left no picture")
with open(p("keep.png"), "w") as fh:
    fh.write("keep")
r = run(["railplot", "-o", p("keep.png"), "-x", "freq_hz", "-y", "nope", p("long.txt")])
tap.ok(r.returncode == 1 and open(p("keep.png")).read() == "keep",
       "a failed run leaves an existing file as it was")
# A write that fails after the picture is drawn (a file-size limit of 4 KiB,
# SIGXFSZ ignored so that write(2) says EFBIG, as a full disk would fail it):
# cairo's PNG stream fails, one message, no picture, no temporary file.
def small_files():
    import resource
    import signal
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))


for ext in ("png", "svg", "pdf"):
    pr = subprocess.run([railtest.tool("railplot"), "-o", p("drv." + ext), p("all.txt")],
                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=small_files)
    err = pr.stderr.decode()
    tap.ok(pr.returncode == 1 and pr.stdout == b"" and err.count("\n") == 1
           and err.startswith("railplot: %s: " % p("drv." + ext)),
           "%s write failing (EFBIG): exit 1, one railplot message, nothing on stdout" % ext,
           err + pr.stdout.decode(errors="replace")[:300])
    tap.ok(not os.path.exists(p("drv." + ext)), "%s write failure: no picture left" % ext)
left = [n for n in os.listdir(tmp) if n.startswith(".")]
tap.ok(left == [], "no temporary files left next to the pictures", left)

# The default x range: the peaks' band widened (0 to 1.5 x 1000 Hz) when
# there are peaks, the whole PSD without, --xrange when given.
def desc_of(path):
    return ET.parse(path).getroot().find(ns + "desc").text

tap.ok("x range: 0 to 1500 Hz" in desc_of(p("a.svg")), "with peaks: x range 0-1500 Hz")
tap.ok("x range: 650 to 1000 Hz" in desc_of(p("b.svg")), "--xrange 650:1000 kept")
run(["railplot", "-o", p("psdonly.svg")], input=psd_txt, expect=0)
tap.ok("x range: 0 to 5000 Hz" in desc_of(p("psdonly.svg")), "PSD alone: the whole range 0-5000 Hz")

# Labels of close predicted lines never overlap.  Each label is one <text>
# filled with the predicted lines' grey (90 90 90), reading upwards
# (rotated 90 degrees); its box from the font's own advances
# (railtest.text_box).
PRED_FILL = "fill:rgb(35.294118%,35.294118%,35.294118%)"


def label_boxes(path):
    boxes = []
    for t in railtest.svg_texts(path):
        if PRED_FILL not in t["style"]:
            continue
        x0, x1, y0, y1 = railtest.text_box(t)
        boxes.append((x0, x1, y0, y1, 1 if t["rot"] == 90 else 0))
    return boxes


def overlaps(b):
    return [(i, j) for i in range(len(b)) for j in range(i)
            if b[i][0] < b[j][1] and b[j][0] < b[i][1] and b[i][2] < b[j][3] and b[j][2] < b[i][3]]


def crowd(preds, name):
    rows = [(f0, f0 + 0.3, 0.3, n, L) for f0, n, L in preds]
    pk = block("peaks", "run01/ch1", meta + [("band_lo_hz", "400"), ("band_hi_hz", "1000")],
               ["freq_hz", "bin", "psd", "level_db", "prominence_db"],
               ["Hz", "1", "m2 s-4 Hz-1", "dB", "dB"],
               [(f0, f0 / 5, 1e-2, -20.0, 10) for f0, _, _ in preds])
    mt = block("matches", "run01/ch1", meta,
               ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m"],
               ["Hz", "Hz", "Hz", "1", "m"], rows)
    with open(p(name + ".txt"), "w") as fh:
        fh.write(psd_txt + pk + mt)
    r = run(["railplot", "-o", p(name + ".svg"), "--xrange", "0:5000", p(name + ".txt")])
    return r, desc_of(p(name + ".svg")) if r.returncode == 0 else ""


r, d = crowd([(597.9, 4, 3.55), (656.0, 3, 2.5), (657.0, 5, 3.1)], "close")
b = label_boxes(p("close.svg")) if r.returncode == 0 else []
tap.ok(r.returncode == 0 and d.count("predicted:") == 3 and "no room" not in d and len(b) == 3
       and all(x[4] == 1 for x in b),
       "597.9, 656.0 and 657 Hz on 0-5000 Hz: three labels, each one upright line of text",
       "%s %s" % (b, d))
tap.ok(len(b) == 3 and overlaps(b) == [], "... and no two labels overlap", b)
r, d = crowd([(600.0 + 3 * k, 1 + k, 2.5) for k in range(16)], "crowd")
b = label_boxes(p("crowd.svg")) if r.returncode == 0 else []
nlab = d.count("predicted:") - d.count("no room")
tap.ok(r.returncode == 0 and d.count("predicted:") == 16 and 0 < nlab < 16 and len(b) == nlab,
       "16 lines within 45 Hz: the labels without room left out, said in <desc>",
       "%d drawn, %d boxes" % (nlab, len(b)))
tap.ok(overlaps(b) == [], "... the drawn ones do not overlap", overlaps(b))
tap.done()
