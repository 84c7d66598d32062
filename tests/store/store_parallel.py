"""Writers that add tables to the same records at once lose none of them.
A table added to a record is written under that record's lock alone (the
store's lock is for the index), so this is the test of that lock: eight
writers each add their own table to the same 24 records, while a ninth
adds new records (index rewrites) and a tenth replaces the peaks of the
first records (whole-record rewrites, under the store's lock and the
record's).  Without the record lock, two writers copy the same record file
and the second rename drops the first one's table."""

import os
import subprocess
import tempfile

import h5py
import numpy as np

from railtest import Tap, tool
from storegen import block, peaks_block, psd_block, records

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_parallel.")
os.chdir(tmp)
names = ["r%02d/ch1" % i for i in range(24)]
with open("psd.txt", "w") as fh:
    fh.write("".join(psd_block(n, n.split("/")[0] + ".wav", 100 + i)
                     for i, n in enumerate(names)))
subprocess.run([tool("railstore"), "put", "s.h5", "psd.txt"], check=True,
               stdout=subprocess.DEVNULL)


def notes(k, n):
    """Writer k's table for record n: values that name both."""
    i = names.index(n)
    return block("notes%d" % k, n, {"source": n.split("/")[0] + ".wav",
                                    "channel": 1},
                 ["x"], ["1"], np.arange(5) + 1000 * k + i)


writers = 8
for k in range(writers):
    with open("notes%d.txt" % k, "w") as fh:
        # All in the same order, so that they meet on each record; then
        # again, replacing their tables (whole-record rewrites).
        fh.write("".join(notes(k, n) for n in names) * 2)
with open("new.txt", "w") as fh:
    fh.write("".join(psd_block("n%02d/ch1" % i, "n%02d.wav" % i, 500 + i)
                     for i in range(30)))
with open("peaks.txt", "w") as fh:
    fh.write("".join(peaks_block(n, n.split("/")[0] + ".wav", 7 + j)
                     for j in range(4) for n in names[:3]))
procs = [subprocess.Popen([tool("railstore"), "put", "s.h5", f],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
         for f in ["notes%d.txt" % k for k in range(writers)] +
         ["new.txt", "peaks.txt"]]
errs = [p.communicate()[1].decode() for p in procs]
t.ok(all(p.returncode == 0 for p in procs), "%d writers at once succeed" %
     len(procs), "\n".join(errs))
missing = []
wrong = []
with h5py.File("s.h5", "r") as f:
    got = records(f)
    for n in names:
        g = f["records/" + n]
        for k in range(writers):
            tn = "notes%d" % k
            if tn not in g:
                missing.append("%s/%s" % (n, tn))
            elif not np.array_equal(g[tn + "/x"][()], np.arange(5) + 1000 * k
                                    + names.index(n)):
                wrong.append("%s/%s" % (n, tn))
    peaks_ok = all("peaks" in f["records/" + n] and "psd" in
                   f["records/" + n] for n in names[:3])
    new_ok = all("n%02d/ch1" % i in got for i in range(30))
t.ok(not missing and not wrong, "every writer's table in every record "
     "(%d tables), with its own values" % (len(names) * writers),
     "missing: %s\nwrong: %s" % (missing[:10], wrong[:10]))
t.ok(peaks_ok and new_ok, "the rewritten records keep psd and peaks; the 30 "
     "new records are all indexed")
p = subprocess.run([tool("railstore"), "check", "s.h5"],
                   stdout=subprocess.PIPE, stderr=subprocess.PIPE)
t.ok(p.returncode == 0, "railstore check: no damaged record",
     p.stdout.decode() + p.stderr.decode())
t.done()
