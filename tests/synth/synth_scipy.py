"""railsynth against independent references: numpy FFT, scipy.signal.welch,
scipy.io.wavfile, numpy.loadtxt, and the model library for --model."""

import os
import subprocess
import sys
import tempfile
import warnings

import numpy as np
import scipy.io.wavfile as wavfile
import scipy.signal as sig

from railtest import BUILD, SRC, Tap, parse_stream, run

warnings.simplefilter("ignore", wavfile.WavFileWarning)
tap = Tap()
tmp = tempfile.mkdtemp(prefix="synth-")


def path(name):
    return os.path.join(tmp, name)


def synth(name, *args, expect=0):
    p = run(["railsynth"] + list(args) + [path(name)], expect=expect)
    return p


def wav(name, full_scale):
    fs, x = wavfile.read(path(name))
    if x.dtype == np.int16:
        x = x / 32768.0
    elif x.dtype == np.int32:
        x = x / 2147483648.0
    return fs, x * full_scale


# Tone: frequency and amplitude from a numpy FFT (an exact bin: 10 s, 0.1 Hz).
synth("tone.wav", "--tone", "437.3:3.5:0.7", "--full-scale", "5", "-d", "10s",
      "-E", "pcm24")
fs, x = wav("tone.wav", 5)
tap.ok(fs == 10000 and len(x) == 100000, "default rate 10 kHz, 10 s",
       "%s %s" % (fs, len(x)))
X = np.fft.rfft(x)
f = np.fft.rfftfreq(len(x), 1 / fs)
k = int(np.argmax(np.abs(X)))
tap.close(f[k], 437.3, 1e-9, "tone frequency (FFT peak bin)")
tap.close(2 * np.abs(X[k]) / len(x), 3.5, 1e-5, "tone amplitude (FFT)")
tap.close(np.angle(X[k]) + np.pi / 2, 0.7, 1e-4, "tone phase: sin(2 pi f t + phase)")

# Rate and duration with units.
synth("rate.csv", "--tone", "1kHz:1", "--rate", "48kHz", "-d", "50ms")
d = np.loadtxt(path("rate.csv"), delimiter=",", skiprows=1)
with open(path("rate.csv")) as fh:
    head = fh.readline().strip()
tap.ok(head == "t,accel", "CSV header t,accel", head)
tap.ok(d.shape == (2400, 2), "CSV rows: 48 kHz x 50 ms", d.shape)
tap.close(np.diff(d[:, 0]), np.full(2399, 1 / 48000), 1e-9, "CSV time column step 1/fs")
tap.close(d[:, 1], np.sin(2 * np.pi * 1000 * d[:, 0]), 0, "CSV values exact sin",
          atol=1e-12)

# White noise: rms and flat spectrum; pink and brown: log-log slopes.
for colour, slope in (("white", 0.0), ("pink", -1.0), ("brown", -2.0)):
    synth(colour + ".wav", "--noise", "0.8", "--colour", colour, "-d", "30s",
          "-E", "float")
    fs, x = wavfile.read(path(colour + ".wav"))
    x = x.astype(float)
    # Tolerance from the statistics of a Gaussian process of this PSD: the
    # mean square over T has variance (1/T) int S^2 df, so its relative
    # standard deviation is sqrt(int S^2 df / T) / int S df (large for brown
    # noise, whose power sits in the lowest bins); 4 sigma, halved for rms.
    ff = np.linspace(0.01, fs / 2, 500000)
    S = 1 / np.maximum(ff, 1) ** (-slope)
    rel = np.sqrt(np.trapz(S ** 2, ff) / 30) / np.trapz(S, ff)
    tap.close(np.sqrt(np.mean(x ** 2)), 0.8, max(4 * rel / 2, 0.005),
              "%s noise rms (tolerance %.3f)" % (colour, max(2 * rel, 0.005)))
    fw, p = sig.welch(x, fs, nperseg=4096)
    sel = (fw >= 20) & (fw <= 4000)
    a = np.polyfit(np.log10(fw[sel]), np.log10(p[sel]), 1)[0]
    tap.ok(abs(a - slope) < 0.05, "%s noise PSD slope %.1f per decade" %
           (colour, slope), "fitted %.4f" % a)
