"""railwelch -o into a pipe (issue 16).  Its records are passed on a group
at a time, once stored; the output the next tool has not read yet waits in
memory, not the analysis, and the next tool is not kept waiting for a
group when it has nothing to read.  Check 1 fails on a railwelch that
waits for its reader (the store then stops at the first group), check 4 on
one that stores its first group only when it is full or old; the others
check that nothing is lost, cut or reordered, and the exits."""

import os
import select
import shutil
import signal
import subprocess
import tempfile
import time

import h5py

from railtest import Tap, command, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_spool.")
os.chdir(tmp)
slow = bool(os.environ.get("RAIL_TOOL_WRAPPER"))

# 90 short pass-bys: more than a group (64), and more output (about 70 KB
# a block) than a pipe holds.
N = 90
os.mkdir("runs")
for i in range(N):
    run(["railsynth", "-d", "0.5", "-r", "10kHz", "-s", str(i + 1),
         "--full-scale", "1", "--tone", "700:0.1", "--noise", "0.01",
         "runs/r%02d.wav" % i], expect=0)
files = ["runs/r%02d.wav" % i for i in range(N)]


def nrecords(store):
    """Records in the store's index, read with h5py (0 while it is new)."""
    try:
        with h5py.File(store, "r") as f:
            n = 0
            stack = [f["records"]]
            while stack:
                g = stack.pop()
                for k in g:
                    x = g.get(k, getlink=True)
                    if isinstance(x, h5py.ExternalLink):
                        n += 1
                    elif isinstance(g[k], h5py.Group):
                        stack.append(g[k])
            return n
    except (OSError, KeyError):
        return 0


# 1. A reader that reads nothing until the store is complete: railwelch
# must store every record without waiting for it (it waited, before, as
# soon as a group's blocks filled the pipe).
p = subprocess.Popen(command(["railwelch", "-q", "-o", "a.h5"] + files),
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
limit = time.monotonic() + (600 if slow else 60)
while nrecords("a.h5") < N and p.poll() is None and \
        time.monotonic() < limit:
    time.sleep(0.05)
complete = nrecords("a.h5")
out, err = p.communicate()
t.ok(complete == N, "a reader that does not read yet: all %d records are "
     "stored before it reads" % N, "stored %d" % complete)
t.ok(p.returncode == 0 and err == b"", "railwelch then ends well",
     (p.returncode, err[-500:]))
# What it passed on is what it writes into a file, in order (the store's
# own name, in the store key, aside).
ref = run(["railwelch", "-q", "-o", "b.h5"] + files, expect=0).stdout
got, want = parse_stream(out), parse_stream(ref)
same = len(got) == len(want) == N and all(
    g.meta["record"] == w.meta["record"] and g.rows == w.rows and
    g.meta.get("store", "").endswith("a.h5") and
    w.meta.get("store", "").endswith("b.h5") and
    {k: v for k, v in g.meta.items() if k != "store"} ==
    {k: v for k, v in w.meta.items() if k != "store"}
    for g, w in zip(got, want))
t.ok(same, "every block passed on, whole and in order",
     "%d blocks, want %d" % (len(got), len(want)))

# 2. A reader that waits for its first block, while railwelch waits for
# its second input (standard input, still silent): the first record is
# stored and passed on at once, not when a group is full or a quarter of
# a second old (railwelch checks that only as it reads).
with open(files[1], "rb") as fh:
    wav = fh.read()
p = subprocess.Popen(command(["railwelch", "-q", "-o", "c.h5", files[0],
                              "-"]),
                     stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                     stderr=subprocess.PIPE)
ready, _, _ = select.select([p.stdout], [], [], 600 if slow else 20)
first = p.stdout.readline() if ready else b""
atfirst = nrecords("c.h5")
rest, err = p.communicate(input=wav, timeout=600 if slow else 60)
t.ok(first == b"# rail-stream 1\n" and atfirst == 1,
     "a waiting reader gets the first record at once",
     "first line %r, records stored then %d" % (first, atfirst))
t.ok(p.returncode == 0 and nrecords("c.h5") == 2 and
     len(parse_stream(first + rest)) == 2,
     "and the record after it", (p.returncode, err[-300:]))

# 3. Warnings on a standard error that is the same pipe (2>&1) come
# between whole blocks, with a reader too slow to keep the spool empty.
p = subprocess.Popen(command(["railwelch", "-o", "e.h5"] + files[:30] +
                             ["missing.wav"] + files[30:60]),
                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
time.sleep(0.5 if not slow else 5)
both, _ = p.communicate(timeout=600 if slow else 60)
lines = both.decode(errors="replace").split("\n")


def whole(x):
    """A data line of the psd: its four columns, each a number."""
    try:
        return len([float(v) for v in x.split("\t")]) == 4
    except ValueError:
        return False


warn = [x for x in lines if x.startswith("railwelch: ")]
cut = [x for x in lines if x and not x.startswith("#") and
       not x.startswith("railwelch: ") and not whole(x)]
nblocks = sum(1 for x in lines if x == "# rail-stream 1")
t.ok(p.returncode == 1 and any("missing.wav" in x for x in warn) and
     not cut and nblocks == 60,
     "2>&1: the messages come between whole blocks",
     "status %s, %d blocks, cut lines %r" % (p.returncode, nblocks, cut[:3]))

# A standard output left non-blocking (O_NONBLOCK on the pipe) by whoever
# made it: railwelch waits for the pipe, as for a blocking one, rather
# than failing with EAGAIN.
r, w = os.pipe()
os.set_blocking(w, False)
p = subprocess.Popen(command(["railwelch", "-q", "-o", "n.h5"] + files[:40]),
                     stdout=w, stderr=subprocess.PIPE)
os.close(w)
time.sleep(0.5 if not slow else 5)
with os.fdopen(r, "rb") as fh:
    got = fh.read()
err = p.communicate(timeout=600 if slow else 60)[1]
t.ok(p.returncode == 0 and err == b"" and len(parse_stream(got)) == 40,
     "a non-blocking standard output: waited for, nothing lost",
     (p.returncode, err[-300:]))

# 4. A reader that leaves after one line: railwelch ends quietly, killed
# by SIGPIPE, or with SIGPIPE ignored with status 1 and no message; the
# store stays whole: every record it holds reads back.
for ignore in (False, True):
    shutil.rmtree("d.h5.d", ignore_errors=True)
    if os.path.exists("d.h5"):
        os.remove("d.h5")
    p = subprocess.Popen(command(["railwelch", "-q", "-o", "d.h5"] + files),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=lambda: signal.signal(
                             signal.SIGPIPE, signal.SIG_IGN if ignore
                             else signal.SIG_DFL))
    p.stdout.readline()
    p.stdout.close()
    try:
        _, err = p.communicate(timeout=600 if slow else 60)
        st = p.returncode
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        st, err = None, b"still running"
    chk = run(["railstore", "check", "d.h5"])
    t.ok(st == (1 if ignore else -signal.SIGPIPE) and err == b"" and
         chk.returncode == 0,
         "a reader that leaves%s: railwelch ends quietly, the store checks"
         % (" (SIGPIPE ignored)" if ignore else ""),
         (st, err[-300:], chk.stdout[-300:], chk.stderr[-300:]))
t.done()
