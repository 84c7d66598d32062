"""railstore export --format csv|tsv|stream: a whole campaign as one tidy
table, read back by pandas and numpy.genfromtxt as they are, checked
against the store read by h5py."""

import io
import os
import tempfile

import h5py
import numpy as np
import pandas as pd

import campaign
from railtest import Tap, parse_stream, run

t = Tap()
d = tempfile.mkdtemp(prefix="export_tidy.", dir=os.environ.get("TMPDIR"))
store, _ = campaign.make(d)
campaign.summary(d, store)


def h5_records(f):
    """Record names of an open store: groups with a created attribute,
    through the external links of the store's folder layout."""
    out = []

    def walk(g, prefix):
        for name in g:
            if isinstance(g.get(name, getlink=True), h5py.ExternalLink) or \
                    "created" in g[name].attrs:
                out.append(prefix + name)
            elif isinstance(g[name], h5py.Group):
                walk(g[name], prefix + name + "/")
    walk(f["records"], "")
    return out


def h5_tables(table, path=None):
    """{record: {column: values}} and {record: attributes}, by h5py."""
    out, meta = {}, {}
    with h5py.File(path or store, "r") as f:
        for r in h5_records(f):
            g = f["records/" + r]
            if table in g:
                out[r] = {k: g[table][k][()] for k in g[table]}
                meta[r] = dict(g.attrs)
    return out, meta


S = ["railstore", "export"]
for table in ("matches", "predictions", "peaks", "psd"):
    csv = run(S + ["--format", "csv", "--with", "speed_mps,source,start_s",
                   store, table], expect=0).stdout.decode()
    df = pd.read_csv(io.StringIO(csv), float_precision="round_trip")
    ref, meta = h5_tables(table)
    cols = list(next(iter(ref.values())).keys())
    # A table with a kind column ends with kind_name (checked below).
    extra = ["kind_name"] if "kind" in cols else []
    t.ok(list(df.columns[:4]) == ["record", "speed_mps", "source", "start_s"]
         and sorted(df.columns[4:len(df.columns) - len(extra)]) ==
         sorted(cols) and list(df.columns[len(df.columns) - len(extra):]) ==
         extra,
         "%s csv: record, the --with keys, then the table's columns" % table,
         list(df.columns))
    t.ok(sorted(df["record"].unique()) == sorted(ref) and
         len(df) == sum(len(v[cols[0]]) for v in ref.values()) and
         df["record"].notna().all(),
         "%s csv: every row of every record, the record on each" % table)
    ok = True
    for rec, g in df.groupby("record"):
        for c in cols:
            ok &= np.array_equal(g[c].to_numpy(), ref[rec][c], equal_nan=True)
        ok &= bool((g["speed_mps"] == meta[rec]["speed_mps"]).all())
        src = meta[rec]["source"]
        ok &= bool((g["source"] == (src.decode() if isinstance(src, bytes)
                                    else src)).all())
    t.ok(ok, "%s csv: every value as h5py reads it, bit for bit; metadata "
         "columns per record" % table)
    tsv = run(S + ["--format", "tsv", store, table], expect=0).stdout.decode()
    dt = pd.read_csv(io.StringIO(tsv), sep="\t", float_precision="round_trip")
    t.ok(list(dt.columns) == ["record"] + list(df.columns[4:]) and
         dt.drop(columns="record").equals(df[df.columns[4:]]) and
         list(dt["record"]) == list(df["record"]),
         "%s tsv: the same table" % table)
    for text, delim in ((csv, ","), (tsv, "\t")):
        a = np.genfromtxt(io.StringIO(text), names=True, delimiter=delim,
                          dtype=None, encoding="utf-8")
        t.ok(len(a) == len(df) and a.dtype.names[0] == "record" and
             np.allclose(a[cols[0]], df[cols[0]], equal_nan=True, rtol=0,
                         atol=0),
             "%s %s: numpy.genfromtxt(names=True) reads it as is" %
             (table, "csv" if delim == "," else "tsv"))

