"""railplot: the files it writes are valid PNG/SVG/PDF, and their content is
what was asked (axis labels, one marker per peak, predicted lines); error
paths.  The inputs are rail streams written here by hand, so the expected
peaks and predictions are known independently of the other tools."""

import os
import struct
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

from railtest import Tap, run

tap = Tap()

# PLplot's fonts and drivers leak inside fontconfig and libltdl; under
# LeakSanitizer those (and only those) are suppressed.
_supp = os.path.join(os.environ.get("RAIL_SRC", "."), "tests", "plot", "lsan.supp")
os.environ["LSAN_OPTIONS"] = ":".join(
    x for x in (os.environ.get("LSAN_OPTIONS"), "suppressions=" + os.path.abspath(_supp)) if x)
tmp = tempfile.mkdtemp(prefix="plot-")
PEAK_FILL = "fill:rgb(80%,0%,40%)"     # RAIL_PLOT_PEAK_RGB, 204 0 102


def p(name):
    return os.path.join(tmp, name)


def block(table, record, meta, cols, units, rows):
    s = "# rail-stream 1\n# table: %s\n# record: %s\n" % (table, record)
    for k, v in meta:
        s += "# %s: %s\n" % (k, v)
    s += "# columns: %s\n# units: %s\n" % ("\t".join(cols), "\t".join(units))
    for r in rows:
        s += "\t".join("%.17g" % v for v in r) + "\n"
    return s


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
tap.ok(r.returncode == 0 and r.stdout == b"", "PNG written, nothing on stdout",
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
nmark = sum(1 for e in root.iter(ns + "path") if PEAK_FILL in (e.get("style") or ""))
tap.ok(nmark == 3, "one marker per peak (3 filled triangles)", "found %d" % nmark)
tap.ok("n=3  2.5 m" in desc.text and "n=4  2.5 m" in desc.text and desc.text.count("predicted:") == 2,
       "two labelled predicted lines (the NaN prediction skipped)", desc.text)
tap.ok("band: 400-1000 Hz" in desc.text and "confidence band" in desc.text,
       "band shaded, confidence band drawn")

# Peaks outside --xrange are not drawn.
run(["railplot", "-o", p("b.svg"), "--xrange", "650:1000", p("all.txt")], expect=0)
root = ET.parse(p("b.svg")).getroot()
nmark = sum(1 for e in root.iter(ns + "path") if PEAK_FILL in (e.get("style") or ""))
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
       and "y: re (m N-1)" in d, "x-y plot, --by wheel: 3 curves, labels with units",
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
tap.done()
