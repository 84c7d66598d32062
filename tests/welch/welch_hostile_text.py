"""Text tables a hostile tester wrote (the way loggers and spreadsheets
write them): RFC 4180 quoted cells, UTF-16 exports, preambles that state
two rates or a rate out of range, NUL bytes, mixed line ends, and
contradictory options.  Each either reads exactly (against scipy's Welch
estimate of the values written) or is refused with a clear message and
the documented exit status."""
import os
import tempfile

import numpy as np
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-hostile-")
G = 9.80665


def path(name):
    return os.path.join(tmp, name)


def write(name, text, mode="w", **kw):
    if "b" not in mode:
        kw["newline"] = ""
    with open(path(name), mode, **kw) as f:
        f.write(text)
    return path(name)


def welch(args, input=None):
    p = run(["railwelch", "-q"] + args, input=input, timeout=60)
    blocks = parse_stream(p.stdout) if p.returncode == 0 else []
    return p.returncode, blocks, p.stderr.decode(errors="replace")


def refused(desc, args, status, texts, input=None):
    st, b, err = welch(args, input=input)
    ok = st == status and all(x in err for x in texts)
    if status == 1:
        ok = ok and err.startswith("railwelch: ") and err.count("\n") == 1
    t.ok(ok, "%s: exit %d, %r" % (desc, st, err.strip()[:200]),
         "expected exit %d and %r" % (status, texts))


rng = np.random.default_rng(11)
n = 3000
x = np.round(rng.standard_normal((n, 2)), 5)

# 1. RFC 4180 quoting: a delimiter inside a quoted header cell or data
# cell, and a doubled quote.
rows = "".join("%.3f,%.5f,%.5f\n" % (i / 1000, x[i, 0], x[i, 1])
               for i in range(n))
f = write("quoted_header.csv",
          'time,"acc, vertical [g]","acc, lateral [g]"\n' + rows)
st, b, err = welch([f])
ok = st == 0 and len(b) == 2
t.ok(ok and [k.meta.get("channel_name") for k in b] ==
     ["acc, vertical", "acc, lateral"] and b[0].meta.get("fs_hz") == "1000"
     and b[0].meta.get("channel_unit") == "g",
     "a quoted header cell holds the delimiter: names, unit, rate 1000 Hz",
     err)
if ok:
    for c in range(2):
        fr, p = signal.welch(x[:, c] * G, fs=1000, nperseg=2048)
        t.close(b[c].col("psd"), p, 1e-9,
                "quoted header: channel %d's PSD is scipy's" % (c + 1))
rows = "".join('"%.4f","%.5f"\n' % (i / 200, x[i, 0]) for i in range(n))
f = write("quoted_cells.csv", '"time","a ""top"" [g]"\n' + rows)
st, b, err = welch([f])
ok = st == 0 and len(b) == 1
t.ok(ok and b[0].meta.get("channel_name") == 'a "top"' and
     b[0].meta.get("fs_hz") == "200",
     "quoted data cells, a doubled quote in a name: 'a \"top\"', 200 Hz", err)
if ok:
    fr, p = signal.welch(x[:, 0] * G, fs=200, nperseg=2048)
    t.close(b[0].col("psd"), p, 1e-9, "quoted cells: the PSD is scipy's")
lines = ['"%.4f","%.5f"\n' % (i / 200, x[i, 0]) for i in range(n)]
lines[50] = '"0.2500","1,5"\n'
f = write("quoted_comma.csv", '"time","a [g]"\n' + "".join(lines))
refused("a quoted data cell holding the delimiter is one cell", [f], 1,
        ["line 52, column 2: '1,5' is not a number"])
rows = "".join("%.4f,%.5f\n" % (i / 200, x[i, 0]) for i in range(n))
lines = rows.splitlines(True)
lines[50] = '0.2500,"1.5\n'
f = write("open_quote.csv", "time,a\n" + "".join(lines))
refused("an unclosed quote in a data row", [f], 1,
        ["line 52: a quoted cell is not closed by the end of the line"])
f = write("open_quote_header.csv", 'time,"a [g]\n' + rows)
refused("an unclosed quote in the header", [f], 1,
        ["line 1: a quoted cell is not closed by the end of the line"])

# 3. Two preamble rates that disagree: refused, naming both lines, unless
# --rate; two that agree (a rate and its interval) read.
col = "".join("%.5f\n" % v for v in x[:, 0])
for pre, second in [("Sample rate: 10 kHz\nSample rate: 20 kHz\n", "20000 Hz"),
                    ("Sample rate: 10 kHz\nSampling interval: 0.2 ms\n",
                     "5000 Hz")]:
    f = write("tworates.csv", "Logger: X1\n" + pre + "a [g]\n" + col)
    refused("preamble %r" % pre, [f], 1,
            ["the preamble states two rates: line 2 10000 Hz, line 3 " + second])
    st, b, err = welch(["--rate", "2kHz", f])
    t.ok(st == 0 and len(b) == 1 and b[0].meta.get("fs_hz") == "2000",
         "preamble %r with --rate 2kHz: read at 2000 Hz" % pre, err)
f = write("agree.csv", "Sample rate: 10 kHz\nSampling interval: 0.1 ms\n"
          "a [g]\n" + col)
st, b, err = welch([f])
t.ok(st == 0 and len(b) == 1 and b[0].meta.get("fs_hz") == "10000",
     "a rate and its interval that agree: 10000 Hz", err)

