"""railmatch --summary on synthetic campaigns at several speeds: recordings
made by railsynth with a resonance and a tone at fixed frequencies and a
tone at a fixed wavelength V/f (a wheel polygon), pink noise, through
railwelch and railpeaks.  The fixed frequencies must stay kind 1 with
speed_test 1, the fixed wavelength must become one kind 2 row with its
wavelength and polygon order, no peak listed both ways; one speed or a
narrow speed range cannot tell.  The exponent is recomputed here with
numpy from the matches blocks and its interval with scipy's t."""

import math
import os
import subprocess
import tempfile

import numpy as np
from scipy import stats

from railtest import Tap, command, parse_stream, run

t = Tap()
D = 0.84                        # wheel diameter (m)
ORDER = 90                      # polygon order
LAM = math.pi * D / ORDER       # its wavelength, 29.3 mm
F_RES, F_TONE = 720.0, 880.0    # fixed frequencies between the predictions
tmp = tempfile.mkdtemp(prefix="speed-summary-")


def record(speed, seed):
    """PSD text of one pass-by at speed (m/s)."""
    wav = os.path.join(tmp, "r%g-%d.wav" % (speed, seed))
    run(["railsynth", "-d", "8s", "-s", str(seed), "--noise", "0.05:pink",
         "--resonance", "%r:40:1" % F_RES, "--tone", "%r:0.5" % F_TONE,
         "--tone", "%r:0.5:%r" % (speed / LAM, 0.3 * seed),
         "--full-scale", "10", wav], expect=0)
    res = run(["railwelch", "--meta", "speed=%rm/s" % speed, wav], expect=0)
    return res.stdout.decode().replace("record: r%g-%d" % (speed, seed),
                                       "record: v%g-%d" % (speed, seed))


def campaign(speeds, extra=()):
    psd = "".join(record(v, i + 1) for i, v in enumerate(speeds))
    peaks = run(["railpeaks", "--band", "300:1000"], input=psd, expect=0).stdout
    res = run(["railmatch", "--summary"] + list(extra), input=peaks)
    blocks = parse_stream(res.stdout) if res.returncode == 0 else []
    return res, blocks


def rows(s, kind):
    a = s.array()
    return a[a[:, s.columns.index("kind")] == kind]


def col(s, r, name):
    return r[s.columns.index(name)]


def lam_peaks(blocks):
    """Per record, the most prominent significant peak at the polygon's
    wavelength, paired with a prediction or not (a polygon that meets an
    interference line at one speed is still the polygon): V, f, df."""
    out = []
    for b in blocks:
        if b.table != "matches":
            continue
        V = float(b.meta["speed_mps"])
        f = b.col("freq_hz")
        pr = b.col("prominence_db")
        ok = b.col("significant") != 0
        hit = [(p, x) for x, p, k in zip(f, pr, ok)
               if k and abs(V / x - LAM) <= 0.03 * LAM]
        if hit:
            out.append((V, max(hit)[1], float(b.meta["df_hz"])))
    return np.array(out)


# --- Six speeds, 12 to 25 m/s ------------------------------------------------
res, bl = campaign([12, 14, 16.5, 19, 22, 25], ["--wheel-diameter", "0.84m"])
s = bl[-1] if bl else None
t.ok(res.returncode == 0 and s is not None and s.table == "summary",
     "six speeds: a summary", res.stderr.decode())
k2 = rows(s, 2)
k1 = rows(s, 1)
t.ok(len(k2) == 1 and col(s, k2[0], "n_observed") >= 4 and
     abs(col(s, k2[0], "wavelength_mean_m") - LAM) < 0.002 * LAM and
     col(s, k2[0], "wavelength_std_m") < 0.002 * LAM and
     abs(col(s, k2[0], "polygon_order") - ORDER) < 0.2 and
     col(s, k2[0], "speed_test") == 1,
     "the polygon: one kind 2 row, wavelength %.5f m (true %.5f), order %.2f"
     % ((col(s, k2[0], "wavelength_mean_m"), LAM,
         col(s, k2[0], "polygon_order")) if len(k2) else (0, LAM, 0)))
fixed = {f: [r for r in k1 if abs(col(s, r, "freq_mean_hz") - f) < 5]
         for f in (F_RES, F_TONE)}
t.ok(all(len(v) == 1 and col(s, v[0], "n_observed") == 6 and
         col(s, v[0], "speed_test") == 1 and
         abs(col(s, v[0], "speed_slope")) < col(s, v[0], "speed_slope_hw") + 0.01
         for v in fixed.values()),
     "720 Hz and 880 Hz: kind 1 in all six records, speed_test 1")