# The summary of record campaign exports like any table.
sm = pd.read_csv(io.StringIO(run(S + ["--format", "csv", store, "summary"],
                                 expect=0).stdout.decode()))
t.ok(list(sm["record"].unique()) == ["campaign"] and "kind" in sm.columns,
     "the summary: record campaign")

# Records named on the command line, in that order; stream format.
recs = sorted(h5_tables("psd")[0])
p = run(S + ["--format", "stream", store, "predictions", recs[2], recs[0]],
        expect=0)
bl = parse_stream(p.stdout)
t.ok([(b.table, b.record) for b in bl] ==
     [("predictions", recs[2]), ("predictions", recs[0])],
     "--format stream with records: those blocks, in that order")
# A record without the table, among others: said, the others exported, exit 1.
p = run(S + ["--format", "csv", store, "summary", recs[0], "campaign"])
t.ok(p.returncode == 1 and p.stderr.decode().startswith("railstore: ") and
     list(pd.read_csv(io.StringIO(p.stdout.decode()))["record"].unique()) ==
     ["campaign"], "a named record without the table: message, the others "
     "exported, exit 1", p.stderr.decode())
p = run(S + ["--format", "csv", store, "nosuchtable"])
t.ok(p.returncode == 1 and b"no record has a table nosuchtable" in p.stderr and
     p.stdout == b"", "no record with the table: message, exit 1")
# A --with key that a record lacks is an empty field (NaN for pandas).
p = run(S + ["--format", "csv", "--with", "nosuchkey", store, "peaks"],
        expect=0)
t.ok(pd.read_csv(io.StringIO(p.stdout.decode()))["nosuchkey"].isna().all(),
     "--with a missing key: empty fields")
for args, why in ((["--format", "xml", store, "psd"], "csv, tsv or stream"),
                  (["--format", "stream", "--with", "a", store, "psd"],
                   "--with"),
                  (["--with", "a", store, "psd"], "--format"),
                  (["--format", "csv", "--with", "a,,b", store, "psd"],
                   "empty key"),
                  (["--format", "csv", store], "STORE TABLE"),
                  # A header names each column once (pandas renames a
                  # second one: df["freq_hz"] would be the empty one).
                  (["--format", "csv", "--with", "speed_mps,freq_hz", store,
                    "psd"], "'freq_hz' is a column of table psd"),
                  (["--format", "tsv", "--with", "speed_mps,record", store,
                    "psd"], "'record' is a column already"),
                  (["--format", "csv", "--with", "speed_mps,speed_mps",
                    store, "psd"], "'speed_mps' given twice"),
                  (["--format", "csv", "--with", "kind_name", store,
                    "predictions"], "'kind_name' is a column of table "
                   "predictions")):
    p = run(S + args)
    t.ok(p.returncode == 2 and why.encode() in p.stderr and p.stdout == b"",
         "export %s: usage error" % " ".join(args[:-1]), p.stderr.decode())

# Names that CSV must quote: a comma and a double quote in file names.
d2 = tempfile.mkdtemp(prefix="export_odd.", dir=os.environ.get("TMPDIR"))
st2, _ = campaign.make(d2, [('a,b "x"', "60km/h", [656.0]),
                            ("c%d #7", "60km/h", [656.0]),
                            ("plain", "60km/h", [656.0])])
csv = run(S + ["--format", "csv", "--with", "source", st2, "peaks"],
          expect=0).stdout.decode()
df = pd.read_csv(io.StringIO(csv), float_precision="round_trip")
t.ok(sorted(df["record"].unique()) == sorted(h5_tables("peaks", st2)[0]) and
     any('a,b "x"' in r for r in df["record"]),
     "csv: a record name with a comma and quotes reads back whole",
     list(df["record"].unique()))
