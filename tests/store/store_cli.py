"""The store through the tools: railwelch -o | railpeaks | railmatch leaves
PSDs, peaks and matches in the store, the stored PSD is the streamed one bit
for bit, re-runs replace, same stems in two folders are two records, and
three pipelines at once lose nothing."""

import os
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
    t.ok(len(got) == 3 and "run01/ch1" in got and "run02/ch1" in got,
         "one record per source channel", got)
    t.ok(all(list(f["records/" + n]) == ["psd", "peaks", "matches"]
             for n in got), "each with psd, peaks and matches")
    t.ok([b.record for b in welch] == ["run01/ch1", "run02/ch1", got[0]]
         and got[0].startswith("run01-"),
         "railwelch streams the store's names", [b.record for b in welch])
    ok = True
    for b in welch:
        g = f["records/%s/psd" % b.record]
        for c in b.columns:
            ok = ok and same_bits(g[c][()], b.col(c))
    t.ok(ok, "stored PSDs equal the streamed ones bit for bit")
    t.ok(f["records/run02/ch1"].attrs["speed_mps"] == 60 / 3.6,
         "speed from --meta stored as speed_mps")
    pk = f["records/run02/ch1/peaks"]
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
    t.ok(p.returncode == 0 and list(f["records/run03/ch1"]) == ["psd"],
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
    t.ok(all(list(f["records/" + n]) == ["psd", "peaks", "matches"]
             for n in got), "no lost update: every record has all tables")

# The store is refused when it is not one, and railwelch says so.
open("notes.txt", "w").write("hello\n")
p = run(["railwelch", "-o", "notes.txt", "runs/run01.wav"])
t.ok(p.returncode == 1 and b"notes.txt" in p.stderr and
     open("notes.txt").read() == "hello\n",
     "railwelch -o on a text file: error, file untouched", p.stderr.decode())
t.done()
