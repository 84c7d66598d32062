"""railwelch at the edges of its input: the clipping rule (no false alarms
on clean signals, alarms on flattened ones), empty recordings and gates
beyond the end, --rate against the file's own rate, duplicate channels,
--unit, --store, a store that cannot be used, long stored names,
libsndfile's hang and MPEG notes, and NaN in one channel of several.  Each
case checks the exit status, the message form 'railwelch: FILE: message'
and stdout."""
import os
import re
import tempfile

import h5py
import numpy as np
import scipy.io.wavfile

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-edge-")
os.chdir(tmp)
rng = np.random.default_rng(11)
FS = 10000
N = 50000


def pcm16(name, x):
    scipy.io.wavfile.write(name, FS, np.round(np.clip(x, -1, 1) * 32767)
                           .astype(np.int16))


def f32(name, x, fs=FS):
    scipy.io.wavfile.write(name, fs, np.asarray(x, dtype=np.float32))


def welch(args, stdin=None, timeout=120):
    p = run(["railwelch"] + args, input=stdin, timeout=timeout)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


# ---- 1. clipping: false alarms ----
tt = np.arange(N) / FS
clean = []
for s in (1e-4, 3e-3, 0.05, 0.2):
    pcm16("noise%g.wav" % s, s * rng.standard_normal(N))
    clean.append("noise%g.wav" % s)
f32("noise.f32.wav", 0.3 * rng.standard_normal(N))
clean.append("noise.f32.wav")
for f, a, ph in ((1000, 0.5, 0), (1000, 0.5, 0.3), (2500, 0.5, 0),
                 (50, 0.8, 0), (1, 0.5, 0), (3, 2e-4, 0), (1234.5, 0.9, 1)):
    x = a * np.sin(2 * np.pi * f * tt + ph)
    pcm16("sine%g-%g-%g.wav" % (f, a, ph), x)
    f32("sine%g-%g-%g.f32.wav" % (f, a, ph), x)
    clean += ["sine%g-%g-%g.wav" % (f, a, ph), "sine%g-%g-%g.f32.wav" % (f, a, ph)]
# Calibrator-like tones at full scale whose period divides the rate: the
# peak value recurs every period, but so do the values next to it.
for f, a in ((1000, 0.995), (2500, 0.999), (500, 0.9999)):
    x = a * np.cos(2 * np.pi * f * tt)
    pcm16("tone%g-%g.wav" % (f, a), x)
    f32("tone%g-%g.f32.wav" % (f, a), x)
    clean += ["tone%g-%g.wav" % (f, a), "tone%g-%g.f32.wav" % (f, a)]
with open("sine.csv", "w") as fh:
    fh.write("t,a\n")
    for i in range(20000):
        fh.write("%.4f,%.6f\n" % (i / FS, 0.5 * np.sin(2 * np.pi * 1000 * i / FS)))
clean.append("sine.csv")
run(["railsynth", "-d", "10s", "--model", "--speed", "60km/h",
     "--passage", "3:7", "--full-scale", "200", "passby.wav"], expect=0)
clean.append("passby.wav")
for f in clean:
    st, out, err = welch([f])
    t.ok(st == 0 and "clipped" not in err and len(parse_stream(out)) == 1,
         "no clipping alarm on clean %s" % f, err)

# ---- 1. clipping: true alarms ----
run(["railsynth", "--noise", "4", "--clip", "10", "--full-scale", "10",
     "-d", "5s", "clipped.wav"], expect=0)
run(["railsynth", "-E", "float", "--noise", "0.1", "--clip", "0.05",
     "c.wav"], expect=0)
pcm16("fullscale.wav", 1.5 * np.sin(np.arange(20000) * 0.3))
f32("clip005.f32.wav", np.clip(0.1 * rng.standard_normal(N), -0.05, 0.05))
# A little clipping of noise: one side only, 0.5 % of the samples.
x = 0.1 * rng.standard_normal(N)
f32("oneside.f32.wav", np.minimum(x, np.quantile(x, 0.995)))
with open("clip.csv", "w") as fh:
    fh.write("t,a\n")
    for i, v in enumerate(np.clip(rng.standard_normal(20000), -1.5, 1.5)):
        fh.write("%.4f,%.17g\n" % (i / FS, v))
for f, sides in (("clipped.wav", 2), ("c.wav", 2), ("fullscale.wav", 2),
                 ("clip005.f32.wav", 2), ("oneside.f32.wav", 1),
                 ("clip.csv", 2)):
    st, out, err = welch([f])
    m = re.search(r"^railwelch: %s: channel 1: clipped \((\d+) samples at "
                  r"the (maximum|minimum) [^;]+?( and \d+ at the minimum "
                  r"[^;]+)?;"
                  r" first at [0-9.]+ s\)$" % re.escape(f), err, re.M)
    t.ok(st == 0 and m is not None and (m.group(3) is not None) == (sides == 2)
         and len(parse_stream(out)) == 1,
         "clipping of %s is warned about, %d side(s), PSD still written" %
         (f, sides), err)
