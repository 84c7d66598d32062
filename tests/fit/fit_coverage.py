"""railfit by coverage, not by one case: campaigns synthesised from a track
the fit does not start from (pads softer and stiffer than Table 1), the
true peak frequencies at each record's speed (the maxima of the rail PSD
near railmodel predict's interference frequencies, from numpy's model:
fitmodel.py), Gaussian scatter of a known size (given to railfit as freq_sd_hz in half
of the campaigns, left to df/sqrt(12) and the residual scatter in the
other half), peaks missing at random and outliers.  Over many seeds the
true value must lie in the 95 % interval in about 95 % of the fits; a
parameter the peaks cannot determine is reported as such."""

import math

import numpy as np

from fitmodel import maxima
from railtest import Tap, parse_stream, run

t = Tap()
SPEEDS = np.linspace(10, 30, 9)
DF = 10000 / 2048


def truth(sets):
    """The true peak frequencies at each speed."""
    return {V: maxima(V, sets) for V in SPEEDS}


def campaign(rng, tru, nrec, give_sd):
    text = []
    for r in range(nrec):
        V = float(rng.choice(SPEEDS))
        sd = float(rng.choice([0.3, 0.8]))
        f = tru[V] + rng.normal(0, sd, tru[V].size)
        f = f[rng.random(f.size) > 0.15]                 # some not seen
        extra = rng.uniform(400, 1000, rng.poisson(0.4))  # outliers
        f = np.sort(np.r_[f, extra])
        cols = "freq_hz\tfreq_sd_hz" if give_sd else "freq_hz"
        s = ("# rail-stream 1\n# table: peaks\n# record: c%d/ch1\n"
             "# speed_mps: %r\n# band_lo_hz: 400\n# band_hi_hz: 1000\n"
             "# df_hz: %r\n# columns: %s\n# units: %s\n" %
             (r, V, DF, cols, "Hz\tHz" if give_sd else "Hz"))
        s += "".join(("%r\t%r\n" % (x, sd)) if give_sd else ("%r\n" % x)
                     for x in f)
        text.append(s)
    return "".join(text)


def fit(text, names, extra=()):
    res = run(["railfit", "--fit", names] + list(extra), input=text)
    if res.returncode != 0:
        return None, res.stderr.decode()
    return parse_stream(res.stdout)[0], ""


rng = np.random.default_rng(15)
NSEEDS = 200
for label, s_true in (("softer pads", 40e6), ("stiffer pads", 100e6)):
    tru = truth(["s=%r" % s_true])
    inside = [0, 0]
    n = 0
    widths, bad = [], []
    for seed in range(NSEEDS):
        b, err = fit(campaign(rng, tru, 12, give_sd=seed % 2 == 0), "s")
        if b is None:
            bad.append(err)
            continue
        lo, hi = float(b.meta["fit_s_lo"]), float(b.meta["fit_s_hi"])
        n += 1
        inside[seed % 2] += lo <= s_true <= hi
        widths.append(hi / lo)
    frac = sum(inside) / max(n, 1)
    t.ok(n == NSEEDS and 0.88 <= frac <= 0.985,
         "%s (s = %.0f MN/m2, start 66.7): true s inside the 95 %% interval "
         "in %d of %d fits (%.1f %%; %d of %d with freq_sd_hz), median "
         "interval x%.4f" %
         (label, s_true / 1e6, sum(inside), n, 100 * frac, inside[0],
          NSEEDS // 2, float(np.median(widths)) if widths else float("nan")),
         "\n".join(bad[:3]))

# --- Two parameters at once: s and kc, both off the start ------------------
tru = truth(["s=50e6", "kc=1.7e9"])
hits = {"s": 0, "kc": 0}
n = 0
corr = []
for seed in range(40):
    b, err = fit(campaign(rng, tru, 15, give_sd=True), "s,kc")
    if b is None:
        continue
    n += 1
    for name, v in (("s", 50e6), ("kc", 1.7e9)):
        hits[name] += float(b.meta["fit_%s_lo" % name]) <= v <= float(
            b.meta["fit_%s_hi" % name])
    corr.append(float(b.meta["corr_s_kc"]))
t.ok(n == 40 and all(0.85 <= h / n <= 1.0 for h in hits.values()) and
     all(-1 < c < 1 for c in corr),
     "s and kc together: inside in %d and %d of %d fits; correlation %.2f" %
     (hits["s"], hits["kc"], n, float(np.median(corr)) if corr else float("nan")))

# --- A parameter the peaks cannot determine --------------------------------
tru = truth(["s=40e6"])
b, err = fit(campaign(rng, tru, 12, give_sd=True), "s,mb")
t.ok(b is not None and b.meta["fit_mb_status"] == "undetermined" and
     float(b.meta["fit_mb_lo"]) == 0 and b.meta["fit_mb_hi"] == "inf" and
     float(b.meta["fit_mb"]) == float(b.meta["fit_mb_start"]) and
     b.meta["fit_s_status"] == "determined" and
     float(b.meta["fit_s_lo"]) <= 40e6 <= float(b.meta["fit_s_hi"]),
     "the car body mass (it hardly moves the maxima): undetermined, 0 to inf, s still "
     "fitted", err)
# eta_s moves the interference frequencies very little: a wide interval.
# (Peaks of the track held, Table 1: peaks of another s, with s held at
# Table 1's, are peaks the model does not fit for any eta_s.)
b, err = fit(campaign(rng, truth([]), 4, give_sd=True), "eta_s")
t.ok(b is not None and b.meta["fit_eta_s_status"] in ("weak", "undetermined")
     and float(b.meta["fit_eta_s_hi"]) / max(float(b.meta["fit_eta_s_lo"]),
                                             1e-300) > 4,
     "the pad loss factor from 4 records: reported weak (interval x%s)" %
     ("%.3g" % (float(b.meta["fit_eta_s_hi"]) / max(float(b.meta["fit_eta_s_lo"]), 1e-300))
      if b is not None else "?"), err)

# --- Outliers do not drag it -------------------------------------------------
tru = truth(["s=40e6"])
text = campaign(rng, tru, 12, give_sd=True)
b0, _ = fit(text, "s")
# The same campaign with a wild peak 8 Hz above 15 of its peaks (within
# the 2-bin reach of a prediction, so paired; 10 to 27 sd off): rejected.
lines = text.split("\n")
out, k = [], 0
for line in lines:
    out.append(line)
    if line and not line.startswith("#") and k < 15:
        f, sd = map(float, line.split("\t"))
        out.append("%r\t%r" % (f + 8.0, sd))
        k += 1
b1, err = fit("\n".join(out), "s")
t.ok(b0 is not None and b1 is not None and
     abs(math.log(float(b1.meta["fit_s"]) / float(b0.meta["fit_s"]))) <
     0.5 * math.log(float(b0.meta["fit_s_hi"]) / float(b0.meta["fit_s_lo"])) and
     int(b1.meta["n_outliers"]) >= 10,
     "15 peaks 8 Hz off: rejected as outliers (%s), s moves less than half "
     "its interval" % (b1.meta.get("n_outliers") if b1 else "?"), err)

t.done()
