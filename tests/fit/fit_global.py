"""railfit's global stage and verdict (issue 23, items 1 and 2).

1. The man page's own example, --fit s,kc, on a campaign made as a user
   makes it (railsynth --model at s = 100 MN/m2, kc = 1.5 GN/m, five
   pass-bys of 60 s at 10 to 30 m/s, railwelch, railpeaks -b 350:1000 -p 1
   so that the weak ~400 Hz peaks are in).  From the default start the fit
   paired those peaks with the 3.55 m root and gave s = 61 (54-69) MN/m2,
   kc = 1.69 (1.61-1.77) GN/m, "determined", both intervals without the
   truth.  Now the truth is inside both, from the default start and from
   one far off.
2. A softer contact, kc = 1.0 GN/m (peaks from numpy's model,
   tests/fit/fitmodel.py): either fitted near the truth, or it says it
   cannot tell (ambiguous, or exit 1: does not fit, not converged).
3. Peaks that no pad stiffness explains (numpy's model with another
   contact and wheel mass, fitted for s alone with their own sd): exit 1,
   "does not fit", no parameter "determined".
3b. One line of peaks (656 Hz, the 2.5 m n = 3 root at 70 MN/m2), fitted
   for s: another s puts another root on it, and the fit says so
   (ambiguous, both written, exit 0; the interval of one prediction has
   no bound, and the other s lies more than a factor of 2 off).
4. The sensitivity to a held parameter: sens_s_kc predicts how far s moves
   when the peaks come from a kc 5 % above the one held (numpy's model).
"""

import math
import os
import tempfile

import numpy as np

from fitmodel import maxima
from railtest import Tap, parse_stream, run

t = Tap()
DF = 10000 / 2048


def fit(text, names, extra=()):
    res = run(["railfit", "--no-store", "--fit", names] + list(extra),
              input=text)
    b = parse_stream(res.stdout)[0] if res.stdout else None
    return res, b


def inside(b, name, truth, k=1.0):
    """truth within k times the 95 % half-width (in ln) of the fit."""
    v = math.log(float(b.meta["fit_" + name]))
    lo = math.log(float(b.meta["fit_%s_lo" % name]))
    hi = math.log(float(b.meta["fit_%s_hi" % name]))
    return v - k * (v - lo) <= math.log(truth) <= v + k * (hi - v)


def describe(b, names):
    if b is None:
        return "no block"
    return ", ".join("%s = %.4g (%.4g to %.4g) %s" % (
        n, float(b.meta["fit_" + n]), float(b.meta["fit_%s_lo" % n]),
        float(b.meta["fit_%s_hi" % n]), b.meta["fit_%s_status" % n])
        for n in names) + "; verdict %s, chi2/dof %s" % (
        b.meta.get("verdict"), b.meta.get("residual_chi2_dof"))


def peaks_block(record, V, freqs, sd):
    s = ("# rail-stream 1\n# table: peaks\n# record: %s\n# speed_mps: %r\n"
         "# band_lo_hz: 350\n# band_hi_hz: 1000\n# df_hz: %r\n"
         "# columns: freq_hz\tfreq_sd_hz\n# units: Hz\tHz\n" % (record, V, DF))
    return s + "".join("%r\t%r\n" % (float(f), sd) for f in freqs)


def numpy_campaign(rng, sets, speeds, sd):
    text = ""
    for i, V in enumerate(speeds):
        f = maxima(V, sets, band="350:1000")
        text += peaks_block("n%d/ch1" % i, V, f + rng.normal(0, sd, f.size), sd)
    return text


# --- 1. The man page's example -------------------------------------------------
with tempfile.TemporaryDirectory() as d:
    text = b""
    for i, V in enumerate((10, 15, 20, 25, 30)):
        w = os.path.join(d, "r%d.wav" % i)
        run(["railsynth", "-d", "60s", "-E", "float", "--model",
             "--set", "s=100MN/m2", "--set", "kc=1.5GN/m",
             "--speed", "%dm/s" % V, "--noise", "1:pink", "-s", str(701 + i),
             w], expect=0)
        psd = run(["railwelch", "-q", "--meta", "speed=%dm/s" % V, w],
                  expect=0).stdout
        text += run(["railpeaks", "-b", "350:1000", "-p", "1"], input=psd,
                    expect=0).stdout
low = sum(1 for line in text.decode().splitlines()
          if line and not line.startswith("#") and float(line.split()[0]) < 450)
for label, extra in (("the default start", []),
                     ("a start of s = 10 MN/m2, kc = 5 GN/m",
                      ["--set", "s=10MN/m2", "--set", "kc=5GN/m"])):
    res, b = fit(text, "s,kc", extra)
    t.ok(res.returncode == 0 and b is not None and
         b.meta.get("verdict") == "fits" and inside(b, "s", 100e6) and
         inside(b, "kc", 1.5e9) and b.meta["fit_s_status"] == "determined",
         "--fit s,kc from %s (%d peaks below 450 Hz): the truth s = 100 MN/m2, "
         "kc = 1.5 GN/m inside both intervals: %s" %
         (label, low, describe(b, ("s", "kc"))), res.stderr.decode())

# --- 2. A softer contact ---------------------------------------------------------
rng = np.random.default_rng(23)
speeds = rng.uniform(10, 30, 8)
soft = numpy_campaign(rng, ["s=100e6", "kc=1.0e9"], speeds, 0.4)
res, b = fit(soft, "s,kc")
# Near the truth: within twice the 95 % half-width (one campaign misses
# its 95 % interval one time in 20 per parameter; the coverage itself is
# fit_global_coverage.py's).
right = (res.returncode == 0 and b is not None and b.meta.get("verdict") == "fits"
         and inside(b, "s", 100e6, 2) and inside(b, "kc", 1.0e9, 2))
