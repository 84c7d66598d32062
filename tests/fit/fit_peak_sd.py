"""The frequency uncertainty railfit gives a railpeaks peak of a Welch PSD
that has no freq_sd_hz (issue 23: a peak 1 dB above its surroundings
cannot pin a frequency to a bin), against numpy's Monte Carlo of the
estimate itself: bins of a Lorentzian top at df spacing, each times
chi^2_nu / nu (Welch's estimate with nu degrees of freedom), the highest
bin's parabola through the dB values, its vertex's scatter over random
offsets of the top within a bin.  The peaks block says what railpeaks
says (level_db, width_height_db, width_hz, dof, interpolation
parabolic-db); railfit's fit table gives the sd it used (freq_sd_hz).

1. Peaks of 3 to 12 dB, 40 Hz wide at half their prominence: railfit's
   sd 0.8 to 1.6 times the Monte Carlo scatter (first order, and a bin's
   df/sqrt(12) added in squares: a little conservative).
2. A peak of 1 dB is given an sd of at least half the Monte Carlo
   scatter, and several bins: it weighs little in the fit.
3. A block without dof (not said how the PSD was made) keeps df/sqrt(12).
"""

import math

import numpy as np

from fitmodel import maxima
from railtest import Tap, parse_stream, run

t = Tap()
DF = 10000 / 2048
NU = 367.68
rng = np.random.default_rng(5)


def lorentz_width(g, d):
    """The width of 1/(1 + x^2/g^2) at d dB below its top."""
    return 2 * g * math.sqrt(10 ** (d / 10) - 1)


def monte_carlo(g, n=4000):
    """The vertex's scatter (Hz) of railpeaks' parabola on noisy bins."""
    k = np.arange(-40, 41)
    err = np.empty(n)
    for i in range(n):
        off = rng.uniform(-0.5, 0.5) * DF
        x = k * DF - off
        y = 10 * np.log10(1 / (1 + (x / g) ** 2) *
                          rng.chisquare(NU, k.size) / NU)
        j = int(np.argmax(y[30:51])) + 30
        a, b, c = y[j - 1], y[j], y[j + 1]
        p = 0.5 * (a - c) / (a - 2 * b + c)
        err[i] = (k[j] + p) * DF - off
    return float(np.std(err))


def block(freqs, level, height, width, dof=True):
    s = ("# rail-stream 1\n# table: peaks\n# record: m/ch1\n"
         "# speed_mps: 20\n# band_lo_hz: 350\n# band_hi_hz: 1000\n"
         "# df_hz: %r\n# interpolation: parabolic-db\n" % DF)
    if dof:
        s += "# dof: %r\n" % NU
    s += ("# columns: freq_hz\tlevel_db\twidth_height_db\twidth_hz\n"
          "# units: Hz\tdB\tdB\tHz\n")
    return s + "".join("%r\t%r\t%r\t%r\n" % (f, level, height, w)
                       for f, w in zip(freqs, width))


f = maxima(20, ["s=100e6"], band="350:1000")
cases = []
for prom in (12.0, 6.0, 3.0, 1.0):
    # Half the prominence down, as railpeaks' rel_height 0.5, and 40 Hz
    # wide there, as the model's peaks near 650 Hz.
    d = prom / 2
    g = 20 / math.sqrt(10 ** (d / 10) - 1)
    cases.append((prom, d, lorentz_width(g, d), g))
for prom, d, w, g in cases:
    res = run(["railfit", "--no-store", "--fit", "s", "--set",
               "s=100MN/m2"], input=block(f, 0.0, -d, [w] * f.size))
    bs = parse_stream(res.stdout) if res.stdout else []
    sd = list(bs[0].col("freq_sd_hz")) if bs and bs[0].rows else []
    mc = monte_carlo(g)
    if not sd:
        t.ok(False, "%g dB: railfit wrote no fit" % prom,
             res.stderr.decode())
        continue
    got = float(np.median(sd))
    if prom >= 3:
        # The first order and a bin's df/sqrt(12) (for the parabola that
        # is not the top's shape) in squares: a little conservative.
        t.ok(0.8 <= got / mc <= 1.6,
             "a peak of %g dB (width %.1f Hz at %g dB): sd %.3f Hz; Monte "
             "Carlo %.3f Hz (x%.2f)" % (prom, w, d, got, mc, got / mc))
    else:
        t.ok(got >= 0.5 * mc and got > 2 * DF,
             "a peak of %g dB: sd %.2f Hz (Monte Carlo %.2f Hz, a bin %.2f)"
             % (prom, got, mc, DF))

res = run(["railfit", "--no-store", "--fit", "s", "--set", "s=100MN/m2"],
          input=block(f, 0.0, -0.5, [lorentz_width(12, 0.5)] * f.size,
                      dof=False))
bs = parse_stream(res.stdout) if res.stdout else []
sd = list(bs[0].col("freq_sd_hz")) if bs and bs[0].rows else []
t.ok(len(sd) > 0 and all(abs(x - DF / math.sqrt(12)) < 1e-9 for x in sd),
     "without the PSD's dof: df/sqrt(12) = %.4f Hz (%s)" %
     (DF / math.sqrt(12), ", ".join("%.4f" % x for x in sd)))
t.done()
