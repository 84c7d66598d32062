"""Issue 12's hostile and faulty conditions around the store, each with the
property it broke: clean-up never reaches outside the store (1); a store
moved, renamed or reached through a symlink keeps working and a write never
reports a record that cannot be read back (2); a stream's "store" line can
only add to an existing store and to a record whose stored parent table the
block came from (3, 14); a cycle in the index ends (7); ls reads no column
and a dataset that claims more than its file holds is refused before it is
allocated (8); export reads a record from one open file while a writer
replaces it (12); export -a to a full device stops at the first failed
write (17); a killed pack -o OUT leaves no OUT.tmp-PID for ever (13); a
full disk inside a record file is exit status 1, not a crash (4); long
non-ASCII names can be stored (15)."""

import fcntl
import glob
import os
import shutil
import signal
import subprocess
import tempfile
import threading
import time

import h5py

from railtest import Tap, parse_stream, run, tool
from storegen import peaks_block, psd_block, records, touch

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_hostile.")
os.chdir(tmp)


def synth(path, seed):
    run(["railsynth", "--full-scale", "1", "--noise", "0.1", "-d", "2s",
         "-s", str(seed), path], expect=0)


def skip(desc):
    t.n += 1
    print("ok %d - # SKIP %s" % (t.n, desc))


def sh(cmd, env=None):
    return subprocess.run(cmd, shell=True, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, env=env)


def readable(store):
    """Every record of store, with h5py following the index's links: the
    record name -> length of its psd (None when it cannot be read)."""
    out = {}
    with h5py.File(store, "r") as f:
        for n in records(f):
            try:
                out[n] = len(f["records/" + n + "/psd/psd"])
            except (KeyError, OSError):
                out[n] = None
    return out


for i in (1, 2, 3):
    synth("r%d.wav" % i, i)

# 1. A symlinked .tmp: the clean-up must not delete the files it points to.
os.makedirs("victim")
for k in range(3):
    with open("victim/precious%d.txt" % k, "w") as fh:
        fh.write("keep me\n")
run(["railwelch", "-q", "-o", "a.h5", "r1.wav"], expect=0)
shutil.rmtree("a.h5.d/.tmp")
os.symlink(os.path.abspath("victim"), "a.h5.d/.tmp")
p = run(["railwelch", "-q", "-o", "a.h5", "r2.wav"])
t.ok(sorted(os.listdir("victim")) ==
     ["precious0.txt", "precious1.txt", "precious2.txt"],
     "1: a symlinked STORE.d/.tmp: nothing outside the store is deleted",
     os.listdir("victim"))
t.ok(p.returncode == 1 and b"symbolic link" in p.stderr,
     "1: the store is refused with a message, exit 1",
     [p.returncode, p.stderr.decode()])
t.ok(list(readable("a.h5")) == ["r1/ch1"],
     "1: the refused store is as it was")
# The same for STORE.d itself, and for a folder of someone else's.
os.remove("a.h5.d/.tmp")
os.makedirs("a.h5.d/.tmp")
os.rename("a.h5.d", "elsewhere.d")
os.symlink("elsewhere.d", "a.h5.d")
p = run(["railwelch", "-q", "-o", "a.h5", "r2.wav"])
t.ok(p.returncode == 1 and b"symbolic link" in p.stderr,
     "1: a symlinked STORE.d is refused", [p.returncode, p.stderr.decode()])
os.remove("a.h5.d")
os.rename("elsewhere.d", "a.h5.d")
if os.geteuid() == 0:
    os.chown("a.h5.d/.tmp", 12345, 12345)
    p = run(["railwelch", "-q", "-o", "a.h5", "r2.wav"])
    t.ok(p.returncode == 1 and b"belongs to user 12345" in p.stderr,
         "1: a .tmp owned by another user is refused",
         [p.returncode, p.stderr.decode()])
    os.chown("a.h5.d/.tmp", 0, 0)
else:
    skip("1: a .tmp owned by another user (needs root to chown)")
p = run(["railwelch", "-q", "-o", "a.h5", "r2.wav"])
t.ok(p.returncode == 0 and sorted(readable("a.h5")) == ["r1/ch1", "r2/ch1"],
     "1: with plain private folders the store works again",
     p.stderr.decode())

