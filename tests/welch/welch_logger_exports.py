"""railwelch on three more loggers' text exports, read with no options
(issue 23, items 5 to 8), each written here the way that software writes
it: NI LabVIEW .lvm, Siemens/LMS Test.Lab ASCII, imc FAMOS ASCII (with the
preamble in German, English and French).  Each PSD is compared with
scipy.signal.welch of the printed values at the rate the file states; the
channel names, the rate and the unit are checked.  Then a header-less
first column that is a ramp: with --rate it is a time column when its
step is 1/rate, else railwelch says what it is."""
import os
import tempfile

import numpy as np
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-logger-exports-")
os.chdir(tmp)
rng = np.random.default_rng(23)
NPERSEG = 1024
G = 9.80665


def welch(args):
    p = run(["railwelch", "--nperseg", str(NPERSEG)] + args, timeout=120)
    return p.returncode, parse_stream(p.stdout), p.stderr.decode("utf-8",
                                                                 "replace")


def tones(n, fs, nch):
    i = np.arange(n)
    return np.column_stack([np.sin(2 * np.pi * (fs / 16 + fs / 32 * c) * i /
                                   fs) + 0.2 * rng.standard_normal(n)
                            for c in range(nch)])


def check(blocks, y, fs, desc, names, unit, factor=1.0):
    """y: the printed values (as numpy reads them); unit: the samples' SI
    unit railwelch should give (its PSD unit is unit squared per Hz)."""
    if not t.ok(len(blocks) == y.shape[1], "%s: %d blocks" % (
            desc, y.shape[1]), [b.record for b in blocks]):
        return
    for c, b in enumerate(blocks):
        f, p = signal.welch(y[:, c] * factor, fs=fs, nperseg=NPERSEG)
        t.ok(float(b.meta["fs_hz"]) == fs, "%s: channel %d: fs_hz %g" %
             (desc, c + 1, fs), b.meta["fs_hz"])
        t.close(b.col("freq_hz"), f, 1e-12, "%s: channel %d: frequencies"
                % (desc, c + 1))
        t.close(b.col("psd"), p, 1e-9, "%s: channel %d: PSD as scipy's"
                % (desc, c + 1), atol=1e-12 * p.max())
        t.ok(b.meta.get("channel_name") == names[c], "%s: channel %d named "
             "%s" % (desc, c + 1, names[c]), b.meta)
        t.ok(b.meta.get("unit") == unit, "%s: channel %d in %s" % (
            desc, c + 1, unit), b.meta.get("unit"))


def printed(cells, dec="."):
    return np.array([[float(v.replace(dec, ".")) for v in row]
                     for row in cells])


# ---- 23.6: NI LabVIEW Measurement File (.lvm) ----
# Modelled on NI's "Specification for the LabVIEW Measurement File
# (.lvm)" as Write To Measurement File writes it: a file header ending in
# ***End_of_Header***, a channel header (Channels, Samples, Date, Time,
# Y_Unit_Label, X_Dimension, X0, Delta_X, one cell per channel) ending in
# ***End_of_Header*** too, then the column names X_Value, the channels and
# an extra "Comment"; tab-separated, CRLF, every header line ending in a
# tab, the decimal mark as Decimal_Separator says.
def lvm(name, fs, n, xcols, dec, trailing_tab, yunit="g"):
    x = tones(n, fs, 2)
    nl = "\r\n"
    hdr = ["LabVIEW Measurement\t", "Writer_Version\t2",
           "Reader_Version\t2", "Separator\tTab",
           "Decimal_Separator\t" + dec, "Multi_Headings\tNo",
           "X_Columns\t" + ("One" if xcols else "No"), "Time_Pref\tRelative",
           "Operator\tbridge-team", "Date\t2024/05/14",
           "Time\t10:35:00.1234567890123456789", "***End_of_Header***\t",
           "\t", "Channels\t2\t\t",
           "Samples\t%d\t%d\t" % (n, n), "Date\t2024/05/14\t2024/05/14\t",
           "Time\t10:35:00.1234567890123456789\t"
           "10:35:00.1234567890123456789\t",
           "Y_Unit_Label\t%s\t%s\t" % (yunit, yunit),
           "X_Dimension\tTime\tTime\t",
           "X0\t0.0000000000000000E+0\t0.0000000000000000E+0\t",
           ("Delta_X\t%.6E\t%.6E\t" % (1 / fs, 1 / fs)).replace(".", dec),
           "***End_of_Header***\t\t\t"]
    cols = (["X_Value"] if xcols else []) + ["MP1_vertical", "MP2_lateral",
                                              "Comment"]
    lines = hdr + ["\t".join(cols)]
    cells = []
    for i in range(n):
        row = ["%.6E" % v for v in x[i]]
        cells.append(row)
        out = (["%.6f" % (i / fs)] if xcols else []) + row
        lines.append(("\t".join(out) + ("\t" if trailing_tab else ""))
                     .replace(".", dec))
    with open(name, "w", newline="") as f:
        f.write(nl.join(lines) + nl)
    return printed(cells)


