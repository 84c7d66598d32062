"""railwelch on text tables whose numbers a careless reader gets silently
wrong (issue 26, items 4, 7, 8, 9, 14): epoch time columns in ns or in s
with 9 decimals (more digits than a double holds), a header-less column of
decimal-comma numbers, a preamble rate with a thousands separator in a
decimal-comma table, a header of numbered channels, and the messages for
a NUL byte, CR-only line ends and too many columns.  Each file is written
here as the software in question writes it; each PSD is compared with
scipy.signal.welch on the values as printed, at the true rate."""
import os
import tempfile

import numpy as np
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-text-exact-")
os.chdir(tmp)
rng = np.random.default_rng(26)
NPERSEG = 1024


def welch(args):
    p = run(["railwelch", "--nperseg", str(NPERSEG)] + args, timeout=120)
    return p.returncode, parse_stream(p.stdout), p.stderr.decode("utf-8",
                                                                 "replace")


def tones(n, fs, nch):
    i = np.arange(n)
    x = np.column_stack([np.sin(2 * np.pi * (fs / 20 + fs / 40 * c) * i /
                                fs) + 0.2 * rng.standard_normal(n)
                         for c in range(nch)])
    return np.round(x, 6)


def against_scipy(blocks, x, fs, desc, names=None):
    if not t.ok(len(blocks) == x.shape[1], "%s: %d blocks" % (desc,
                                                              x.shape[1]),
                [b.record for b in blocks]):
        return
    for c, b in enumerate(blocks):
        f, p = signal.welch(x[:, c], fs=fs, nperseg=NPERSEG)
        t.ok(float(b.meta["fs_hz"]) == fs, "%s: channel %d: fs_hz %g" %
             (desc, c + 1, fs), b.meta["fs_hz"])
        t.close(b.col("freq_hz"), f, 1e-12, "%s: channel %d: frequencies"
                % (desc, c + 1))
        t.close(b.col("psd"), p, 1e-9, "%s: channel %d: PSD as scipy's"
                % (desc, c + 1), atol=1e-12 * p.max())
        if names is not None:
            t.ok(b.meta.get("channel_name") == names[c], "%s: channel %d "
                 "named %s" % (desc, c + 1, names[c]), b.meta)


