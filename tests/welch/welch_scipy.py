"""railwelch against scipy.signal.welch on the same samples: many parameter
sets (odd and even nperseg, overlaps, zero padding, every window, detrend,
scaling and average), scipy's own TestWelch vectors, and the confidence
interval against scipy.stats.chi2 with the EDOF of Percival & Walden."""
import os
import tempfile

import numpy as np
import scipy.io.wavfile
from scipy import signal, stats

from railtest import BUILD, Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-scipy-")
rng = np.random.default_rng(20240611)
fs = 2500.0
n = 12000
tt = np.arange(n) / fs
x = (rng.standard_normal(n) + 3 * np.sin(2 * np.pi * 437.3 * tt)
     + 0.002 * np.arange(n) + 1.5)
wav = os.path.join(tmp, "sig.wav")
scipy.io.wavfile.write(wav, int(fs), x.astype(np.float64))


def welch_tool(args, path=wav):
    p = run(["railwelch", "-q"] + args + [path], expect=0)
    return parse_stream(p.stdout)[0]


WINDOWS = ["hann", "hamming", "blackman", "blackmanharris", "nuttall",
           "flattop", "boxcar", "bartlett", "triang", "cosine", "bohman",
           "parzen", "barthann", "tukey:0.25", "tukey:0.5", "kaiser:8.6",
           "kaiser:0.5", "gaussian:40"]


def scipy_window(spec):
    if ":" in spec:
        name, v = spec.split(":")
        return (name, float(v))
    return spec


cases = []
for w in WINDOWS:
    cases.append(dict(window=w, nperseg=256))
    cases.append(dict(window=w, nperseg=301, noverlap=100, nfft=512))