st, out, err = welch(["-q", "clipped.wav"])
t.ok(st == 0 and err == "", "-q silences the clipping warning", err)

# ---- 2. empty recordings, gates beyond the end ----
f32("z.wav", np.zeros(0))
st, out, err = welch(["z.wav"])
t.ok(st == 1 and err == "railwelch: z.wav: no samples\n" and out == b"",
     "a WAV of 0 frames: 'no samples', exit 1", err)
with open("late.csv", "w") as fh:
    fh.write("t,a\n")
    for i in range(5000):
        fh.write("%.3f,%.6f\n" % (100 + i / 1000, rng.standard_normal()))
st, out, err = welch(["--start", "101", "late.csv"])
t.ok(st == 1 and out == b"" and re.fullmatch(
    r"railwelch: late\.csv: --start 101 s is beyond the end \(5 s\)\n", err),
    "text: --start beyond its end says so", err)
f32("five.wav", 0.1 * rng.standard_normal(5 * FS))
st, out, err = welch(["--end", "100", "five.wav"])
b = parse_stream(out)
t.ok(st == 0 and len(b) == 1 and float(b[0].meta["end_s"]) == 5 and re.fullmatch(
    r"railwelch: five\.wav: --end 100 s is beyond the end of the recording "
    r"\(5 s\)\n", err), "--end beyond a WAV's end: a warning, exit 0", err)
st, out, err = welch(["--end", "100", "late.csv"])
t.ok(st == 0 and "late.csv: --end 100 s is beyond the end of the recording "
     "(5 s)" in err, "--end beyond a text file's end: a warning", err)

# ---- 3. --rate against the file's rate ----
with open("tenk.csv", "w") as fh:
    fh.write("t,a\n")
    for i in range(5000):
        fh.write("%.4f,%.6f\n" % (i / FS, rng.standard_normal()))
st, out, err = welch(["--rate", "5000", "tenk.csv"])
b = parse_stream(out)
t.ok(st == 0 and len(b) == 1 and float(b[0].meta["fs_hz"]) == 5000 and
     err == "railwelch: tenk.csv: --rate 5000 Hz replaces the file's own "
     "rate 10000 Hz\n", "--rate different from a time column's rate: used, "
     "with the sound file's warning", err)
st, out, err = welch(["--rate", "10kHz", "tenk.csv"])
t.ok(st == 0 and err == "", "--rate agreeing with the time column: fine", err)
st, out, err = welch(["--rate", "5000", "five.wav"])
b = parse_stream(out)
t.ok(st == 0 and len(b) == 1 and float(b[0].meta["fs_hz"]) == 5000 and
     err == "railwelch: five.wav: --rate 5000 Hz replaces the file's own "
     "rate 10000 Hz\n", "--rate on a sound file: used, with a warning", err)

# ---- 4. duplicate channels ----
st, out, err = welch(["-c", "1,1", "five.wav"])
t.ok(st == 2 and out == b"" and "--channel: channel 1 is given twice" in err,
     "-c 1,1 is a usage error", err)

# ---- 5. --unit ----
# The unit is converted to SI (g is standard gravity in a signal's unit).
for unit, scaling, want, si in (("m/s^2", "density", "m2 s-4 Hz-1", "m s-2"),
                                ("m s-2", "density", "m2 s-4 Hz-1", "m s-2"),
                                ("g", "density", "m2 s-4 Hz-1", "m s-2"),
                                ("V", "spectrum", "V2", "V"),
                                ("1", "density", "Hz-1", "1")):
    st, out, err = welch(["--scale", "2", "--unit", unit, "--scaling",
                          scaling, "five.wav"])
    b = parse_stream(out)
    t.ok(st == 0 and len(b) == 1 and b[0].units[1] == want and
         b[0].meta["unit"] == si, "--unit %s: psd in %s (%s)" % (
             unit, want, b[0].units[1] if b else "-"), err)
st, out, err = welch(["--unit", "m s-2 garbage!", "five.wav"])
t.ok(st == 2 and out == b"" and "--unit: 'm s-2 garbage!' is not a unit" in err,
     "--unit with garbage is a usage error", err)

