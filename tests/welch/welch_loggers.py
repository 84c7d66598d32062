"""railwelch on text exports written the way data loggers write them, read
with no options: HBM catman (preamble, ';' and decimal commas, quoted names
with units in brackets, Latin-1 header, CRLF), DEWESoft (ISO 8601 time
stamps, a units row), a time column in ms or us, a preamble that states the
rate and no time column.  Each PSD is compared with scipy.signal.welch on
the values as printed (known content: the test wrote them); the rate, the
channel names and units, the detection warning and the record names are
checked.  Then the failure paths: a bad or an empty cell costs its own
channel only (line, column and time in the message), dropped samples are
reported with their time, an unknown time unit is refused; and the
overrides --skip, --delimiter, --decimal, --time-column NAME and -c NAME."""
import os
import re
import tempfile

import h5py
import numpy as np
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-loggers-")
os.chdir(tmp)
rng = np.random.default_rng(2024)
NPERSEG = 1024


def welch(args):
    p = run(["railwelch", "--nperseg", str(NPERSEG)] + args, timeout=120)
    return p.returncode, parse_stream(p.stdout), p.stderr.decode("utf-8",
                                                                 "replace")


def tones(n, fs, nch):
    """Channels with a tone each (so that the PSDs differ) and noise,
    rounded to 6 decimals as the files print them."""
    i = np.arange(n)
    x = np.column_stack([np.sin(2 * np.pi * (300 + 150 * c) * i / fs) +
                         0.2 * rng.standard_normal(n) for c in range(nch)])
    return np.round(x, 6)


def against_scipy(blocks, x, fs, desc, factor=1.0):
    if not t.ok(len(blocks) == x.shape[1], "%s: %d blocks" % (desc, x.shape[1]),
                [b.record for b in blocks]):
        return
    for c, b in enumerate(blocks):
        f, p = signal.welch(x[:, c] * factor, fs=fs, nperseg=NPERSEG)
        t.ok(float(b.meta["fs_hz"]) == fs, "%s: channel %d: fs_hz %g" %
             (desc, c + 1, fs), b.meta["fs_hz"])
        t.close(b.col("freq_hz"), f, 1e-12, "%s: channel %d: frequencies" %
                (desc, c + 1))
        t.close(b.col("psd"), p, 1e-9, "%s: channel %d: PSD as scipy's on "
                "the printed values" % (desc, c + 1), atol=1e-12 * p.max())


def warnings(err):
    return [l for l in err.splitlines() if l]


# ---- HBM catman: preamble, ';', decimal commas, quotes, [units], CRLF,
# a Latin-1 header (m/s\xb2, Kan\xe4le), a delimiter at the end of rows ----
fs, n = 10000, 12000
x = tones(n, fs, 2)
rows = ['"Datei:";"C:\\Messungen\\Br\xfccke\\run07.bin"',
        '"Datum:";"14.05.2024"', '"Abtastrate:";"10000 Hz"',
        '"Kan\xe4le:";"2"', '',
        '"Zeit [s]";"MP2_vertikal [m/s\xb2]";"MP3_lateral [m/s\xb2]"']
for i in range(n):
    rows.append(("%.6f;%.6f;%.6f" % (i / fs, x[i, 0], x[i, 1])).replace(
        ".", ","))
with open("catman.csv", "wb") as f:
    f.write(("\r\n".join(rows) + "\r\n").encode("latin-1"))
st, b, err = welch(["catman.csv"])
t.ok(st == 0, "catman: exit 0", err)
against_scipy(b, x, fs, "catman")
w = warnings(err)
t.ok(len(w) == 1 and w[0] == "railwelch: catman.csv: read as 5 preamble "
     "lines, semicolon-separated, decimal comma", "catman: one line says "
     "what was detected", err)
