"""railfit --fit s,kc from the default start (s = 66.7 MN/m2, kc = 1.5
GN/m) on campaigns whose contact stiffness, unsprung mass and pad damping
differ from the defaults.  The peaks are numpy's model's (fitmodel.py,
independent of lib/): the maxima of the rail PSD at each record's speed,
with Gaussian scatter of a known sd given as freq_sd_hz, some missing and
an outlier now and then.  The held parameters (mw, eta_s) are given to
railfit as a user who knows the vehicle gives them.

Each fit is one of: right (exit 0, verdict fits, both truths inside their
95 % intervals), cannot tell (ambiguous; or exit 1: does not fit, too few
peaks, not converged), or confidently wrong (verdict fits and a truth
outside).
Two 95 % intervals miss a truth with probability up to 10 %; the count of
confident wrong fits must not exceed the 99 % quantile of Binomial(N,
0.10), and the right ones must be most of them."""

import math
import os

import numpy as np

from fitmodel import maxima
from railtest import Tap, parse_stream, run

t = Tap()
DF = 10000 / 2048
NCAMP = int(os.environ.get("RAIL_FIT_GLOBAL_CAMPAIGNS", "6"))
CASES = (
    {"s": 100e6, "kc": 1.0e9},
    {"s": 45e6, "kc": 2.2e9},
    {"s": 150e6, "kc": 1.2e9, "mw": 600.0},
    {"s": 60e6, "kc": 1.8e9, "mw": 1300.0},
    {"s": 100e6, "kc": 1.5e9, "eta_s": 0.08},
    {"s": 45e6, "kc": 1.0e9, "eta_s": 0.3},
)


def binom_cdf(k, n, p):
    return sum(math.comb(n, i) * p ** i * (1 - p) ** (n - i)
               for i in range(0, k + 1))


rng = np.random.default_rng(2023)
right = unsure = wrong = 0
lines = []
for case in CASES:
    sets = ["%s=%r" % kv for kv in case.items()]
    held = ["--set=%s=%r" % (k, v) for k, v in case.items()
            if k not in ("s", "kc")]
    speeds = np.linspace(10, 30, 9)
    tru = {V: maxima(V, sets, band="400:1000") for V in speeds}
    c = [0, 0, 0]
    for camp in range(NCAMP):
        text = ""
        for r in range(8):
            V = float(rng.choice(speeds))
            sd = float(rng.choice([0.3, 0.8]))
            f = tru[V] + rng.normal(0, sd, tru[V].size)
            f = f[rng.random(f.size) > 0.15]
            f = np.sort(np.r_[f, rng.uniform(400, 1000, rng.poisson(0.3))])
            text += ("# rail-stream 1\n# table: peaks\n# record: c%d/ch1\n"
                     "# speed_mps: %r\n# band_lo_hz: 400\n# band_hi_hz: 1000\n"
                     "# df_hz: %r\n# columns: freq_hz\tfreq_sd_hz\n"
                     "# units: Hz\tHz\n" % (r, V, DF))
            text += "".join("%r\t%r\n" % (x, sd) for x in f)
        res = run(["railfit", "--no-store", "--fit", "s,kc"] + held,
                  input=text)
        b = parse_stream(res.stdout)[0] if res.stdout else None
        if res.returncode != 0 or b.meta.get("verdict") == "ambiguous":
            c[1] += 1
            continue
        ok = all(float(b.meta["fit_%s_lo" % n]) <= case[n] <=
                 float(b.meta["fit_%s_hi" % n]) for n in ("s", "kc"))
        c[0 if ok else 2] += 1
    right, unsure, wrong = right + c[0], unsure + c[1], wrong + c[2]
    lines.append("%s: %d right, %d cannot tell, %d wrong" %
                 (", ".join(sets), c[0], c[1], c[2]))
N = right + unsure + wrong
k_hi = 0
while binom_cdf(k_hi, N, 0.10) < 0.99:
    k_hi += 1
t.ok(wrong <= k_hi,
     "never confidently wrong beyond chance: %d of %d fits exit 0 with a "
     "truth outside its interval (at most %d, the 99 %% quantile of "
     "Binomial(%d, 0.10))" % (wrong, N, k_hi, N), "\n".join(lines))
t.ok(right >= N // 2,
     "found from the default start: %d of %d fits right, %d say they cannot "
     "tell" % (right, N, unsure), "\n".join(lines))
for line in lines:
    print("# " + line)
t.done()
