#!/usr/bin/python3
"""The store's cost in the pipeline (issue 16), measured side by side in one
run: railwelch | railpeaks | railmatch on 200 pass-bys (10 s, 24-bit,
10 kHz, one channel) without a store, into a store, and as two writers
under xargs -P 2 against one; then a store of 10,000 records: 200 more
stored into it against into a new store, and reading it (railstore ls,
railstore export -a, h5py).  Wall time and CPU time (user + system of the
children) are printed; the machine may be shared, so the CPU time is the
steadier figure.  Then what HDF5 alone costs a record of the store's
layout (bench/store/floor.c, built here against each build's librail.a),
beside the analysis.  Give a reference build (e.g. of the previous
commit) to print its figures beside these for the same inputs.

    /usr/bin/python3 bench/store/pipeline.py [BUILD] [REF_BUILD] [-n 200]
        [--records 10000] [--repeat 3]
"""

import argparse
import glob
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

ap = argparse.ArgumentParser()
ap.add_argument("build", nargs="?", default="build")
ap.add_argument("ref", nargs="?")
ap.add_argument("-n", type=int, default=200, help="pass-bys")
ap.add_argument("--records", type=int, default=10000)
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--keep", help="work folder to keep (and reuse)")
a = ap.parse_args()
builds = [os.path.abspath(a.build)] + ([os.path.abspath(a.ref)] if a.ref
                                         else [])
work = a.keep or tempfile.mkdtemp(prefix="bench_store.")
os.makedirs(work, exist_ok=True)
os.chdir(work)


def label(b):
    """A build's name in the tables: its folder and the one above."""
    return "/".join(b.rstrip("/").split("/")[-2:])[-21:]


def t(b, name):
    return os.path.join(b, "tools", name)


