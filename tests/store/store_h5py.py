"""The store as h5py sees it: layout, attribute types, units, dimension
scales, bit-exact data, names, replacement, refusals, parallel writers with
a reader, merge and pack (rail-store(5))."""

import hashlib
import os
import re
import subprocess
import sys
import tempfile
import threading

import h5py
import numpy as np

from railtest import Tap, parse_stream, run, tool
from storegen import (MATCH_COLS, PEAK_COLS, all_objects, matches_block,
                      peaks_block, psd_block, psd_data, records, same_bits,
                      touch)

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_h5py.")
os.chdir(tmp)
for p, c in [("a/run01.wav", b"one"), ("b/run01.wav", b"two"),
             ("runs/run02.wav", b"three")]:
    touch(p, c)

stream = (psd_block("run01/ch1", "a/run01.wav", 1) +
          psd_block("run01/ch1", "b/run01.wav", 2) +
          psd_block("run02/ch1", "runs/run02.wav", 3) +
          peaks_block("run02/ch1", "runs/run02.wav", 4) +
          matches_block("run02/ch1", "runs/run02.wav", 5))
p = run(["railstore", "put", "s.h5"], input=stream)
t.ok(p.returncode == 0, "railstore put", p.stderr.decode())
out = parse_stream(p.stdout)
names = [b.record for b in out]
t.ok(names == ["a/run01/ch1", "b/run01/ch1"] + ["runs/run02/ch1"] * 3,
     "names: the path from the store's folder, for tables too", names)
t.ok(all(b.meta.get("store") == os.path.join(os.path.realpath(tmp), "s.h5")
         for b in out), "the stream names the store by its absolute path")

# Read from elsewhere: the external links are relative to the index.
store = os.path.join(tmp, "s.h5")
os.chdir("/")
f = h5py.File(store, "r")
t.ok(f.attrs["conventions"] == "rail-store 1", "conventions")
t.ok(f.attrs["software"] == "railtools" and "version" in f.attrs,
     "software and version")
t.ok(records(f) == sorted(names[:3]), "records through the index",
     records(f))


def string_attr_ok(obj, name):
    tid = obj.attrs.get_id(name).get_type()
    space = obj.attrs.get_id(name).get_space()
    return (isinstance(tid, h5py.h5t.TypeStringID) and tid.is_variable_str()
            and tid.get_cset() == h5py.h5t.CSET_UTF8
            and space.get_simple_extent_type() == h5py.h5s.SCALAR)


bad = []
for o in all_objects(f):
    for k in o.attrs:
        if k in ("DIMENSION_LIST", "REFERENCE_LIST"):
            continue
        v = o.attrs[k]
        if isinstance(v, (str, bytes)) or k in ("CLASS", "NAME"):
            if k in ("CLASS", "NAME"):
                continue  # HDF5's dimension-scale attributes
            if not string_attr_ok(o, k):
                bad.append(o.name + "@" + k)
t.ok(not bad, "every string attribute is scalar variable-length UTF-8", bad)

r = f["records/runs/run02/ch1"]
want = hashlib.sha256(b"three").hexdigest()
t.ok(r.attrs["source"] == "runs/run02.wav", "record source as given")
t.ok(r.attrs["source_sha256"] == want, "source_sha256 of the file")
t.ok(r.attrs["source_path"] == os.path.realpath(tmp + "/runs/run02.wav"),
     "source_path canonical")
ints = ["channel", "n_samples"]
floats = ["fs_hz", "start_s", "end_s", "speed_mps"]
t.ok(all(np.issubdtype(type(r.attrs[k]), np.integer) for k in ints),
     "channel, n_samples are integers")
t.ok(all(np.issubdtype(type(r.attrs[k]), np.floating) for k in floats),
     "fs_hz, start_s, end_s, speed_mps are doubles")
t.ok(r.attrs["speed_mps"] == 60 / 3.6 and r.attrs["fs_hz"] == 10000.0,
     "numbers exact")
