"""railfit's pairing, as an acceptance tester found it: a peak the
pinned-pinned resonance explains is not paired with an interference, -b is
railmatch's band (no peak outside it paired), too few paired peaks are
refused rather than fitted, and the messages name the input."""

import os
import tempfile

import numpy as np

from fitmodel import maxima
from railtest import Tap, parse_stream, run

t = Tap()
DF = 10000 / 2048
S = 45e6


def predict(V, band="400:1100"):
    """The interference peaks railfit fits (fitmodel.py) and the
    pinned-pinned predictions."""
    b = parse_stream(run(["railmodel", "predict", "--speed", repr(V) + "m/s",
                          "--band", band, "--set", "s=%r" % S],
                         expect=0).stdout)[0]
    a = b.array()
    k = a[:, b.columns.index("kind")]
    f = a[:, b.columns.index("freq_hz")]
    return maxima(V, ["s=%r" % S], band), f[k == 3]


def peaks(record, V, freqs, band=("400", "1100")):
    s = "# rail-stream 1\n# table: peaks\n# record: %s\n" % record
    s += "# speed_mps: %r\n# band_lo_hz: %s\n# band_hi_hz: %s\n# df_hz: %r\n" % (
        V, band[0], band[1], DF)
    s += "# columns: freq_hz\n# units: Hz\n"
    return s + "".join("%r\n" % float(f) for f in freqs)


def fit(args, stream):
    res = run(["railfit", "--no-store", "--fit", "s"] + args, input=stream)
    b = parse_stream(res.stdout)[0] if res.returncode == 0 else None
    if b is None:
        return res, None, None
    a = b.array()
    return res, b, a[:, b.columns.index("freq_hz")]


rng = np.random.default_rng(11)
speeds = [12.0, 15.0, 18.0, 21.0, 24.0]

# --- 1. The pinned-pinned peak -----------------------------------------------
# A peak a quarter of the way from the pinned-pinned mode to the nearest
# interference: within the tolerance (3 %) of both, nearer the former.
stream, ppk = "", []
for i, V in enumerate(speeds):
    fi, fpp = predict(V)
    near = fi[np.argmin(np.abs(fi - fpp[0]))]
    x = fpp[0] + 0.25 * (near - fpp[0])
    ppk.append((x, abs(near - x) < 0.03 * x))
    stream += peaks("pp%d/ch1" % i, V, np.append(fi + rng.normal(0, 0.3, len(fi)), x))
t.ok(all(ok for _, ok in ppk),
     "set-up: each pinned-pinned peak lies within 3 %% of an interference "
     "prediction (%s)" % ", ".join("%.1f" % x for x, _ in ppk))
res, b, f = fit([], stream)
t.ok(b is not None and not any(np.isclose(f, x, rtol=0, atol=1e-6).any()
                               for x, _ in ppk),
     "no peak the pinned-pinned mode explains better is paired",
     res.stderr.decode())
if b is not None:
    lo, hi = float(b.meta["fit_s_lo"]), float(b.meta["fit_s_hi"])
    t.ok(lo <= S <= hi and int(b.meta["n_outliers"]) == 0,
         "fit_s interval [%.4g, %.4g] holds the truth %.4g" % (lo, hi, S))
else:
    t.ok(False, "fit_s interval holds the truth")

# --- 1b. ... also where the half vehicle lacks the spacing --------------------
# An acceptance tester's campaign: at 12 m/s a peak at 1065.5 Hz, 4.6 Hz
# below the pinned-pinned mode (1070.1 Hz) and 6.6 Hz above the 3.55 m
# root (1058.9 Hz), which railmatch explains as pinned-pinned.  The half
# vehicle has no 3.55 m spacing (the gap between cars), so that prediction
# stays its root; a maximum of another series within 2 % of it had been
# taken for it (1064.99 Hz) and the peak paired.
txt = ("# rail-stream 1\n# table: peaks\n# record: r1/ch1\n# speed_mps: 12\n"
       "# band_lo_hz: 400\n# band_hi_hz: 1200\n# columns: freq_hz\n"
       "# units: Hz\n655\n962\n1065.5\n")
res = run(["railfit", "--no-store", "--fit", "s"], input=txt)
b = parse_stream(res.stdout)[0] if res.returncode == 0 else None
fr = b.array()[:, b.columns.index("freq_hz")] if b is not None else []
t.ok(b is not None and 1065.5 not in list(fr) and len(fr) == 2,
     "a peak nearer pinned-pinned than the 3.55 m root is not paired "
     "(paired: %s)" % list(fr), res.stderr.decode())

# --- 2. -b is railmatch's band -----------------------------------------------
stream = "".join(peaks("b%d/ch1" % i, V, predict(V)[0] + rng.normal(0, 0.3, 1))
                 for i, V in enumerate(speeds))
res, b, f = fit(["-b", "400:900"], stream)
t.ok(b is not None and len(f) > 0 and f.max() <= 900 and f.min() >= 400,
     "-b 400:900: every paired peak lies in 400 to 900 Hz (highest %s)" %
     (f.max() if f is not None and len(f) else "?"), res.stderr.decode())
res, b, f = fit(["-b", "500:700"], stream)
t.ok(b is not None and len(f) > 0 and np.all((f >= 500) & (f <= 700)),
     "-b 500:700: every paired peak lies in 500 to 700 Hz", res.stderr.decode())

# --- 3. Too few paired peaks -------------------------------------------------
fi, _ = predict(20.0)
one = peaks("one/ch1", 20.0, [fi[2] + 1.0])
res = run(["railfit", "--no-store", "--fit", "s"], input=one)
t.ok(res.returncode == 1 and res.stdout == b"" and
     res.stderr.decode().startswith("railfit: -: 1 peak paired") and
     "needs at least 2" in res.stderr.decode(),
     "one paired peak, one parameter: refused, exit 1", res.stderr.decode())
res = run(["railfit", "--no-store", "--fit", "s,EI"],
          input=one + peaks("two/ch1", 24.0, [predict(24.0)[0][2]]))
t.ok(res.returncode == 1 and res.stdout == b"" and
     "needs at least 3" in res.stderr.decode(),
     "two paired peaks, two parameters: refused, exit 1", res.stderr.decode())

# --- 4. The messages name the input ------------------------------------------
empty = peaks("e/ch1", 20.0, [])
res = run(["railfit", "--no-store", "--fit", "s"], input=empty)
t.ok(res.returncode == 1 and
     res.stderr.decode() == "railfit: -: no peaks to fit\n",
     "stdin: 'railfit: -: no peaks to fit'", res.stderr.decode())
with tempfile.TemporaryDirectory() as d:
    p = os.path.join(d, "e.peaks")
    with open(p, "w") as fh:
        fh.write(empty)
    res = run(["railfit", "--no-store", "--fit", "s", p])
    t.ok(res.returncode == 1 and
         res.stderr.decode() == "railfit: %s: no peaks to fit\n" % p,
         "a file: 'railfit: FILE: no peaks to fit'", res.stderr.decode())

t.done()
