"""The store keeps its records whole and its names and listings sound
(the findings of its acceptance review, each with the property it broke):
export -a TABLE reports a damaged record (not a silent skip); new peaks
drop the record's stale matches; names and string attributes never hold
bytes that are not UTF-8 under a UTF-8 label; check does not call the file
of a damaged record a stray; ls keeps its tab-separated columns."""

import os
import re
import shutil
import subprocess
import tempfile

import h5py

from railtest import Tap, parse_stream, run, tool
from storegen import block, peaks_block, psd_block, records

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_integrity.")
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
         ["psd", "peaks", "matches", "predictions"], "psd, peaks and matches stored",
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
    t.ok(p.returncode == 0 and list(r) == ["psd", "peaks", "matches", "predictions"] and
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

# 3. Bytes that are not UTF-8: escaped in names, not labelled UTF-8.
os.makedirs("u")
os.chdir("u")
bad = b"mesure_\xe9t\xe9.wav"
good = "mesure_\u00e9t\u00e9.wav".encode()
synth(os.fsdecode(bad))
synth(os.fsdecode(good), "-s", "2")
p = run(["railwelch", "-q", "-o", "s.h5", os.fsdecode(bad),
         os.fsdecode(good)], expect=0)
names = [b.record for b in parse_stream(p.stdout.decode("utf-8", "replace"))]
t.ok(names == ["mesure_%E9t%E9/ch1", "mesure_\u00e9t\u00e9/ch1"],
     "railwelch streams the escaped name and the UTF-8 one", names)


def cset(obj, name):
    return obj.attrs.get_id(name).get_type().get_cset()


with h5py.File("s.h5", "r") as f:
    keys = list(f["records"])
    t.ok(set(keys) == {"mesure_%E9t%E9", "mesure_\u00e9t\u00e9"} and
         all(isinstance(k, str) for k in keys),
         "group names: %XX for bytes that are not UTF-8, UTF-8 kept as is",
         [repr(k) for k in keys])
    r = f["records/" + names[0]] if names[0] in f["records"] else \
        f["records"][bad[:-4]]["ch1"]
    # h5py reads every variable-length string attribute as str, decoding
    # bytes that are not UTF-8 as surrogate escapes: encode them back.
    src, sp = (r.attrs[k].encode("utf-8", "surrogateescape")
               for k in ("source", "source_path"))
    t.ok(src == bad and sp == os.fsencode(os.path.realpath(os.fsdecode(bad)))
         and cset(r, "source") == h5py.h5t.CSET_ASCII and
         cset(r, "source_path") == h5py.h5t.CSET_ASCII,
         "a source that is not UTF-8: its bytes, with the ASCII charset",
         [repr(src), repr(sp)])
    t.ok(cset(r, "source_sha256") == h5py.h5t.CSET_UTF8 and
         cset(r, "created") == h5py.h5t.CSET_UTF8,
         "the record's other strings are still UTF-8")
    g = f["records/mesure_\u00e9t\u00e9/ch1"]
    t.ok(g.attrs["source"] == os.fsdecode(good) and
         cset(g, "source") == h5py.h5t.CSET_UTF8,
         "a UTF-8 source: a UTF-8 string", repr(g.attrs["source"]))
    ok = []
    f.visit(lambda n: ok.append(n) if not isinstance(n, str) else None)
    t.ok(not ok, "every link name decodes as UTF-8", ok)
p = run(["railstore", "export", "s.h5", "mesure_%E9t%E9/ch1", "psd"])
t.ok(p.returncode == 0 and b"\n# source: " + bad + b"\n" in p.stdout,
     "export gives the source's bytes back")
p = run(["railwelch", "-q", "-o", "s.h5", os.fsdecode(bad)], expect=0)
with h5py.File("s.h5", "r") as f:
    t.ok(len(f["records"]) == 2, "the same source again: replaced")
# A name kept from the stream (no source) must be UTF-8.
p = run(["railstore", "put", "s.h5"], input=block(
    "summary", "camp\xe9", {}, ["x"], ["1"], [[1.0]]).encode("latin-1"))
t.ok(p.returncode == 1 and b"UTF-8" in p.stderr and
     p.stderr.startswith(b"railstore: s.h5: "),
     "a record name from the stream that is not UTF-8: refused",
     p.stderr.decode(errors="replace"))
os.chdir(tmp)

# 4. check: the file of a damaged record is not a stray.
os.makedirs("c")
os.chdir("c")
synth("a.wav")
synth("b.wav", "-s", "2")
run(["railwelch", "-q", "-o", "s.h5", "a.wav", "b.wav"], expect=0)
with open("s.h5.d/a/ch1.h5", "r+b") as fh:
    fh.truncate(3000)
# The records have a psd alone (railwelch -o): each readable one is also
# named incomplete, on a line of its own.
PSD_ONLY = ("railstore: s.h5: record b/ch1: incomplete: a psd without "
            "peaks or matches (its pipeline was interrupted: run it again on "
            "the record's source)\n")
p = run(["railstore", "check", "s.h5"])
full = p.stderr.decode()
err = full.replace(PSD_ONLY, "")
t.ok(p.returncode == 1 and full.count(PSD_ONLY) == 1 and
     re.fullmatch(r"railstore: s\.h5: record a/ch1: [^\n]+\n", err) and
     err.count("s.h5") == 1 + err.count("s.h5.d") and
     b"2 records, 1 damaged" in p.stdout,
     "check of a truncated record: one message, no stray, no repeats",
     err)
os.remove("s.h5.d/a/ch1.h5")
p = run(["railstore", "check", "s.h5"])
err = p.stderr.decode()
t.ok(p.returncode == 1 and PSD_ONLY in err and
     re.fullmatch(r"railstore: s\.h5: record a/ch1: [^\n]+\n",
                  err.replace(PSD_ONLY, "")),
     "check of a missing record file: one message", err)
run(["railwelch", "-q", "-o", "s.h5", "a.wav"], expect=0)
shutil.copy("s.h5.d/a/ch1.h5", "s.h5.d/a/ch2.h5")
p = run(["railstore", "check", "s.h5"])
err = p.stderr.decode()
t.ok(p.returncode == 0 and PSD_ONLY in err and re.fullmatch(
     r"railstore: s\.h5: a/ch2\.h5: note: file not in the index [^\n]+\n",
     err.replace(PSD_ONLY, "").replace(PSD_ONLY.replace("b/", "a/"), "")),
     "a real stray is still a note, exit 0", err)
os.chdir(tmp)

# 5. ls keeps four tab-separated columns whatever the names and sources.
os.makedirs("l")
os.chdir("l")
synth("a\tb.wav")
synth("x%y.wav", "-s", "2")
synth(os.fsdecode(bad), "-s", "3")
run(["railwelch", "-q", "-o", "s.h5", "a\tb.wav", "x%y.wav",
     os.fsdecode(bad)], expect=0)
run(["railstore", "put", "s.h5"], input=psd_block(
    "y/ch1", "a.wav\tsecond", 1), expect=0)
p = run(["railstore", "ls", "s.h5"], expect=0)
lines = p.stdout.split(b"\n")[:-1]
t.ok(len(lines) == 4 and all(l.count(b"\t") == 3 for l in lines),
     "ls: one line of four fields per record", lines)
rows = sorted(l.split(b"\t") for l in lines)
t.ok(rows == [[b"a%09b/ch1", b"a%09b.wav", b"1", b"psd"],
              [b"a/ch1", b"a.wav%09second", b"1", b"psd"],
              [b"mesure_%E9t%E9/ch1", b"mesure_%E9t%E9.wav", b"1", b"psd"],
              [b"x%25y/ch1", b"x%25y.wav", b"1", b"psd"]],
     "ls: names as they are; control bytes, % and bytes that are not UTF-8 "
     "in sources as %XX", rows)
for n in [r[0] for r in rows]:
    p = run(["railstore", "export", "s.h5", os.fsdecode(n), "psd"])
    t.ok(p.returncode == 0, "ls's name %s exports" % os.fsdecode(n),
         p.stderr.decode())
# Names never hold a tab: escaped from a source, refused from a stream.
p = run(["railstore", "put", "s.h5"], input=block(
    "summary", "camp\taign", {}, ["x"], ["1"], [[1.0]]))
t.ok(p.returncode == 1 and b"control" in p.stderr,
     "a record name with a tab (no source): refused", p.stderr.decode())
p = run(["railstore", "put", "s.h5"], input=block(
    "peaks\tx", "a/ch1", {"source": "a\tb.wav", "channel": 1}, ["x"], ["1"],
    [[1.0]]))
t.ok(p.returncode == 1 and b"table" in p.stderr,
     "a table name with a tab: refused", p.stderr.decode())
t.done()