t.ok(re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", r.attrs["created"])
     is not None, "created in UTC ISO 8601", r.attrs["created"])

g = r["psd"]
for k in ["window", "nperseg", "noverlap", "nfft", "detrend", "average",
          "n_segments", "enbw_hz", "dof", "unit", "scaling", "confidence",
          "speed"]:
    t.ok(k in g.attrs, "psd attribute %s" % k)
t.ok(g.attrs["nperseg"] == 2048 and np.issubdtype(type(g.attrs["nperseg"]),
     np.integer), "nperseg integer")
t.ok(g.attrs["enbw_hz"] == 7.32421875 * 1.0000000000001, "enbw_hz exact")
t.ok(g.attrs["speed"] == "60km/h", "user metadata kept as text")
t.ok(h5py.h5ds.is_scale(g["freq_hz"].id), "freq_hz is a dimension scale")
for c in ["psd", "psd_lo", "psd_hi"]:
    d = g[c]
    t.ok(len(d.dims[0]) == 1 and d.dims[0][0].name == g["freq_hz"].name,
         "%s has freq_hz attached as its axis" % c)
data = psd_data(3)
t.ok(all(same_bits(g[c][()], data[:, j]) for j, c in
         enumerate(["freq_hz", "psd", "psd_lo", "psd_hi"])),
     "stored PSD equals the streamed one bit for bit")
t.ok(g["psd"].compression is None and g["psd"].chunks is None,
     "a PSD of 1025 bins is stored contiguous, not compressed")
# A long table (65536 values or more) is chunked and compressed.
os.chdir(tmp)
touch("long.wav", b"long")
p = run(["railstore", "put", "long.h5"],
        input=psd_block("long/ch1", "long.wav", 6, n=70000))
with h5py.File("long.h5", "r") as lf:
    d = lf["records/long/ch1/psd/psd"]
    t.ok(p.returncode == 0 and d.compression == "gzip" and d.shuffle and
         d.chunks is not None and
         same_bits(d[()], psd_data(6, 70000)[:, 1]),
         "a table of 70000 rows: chunked, deflate+shuffle, exact",
         p.stderr.decode())
os.chdir("/")
t.ok([g[c].attrs["units"] for c in ["freq_hz", "psd"]] ==
     ["Hz", "m2 s-4 Hz-1"], "units of the psd datasets")

pk = r["peaks"]
t.ok(sorted(pk) == sorted(PEAK_COLS), "peaks: one dataset per column")
t.ok(all(pk[c].ndim == 1 and len(pk[c]) == 4 for c in pk), "peaks 1-D")
t.ok(pk.attrs["band_lo_hz"] == 400.0 and pk.attrs["n_peaks"] == 4,
     "peaks parameters")
m = r["matches"]
t.ok(sorted(m) == sorted(MATCH_COLS), "matches: one dataset per column")
t.ok(m.attrs["param_EI"] == 6420000.0 and m.attrs["param_s"] == 2e8 / 3,
     "model parameters as attributes of matches")
t.ok(m.attrs["tolerance"] == "max(2 bins, 3%)", "text parameters kept")
missing = [o.name for o in all_objects(f) if isinstance(o, h5py.Dataset)
           and "units" not in o.attrs]
t.ok(not missing, "every dataset has units", missing)
f.close()
os.chdir(tmp)

# Export gives the blocks back, and railpeaks reads them.
p = run(["railstore", "export", "s.h5", "runs/run02/ch1", "psd"], expect=0)
e = parse_stream(p.stdout)
t.ok(len(e) == 1 and e[0].table == "psd" and e[0].record == "runs/run02/ch1",
     "export one table")
src = parse_stream(psd_block("run02/ch1", "runs/run02.wav", 3))[0]
t.ok(same_bits(e[0].array(), src.array()), "export bit for bit")
t.ok(e[0].units == src.units and e[0].columns == src.columns,
     "export columns and units")
