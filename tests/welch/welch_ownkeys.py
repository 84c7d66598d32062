"""Keys a user brings (a meta-file's columns, --meta) never collide with
the tools' own (SPEC §6, issue 26 item 2).  rail-store(5)'s own example
log `file,speed [km/h],train` used to give the psd `train = ICE 3` while
the matches, the predictions and `railstore export --with train` said
railmatch's model name; a `created` column was replaced by the store's
time stamp, a `table_sha256` column failed the record.  Such a column is
refused now, naming the log and the column; the same log with the column
renamed reaches every stored table (read with h5py) and the export.
Last, every key any tool writes through a whole campaign (stream blocks
and stored attributes, read here, not by the tools) is one railwelch
refuses from a user: the list the check uses is complete."""
import csv
import io
import os
import tempfile

import h5py
import numpy as np

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-ownkeys-")
os.chdir(tmp)
os.makedirs("runs")
fs = 10000
rng = np.random.default_rng(11)
for i, name in enumerate(["run01", "run02"]):
    # Pass-bys of the model (1.5..4.5 s), so that --passages finds them,
    # railmatch pairs their peaks and railfit fits.
    run(["railsynth", "--model", "--speed", "%dkm/h" % (60 + 20 * i),
         "--passage", "1.5:4.5", "--noise", "0.001", "-s", str(i + 1), "-d",
         "6", "-E", "float", "runs/%s.wav" % name], expect=0)

def pipeline(store, welch_args, match_args=()):
    p1 = run(["railwelch", "-q", "-o", store] + welch_args)
    p2 = run(["railpeaks"], input=p1.stdout)
    p3 = run(["railmatch"] + list(match_args), input=p2.stdout)
    return p1, p2, p3


# ---- the example log of rail-store(5), and other keys of the tools ----
for col, value, writer in (("train", "ICE 3", "railmatch"),
                           ("created", "2024-05-14", "the store"),
                           ("table_sha256", "x", "the tools (a digest)"),
                           ("Train", None, None),
                           ("param_s", "1", "railmatch and railfit (a model parameter)"),
                           ("fs_hz", "1", "railwelch")):
    with open("log.csv", "w") as f:
        f.write("file,speed [km/h],%s\nrun01.wav,60,%s\nrun02.wav,80,%s\n" %
                (col, value or "x", value or "x"))
    p = run(["railwelch", "-o", "s.h5", "--meta-file", "log.csv",
             "runs/run01.wav", "runs/run02.wav"])
    err = p.stderr.decode()
    if writer is None:
        # Another case is another key: not refused.
        t.ok(p.returncode == 0, "column %r is the user's" % col, err)
        os.remove("s.h5")
        continue
    t.ok(p.returncode == 2 and p.stdout == b"" and not os.path.exists("s.h5")
         and err.startswith("railwelch: --meta-file log.csv: line 1: column "
                            "'%s' is a key written by %s: " % (col, writer)),
         "meta-file column %r: refused, naming the log, the column and its "
         "writer; nothing stored" % col, err)
    p = run(["railwelch", "--meta", "%s=%s" % (col, value),
             "runs/run01.wav"])
    t.ok(p.returncode == 2 and p.stdout == b"" and
         ("'%s' is a key written by %s: " % (col, writer)) in
         p.stderr.decode(), "--meta %s: refused" % col, p.stderr)
# The header's unit and blanks aside: "created [s]", "table sha256".
with open("log.csv", "w") as f:
    f.write("file,speed [km/h],table sha256\nrun01.wav,60,1\n")
p = run(["railwelch", "--meta-file", "log.csv", "runs/run01.wav"])
t.ok(p.returncode == 2 and b"column 'table sha256' is a key written by the tools" in
     p.stderr, "a column whose blanks make a tool's key: refused", p.stderr)

# ---- renamed, it reaches every table and the export ----
with open("log.csv", "w") as f:
    f.write("file,speed [km/h],train_name,created_on\n"
            "run01.wav,60,ICE 3,2024-05-14\nrun02.wav,80,RE 7,2024-05-15\n")
p1, p2, p3 = pipeline("s.h5", ["--meta-file", "log.csv", "runs/run01.wav",
                               "runs/run02.wav"])
