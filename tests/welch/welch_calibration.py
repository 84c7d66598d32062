"""Calibration from the sensor's sheet (issue 13): --full-scale (the
physical value of digital full scale) and --sensitivity (volts per unit,
one or per channel) give the PSD in the measured quantity's SI unit
without hand arithmetic, for a PCM WAV file, a CSV in volts and a
microphone in mV/Pa; railsynth's full_scale= comment is read back; --unit
lists convert to SI with g as standard gravity.  Every PSD is compared
with scipy.signal.welch of the samples calibrated here by hand; the
refusals are checked for their status and message."""
import os
import tempfile

import numpy as np
import scipy.io.wavfile
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
os.chdir(tempfile.mkdtemp(prefix="welch-cal-"))
rng = np.random.default_rng(31)
FS = 8000
GN = 9.80665                    # standard gravity, m s-2 (CGPM 1901)
n = 4 * FS
tt = np.arange(n) / FS
# Two sensors on a 5 V logger: volts, then 16-bit codes of 5 V full scale.
volts = np.column_stack([
    0.8 * np.sin(2 * np.pi * 630 * tt) + 0.1 * rng.standard_normal(n),
    0.5 * np.sin(2 * np.pi * 960 * tt) + 0.05 * rng.standard_normal(n)])
codes = np.round(volts / 5 * 32767).astype(np.int16)
scipy.io.wavfile.write("logger.wav", FS, codes)
v_read = codes.astype(np.float64) / 32768 * 5      # as libsndfile reads it


def welch(args, stdin=None):
    p = run(["railwelch", "--nperseg", "2048"] + args, input=stdin,
            timeout=120)
    return p.returncode, parse_stream(p.stdout), \
        p.stderr.decode(errors="replace")


def same_psd(b, x, desc, unit, fs=FS):
    f, p = signal.welch(x, fs=fs, nperseg=2048)
    if not t.ok(b.meta.get("unit") == unit and
                b.units[1] == "%s Hz-1" % {"m s-2": "m2 s-4", "Pa": "Pa2",
                                           "V": "V2"}[unit],
                "%s: unit %s, PSD in its square per hertz" % (desc, unit),
                (b.meta.get("unit"), b.units)):
        return
    t.close(b.col("psd"), p, 1e-9, desc + ": scipy's PSD of the samples "
            "calibrated by hand", atol=1e-12 * p.max())


# ---- a PCM file: --full-scale 5V and one sensitivity per channel
st, b, err = welch(["--full-scale", "5V", "--sensitivity",
                    "100mV/gn,10.2mV/(m/s2)", "logger.wav"])
t.ok(st == 0 and len(b) == 2 and err == "",
     "--full-scale 5V --sensitivity 100mV/gn,10.2mV/(m/s2): exit 0", err)
if len(b) == 2:
    same_psd(b[0], v_read[:, 0] / 0.1 * GN, "channel 1 at 100 mV/gn",
             "m s-2")
    same_psd(b[1], v_read[:, 1] / 0.0102, "channel 2 at 10.2 mV/(m/s2)",
             "m s-2")
    t.ok(abs(float(b[0].meta["scale"]) - 5 / 0.1 * GN) < 1e-12 * 490,
         "channel 1's scale is 5 V / (100 mV/gn) = 490.3325 m s-2",
         b[0].meta["scale"])
# One sensitivity for both; the full scale alone gives volts.
st, b, err = welch(["--full-scale", "5V", "--sensitivity", "1V/g",
                    "logger.wav"])
t.ok(st == 0 and len(b) == 2, "one sensitivity for two channels", err)
if len(b) == 2:
    same_psd(b[1], v_read[:, 1] / 1 * GN, "1 V/g on channel 2", "m s-2")
st, b, err = welch(["--full-scale", "5V", "-c", "2", "logger.wav"])
t.ok(st == 0 and len(b) == 1, "--full-scale alone: exit 0", err)
if len(b) == 1:
    same_psd(b[0], v_read[:, 1], "--full-scale 5V alone: volts", "V")

# ---- a CSV in volts takes --sensitivity alone; a microphone in mV/Pa
mic = 0.02 * np.sin(2 * np.pi * 400 * tt) + 0.002 * rng.standard_normal(n)
np.savetxt("mic.csv", mic, fmt="%.17g")
st, b, err = welch(["--rate", "8kHz", "--sensitivity", "50mV/Pa",
                    "mic.csv"])
t.ok(st == 0 and len(b) == 1, "CSV in volts, --sensitivity 50mV/Pa: exit 0",
     err)
if len(b) == 1:
    same_psd(b[0], mic / 0.05, "a microphone at 50 mV/Pa", "Pa")