diff = [k for k, v in src.meta.items() if k not in ("table", "record")
        and not (e[0].meta.get(k) == str(v) or
                 (k in e[0].meta and float(e[0].meta[k]) == float(v)))]
t.ok(not diff, "export keeps every metadata value", diff)
p = run(["railstore", "export", "s.h5", "runs/run02/ch1"], expect=0)
t.ok([b.table for b in parse_stream(p.stdout)] == ["psd", "peaks", "matches"],
     "export of a record: all its tables in order")
p = run(["railstore", "export", "-a", "s.h5", "psd"], expect=0)
t.ok(len(parse_stream(p.stdout)) == 3, "export -a psd: every record")
if os.path.exists(tool("railpeaks")):
    a = run(["railpeaks", "--no-store"], input=psd_block(
        "run02/ch1", "runs/run02.wav", 3), expect=0)
    b = subprocess.run("%s export s.h5 runs/run02/ch1 psd | %s --no-store" % (
        tool("railstore"), tool("railpeaks")), shell=True,
        stdout=subprocess.PIPE)
    pa, pb = parse_stream(a.stdout)[0], parse_stream(b.stdout)[0]
    t.ok(b.returncode == 0 and same_bits(pa.array(), pb.array()),
         "export | railpeaks finds the same peaks as the original stream")

# ls
p = run(["railstore", "ls", "s.h5"], expect=0)
lines = p.stdout.decode().splitlines()
t.ok(lines[-1] == "runs/run02/ch1\truns/run02.wav\t1\tpsd,peaks,matches",
     "ls: name, source, channel, tables", lines)

# A re-run replaces the record and drops its derived tables.
p = run(["railstore", "put", "s.h5"], input=psd_block(
    "run02/ch1", "runs/run02.wav", 30), expect=0)
with h5py.File("s.h5", "r") as f:
    t.ok(len(records(f)) == 3, "re-run: still three records")
    g = f["records/runs/run02/ch1"]
    t.ok(list(g) == ["psd"], "re-run: peaks and matches gone")
    t.ok(same_bits(g["psd/psd"][()], psd_data(30)[:, 1]), "re-run: new data")

# A file that is not a store is refused and left as it was.
touch("notes.h5", b"my notes, not HDF5\n")
p = run(["railstore", "put", "notes.h5"], input=psd_block(
    "x/ch1", "a/run01.wav", 1))
t.ok(p.returncode == 1 and p.stderr.decode().startswith(
    "railstore: notes.h5: not an HDF5 file"), "non-HDF5 store refused",
    p.stderr.decode())
t.ok(open("notes.h5", "rb").read() == b"my notes, not HDF5\n" and
     not os.path.exists("notes.h5.d"), "and left untouched")
with h5py.File("plain.h5", "w") as h:
    h["x"] = [1.0]
before = open("plain.h5", "rb").read()
p = run(["railstore", "put", "plain.h5"], input=psd_block(
    "x/ch1", "a/run01.wav", 1))
t.ok(p.returncode == 1 and b"not a railtools store" in p.stderr,
     "HDF5 file without conventions refused", p.stderr.decode())
t.ok(open("plain.h5", "rb").read() == before, "and left untouched")
p = run(["railstore", "put", "notes.h5/s.h5"], input=psd_block(
    "x/ch1", "a/run01.wav", 1))
t.ok(p.returncode == 1 and b"notes.h5" in p.stderr, "unwritable path named",
     p.stderr.decode())
if os.geteuid() != 0:
    os.makedirs("ro", exist_ok=True)
    os.chmod("ro", 0o555)
    p = run(["railstore", "put", "ro/s.h5"], input=psd_block(
        "x/ch1", "a/run01.wav", 1))
    t.ok(p.returncode == 1 and b"ro/s.h5" in p.stderr,
         "read-only folder: error with the path", p.stderr.decode())