# 2. A store renamed as a pair.
run(["railwelch", "-q", "-o", "s.h5", "r1.wav", "r2.wav"], expect=0)
os.makedirs("moved")
for f in ("r1.wav", "r2.wav", "r3.wav"):
    shutil.copy(f, "moved/" + f)
os.rename("s.h5", "moved/c.h5")
os.rename("s.h5.d", "moved/c.h5.d")
os.chdir("moved")
p = run(["railstore", "ls", "c.h5"])
t.ok(p.returncode == 0 and p.stdout.count(b"\n") == 2 and p.stderr == b"",
     "2: railstore ls on a renamed store", [p.returncode, p.stderr.decode()])
p = run(["railstore", "export", "c.h5", "r1/ch1", "psd"])
t.ok(p.returncode == 0 and len(parse_stream(p.stdout.decode())[0].rows)
     > 100, "2: railstore export on a renamed store",
     [p.returncode, p.stderr.decode()])
p = run(["railwelch", "-q", "-o", "c.h5", "r1.wav", "r3.wav"])
t.ok(p.returncode == 0, "2: railwelch -o into the renamed store",
     p.stderr.decode())
got = readable("c.h5")
t.ok(sorted(got) == ["r1/ch1", "r2/ch1", "r3/ch1"] and
     None not in got.values(),
     "2: after a write, h5py reads every record of the renamed store "
     "(links name c.h5.d)", got)
with h5py.File("c.h5", "r") as f:
    fns = sorted(f["records/" + n.rsplit("/", 1)[0]].get(
        "ch1", getlink=True).filename for n in records(f))
t.ok(all(fn.startswith("c.h5.d/") for fn in fns),
     "2: every link is relative to the index's folder, by its new name", fns)
p = run(["railstore", "check", "c.h5"])
t.ok(p.returncode == 0, "2: railstore check: nothing damaged",
     p.stdout.decode() + p.stderr.decode())
# A copy of the pair beside its original, which then changes: the copy is
# read from its own folder (its links still name the original's, which
# HDF5 follows while it is there), until a write relinks it.
run(["railwelch", "-q", "-o", "o.h5", "r1.wav", "r2.wav"], expect=0)
shutil.copy("o.h5", "k.h5")
shutil.copytree("o.h5.d", "k.h5.d")
run(["railwelch", "-q", "--nperseg", "512", "-o", "o.h5", "r1.wav",
     "r2.wav"], expect=0)
p = run(["railstore", "export", "k.h5", "r1/ch1", "psd"])
b = parse_stream(p.stdout.decode())
t.ok(p.returncode == 0 and b and b[0].meta.get("nperseg") == "2048",
     "2: a copied pair is read from its own folder, not the original's",
     [p.returncode, b[0].meta.get("nperseg") if b else None])
with open("k.h5.d/r2/ch1.h5", "r+b") as fh:
    fh.truncate(2000)
p = run(["railstore", "check", "k.h5"])
t.ok(p.returncode == 1 and b"1 damaged" in p.stdout + p.stderr,
     "2: railstore check of the copy checks the copy's files",
     (p.stdout + p.stderr).decode())
p = run(["railwelch", "-q", "-o", "k.h5", "r2.wav"])
with h5py.File("k.h5", "r") as f:
    fns = sorted(f["records/" + n.rsplit("/", 1)[0]].get(
        "ch1", getlink=True).filename for n in records(f))
    nps = [f["records/" + n + "/psd"].attrs["nperseg"] for n in records(f)]
t.ok(p.returncode == 0 and all(fn.startswith("k.h5.d/") for fn in fns) and
     nps == [2048, 2048] and
     run(["railstore", "check", "k.h5"]).returncode == 0,
     "2: a write into the copy relinks it: h5py then reads the copy too",
     (p.returncode, p.stderr.decode(), fns, nps))
# Reached through a symlink (and a symlinked pair elsewhere).
os.chdir(tmp)
os.makedirs("links")
os.symlink(os.path.abspath("moved/c.h5"), "links/l.h5")
p = run(["railwelch", "-q", "-o", "links/l.h5", "moved/r2.wav"])
t.ok(p.returncode == 0 and os.path.islink("links/l.h5") and
     not os.path.exists("links/l.h5.d"),
     "2: a write through a symlinked index keeps the link and forks no "
     "store", [p.returncode, p.stderr.decode(), os.listdir("links")])