for nps in [1, 2, 3, 8, 9, 100, 127, 1000, 2048]:
    for nov in sorted({0, nps // 2, max(nps - 1, 0), nps // 3}):
        cases.append(dict(nperseg=nps, noverlap=nov))
for d in ["constant", "linear", "none"]:
    for s in ["density", "spectrum"]:
        for a in ["mean", "median"]:
            for nps, nfft in [(200, None), (255, 1000), (256, 257)]:
                cases.append(dict(nperseg=nps, nfft=nfft, detrend=d,
                                  scaling=s, average=a, window="hann"))
# A few random combinations of everything.
for i in range(40):
    nps = int(rng.integers(4, 700))
    cases.append(dict(window=WINDOWS[int(rng.integers(len(WINDOWS)))],
                      nperseg=nps, noverlap=int(rng.integers(0, nps)),
                      nfft=nps + int(rng.integers(0, 300)),
                      detrend=["constant", "linear", "none"][i % 3],
                      scaling=["density", "spectrum"][i % 2],
                      average=["mean", "median"][(i // 2) % 2]))

worst = 0.0
bad = []
for c in cases:
    args = []
    for k in ["window", "nperseg", "noverlap", "nfft", "detrend", "scaling",
              "average"]:
        if c.get(k) is not None:
            args += ["--" + k, str(c[k])]
    b = welch_tool(args)
    kw = dict(fs=fs, window=scipy_window(c.get("window", "hann")),
              nperseg=c["nperseg"], noverlap=c.get("noverlap"),
              nfft=c.get("nfft"),
              detrend=False if c.get("detrend") == "none"
              else c.get("detrend", "constant"),
              scaling=c.get("scaling", "density"),
              average=c.get("average", "mean"))
    f, p = signal.welch(x, **kw)
    err = np.max(np.abs(b.col("psd") - p)) / (np.max(np.abs(p)) or 1.0)
    ferr = np.max(np.abs(b.col("freq_hz") - f)) / np.max(f) if len(f) > 1 else 0
    worst = max(worst, err)
    nseg = (n - (kw["noverlap"] if kw["noverlap"] is not None
                 else kw["nperseg"] // 2)) // (kw["nperseg"] - (
                     kw["noverlap"] if kw["noverlap"] is not None
                     else kw["nperseg"] // 2))
    if not (err <= 1e-9 and ferr <= 1e-14 and len(p) == len(b.rows)
            and int(b.meta["n_segments"]) == nseg):
        bad.append("%s: rel err %.3g, freq err %.3g, %d/%d rows, %s segs" % (
            c, err, ferr, len(b.rows), len(p), b.meta["n_segments"]))
t.ok(not bad, "%d parameter sets agree with scipy.signal.welch to 1e-9 of the "
     "largest value (worst %.2g)" % (len(cases), worst), "\n".join(bad[:10]))

# scipy/signal/tests/test_spectral.py, TestWelch: published vectors.
def vec(xs, args):
    path = os.path.join(tmp, "v.csv")
    np.savetxt(path, xs, fmt="%.17g")
    return welch_tool(["--rate", "1"] + args, path)

x16 = np.zeros(16)
x16[0] = x16[8] = 1
b = vec(x16, ["--nperseg", "8"])
t.close(b.col("psd"), [0.08333333, 0.15277778, 0.22222222, 0.22222222,
                       0.11111111], 1e-7, "TestWelch real_onesided_even",
        atol=1e-7)
t.close(b.col("freq_hz"), np.linspace(0, 0.5, 5), 1e-15, "its frequencies")
b = vec(x16, ["--nperseg", "9"])
t.close(b.col("psd"), [0.12477455, 0.23430933, 0.17072113, 0.17072113,
                       0.17072113], 1e-7, "TestWelch real_onesided_odd",
        atol=1e-7)
t.close(b.col("freq_hz"), np.arange(5.0) / 9.0, 1e-15, "its frequencies")
b = vec(x16, ["--nperseg", "8", "--scaling", "spectrum"])
t.close(b.col("psd"), [0.015625, 0.02864583, 0.04166667, 0.04166667,
                       0.02083333], 1e-7, "TestWelch real_spectrum", atol=1e-7)
b = vec(x16, ["--nperseg", "8", "--average", "median"])
t.close(b.col("psd"), [.1, .05, 0., 1.54074396e-33, 0.], 1e-7,
        "TestWelch average (median)", atol=1e-7)
x64 = np.zeros(64)
x64[::8] = 1
b = vec(x64, ["--nperseg", "16", "--noverlap", "4"])
t.close(b.col("psd"), [0, 1. / 12., 1. / 3., 1. / 5., 1. / 3., 1. / 5.,
                       1. / 3., 1. / 5., 1. / 6.], 0,
        "TestWelch nondefault_noverlap", atol=1e-12)
b = vec(np.arange(10, dtype=float) + 0.04, ["--nperseg", "10", "--detrend",
                                             "linear"])
t.close(b.col("psd"), np.zeros(6), 0, "TestWelch detrend_linear", atol=1e-15)

# Confidence interval: chi-square with the EDOF of overlapped segments.
for args, P in [([], 0.95), (["--nperseg", "512", "--noverlap", "384",
                              "--window", "blackman"], 0.9),
                (["--nperseg", "300", "--nfft", "301", "--average", "median"],
                 0.99)]:
    b = welch_tool(args + ["--confidence", str(P)])
    nps = int(b.meta["nperseg"])
    nov = int(b.meta["noverlap"])
    K = int(b.meta["n_segments"])
    w = signal.get_window(scipy_window(b.meta["window"]), nps)
    h = w / np.sqrt(np.sum(w * w))
    S = nps - nov
    rho = [np.sum(h[:nps - m * S] * h[m * S:]) if m * S < nps else 0.0
           for m in range(1, K)]
    nu = 2 * K / (1 + 2 * sum((1 - m / K) * r ** 2
                              for m, r in zip(range(1, K), rho)))
    if b.meta["average"] == "median":
        nu *= np.log(2) ** 2
    t.close(float(b.meta["dof"]), nu, 1e-12,
            "dof = Percival & Walden EDOF (%s)" % " ".join(args or ["default"]))
    psd = b.col("psd")
    nu_k = np.full(len(psd), nu)
    nu_k[0] /= 2
    if int(b.meta["nfft"]) % 2 == 0:
        nu_k[-1] /= 2
    a = 1 - P
    t.close(b.col("psd_lo"), nu_k * psd / stats.chi2.ppf(1 - a / 2, nu_k),
            1e-10, "psd_lo = nu psd / chi2.ppf(1 - a/2, nu)")
    t.close(b.col("psd_hi"), nu_k * psd / stats.chi2.ppf(a / 2, nu_k),
            1e-10, "psd_hi = nu psd / chi2.ppf(a/2, nu)")
    t.close(float(b.meta["enbw_hz"]), fs * np.sum(w * w) / np.sum(w) ** 2,
            1e-13, "enbw_hz = fs sum(w^2) / sum(w)^2")

# The chi-square quantile alone, against scipy.stats.chi2.ppf.
helper = os.path.join(BUILD, "tests", "welch", "welch_helper")
ps = [1e-10, 1e-4, 0.005, 0.025, 0.05, 0.5, 0.95, 0.975, 0.995, 0.9999]
worst = 0.0
for nu in [0.1, 0.5, 1, 1.5, 2, 3, 7.3, 20, 89.152466, 500, 4096.5, 1e5]:
    p = run([helper, "chi2", repr(nu)] + [repr(v) for v in ps], expect=0)
    q = np.array([float(v) for v in p.stdout.split()])
    ref = stats.chi2.ppf(ps, nu)
    worst = max(worst, float(np.max(np.abs(q - ref) / ref)))
t.ok(worst < 1e-10, "chi2 quantile matches scipy.stats.chi2.ppf over nu 0.1 "
     "to 1e5, p 1e-10 to 0.9999 (worst rel %.2g)" % worst)
t.done()
