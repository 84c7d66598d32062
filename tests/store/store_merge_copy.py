"""railstore merge copies a shard's record file as it is (issue 22: the
merge read every record and wrote it again through HDF5, as much work
again as the reading, 3 ms a record; the shards and the Slurm array pay
it once per record).  A new record's file in the survey is then the
shard's, byte for byte, and holds, read with h5py, the very datasets and
attributes of the shard's record.  The copy comes after the record is
read whole, so that a damaged record file (truncated) is still refused,
nothing of that shard merged; a packed shard (one file, railstore pack)
has no record file to copy and is merged through HDF5 as before; a
record whose file a writer replaces meanwhile is read again, not copied
(not tested here: a race)."""
import os
import shutil
import tempfile

import h5py
import numpy as np

from railtest import Tap, run, tool
from storegen import records

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_merge_copy.")
os.chdir(tmp)
os.makedirs("runs")
names = ["runs/a.wav", "runs/b c.wav", "runs/d 'q'.wav"]
for i, n in enumerate(names):
    run(["railsynth", "-d", "2", "-s", str(i + 1), "--full-scale", "1",
         "--tone", "%d:0.1" % (600 + 50 * i), "--noise", "0.01", n],
        expect=0)
# The pipeline runs the built tools by name (on PATH).
env = dict(os.environ, PATH=os.path.abspath(tool("")) + os.pathsep +
           os.environ.get("PATH", ""))
p = run(["bash", "-o", "pipefail", "-c", 'railwelch -o shard.h5 --meta '
         'speed=60km/h -- "$@" | railpeaks | railmatch > /dev/null', "sh"] +
        names, env=env)
t.ok(p.returncode == 0, "the shard: three recordings through the pipeline",
     p.stderr.decode())


def content(path):
    """{record: ({object path: (bytes of a dataset or None, attrs)},
    record attrs)}, read with h5py through the index's links."""
    out = {}
    with h5py.File(path, "r") as f:
        for r in records(f):
            g = f["records/" + r]
            d = {}

            def see(n, o):
                v = o[()].tobytes() if isinstance(o, h5py.Dataset) else None
                d[n] = (v, sorted((k, repr(x)) for k, x in o.attrs.items()))
            g.visititems(see)
            out[r] = (d, sorted((k, repr(x)) for k, x in g.attrs.items()))
    return out


def record_files(store):
    """{path under STORE.d: bytes} of its record files."""
    out = {}
    top = store + ".d"
    for d, _, fs in os.walk(top):
        if os.path.basename(d) == ".tmp":
            continue
        for x in fs:
            if x.endswith(".h5"):
                full = os.path.join(d, x)
                with open(full, "rb") as fh:
                    out[os.path.relpath(full, top)] = fh.read()
    return out


shard = content("shard.h5")
p = run(["railstore", "merge", "-o", "survey.h5", "shard.h5"])
t.ok(p.returncode == 0 and b"3 records added" in p.stderr,
     "merge: the three records added", p.stderr.decode())
sf, vf = record_files("shard.h5"), record_files("survey.h5")
t.ok(len(sf) == 3 and sorted(sf) == sorted(vf) and
     all(sf[k] == vf[k] for k in sf),
     "each record file of the survey is the shard's, byte for byte",
     "shard %s, survey %s, differ %s" % (
         sorted(sf), sorted(vf),
         [k for k in sf if k in vf and sf[k] != vf[k]]))
got = content("survey.h5")
t.ok(len(shard) == 3 and got == shard, "read with h5py: the same records, "
     "datasets and attributes as the shard's (created too)",
     "%s against %s" % (sorted(got), sorted(shard)))
t.ok(all("matches" in v[0] and "peaks" in v[0] and "psd" in v[0]
         for v in got.values()), "each with its psd, peaks and matches")
p = run(["railstore", "check", "--inputs", "-", "survey.h5"],
        input="".join(n + "\n" for n in names))
t.ok(p.returncode == 0, "railstore check --inputs: every recording complete",
     p.stderr.decode())

# A damaged record file in a shard: refused, nothing of it merged.
shutil.copytree("shard.h5.d", "bad.h5.d")
shutil.copy("shard.h5", "bad.h5")
victim = sorted(record_files("bad.h5"))[1]
full = os.path.join("bad.h5.d", victim)
with open(full, "r+b") as fh:
    fh.truncate(os.path.getsize(full) // 3)
p = run(["railstore", "merge", "-o", "fresh.h5", "bad.h5"])
err = p.stderr.decode()
left = []
if os.path.exists("fresh.h5"):
    with h5py.File("fresh.h5", "r") as f:
        left = records(f)
t.ok(p.returncode == 1 and err.startswith("railstore: ") and "bad.h5" in err
     and left == [], "a truncated record file in the shard: exit 1 with a "
     "message, nothing merged", "exit %d, %s, records %s" % (
         p.returncode, err, left))

# A packed shard: merged through HDF5, the same content.
p = run(["railstore", "pack", "-o", "packed.h5", "shard.h5"])
t.ok(p.returncode == 0, "railstore pack of the shard", p.stderr.decode())
p = run(["railstore", "merge", "-o", "frompack.h5", "packed.h5"])
fp = content("frompack.h5") if p.returncode == 0 else {}
same = sorted(fp) == sorted(shard) and all(
    fp[r][0].keys() == shard[r][0].keys() and
    all(fp[r][0][k][0] == shard[r][0][k][0] for k in shard[r][0])
    for r in shard)
t.ok(p.returncode == 0 and same, "a packed shard merged: the same records "
     "and data", p.stderr.decode())
shutil.rmtree(tmp)
t.done()