# The exponent and its interval, recomputed.
lp = lam_peaks(bl)
if len(k2) and len(lp) >= 3:
    V, f, df = lp[:, 0], lp[:, 1], lp[:, 2]
    p, c0 = np.polyfit(np.log(V), np.log(f), 1)
    r = np.log(f) - (c0 + p * np.log(V))
    sxx = np.sum((np.log(V) - np.log(V).mean()) ** 2)
    s2 = max(np.sum(r ** 2) / (len(V) - 2), np.max((df / f) ** 2 / 12))
    hw = stats.t.ppf(0.975, len(V) - 2) * math.sqrt(s2 / sxx)
    t.ok(len(V) == col(s, k2[0], "n_observed") and
         abs(col(s, k2[0], "speed_slope") - p) < 1e-9 and
         abs(col(s, k2[0], "speed_slope_hw") - hw) < 1e-3 * hw and
         abs(p - 1) < hw,
         "exponent %.5f +- %.5f = numpy's fit of ln f on ln V (%.5f +- %.5f)"
         % (col(s, k2[0], "speed_slope"), col(s, k2[0], "speed_slope_hw"), p, hw))
else:
    t.ok(False, "polygon peaks found in the matches blocks (%d)" % len(lp))
lo, hi = float(s.meta["model_slope_lo"]), float(s.meta["model_slope_hi"])
t.ok(lo <= 0 <= hi and hi - lo < 0.01 and lo < hi,
     "the predictions' own drift with speed: exponent %.2g to %.2g" % (lo, hi))
t.ok(s.meta.get("kind_1") == "fixed frequency, unexplained" and
     s.meta.get("kind_2") == "fixed wavelength" and
     s.meta.get("speed_dependence", "").startswith("tested") and
     s.meta.get("speed_range_mps") == "12:25" and
     float(s.meta.get("wheel_diameter_m", "nan")) == D and
     s.meta.get("n_fixed_wavelength") == "1",
     "metadata: kinds named, speed range, tested, wheel diameter", str(s.meta))

# --- Pairs of records at three speeds: clusters both ways, listed once ------
res, bl = campaign([13, 13, 17, 17, 22, 22])
s = bl[-1] if bl else None
k2 = rows(s, 2) if s else []
k1 = rows(s, 1) if s else []
poly_f = [v / LAM for v in (13, 17, 22)]
twice = [r for r in k1 for f in poly_f if abs(col(s, r, "freq_mean_hz") - f) < 0.03 * f]
t.ok(len(k2) == 1 and col(s, k2[0], "n_observed") >= 4 and not twice and
     np.isnan(col(s, k2[0], "polygon_order")),
     "two records per speed: the polygon's same-speed pairs are not also kind 1 "
     "(%d kind 1 rows at its frequencies); no polygon order without "
     "--wheel-diameter" % len(twice), res.stderr.decode())
t.ok(all(any(abs(col(s, r, "freq_mean_hz") - f) < 5 and col(s, r, "speed_test") == 1
             for r in k1) for f in (F_RES, F_TONE)),
     "two records per speed: the fixed frequencies stay kind 1, speed_test 1")

# --- One speed: cannot tell ------------------------------------------------
res, bl = campaign([16, 16, 16, 16])
s = bl[-1] if bl else None
k1 = rows(s, 1) if s else []
at = [r for r in k1 if abs(col(s, r, "freq_mean_hz") - 16 / LAM) < 5]
t.ok(s is not None and len(rows(s, 2)) == 0 and
     s.meta.get("speed_dependence", "").startswith("cannot tell: one speed") and
     len(at) == 1 and all(np.isnan(col(s, r, "speed_test")) and
                          np.isnan(col(s, r, "speed_slope")) for r in k1),
     "one speed: no kind 2, the polygon a kind 1 row, every speed_test nan, "
     "metadata says it cannot tell", s.meta.get("speed_dependence") if s else "")

# --- Two records: fewer than the rule needs ---------------------------------
res, bl = campaign([12, 16])
s = bl[-1] if bl else None
t.ok(s is not None and len(rows(s, 2)) == 0 and
     s.meta.get("speed_dependence", "").startswith("cannot tell: 2 records") and
     all(np.isnan(col(s, r, "speed_test")) for r in rows(s, 1)),
     "two records at 12 and 16 m/s: the metadata says it cannot tell",
     s.meta.get("speed_dependence") if s else "")

# --- A narrow speed range: cannot tell either ---------------------------------
res, bl = campaign([16, 17, 18.5])
s = bl[-1] if bl else None
t.ok(s is not None and len(rows(s, 2)) == 0 and
     "span less than 1.2:1" in s.meta.get("speed_dependence", "") and
     all(np.isnan(col(s, r, "speed_test")) for r in rows(s, 1)),
     "16 to 18.5 m/s: too narrow to tell", s.meta.get("speed_dependence") if s else "")

# --- Options -----------------------------------------------------------------
for bad in (["--wheel-diameter", "0.84"], ["--summary", "--wheel-diameter", "0"],
            ["--summary", "--wheel-diameter", "84kg"],
            ["--summary", "--wheel-diameter", "0mm"]):
    r = run(["railmatch", "--speed", "20m/s"] + bad, input="")
    t.ok(r.returncode == 2, "railmatch %s: usage error" % " ".join(bad),
         r.stderr.decode())

# A bare number is more likely mm than m: a unit is asked for, as for speeds.
r = run(["railmatch", "--speed", "20m/s", "--summary", "--wheel-diameter",
         "840"], input="")
t.ok(r.returncode == 2 and b"'840' has no unit: give a unit: 840mm or 840m"
     in r.stderr, "--wheel-diameter 840: a usage error asking for a unit",
     r.stderr.decode())
t.done()