for name, fs, xcols, dec, trail in (("run1.lvm", 10000, True, ".", False),
                                    ("run2.lvm", 10000, True, ".", True),
                                    ("run3.lvm", 25600, False, ".", False),
                                    ("run4.lvm", 5000, True, ",", False)):
    y = lvm(name, fs, 8000, xcols, dec, trail)
    st, b, err = welch(["-q", name])
    desc = "LabVIEW %s (%s, decimal '%s'%s)" % (
        name, "X_Value" if xcols else "no X column", dec,
        ", a tab after each row" if trail else "")
    t.ok(st == 0, desc + ": exit 0, no options", err)
    check(b, y, fs, desc, ["MP1_vertical", "MP2_lateral"], "m s-2", G)
# LabVIEW's default Y_Unit_Label, "Volts": the PSD in V2 Hz-1.
y = lvm("volts.lvm", 10000, 8000, True, ".", False, "Volts")
st, b, err = welch(["-q", "volts.lvm"])
t.ok(st == 0, "LabVIEW, Y_Unit_Label Volts: exit 0", err)
check(b, y, 10000, "LabVIEW, Y_Unit_Label Volts", ["MP1_vertical",
                                                   "MP2_lateral"], "V")
if len(b) == 2:
    t.ok(b[0].units[1] == "V2 Hz-1" and b[0].meta.get("channel_unit") ==
         "Volts", "LabVIEW Volts: PSD in V2 Hz-1, channel_unit as written",
         (b[0].units, b[0].meta.get("channel_unit")))
# Delta_X disagreeing with X_Value: refused, both named.
y = lvm("bad.lvm", 10000, 8000, True, ".", False)
with open("bad.lvm") as f:
    s = f.read().replace("Delta_X\t1.000000E-04\t1.000000E-04",
                         "Delta_X\t2.000000E-04\t2.000000E-04")
with open("bad.lvm", "w", newline="") as f:
    f.write(s)
st, b, err = welch(["bad.lvm"])
t.ok(st == 1 and "the preamble says 5000 Hz, the time column 10000 Hz" in
     err, "LabVIEW: Delta_X against X_Value refused", err)

# ---- 23.7: Siemens/LMS Test.Lab ASCII ----
# Modelled on the layout the field report describes (issue 23, item 7):
# a preamble of "Key:<tab>value" lines, a line of channel names, a units
# row, and data rows that each begin with a tab, the first column left
# empty for row labels; tab-separated, CRLF.  Two variants: the names
# line with the empty first cell too, and without it (then one cell
# fewer than the rows).
fs, n = 10240, 8000
x = tones(n, fs, 2)
cells = [["%.6e" % v for v in r] for r in x]
y = printed(cells)
for lead, variant in ((True, "names with an empty first cell"),
                      (False, "names without it")):
    pre = ["Original file:\tC:\\LMS\\Bridge7\\Run12.lms", "Section:\tSection1",
           "Run:\tRun 12", "Start time:\t14-May-24 10:35:00",
           "Sampling frequency:\t%d\tHz" % fs, "Number of samples:\t%d" % n,
           "Number of channels:\t2", ""]
    if lead:
        body = ["\tPoint1:+Z\tPoint2:+Y", "\tg\tg"]
    else:
        body = ["Point1:+Z\tPoint2:+Y"]
    body += ["\t" + "\t".join(r) for r in cells]
    with open("lms.txt", "w", newline="") as f:
        f.write("\r\n".join(pre + body) + "\r\n")
    st, b, err = welch(["-q", "lms.txt"])
    desc = "LMS Test.Lab ASCII, " + variant
    t.ok(st == 0, desc + ": exit 0, no -c", err)
    check(b, y, fs, desc, ["Point1:+Z", "Point2:+Y"], "m s-2" if lead else
          "1", G if lead else 1.0)