t.ok(p1.returncode == 0 and p2.returncode == 0 and p3.returncode == 0,
     "the renamed log: the pipeline runs", p1.stderr + p2.stderr + p3.stderr)
want = {"runs/run01/ch1": ("ICE 3", "2024-05-14"),
        "runs/run02/ch1": ("RE 7", "2024-05-15")}
for b in parse_stream(p3.stdout):
    t.ok((b.meta.get("train_name"), b.meta.get("created_on")) ==
         want[b.record] and b.meta.get("train") == "train-metro3",
         "stream %s %s: the user's train_name beside railmatch's train" %
         (b.table, b.record), b.meta)
with h5py.File("s.h5", "r") as h:
    for rec, (tn, co) in want.items():
        g = h["records"][rec]
        for table in ("psd", "peaks", "matches", "predictions"):
            attrs = dict(g.attrs)
            attrs.update(g[table].attrs)
            got = (attrs.get("train_name"), attrs.get("created_on"))
            t.ok(got == (tn, co), "h5py %s/%s: train_name %r, created_on "
                 "%r" % (rec, table, tn, co), got)
        t.ok(g.attrs["created"] != co and g.attrs["created"].endswith("Z"),
             "h5py %s: created is the store's own" % rec, g.attrs["created"])
for table in ("psd", "matches", "predictions"):
    p = run(["railstore", "export", "--format", "csv", "--with",
             "train_name,created_on", "s.h5", table])
    rows = list(csv.DictReader(io.StringIO(p.stdout.decode())))
    got = {(r["record"], r["train_name"], r["created_on"]) for r in rows}
    t.ok(p.returncode == 0 and rows and got ==
         {(k, v[0], v[1]) for k, v in want.items()},
         "railstore export %s --with train_name,created_on: the log's "
         "values" % table, (p.stderr, got))

# ---- every key the tools write is one a user cannot bring ----
keys = set()
p1, p2, p3 = pipeline("full.h5", [
    "--meta-file", "log.csv", "--passages", "runs/run01.wav",
    "runs/run02.wav"], ["--summary", "--wheel-diameter", "0.84m"])
with open("peaks.txt", "wb") as f:
    f.write(run(["railpeaks", "--no-store", "--height", "-200:", "--threshold",
                 "0:", "--width", "0:", "--plateau-size", "1:"],
                input=run(["railwelch", "-q", "--meta-file", "log.csv",
                           "runs/run01.wav"]).stdout).stdout)
fit = run(["railfit", "--fit", "s", "--no-store"], input=p2.stdout)
exp = run(["railstore", "export", "--format", "stream", "full.h5", "psd"])
text = run(["railwelch", "-q", "--meta-file", "log.csv", "-"],
           input="time [s],a [m/s2]\n" + "".join(
               "%.4f,%.6f\n" % (i / fs, v) for i, v in
               enumerate(rng.standard_normal(fs))))
for out in (p1.stdout, p2.stdout, p3.stdout, open("peaks.txt", "rb").read(),
            fit.stdout, exp.stdout, text.stdout):
    for b in parse_stream(out):
        keys |= set(b.meta)


def walk(g):
    """The attributes of every group below g, following the links to the
    record files (visititems does not)."""
    for name in g:
        o = g[name]
        if isinstance(o, h5py.Group):
            keys.update(o.attrs)
            walk(o)


with h5py.File("full.h5", "r") as h:
    walk(h)
user = {"train_name", "created_on", "speed"}
t.ok(fit.returncode == 0 and "fit_s" in keys and "param_s" in keys and
     "passage" in keys and "table_sha256" in keys and "created" in keys and
     "height_db" in keys and "channel_unit" in keys and
     "n_unexplained" in keys, "the campaign wrote the keys looked for",
     sorted(keys))
free = []
for k in sorted(keys - user):
    p = run(["railwelch", "--meta", "%s=1" % k, "runs/run01.wav"])
    if p.returncode != 2 or b"is a key written by" not in p.stderr and \
            b"is not a metadata key" not in p.stderr:
        free.append(k)
t.ok(free == [], "every one of the %d keys the tools wrote is refused from "
     "a user" % len(keys - user), free)
t.done()