def clock(cmd):
    """(wall s, cpu s) of a shell command."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.monotonic()
    p = subprocess.run(cmd, shell=True, stderr=subprocess.PIPE)
    w1 = time.monotonic()
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit("bench: %s: exit %d\n%s" % (cmd, p.returncode,
                                             p.stderr.decode()[-2000:]))
    return w1 - w0, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def best(cmd, before=None):
    """The fastest of a.repeat runs (wall, cpu), before() each time."""
    out = []
    for _ in range(a.repeat):
        if before:
            before()
        out.append(clock(cmd))
    return min(out, key=lambda x: x[0]), min(out, key=lambda x: x[1])


def rm(*paths):
    for p in paths:
        shutil.rmtree(p, ignore_errors=True)
        if os.path.exists(p):
            os.remove(p)


os.makedirs("runs", exist_ok=True)
for i in range(1, a.n + 1):
    f = "runs/p%03d.wav" % i
    if not os.path.exists(f):
        subprocess.run([t(builds[0], "railsynth"), "-E", "pcm24",
                        "--full-scale", "10", "-d", "10s", "-r", "10kHz",
                        "-s", str(i), "--noise", "0.1", "--tone", "120:1",
                        "--hum", "0.05", "--dc", "0.01", f], check=True)
half = (a.n + 1) // 2
print("pipeline, %d pass-bys (best of %d; wall s / cpu s)" % (a.n, a.repeat))
print("%-34s" % "" + "".join("%22s" % label(b) for b in builds))
rows = {}


def pipe_of(b):
    return ("%s -q --meta speed=30m/s {O} {F} | %s | %s > /dev/null" %
            (t(b, "railwelch"), t(b, "railpeaks"), t(b, "railmatch")))


for b in builds:
    pipe = pipe_of(b)
    r = {}
    r["no store"] = best(pipe.format(O="", F="runs/*.wav"))
    r["store"] = best(pipe.format(O="-o s.h5", F="runs/*.wav"),
                      lambda: rm("s.h5", "s.h5.d"))
    xargs = ("ls runs/*.wav | xargs -P {P} -n %d sh -c '%s' sh" %
             (half, pipe.format(O="-o x.h5", F='"$@"')))
    r["store, 1 writer (xargs -P 1)"] = best(xargs.format(P=1),
                                             lambda: rm("x.h5", "x.h5.d"))
    r["store, 2 writers (xargs -P 2)"] = best(xargs.format(P=2),
                                              lambda: rm("x.h5", "x.h5.d"))
    rows[b] = r
for k in rows[builds[0]]:
    print("%-34s" % k + "".join("%11.2f /%8.2f" % (rows[b][k][0][0],
                                                   rows[b][k][1][1])
                                for b in builds))
# What HDF5 alone costs a record of this layout (bench/store/floor.c): the
# tables of each record of the no-store pipeline's output, made in files
# that stay in memory, once and staged as the pipeline stores them; beside
# the no-store pipeline's CPU time a record, measured again now.
floor = {}
src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(
    __file__))))
for b in builds:
    exe = os.path.join(work, "floor_%d" % builds.index(b))
    fsrc = os.path.join(src, "bench", "store", "floor.c")
    if not os.path.exists(os.path.join(b, "lib", "librail.a")) or \
            not os.path.exists(fsrc):
        continue
    hdf = subprocess.run(["pkg-config", "--cflags", "--libs", "hdf5"],
                         stdout=subprocess.PIPE, check=True).stdout.split()
    # lib/ holds the headers of an older tree, lib/*/ those of the layers.
    inc = ["-I" + d for d in [os.path.join(src, "lib")] +
           glob.glob(os.path.join(src, "lib", "*", ""))]
    cc = subprocess.run(["cc", "-O2", "-o", exe, fsrc] + inc +
                        ["-I" + b, os.path.join(b, "lib", "librail.a")] +
                        [x.decode() for x in hdf] + ["-lhdf5_hl", "-lm"],
                        stderr=subprocess.PIPE)
    if cc.returncode != 0:
        print("bench: floor.c does not build against %s:\n%s" %
              (b, cc.stderr.decode()[-1000:]))
        continue
    pipe = ("%s -q --meta speed=30m/s runs/*.wav | tee fl_w.txt | %s | "
            "tee fl_p.txt | %s > fl_m.txt" % (t(b, "railwelch"),
                                               t(b, "railpeaks"),
                                               t(b, "railmatch")))
    subprocess.run(pipe, shell=True, check=True)
    subprocess.run("cat fl_w.txt fl_p.txt fl_m.txt > fl_all.txt",
                   shell=True, check=True)
    out = subprocess.run([exe, "fl_all.txt", str(max(a.repeat, 3))],
                         stdout=subprocess.PIPE, check=True).stdout.decode()
    nostore = best(pipe_of(b).format(O="", F="runs/*.wav"))[1][1] / a.n
    once = float(out.split("once ")[1].split(",")[0]) / 1e3
    staged = float(out.split("staged ")[1].split()[0]) / 1e3
    floor[b] = (once, staged, nostore)
print("\nHDF5 alone (floor.c), cpu ms a record, beside the pipeline's "
      "analysis")
print("%-34s" % "" + "".join("%22s" % label(b) for b in builds))
for i, name in enumerate(("the records' tables, one file each",
                          "the same staged, as stored",
                          "analysis (pipeline, no store)")):
    print("%-34s" % name + "".join(
        "%22s" % ("%.2f" % (1e3 * floor[b][i]) if b in floor else "-")
        for b in builds))
for b in builds:
    if b in floor:
        print("%s: HDF5 alone / analysis %.2f (once) %.2f (staged)" % (
            label(b), floor[b][0] / floor[b][2], floor[b][1] / floor[b][2]))
for b in builds:
    r = rows[b]
    print("%s: store / no store %.2f (wall) %.2f (cpu); 1 writer / 2 "
          "writers %.2f (wall)" % (
              label(b), r["store"][0][0] / r["no store"][0][0],
              r["store"][1][1] / r["no store"][1][1],
              r["store, 1 writer (xargs -P 1)"][0][0] /
              r["store, 2 writers (xargs -P 2)"][0][0]))

# Reading a store of a.records records, made by each build from one stream
# of psd blocks (the sources need not exist: names are lexical), so that
# each is read in the layout it writes.
one = subprocess.run([t(builds[0], "railwelch"), "-q", "runs/p001.wav"],
                     stdout=subprocess.PIPE, check=True).stdout.decode()
if not os.path.exists("big.txt"):
    with open("big.txt", "w") as fh:
        for i in range(a.records):
            fh.write(one.replace("runs/p001.wav", "big/r%05d.wav" % i)
                     .replace("runs/p001/ch1", "big/r%05d/ch1" % i))
made = []
for i, b in enumerate(builds):
    s = "big%d.h5" % i
    if not os.path.exists(s):
        made.append(clock("%s put %s big.txt > /dev/null" %
                          (t(b, "railstore"), s)))
    else:
        made.append((float("nan"), float("nan")))
# SPEC 6: a record costs about as much in a store of a.records records as
# in an empty one.  200 new records (fresh names each run) by one
# railstore put, into a new store and into the big one.
add = {}
for i, b in enumerate(builds):
    for where, s in (("new", "small%d.h5" % i), ("big", "big%d.h5" % i)):
        runs = []
        for k in range(a.repeat):
            fn = "add%d_%s_%d.txt" % (i, where, k)
            with open(fn, "w") as fh:
                for j in range(200):
                    fh.write(one.replace("runs/p001.wav",
                                         "add%d/a%03d.wav" % (k, j))
                             .replace("runs/p001/ch1",
                                      "add%d/a%03d/ch1" % (k, j)))
            if where == "new":
                rm(s, s + ".d")
            runs.append(clock("%s put %s %s > /dev/null" %
                              (t(b, "railstore"), s, fn)))
        add[(b, where)] = (min(r[0] for r in runs), min(r[1] for r in runs))
walk = ("/usr/bin/python3 -c \"import h5py\n"
        "def w(g):\n"
        "    for k in g:\n"
        "        x = g[k]\n"
        "        if 'created' in x.attrs: x['psd/psd'][()]\n"
        "        else: w(x)\n"
        "w(h5py.File('%s', 'r')['records'])\"")
print("\nreading a store of %d records (best of %d; wall s / cpu s)" %
      (a.records, a.repeat))
print("%-34s" % "" + "".join("%22s" % label(b) for b in builds))
print("%-34s" % "(writing it: railstore put)" +
      "".join("%11.2f /%8.2f" % m for m in made))
print("%-34s" % "200 more, into a new store" +
      "".join("%11.2f /%8.2f" % add[(b, "new")] for b in builds))
print("%-34s" % ("200 more, into this store") +
      "".join("%11.2f /%8.2f" % add[(b, "big")] for b in builds))
for name, cmd in [("railstore ls", "%s ls %s > /dev/null"),
                  ("railstore export -a", "%s export -a %s > /dev/null"),
                  ("h5py: every record's psd", None)]:
    res = [best(cmd % (t(b, "railstore"), "big%d.h5" % i)) if cmd else
           best(walk % ("big%d.h5" % i)) for i, b in enumerate(builds)]
    print("%-34s" % name + "".join("%11.2f /%8.2f" % (w[0], c[1])
                                   for w, c in res))
for b in builds:
    print("%s: 200 records into %d / into a new store %.2f (cpu)" % (
        label(b), a.records, add[(b, "big")][1] / add[(b, "new")][1]))
if not a.keep:
    os.chdir("/")
    shutil.rmtree(work)