# ---- 26.4: epoch time columns, exact ----
# A logger clock in ns since 1970 (Python's time.time_ns(), InfluxDB and
# many DAQ SDKs write it so: integers, no decimals), and the same in
# seconds with 9 decimals ("%.9f" of the epoch).  At 1.7e18 ns a double
# holds 256 ns; 51.2 kHz steps 19531.25 ns.
T0 = 1715678100 * 10**9
for fs in (51200, 25600):
    n = 6000
    x = tones(n, fs, 2)
    ns = [T0 + (i * 10**9 + fs // 2) // fs for i in range(n)]
    with open("ns%d.csv" % fs, "w") as f:
        f.write("time_ns,a,b\n")
        for i in range(n):
            f.write("%d,%.6f,%.6f\n" % (ns[i], x[i, 0], x[i, 1]))
    with open("s9_%d.csv" % fs, "w") as f:
        f.write("time,a,b\n")
        for i in range(n):
            f.write("%d.%09d,%.6f,%.6f\n" % (ns[i] // 10**9, ns[i] % 10**9,
                                             x[i, 0], x[i, 1]))
    for name in ("ns%d.csv" % fs, "s9_%d.csv" % fs):
        for extra in ([], ["--rate", str(fs)]):
            st, b, err = welch(["-q"] + extra + [name])
            desc = "%s %s" % (name, " ".join(extra))
            t.ok(st == 0 and err == "", "%s: exit 0, no message" % desc,
                 err)
            against_scipy(b, x, fs, desc)

# ---- 26.7: one header-less column of decimal-comma numbers ----
# The man page's recipe, "cut -d';' -f2 export.csv | railwelch --rate",
# on a catman export's data rows: one number per line, "0,0213".
fs, n = 10000, 8000
x = tones(n, fs, 1)
body = "".join(("%.4f\n" % v).replace(".", ",") for v in x[:, 0])
with open("cut.txt", "w") as f:
    f.write(body)
st, b, err = welch(["-q", "--rate", "10kHz", "cut.txt"])
t.ok(st == 0 and len(b) == 1, "header-less decimal-comma column: one "
     "channel", (st, [q.record for q in b], err))
printed = np.array([float(v.replace(",", ".")) for v in body.split()])
against_scipy(b, printed[:, None], fs, "header-less decimal-comma column")
p = run(["railwelch", "-q", "--nperseg", str(NPERSEG), "--rate", "10kHz",
         "-"], input=body)
b = parse_stream(p.stdout)
t.ok(p.returncode == 0 and len(b) == 1, "header-less decimal-comma column "
     "on stdin: one channel", p.stderr)
against_scipy(b, printed[:, None], fs, "decimal-comma column on stdin")
# Rows that read as two whole numbers as well as one decimal ("1,5" and
# "12,75", no fraction with a leading zero, no "-0"): refused, not split.
with open("ambig.txt", "w") as f:
    f.write("".join("%d,%d\n" % (1 + i % 7, 10 + i % 89) for i in range(3000)))
st, b, err = welch(["--rate", "10kHz", "ambig.txt"])
t.ok(st == 1 and b == [] and "ambig.txt: " in err and "decimal comma" in err
     and "--decimal" in err and "--delimiter" in err, "rows that read as "
     "one decimal-comma number or two whole numbers: refused, both "
     "options named", err)
st, b, err = welch(["-q", "--rate", "10kHz", "--delimiter", ",",
                    "ambig.txt"])
t.ok(st == 0 and len(b) == 2, "the same with --delimiter ,: two channels",
     err)
st, b, err = welch(["-q", "--rate", "10kHz", "--decimal", ",", "ambig.txt"])
t.ok(st == 0 and len(b) == 1, "the same with --decimal ,: one channel", err)
if len(b) == 1:
    y = np.array([float("%d.%d" % (1 + i % 7, 10 + i % 89))
                  for i in range(3000)])
    against_scipy(b, y[:, None], fs, "--decimal , on the ambiguous rows")

# ---- 26.8: a thousands separator in a decimal-comma table's preamble ----
# catman writes "10.000 Hz" in German notation: ten thousand.
for pre, fs in (('"Abtastrate:";"10.000 Hz"', 10000),
                ('"Abtastrate:";"1.200,5 Hz"', 1200.5),
                ('"Abtastrate:";"25,6 kHz"', 25600)):
    n = 8000
    x = tones(n, 10000, 2)
    with open("thou.csv", "w", newline="") as f:
        f.write(pre + '\r\n"MP1 [m/s\u00b2]";"MP2 [m/s\u00b2]"\r\n')
        for i in range(n):
            f.write(("%.6f;%.6f\r\n" % (x[i, 0], x[i, 1])).replace(".", ","))
    st, b, err = welch(["-q", "thou.csv"])
    t.ok(st == 0, "preamble %s: exit 0" % pre, err)
    against_scipy(b, x, fs, "preamble %s" % pre)
# In a '.' table, "10,000 Hz" is 10 Hz to a German and 10000 Hz to an
# English reader: refused unless --rate says.
with open("thou_dot.csv", "w") as f:
    f.write("Sample rate: 10,000 Hz\na,b\n")
    for i in range(n):
        f.write("%.6f,%.6f\n" % (x[i, 0], x[i, 1]))
st, b, err = welch(["thou_dot.csv"])
t.ok(st == 1 and b == [] and "10,000" in err and "--rate" in err,
     "'10,000 Hz' in a '.' table: refused as ambiguous", err)
st, b, err = welch(["-q", "--rate", "10000", "thou_dot.csv"])
t.ok(st == 0, "the same with --rate: read", err)
against_scipy(b, x, 10000, "'10,000 Hz' with --rate")
# In a CSV, a decimal comma in the preamble's free text is still one
# ("25,6 kHz"), and a number in the other notation ("1.000,5 Hz") is
# refused, not read as 1 Hz.
for pre, want in (("Sample rate: 25,6 kHz", 25600),
                  ("Sample rate,25600,Hz", 25600),
                  ("Sample rate: 1.000,5 Hz", None)):
    with open("pre_csv.csv", "w") as f:
        f.write(pre + "\na,b\n")
        for i in range(n):
            f.write("%.6f,%.6f\n" % (x[i, 0], x[i, 1]))
    st, b, err = welch(["-q", "pre_csv.csv"])
    if want is None:
        t.ok(st == 1 and b == [] and "'1.000,5' reads two ways" in err,
             "CSV preamble '%s': refused" % pre, err)
    else:
        t.ok(st == 0, "CSV preamble '%s': exit 0" % pre, err)
        against_scipy(b, x, want, "CSV preamble '%s'" % pre)

# ---- 26.9: a header of numbered channels ----
fs, n = 10000, 8000
x = tones(n, fs, 3)
for hdr in ("Time,1,2,3", "time,1,2,3", '"Time [s]",1,2,3'):
    with open("numbered.csv", "w") as f:
        f.write(hdr + "\n")
        for i in range(n):
            f.write("%.6f,%.6f,%.6f,%.6f\n" % ((i / fs,) + tuple(x[i])))
    st, b, err = welch(["-q", "numbered.csv"])
    t.ok(st == 0, "header %s: exit 0, rate from the time column" % hdr, err)
    against_scipy(b, x, fs, "header %s" % hdr, names=["1", "2", "3"])
    st, b, err = welch(["-q", "--rate", "10kHz", "numbered.csv"])
    t.ok(st == 0, "header %s with --rate: exit 0" % hdr, err)
    against_scipy(b, x, fs, "header %s with --rate (no digit as a first "
                  "sample)" % hdr, names=["1", "2", "3"])
# No time column: a first cell that is not a number makes the row a header.
with open("numbered2.csv", "w") as f:
    f.write("Kanal,1,2\n")
    for i in range(n):
        f.write("%.6f,%.6f,%.6f\n" % tuple(x[i]))
st, b, err = welch(["-q", "--rate", "10kHz", "numbered2.csv"])
t.ok(st == 0, "header Kanal,1,2 without a time column: exit 0", err)
against_scipy(b, x, fs, "header Kanal,1,2", names=["Kanal", "1", "2"])

# ---- 26.14: messages that say what is wrong ----
fs, n = 10000, 6000
x = tones(n, fs, 1)
rows = [b"%.4f,%.6f\n" % (i / fs, x[i, 0]) for i in range(n)]
# A NUL byte in a short line past the first 4 KiB (the first bytes are
# text, so the file is read as a table), and in a last line without '\n'.
bad = list(rows)
bad[2000] = bad[2000][:-1] + b"\x00\n"
with open("nul.csv", "wb") as f:
    f.write(b"time,a\n" + b"".join(bad))
st, b, err = welch(["nul.csv"])
t.ok(st == 1 and b == [] and err == "railwelch: nul.csv: line 2002: a NUL "
     "byte at byte %d of the line (not a text table)\n" % len(rows[2000]),
     "a NUL byte in a "
     "short line: said so, with its line", err)
with open("nul_last.csv", "wb") as f:
    f.write(b"time,a\n" + b"".join(rows) + b"0.6000,0.5\x00x")
st, b, err = welch(["nul_last.csv"])
t.ok(st == 1 and "line %d: a NUL byte at byte 11 of the line" % (n + 2)
     in err, "a NUL byte in a last line without a line end: said so", err)
# A line longer than the limit is still said to be.
with open("long.csv", "wb") as f:
    f.write(b"time,a\n" + b"".join(rows[:100]) + b"0.0100," + b"1" * (1 << 20)
            + b"\n")
st, b, err = welch(["long.csv"])
t.ok(st == 1 and "railwelch: long.csv: line 102: longer than 1048576 bytes"
     in err, "a line over 1 MiB: said so", err)
# CR-only line ends (classic Mac OS exports): read.
with open("cr.csv", "wb") as f:
    f.write(b"time,a\r" + b"".join(r[:-1] + b"\r" for r in rows))
st, b, err = welch(["-q", "cr.csv"])
t.ok(st == 0, "CR-only line ends: read", err)
against_scipy(b, x, fs, "CR-only line ends")
# 5,000 columns: the limit named.
with open("wide.csv", "w") as f:
    f.write(",".join("c%d" % i for i in range(5000)) + "\n")
    for i in range(50):
        f.write(",".join("%.3f" % v for v in rng.standard_normal(5000)) + "\n")
st, b, err = welch(["--rate", "10kHz", "wide.csv"])
t.ok(st == 1 and b == [] and err == "railwelch: wide.csv: line 1: more than "
     "4096 columns (the limit)\n", "5,000 columns: the limit named", err)

t.done()
