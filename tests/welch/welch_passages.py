"""railwelch --passages on continuous wayside recordings: every pass-by
becomes a record with its start_s/end_s, named by its start (distinct,
stable, in time order), each PSD equal to scipy.signal.welch on the
samples of its span; a knock (30 ms) and the quiet gaps are not pass-bys;
trains 6 dB to 40 dB above the floor are all found.  A meta-file with a
start column (seconds, with units, or ISO times against a logger CSV's
time stamps) gives each train its own speed, through railpeaks and
railmatch and into the store.  --passage with --passages is a usage error;
noise alone is an error of that file."""
import os
import tempfile

import h5py
import numpy as np
import scipy.io.wavfile
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-passages-")
os.chdir(tmp)
rng = np.random.default_rng(11)
NPERSEG = 1024
KMH = 1000 / 3600.0


def wayside(fs, T, trains, knock=None):
    """Noise with raised-sine bursts (start, end, amplitude) of a 700 Hz
    tone plus broadband train noise."""
    n = int(T * fs)
    tt = np.arange(n) / fs
    x = 0.01 * rng.standard_normal(n)
    for a, b, amp in trains:
        m = (tt >= a) & (tt < b)
        env = np.sin(np.pi * (tt[m] - a) / (b - a))
        x[m] += amp * env * (np.sin(2 * np.pi * 700 * tt[m]) +
                             0.3 * rng.standard_normal(m.sum()))
    if knock is not None:
        k = int(knock * fs)
        x[k:k + int(0.03 * fs)] += 1.0
    return x.astype(np.float32)


fs = 10000
trains = [(10, 18, 1.0), (40, 45, 0.03), (80, 95, 2.0), (101, 104, 0.5)]
x = wayside(fs, 120, trains, knock=60)
scipy.io.wavfile.write("wayside.wav", fs, x)
p = run(["railwelch", "--passages", "--nperseg", str(NPERSEG), "wayside.wav"])
b = parse_stream(p.stdout)
t.ok(p.returncode == 0 and p.stderr == b"" and len(b) == len(trains),
     "four trains (6 to 46 dB over the floor), a knock: four records",
     [(x.meta["start_s"], x.meta["end_s"]) for x in b])
names = [x.record for x in b]
t.ok(names == sorted(names) and len(set(names)) == len(names) and
     all(n == "wayside/t%07.1f/ch1" % float(x.meta["start_s"])
         for n, x in zip(names, b)),
     "names distinct, by start time, in time order", names)
for (a, e, amp), blk in zip(trains, b):
    s0, s1 = float(blk.meta["start_s"]), float(blk.meta["end_s"])
    core = (a + (e - a) / 4, e - (e - a) / 4)
    t.ok(a - 0.7 <= s0 <= core[0] and core[1] <= s1 <= e + 0.7,
         "train %g..%g s: span %g..%g s covers its core, within 0.7 s of "
         "its ends" % (a, e, s0, s1))
    seg = x[int(round(s0 * fs)):int(round(s1 * fs))].astype(float)
    f, ref = signal.welch(seg, fs=fs, nperseg=NPERSEG)
    t.ok(int(blk.meta["n_samples"]) == len(seg) and
         blk.meta["passage"] == "t%07.1f" % s0, "train %g s: n_samples, "
         "passage key" % a, blk.meta)
    t.close(blk.col("psd"), ref, 1e-9, "train %g s: PSD as scipy's on the "
            "span's samples" % a, atol=1e-12 * ref.max())
p2 = run(["railwelch", "--passages", "--nperseg", str(NPERSEG), "wayside.wav"])
t.ok(p2.stdout == p.stdout, "the same records again (stable)")
# Inside --start/--end only.
p = run(["railwelch", "-q", "--passages", "--start", "30", "--end", "100",
         "wayside.wav"])
b = parse_stream(p.stdout)
t.ok(p.returncode == 0 and len(b) == 2 and 40 <= float(b[0].meta["start_s"])
     < 42 and 79 <= float(b[1].meta["start_s"]) < 81,
     "--start 30 --end 100: the two trains inside", p.stderr)

# ---- a meta-file by file and start: each train its own speed ----
with open("log.csv", "w") as f:
    f.write("file,start,speed [km/h],service\n")
    f.write("wayside.wav,1.4 min,100,ICE\n")     # 84 s: the third
    f.write("wayside.wav,12,60,RE\n")
    f.write("wayside.wav,42 s,80,S\n")
    f.write("wayside.wav,,50,unknown\n")         # the others