# The colour can also follow the rms.
synth("pink2.wav", "--noise", "0.8:pink", "-d", "30s", "-E", "float")
tap.ok(open(path("pink2.wav"), "rb").read() != open(path("white.wav"), "rb").read()
       and open(path("pink2.wav"), "rb").read()[:44] == open(path("pink.wav"), "rb").read()[:44],
       "--noise RMS:COLOUR")

# Resonance: peak frequency, Q from the half-power width, and rms.
synth("res.wav", "--resonance", "640:16:2", "-d", "60s", "-E", "float")
fs, x = wavfile.read(path("res.wav"))
x = x.astype(float)
tap.close(np.sqrt(np.mean(x ** 2)), 2.0, 0.05, "resonance rms = GAIN")
fw, p = sig.welch(x, fs, nperseg=16384)
ps = np.convolve(p, np.ones(9) / 9, mode="same")   # tame the Welch scatter
k = int(np.argmax(ps))
tap.close(fw[k], 640, 0.01, "resonance peak frequency")
half = ps >= ps[k] / 2
lo = k
while half[lo - 1]:
    lo -= 1
hi = k
while half[hi + 1]:
    hi += 1
bw = fw[hi] - fw[lo] + (fw[1] - fw[0])
tap.close(640 / bw, 16, 0.12, "resonance Q from the half-power width")
# Peak PSD against the closed form 4 rms^2 / (fs (1 - beta)).
t = np.tan(np.pi * 40 / fs)
beta = (1 - t) / (1 + t)
tap.close(np.mean(p[k - 3:k + 4]), 4 * 4 / (fs * (1 - beta)), 0.1,
          "resonance peak PSD level")

# Determinism: same seed, same bytes; other seed, other bytes.
args = ["--noise", "0.3", "--resonance", "500:10:1", "--tone", "50:0.2",
        "--full-scale", "10", "-d", "3s"]
synth("s1.wav", *args, "--seed", "11")
synth("s2.wav", *args, "--seed", "11")
synth("s3.wav", *args, "--seed", "12")
b1, b2, b3 = (open(path(n), "rb").read() for n in ("s1.wav", "s2.wav", "s3.wav"))
tap.ok(b1 == b2, "same seed, identical bytes")
tap.ok(b1 != b3, "another seed, other bytes")

# PCM full scale: a tone of half full scale reads back as 0.5.
synth("fs16.wav", "--tone", "100:20", "--full-scale", "40", "-d", "1s")
fs, x = wavfile.read(path("fs16.wav"))
tap.ok(x.dtype == np.int16, "16-bit PCM by default")
tap.close(np.max(np.abs(x)) / 32767.0, 0.5, 2e-4, "PCM16 peak = amplitude / full scale")
synth("fs24.wav", "--tone", "100:20", "--full-scale", "40", "-d", "1s",
      "-E", "pcm24")
fs, x = wavfile.read(path("fs24.wav"))
tap.close(np.max(np.abs(x)) / 2.0 ** 31, 0.5, 1e-5, "PCM24 peak = amplitude / full scale")
synth("flac.flac", "--tone", "100:20", "--full-scale", "40", "-d", "1s")
tap.ok(open(path("flac.flac"), "rb").read(4) == b"fLaC", "FLAC signature")

# Clipping: refused without --clip (exit 1, no file), limited with it.
p = synth("clip.wav", "--tone", "100:30", "--full-scale", "20", "-d", "1s",
          expect=1)
err = p.stderr.decode()
tap.ok(err.startswith("railsynth: ") and "full scale" in err
       and not os.path.exists(path("clip.wav")),
       "clipping refused with a message, no file left", err)
synth("clip.wav", "--tone", "100:30", "--full-scale", "20", "--clip", "20",
      "-d", "1s")
fs, x = wavfile.read(path("clip.wav"))
tap.ok(np.max(x) == 32767 and np.sum(x == 32767) > 1000,
       "--clip LEVEL limits at full scale", "%d %d" % (np.max(x), np.sum(x == 32767)))