# Four writers at once, and a reader reading all along: nothing lost.
for w in range(4):
    with open("chunk%d.txt" % w, "w") as fh:
        for i in range(12):
            fh.write(psd_block("w%d_%02d/ch1" % (w, i), "w%d_%02d.wav" % (w, i),
                               100 * w + i, n=257))
stop = threading.Event()
read_errors = []
reads = [0]


def reader():
    while not stop.is_set():
        try:
            with h5py.File("par.h5", "r") as h:
                for name in records(h):
                    h["records/" + name + "/psd/psd"][()]
            reads[0] += 1
        except FileNotFoundError:
            pass
        except Exception as ex:  # any other failure is a finding
            read_errors.append(repr(ex))


th = threading.Thread(target=reader)
th.start()
procs = [subprocess.Popen([tool("railstore"), "put", "par.h5", "chunk%d.txt" %
                           w], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE) for w in range(4)]
errs = [pp.communicate()[1] for pp in procs]
stop.set()
th.join()
t.ok(all(pp.returncode == 0 for pp in procs), "4 parallel writers succeed",
     b"".join(errs).decode())
with h5py.File("par.h5", "r") as h:
    got = records(h)
    t.ok(len(got) == 48, "48 records, none lost", len(got))
    t.ok(all(same_bits(h["records/w%d_%02d/ch1/psd/psd" % (w, i)][()],
                       psd_data(100 * w + i, 257)[:, 1])
             for w in range(4) for i in range(12)), "each with its own data")
t.ok(not read_errors, "a reader during the writes never fails (%d reads)" %
     reads[0], read_errors[:3])

# Merge: shards into one survey, repeatable, conflicts refused.
run(["railstore", "put", "sh1.h5"], input=psd_block(
    "m1/ch1", "m1.wav", 11) + psd_block("m2/ch1", "m2.wav", 12), expect=0)
run(["railstore", "put", "sh2.h5"], input=psd_block(
    "m2/ch1", "m2.wav", 12) + psd_block("m3/ch1", "m3.wav", 13), expect=0)
p = run(["railstore", "merge", "-o", "all.h5", "sh1.h5", "sh2.h5"], expect=0)
t.ok(b"sh2.h5: 1 records added, 1 already there" in p.stderr,
     "merge: the shared record counted once", p.stderr.decode())
p = run(["railstore", "merge", "-o", "all.h5", "sh1.h5", "sh2.h5"], expect=0)
with h5py.File("all.h5", "r") as h:
    t.ok(records(h) == ["m1/ch1", "m2/ch1", "m3/ch1"],
         "merge twice: same three records", records(h))
    t.ok(same_bits(h["records/m3/ch1/psd/psd"][()], psd_data(13)[:, 1]),
         "merged data bit for bit")
run(["railstore", "put", "sh3.h5"], input=psd_block(
    "m2/ch1", "m2.wav", 99), expect=0)
p = run(["railstore", "merge", "-o", "all.h5", "sh3.h5"])
t.ok(p.returncode == 1 and b"conflicts with record m2/ch1" in p.stderr,
     "conflicting record refused with a clear message", p.stderr.decode())

# Pack: one self-contained file with the same layout.
p = run(["railstore", "pack", "-o", "packed.h5", "s.h5"], expect=0)
os.rename("s.h5.d", "s.h5.d.away")
with h5py.File("packed.h5", "r") as h:
    ext = []
    h.visit(lambda n: ext.append(n) if isinstance(
        h.get(n, getlink=True), h5py.ExternalLink) else None)
    t.ok(not ext and records(h) == sorted(names[:3]),
         "packed: no external links, every record", ext)
    t.ok(same_bits(h["records/runs/run02/ch1/psd/psd"][()], psd_data(30)[:, 1]),
         "packed data bit for bit, without the record files")
    t.ok(h.attrs["layout"] == "packed", "packed layout attribute")
os.rename("s.h5.d.away", "s.h5.d")
p = run(["railstore", "check", "s.h5"], expect=0)
t.ok(b"3 records, 0 damaged" in p.stdout, "check", p.stdout.decode())

t.done()
