"""railfit predicts what railpeaks measures: the peak of a Welch PSD's
expectation (the model's PSD smoothed by the segments' spectral window),
located by the parabola through the dB values of its highest bin, when the
peaks block says so (interpolation parabolic-db, window, nperseg, fs_hz);
the maximum itself when it does not.  The reference is fitmodel.py's
numpy model, with the window's kernel by its DTFT and the convolution on
a fine grid."""

import math
import os
import tempfile

import numpy as np

from fitmodel import maxima, welch_estimate
from railtest import Tap, parse_stream, run

t = Tap()
DF = 10000 / 2048
S = 100e6
SETS = ["s=%r" % S]
speeds = [12.0, 16.0, 20.0, 24.0, 28.0]
WELCH = {"fs_hz": "10000", "window": "hann", "nperseg": "2048",
         "interpolation": "parabolic-db"}


def block(i, V, freqs, meta):
    s = "# rail-stream 1\n# table: peaks\n# record: m%d/ch1\n" % i
    s += "# speed_mps: %r\n# band_lo_hz: 400\n# band_hi_hz: 1000\n# df_hz: %r\n" % (V, DF)
    s += "".join("# %s: %s\n" % kv for kv in meta.items())
    s += "# columns: freq_hz\tfreq_sd_hz\n# units: Hz\tHz\n"
    return s + "".join("%r\t0.5\n" % float(f) for f in freqs)


def fit(text):
    res = run(["railfit", "--no-store", "--fit", "s"], input=text)
    return parse_stream(res.stdout)[0] if res.returncode == 0 else None, res


est, mx = {}, {}
for V in speeds:
    m = maxima(V, SETS)
    m = m[((m > 640) & (m < 700)) | ((m > 940) & (m < 1000))]
    mx[V] = m
    est[V] = np.array([welch_estimate(x, V, SETS) for x in m])
shift = np.concatenate([est[V] - mx[V] for V in speeds])
t.ok(np.all(shift < 0) and shift.min() < -0.3,
     "set-up: the Welch estimate lies below the maximum (%.3f to %.3f Hz)" %
     (shift.min(), shift.max()))

# Peaks where railpeaks would find them, with the metadata that says how.
text = "".join(block(i, V, est[V], WELCH) for i, V in enumerate(speeds))
b, res = fit(text)
if b is not None:
    a = b.array()
    pf = a[:, b.columns.index("pred_fit_hz")]
    f = a[:, b.columns.index("freq_hz")]
    s = float(b.meta["fit_s"])
    t.ok(int(b.meta["n_used"]) == len(shift) and
         np.max(np.abs(pf - f)) < 0.03 and abs(math.log(s / S)) < 0.003,
         "peaks at the Welch estimates: predicted to %.4f Hz, s = %.5g "
         "(true %.5g)" % (np.max(np.abs(pf - f)), s, S), res.stderr.decode())
else:
    t.ok(False, "peaks at the Welch estimates: fitted", res.stderr.decode())

# The same peaks without the metadata are taken for maxima: s low.
bare = "".join(block(i, V, est[V], {}) for i, V in enumerate(speeds))
b, res = fit(bare)
t.ok(b is not None and math.log(float(b.meta["fit_s"]) / S) < -0.01,
     "the same peaks taken for maxima (no metadata): s %.4g, low by more "
     "than 1 %%" % (float(b.meta["fit_s"]) if b else float("nan")),
     res.stderr.decode())

# Peaks at the maxima with no metadata: s exact.
text = "".join(block(i, V, mx[V], {}) for i, V in enumerate(speeds))
b, res = fit(text)
t.ok(b is not None and abs(math.log(float(b.meta["fit_s"]) / S)) < 0.003 and
     np.max(np.abs(b.col("residual_hz"))) < 0.03,
     "peaks at the maxima, no metadata: s %.5g" %
     (float(b.meta["fit_s"]) if b else float("nan")), res.stderr.decode())

# A window that is not one: a data error of that block.
bad = block(9, 20.0, est[20.0], dict(WELCH, window="frobnicate"))
res = run(["railfit", "--no-store", "--fit", "s"], input=bad + text)
t.ok(res.returncode == 1 and "record m9/ch1" in res.stderr.decode() and
     len(parse_stream(res.stdout)) == 1,
     "an unknown window: that block refused, the others fitted, exit 1",
     res.stderr.decode())

# --- Moderate outliers: peaks 2.5 and 2.9 % below a prediction --------------
# A campaign made as a user makes it (railsynth --model, railwelch,
# railpeaks), then in three of its records a peak 2.3 to 2.7 % below the
# one near 665 Hz (within the 3 % reach of that prediction, so paired at
# the start; 15 to 18 Hz off, a dozen sd): all three rejected, s moved
# by less than a third of its interval.
rng = np.random.default_rng(33)
text = ""
with tempfile.TemporaryDirectory() as tmp:
    for i, V in enumerate(speeds):
        wav = os.path.join(tmp, "r%d.wav" % i)
        run(["railsynth", "-d", "20s", "-s", str(int(rng.integers(1, 2 ** 31))),
             "-E", "float", "--model", "--set", "s=%r" % S, "--speed",
             "%rm/s" % V, "--noise", "5:pink", wav], expect=0)
        text += run(["railpeaks"], input=run(
            ["railwelch", "--meta", "speed=%rm/s" % V, wav],
            expect=0).stdout, expect=0).stdout.decode()
b0, res0 = fit(text)
blocks = text.split("# rail-stream 1\n")[1:]
out, injected = [], []
for i, blk in enumerate(blocks):
    lines = blk.rstrip("\n").split("\n")
    if i < 3:
        row = next(x for x in lines if not x.startswith("#") and
                   abs(float(x.split("\t")[0]) - 665) < 15)
        f = float(row.split("\t")[0]) * (1 - (0.023, 0.025, 0.027)[i])
        injected.append(f)
        lines.append("\t".join([repr(f)] + row.split("\t")[1:]))
    out.append("# rail-stream 1\n" + "\n".join(lines) + "\n")
b1, res1 = fit("".join(out))
ok = b0 is not None and b1 is not None
if ok:
    a = b1.array()
    f1 = a[:, b1.columns.index("freq_hz")]
    used = a[:, b1.columns.index("used")]
    rej = [bool(np.any(np.isclose(f1, x, rtol=0, atol=1e-9) & (used == 0)))
           for x in injected]
    s0, lo0, hi0 = (float(b0.meta[k]) for k in ("fit_s", "fit_s_lo", "fit_s_hi"))
    moved = abs(math.log(float(b1.meta["fit_s"]) / s0)) / math.log(hi0 / lo0)
    ok = all(rej) and moved < 1 / 3 and lo0 <= S <= hi0
t.ok(ok, "three peaks 2.3 to 2.7 %% off on a railsynth campaign: paired and "
     "rejected (%s), s moved by %s of its interval, which holds the truth" %
     (rej if b1 is not None else "?", "%.3f" % moved if ok or b1 is not None and
      b0 is not None else "?"), res0.stderr.decode() + res1.stderr.decode())
t.done()