# ---- railsynth's full_scale= comment is read back
run(["railsynth", "--noise", "0.5", "--full-scale", "4", "-d", "2s",
     "synth.wav"], expect=0)
fs_, raw = scipy.io.wavfile.read("synth.wav")
st, b, err = welch(["synth.wav"])
t.ok(st == 0 and len(b) == 1, "a railsynth WAV without options: exit 0", err)
if len(b) == 1:
    same_psd(b[0], raw.astype(np.float64) / 32768 * 4,
             "railsynth's full_scale=4 m s-2 read back", "m s-2", fs=fs_)
st, b, err = welch(["--scale", "1", "synth.wav"])
t.ok(st == 0 and len(b) == 1 and float(b[0].meta["scale"]) == 1,
     "--scale overrides the stated full scale", err)

# ---- per-channel --unit lists, g as standard gravity
st, b, err = welch(["--scale", "10,2", "--unit", "g,kPa", "logger.wav"])
t.ok(st == 0 and len(b) == 2, "--unit g,kPa: exit 0", err)
if len(b) == 2:
    same_psd(b[0], codes[:, 0] / 32768 * 10 * GN, "--unit g (standard "
             "gravity)", "m s-2")
    same_psd(b[1], codes[:, 1] / 32768 * 2 * 1000, "--unit kPa", "Pa")
st, b, err = welch(["--scale", "10", "--unit", "[g]", "-c", "1",
                    "logger.wav"])
t.ok(st == 0 and len(b) == 1 and b[0].meta["unit"] == "m s-2",
     "--unit [g] as a logger header writes it", err)
st, b, err = welch(["--scale", "10", "--unit", "mg", "-c", "1",
                    "logger.wav"])
if t.ok(st == 0 and len(b) == 1, "--unit mg: exit 0", err):
    same_psd(b[0], codes[:, 0] / 32768 * 10 * GN / 1000,
             "--unit mg (a thousandth of standard gravity)", "m s-2")

# ---- refusals
for args, status, msg in (
        (["--sensitivity", "100mV/gn", "logger.wav"], 1,
         "railwelch: logger.wav: --sensitivity: a sound file's samples are "
         "relative to full scale: give --full-scale (e.g. 5V)"),
        (["--rate", "8kHz", "--full-scale", "5V", "mic.csv"], 1,
         "railwelch: mic.csv: --full-scale: a text table's values are not "
         "relative to a full scale"),
        (["--full-scale", "5V", "--sensitivity", "1V/g,1V/g,1V/g",
          "logger.wav"], 1,
         "railwelch: logger.wav: --sensitivity: 3 values for 2 channels"),
        (["--full-scale", "200m/s2", "--sensitivity", "1V/g",
          "logger.wav"], 1,
         "railwelch: logger.wav: --sensitivity: the samples are in m s-2, "
         "not volts"),
        (["--scale", "2", "--sensitivity", "1V/g", "logger.wav"], 2,
         "railwelch: --full-scale and --sensitivity give the scale and the "
         "unit: not with --scale or --unit"),
        (["--sensitivity", "100mV", "logger.wav"], 2,
         "railwelch: --sensitivity: '100mV' is not a sensitivity"),
        (["--sensitivity", "100m/gn", "logger.wav"], 2,
         "railwelch: --sensitivity: sensitivity '100m/gn': "),
        (["--full-scale", "-5V", "logger.wav"], 2,
         "railwelch: --full-scale: '-5V' is not a positive value"),
        # A bare full scale with a sensitivity: volts or the quantity?
        # (it was taken as volts, silently.)
        (["--full-scale", "5", "--sensitivity", "100mV/gn", "logger.wav"],
         2, "railwelch: --full-scale: 5 without a unit is ambiguous with "
         "--sensitivity: write the voltage with its unit (5V)"),
        (["--full-scale", "5V,5", "--sensitivity", "100mV/gn",
          "logger.wav"], 2, "railwelch: --full-scale: 5 without a unit")):
    p = run(["railwelch"] + args, timeout=60)
    err = p.stderr.decode(errors="replace")
    t.ok(p.returncode == status and err.startswith(msg) and p.stdout == b"",
         "%s: exit %d, '%s'" % (" ".join(args), status, msg[:50]), err)
# ---- --sensitivity on a text table whose header gives a physical unit
with open("header_ms2.csv", "w") as f:
    f.write("time [s];a [m/s\u00b2];b [g]\n")
    for i in range(2000):
        f.write(("%.6f;%.6f;%.6f\n" % (i / FS, volts[i, 0], volts[i, 1]))
                .replace(".", ","))