# 6. A preamble rate not positive or out of range is said so; 10 MHz
# (within the tools' 1e9 Hz, as --rate 10MHz is) is read.
for pre, why in [("Sample rate: -10 kHz", "is not positive"),
                 ("Sample rate: 0 Hz", "is not positive"),
                 ("Sampling interval: -0.1 ms", "is not positive"),
                 ("Sample rate: 10 GHz", "is out of range (at most 1e9 Hz)")]:
    f = write("badrate.csv", pre + "\na [g]\n" + col)
    refused("preamble %r" % pre, [f], 1,
            ["line 1: the preamble's rate '%s' %s" % (pre, why)])
f = write("mhz.csv", "Sample rate: 10 MHz\na [g]\n" + col)
st, b, err = welch(["--nperseg", "256", f])
ok = st == 0 and len(b) == 1 and b[0].meta.get("fs_hz") == "10000000"
t.ok(ok, "preamble 'Sample rate: 10 MHz': 1e7 Hz", err)
if ok:
    fr, p = signal.welch(x[:, 0] * G, fs=1e7, nperseg=256)
    t.close(b[0].col("freq_hz"), fr, 1e-12, "10 MHz: scipy's frequencies")
    t.close(b[0].col("psd"), p, 1e-9, "10 MHz: scipy's PSD")

# 2. UTF-16 text (Excel's "Unicode Text": UTF-16LE with a BOM, tabs, CRLF)
# is refused with what to do, from a file, from stdin, as big-endian and
# as a --meta-file (a usage error there, as the meta-file's others).
U16 = "UTF-16 text: convert it to UTF-8 (iconv -f UTF-16 -t UTF-8)"
table = "time\ta [g]\r\n" + "".join("%.3f\t%.5f\r\n" % (i / 1000, x[i, 0])
                                    for i in range(n))
f16 = write("unicode.txt", table, encoding="utf-16")
t.ok(open(f16, "rb").read(2) == b"\xff\xfe", "the fixture is UTF-16LE with a BOM")
refused("UTF-16LE text", [f16], 1, [U16])
refused("UTF-16LE text on stdin", ["-"], 1, ["railwelch: stdin: " + U16],
        input=open(f16, "rb").read())
f16be = write("unicode_be.txt", "\ufeff" + table, encoding="utf-16-be")
refused("UTF-16BE text", [f16be], 1, [U16])
f8 = write("utf8.txt", table)
st, b, err = welch([f8])
t.ok(st == 0 and len(b) == 1 and b[0].meta.get("fs_hz") == "1000",
     "the same table in UTF-8 reads", err)
m16 = write("meta16.txt", "file\tspeed [km/h]\r\nutf8\t60\r\n",
            encoding="utf-16")
refused("a UTF-16 --meta-file", ["--meta-file", m16, f8], 2,
        ["railwelch: --meta-file %s: %s" % (m16, U16)])
m8 = write("meta8.txt", "file\tspeed [km/h]\r\nutf8\t60\r\n")
st, b, err = welch(["--meta-file", m8, f8])
t.ok(st == 0 and len(b) == 1 and b[0].meta.get("speed") == "60 km/h",
     "the same meta-file in UTF-8 gives the speed", err)

# 5. --delimiter , --decimal , contradict each other: a usage error.
fc = write("comma.csv", "time,a\n" + "".join("%.3f,%.5f\n" % (i / 1000, x[i, 0])
                                            for i in range(n)))
refused("--delimiter , --decimal ,", ["--delimiter", ",", "--decimal", ",", fc],
        2, ["railwelch: --delimiter , and --decimal ,: the delimiter cannot "
            "be the decimal mark too"])
st, b, err = welch(["--delimiter", ",", "--decimal", ".", fc])
t.ok(st == 0 and len(b) == 1, "--delimiter , --decimal . reads", err)

# 7. An LF header over CR-only data (a file edited on two systems): said
# to be mixed line ends, whether the CR-only part is longer than a line
# may be (1 MiB) or not.
for rows_n in (n, 200000):
    body = "".join("%.3f,%.5f\r" % (i / 1000, x[i % n, 0]) for i in range(rows_n))
    f = write("mixed.csv", "time,a\n" + body)
    refused("LF header, %d CR-only rows (%d bytes)" % (rows_n, len(body)), [f], 1,
            ["line 2: its line ends are mixed (LF, then CR only)"])
f = write("cr.csv", "time,a\r" + "".join("%.3f,%.5f\r" % (i / 1000, x[i, 0])
                                         for i in range(n)))
st, b, err = welch([f])
ok = st == 0 and len(b) == 1 and b[0].meta.get("fs_hz") == "1000"
t.ok(ok, "CR-only line ends throughout read", err)
if ok:
    fr, p = signal.welch(x[:, 0], fs=1000, nperseg=2048)
    t.close(b[0].col("psd"), p, 1e-9, "CR-only: scipy's PSD")

# 4. A NUL byte in the first 4 KiB of a text table is reported with its
# line and byte, as one further on is, from a file and from stdin.
tab = ("time,a\n" + "".join("%.3f,%.5f\n" % (i / 1000, x[i, 0])
                            for i in range(n))).encode()
for at in (0, 3, 1500, 4000, 30000):
    off = tab.index(b"\n", at) + 3 if at else 3
    b_ = bytearray(tab)
    b_[off] = 0
    line = b_[:off].count(b"\n") + 1
    byte = off - (b_.rfind(b"\n", 0, off) + 1) + 1
    f = write("nul.csv", bytes(b_), mode="wb")
    msg = "line %d: a NUL byte at byte %d of the line (not a text table)" % (
        line, byte)
    refused("a NUL byte at offset %d" % off, [f], 1, [msg])
    refused("a NUL byte at offset %d, on stdin" % off, ["-"], 1,
            ["stdin: " + msg], input=bytes(b_))

t.done()
