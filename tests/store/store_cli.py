"""The store through the tools: railwelch -o | railpeaks | railmatch leaves
PSDs, peaks and matches in the store, the stored PSD is the streamed one bit
for bit, re-runs replace, same stems in two folders are two records, names
are the same whatever the order and the store, merges of shards count the
right records, and three pipelines at once lose nothing."""

import hashlib
import os
import re
import shutil
import subprocess
import tempfile

import h5py

from railtest import Tap, parse_stream, run, tool
from storegen import records, same_bits

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_cli.")
os.chdir(tmp)
os.makedirs("runs")
os.makedirs("other")
wavs = []
for i, f0 in enumerate([560, 610, 655, 700, 745, 790]):
    w = "runs/run%02d.wav" % (i + 1)
    run(["railsynth", "-d", "4", "-s", str(i + 1), "--full-scale", "1",
         "--tone", "%d:0.1" % f0, "--noise", "0.01", w], expect=0)
    wavs.append(w)
run(["railsynth", "-d", "4", "-s", "99", "--full-scale", "1", "--tone",
     "820:0.1", "--noise", "0.01", "other/run01.wav"], expect=0)

W, P, M = tool("railwelch"), tool("railpeaks"), tool("railmatch")
sh = "%s -o s.h5 --meta speed=60km/h runs/run01.wav runs/run02.wav " \
     "other/run01.wav | tee w.txt | %s | %s > m.txt" % (W, P, M)
p = subprocess.run(sh, shell=True, stderr=subprocess.PIPE)
t.ok(p.returncode == 0, "railwelch -o | railpeaks | railmatch",
     p.stderr.decode())
welch = parse_stream(open("w.txt").read())
with h5py.File("s.h5", "r") as f:
    got = records(f)
    t.ok(got == ["other/run01/ch1", "runs/run01/ch1", "runs/run02/ch1"],
         "one record per source channel, named by its path", got)
    t.ok(all(list(f["records/" + n]) == ["psd", "peaks", "matches", "predictions"]
             for n in got), "each with psd, peaks and matches")
    t.ok([b.record for b in welch] ==
         ["runs/run01/ch1", "runs/run02/ch1", "other/run01/ch1"],
         "railwelch streams the store's names", [b.record for b in welch])
    ok = True
    for b in welch:
        g = f["records/%s/psd" % b.record]
        for c in b.columns:
            ok = ok and same_bits(g[c][()], b.col(c))
    t.ok(ok, "stored PSDs equal the streamed ones bit for bit")
    t.ok(f["records/runs/run02/ch1"].attrs["speed_mps"] == 60 / 3.6,
         "speed from --meta stored as speed_mps")
    pk = f["records/runs/run02/ch1/peaks"]
    t.ok(abs(pk["freq_hz"][()] - 610).min() < 5, "peaks stored (610 Hz tone)")

# Again: replaced, not added.
p = subprocess.run(sh, shell=True, stderr=subprocess.PIPE)
with h5py.File("s.h5", "r") as f:
    t.ok(p.returncode == 0 and len(records(f)) == 3,
         "re-run replaces (still three records)", records(f))

# --no-store downstream leaves the records with psd only.
p = subprocess.run("%s -o t.h5 runs/run03.wav | %s --no-store > /dev/null" %
                   (W, P), shell=True, stderr=subprocess.PIPE)
with h5py.File("t.h5", "r") as f:
    t.ok(p.returncode == 0 and list(f["records/runs/run03/ch1"]) == ["psd"],
         "railpeaks --no-store does not store")

# Three pipelines into one store at once.
procs = []
for k in range(3):
    files = " ".join(wavs[2 * k:2 * k + 2])
    procs.append(subprocess.Popen("%s -o par.h5 --meta speed=60km/h %s | %s | %s > /dev/null" % (
        W, files, P, M), shell=True, stderr=subprocess.PIPE))
errs = b"".join(pp.communicate()[1] for pp in procs)
with h5py.File("par.h5", "r") as f:
    got = records(f)
    t.ok(all(pp.returncode == 0 for pp in procs) and len(got) == 6,
         "three concurrent pipelines: six records", errs.decode())
    t.ok(all(list(f["records/" + n]) == ["psd", "peaks", "matches", "predictions"]
             for n in got), "no lost update: every record has all tables")

# Names do not depend on the order nor on what the store holds (review).
os.makedirs("a")
os.makedirs("b")
run(["railsynth", "-d", "2", "-s", "7", "--full-scale", "1", "--tone",
     "600:0.1", "a/run.wav"], expect=0)
run(["railsynth", "-d", "2", "-s", "8", "--full-scale", "1", "--tone",
     "700:0.1", "b/run.wav"], expect=0)


def names(args):
    p = run(["railwelch", "-q"] + args, expect=0)
    return [b.record for b in parse_stream(p.stdout.decode())]


