"""railwelch -o into a pipe (issue 16).  Its records are passed on a group
at a time, once stored; the output the next tool has not read yet waits in
memory, not the analysis, and the next tool is not kept waiting for a
whole group when it has nothing to read.  Each check fails on a railwelch
that blocks on its output (a reader busy elsewhere then stops the store at
the first group) or that stores its first group only when it is full."""

import os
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

# 2. A reader that waits for its first block: it gets it long before a
# group of 64 is full (the group is stored at once when the reader has
# nothing to read, the first time, and afterwards once it has waited 16
# times what the last group took).
p = subprocess.Popen(command(["railwelch", "-q", "-o", "c.h5"] + files),
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
first = p.stdout.readline()
atfirst = nrecords("c.h5")
rest, err = p.communicate()
t.ok(first == b"# rail-stream 1\n" and 1 <= atfirst < 40,
     "a waiting reader gets its first record while the store holds few",
     "stored when it came: %d of %d" % (atfirst, N))
t.ok(p.returncode == 0 and nrecords("c.h5") == N and
     len(parse_stream(first + rest)) == N,
     "and every record after it", (p.returncode, err[-300:]))

# 3. A reader that leaves after one line, with SIGPIPE ignored: railwelch
# stops promptly (status 1, no message for a closed pipe) and the store
# stays whole: every record it holds reads back.
p = subprocess.Popen(command(["railwelch", "-q", "-o", "d.h5"] + files),
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                     preexec_fn=lambda: signal.signal(signal.SIGPIPE,
                                                      signal.SIG_IGN))
p.stdout.readline()
p.stdout.close()
try:
    err = p.stderr.read()
    st = p.wait(timeout=600 if slow else 60)
except subprocess.TimeoutExpired:
    p.kill()
    st, err = None, b"still running"
chk = run(["railstore", "check", "d.h5"])
t.ok(st in (0, 1) and err == b"" and chk.returncode == 0,
     "a reader that leaves: railwelch ends quietly, the store checks",
     (st, err[-300:], chk.stdout[-300:], chk.stderr[-300:]))
t.done()
