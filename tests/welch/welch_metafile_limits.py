"""railwelch --meta-file at its bounds (issue 26 items 5 and 10).  A log
of 2,000,000 columns (20 MB) used to spin for over ten minutes in a
quadratic check for duplicate columns before the key limit was checked;
40,000 columns took 1.9 s.  Now the width is checked first (at most
4096 columns, as a text table) and duplicates are found by sorting, so
both fail at once with a message saying the limit; a duplicate pair far
apart in a header of 4096 columns is still found.  A cell longer than a
stream line holds (16 MiB, rail-stream(5)) used to make a stream that
railpeaks refuses, with exit 0; it is refused naming the log, the line
and the column, while the longest value that fits goes through; a value
that fits only unescaped is given the size it has escaped."""
import os
import subprocess
import tempfile

import numpy as np
import scipy.io.wavfile

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-metafile-limits-")
os.chdir(tmp)
fs = 10000
rng = np.random.default_rng(3)
scipy.io.wavfile.write("r01.wav", fs,
                       (0.1 * rng.standard_normal(fs)).astype(np.float32))
MAX_LINE = 16 << 20


class TimedOut:
    returncode = None
    stdout = b""
    stderr = b"timed out"


def welch(*args, timeout=60):
    try:
        return run(["railwelch", "--nperseg", "1024"] + list(args),
                   timeout=timeout)
    except subprocess.TimeoutExpired:
        return TimedOut()


# ---- wide headers fail at once ----
for ncols in (2000000, 40000):
    with open("wide.csv", "w") as f:
        f.write("file," + ",".join("c%d" % i for i in range(ncols - 1)) +
                "\n")
        f.write("r01.wav" + ",1" * (ncols - 1) + "\n")
    # A generous bound: the old check took minutes; this one, well under
    # a second.
    p = welch("--meta-file", "wide.csv", "r01.wav")
    t.ok(p.returncode == 2 and p.stdout == b"" and p.stderr.decode().startswith(
         "railwelch: --meta-file wide.csv: line 1: %d columns; a meta-file "
         "has at most 4096" % ncols), "%d distinct columns: refused at "
         "once, saying the limit" % ncols, p.stderr[:300])
# The widest log that is allowed, with a duplicate at either end.
names = ["c%d" % i for i in range(4095)]
with open("wide.csv", "w") as f:
    f.write("file," + ",".join(names) + "\n")
    f.write("r01.wav" + "".join(",%d" % i for i in range(4095)) + "\n")
p = welch("--meta-file", "wide.csv", "r01.wav")
b = parse_stream(p.stdout)
t.ok(p.returncode == 0 and len(b) == 1 and b[0].meta.get("c0") == "0" and
     b[0].meta.get("c4094") == "4094", "4096 columns: every key carried",
     p.stderr[:300])
names[4094] = "c1"
with open("wide.csv", "w") as f:
    f.write("file," + ",".join(names) + "\n")
    f.write("r01.wav" + ",1" * 4095 + "\n")
p = welch("--meta-file", "wide.csv", "r01.wav")
t.ok(p.returncode == 2 and p.stderr.decode().startswith(
     "railwelch: --meta-file wide.csv: line 1: column 'c1' twice"),
     "a duplicate 4093 columns apart is found", p.stderr[:300])

# ---- a value beyond a stream line ----
key = "note"
fits = MAX_LINE - len("# %s: " % key)
for n, ok in ((fits, True), (fits + 1, False)):
    with open("long.csv", "w") as f:
        f.write("# a log with a long note\nfile,speed [km/h],%s\n" % key)
        f.write("r01.wav,60,%s\n" % ("x" * n))
    p = welch("--meta-file", "long.csv", "r01.wav")
    if ok:
        b = parse_stream(p.stdout)
        q = run(["railpeaks"], input=p.stdout)
        t.ok(p.returncode == 0 and len(b) == 1 and len(b[0].meta[key]) == n
             and q.returncode == 0 and len(parse_stream(q.stdout)) == 1,
             "a value of %d bytes (the longest line): carried, and "
             "railpeaks reads it" % n, (p.stderr, q.stderr[:300]))
    else:
        t.ok(p.returncode == 2 and p.stdout == b"" and p.stderr.decode() ==
             "railwelch: --meta-file long.csv: line 3, column 'note': a "
             "value of %d bytes, longer than a stream line holds (%d "
             "bytes)\nTry 'railwelch --help' for more information.\n" %
             (n, MAX_LINE), "a value of %d bytes: refused, naming the log, "
             "the line and the column" % n, p.stderr[:300])
# Escapes count: 6 MiB of '%' is 18 MiB written (each '%' as %25), and
# the message gives the size the stream counts, not the 6 MiB that fit.
with open("long.csv", "w") as f:
    f.write("file,%s\nr01.wav,%s\n" % (key, "%" * (6 << 20)))
p = welch("--meta-file", "long.csv", "r01.wav")
t.ok(p.returncode == 2 and ("line 2, column 'note': a value of %d bytes "
     "escaped (%d as given), longer than a stream line holds (%d bytes)"
     % (3 * (6 << 20), 6 << 20, MAX_LINE)).encode() in p.stderr,
     "a value that its escapes make too long: refused, its escaped size "
     "said", p.stderr[:300])
t.done()
