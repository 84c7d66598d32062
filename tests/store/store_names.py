"""Issue 12, finding 16: source names with line breaks, carriage returns,
tabs, '%' and edge spaces.  Such a file is analysed with and without -o,
the whole pipeline stores it, the stream keeps each metadata value on one
line as %XX (rail-stream(5)) and gives it back, the store keeps the real
path in "source" (h5py, an independent reader, sees it), and ls, export
and the tools' messages show the escaped form, one line each."""

import os
import shutil
import subprocess
import tempfile
from urllib.parse import unquote_to_bytes

import h5py

from railtest import Tap, parse_stream, run, tool
from storegen import records

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_names.")
os.chdir(tmp)


def unescape(v):
    """rail-stream(5)'s %XX, decoded by Python's own percent decoder."""
    return unquote_to_bytes(v).decode("utf-8", "surrogateescape")


def raw_meta(text, key):
    """The raw text of every '# key:' line of a stream."""
    pre = "# %s: " % key
    return [ln[len(pre):] for ln in text.split("\n") if ln.startswith(pre)]


def pipeline(store, src, *more):
    """railwelch -o store src | railpeaks | railmatch: statuses, output."""
    w = subprocess.Popen([tool("railwelch"), "-q", "--meta",
                          "speed=60km/h", "-o", store, src] + list(more),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p = subprocess.Popen([tool("railpeaks")], stdin=w.stdout,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    w.stdout.close()
    m = subprocess.Popen([tool("railmatch")], stdin=p.stdout,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    p.stdout.close()
    out, merr = m.communicate()
    perr = p.stderr.read()
    werr = w.stderr.read()
    codes = (w.wait(), p.wait(), m.returncode)
    return codes, out.decode(), (werr + perr + merr).decode()


run(["railsynth", "--full-scale", "10", "--noise", "0.01", "--resonance",
     "800:20:1", "-d", "2s", "base.wav"], expect=0)

# The names: (file name, the record name the store gives it).
names = [
    ("a\nb.wav", "a%0Ab/ch1"),
    ("c\r\td.wav", "c%0D%09d/ch1"),
    ("50%.wav", "50%25/ch1"),
    ("lit%0A.wav", "lit%250A/ch1"),
    (" lead.wav", "%20lead/ch1"),
]
for fn, _ in names:
    shutil.copy("base.wav", fn)

# Without -o: analysed, the stream parses, the value is the real name.
for fn, rec in names:
    p = run(["railwelch", "-q", fn])
    text = p.stdout.decode()
    try:
        bl = parse_stream(text)
    except ValueError as e:
        bl = [str(e)]
    t.ok(p.returncode == 0 and len(bl) == 1 and
         bl[0].meta.get("record") == rec and
         bl[0].meta.get("source") == fn and
         bl[0].meta.get("source_path") == os.path.join(tmp, fn) and len(bl[0].rows) > 100,
         "16: %r analysed without -o: record %s, source read back as the "
         "file's name" % (fn, rec), [p.returncode, p.stderr.decode(),
                                     text[:300]])
    t.ok(raw_meta(text, "source") and
         all("\n" not in v and "\r" not in v and "\t" not in v and
             "%" not in v.replace("%0A", "").replace("%0D", "")
             .replace("%09", "").replace("%25", "").replace("%20", "")
             for v in raw_meta(text, "source")),
         "16: %r: the source line holds no control character and no bare "
         "%%" % fn, raw_meta(text, "source"))

# The pipeline stores all three tables of a\nb.wav.
codes, out, err = pipeline("s.h5", "a\nb.wav")
bl = parse_stream(out)
t.ok(codes == (0, 0, 0) and err == "" and bl and
     all(b.meta["record"] == "a%0Ab/ch1" and b.meta["source"] == "a\nb.wav"
         for b in bl),
     "16: railwelch -o s.h5 $'a\\nb.wav' | railpeaks | railmatch works",
     [codes, err, out[:300]])
with h5py.File("s.h5", "r") as f:
    recs = records(f)
    g = f["records/a%0Ab/ch1"] if "a%0Ab/ch1" in recs else None
    t.ok(g is not None and {"psd", "peaks", "matches"} <= set(g),
         "16: h5py finds record a%0Ab/ch1 with psd, peaks and matches",
         [recs, sorted(g) if g is not None else None])
    t.ok(g is not None and g.attrs.get("source") == "a\nb.wav" and
         g.attrs.get("source_path") == os.path.join(tmp, "a\nb.wav"),
         "16: the store keeps the real name in source and source_path",
         dict(g.attrs) if g is not None else None)

# Every other name, stored and read back by h5py as the real name.
for fn, rec in names[1:]:
    codes, out, err = pipeline("s.h5", fn)
    with h5py.File("s.h5", "r") as f:
        g = f.get("records/" + rec)
        src = g.attrs.get("source") if g is not None else None
        tabs = sorted(g) if g is not None else []
    t.ok(codes == (0, 0, 0) and src == fn and
         {"psd", "peaks", "matches"} <= set(tabs),
         "16: %r stored as %s with its real source" % (fn, rec),
         [codes, err, src, tabs])

# ls: one line per record, four fields, the escaped forms.
p = run(["railstore", "ls", "s.h5"])
lines = p.stdout.decode().split("\n")[:-1]
want = {rec: fn for fn, rec in names}
got = {}
for ln in lines:
    f4 = ln.split("\t")
    if len(f4) == 4:
        got[f4[0]] = f4[1]
t.ok(p.returncode == 0 and len(lines) == len(names) and
     sorted(got) == sorted(want) and
     all(unescape(got[r]) == want[r] for r in want) and
     got["a%0Ab/ch1"] == "a%0Ab.wav",
     "16: railstore ls: one line of four fields per record, the source "
     "escaped", lines)

# export: the stream's source is escaped on its line and reads back.
p = run(["railstore", "export", "s.h5", "a%0Ab/ch1"])
text = p.stdout.decode()
t.ok(p.returncode == 0 and raw_meta(text, "source") and
     all(v == "a%0Ab.wav" for v in raw_meta(text, "source")) and
     all(b.meta["source"] == "a\nb.wav" for b in parse_stream(text)),
     "16: railstore export writes source as a%0Ab.wav",
     [p.returncode, p.stderr.decode(), text[:300]])

# A C reader and writer in the middle keep every value exactly: a value
# that looks like an escape stays literal.
p = subprocess.run("%s -q --meta 'note=%%0A and 50%%' %s | %s" % (
    tool("railwelch"), "lit%0A.wav", tool("railpeaks")), shell=True,
    stdout=subprocess.PIPE, stderr=subprocess.PIPE)
bl = parse_stream(p.stdout.decode())
t.ok(p.returncode == 0 and bl and
     all(b.meta.get("note") == "%0A and 50%" and
         b.meta.get("source") == "lit%0A.wav" for b in bl),
     "16: values that look like escapes pass railpeaks unchanged",
     [p.stderr.decode(), [b.meta for b in bl]])

# A message that names such a file is one line.
p = run(["railwelch", "no\nsuch.wav"])
err = p.stderr.decode()
t.ok(p.returncode == 1 and err.count("\n") == 1 and
     err.startswith("railwelch: no%0Asuch.wav: "),
     "16: a message names the file escaped, on one line", err)

t.done()