if len(b) == 2:
    t.ok([x.record for x in b] == ["catman/MP2_vertikal", "catman/MP3_lateral"],
         "catman: records named after the header", [x.record for x in b])
    t.ok(b[0].meta.get("channel_name") == "MP2_vertikal" and
         b[1].meta.get("channel_unit") == "m/s\u00b2",
         "catman: channel name and unit (Latin-1 read as such) in the "
         "metadata", b[1].meta)
    t.ok(b[0].meta["unit"] == "m s-2" and b[0].units[1] == "m2 s-4 Hz-1",
         "catman: the header's unit is the samples' unit: PSD in m2 s-4 Hz-1",
         (b[0].meta["unit"], b[0].units))
# Into a store: names by channel number (rail-store(5), Names), the
# header's name kept as channel_name; read with h5py.
st, bs, err = welch(["-o", "survey.h5", "catman.csv"])
with h5py.File("survey.h5", "r") as f:
    stored = {k: f["records/catman/" + k].attrs.get(
        "channel_name", f["records/catman/" + k + "/psd"].attrs.get(
            "channel_name")) for k in f["records/catman"]}
stored = {k: (v.decode() if isinstance(v, bytes) else v)
          for k, v in stored.items()}
t.ok(st == 0 and [x.record for x in bs] == ["catman/ch1", "catman/ch2"] and
     stored == {"ch1": "MP2_vertikal", "ch2": "MP3_lateral"},
     "catman -o: the store's records by channel number, the header's names "
     "as channel_name", (err, [x.record for x in bs], stored))
# An overload in the first data row: still the data, not the header.
rows_ovl = list(rows)
rows_ovl[6] = rows_ovl[6].split(";")[0] + ";ovl;" + rows_ovl[6].split(";")[2]
with open("catman_ovl.csv", "wb") as f:
    f.write(("\r\n".join(rows_ovl) + "\r\n").encode("latin-1"))
st, b, err = welch(["catman_ovl.csv"])
t.ok(st == 1 and [y.record for y in b] == ["catman_ovl/MP3_lateral"] and
     "railwelch: catman_ovl.csv: line 7, column 2: 'ovl' is not a number "
     "(channel 1, t = 0.000000 s)\n" in err,
     "catman, a bad cell in the first data row: the header still found, "
     "only its channel lost", err)
against_scipy(b, x[:, 1:], fs, "catman, bad first row: channel 2")
# The same with a ';' after every cell, as some exporters write.
with open("catman_trail.csv", "wb") as f:
    f.write(("\r\n".join(r + ";" if r else r for r in rows) +
             "\r\n").encode("latin-1"))
st, b, err = welch(["-q", "catman_trail.csv"])
t.ok(st == 0 and err == "", "catman with a trailing ';': exit 0", err)
against_scipy(b, x, fs, "catman with a trailing ';'")
# -c by name, and a name the file does not have.
st, b, err = welch(["-q", "-c", "MP3_lateral", "catman.csv"])
t.ok(st == 0 and len(b) == 1 and b[0].meta["channel"] == "2",
     "-c MP3_lateral selects channel 2", err)
if len(b) == 1:
    against_scipy(b, x[:, 1:], fs, "-c MP3_lateral")
st, b, err = welch(["-q", "-c", "MP9", "catman.csv"])
t.ok(st == 1 and err == "railwelch: catman.csv: no channel named 'MP9'\n" and
     b == [], "-c with a name the header lacks: error of that file", err)

# ---- DEWESoft: ISO 8601 time stamps as the time column, a units row ----
fs, n = 10000, 12000
x = tones(n, fs, 2)
with open("dewe.csv", "w") as f:
    f.write("Time,AI 1,AI 2\ns,g,g\n")
    for i in range(n):
        sec, us = divmod((i + 1) * 100, 1000000)
        f.write("2024-05-14 10:35:%02d.%06d,%.6f,%.6f\n" % (
            sec, us, x[i, 0], x[i, 1]))
st, b, err = welch(["dewe.csv"])
t.ok(st == 0, "DEWESoft: exit 0", err)
# A units row's g is standard gravity: the samples in m s-2.
against_scipy(b, x, fs, "DEWESoft", factor=9.80665)
w = warnings(err)
t.ok(len(w) == 1 and w[0] == "railwelch: dewe.csv: read as a units row, "
     "time column 1: ISO 8601 time stamps from 2024-05-14T10:35:00.000100",
     "DEWESoft: one line says what was detected", err)