# The store key names the store as every tool does (rail_store_abspath):
# the real index, not the link.
blocks = parse_stream(p.stdout.decode())
pk = run(["railpeaks", "-o", "links/l.h5"], input=p.stdout)
real = os.path.realpath("moved/c.h5")
t.ok(len(blocks) == 1 and blocks[0].meta.get("store") == real and
     [b.meta.get("store") for b in parse_stream(pk.stdout.decode())] ==
     [real], "2: railwelch's and railpeaks' store key through the symlink: "
     "the real index", [[b.meta.get("store") for b in blocks],
                        pk.stderr.decode()])
p = run(["railstore", "ls", "links/l.h5"])
t.ok(p.returncode == 0 and p.stdout.count(b"\n") == 3,
     "2: railstore ls through the symlink", p.stderr.decode())
got = readable("moved/c.h5")
t.ok(sorted(got) == ["r1/ch1", "r2/ch1", "r3/ch1"] and
     None not in got.values(), "2: the real store has every record", got)
os.symlink(os.path.abspath("moved/c.h5.d"), "links/c.h5.d")
os.symlink(os.path.abspath("moved/c.h5"), "links/c.h5")
got = readable("links/c.h5")
t.ok(None not in got.values() and len(got) == 3,
     "2: h5py reads a store linked as a pair", got)
os.symlink("missing.h5", "links/dangling.h5")
p = run(["railwelch", "-q", "-o", "links/dangling.h5", "r1.wav"])
t.ok(p.returncode == 1 and not os.path.exists("links/missing.h5") and
     os.path.islink("links/dangling.h5"),
     "2: a dangling symlink as the store is refused, not replaced",
     [p.returncode, p.stderr.decode()])

# 3 and 14. The stream chooses the store.
os.makedirs("p")
os.chdir("p")
for i in (1, 2):
    shutil.copy(os.path.join(tmp, "r%d.wav" % i), "r%d.wav" % i)
p = sh("%s -q --meta speed=30m/s -o s.h5 r1.wav r2.wav | %s | %s > out.txt"
       % (tool("railwelch"), tool("railpeaks"), tool("railmatch")))
with h5py.File("s.h5", "r") as f:
    tabs = {n: sorted(f["records/" + n]) for n in records(f)}
t.ok(p.returncode == 0 and tabs == {
    "r1/ch1": ["matches", "peaks", "predictions", "psd"],
    "r2/ch1": ["matches", "peaks", "predictions", "psd"]},
    "3: railwelch -o s.h5 | railpeaks | railmatch stores all four tables",
    [p.returncode, p.stderr.decode(), tabs])
psd = run(["railwelch", "-q", "r1.wav"]).stdout.decode()
other = os.path.abspath("other.h5")
hostile = psd.replace("# record:", "# store: %s\n# record:" % other, 1)
p = run(["railpeaks"], input=hostile)
t.ok(p.returncode == 1 and not os.path.exists(other) and
     not os.path.exists(other + ".d") and b"no such store" in p.stderr,
     "3: a stream naming a store that does not exist creates nothing, "
     "exit 1", [p.returncode, p.stderr.decode()])
# A stream naming another store: its records are not the stream's.
os.makedirs("q")
synth("q/r1.wav", 9)
run(["railwelch", "-q", "-o", "q/t.h5", "q/r1.wav"], expect=0)
sh("%s export q/t.h5 r1/ch1 psd | %s -o q/t.h5 >/dev/null" %
   (tool("railstore"), tool("railpeaks")))
p = sh("%s -q --meta speed=30m/s q/r1.wav | %s --no-store | %s --speed 30 "
       "-o q/t.h5 > /dev/null" % (tool("railwelch"), tool("railpeaks"),
                                  tool("railmatch")))
with h5py.File("q/t.h5", "r") as f:
    before = sorted(f["records/r1/ch1"])
theirs = os.path.abspath("q/t.h5")
forged = sh("%s -q --nperseg 512 q/r1.wav" % tool("railwelch")).stdout
forged = forged.decode().replace("# record:", "# store: %s\n# record:" %
                                 theirs, 1)
