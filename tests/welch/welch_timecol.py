"""railwelch on text tables whose time column is printed with a fixed
number of decimals, as DAQ software writes it: at 25.6 kHz, 44.1 kHz,
2560 Hz, 48 kHz, 3 kHz and 1 kHz the steps of the printed times differ
from the true step by up to one unit of the last decimal, which is not a
gap.  Each file is read without and with --rate; the rate is whole and
exact, and the PSD agrees with scipy.signal.welch at that rate on the
samples numpy reads from the same file.  Real defects are still refused
(a missing sample, a repeated time, a time off by a few units of the
resolution, a gap where the resolution equals the step), with the same
message without and with --rate.  --rate different from the column's
rate replaces it with a warning, the column is still checked."""
import os
import re
import tempfile

import numpy as np
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-timecol-")
os.chdir(tmp)
rng = np.random.default_rng(17)
N = 30000
MSG = re.compile(r"railwelch: (\S+): line (\d+): time column not evenly "
                 r"spaced \(step (\S+) s, expected (\S+) s")


def write(name, times, values, tfmt):
    with open(name, "w") as f:
        f.write("time,acc\n")
        for ti, v in zip(times, values):
            f.write((tfmt + ",%.6f\n") % (ti, v))


def nperseg(fs):
    """railwelch's default segment (railwelch(1)): the power of two
    nearest fs / 5 Hz, at least 2048."""
    n = 2048
    while n * np.sqrt(2) <= fs / 5:
        n *= 2
    return n


def welch(args):
    p = run(["railwelch"] + args, timeout=120)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


def signal_for(fs):
    i = np.arange(N)
    return (np.sin(2 * np.pi * 600 * i / fs) +
            0.1 * rng.standard_normal(N))


def against_scipy(out, name, fs, desc):
    b = parse_stream(out)
    if not t.ok(len(b) == 1, "%s: one block" % desc):
        return
    t.ok(float(b[0].meta["fs_hz"]) == fs,
         "%s: fs_hz is exactly %g" % (desc, fs), b[0].meta["fs_hz"])
    x = np.loadtxt(name, delimiter=",", skiprows=1)[:, 1]
    f, p = signal.welch(x, fs=fs, nperseg=nperseg(fs))
    t.close(b[0].col("freq_hz"), f, 1e-12, "%s: frequencies as scipy's "
            "at fs=%g" % (desc, fs))
    t.close(b[0].col("psd"), p, 1e-9, "%s: PSD as scipy's" % desc,
            atol=1e-12 * p.max())


# ---- 1. even within the printed resolution: read, rate exact ----
cases = [(25600, "%.6f"), (44100, "%.6f"), (2560, "%.5f"), (48000, "%.6f"),
         (3000, "%.6f"), (1000, "%.3f")]
for fs, tfmt in cases:
    name = "daq%d.csv" % fs
    write(name, np.arange(N) / fs, signal_for(fs), tfmt)
    desc = "%g Hz, times %s" % (fs, tfmt)
    st, out, err = welch([name])
    if t.ok(st == 0 and err == "", "%s: read, exit 0, no message" % desc,
            err):
        against_scipy(out, name, fs, desc)
    st, out, err = welch(["--rate", "%d" % fs, name])
    if t.ok(st == 0 and err == "", "%s, --rate %d: read, no message" %
            (desc, fs), err):
        against_scipy(out, name, fs, desc + ", --rate")

# ---- 1b. times printed with %g (awk's default): the resolution of an end
# of the span, not the finest of the column (2.26757e-05 has 1e-10, but
# 0.0226757 only 1e-7), decides how well the rate is known ----
for fs in (44100, 48000, 51200):
    name = "awk%d.csv" % fs
    write(name, np.arange(N) / fs, signal_for(fs), "%g")
    desc = "%g Hz, times %%g" % fs
    st, out, err = welch([name])
    if t.ok(st == 0 and err == "", "%s: read, exit 0, no message" % desc,
            err):
        against_scipy(out, name, fs, desc)

