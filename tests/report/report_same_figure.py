"""The HTML report's pictures are railplot's (issue 25): for the same store
and options, each inline <svg> of railreport -o FILE.html and the SVG that
railplot -o FILE.svg writes are the same figure -- the same elements with
the same attributes and texts, so the same ranges, ticks, labels, legend
markers and units (the speed axis in km/h).  Four pictures: the campaign's
PSD (railplot STORE), the peaks against speed (-x speed_mps -y freq_hz),
the waterfall (--waterfall) and each record's PSD (railplot STORE RECORD).

The store is the demo's (.ci/demo: data/demo's six pass-bys at 45 to 95
km/h, with a corrugation), made by the pipeline as a user runs it."""

import glob
import html
import os
import re
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ET

from campaign import sh_words
from railtest import SRC, Tap, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_same_figure.",
                     dir=os.environ.get("TMPDIR"))
os.makedirs(os.path.join(d, "runs"))
for f in sorted(glob.glob(os.path.join(SRC, "data", "demo", "*.flac"))):
    shutil.copy(f, os.path.join(d, "runs"))
shutil.copy(os.path.join(SRC, "data", "demo", "speeds.csv"), d)
flacs = sorted(os.path.join("runs", os.path.basename(f))
               for f in glob.glob(os.path.join(d, "runs", "*.flac")))
sh = " | ".join([
    sh_words(["railwelch", "-q", "--scale", "250", "--passage",
                 "--meta-file", "speeds.csv", "-o", "survey.h5"] + flacs),
    sh_words(["railpeaks"]), "tee peaks.txt",
    sh_words(["railmatch", "--summary"]), "tee matches.txt"])
subprocess.run(sh, shell=True, cwd=d, stdout=subprocess.DEVNULL, check=True)
run(["railfit", "--fit", "s", "-o", os.path.join(d, "survey.h5"),
     os.path.join(d, "peaks.txt")], expect=0)
store = os.path.join(d, "survey.h5")
out = os.path.join(d, "report.html")
run(["railreport", "-o", out, store], expect=0)
page = open(out, encoding="utf-8").read()

# The size of the report's pictures, as railplot is asked for it
# (railreport(1)).
SIZE = ["--width", "960", "--height", "380"]
SVG = "{http://www.w3.org/2000/svg}"


def canon(root):
    """An SVG as a list of (depth, tag, attributes, text): ids renamed in
    order of appearance (a page holds many pictures, each with ids of its
    own) and the references to them with them; the root's namespace
    declarations and version left out."""
    ids = {}
    for el in root.iter():
        if "id" in el.attrib:
            ids[el.attrib["id"]] = "id%d" % len(ids)

    def ref(v):
        return re.sub(r"#([A-Za-z_][\w.-]*)",
                      lambda m: "#" + ids.get(m.group(1), m.group(1)), v)

    rows = []

    def walk(el, depth):
        a = {}
        for k, v in el.attrib.items():
            if el is root and k in ("version",):
                continue
            a[k] = ids[v] if k == "id" else ref(v)
        rows.append((depth, el.tag.replace(SVG, ""), tuple(sorted(a.items())),
                     (el.text or "").strip()))
        for c in el:
            walk(c, depth + 1)
    walk(root, 0)
    return rows


def texts(rows):
    return [x for _, tag, _, x in rows if tag in ("text", "tspan") and x]


def first_difference(a, b):
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return "element %d:\n  report:   %s\n  railplot: %s" % (i, x, y)
    return "report %d elements, railplot %d" % (len(a), len(b))


def railplot(name, args):
    path = os.path.join(d, name + ".svg")
    run(["railplot", "-o", path] + SIZE + args, expect=0)
    return ET.parse(path).getroot()


def inline(src):
    return ET.fromstring(src)


svgs = re.findall(r"<svg\b.*?</svg>", page, re.S)
# The records' pictures by their sections' headings.
sections = re.findall(r'<section class="record"[^>]*>\s*<h3><bdi>(.*?)'
                      r'</bdi></h3>(.*?)</section>', page, re.S)
t.ok(len(svgs) >= 3 + 6 and len(sections) == 6,
     "the report: 3 campaign pictures and one per record (6)",
     (len(svgs), len(sections)))

same = {}
for i, (what, args) in enumerate([
        ("campaign PSD", [store]),
        ("peaks against speed", ["-x", "speed_mps", "-y", "freq_hz", store]),
        ("waterfall", ["--waterfall", store])]):
    a = canon(inline(svgs[i]))
    b = canon(railplot("campaign%d" % i, args))
    same[what] = (a, b)
    t.ok(a == b, "%s: the report's picture is railplot %s" %
         (what, " ".join(x for x in args if x != store) or "STORE"),
         first_difference(a, b) + "\n  report texts: %s\n  railplot texts: %s"
         % (texts(a)[:12], texts(b)[:12]))

# One convention for the speed axis, read from the texts of each
# picture: km/h, never m/s.
# The picture's words: its <text>, <title> and <desc>.
a, b = same["peaks against speed"]
for who, rows in (("report", a), ("railplot", b)):
    tx = " ".join(x for _, _, _, x in rows if x)
    t.ok("km/h" in tx and "m/s" not in tx,
         "peaks against speed, %s: the speed axis in km/h" % who, tx[:300])

bad = []
for name, body in sections:
    rec = html.unescape(name)
    m = re.search(r"<svg\b.*?</svg>", body, re.S)
    if m is None:
        bad.append("%s: no picture" % rec)
        continue
    a = canon(inline(m.group(0)))
    b = canon(railplot("rec", [store, rec]))
    if a != b:
        bad.append("%s: %s" % (rec, first_difference(a, b)))
t.ok(not bad, "each record's PSD in the report is railplot STORE RECORD's",
     "\n".join(bad[:3]))

# The same of streams: railmatch's output alone (matches, no psd), the
# one picture it makes, the peaks against speed.
out = os.path.join(d, "matches.html")
mt = os.path.join(d, "matches.txt")
run(["railreport", "-o", out, mt], expect=0)
ms = re.findall(r"<svg\b.*?</svg>", open(out, encoding="utf-8").read(), re.S)
a = canon(inline(ms[0])) if len(ms) == 1 else []
b = canon(railplot("matches", ["-x", "speed_mps", "-y", "freq_hz", mt]))
t.ok(len(ms) == 1 and a == b, "a report of railmatch's stream alone: its "
     "one picture is railplot -x speed_mps -y freq_hz of that stream",
     (len(ms), first_difference(a, b)))
t.done()
