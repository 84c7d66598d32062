"""railstore export --format csv|tsv and spreadsheets (issue 26 item 13):
names and metadata that a spreadsheet would run as formulas (a file
=HYPERLINK(...).wav, --meta operator=+cmd|...) reach no cell as one: no
text cell begins with '=', '+', '-', '@', a tab or a carriage return (the
characters OWASP's "CSV Injection" lists).  Numbers stay numbers, negative
ones too, and read back by pandas bit for bit as h5py reads the store;
removing one leading apostrophe from each text cell that has one gives
the text back exactly."""

import io
import os
import tempfile

import h5py
import numpy as np
import pandas as pd

from railtest import Tap, run

t = Tap()
d = tempfile.mkdtemp(prefix="export_injection.",
                     dir=os.environ.get("TMPDIR"))
os.chdir(d)
HOSTILE = ['=HYPERLINK("http:x";"y")', "@SUM(1+1)", "+1+cmd", "-2+3",
           "'quoted", "\tTab", "\rCR", "plain"]
OPERATOR = "+cmd|' /C calc'!A0"
for i, stem in enumerate(HOSTILE):
    wav = "%s.wav" % stem     # beside the store: its record begins so
    run(["railsynth", "-s", str(i + 1), "-d", "3s", "--full-scale", "50",
         "--resonance", "656:80:1.5", "--noise", "0.02", "--", wav],
        expect=0)
    run(["railwelch", "-q", "--scale", "50", "-o", "s.h5", "--meta",
         "speed=%dkm/h" % (40 + 10 * i), "--meta", "operator=" + OPERATOR,
         "--meta", "offset=%s" % ("-3.5" if i % 2 else "-1e-300"),
         "--meta", "note=" + stem, "--", wav], expect=0)

# The store, read by h5py: record -> (attributes, psd columns).
ref = {}
with h5py.File("s.h5", "r") as f:
    stack = [("", f["records"])]
    while stack:
        pre, g = stack.pop()
        for k in g:
            obj = g[k]
            if "psd" in obj:
                attrs = dict(obj.attrs)
                attrs.update(obj["psd"].attrs)      # the table's own
                ref[pre + k] = ({a: (v.decode() if isinstance(v, bytes)
                                     else v) for a, v in attrs.items()},
                                {c: obj["psd"][c][()] for c in obj["psd"]})
            elif isinstance(obj, h5py.Group):
                stack.append((pre + k + "/", obj))
t.ok(len(ref) == len(HOSTILE), "h5py: one record per file", sorted(ref))

FORMULA = ("=", "+", "-", "@", "\t", "\r")


def unneutral(v):
    return v[1:] if isinstance(v, str) and v.startswith("'") else v


for fmt, sep in (("csv", ","), ("tsv", "\t")):
    out = run(["railstore", "export", "--format", fmt, "--with",
               "source,operator,note,offset,speed_mps", "s.h5", "psd"],
              expect=0).stdout.decode()
    df = pd.read_csv(io.StringIO(out), sep=sep, dtype={
        "record": str, "source": str, "operator": str, "note": str},
        keep_default_na=False, na_values=["nan"],
        float_precision="round_trip")
    text = ["record", "source", "operator", "note"]
    cells = [str(c) for c in df.columns] + \
        [v for c in text for v in df[c].tolist()]
    bad = sorted({v for v in cells if v.startswith(FORMULA)})
    t.ok(not bad, "%s: no text cell or header begins with = + - @ tab CR"
         % fmt, bad)
    t.ok(df["offset"].dtype == np.float64 and
         set(df["offset"]) == {-3.5, -1e-300} and
         df["speed_mps"].dtype == np.float64,
         "%s: negative metadata numbers stay numbers, exactly" % fmt,
         (df["offset"].dtype, sorted(set(df["offset"]))))
    ok, why = True, []
    for rec, g in df.groupby("record"):
        name = unneutral(rec)
        if fmt == "tsv":
            name = name.replace("%23", "#")
        if name not in ref:
            ok, why = False, why + [rec]
            continue
        attrs, cols = ref[name]
        for c in ("freq_hz", "psd", "psd_lo", "psd_hi"):
            ok &= np.array_equal(g[c].to_numpy(), cols[c])
        ok &= bool((g["speed_mps"] == attrs["speed_mps"]).all())
        for c in ("operator", "note", "source"):
            want = attrs[c]
            if fmt == "tsv":    # control bytes and '%' escaped, '#' too
                want = want.replace("%", "%25").replace("\t", "%09") \
                    .replace("\r", "%0D").replace("#", "%23")
            got = {unneutral(v) for v in g[c]}
            if got != {want}:
                ok, why = False, why + [(rec, c, got, want)]
    t.ok(ok and len(df) == sum(len(c["freq_hz"]) for _, c in ref.values()),
         "%s: every number bit for bit; every text back exactly once one "
         "leading ' is removed" % fmt, why[:4])
    rows = out.split("\n")
    t.ok(any(r.startswith(("'=HYPERLINK", "\"'=HYPERLINK")) for r in rows)
         and any(r.startswith("'@SUM(1+1)/ch1" + sep) for r in rows) and
         any(r.startswith("'-2+3/ch1" + sep) for r in rows) and
         any(("'" + OPERATOR) in r for r in rows) and
         any(r.startswith("''quoted/ch1" + sep) for r in rows),
         "%s: the neutralised cells as written: a ' before the formula, "
         "'' before a '" % fmt, rows[1][:200])
t.done()