says = ((res.returncode == 1 and
         (b is None or b.meta.get("verdict") == "does not fit" or
          b.meta["converged"] == "no")) or
        (b is not None and b.meta.get("verdict") == "ambiguous" and
         b.meta["fit_s_status"] == "ambiguous" and "ambiguous" in
         res.stderr.decode()))
t.ok(right or says,
     "kc = 1.0 GN/m (numpy's model, 8 records): %s" %
     ("fitted near the truth" if right else "says it cannot tell")
     + ": " + describe(b, ("s", "kc")), res.stderr.decode())

# --- 3. Peaks no pad stiffness explains ------------------------------------------
other = numpy_campaign(rng, ["kc=0.7e9", "mw=1500"], speeds, 0.3)
res, b = fit(other, "s")
t.ok(res.returncode == 1 and b is not None and
     b.meta.get("verdict") == "does not fit" and
     "does not fit" in res.stderr.decode() and
     b.meta["fit_s_status"] != "determined",
     "peaks of another contact and wheel, fitted for s alone: exit 1, "
     "'does not fit' (%s)" % describe(b, ("s",)), res.stderr.decode())

# --- 3b. One interference line: two pad stiffnesses place a root on it -----
line = ""
for i, V in enumerate(speeds[:4]):
    f = maxima(V, ["s=70e6"], band="640:680")
    line += peaks_block("l%d/ch1" % i, V, f + rng.normal(0, 0.3, f.size), 0.3)
res, b = fit(line, "s")
ok = (res.returncode == 0 and b is not None and
      b.meta.get("verdict") == "ambiguous" and "alt_s" in b.meta and
      b.meta["fit_s_status"] == "ambiguous" and "ambiguous" in
      res.stderr.decode())
if ok:
    alt = float(b.meta["alt_s"])
    # One prediction cannot bound its own error (railfit(1), Fit): the
    # interval is 0 to inf, and the other s more than a factor 2 off.
    ok = (not (float(b.meta["fit_s_lo"]) <= alt <= float(b.meta["fit_s_hi"]))
          or (b.meta["fit_s_hi"] == "inf" and
              abs(math.log(alt / float(b.meta["fit_s"]))) > math.log(2)))
    # railmodel predict at the other s has a root within 1 % of the line
    # (the maxima lie 0.2 to 0.5 % below the roots).
    pr = parse_stream(run(["railmodel", "predict", "--speed",
                           "%rm/s" % float(speeds[0]), "--band", "350:1000",
                           "--set", "s=%r" % alt], expect=0).stdout)[0]
    fr = pr.col("freq_hz")
    target = float(parse_stream(line)[0].col("freq_hz")[0])
    ok = ok and bool(np.any(np.abs(fr - target) < 0.01 * target))
t.ok(ok, "one line of peaks (656 Hz), fitted for s: ambiguous, exit 0, the "
     "other s (alt_s %s) outside the interval and with its own root on the "
     "line" % (b.meta.get("alt_s") if b else "?"), res.stderr.decode())

# --- 3c. Two parameters from two lines: fixed exactly, bounded by nothing ---
two = ""
for i, V in enumerate(speeds[:4]):
    f = np.r_[maxima(V, ["s=70e6"], band="640:680"),
              maxima(V, ["s=70e6"], band="940:990")]
    two += peaks_block("w%d/ch1" % i, V, f + rng.normal(0, 0.3, f.size), 0.3)
res, b = fit(two, "s,kc")
err = res.stderr.decode()
weak = [n for n in ("s", "kc")
        if b is not None and b.meta.get("fit_%s_status" % n) in
        ("weak", "undetermined")]
t.ok(b is not None and weak and
     all(("%s is %s" % (n, b.meta["fit_%s_status" % n])) in err for n in weak),
     "two lines of peaks fitted for s,kc: each weak parameter (%s) said on "
     "stderr, not only in the block" % ",".join(weak), err)

# --- 4. The sensitivity to a held parameter --------------------------------------
base = numpy_campaign(rng, ["s=60e6"], speeds, 0.3)
res0, b0 = fit(base, "s")
# 5 % (linearised, the elasticity is not that of 20 %: kc moves s more
# than in proportion; railfit(1) CAVEATS).
stiff = numpy_campaign(rng, ["s=60e6", "kc=1.575e9"], speeds, 0.3)
res1, b1 = fit(stiff, "s")
ok = b0 is not None and b1 is not None and "sens_s_kc" in b0.meta
if ok:
    e = float(b0.meta["sens_s_kc"])
    moved = math.log(float(b1.meta["fit_s"]) / 60e6)
    predicted = -e * math.log(1.05)     # kc held at 1/1.05 of the truth
    ok = ("kc" in b0.meta["assumes_s"].split(",") and
          abs(moved - predicted) < 0.3 * abs(predicted) + 0.02)
t.ok(ok, "s assumes kc: sens_s_kc %s predicts ln(s_fit/s_true) %.3f for peaks "
     "of a kc 5 %% higher; the fit moved %.3f" %
     (b0.meta.get("sens_s_kc") if b0 else "?",
      predicted if b0 is not None and "sens_s_kc" in b0.meta else float("nan"),
      moved if b0 is not None and b1 is not None and "sens_s_kc" in b0.meta
      else float("nan")),
     res0.stderr.decode() + res1.stderr.decode())
t.done()
