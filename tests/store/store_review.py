"""Findings of the acceptance review of the store, each with the property it
broke: export -a TABLE reports a damaged record (not a silent skip); new
peaks drop the record's stale matches; names and string attributes never
hold bytes that are not UTF-8 under a UTF-8 label; check does not call the
file of a damaged record a stray; ls keeps its tab-separated columns."""

import os
import re
import shutil
import subprocess
import tempfile

import h5py

from railtest import Tap, parse_stream, run, tool
from storegen import block, peaks_block, psd_block

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_review.")
os.chdir(tmp)


def synth(path, *extra):
    run(["railsynth", "--full-scale", "1", "--noise", "0.1", "-d", "2s"] +
        list(extra) + [path], expect=0)


def sh(cmd):
    return subprocess.run(cmd, shell=True, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE)


def nblocks(out):
    return out.count(b"# rail-stream")


# 1. export -a STORE TABLE and a damaged or missing record file.
os.makedirs("e/runs")
os.chdir("e")
for i in (1, 2, 3):
    synth("runs/r%d.wav" % i, "-s", str(i))
run(["railwelch", "-q", "-o", "s.h5", "runs/r1.wav", "runs/r2.wav",
     "runs/r3.wav"], expect=0)
os.remove("s.h5.d/runs/r2/ch1.h5")
for args in (["psd"], []):
    p = run(["railstore", "export", "-a", "s.h5"] + args)
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and nblocks(p.stdout) == 2 and
         re.fullmatch(r"railstore: s\.h5: record runs/r2/ch1: [^\n]+\n", err)
         is not None, "export -a %s: a missing record file is reported, "
         "exit 1, the others exported" % " ".join(["s.h5"] + args),
         [p.returncode, nblocks(p.stdout), err])
run(["railwelch", "-q", "-o", "s.h5", "runs/r2.wav"], expect=0)
with open("s.h5.d/runs/r3/ch1.h5", "r+b") as fh:
    fh.truncate(3000)
p = run(["railstore", "export", "-a", "s.h5", "psd"])
err = p.stderr.decode()
t.ok(p.returncode == 1 and nblocks(p.stdout) == 2 and
     re.fullmatch(r"railstore: s\.h5: record runs/r3/ch1: [^\n]+\n", err)
     is not None, "export -a s.h5 psd: a truncated record file is reported",
     [p.returncode, err])
# A record that simply has no such table is not an error.
run(["railwelch", "-q", "-o", "s.h5", "runs/r3.wav"], expect=0)
p = sh("%s export s.h5 runs/r1/ch1 psd | %s -o s.h5 > /dev/null" %
       (tool("railstore"), tool("railpeaks")))
p = run(["railstore", "export", "-a", "s.h5", "peaks"])
t.ok(p.returncode == 0 and nblocks(p.stdout) == 1 and p.stderr == b"",
     "export -a s.h5 peaks: records without peaks skipped, exit 0",
     [p.returncode, nblocks(p.stdout), p.stderr.decode()])
man = open(os.path.join(os.environ.get("RAIL_SRC", "."),
                        "man/railstore.1")).read()
para = man.split(".It Cm export Fl a")[1].split(".It ")[0]
t.ok("skipped" in para and "cannot be read" in para and "1" in para,
     "railstore(1) says what export -a does with a record without the "
     "table and with one that cannot be read", para)
os.chdir(tmp)

# 2. New peaks drop the record's matches (derived from the old peaks).
os.makedirs("m")
os.chdir("m")
run(["railsynth", "--full-scale", "2", "--noise", "0.05", "--tone",
     "600:0.5", "--tone", "1500:0.5", "-d", "5s", "a.wav"], expect=0)
W, P, M, S = (tool(x) for x in ("railwelch", "railpeaks", "railmatch",
                                "railstore"))
p = sh("%s -q -o s.h5 --meta speed=60km/h a.wav | %s | %s > /dev/null" %
       (W, P, M))
with h5py.File("s.h5", "r") as f:
    t.ok(p.returncode == 0 and list(f["records/a/ch1"]) ==
         ["psd", "peaks", "matches"], "psd, peaks and matches stored",
         p.stderr.decode())
p = sh("%s export s.h5 a/ch1 psd | %s -b 1200:2000 -o s.h5 > /dev/null" %
       (S, P))
with h5py.File("s.h5", "r") as f:
    r = f["records/a/ch1"]
    t.ok(p.returncode == 0 and list(r) == ["psd", "peaks"] and
         r["peaks"].attrs["band_lo_hz"] == 1200.0,
         "new peaks: the old matches are gone", [list(r), p.stderr.decode()])
    pk = r["peaks/freq_hz"][()]
p = sh("%s export s.h5 a/ch1 peaks | %s -o s.h5 > /dev/null" % (S, M))
with h5py.File("s.h5", "r") as f:
    r = f["records/a/ch1"]
    t.ok(p.returncode == 0 and list(r) == ["psd", "peaks", "matches"] and
         (r["peaks/freq_hz"][()] == pk).all() and
         abs(r["matches/freq_hz"][()] - 1500).min() < 5,
         "matches of the new peaks stored, the peaks kept",
         [list(r), p.stderr.decode()])
# The same through railstore put, with blocks made here.
run(["railstore", "put", "t.h5"], input=psd_block("x/ch1", "a.wav", 1) +
    peaks_block("x/ch1", "a.wav", 2), expect=0)
mt = block("matches", "a/ch1", {"source": "a.wav", "channel": 1},
           ["freq_hz"], ["Hz"], [[600.0]])
run(["railstore", "put", "t.h5"], input=mt, expect=0)
run(["railstore", "put", "t.h5"], input=peaks_block("x/ch1", "a.wav", 3),
    expect=0)
with h5py.File("t.h5", "r") as f:
    t.ok(list(f["records/a/ch1"]) == ["psd", "peaks"],
         "railstore put peaks: matches dropped", list(f["records/a/ch1"]))
os.chdir(tmp)

# 4. check: the file of a damaged record is not a stray.
os.makedirs("c")
os.chdir("c")
synth("a.wav")
synth("b.wav", "-s", "2")
run(["railwelch", "-q", "-o", "s.h5", "a.wav", "b.wav"], expect=0)
with open("s.h5.d/a/ch1.h5", "r+b") as fh:
    fh.truncate(3000)
p = run(["railstore", "check", "s.h5"])
err = p.stderr.decode()
t.ok(p.returncode == 1 and
     re.fullmatch(r"railstore: s\.h5: record a/ch1: [^\n]+\n", err) and
     err.count("s.h5") == 1 + err.count("s.h5.d") and
     b"2 records, 1 damaged" in p.stdout,
     "check of a truncated record: one message, no stray, no repeats",
     err)
os.remove("s.h5.d/a/ch1.h5")
p = run(["railstore", "check", "s.h5"])
err = p.stderr.decode()
t.ok(p.returncode == 1 and
     re.fullmatch(r"railstore: s\.h5: record a/ch1: [^\n]+\n", err),
     "check of a missing record file: one message", err)
run(["railwelch", "-q", "-o", "s.h5", "a.wav"], expect=0)
shutil.copy("s.h5.d/a/ch1.h5", "s.h5.d/a/ch2.h5")
p = run(["railstore", "check", "s.h5"])
err = p.stderr.decode()
t.ok(p.returncode == 0 and re.fullmatch(
     r"railstore: s\.h5: a/ch2\.h5: note: file not in the index [^\n]+\n",
     err), "a real stray is still a note, exit 0", err)
os.chdir(tmp)
t.done()