if len(b) == 2:
    t.ok(b[0].meta.get("time_origin") == "2024-05-14T10:35:00.000100" and
         b[0].meta.get("channel_unit") == "g" and
         b[1].meta.get("channel_name") == "AI 2" and
         b[1].record == "dewe/AI_2", "DEWESoft: time origin, units row, "
         "names (blank as _ in the record)", (b[1].record, b[1].meta))
    t.ok(b[0].meta["unit"] == "m s-2" and b[0].units[1] == "m2 s-4 Hz-1",
         "DEWESoft: a units row's g is standard gravity, not the gram",
         (b[0].meta["unit"], b[0].units))
# ISO with 'T' and 'Z', at midnight: the stamps cross a day.
fs, n = 5000, 6000
x = tones(n, fs, 1)
with open("midnight.csv", "w") as f:
    f.write("timestamp;acc\n")
    for i in range(n):
        tt = 86400 - 0.5 + i / fs
        day, sod = divmod(tt, 86400)
        hh, rem = divmod(sod, 3600)
        mm, ss = divmod(rem, 60)
        f.write("2024-02-%02dT%02d:%02d:%07.4fZ;%.6f\n" % (
            28 + int(day), hh, mm, ss, x[i, 0]))
st, b, err = welch(["-q", "midnight.csv"])
t.ok(st == 0, "ISO stamps across midnight of 28 February 2024: exit 0", err)
against_scipy(b, x, fs, "ISO stamps across midnight")

# ---- Time in ms and us honoured; an unknown time unit refused ----
fs, n = 10000, 12000
x = tones(n, fs, 1)
for name, head, scale, fmt in [("ms", "Time [ms]", 1e3, "%.1f"),
                               ("us", "t (\u00b5s)", 1e6, "%.0f"),
                               ("us2", "time_us", 1e6, "%.0f"),
                               ("ns", "Time [ns]", 1e9, "%.0f")]:
    with open(name + ".csv", "w", encoding="utf-8") as f:
        f.write(head + ",a\n")
        for i in range(n):
            f.write((fmt + ",%.6f\n") % (i / fs * scale, x[i, 0]))
    st, b, err = welch(["-q", name + ".csv"])
    t.ok(st == 0, "time column '%s': exit 0" % head, err)
    against_scipy(b, x, fs, "time column '%s'" % head)
with open("hours.csv", "w") as f:
    f.write("Time [h],a\n" + "".join("%.9f,%.6f\n" % (i / fs / 3600, x[i, 0])
                                     for i in range(n)))
st, b, err = welch(["hours.csv"])
t.ok(st == 1 and b == [] and err == "railwelch: hours.csv: time column "
     "'Time': unknown time unit 'h' (s, ms, us or ns)\n",
     "time column in hours: refused, not read as seconds", err)

# ---- A preamble that states the rate, no time column ----
for name, pre, fs in [("abtast", "Abtastrate: 51200 Hz", 51200),
                      ("srate", "Sample rate: 25.6 kHz", 25600),
                      ("srate_comma", "Sample rate;25,6;kHz", 25600),
                      ("srate_bracket", "Sample rate [kHz]: 25.6", 25600)]:
    n = 12000
    x = tones(n, fs, 2)
    sep = ";" if "comma" in name else "\t"
    with open(name + ".txt", "w") as f:
        f.write("Device: logger 7\n%s\nStart: 10:35\n" % pre)
        f.write(sep.join(["A", "B"]) + "\n")
        for i in range(n):
            line = sep.join("%.6f" % v for v in x[i])
            f.write((line.replace(".", ",") if sep == ";" else line) + "\n")
    st, b, err = welch([name + ".txt"])
    t.ok(st == 0 and ("rate %d Hz from the preamble" % fs) in err,
         "preamble '%s': exit 0, said" % pre, err)
    against_scipy(b, x, fs, "preamble '%s'" % pre)
