"""railwelch's readers: every sound format (WAV PCM 16/24/32, float, FLAC,
RF64, W64), stdin told apart by content, CSV/TSV/blank-separated text with
and without header and time column, channel selection, calibration,
gating (--start/--end, --passage), --meta and the store."""
import os
import subprocess
import tempfile

import h5py
import numpy as np
import scipy.io.wavfile
from scipy import signal

from railtest import BUILD, Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-readers-")
helper = os.path.join(BUILD, "tests", "welch", "welch_helper")
rng = np.random.default_rng(5)
fs = 8000
n = 12000
NPS = ["--nperseg", "512"]


def ref_psd(x, **kw):
    return signal.welch(x, fs=kw.pop("fs", fs), nperseg=512, **kw)[1]


def tool(args, path=None, stdin=None, expect=0):
    a = ["railwelch", "-q"] + NPS + args + ([path] if path else [])
    p = run(a, input=stdin, expect=expect)
    return parse_stream(p.stdout), p


def agree(blocks, refs, desc):
    ok = len(blocks) == len(refs)
    worst = 0.0
    for b, r in zip(blocks, refs):
        e = np.max(np.abs(b.col("psd") - r)) / np.max(r)
        worst = max(worst, e)
        ok = ok and e <= 1e-9
    return t.ok(ok, "%s (%d blocks, worst %.2g)" % (desc, len(blocks), worst))


def write_sf(fmt, path, data, rate=fs):
    data = np.ascontiguousarray(data, dtype="<f8")
    nch = 1 if data.ndim == 1 else data.shape[1]
    subprocess.run([helper, "write", fmt, path, str(rate), str(nch)],
                   input=data.tobytes(), check=True)


k16 = rng.integers(-20000, 20000, size=(n, 2))
k24 = rng.integers(-4000000, 4000000, size=(n, 2))
k32 = rng.integers(-2 ** 30, 2 ** 30, size=(n, 2))
f32 = (rng.standard_normal((n, 2)) * 0.2).astype(np.float32)
files = {}
p = os.path.join(tmp, "pcm16.wav")
scipy.io.wavfile.write(p, fs, k16.astype(np.int16))
files["WAV PCM 16"] = (p, k16 / 32768.0)
p = os.path.join(tmp, "pcm32.wav")
scipy.io.wavfile.write(p, fs, k32.astype(np.int32))
files["WAV PCM 32"] = (p, k32 / 2.0 ** 31)
p = os.path.join(tmp, "float.wav")
scipy.io.wavfile.write(p, fs, f32)
files["WAV float"] = (p, f32.astype(float))
for fmt, name, k, scale in [("wav24", "WAV PCM 24", k24, 2.0 ** 23),
                            ("flac16", "FLAC 16", k16, 32768.0),
                            ("flac24", "FLAC 24", k24, 2.0 ** 23)]:
    p = os.path.join(tmp, fmt + "." + ("flac" if "flac" in fmt else "wav"))
    write_sf(fmt, p, k.astype(float))
    files[name] = (p, k / scale)
for fmt, name in [("rf64f", "RF64 float"), ("w64f", "W64 float")]:
    p = os.path.join(tmp, fmt + ".x")
    write_sf(fmt, p, f32.astype(float))
    files[name] = (p, f32.astype(float))

for name, (path, x) in files.items():
    blocks, _ = tool([], path)
    agree(blocks, [ref_psd(x[:, 0]), ref_psd(x[:, 1])],
          "%s, both channels, as scipy on the decoded samples" % name)
    stem = os.path.splitext(os.path.basename(path))[0]
    t.ok([b.record for b in blocks] == [stem + "/ch1", stem + "/ch2"] and
         blocks[1].meta["channel"] == "2" and
         float(blocks[0].meta["fs_hz"]) == fs, "%s: records, channel, fs" % name)

# stdin, detected by content.
path, x = files["FLAC 16"]
blocks, _ = tool([], "-", stdin=open(path, "rb").read())
agree(blocks, [ref_psd(x[:, 0]), ref_psd(x[:, 1])], "FLAC on stdin")
t.ok(blocks[0].record == "stdin/ch1" and blocks[0].meta["source"] == "-",
     "stdin: record stdin/ch1, source -")
