"""railwelch on the text tables of a field engineer's acceptance test, each
written here as the logger writes it: epoch time columns in s, ms, us and
ns under names with and without a unit (the rate, the unit said, a
time_origin from the first time, ISO meta-file starts matched by it);
a 51.2 kHz column rounded to 10 us (steps of 10, 20 and 30 us) accepted,
its missing sample and repeated time still refused; catman's time header
"Zeit  1 - Standardmessrate [s]"; a one-channel LabVIEW .lvm without an
X column; the message for meta-file rows whose starts match nothing."""
import datetime
import math
import os
import tempfile

import numpy as np

from railtest import Tap, parse_stream, run

t = Tap()
os.chdir(tempfile.mkdtemp(prefix="welch-accept-"))
T0 = 1715683200             # 2024-05-14T10:40:00Z
ORIGIN = datetime.datetime.fromtimestamp(T0, datetime.timezone.utc) \
    .strftime("%Y-%m-%dT%H:%M:%SZ")


def welch(args):
    p = run(["railwelch"] + args)
    return p.returncode, parse_stream(p.stdout), p.stderr.decode()


def epoch_file(name, header, fs, n, exp, amp=None):
    """n rows at fs of epoch times in units of 10^exp s, printed exactly
    from integers (as a logger prints its clock)."""
    step = round(10 ** -exp / fs)
    with open(name, "w") as f:
        f.write(header + ",a [m/s2]\n")
        for i in range(n):
            a = math.sin(i * 0.4) * (amp(i) if amp else 1)
            if exp == 0:
                f.write("%d.%04d,%.5f\n" % (T0 + i // 10000, i % 10000, a))
            else:
                f.write("%d,%.5f\n" % (T0 * 10 ** -exp + i * step, a))


# ---- 1: epoch times under names with and without a unit ----
for hdr, exp, unit, opt, fs in (
        ("timestamp_ns", -9, "ns", [], 10000),
        ("timestamp_ns", -9, "ns", ["--time-column", "1"], 10000),
        ("time", -9, "ns", [], 10000), ("timestamp", -6, "us", [], 10000),
        ("t", -3, "ms", [], 1000),
        ("time", -9, "ns", ["--time-column", "1"], 10000),
        ("time", 0, "s", [], 10000)):
    epoch_file("e.csv", hdr, fs, 20000, exp)
    st, b, err = welch(opt + ["e.csv"])
    desc = "epoch times in %s under '%s'%s" % (unit, hdr, " " + " ".join(opt)
                                                if opt else "")
    t.ok(st == 0 and len(b) == 1 and b[0].meta.get("fs_hz") == str(fs),
         desc + ": %d Hz" % fs, (st, err, b and b[0].meta.get("fs_hz")))
    t.ok(len(b) == 1 and b[0].meta.get("time_origin") == ORIGIN,
         desc + ": time_origin the first time, UTC", b and b[0].meta)
    said = "time column 1 in %s" % unit
    t.ok(said in err and ("epoch times from " + ORIGIN) in err and
         (("too large for s" in err) == (hdr != "timestamp_ns" and exp != 0)),
         desc + ": the note says the unit and the origin", err)
# Epoch seconds with decimal commas, ';'-separated, the cells quoted.
with open("dc.csv", "w") as f:
    f.write('"Zeit";"a"\n')
    for i in range(4000):
        f.write(('"%d,%04d";"%.5f"\n' % (T0 + i // 10000, i % 10000,
                                          math.sin(i * 0.4)))
                .replace(".", ","))
st, b, err = welch(["dc.csv"])
t.ok(st == 0 and len(b) == 1 and b[0].meta.get("fs_hz") == "10000" and
     b[0].meta.get("time_origin") == ORIGIN,
     "epoch seconds with decimal commas, quoted: time_origin", (err, b and
                                                                b[0].meta))
# A header that says s over ns values: refused, the unit to give named.
epoch_file("es.csv", "time [s]", 10000, 2000, -9)
st, b, err = welch(["es.csv"])
t.ok(st == 1 and b == [] and "is not seconds" in err and "time [ns]" in err,
     "epoch ns under 'time [s]': refused, naming ns", err)
# Relative times keep no origin.
with open("rel.csv", "w") as f:
    f.write("time,a\n")
    for i in range(4000):
        f.write("%.4f,%.5f\n" % (i / 10000, math.sin(i * 0.4)))
st, b, err = welch(["rel.csv"])
t.ok(st == 0 and len(b) == 1 and "time_origin" not in b[0].meta and
     b[0].meta.get("fs_hz") == "10000", "relative times: no time_origin",
     (err, b and b[0].meta))

# ---- 4: ISO meta-file starts against epoch times, the message ----
# 20 s at 10 kHz of epoch seconds, a pass-by at 5..10 s.
epoch_file("ep.csv", "time", 10000, 200000, 0,
           lambda i: 1.0 if 50000 <= i < 100000 else 1e-3)
iso = lambda s: datetime.datetime.fromtimestamp(
    T0 + s, datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
with open("m.csv", "w") as f:
    f.write("file,start,speed\nep.csv,%s,60km/h\n" % iso(6))
st, b, err = welch(["--passages", "--meta-file", "m.csv", "ep.csv"])
t.ok(st == 0 and len(b) == 1 and b[0].meta.get("speed") == "60km/h" and
     "no row" not in err and "matches no" not in err,
     "epoch seconds: an ISO start in the pass-by matches it", (err, b and
                                                               b[0].meta))
with open("m2.csv", "w") as f:
    f.write("file,start,speed\nep.csv,%s,60km/h\n" % iso(15))
st, b, err = welch(["--passages", "--meta-file", "m2.csv", "ep.csv"])
t.ok(st == 0 and "no row in the meta-file" not in err and
     "ep.csv: none of the meta-file m2.csv's 1 row for it starts in" in err,
     "a row whose start is elsewhere: not 'no row'", err)
with open("m3.csv", "w") as f:
    f.write("file,start,speed\nrel.csv,%s,60km/h\n" % iso(0))
st, b, err = welch(["--meta-file", "m3.csv", "rel.csv"])
t.ok("no row in the meta-file" not in err and "an ISO start needs a time "
     "of day" in err, "an ISO start for relative times: said so", err)

# ---- 2: 51.2 kHz, times rounded to 10 us ----
fs = 51200
for dur in (1, 3):
    n = fs * dur
    x = np.sin(2 * np.pi * 700 * np.arange(n) / fs)
    with open("t5.csv", "w") as f:
        f.write("time [s],a [m/s2]\n")
        for i in range(n):
            f.write("%.5f,%.6f\n" % (i / fs, x[i]))
    for opt in ([], ["--rate", "51.2kHz"]):
        st, b, err = welch(opt + ["t5.csv"])
        fsr = float(b[0].meta["fs_hz"]) if len(b) == 1 else 0
        # The span is known to a unit of the last time: the rate to
        # (n - 1) 1e-5 / span^2 Hz, made whole when that is below 0.5 Hz.
        unc = (n - 1) * 1e-5 / ((n - 1) / fs) ** 2
        good = fsr == fs if unc < 0.5 or opt else abs(fsr - fs) <= unc
        t.ok(st == 0 and good and len(b) == 1 and
             b[0].meta.get("n_samples") == str(n),
             "%d s at 51.2 kHz printed to 10 us%s: accepted, %s Hz" %
             (dur, " " + " ".join(opt) if opt else "", fsr), (st, err))
        if len(b) == 1:
            a = b[0].array()
            f0 = a[np.argmax(a[:, 1]), 0]
            t.ok(abs(f0 - 700) <= fs / int(b[0].meta["nperseg"]),
                 "its peak at 700 Hz", f0)
# Defects of the rounded column still refused.
n = fs * 2
lines = ["%.5f,%.6f" % (i / fs, math.sin(i * 0.3)) for i in range(n)]
for what, bad in (("a missing sample", lines[:70000] + lines[70001:]),
                  ("a repeated time", lines[:70000] + [lines[69999]] +
                   lines[70001:]),
                  ("a missing sample early", lines[:500] + lines[501:])):
    with open("bad.csv", "w") as f:
        f.write("time [s],a\n" + "\n".join(bad) + "\n")
    st, b, err = welch(["bad.csv"])
    t.ok(st == 1 and b == [] and "time column not evenly spaced" in err,
         "10 us times at 51.2 kHz, %s: refused" % what, err)

# ---- 3: catman's time header ----
with open("c.csv", "w", encoding="latin-1", newline="") as f:
    f.write('"Datei:";"run.bin"\r\n"Zeit  1 - Standardmessrate [s]";'
            '"MP2 vertikal [m/s\xb2]";"MP3 lateral [m/s\xb2]"\r\n')
    for i in range(6000):
        f.write(("%.5f;%.6f;%.6f\r\n" % (i / 2400, math.sin(i * .3),
                                         math.cos(i * .2))).replace(".", ","))
st, b, err = welch(["c.csv"])
t.ok(st == 0 and [x.meta.get("channel_name") for x in b] ==
     ["MP2 vertikal", "MP3 lateral"] and
     all(x.meta.get("fs_hz") == "2400" for x in b),
     "catman 'Zeit  1 - Standardmessrate [s]': the time column", (err, [
         x.meta for x in b]))

# ---- 5: LabVIEW .lvm, one channel, X_Columns No ----
L = ["LabVIEW Measurement\t", "Separator\tTab", "Decimal_Separator\t.",
     "X_Columns\tNo", "***End_of_Header***\t", "\t", "Channels\t1\t",
     "Samples\t4000\t", "Y_Unit_Label\tVolts\t", "X_Dimension\tTime\t",
     "X0\t0.0000000000000000E+0\t", "Delta_X\t1.000000E-4\t",
     "***End_of_Header***\t\t", "Voltage\tComment"]
L += ["%.6E" % math.sin(i * 0.3) for i in range(4000)]
with open("v.lvm", "w", newline="") as f:
    f.write("\r\n".join(L) + "\r\n")
st, b, err = welch(["v.lvm"])
t.ok(st == 0 and len(b) == 1 and b[0].meta.get("channel_name") == "Voltage"
     and b[0].meta.get("fs_hz") == "10000",
     "LabVIEW one channel, no X column: named Voltage", b and b[0].meta)
t.done()