# A preamble rate that contradicts the time column is an error.
with open("contra.csv", "w") as f:
    f.write("Sample rate: 20 kHz\ntime,a\n" + "".join(
        "%.4f,%.6f\n" % (i / 10000, v) for i, v in enumerate(x[:5000, 0])))
st, b, err = welch(["contra.csv"])
t.ok(st == 1 and "the preamble says 20000 Hz, the time column 10000 Hz" in
     err, "a preamble rate against the time column: refused", err)

# ---- A bad or empty cell costs its own channel only ----
fs, n = 10000, 12000
x = tones(n, fs, 3)
lines = ["time,a,b,c"] + ["%.4f,%.6f,%.6f,%.6f" % ((i / fs,) + tuple(x[i]))
                          for i in range(n)]
cells = lines[5001].split(",")
cells[2] = "ovl"
lines[5001] = ",".join(cells)
cells = lines[7001].split(",")
cells[3] = ""
lines[7001] = ",".join(cells)
with open("badcells.csv", "w") as f:
    f.write("\n".join(lines) + "\n")
st, b, err = welch(["badcells.csv"])
t.ok(st == 1 and [y.record for y in b] == ["badcells/a"],
     "bad cells: exit 1, the good channel written", err)
against_scipy(b, x[:, :1], fs, "bad cells: channel a")
t.ok(err == "railwelch: badcells.csv: line 5002, column 3: 'ovl' is not a "
     "number (channel 2, t = 0.500000 s)\n"
     "railwelch: badcells.csv: line 7002, column 4: empty cell (channel 3, "
     "t = 0.700000 s)\n", "bad cells: line, column, channel and time", err)
# The same cells outside --start/--end cost nothing.
st, b, err = welch(["-q", "--end", "0.45", "badcells.csv"])
t.ok(st == 0 and len(b) == 3, "bad cells after --end: all channels", err)
if len(b) == 3:
    against_scipy(b, x[:4500], fs, "bad cells after --end")

# ---- Dropped samples: reported with the time of the gap ----
with open("gap.csv", "w") as f:
    f.write("time,a\n")
    for i in list(range(0, 6000)) + list(range(6003, 12000)):
        f.write("%.4f,%.6f\n" % (i / fs, x[i, 0]))
st, b, err = welch(["gap.csv"])
t.ok(st == 1 and b == [] and re.fullmatch(
    r"railwelch: gap\.csv: line 6002: time column not evenly spaced \(step "
    r"0\.0004\d* s, expected 0\.0001 s \+- \S+ s\): 3 samples missing after "
    r"t = 0\.5999 s\n", err), "dropped samples: line, count, time", err)

# ---- Overrides for what detection cannot decide ----
fs, n = 8000, 10000
x = tones(n, fs, 2)
# A preamble whose last line has as many cells as the table and looks
# like a header: --skip says where the header is.
with open("skip.csv", "w") as f:
    f.write("Project,Bridge 7\nOperator,JS\nt,left,right\n")
    for i in range(n):
        f.write("%.6f,%.6f,%.6f\n" % (i / fs, x[i, 0], x[i, 1]))
st, b, err = welch(["-q", "--skip", "2", "skip.csv"])
t.ok(st == 0 and [y.record for y in b] == ["skip/left", "skip/right"],
     "--skip 2: header on line 3", err)
against_scipy(b, x, fs, "--skip 2")
# '|' separated, decimal comma: --delimiter and --decimal.
with open("pipe.txt", "w") as f:
    f.write("zeit|x|y\n")
    for i in range(n):
        f.write(("%.6f|%.6f|%.6f\n" % (i / fs, x[i, 0], x[i, 1])).replace(
            ".", ","))
st, b, err = welch(["-q", "--delimiter", "|", "--decimal", ",", "pipe.txt"])
t.ok(st == 0, "--delimiter '|' --decimal ',': exit 0", err)
against_scipy(b, x, fs, "--delimiter '|' --decimal ','")
# A time column with another name, by name.
with open("named.csv", "w") as f:
    f.write("elapsed [ms],x,y\n")
    for i in range(n):
        f.write("%.3f,%.6f,%.6f\n" % (i / fs * 1e3, x[i, 0], x[i, 1]))