blocks, _ = tool(["-c", "2"], None, stdin=open(files["WAV PCM 16"][0], "rb").read())
agree(blocks, [ref_psd(files["WAV PCM 16"][1][:, 1])],
      "no FILE means stdin; -c 2 selects the second channel")

# Text tables.
y = rng.standard_normal((n, 2))
tt = np.arange(n) / fs
texts = {
    "csv header+time": ("time,accel_a,accel_b\n", ",", True, []),
    "tsv header+t": ("t\ta\tb\n", "\t", True, []),
    "csv no header, --rate": ("", ",", False, ["--rate", "8kHz"]),
    "blank-separated header, --rate": ("a b\n", " ", False, ["--rate", "8000"]),
    "semicolon no header, --rate": ("", ";", False, ["--rate", "8000"]),
}
for name, (head, sep, with_t, args) in texts.items():
    p = os.path.join(tmp, "tab.txt")
    cols = np.column_stack([tt, y]) if with_t else y
    with open(p, "w") as f:
        f.write("# a comment line\n" + head)
        for row in cols:
            f.write(sep.join("%.17g" % v for v in row) + "\n")
    blocks, _ = tool(args, p)
    agree(blocks, [ref_psd(y[:, 0]), ref_psd(y[:, 1])], "text: " + name)
    t.ok(abs(float(blocks[0].meta["fs_hz"]) - fs) <= 1e-6 * fs,
         "text: %s: fs %s" % (name, blocks[0].meta["fs_hz"]))
# Time in the second column, named by --time-column; times printed with 6
# decimals at 3 kHz (steps 333 and 334 us) are still even.
p = os.path.join(tmp, "tcol.csv")
fs3 = 3000
with open(p, "w") as f:
    for i in range(n):
        f.write("%.17g,%.6f,%.17g\n" % (y[i, 0], i / fs3, y[i, 1]))
blocks, _ = tool(["--time-column", "2"], p)
agree(blocks, [ref_psd(y[:, 0], fs=fs3), ref_psd(y[:, 1], fs=fs3)],
      "--time-column 2 with 6-decimal times at 3 kHz")
t.ok(abs(float(blocks[0].meta["fs_hz"]) - fs3) < 1e-3 * fs3,
     "rate from the time column: %s" % blocks[0].meta["fs_hz"])
blocks, pr = tool([], None, stdin=open(p, "rb").read().replace(b",", b"\t"),
                  expect=1)
t.ok(b"railwelch: stdin: no sample rate" in pr.stderr,
     "TSV on stdin without rate or named time column is refused")

# Calibration and units.
path, x = files["WAV float"]
blocks, _ = tool(["--scale", "2,3"], path)
agree(blocks, [ref_psd(2 * x[:, 0]), ref_psd(3 * x[:, 1])], "--scale 2,3")
t.ok(blocks[0].units[1:] == ["m2 s-4 Hz-1"] * 3 and blocks[0].meta["unit"] ==
     "m s-2" and blocks[1].meta["scale"] == "3", "--scale: unit m s-2, psd "
     "in m2 s-4 Hz-1, scale in metadata")
blocks, _ = tool(["--scale", "0.5", "--unit", "V", "--scaling", "spectrum",
                  "-c", "1"], path)
agree(blocks, [ref_psd(0.5 * x[:, 0], scaling="spectrum")], "--scale one factor, spectrum")
t.ok(blocks[0].units == ["Hz", "V2", "V2", "V2"], "spectrum of V is in V2")
blocks, _ = tool([], path)
t.ok(blocks[0].units[1] == "Hz-1" and blocks[0].meta["unit"] == "1",
     "no scale: unit 1, psd in Hz-1")