p = run(["railwelch", "--passages", "--meta-file", "log.csv", "-o",
         "survey.h5", "wayside.wav"])
p2 = run(["railpeaks"], input=p.stdout)
p3 = run(["railmatch"], input=p2.stdout)
m = [x for x in parse_stream(p3.stdout) if x.table == "matches"]
want = [60, 80, 100, 50]
t.ok(p.returncode == 0 and p3.returncode == 0 and len(m) == 4 and
     [round(float(x.meta["speed_mps"]) / KMH, 9) for x in m] == want and
     [x.meta["service"] for x in m] == ["RE", "S", "ICE", "unknown"],
     "each train its speed from the log, through railmatch",
     (p.stderr, p3.stderr, [x.meta.get("speed_mps") for x in m]))
with h5py.File("survey.h5", "r") as f:
    got = []
    for blk in parse_stream(p.stdout):
        rec = "records/" + blk.record
        got.append(round(f[rec].attrs["speed_mps"] / KMH, 9) if rec in f
                   else None)
t.ok(got == want, "four records in the store, each with its speed", got)
# Two rows starting in one pass-by: that pass-by's error only.
with open("log2.csv", "w") as f:
    f.write("file,start,speed\nwayside.wav,12,60km/h\nwayside.wav,13,70km/h\n"
            "wayside.wav,42,80km/h\n")
p = run(["railwelch", "-q", "--passages", "--meta-file", "log2.csv",
         "wayside.wav"])
b = parse_stream(p.stdout)
t.ok(p.returncode == 1 and len(b) == 3 and p.stderr.decode() ==
     "railwelch: wayside.wav: t00009.8: lines 2 and 3 of the meta-file both "
     "start in 9.8..18.2 s\n", "two rows in one pass-by: its error", p.stderr)
# A row whose start lies in no pass-by: warned about, not lost silently.
with open("log3.csv", "w") as f:
    f.write("file,start,speed\nwayside.wav,12,60km/h\nwayside.wav,25,70km/h\n")
p = run(["railwelch", "--passages", "--meta-file", "log3.csv",
         "wayside.wav"])
t.ok(p.returncode == 0 and p.stderr.decode().endswith(
     "railwelch: log3.csv: line 3: its start matches no pass-by of its "
     "recording\n"), "a start in no pass-by: a warning", p.stderr)

# ---- a logger CSV with ISO time stamps, a log with ISO start times ----
fs2 = 2000
y = wayside(fs2, 60, [(12, 20, 1.0), (40, 50, 1.0)])
with open("logger.csv", "w") as f:
    f.write("Time,acc\ns,g\n")
    for i in range(len(y)):
        sec = 10 * 60 + 35 * 1 + i / fs2          # from 10:10:35
        hh, rem = divmod(10 * 3600 + sec, 3600)
        mm, ss = divmod(rem, 60)
        f.write("2024-05-14 %02d:%02d:%09.6f,%.6f\n" % (hh, mm, ss, y[i]))
with open("iso.csv", "w") as f:
    f.write("file;start;speed\n")
    f.write("logger.csv;2024-05-14T10:11:35;90 km/h\n")   # 60 s: none
    f.write("logger.csv;2024-05-14T10:11:20;120 km/h\n")  # 45 s: second
    f.write("logger.csv;2024-05-14 10:10:50;40 km/h\n")   # 15 s: first
p = run(["railwelch", "-q", "--passages", "--nperseg", "512", "--meta-file",
         "iso.csv", "logger.csv"])
b = parse_stream(p.stdout)
t.ok(p.returncode == 0 and [round(float(x.meta["speed_mps"]) / KMH, 9)
     for x in b] == [40, 120] and b[0].meta["time_origin"] ==
     "2024-05-14T10:10:35.000000", "ISO start times against the time "
     "stamps", (p.stderr, [x.meta for x in b]))

# ---- errors ----
p = run(["railwelch", "--passage", "--passages", "wayside.wav"])
t.ok(p.returncode == 2 and b"exclude each other" in p.stderr,
     "--passage with --passages: usage error", p.stderr)
scipy.io.wavfile.write("quiet.wav", fs, (0.01 * rng.standard_normal(
    30 * fs)).astype(np.float32))
p = run(["railwelch", "--passages", "quiet.wav", "wayside.wav"])
b = parse_stream(p.stdout)
err = p.stderr.decode()
t.ok(p.returncode == 1 and len(b) == 4 and err.startswith(
     "railwelch: quiet.wav: --passages: no pass-by stands out of the noise")
     and err.count("\n") == 1, "noise alone: an error of that file, the "
     "other processed", err)
t.done()