t.ok(all(s.endswith(('a,b "x".wav', "c%d #7.wav", "plain.wav"))
         for s in df["source"]),
     "csv: the source with a comma and quotes reads back whole",
     list(df["source"].unique()))
# A kind code in words beside it, from each table's kind_N metadata.
pc = pd.read_csv(io.StringIO(run(S + ["--format", "csv", store,
                                      "predictions"], expect=0).stdout.decode()))
with h5py.File(store, "r") as f:
    names = {}
    for r in h5_tables("predictions")[0]:
        a = f["records/" + r + "/predictions"].attrs
        names.update({int(k[5:]): (v.decode() if isinstance(v, bytes) else v)
                      for k, v in a.items() if k.startswith("kind_")})
t.ok(list(pc.columns)[-1] == "kind_name" and names.get(0) == "interference"
     and all(pc["kind_name"] == [names[int(k)] for k in pc["kind"]]),
     "csv: kind_name, the stored name of each row's kind", names)
p = run(S + ["--format", "csv", "--with", "speed_mps,nokey", store,
             "matches"])
t.ok(p.returncode == 0 and b"--with nokey" in p.stderr and
     b"speed_mps" not in p.stderr and p.stderr.startswith(
         b"railstore: " + store.encode() + b": "),
     "--with a key no record has: a warning naming the store and the key",
     p.stderr)
# tsv: the record names as railstore ls writes them (a '%' of a name is
# an escape already: not escaped again), '#' as %23; numpy.genfromtxt reads
# it as it is, one record per name.
ls2 = [x.split("\t")[0] for x in run(["railstore", "ls", st2], expect=0)
       .stdout.decode().splitlines()]
tsv = run(S + ["--format", "tsv", st2, "peaks"], expect=0).stdout.decode()
trec = [x.split("\t")[0] for x in tsv.splitlines()[1:]]
want = sorted(set(n.replace("#", "%23") for n in ls2
                  if n in h5_tables("peaks", st2)[0]))
t.ok(sorted(set(trec)) == want and any("%25" in n and "%2525" not in n
                                       for n in trec),
     "tsv: record names as ls writes them, escaped once, '#' as %23",
     (sorted(set(trec)), want))
g = np.genfromtxt(io.StringIO(tsv), names=True, delimiter="\t", dtype=None,
                  encoding="utf-8")
pk2 = h5_tables("peaks", st2)[0]
t.ok(len(g) == sum(len(v["freq_hz"]) for v in pk2.values()) and
     sorted(set(g["record"])) == want and
     np.allclose(np.sort(g["freq_hz"]), np.sort(np.concatenate(
         [v["freq_hz"] for v in pk2.values()])), rtol=0, atol=0),
     "tsv of odd names: numpy.genfromtxt(names=True) reads every row, the "
     "names whole", sorted(set(g["record"])) if len(g) else g)
# rail-store(5)'s three lines, run as they are written (the tool and the
# store put in place of their names).
page = open(os.path.join(os.environ.get("RAIL_SRC", "."), "man",
                         "rail-store.5"), encoding="utf-8").read()
code = page.split(".Ss A campaign in one DataFrame")[1].split(
        ".Bd -literal -offset 2n\n")[1].split(".Ed")[0]
code = code.replace('"railstore"', repr(os.path.abspath(
    os.path.join(os.environ.get("RAIL_BUILD", "build"), "tools", "railstore"))))
code = code.replace('"survey.h5"', repr(store))
ns = {}
exec(code, ns)
ref = h5_tables("matches")[0]
t.ok(len(code.strip().splitlines()) == 3 and
     sorted(ns["df"]["record"].unique()) == sorted(ref) and
     len(ns["df"]) == sum(len(v["freq_hz"]) for v in ref.values()) and
     ns["df"]["pred_hz"].isna().sum() ==
     sum(np.isnan(v["pred_hz"]).sum() for v in ref.values()),
     "rail-store(5): a campaign's matches in one DataFrame in three lines",
     code)

t.done()