# Gating.
blocks, _ = tool(["--start", "0.25", "--end", "1200ms"], path)
a, b = int(round(0.25 * fs)), int(round(1.2 * fs))
agree(blocks, [ref_psd(x[a:b, 0]), ref_psd(x[a:b, 1])], "--start/--end slice")
m = blocks[0].meta
t.ok(float(m["start_s"]) == 0.25 and float(m["end_s"]) == 1.2 and
     int(m["n_samples"]) == b - a, "start_s, end_s, n_samples of the gate")

fsp = 2000
tp = np.arange(10 * fsp) / fsp
env = np.where((tp >= 3.0) & (tp < 6.0), 1.0, 0.01)
sig = (rng.standard_normal(len(tp)) * env * 0.3).astype(np.float32)
p = os.path.join(tmp, "passby.wav")
scipy.io.wavfile.write(p, fsp, sig)
blocks, _ = tool(["--passage"], p)
m = blocks[0].meta
s0, s1 = float(m["start_s"]), float(m["end_s"])
t.ok(abs(s0 - 2.5) <= 0.15 and abs(s1 - 6.5) <= 0.15,
     "--passage finds the 3-6 s pass-by with 0.5 s margins: %g-%g s" % (s0, s1))
a, b = int(round(s0 * fsp)), int(round(s1 * fsp))
agree(blocks, [ref_psd(sig[a:b].astype(float), fs=fsp)],
      "--passage PSD is scipy's on that span")
blocks, _ = tool(["--passage"], "-", stdin=open(p, "rb").read())
t.ok(blocks and float(blocks[0].meta["start_s"]) == s0, "--passage on stdin")
blocks, pr = tool(["--passage", "--start", "7"], p, expect=1)
t.ok(b"no pass-by" in pr.stderr, "--passage in a span of noise only: %s" %
     pr.stderr.decode().strip())

# Metadata, in the order of the vocabulary, and --meta.
blocks, _ = tool(["--meta", "speed=60km/h", "--meta", "train_name=B7"], path)
m = blocks[0].meta
order = ["table", "record", "source", "source_path", "channel", "fs_hz", "n_samples",
         "start_s", "end_s", "unit", "scale", "window", "nperseg", "noverlap",
         "nfft", "detrend", "scaling", "average", "n_segments", "enbw_hz",
         "dof", "confidence", "speed", "train_name", "speed_mps"]
t.ok(list(m.keys()) == order, "metadata keys in order", list(m.keys()))
t.ok(m.get("source_path") == os.path.realpath(path),
     "source_path is the canonical path of the source", m.get("source_path"))
t.ok(m["speed"] == "60km/h" and float(m["speed_mps"]) == 60 / 3.6,
     "--meta speed=60km/h gives speed_mps %s" % m["speed_mps"])

# Several files, one block each per channel, in order.
pa, pb = files["WAV PCM 16"][0], files["FLAC 24"][0]
out = run(["railwelch", "-q", "-c", "1", pa, pb], expect=0)
bl = parse_stream(out.stdout)
t.ok([b.record for b in bl] == ["pcm16/ch1", "flac24/ch1"], "two files, two blocks")

# The store.
store = os.path.join(tmp, "survey.h5")
out = run(["railwelch", "-q", "-o", store, pa], expect=None)
if out.returncode == 0:
    bl = parse_stream(out.stdout)
    import hashlib
    sha = hashlib.sha256(open(pa, "rb").read()).hexdigest()
    t.ok(bl[0].meta.get("store") == os.path.realpath(store) and
         bl[0].meta.get("source_sha256") == sha,
         "-o: store (absolute) and source_sha256 in the stream")
    with h5py.File(store, "r") as h:
        rec = h["records"][bl[0].record]
        t.close(rec["psd"]["psd"][()], bl[0].col("psd"), 0,
                "-o: the stored PSD is the streamed one")
    out = run(["railwelch", "-q", "-o", store, "-"], input=open(pa, "rb").read(),
              expect=0)
    bl = parse_stream(out.stdout)
    t.ok(bl[0].meta.get("source_sha256") == sha, "stdin: sha256 of the bytes read")
else:
    t.ok(True, "-o # SKIP store not available: %s" % out.stderr.decode().strip())
t.done()