# ---- 23.8: imc FAMOS ASCII ----
# Modelled on imc FAMOS's ASCII export of one channel: a preamble of
# "Keyword: value" lines (name, comment, unit, sampling interval, trigger
# time, count) in the language of the installation, then the channel's
# name and its values one per line; German in Windows-1252 with decimal
# commas, English with points, French in UTF-8 with decimal commas and
# the space French typography puts before the colon.
fs, n = 10000, 8000
x = tones(n, fs, 1)
for lang, enc, dec, pre in (
        ("German", "cp1252", ",", ["Name: MP1_vertikal",
                                   "Kommentar: Br\u00fccke 7, \u00dcberfahrt 12",
                                   "Einheit: m/s\u00b2", "Abtastzeit: 0,1 ms",
                                   "Triggerzeit: 14.05.2024 10:35:00",
                                   "Anzahl Werte: %d" % n]),
        ("English", "ascii", ".", ["Name: MP1_vertikal",
                                   "Comment: bridge 7, pass 12",
                                   "Unit: m/s^2", "Sampling interval: 0.1 ms",
                                   "Trigger time: 2024-05-14 10:35:00",
                                   "Number of values: %d" % n]),
        ("French", "utf-8", ",", ["Nom : MP1_vertikal",
                                  "Commentaire : pont 7, passage 12",
                                  "Unit\u00e9 : m/s\u00b2",
                                  "P\u00e9riode d\u2019\u00e9chantillonnage : "
                                  "0,1 ms",
                                  "Nombre de valeurs : %d" % n])):
    vals = ["%.6f" % v for v in x[:, 0]]
    with open("famos.txt", "wb") as f:
        f.write(("\r\n".join(pre + ["MP1_vertikal"] +
                             [v.replace(".", dec) for v in vals]) +
                 "\r\n").encode(enc))
    st, b, err = welch(["-q", "famos.txt"])
    desc = "imc FAMOS ASCII, %s preamble" % lang
    t.ok(st == 0, desc + ": exit 0, no --rate", err)
    check(b, printed([[v] for v in vals]), fs, desc, ["MP1_vertikal"],
          "m s-2")
# A rate in French, and a sampling interval that is not a whole rate's.
with open("freq.txt", "w", encoding="utf-8") as f:
    f.write("Fr\u00e9quence d'\u00e9chantillonnage : 25,6 kHz\n"
            "acc\n" + "".join(("%.6f\n" % v).replace(".", ",")
                              for v in x[:, 0]))
st, b, err = welch(["-q", "freq.txt"])
t.ok(st == 0 and len(b) == 1 and float(b[0].meta["fs_hz"]) == 25600,
     "French 'Fr\u00e9quence d'\u00e9chantillonnage : 25,6 kHz': 25600 Hz",
     err)

# ---- 23.5: a header-less ramp in the first column, with --rate ----
fs, n = 10000, 8000
x = tones(n, fs, 1)
with open("ramp.csv", "w") as f:
    for i in range(n):
        f.write("%.4f,%.6f\n" % (i / fs, x[i, 0]))
y = np.loadtxt("ramp.csv", delimiter=",")[:, 1:]
st, b, err = welch(["--rate", "10kHz", "ramp.csv"])
t.ok(st == 0 and err == "railwelch: ramp.csv: read as time column 1 "
     "(unnamed, a ramp of step 1/rate)\n", "a ramp of step 1/rate with "
     "--rate: the time column, said", err)
if len(b) == 1:
    f_, p = signal.welch(y[:, 0], fs=fs, nperseg=NPERSEG)
    t.close(b[0].col("psd"), p, 1e-9, "the ramp's table: one channel, PSD "
            "as scipy's", atol=1e-12 * p.max())
with open("ms.csv", "w") as f:
    for i in range(n):
        f.write("%.1f,%.6f\n" % (i / fs * 1e3, x[i, 0]))
st, b, err = welch(["--rate", "10kHz", "ms.csv"])
t.ok(st == 0 and len(b) == 1 and "time column 1" in err, "a ramp of step "
     "1/rate in ms: the time column", err)
with open("counter.csv", "w") as f:
    for i in range(n):
        f.write("%d,%.6f\n" % (i, x[i, 0]))
st, b, err = welch(["--rate", "10kHz", "counter.csv"])
t.ok(st == 0 and len(b) == 2 and "railwelch: counter.csv: column 1, read "
     "as channel 1, is a ramp of constant step 1 (a sample counter, or a "
     "time column: --time-column 1)\n" in err, "a sample counter with "
     "--rate: read as a channel, said", err)
st, b, err = welch(["ramp.csv"])
t.ok(st == 1 and "no sample rate" in err and "is a ramp of constant step "
     "0.0001" in err, "a ramp without --rate: the error names the ramp", err)
t.done()
