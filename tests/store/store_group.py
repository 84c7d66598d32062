"""Records stored as a group (railwelch -o, railstore put: one index update
for many records) are judged as records stored one by one would be: the
checks that the index cannot make yet, for names given in the same group,
are made among the group.  Each case would pass silently if a group were
trusted as a whole."""

import os
import subprocess
import tempfile
import time

import h5py

from railtest import Tap, parse_stream, tool
from storegen import peaks_block, psd_block, psd_data, records, same_bits

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_group.")
os.chdir(tmp)


def put(store, text):
    p = subprocess.run([tool("railstore"), "put", store], input=text.encode(),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return p.returncode, p.stdout.decode(), p.stderr.decode()


def stdin_psd(sha, seed):
    # Standard input is named by the first 8 hex digits of its SHA-256:
    # two inputs that share them get one name, but are two sources.
    return psd_block("stdin-%s/ch1" % sha[:8], "-", seed, n=65,
                     extra={"source_sha256": sha})


# Two standard inputs whose digests share 8 digits, in one group.
a, b = "abcdef01" + "0" * 56, "abcdef01" + "1" * 56
rc, out, err = put("s.h5", stdin_psd(a, 1) + stdin_psd(b, 2))
with h5py.File("s.h5", "r") as f:
    got = records(f)
    data = f["records/" + got[0] + "/psd/psd"][()] if got else None
t.ok(rc == 1 and "another source" in err and len(got) == 1 and
     same_bits(data, psd_data(1, 65)[:, 1]),
     "two stdin sources with one name in a group: the second refused, the "
     "first kept", (rc, err, got))
t.ok(len(parse_stream(out)) == 1, "only the stored block is passed on",
     out[:300])

# The same source twice in a group: the second replaces the first.
rc, out, err = put("t.h5", psd_block("x/ch1", "x.wav", 1, n=65) +
                   psd_block("x/ch1", "x.wav", 2, n=65))
with h5py.File("t.h5", "r") as f:
    got = records(f)
    ok = got == ["x/ch1"] and same_bits(f["records/x/ch1/psd/psd"][()],
                                        psd_data(2, 65)[:, 1])
t.ok(rc == 0 and ok and len(parse_stream(out)) == 2,
     "one source twice in a group: one record, the second's data", (rc, err))

# A record inside another of the same group (source-less blocks keep the
# names they are given): refused as it is against the index.
rc, out, err = put("u.h5", psd_block("y/ch1", "", 1, n=65) +
                   psd_block("y/ch1/z/ch1", "", 2, n=65))
with h5py.File("u.h5", "r") as f:
    got = records(f)
t.ok(rc == 1 and got == ["y/ch1"] and "inside another record" in err and
     err.count("\n") == 1,
     "a record inside another of its group: refused alone, the first stored",
     (rc, err, got))
t.ok(not [n for n in os.listdir("u.h5.d/y/ch1")] if
     os.path.isdir("u.h5.d/y/ch1") else True,
     "no file left for the refused record")

# The same case against a record stored before (the index's own check),
# for comparison: the same message.
rc2, out2, err2 = put("u.h5", psd_block("y/ch1/w/ch1", "", 3, n=65))
t.ok(rc2 == 1 and "inside another record" in err2,
     "against the index: the same refusal", err2)

# A writer whose records come slowly: groups are stored as time passes,
# and the group commit to disk (a second after the first unflushed write)
# comes due while a group is being stored (it once called back into the
# group it was storing, and crashed).
p = subprocess.Popen([tool("railstore"), "put", "v.h5"], stdin=subprocess.PIPE,
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
for i in range(12):
    p.stdin.write(psd_block("slow/r%02d/ch1" % i, "slow/r%02d.wav" % i, i,
                            n=65).encode())
    p.stdin.flush()
    time.sleep(0.18)
out, err = p.communicate()
with h5py.File("v.h5", "r") as f:
    got = records(f)
t.ok(p.returncode == 0 and len(got) == 12 and
     len(parse_stream(out.decode())) == 12,
     "12 records over 2 s: all stored and passed on",
     (p.returncode, err.decode()[-500:], len(got)))

# A record whose file is damaged (a power cut; railstore check names it):
# a table is not added to it (that would make a record of the table
# alone), and storing its psd again repairs it.
rc, out, err = put("d.h5", psd_block("dmg/ch1", "dmg.wav", 1, n=65))
path = "d.h5.d/dmg/ch1.h5"
size = os.path.getsize(path)
with open(path, "r+b") as fh:
    fh.write(b"\xff" * size)
rc, out, err = put("d.h5", peaks_block("dmg/ch1", "dmg.wav", 1))
with open(path, "rb") as fh:
    same = fh.read() == b"\xff" * size
t.ok(rc == 1 and "cannot be read" in err and "psd again" in err and same,
     "peaks for a damaged record: refused, its file left as it is",
     (rc, err))
rc, out, err = put("d.h5", psd_block("dmg/ch1", "dmg.wav", 1, n=65) +
                   peaks_block("dmg/ch1", "dmg.wav", 1))
with h5py.File("d.h5", "r") as f:
    tabs = sorted(f["records/dmg/ch1"])
t.ok(rc == 0 and tabs == ["peaks", "psd"],
     "its psd stored again, then its peaks: repaired", (rc, err, tabs))
t.done()