# ---- 6. --store, 7. stores that fail, 8. long names ----
st, out, err = welch(["--store", "s.h5", "five.wav"])
b = parse_stream(out)
t.ok(st == 0 and len(b) == 1 and b[0].record == "five/ch1" and
     b[0].meta.get("store") == os.path.join(os.path.realpath(tmp), "s.h5"),
     "--store is -o", err)
open("ok.csv", "w").write("t,a\n0,1\n")
open("text.h5", "w").write("not HDF5\n")
for store, what in (("nosuch/dir/s.h5", "a missing folder"),
                    ("ok.csv/s.h5", "a file as folder"),
                    ("text.h5", "a file that is not HDF5")):
    st, out, err = welch(["-o", store, "five.wav", "noise.f32.wav"])
    b = parse_stream(out)
    lines = err.splitlines()
    t.ok(st == 1 and [x.record for x in b] == ["five/ch1", "noise.f32/ch1"] and
         all("store" not in x.meta for x in b) and len(lines) == 2 and
         all(re.match(r"railwelch: (five|noise\.f32)\.wav: store %s: .+" %
                      re.escape(store), x) for x in lines),
         "-o %s (%s): PSDs written under their stem names, the store "
         "error reported per file, exit 1" % (store, what), err)
deep = os.path.join(*(["d" * 60] * 10))
os.makedirs(deep)
f32(os.path.join(deep, "run.wav"), 0.1 * rng.standard_normal(5000))
st, out, err = welch(["-o", "deep.h5", os.path.join(deep, "run.wav")])
b = parse_stream(out)
want = os.path.join(deep, "run") + "/ch1"
t.ok(st == 0 and len(b) == 1 and b[0].record == want and len(want) > 600,
     "a stored name of %d characters" % len(want), err)
if st == 0:
    with h5py.File("deep.h5", "r") as h:
        parent = "records/" + os.path.join(deep, "run")
        found = parent in h and "ch1" in h[parent].keys()
    t.ok(found, "the long record is in the store (records/%s...)" % want[:20])

# ---- 9. libsndfile: MPEG notes, the sf_open hang ----
open("mpeg-junk.bin", "wb").write(b"\xff\xfb\x90\x00" + bytes(
    rng.integers(0, 256, 4000, dtype=np.uint8)))
st, out, err = welch(["mpeg-junk.bin"])
t.ok(st == 1 and out == b"" and err.count("\n") == 1 and
     err.startswith("railwelch: mpeg-junk.bin: "),
     "MPEG-looking junk: one railwelch message, nothing from libmpg123", err)
# The fuzz replay input: an option byte, then the WAV file.
src = os.path.join(os.environ.get("RAIL_SRC", "/nonexistent"), "tests",
                   "fuzz", "regress", "sound", "libsndfile-1118-hang")
if os.path.exists(src):
    hang = "hang.wav"
    open(hang, "wb").write(open(src, "rb").read()[1:])
    st, out, err = welch([hang], timeout=10)
    t.ok(st == 1 and out == b"" and err == "railwelch: %s: not a sound file "
         "or a text table (libsndfile: Error in WAV file. No 'data' chunk "
         "marker.)\n" % hang,
         "libsndfile's sf_open loop: its broken LIST chunk is skipped, "
         "libsndfile's own error at once", err)
    st, out, err = welch(["-"], stdin=open(hang, "rb").read(), timeout=10)
    t.ok(st == 1 and err.startswith("railwelch: stdin: not a sound file"),
         "the same on stdin", err)
else:
    t.ok(False, "the hang fixture %s is missing" % src)

# ---- 10. NaN in one channel of two ----
x = (0.1 * rng.standard_normal((20000, 2))).astype(np.float32)
x[1234, 1] = np.nan
f32("nan2.wav", x)
st, out, err = welch(["nan2.wav"])
b = parse_stream(out)
t.ok(st == 1 and [y.record for y in b] == ["nan2/ch1"] and
     err == "railwelch: nan2.wav: channel 2: NaN at sample 1234 "
     "(t = 0.123400 s)\n", "NaN in channel 2: reported, channel 1 written, "
     "exit 1", err)
if b:
    ref = run(["railwelch", "-c", "1", "nan2.wav"], expect=0)
    t.ok(out == ref.stdout.replace(b"nan2/ch1", b"nan2/ch1"),
         "channel 1's block is the one -c 1 gives")
x[5, 0] = np.inf
f32("nan12.wav", x)
st, out, err = welch(["nan12.wav"])
t.ok(st == 1 and out == b"" and err.splitlines() == [
    "railwelch: nan12.wav: channel 1: Inf at sample 5 (t = 0.000500 s)",
    "railwelch: nan12.wav: channel 2: NaN at sample 1234 (t = 0.123400 s)"],
    "NaN/Inf in every channel: each reported, no output, exit 1", err)
t.done()