p = run(["railpeaks"], input=forged)
with h5py.File("q/t.h5", "r") as f:
    after = sorted(f["records/r1/ch1"])
    nps = f["records/r1/ch1/psd"].attrs["nperseg"]
    npk = f["records/r1/ch1/peaks"].attrs.get("nperseg", nps)
t.ok(p.returncode == 1 and after == before and b"not the one" in p.stderr,
     "3/14: peaks of another psd are not stored over the record's peaks "
     "and its matches stay", [p.returncode, p.stderr.decode(), before,
                              after])
t.ok(nps == npk, "14: the stored peaks come from the stored psd (nperseg "
     "%s, %s)" % (nps, npk))
# The same psd again (an export of the store's own) gives peaks.
p = run(["railstore", "export", "q/t.h5", "r1/ch1", "psd"])
text = p.stdout.decode().replace("# record:", "# store: %s\n# record:" %
                                 theirs, 1)
p = run(["railpeaks", "-o", "q/t.h5"], input=text)
t.ok(p.returncode == 0, "14: replaying the stored psd with -o stores its "
     "peaks (the same psd)", p.stderr.decode())
os.chdir(tmp)

# 7. A cycle in the index: a hard link of a group to an ancestor.
os.makedirs("cyc")
os.chdir("cyc")
shutil.copy(os.path.join(tmp, "r1.wav"), "r1.wav")
run(["railwelch", "-q", "-o", "s.h5", "r1.wav"], expect=0)
with h5py.File("s.h5", "r+") as f:
    g = f.require_group("records/loop")
    g["back"] = f["records"]
    g["root"] = f["/"]
for args in (["ls"], ["check"], ["export", "-a"]):
    try:
        p = run(["railstore"] + args + ["s.h5"], timeout=20)
        res = (p.returncode, p.stdout.count(b"\n"), p.stderr.decode())
    except subprocess.TimeoutExpired:
        res = "no end in 20 s"
    ok = res != "no end in 20 s" and res[0] == 0
    if args == ["ls"]:
        ok = ok and res[1] == 1
    t.ok(ok, "7: railstore %s on an index with a cycle ends, each record "
         "once" % " ".join(args), res)
try:
    p = run(["railstore", "merge", "-o", "m.h5", "s.h5"], timeout=20)
    res = (p.returncode, p.stderr.decode())
except subprocess.TimeoutExpired:
    res = "no end in 20 s"
t.ok(res != "no end in 20 s" and res[0] == 0 and
     list(readable("m.h5")) == ["r1/ch1"],
     "7: merge of an index with a cycle ends", res)
os.chdir(tmp)

# 8. A small record file whose dataset claims 2^28 doubles.
os.makedirs("big")
os.chdir("big")
shutil.copy(os.path.join(tmp, "r1.wav"), "r1.wav")
run(["railwelch", "-q", "-o", "s.h5", "r1.wav"], expect=0)
with h5py.File("s.h5.d/r1/ch1.h5", "r+") as f:
    del f["psd/psd_hi"]
    f["psd"].create_dataset("psd_hi", shape=(2 ** 28,), dtype="f8")
size = os.path.getsize("s.h5.d/r1/ch1.h5")
t0 = time.monotonic()
p = run(["railstore", "ls", "s.h5"], timeout=60)
dt = time.monotonic() - t0
t.ok(p.returncode == 0 and p.stdout.startswith(b"r1/ch1\t") and dt < 5,
     "8: ls of a %d-byte record claiming 2^28 doubles: attributes only "
     "(%.1f s)" % (size, dt), [p.returncode, p.stderr.decode()])
t0 = time.monotonic()
p = run(["railstore", "export", "s.h5", "r1/ch1", "psd"], timeout=60)
dt = time.monotonic() - t0
t.ok(p.returncode == 1 and b"declares 268435456 values" in p.stderr and
     dt < 5, "8: export refuses it before allocating (%.1f s)" % dt,
     [p.returncode, p.stderr.decode()])
os.chdir(tmp)

# 12. export S REC while a writer replaces the record: one version, whole.
os.makedirs("race")
os.chdir("race")
touch("r.wav", b"race")


