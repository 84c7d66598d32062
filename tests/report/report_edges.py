"""railreport at its edges: a matches table of nan (the pictures' axes
must end), the lines of a record's PSD marked seen from its own
predictions table whatever its row order, and from the matches rows of a
stream older than the predictions tables; record names of many-byte
characters wrapped at 100 code points, never inside a character; long
names in the legends kept apart by their ends; the output written whole or
not at all."""

import os
import re
import stat
import subprocess
import tempfile
import xml.etree.ElementTree as ET

import campaign
import svgread
import railtest
from railtest import Tap, block_text, parse_stream, run

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="report_edges.", dir=os.environ.get("TMPDIR"))


def report_html(inp, out, timeout=20):
    """railreport -o out on stdin; None when it did not end in time."""
    try:
        return run(["railreport", "-o", out], input=inp, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None


# --- A matches table whose frequencies are all nan ---------------------------
COLS = ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m", "eta_r_mag",
        "amplification", "prominence_db", "level_db", "significant",
        "pred_kind"]
nan = float("nan")
meta = [("speed_mps", "16.7"), ("df_hz", "5"), ("tolerance", "5 Hz"),
        ("param_b", "1.25")]
inp = block_text("matches", "r1/ch1", COLS, ["1"] * len(COLS),
                 [[nan] * len(COLS)] * 3, meta)
out = os.path.join(d, "nan.html")
p = report_html(inp, out)
size = os.path.getsize(out) if os.path.exists(out) else 0
t.ok(p is not None and p.returncode in (0, 1) and size < 1 << 20,
     "a matches table of nan: railreport -o x.html ends (exit %s, %d bytes)"
     % (p and p.returncode, size))
if p is not None and p.returncode == 0:
    pg = open(out, encoding="utf-8").read()
    t.ok(pg.rstrip().endswith("</html>") and pg.count("<svg") ==
         pg.count("</svg>"), "the page is whole, every picture closed")
# The same through railplot's scatter (PLplot's axes).
try:
    q = run(["railplot", "-x", "speed_mps", "-y", "freq_hz", "-o",
             os.path.join(d, "nan.svg")], input=inp, timeout=60)
except subprocess.TimeoutExpired:
    q = None
t.ok(q is not None and q.returncode == 1 and b"no finite values" in q.stderr,
     "railplot: a scatter of nan is a data error, not a hang",
     q and q.stderr)

# Peaks without a speed against the speed: say that the speed is missing.
nospeed = block_text("peaks", "r1/ch1", ["freq_hz", "prominence_db"],
                     ["Hz", "dB"], [[656.0, 10.0]], [("df_hz", "5")])
q = run(["railplot", "-x", "speed_mps", "-y", "freq_hz", "-o",
         os.path.join(d, "ns.svg")], input=nospeed)
t.ok(q.returncode == 1 and b"nor a metadata entry speed_mps" in q.stderr and
     b"no speed" in q.stderr,
     "railplot: peaks without a speed: the message says the speed is missing",
     q.stderr)

# --- Which predictions a record's PSD marks as seen --------------------------
wav = os.path.join(d, "a.wav")
run(["railsynth", "-s", "5", "-d", "8s", "--full-scale", "50", "--noise",
     "0.02:pink", "--resonance", "656:80:1.5", "--passage", "1:7", wav],
    expect=0)
psd = run(["railwelch", "-q", "--scale", "50", "--meta", "speed=60km/h",
           wav], expect=0).stdout
m = run(["railmatch"], input=run(["railpeaks", "--prominence", "6"],
                                 input=psd, expect=0).stdout,
        expect=0).stdout.decode()
mb, pb = m.split("# rail-stream 1\n")[1:3]
pb_head, pb_rows = pb.rsplit("# units:", 1)
units, rows = pb_rows.split("\n", 1)
rows = [r for r in rows.split("\n") if r]
truth = parse_stream("# rail-stream 1\n" + pb)[0]
seen_f = sorted(round(f, 1) for f, o in zip(truth.col("freq_hz"),
                                            truth.col("observed")) if o == 1)


def marked(stream_text):
    """The predictions of record a/ch1's picture: the frequencies of those
    seen, and how many there are -- from the picture's words (its <desc>,
    one entry a line) and from its lines drawn, which must agree."""
    out = os.path.join(d, "marks.html")
    run(["railreport", "-o", out], input=stream_text, expect=0)
    pic = svgread.records(open(out, encoding="utf-8").read())["a/ch1"]
    got = [re.match(r"predicted( \(not observed\))?: ([0-9.]+) Hz", x)
           for x in pic.desc.split("; ")]
    got = [m for m in got if m is not None]
    seen = sorted(round(float(m.group(2)), 1) for m in got
                  if m.group(1) is None)
    drawn = len(pic.curves(svgread.PRED)) + len(pic.curves(svgread.FAINT))
    nseen = len(pic.curves(svgread.PRED))
    return seen, len(got) if drawn == len(got) and nseen == len(seen) \
        else -1


# The rows rotated by one: no row keeps its place.
rev = "# rail-stream 1\n" + pb_head + "# units:" + units + "\n" + \
    "\n".join(rows[1:] + rows[:1]) + "\n"
seen, n = marked(psd.decode() + "# rail-stream 1\n" + mb + rev)
t.ok(len(seen_f) == 1 and seen == seen_f and n == len(rows),
     "predictions table in another order: only %s Hz marked seen" % seen_f,
     (seen, n))