st, b, err = welch(["-q", "--time-column", "elapsed", "named.csv"])
t.ok(st == 0, "--time-column elapsed (in ms): exit 0", err)
against_scipy(b, x, fs, "--time-column elapsed")
st, b, err = welch(["-q", "--time-column", "nosuch", "named.csv"])
t.ok(st == 1 and "--time-column nosuch: no column of that name" in err,
     "--time-column with an unknown name: error", err)
for opt in (["--delimiter", "x"], ["--decimal", ";"], ["--skip", "-1"]):
    p = run(["railwelch"] + opt + ["named.csv"])
    t.ok(p.returncode == 2 and p.stdout == b"", "%s: usage error" %
         " ".join(opt), p.stderr)

# ---- A plain CSV still reads without a warning ----
with open("plain.csv", "w") as f:
    f.write("time,a,b\n")
    for i in range(n):
        f.write("%.6f,%.6f,%.6f\n" % (i / fs, x[i, 0], x[i, 1]))
st, b, err = welch(["plain.csv"])
t.ok(st == 0 and err == "", "plain CSV: no warning", err)
against_scipy(b, x, fs, "plain CSV")
# ---- one channel with decimal commas and no time column (catman) ----
# Read as ',' with '.' these are two channels (whole part, decimals); the
# header's one cell and the ';'-separated preamble say one channel.
x1 = np.round(rng.uniform(-0.5, 0.5, (20000, 1)), 6)
for name, pre in (("one_catman.csv", '"Abtastrate:";"10000 Hz"\r\n'),
                  ("one_comma.csv", "")):
    with open(name, "w", newline="") as f:
        f.write(pre + '"MP1 [g]"\r\n')
        for v in x1[:, 0]:
            f.write(("%.6f\r\n" % v).replace(".", ","))
    args = ["-q", name] if pre else ["-q", "--rate", "10kHz", name]
    st, b, err = welch(args)
    t.ok(st == 0 and [q.record for q in b] == [name[:-4] + "/MP1"] and
         b[0].meta.get("unit") == "m s-2", "%s: one channel MP1 in m s-2"
         % name, (st, [q.record for q in b], err))
    if len(b) == 1:
        against_scipy(b, x1, 10000, name, factor=9.80665)

# ---- a one-column header with a blank: the name and unit, not a preamble
for hdr, name, factor in (("a [m/s2]", "a", 1.0), ('"MP1 [g]"', "MP1",
                                                     9.80665)):
    with open("blank_hdr.csv", "w") as f:
        f.write(hdr + "\n")
        for v in x1[:, 0]:
            f.write("%.6f\n" % v)
    st, b, err = welch(["--rate", "10kHz", "blank_hdr.csv"])
    t.ok(st == 0 and err == "" and [q.record for q in b] ==
         ["blank_hdr/" + name], "one-column header %s: the record %s, no "
         "preamble" % (hdr, name), (st, [q.record for q in b], err))
    if len(b) == 1:
        against_scipy(b, x1, 10000, "one-column header " + hdr, factor)
# ---- -c takes a header name with blanks in its record-name form ----
with open("ai.csv", "w") as f:
    f.write("time,AI 2,AI 3\n")
    for i in range(n):
        f.write("%.6f,%.6f,%.6f\n" % (i / fs, x[i, 0], x[i, 1]))
for sel in ("AI 3", "AI_3"):
    st, b, err = welch(["-q", "-c", sel, "ai.csv"])
    t.ok(st == 0 and [q.record for q in b] == ["ai/AI_3"], "-c '%s': the "
         "channel 'AI 3'" % sel, (st, [q.record for q in b], err))
    if len(b) == 1:
        against_scipy(b, x[:, 1:2], fs, "-c '%s'" % sel)
t.done()