def version_blocks(k):
    return (psd_block("r/ch1", "r.wav", k, n=257, extra={"version": k}) +
            peaks_block("r/ch1", "r.wav", k).replace(
                "# columns:", "# version: %d\n# columns:" % k, 1))


run(["railstore", "put", "s.h5"], input=version_blocks(1), expect=0)
stop = threading.Event()


def writer():
    k = 2
    while not stop.is_set():
        run(["railstore", "put", "s.h5"], input=version_blocks(k))
        k += 1


th = threading.Thread(target=writer)
th.start()
bad = []
n = 0
t_end = time.monotonic() + 6
while time.monotonic() < t_end and len(bad) < 3:
    p = run(["railstore", "export", "s.h5", "r/ch1"])
    n += 1
    if p.returncode != 0:
        bad.append(p.stderr.decode())
        continue
    vs = {b.table: b.meta.get("version") for b in
          parse_stream(p.stdout.decode())}
    if "psd" not in vs or len(set(vs.values())) != 1:
        bad.append(vs)
stop.set()
th.join()
t.ok(not bad, "12: %d exports during replacements: each whole, of one "
     "version" % n, bad)
os.chdir(tmp)

# 17. export -a to a full device: one message, not one per table.
if os.path.exists("/dev/full"):
    with open("/dev/full", "wb") as full:
        p = subprocess.run([tool("railstore"), "export", "-a",
                            "moved/c.h5"], stdout=full,
                           stderr=subprocess.PIPE)
    lines = p.stderr.decode().splitlines()
    t.ok(p.returncode == 1 and len(lines) == 1 and
         lines[0].startswith("railstore: stdout: ") and
         "No space left on device" in lines[0],
         "17: export -a > /dev/full stops at the first failed write, "
         "with one message", [p.returncode, lines])
else:
    skip("17: no /dev/full")

# 13. A killed railstore pack -o OUT: its OUT.tmp-PID goes at the next pack.
os.makedirs("pk")
os.chdir("pk")
text = "".join(psd_block("p%03d/ch1" % i, "p%03d.wav" % i, i, n=257)
               for i in range(300))
run(["railstore", "put", "s.h5"], input=text, expect=0)
killed = None
for attempt in range(5):
    p = subprocess.Popen([tool("railstore"), "pack", "-o", "o.h5", "s.h5"],
                         stderr=subprocess.DEVNULL)
    tmpname = "o.h5.tmp-%d" % p.pid
    t_end = time.monotonic() + 10
    while not os.path.exists(tmpname) and p.poll() is None and \
            time.monotonic() < t_end:
        time.sleep(0.001)
    p.send_signal(signal.SIGKILL)
    p.wait()
    if os.path.exists(tmpname) and not os.path.exists("o.h5"):
        killed = tmpname
        break
    rm = [f for f in ("o.h5",) + tuple(glob.glob("o.h5.tmp-*"))]
    for f in rm:
        os.remove(f)
# A live pack's file (locked) must stay; a dead one's (unlocked) goes.
with open("o.h5.tmp-1", "w") as live:
    fcntl.flock(live, fcntl.LOCK_EX)
    p = run(["railstore", "pack", "-o", "o.h5", "s.h5"])
    left = sorted(glob.glob("o.h5.tmp-*"))
    t.ok(p.returncode == 0 and left == ["o.h5.tmp-1"],
         "13: pack -o OUT removes a dead pack's OUT.tmp-PID (%s) and keeps "
         "a live one's" % (killed or "killed too late: none left"),
         [p.returncode, p.stderr.decode(), left])
with h5py.File("o.h5", "r") as f:
    t.ok(len(records(f)) == 300, "13: the packed store is whole")
os.chdir(tmp)

# 15. Long non-ASCII names: 30 and 80 CJK characters (90 and 240 bytes).
os.makedirs("cjk")
os.chdir("cjk")
for k in (30, 80):
    name = "\u6e2c" * k
    shutil.copy(os.path.join(tmp, "r1.wav"), name + ".wav")
    p = sh("%s -q -o s.h5 %s.wav | %s > /dev/null" % (
        tool("railwelch"), name, tool("railpeaks")))
    with h5py.File("s.h5", "r") as f:
        ok = name + "/ch1" in records(f) and \
            sorted(f["records/%s/ch1" % name]) == ["peaks", "psd"]
    files = [os.path.join(d, x) for d, _, fs in os.walk("s.h5.d")
             for x in fs]
    t.ok(p.returncode == 0 and ok and
         all(len(os.path.basename(x).encode()) <= 200 for x in files),
         "15: a source named by %d CJK characters (%d bytes) is stored, "
         "its record file within 200 bytes" % (k, 3 * k),
         [p.returncode, p.stderr.decode(), files])