# Pass-by envelope: zero before T0, full level inside.
synth("pass.wav", "--tone", "300:1", "--hum", "0.1", "--passage", "2:8",
      "--ramp", "1", "-d", "10s", "-E", "float")
fs, x = wavfile.read(path("pass.wav"))
x = x.astype(float)
tap.ok(np.max(np.abs(x[:19000])) < 0.2, "passage: only hum before T0")
tap.close(np.max(np.abs(x[40000:60000])), 1.0 + 0.1 * 1.45, 0.1,
          "passage: tone at full level in the middle")

# DC offset and hum.
synth("dc.wav", "--dc", "-0.25", "--hum", "0.5", "-d", "2s", "-E", "float")
fs, x = wavfile.read(path("dc.wav"))
x = x.astype(float)
tap.close(np.mean(x), -0.25, 1e-4, "DC offset")
X = np.abs(np.fft.rfft(x - x.mean())) * 2 / len(x)
f = np.fft.rfftfreq(len(x), 1 / fs)
tap.close([X[np.argmin(abs(f - 50 * k))] for k in range(1, 6)],
          [0.5 / k for k in range(1, 6)], 1e-6, "hum harmonics 50 Hz x k, amplitude AMP/k")

# --psd FILE: a tabulated PSD is reproduced by Welch.
ftab = np.linspace(0, 5000, 501)
ptab = 1e-3 * (1 + 9 * np.exp(-((ftab - 800) / 150) ** 2))
with open(path("table.txt"), "w") as fh:
    fh.write("# rail-stream 1\n# table: psd\n# record: t/ch1\n"
             "# columns: freq_hz\tpsd\n# units: Hz\tm2 s-4 Hz-1\n")
    for a, b in zip(ftab, ptab):
        fh.write("%.17g\t%.17g\n" % (a, b))
synth("psd.wav", "--psd", path("table.txt"), "-d", "30s", "-E", "float")
fs, x = wavfile.read(path("psd.wav"))
fw, p = sig.welch(x.astype(float), fs, nperseg=2048)
sel = (fw > 50) & (fw < 4900)
ratio = p[sel] / np.interp(fw[sel], ftab, ptab)
tap.ok(abs(np.mean(ratio) - 1) < 0.02 and np.max(np.abs(ratio - 1)) < 0.5,
       "--psd: Welch PSD / table (mean within 2 %, every bin within 50 %)",
       "mean %.4f, max dev %.3f" % (np.mean(ratio), np.max(np.abs(ratio - 1))))

# --model: Welch of the output against the library's rail acceleration PSD,
# in 50 Hz bands (about 100 Welch bins of 320 segments: 3 % scatter).
speed = 60 / 3.6
p = run(["railsynth", "--model", "--speed", "60km/h", "-d", "60s", "-E", "float",
         path("model.wav")])
if p.returncode != 0:
    tap.ok(False, "--model runs", p.stderr.decode())
else:
    fs, x = wavfile.read(path("model.wav"))
    fw, pw = sig.welch(x.astype(float), fs, nperseg=4096)
    fine = np.arange(50.0, 4000.0, 0.5)
    out = subprocess.run([os.path.join(BUILD, "tests", "synth", "model_psd"),
                          repr(speed)] + ["%.17g" % v for v in fine],
                         stdout=subprocess.PIPE, check=True,
                         env=dict(os.environ, RAILTOOLS_DATA=os.path.join(SRC, "data"))
                         ).stdout.decode()
    ref = np.array([[float(v) for v in l.split()] for l in out.splitlines()])
    edges = np.arange(100, 4000, 50)
    worst = 0
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = np.mean(pw[(fw >= lo) & (fw < hi)])
        r = np.mean(ref[(ref[:, 0] >= lo) & (ref[:, 0] < hi), 1])
        worst = max(worst, abs(m / r - 1))
    tap.ok(worst < 0.12, "--model: Welch PSD / model PSD in 50 Hz bands, 100-4000 Hz",
           "worst band deviation %.3f" % worst)
    tap.close(np.mean(x.astype(float) ** 2),
              np.trapz(ref[:, 1], ref[:, 0]), 0.1,
              "--model: mean square = integral of the model PSD (50-4000 Hz dominate)")

tap.done()