# ---- 2. real defects are still refused, the same way with --rate ----


def refused(name, fs, line, desc):
    msgs = []
    for args in ([name], ["--rate", "%d" % fs, name]):
        st, out, err = welch(args)
        m = MSG.match(err)
        ok = (st == 1 and out == b"" and err.count("\n") == 1 and
              m is not None and m.group(1) == name and
              int(m.group(2)) == line and
              abs(float(m.group(4)) * fs - 1) < 1e-8)
        t.ok(ok, "%s%s: refused at line %d, expected step 1/fs" %
             (desc, " (--rate)" if len(args) > 1 else "", line), err)
        msgs.append(err)
    t.ok(msgs[0] == msgs[1], "%s: the same message without and with --rate"
         % desc, "\n".join(msgs))


K = 20000       # a row beyond the rows that give the rate (up to 9216)
for fs, tfmt in cases:
    tt = np.arange(N) / fs
    x = signal_for(fs)
    desc = "%g Hz, times %s" % (fs, tfmt)
    # A missing sample: row K is not there (line K + 2 has sample K + 1).
    name = "gap%d.csv" % fs
    write(name, np.delete(tt, K), np.delete(x, K), tfmt)
    refused(name, fs, K + 2, desc + ", a missing sample")
    # A repeated time: sample K stamped with the time of sample K - 1.
    name = "repeat%d.csv" % fs
    t2 = tt.copy()
    t2[K] = t2[K - 1]
    write(name, t2, x, tfmt)
    refused(name, fs, K + 2, desc + ", a repeated time")
    # Jitter beyond the resolution: sample K late by 3 units of the last
    # decimal plus 2 % of the step (the allowance is 1 unit + 1 %).
    unit = 10.0 ** -int(tfmt[2:-1])
    name = "late%d.csv" % fs
    t2 = tt.copy()
    t2[K] += 3 * unit + 0.02 / fs
    write(name, t2, x, tfmt)
    refused(name, fs, K + 2, desc + ", a time 3 units + 2 % late")

# A missing sample among the rows that give the rate: the rate is a
# little off, the gap is still refused at its line.
for fs, tfmt in cases:
    name = "early%d.csv" % fs
    k = 500
    write(name, np.delete(np.arange(N) / fs, k), np.delete(signal_for(fs), k),
          tfmt)
    st, out, err = welch([name])
    m = MSG.match(err)
    t.ok(st == 1 and out == b"" and m is not None and
         int(m.group(2)) == k + 2, "%g Hz, times %s, a missing sample in "
         "the first rows: refused at line %d" % (fs, tfmt, k + 2), err)

# ---- 3. --rate different from the column's rate ----
fs = 25600
name = "daq%d.csv" % fs
st, out, err = welch(["--rate", "25000", name])
t.ok(st == 0 and err == "railwelch: %s: --rate 25000 Hz replaces the "
     "file's own rate 25600 Hz\n" % name,
     "--rate 25000 on a 25.6 kHz time column: used, with a warning", err)
if st == 0:
    against_scipy(out, name, 25000, "--rate 25000 on a 25.6 kHz column")
st, out, err = welch(["-q", "--rate", "25000", name])
t.ok(st == 0 and err == "", "-q: no warning", err)
st, out, err = welch(["--rate", "25000", "gap%d.csv" % fs])
lines = err.split("\n")
m = MSG.match(lines[1]) if len(lines) == 3 else None
t.ok(st == 1 and out == b"" and lines[0] == "railwelch: gap%d.csv: --rate "
     "25000 Hz replaces the file's own rate 25600 Hz" % fs and
     m is not None and int(m.group(2)) == K + 2 and
     abs(float(m.group(4)) * fs - 1) < 1e-8,
     "--rate 25000: the column is still checked against its own step", err)

t.done()