t.ok(any("\u6e2c" * 30 in x for x in os.listdir("s.h5.d")),
     "15: valid UTF-8 stays as it is on disk", os.listdir("s.h5.d"))
os.chdir(tmp)

# 4. A disk that fills up while a record file is written: a small tmpfs,
# filled to leave less room than a record needs, at several margins.
os.makedirs("full")
m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=512k", "tmpfs",
                    "full"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
if m.returncode != 0:
    skip("4: cannot mount a small tmpfs (%s); needs root" %
         m.stderr.decode().strip())
    skip("4: (store still whole)")
else:
    # Under the sanitizers a full disk is checked for leaks too: HDF5
    # never writes a record or an index at close (rail_store_h5close_write),
    # so no failed close leaves it holding a file.
    pack_env = dict(os.environ)
    pack_env["ASAN_OPTIONS"] = ":".join(
        o for o in (pack_env.get("ASAN_OPTIONS"), "detect_leaks=0") if o)
    try:
        run(["railwelch", "-q", "-o", "full/s.h5", "r1.wav"], expect=0)
        codes = []
        for free in (4, 12, 20, 28, 36, 44, 60, 80, 96, 128):
            st = os.statvfs("full")
            fill = st.f_bavail * st.f_frsize - free * 1024
            with open("full/fill", "wb") as fh:
                if fill > 0:
                    fh.write(b"\0" * fill)
            p = run(["railwelch", "-q", "-o", "full/s.h5", "r2.wav"])
            codes.append((free, p.returncode, p.stderr.decode()[-200:]))
            q = sh("%s -q -o full/s.h5 r1.wav | %s > /dev/null" %
                   (tool("railwelch"), tool("railpeaks")))
            codes.append((free, q.returncode, q.stderr.decode()[-200:]))
            # A new store: its index is made on the full disk too (this
            # crashed with SIGSEGV at exit, HDF5 closing it a second time).
            shutil.rmtree("full/n.h5.d", ignore_errors=True)
            if os.path.exists("full/n.h5"):
                os.remove("full/n.h5")
            p = run(["railwelch", "-q", "--nperseg", "8192", "-o",
                     "full/n.h5", "r1.wav"])
            codes.append((free, p.returncode, p.stderr.decode()[-200:]))
            # A packed copy (HDF5 writes it on disk itself: its room is
            # reserved first; this crashed with SIGSEGV too).  HDF5 1.10
            # leaks 520 bytes when it cannot create the file for want of
            # room (its on-disk driver): only this run is spared the leak
            # check.
            p = run(["railstore", "pack", "-o", "full/p.h5", "full/s.h5"],
                    env=pack_env)
            codes.append((free, p.returncode, p.stderr.decode()[-200:]))
            if os.path.exists("full/p.h5"):
                os.remove("full/p.h5")
            os.remove("full/fill")
        t.ok(all(c in (0, 1) for _, c, _ in codes) and
             any(c == 1 for _, c, _ in codes),
             "4: a full disk while storing: exit 1 with a message, never "
             "a crash", codes)
        t.ok(all("No space left on device" in e for _, c, e in codes
                 if c == 1),
             "4: the message gives the system's reason", codes)
        for s_ in ("full/s.h5", "full/n.h5"):
            if os.path.exists(s_):
                p = run(["railstore", "check", s_])
                t.ok(p.returncode == 0, "4: %s is whole afterwards" % s_,
                     p.stdout.decode() + p.stderr.decode())
            else:
                t.ok(True, "4: %s was never made (no room)" % s_)
        p = run(["railwelch", "-q", "-o", "full/n.h5", "r1.wav"])
        t.ok(p.returncode == 0, "4: with room again, the new store is "
             "written", p.stderr.decode())
    finally:
        subprocess.run(["umount", "full"])
t.done()
