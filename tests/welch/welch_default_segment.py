"""railwelch's default segment follows the sample rate (issue 23.4).  With
2048 samples at 51.2 kHz the bins are 25 Hz wide and a 740 Hz resonance a
few hertz wide drops from about 10 dB of prominence to 3 dB, silently.
The default is now the power of two nearest fs / 5 Hz, at least 2048:
2048 from 7.2 to 14.5 kHz (10 kHz as before, SPEC's default), 4096 at
16 and 25.6 kHz, 8192 at 44.1 to 51.2 kHz.  Each PSD is compared with
scipy.signal.welch at the segment expected here; a given --nperseg is
scipy's as before, and bins wider than 10 Hz are warned about."""
import os
import tempfile

import numpy as np
import scipy.io.wavfile
from scipy import signal

from railtest import Tap, parse_stream, run

t = Tap()
os.chdir(tempfile.mkdtemp(prefix="welch-segment-"))
rng = np.random.default_rng(23)


def resonance(fs, seconds, f0=740.0, q=150.0, noise=0.3):
    """White noise through a two-pole resonator at f0 (bandwidth f0/q,
    unit variance), plus white noise: a rail resonance as an
    accelerometer sees it."""
    n = int(seconds * fs)
    r = np.exp(-np.pi * f0 / q / fs)
    a = [1, -2 * r * np.cos(2 * np.pi * f0 / fs), r * r]
    x = signal.lfilter([1 - r], a, rng.standard_normal(n))
    x /= x.std()
    return (x + noise * rng.standard_normal(n)).astype(np.float32)


def welch(args):
    p = run(["railwelch"] + args, timeout=120)
    return p.returncode, parse_stream(p.stdout), p.stderr.decode()


expected = {8000: 2048, 10000: 2048, 12000: 2048, 16000: 4096,
            25600: 4096, 44100: 8192, 48000: 8192, 51200: 8192}
for fs, nper in expected.items():
    x = resonance(fs, 4)
    scipy.io.wavfile.write("r%d.wav" % fs, fs, x)
    st, b, err = welch(["r%d.wav" % fs])
    if not t.ok(st == 0 and len(b) == 1 and err == "" and
                b[0].meta["nperseg"] == str(nper) and
                b[0].meta["noverlap"] == str(nper // 2) and
                b[0].meta["nfft"] == str(nper),
                "%g Hz: default nperseg %d (bins %.2f Hz), no warning" %
                (fs, nper, fs / nper), (st, err, b[0].meta if b else None)):
        continue
    f, p = signal.welch(x.astype(np.float64), fs=fs, nperseg=nper)
    t.close(b[0].col("freq_hz"), f, 1e-12, "%g Hz: scipy's frequencies" % fs)
    t.close(b[0].col("psd"), p, 1e-9, "%g Hz: scipy's PSD at nperseg %d" %
            (fs, nper), atol=1e-12 * p.max())


def prominence_near(blocks, f0):
    """The prominence railpeaks gives the peak nearest f0 (nan if none
    within 15 Hz)."""
    for b in blocks:
        if b.table == "peaks" and len(b.rows):
            k = np.argmin(abs(b.col("freq_hz") - f0))
            if abs(b.col("freq_hz")[k] - f0) < 15:
                return b.col("prominence_db")[k]
    return np.nan


# The motivating case: a 740 Hz resonance at 51.2 kHz keeps its
# prominence by default, and 2048 is warned about (scipy's PSD as before).
# A weak one, about 10 dB above the floor in 6.25 Hz bins.
x = resonance(51200, 8, noise=14.0)
scipy.io.wavfile.write("wide.wav", 51200, x)
p = run(["railwelch", "wide.wav"])
by_default = prominence_near(parse_stream(run(["railpeaks"], input=p.stdout)
                                          .stdout), 740)
st, b, err = welch(["--nperseg", "2048", "wide.wav"])
t.ok(st == 0 and len(b) == 1 and err ==
     "railwelch: wide.wav: bins of 25 Hz (nperseg 2048 at 51200 Hz): a "
     "resonance a few bins wide loses its prominence; --nperseg 8192 gives "
     "about 5 Hz\n", "--nperseg 2048 at 51.2 kHz: warned, once", err)
f, pw = signal.welch(x.astype(np.float64), fs=51200, nperseg=2048)
if len(b) == 1:
    t.close(b[0].col("psd"), pw, 1e-9, "--nperseg 2048 at 51.2 kHz: "
            "scipy's PSD at 2048", atol=1e-12 * pw.max())
p = run(["railwelch", "-q", "--nperseg", "2048", "wide.wav"])
at_2048 = prominence_near(parse_stream(run(["railpeaks"], input=p.stdout)
                                       .stdout), 740)
t.ok(by_default > 8 and not (at_2048 > by_default - 3),
     "740 Hz at 51.2 kHz: %.1f dB of prominence by default, %.1f dB at "
     "2048" % (by_default, at_2048), (by_default, at_2048))
st, b, err = welch(["-q", "--nperseg", "2048", "wide.wav"])
t.ok(st == 0 and err == "", "-q: no warning of coarse bins", err)

# --noverlap and --nfft without --nperseg: against each file's segment.
st, b, err = welch(["--noverlap", "3000", "wide.wav", "r10000.wav"])
t.ok(st == 1 and len(b) == 1 and b[0].meta["source"] == "wide.wav" and
     b[0].meta["noverlap"] == "3000" and
     "railwelch: r10000.wav: --noverlap 3000 must be less than nperseg 2048 "
     "(the default at 10000 Hz)" in err,
     "--noverlap 3000: 51.2 kHz analysed, 10 kHz that file's error", err)
if len(b) == 1:
    f, pw = signal.welch(x.astype(np.float64), fs=51200, nperseg=8192,
                         noverlap=3000)
    t.close(b[0].col("psd"), pw, 1e-9, "--noverlap 3000 at 51.2 kHz: "
            "scipy's", atol=1e-12 * pw.max())
st, b, err = welch(["--nfft", "4096", "wide.wav"])
t.ok(st == 1 and b == [] and "--nfft 4096 must be at least nperseg 8192"
     in err, "--nfft shorter than the default segment: that file's error",
     err)
st, b, err = welch(["--nperseg", "1024", "--noverlap", "1024", "wide.wav"])
t.ok(st == 2 and "--noverlap 1024 must be less than --nperseg 1024" in err,
     "--noverlap with --nperseg: a usage error as before", err)
t.done()