# A spacing given twice: its predictions once.
dup = "# rail-stream 1\n" + pb_head + "# units:" + units + "\n" + \
    "\n".join(rows + rows) + "\n"
seen, n = marked(psd.decode() + "# rail-stream 1\n" + mb + dup)
t.ok(seen == seen_f and n == len(rows),
     "a predictions table with every row twice: each line once", (seen, n))
# A stream from before the predictions tables: the prediction_N strings,
# seen where a matches row names the prediction.
seen, n = marked(psd.decode() + "# rail-stream 1\n" + mb)
t.ok(seen == seen_f and n == len(rows),
     "no predictions table: seen from the matches rows (%s Hz), the others "
     "faint" % seen_f, (seen, n))
# railmatch with a spacing given twice writes each prediction once.
m2 = run(["railmatch", "--spacing", "2.5", "--spacing", "2.5"],
         input=run(["railpeaks", "--prominence", "6"], input=psd,
                   expect=0).stdout, expect=0).stdout
pt = [b for b in parse_stream(m2) if b.table == "predictions"][0]
keys = [(k, f, o) for k, f, o in zip(pt.col("kind"), pt.col("freq_hz"),
                                     pt.col("order"))]
t.ok(len(keys) == len(set(keys)) and
     int(pt.meta["n_predictions"]) == len(keys),
     "railmatch --spacing 2.5 --spacing 2.5: each prediction once", keys)

# --- Names of many-byte characters -------------------------------------------
name = "\u00e9t\u00e9-" * 40 + "\u6e2c\u5b9a/ch1"     # 162 code points
inp = block_text("matches", name, COLS, ["1"] * len(COLS),
                 [[656.2, 656.0, 0.2, 3, 2.5, 0.8, 5, 12, -10, 1, 0]], meta)
p = run(["railreport"], input=inp, expect=0)
try:
    text = p.stdout.decode("utf-8")
    valid = True
except UnicodeDecodeError:
    text, valid = p.stdout.decode("utf-8", "replace"), False
lines = text.split("\n")
first = lines.index(name[:100]) if name[:100] in lines else -1
t.ok(valid and all(len(x) <= 100 for x in lines) and first >= 0 and
     lines[first + 1].strip() == name[100:],
     "a name of 162 code points: valid UTF-8, broken after its 100th "
     "character, no line past 100", lines[:3])

# --- Long names in the legends: kept apart by their ends ---------------------
recs = ""
for ch in ("ch2", "ch3"):
    r = "campaign-2026-viaduct-north-track-1-" + "x" * 30 + "/pass10/" + ch
    recs += psd.decode().replace("a/ch1", r)
out = os.path.join(d, "legend.svg")
run(["railplot", "-o", out], input=recs, expect=0)
svg = open(out, encoding="utf-8").read()
leg = re.search(r"legend: ([^;]*);", svg)
ent = leg.group(1).split(", ") if leg else []
t.ok(len(ent) >= 2 and ent[0].endswith("pass10/ch2") and
     ent[1].endswith("pass10/ch3") and ent[0].startswith("campaign-2026"),
     "railplot: two long names differing at their end stay apart in the "
     "legend (their start and their end)", ent)

# A control character in a name: railplot's SVG (its <title> and <desc>)
# is still XML, the character as U+FFFD, as in railreport's pages.
out = os.path.join(d, "ctl.svg")
run(["railplot", "-o", out], input=psd.decode().replace("a/ch1",
                                                        "c\x01t/ch1"),
    expect=0)
try:
    root = ET.parse(out).getroot()
    desc = root.find("{http://www.w3.org/2000/svg}desc").text
except ET.ParseError as e:
    root, desc = None, str(e)
t.ok(root is not None and "c\ufffdt/ch1" in desc,
     "railplot: a name with a control character, the SVG well-formed",
     desc[:200])

# --- The output: whole or not at all, no file left beside it -----------------
od = os.path.join(d, "out")
os.makedirs(od)
inp = block_text("matches", "r/ch1", COLS, ["1"] * len(COLS),
                 [[656.2, 656.0, 0.2, 3, 2.5, 0.8, 5, 12, -10, 1, 0]], meta)
old = os.umask(0o027)
run(["railreport", "-o", os.path.join(od, "r.html")], input=inp, expect=0)
os.umask(old)
mode = stat.S_IMODE(os.stat(os.path.join(od, "r.html")).st_mode)
t.ok(os.listdir(od) == ["r.html"] and mode == 0o640,
     "-o: one file, nothing left beside it, the mode of a new file (%o)"
     % mode, os.listdir(od))
if os.geteuid() == 0:
    # A folder's mode does not stop root: TAP's skip, saying why.
    print("ok %d - -o into a folder it cannot write # SKIP run as root"
          % (t.n + 1))
    t.n += 1
else:
    os.chmod(od, 0o500)
    p = run(["railreport", "-o", os.path.join(od, "s.html")], input=inp)
    os.chmod(od, 0o700)
    t.ok(p.returncode == 1 and p.stderr.startswith(
        b"railreport: " + od.encode()) and os.listdir(od) == ["r.html"],
         "-o into a folder it cannot write: 'railreport: file: message', "
         "exit 1", p.stderr)
t.done()