n1 = names(["-o", "o1.h5", "a/run.wav", "b/run.wav"])
n2 = names(["-o", "o2.h5", "b/run.wav"])
n3 = names(["-o", "st3.h5", "a/run.wav", "b/run.wav"])
n4 = names(["-o", "st4.h5", "b/run.wav", "a/run.wav"])
t.ok(n1 == ["a/run/ch1", "b/run/ch1"] and n2 == ["b/run/ch1"] and
     n3 == n1 and n4 == ["b/run/ch1", "a/run/ch1"],
     "same source, same name in every store and order", [n1, n2, n3, n4])
p = run(["railstore", "merge", "-o", "merged.h5", "st3.h5", "st4.h5"])
err = p.stderr.decode()
with h5py.File("merged.h5", "r") as f:
    got = records(f)
    shas = [f["records/" + n].attrs["source_sha256"] for n in got]
t.ok(p.returncode == 0 and got == ["a/run/ch1", "b/run/ch1"] and
     len(set(shas)) == 2, "merge of the two orders: exactly two records",
     [got, err])
t.ok(err == "railstore: st3.h5: 2 records added, 0 already there\n"
     "railstore: st4.h5: 0 records added, 2 already there\n",
     "merge counts: 2 added, then 2 already there", err)
# The same recording under another path: merged, with a warning.
os.makedirs("c")
shutil.copy("a/run.wav", "c/run.wav")
names(["-o", "st5.h5", "c/run.wav"])
p = run(["railstore", "merge", "-o", "merged.h5", "st5.h5"])
err = p.stderr.decode()
with h5py.File("merged.h5", "r") as f:
    got = records(f)
t.ok(p.returncode == 0 and len(got) == 3 and re.search(
     r"^railstore: st5\.h5: record c/run/ch1: warning: same source_sha256 as "
     r"record a/run/ch1 \(.*\)$", err, re.M) is not None and
     "1 records added, 0 already there" in err,
     "same sha256 under two names: a warning, not an error", err)
# Same name, other content: a conflict, nothing merged.
names(["-o", "st6.h5", "--nperseg", "512", "a/run.wav"])
p = run(["railstore", "merge", "-o", "merged.h5", "st6.h5"])
err = p.stderr.decode()
t.ok(p.returncode == 1 and re.match(r"^railstore: st6\.h5: record a/run/ch1 "
     r"conflicts with .*nothing merged", err) is not None,
     "same name, other content: conflict", err)

# A shard merged while its pipeline runs (issue 22): the survey's record has
# the psd only; once the shard's record is complete, the next merge brings
# its peaks and matches (an update, not a conflict).
os.makedirs("live")
run(["railsynth", "-d", "3", "-s", "31", "--full-scale", "1", "--tone",
     "640:0.1", "--noise", "0.01", "live/run.wav"], expect=0)
p = run(["railwelch", "-q", "-o", "live/shard.h5", "--meta", "speed=60km/h",
         "live/run.wav"], expect=0)
psd_stream = p.stdout
p = run(["railstore", "merge", "-o", "live/survey.h5", "live/shard.h5"])
with h5py.File("live/survey.h5", "r") as f:
    t.ok(p.returncode == 0 and list(f["records/run/ch1"]) == ["psd"],
         "merge of a shard whose pipeline runs: the psd", p.stderr.decode())
sh = "%s | %s > /dev/null" % (P, M)
q = subprocess.run(sh, shell=True, input=psd_stream, stderr=subprocess.PIPE)
p = run(["railstore", "merge", "-o", "live/survey.h5", "live/shard.h5"])


def tables(f, rec):
    """Every dataset of a record, by its path below the record."""
    out = {}
    f["records/" + rec].visititems(
        lambda n, o: out.__setitem__(n, o[()])
        if isinstance(o, h5py.Dataset) else None)
    return out


with h5py.File("live/survey.h5", "r") as f, \
        h5py.File("live/shard.h5", "r") as g:
    got, want = tables(f, "run/ch1"), tables(g, "run/ch1")
    t.ok(q.returncode == 0 and p.returncode == 0 and
         sorted(f["records/run/ch1"]) ==
         ["matches", "peaks", "predictions", "psd"] and
         len(got["peaks/freq_hz"]) > 0 and sorted(got) == sorted(want) and
         all(same_bits(got[k], want[k]) for k in want),
         "the shard completed, merged again: the survey has its peaks and "
         "matches, bit for bit", p.stderr.decode() + q.stderr.decode())
t.ok(p.stderr.decode() ==
     "railstore: live/shard.h5: 1 records added, 0 already there\n",
     "the update counted as added", p.stderr.decode())
# A shard rerun and not finished (its record has the psd only again): the
# survey keeps its whole record.
run(["railwelch", "-q", "-o", "live/shard.h5", "--meta", "speed=60km/h",
     "live/run.wav"], expect=0)
