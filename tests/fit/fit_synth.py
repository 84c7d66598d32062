"""railfit by coverage on campaigns made as a user makes them: recordings
synthesised by railsynth --model (the model's rail acceleration as a
Gaussian random signal, with pink background noise), each record at its
own speed and with its own seed, through railwelch, railpeaks and railfit
--fit s, as in railfit(1)'s EXAMPLES.  Three true pad stiffnesses, softer
and stiffer than the start (66.7 MN/m2): 45, 100 and 150 MN/m2, NCAMP
campaigns each of 5 records of 20 s at speeds drawn from 10 to 30 m/s.

The count of campaigns whose 95 % interval holds the true s is tested
against the binomial law of a true coverage of 95 %: it must not fall
below the 1 % quantile of Binomial(N, 0.95) (108 of 120: a coverage of
88 % fails more often than not); every one of N inside, which a 95 %
coverage gives with probability 0.95^N (0.2 % for 120), fails too, as
intervals too wide.  The mean of ln(fitted/true) must lie within 3 of its
standard errors (and 0.1 %) of 0; the spread of the errors in units of
their standard errors is reported.  With the default 40 campaigns per
value (RAIL_FIT_SYNTH_CAMPAIGNS) this takes some minutes."""

import math
import os
import tempfile

import numpy as np

from railtest import Tap, parse_stream, run

t = Tap()
NCAMP = int(os.environ.get("RAIL_FIT_SYNTH_CAMPAIGNS", "40"))
TRUE = (45e6, 100e6, 150e6)


def campaign(tmp, s_true, speeds, seeds):
    text = ""
    for i, (V, seed) in enumerate(zip(speeds, seeds)):
        # One file per pass-by: one name of different recordings is
        # refused (rail-stream(5)).
        wav = os.path.join(tmp, "r%d.wav" % i)
        run(["railsynth", "-d", "20s", "-s", str(seed), "-E", "float",
             "--model", "--set", "s=%r" % s_true, "--speed", "%rm/s" % V,
             "--noise", "5:pink", wav], expect=0)
        psd = run(["railwelch", "--meta", "speed=%rm/s" % V, wav],
                  expect=0).stdout
        text += run(["railpeaks"], input=psd, expect=0).stdout.decode()
    return text


def binom_cdf(k, n, p):
    """P(X <= k) for X ~ Binomial(n, p)."""
    return sum(math.comb(n, i) * p ** i * (1 - p) ** (n - i)
               for i in range(0, k + 1))


rng = np.random.default_rng(1915)
inside, total, errs, fails = 0, 0, [], []
per = {}
with tempfile.TemporaryDirectory() as tmp:
    for s_true in TRUE:
        hits = 0
        for c in range(NCAMP):
            speeds = rng.uniform(10, 30, 5)
            seeds = rng.integers(1, 2 ** 31, 5)
            res = run(["railfit", "--no-store", "--fit", "s"],
                      input=campaign(tmp, s_true, speeds, seeds))
            total += 1
            if res.returncode != 0:
                fails.append(res.stderr.decode())
                continue
            b = parse_stream(res.stdout)[0]
            s, lo, hi = (float(b.meta[k]) for k in
                         ("fit_s", "fit_s_lo", "fit_s_hi"))
            hits += lo <= s_true <= hi
            # the error in units of the interval's standard error
            se = math.log(hi / lo) / 2 / 1.96
            errs.append((math.log(s / s_true), se))
        per[s_true] = hits
        inside += hits

N = total
# The smallest count Binomial(N, 0.95) reaches with probability >= 99 %.
k_lo = 0
while binom_cdf(k_lo, N, 0.95) < 0.01:
    k_lo += 1
e = np.array(errs)
bias = e[:, 0].mean() if len(e) else float("nan")
bias_se = e[:, 0].std(ddof=1) / math.sqrt(len(e)) if len(e) > 1 else float("nan")
t.ok(not fails and inside >= k_lo,
     "railsynth --model campaigns: the true s inside the 95 %% interval in "
     "%d of %d (%.1f %%; %s); the bound: at least %d, the 1 %% quantile of "
     "Binomial(%d, 0.95)" % (inside, N, 100 * inside / max(N, 1),
                              ", ".join("%g MN/m2: %d/%d" % (k / 1e6, v, NCAMP)
                                        for k, v in per.items()), k_lo, N),
     "\n".join(fails[:3]))
# Not too wide either: P(all N inside | coverage 95 %) is 0.95^N.
t.ok(inside < N or 0.95 ** N > 0.01,
     "intervals not inflated: %d of %d inside (all %d inside has "
     "probability %.3g at 95 %%)" % (inside, N, N, 0.95 ** N))
z = e[:, 0] / e[:, 1] if len(e) else np.array([np.nan])
t.ok(abs(bias) < 3 * bias_se + 1e-3,
     "the fitted s unbiased: mean ln(fit/true) %.4f +- %.4f; standardised "
     "errors' spread %.2f" % (bias, bias_se, float(np.std(z, ddof=1))))
t.done()
