"""Never a confident wrong fit of s,kc from weak peaks (issue 23).

The campaigns of bench/fit/coverage.py's validation set (seed 77: five
railsynth --model pass-bys of 20 s at 10 to 30 m/s, pink noise of 5 %,
railwelch, railpeaks with its defaults or -b 350:1000 -p 1) that railfit
--fit s,kc fitted confidently wrong before: verdict fits, and a truth
farther from the fitted value than twice the half-width of its 95 %
interval (an honest interval misses by that one time in 10,000).  Seven
of the ten are from peaks down to 1 dB of prominence.  Each is made
here from the same speeds and seeds, and must now be fitted with the
truths inside (or within that tolerance), or say it cannot tell
(ambiguous, does not fit, exit 1, an interval without bound).
"""

import math
import os
import tempfile

import numpy as np

from railtest import Tap, parse_stream, run

t = Tap()
# (campaign, s in MN/m2, kc in GN/m, peaks down to 1 dB)
WRONG = {(0, 45, 1.5, True), (0, 100, 2.2, True), (0, 150, 1.0, False),
         (1, 45, 1.0, True), (1, 150, 1.0, False), (3, 45, 1.0, False),
         (3, 45, 1.0, True), (3, 100, 1.5, True), (4, 100, 2.2, True),
         (5, 100, 2.2, True)}

rng = np.random.default_rng(77)
cells = []
for c in range(6):
    for s in (45, 100, 150):
        for kc in (1.0, 1.5, 2.2):
            for low in (False, True):
                speeds = rng.uniform(10, 30, 5)
                seeds = rng.integers(1, 2 ** 31, 5)
                if (c, s, kc, low) in WRONG:
                    cells.append((c, s, kc, low, speeds, seeds))

told = 0
with tempfile.TemporaryDirectory() as d:
    for c, s, kc, low, speeds, seeds in cells:
        text = b""
        for k, (V, sd) in enumerate(zip(speeds, seeds)):
            w = os.path.join(d, "r%d.wav" % k)
            run(["railsynth", "-d", "20s", "-s", str(sd), "-E", "float",
                 "--model", "--set", "s=%dMN/m2" % s, "--set",
                 "kc=%gGN/m" % kc, "--speed", "%rm/s" % V, "--noise",
                 "5:pink", w], expect=0)
            psd = run(["railwelch", "-q", "--meta", "speed=%rm/s" % V, w],
                      expect=0).stdout
            text += run(["railpeaks"] + (["-b", "350:1000", "-p", "1"]
                                         if low else []),
                        input=psd, expect=0).stdout
        res = run(["railfit", "--no-store", "--fit", "s,kc"], input=text)
        b = parse_stream(res.stdout)[0] if res.stdout else None
        label = "s = %d MN/m2, kc = %g GN/m, %s, campaign %d" % (
            s, kc, "peaks down to 1 dB" if low else "railpeaks' defaults", c)
        if res.returncode != 0 or b is None or b.meta.get("verdict") != "fits":
            t.ok(True, "%s: cannot tell (%s)" % (label, (
                b.meta.get("verdict") if b is not None else "") or
                res.stderr.decode().strip()[-60:]))
            continue
        far = []
        desc = []
        for n, v in (("s", s * 1e6), ("kc", kc * 1e9)):
            lo, hi = float(b.meta["fit_%s_lo" % n]), float(b.meta["fit_%s_hi" % n])
            desc.append("%s %.4g (%.4g-%.4g)" % (n, float(b.meta["fit_" + n]),
                                                 lo, hi))
            if math.isfinite(hi) and lo > 0:
                c0, h = 0.5 * math.log(lo * hi), 0.5 * math.log(hi / lo)
                far.append(abs(math.log(v) - c0) > 2 * h)
        told += all(math.isfinite(float(b.meta["fit_%s_hi" % n]))
                    for n in ("s", "kc"))
        t.ok(not any(far), "%s: fits, %s, each truth within its tolerance" %
             (label, ", ".join(desc)), res.stderr.decode())
print("# %d of %d fitted with both intervals bounded" % (told, len(cells)))
t.done()