st, b, err = welch(["-q", "--sensitivity", "100mV/gn", "header_ms2.csv"])
t.ok(st == 1 and b == [] and "header_ms2.csv: --sensitivity: the samples "
     "are in m s-2, not volts" in err,
     "--sensitivity on a table in m/s2: that file's error", (st, err))
# A header in mV: the values are millivolts.
with open("header_mv.csv", "w") as f:
    f.write("time [s],a [mV]\n")
    for i in range(n):
        f.write("%.6f,%.3f\n" % (i / FS, 1000 * volts[i, 0]))
mv = np.round(1000 * volts[:, 0], 3)
st, b, err = welch(["-q", "--sensitivity", "100mV/gn", "header_mv.csv"])
t.ok(st == 0 and len(b) == 1, "--sensitivity on a table in mV: exit 0", err)
if len(b) == 1:
    same_psd(b[0], mv / 1000 / 0.1 * GN, "a table in mV at 100 mV/gn",
             "m s-2")
# ---- two sensitivities for one channel: the grammar of the message ----
st, b, err = welch(["-q", "--sensitivity", "100mV/gn,50mV/gn",
                    "header_mv.csv"])
t.ok(st == 1 and "--sensitivity: 2 values for 1 channel\n" in err,
     "2 sensitivities for 1 channel: '1 channel'", err)

# ---- per a quantity no rail sensor measures (issue 23.3) ----
# Bruel & Kjaer data sheets write "10.2 mV/ms-2"; read as units, ms-2 is
# per millisecond squared (s-2, a PSD 10^12 too high), so it is refused,
# saying the reading and what to write.
for sens, reading, hint in (
        ("10.2mV/ms-2", "s-2", "('ms' is milliseconds), which is no "
         "quantity a rail sensor measures: for metres per second squared "
         "write 10.2mV/(m s-2) or 10.2mV/(m/s2)"),
        ("10.2mV/ms^-2", "s-2", "('ms' is milliseconds)"),
        ("1V/s", "s", "which is no quantity a rail sensor measures "
         "(acceleration m s-2, velocity m s-1, displacement m, force N, "
         "pressure Pa, strain 1, voltage V)"),
        ("1V/Hz", "s-1", "which is no quantity")):
    p = run(["railwelch", "--full-scale", "5V", "--sensitivity", sens,
             "logger.wav"], timeout=60)
    err = p.stderr.decode()
    t.ok(p.returncode == 2 and p.stdout == b"" and err.startswith(
         "railwelch: --sensitivity: sensitivity '%s': per '%s' reads as %s" %
         (sens, sens.split("/", 1)[1], reading)) and hint in err,
         "--sensitivity %s: refused, read as %s" % (sens, reading), err)
# What it means, written as units: the PSD in m s-2, scipy's of volts over
# 10.2 mV per m s-2; a velocity sensor's mV/(mm/s) in m s-1; no warning.
for sens, k, unit in (("10.2mV/(m s-2)", 0.0102, "m s-2"),
                      ("10.2mV/(m/s2)", 0.0102, "m s-2"),
                      ("20mV/(mm/s)", 20.0, "m s-1")):
    st, b, err = welch(["--full-scale", "5V", "--sensitivity", sens,
                        "-c", "1", "logger.wav"])
    if t.ok(st == 0 and len(b) == 1 and err == "" and
            b[0].meta["unit"] == unit, "--sensitivity %s: %s, no warning" %
            (sens, unit), (st, err)):
        f, pw = signal.welch(v_read[:, 0] / k, fs=FS, nperseg=2048)
        t.close(b[0].col("psd"), pw, 1e-9, "--sensitivity %s: scipy's PSD "
                "of volts / %g" % (sens, k), atol=1e-12 * pw.max())
# A signal whose unit is none of those quantities is warned about.
with open("header_ms.csv", "w") as f:
    f.write("time [s],a [ms-2]\n")
    for i in range(n):
        f.write("%.6f,%.6f\n" % (i / FS, volts[i, 0]))
st, b, err = welch(["header_ms.csv"])
t.ok(st == 0 and len(b) == 1 and b[0].meta["unit"] == "s-2" and err ==
     "railwelch: header_ms.csv: channel 1: the samples are in s-2, no "
     "quantity a rail sensor measures (acceleration m s-2, velocity m s-1, "
     "displacement m, force N, pressure Pa, strain 1, voltage V); 'ms' is "
     "milliseconds: for metres per second write 'm s-2', 'm/s2'\n",
     "a header unit ms-2 (s-2): warned", err)
st, b, err = welch(["--scale", "2", "--unit", "Hz", "logger.wav"])
t.ok(st == 0 and len(b) == 2 and err.count("the samples are in s-1, no "
     "quantity a rail sensor measures") == 2,
     "--unit Hz: each channel warned", err)
t.done()