p = run(["railstore", "merge", "-o", "live/survey.h5", "live/shard.h5"])
with h5py.File("live/survey.h5", "r") as f:
    t.ok(p.returncode == 0 and "0 records added, 1 already there" in
         p.stderr.decode() and sorted(f["records/run/ch1"]) ==
         ["matches", "peaks", "predictions", "psd"],
         "a rerun shard with fewer tables: skipped, the survey's kept",
         p.stderr.decode())
# Peaks of other content (another prominence) are still a conflict.
sh = "%s -p 20 | %s > /dev/null" % (P, M)
subprocess.run(sh, shell=True, input=psd_stream, check=True)
p = run(["railstore", "merge", "-o", "live/survey.h5", "live/shard.h5"])
t.ok(p.returncode == 1 and "different content; nothing merged" in
     p.stderr.decode(), "other peaks under the same psd: a conflict",
     p.stderr.decode())

# The channels of one file share its digest: no warning of "the same
# recording under two paths" (issue 23.11); a copy of the file under
# another path is warned of, for each channel, against that channel.
os.makedirs("multi/copy")
run(["railsynth", "-c", "3", "-d", "2", "-s", "41", "--full-scale", "1",
     "--noise", "0.05", "multi/three.wav"], expect=0)
shutil.copy("multi/three.wav", "multi/copy/three.wav")
run(["railwelch", "-q", "-o", "multi/a.h5", "multi/three.wav"], expect=0)
run(["railwelch", "-q", "-o", "multi/b.h5", "multi/copy/three.wav"],
    expect=0)
p = run(["railstore", "merge", "-o", "multi/survey.h5", "multi/a.h5"])
t.ok(p.returncode == 0 and p.stderr.decode() ==
     "railstore: multi/a.h5: 3 records added, 0 already there\n",
     "three channels of one file: merged without a warning",
     p.stderr.decode())
p = run(["railstore", "merge", "-o", "multi/survey.h5", "multi/b.h5"])
warned = re.findall(r"record (copy/three/ch\d): warning: same source_sha256 "
                    r"as record (three/ch\d) ", p.stderr.decode())
t.ok(p.returncode == 0 and warned == [("copy/three/ch%d" % i,
                                       "three/ch%d" % i) for i in (1, 2, 3)],
     "a copy of it: one warning per channel, against the same channel",
     p.stderr.decode())

# A source outside the store's folder: its absolute path, never "..".
os.makedirs("out")
n = names(["-o", "out/s.h5", "runs/run01.wav"])
absname = os.path.realpath("runs/run01.wav")[1:-len(".wav")] + "/ch1"
t.ok(n == [absname] and ".." not in n[0], "-o out/s.h5 runs/run01.wav: "
     "the absolute form", n)
n = names(["-o", "runs/r.h5", "runs/run01.wav"])
t.ok(n == ["run01/ch1"], "a source in the store's folder: its stem", n)
n = names(["-o", "runs/r.h5", os.path.abspath("runs") + "/../runs/run01.wav"])
with h5py.File("runs/r.h5", "r") as f:
    got = records(f)
t.ok(n == ["run01/ch1"] and got == ["run01/ch1"],
     "the same file by another path: the same record", [n, got])

# Standard input: stdin-<first 8 hex of the content's sha256>.
data = open("a/run.wav", "rb").read()
p = run(["railwelch", "-q", "-o", "in.h5", "-"], input=data, expect=0)
b = parse_stream(p.stdout.decode())[0]
h = hashlib.sha256(data).hexdigest()
t.ok(b.record == "stdin-%s/ch1" % h[:8] and b.meta["source_sha256"] == h,
     "stdin named by its content", b.record)
p = run(["railwelch", "-q", "-o", "in.h5", "-"], input=data, expect=0)
with h5py.File("in.h5", "r") as f:
    t.ok(records(f) == [b.record], "stdin again: replaced", records(f))

# railpeaks -o run in another folder, on a stream that names no store: the
# canonical source_path railwelch streams keeps peaks and matches (stored by
# a railmatch run from here) in one record.
os.makedirs("elsewhere", exist_ok=True)
sh = "%s -q runs/run03.wav | (cd elsewhere && %s -o e.h5) | %s -o elsewhere/e.h5 " \
     "--speed 60km/h > /dev/null" % (W, P, M)
p = subprocess.run(sh, shell=True, stderr=subprocess.PIPE)
with h5py.File("elsewhere/e.h5", "r") as f:
    got = records(f)
    t.ok(p.returncode == 0 and len(got) == 1 and
         sorted(f["records/" + got[0]]) == ["matches", "peaks", "predictions"],
         "tools in two folders, one store: one record with peaks and matches",
         "%s %s" % (got, p.stderr.decode()))

# The store is refused when it is not one, and railwelch says so.
open("notes.txt", "w").write("hello\n")
p = run(["railwelch", "-o", "notes.txt", "runs/run01.wav"])
t.ok(p.returncode == 1 and b"notes.txt" in p.stderr and
     open("notes.txt").read() == "hello\n",
     "railwelch -o on a text file: error, file untouched", p.stderr.decode())
t.done()
