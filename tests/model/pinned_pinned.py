"""The pinned-pinned prediction of railmodel predict and railmatch, against
the Timoshenko beam worked out here independently: the lowest root of the
2x2 determinant of the simply supported mode w = W sin kx, psi = Psi cos kx
found numerically (scipy brentq), the Euler-Bernoulli limit in closed form,
and a measured peak at that frequency explained by railmatch."""

import math

import numpy as np
from scipy.optimize import brentq

from railtest import Tap, parse_stream, run

t = Tap()


def predict(args, band="400:1200"):
    res = run(["railmodel", "predict", "--speed", "20", "--band", band] + args)
    if res.returncode != 0:
        return None, res.stderr.decode()
    return parse_stream(res.stdout)[0], ""


def timoshenko_root(EI, kGA, rhoA, rhoI, k):
    """Lowest omega with det [[rhoA w^2 - kGA k^2, kGA k],
    [kGA k, rhoI w^2 - EI k^2 - kGA]] = 0: the equations of motion
    kGA (w'' - psi') + rhoA w^2 w = 0 and EI psi'' + kGA (w' - psi) +
    rhoI w^2 psi = 0 for the simply supported mode."""
    def det(w):
        return ((rhoA * w * w - kGA * k * k) *
                (rhoI * w * w - EI * k * k - kGA) - (kGA * k) ** 2)
    # Below the Euler-Bernoulli frequency, which bounds the flexural branch
    # from above; det(0) = kGA k^2 (EI k^2 + kGA) - (kGA k)^2 > 0.
    web = k * k * math.sqrt(EI / rhoA)
    grid = np.linspace(1e-6 * web, 1.0001 * web, 4001)
    vals = [det(w) for w in grid]
    for i in range(len(grid) - 1):
        if vals[i] == 0 or vals[i] * vals[i + 1] < 0:
            return brentq(det, grid[i], grid[i + 1], xtol=1e-12, rtol=1e-15)
    raise AssertionError("no root below the Euler-Bernoulli frequency")


def pp_rows(b):
    kind = b.col("kind")
    return b.array()[kind == 3]


# --- Table 1 and variations: the frequency is the determinant's root --------
cases = [[], ["--set", "d=0.5"], ["--set", "d=0.75m"],
         ["--set", "GA=300MN", "--set", "rhoI=0.4"],
         ["--set", "EI=4.9MN m2", "--set", "rhoA=54"]]
for args in cases:
    b, err = predict(args, band="200:9000")
    if b is None:
        t.ok(False, "predict %s" % args, err)
        continue
    m = {k: float(b.meta[k]) for k in ("EI", "GA", "kappa", "rhoA", "rhoI", "d")}
    rows = pp_rows(b)
    worst = 0.0
    for r in rows:
        order = int(r[b.columns.index("order")])
        k = order * math.pi / m["d"]
        f = timoshenko_root(m["EI"], m["GA"] * m["kappa"], m["rhoA"],
                            m["rhoI"], k) / (2 * math.pi)
        worst = max(worst, abs(r[b.columns.index("freq_hz")] - f) / f)
    spacing_ok = all(abs(r[b.columns.index("spacing_m")] - m["d"]) < 1e-12
                     for r in rows)
    nan_ok = all(np.isnan(r[b.columns.index("eta_r_mag")]) and
                 np.isnan(r[b.columns.index("amplification")]) for r in rows)
    orders = [int(r[b.columns.index("order")]) for r in rows]
    t.ok(len(rows) >= 2 and orders == list(range(1, len(rows) + 1)) and
         worst < 1e-9 and spacing_ok and nan_ok,
         "predict %s: %d pinned-pinned modes = the Timoshenko determinant's "
         "root (worst %.2g relative)" % (" ".join(args) or "(Table 1)",
                                         len(rows), worst))

b, _ = predict([])
rows = pp_rows(b) if b is not None else []
f1 = rows[0][b.columns.index("freq_hz")] if len(rows) else float("nan")
t.ok(len(rows) == 1 and 1000 < f1 < 1150,
     "Table 1, 0.6 m: one pinned-pinned mode near 1 kHz (%.1f Hz)" % f1)
t.ok(b is not None and b.meta.get("kind_3") == "pinned-pinned" and
     b.meta.get("kind_0") == "interference" and
     set(b.col("kind")) <= {0.0, 3.0},
     "kind column 0/3, named by kind_0 and kind_3")

# --- The Euler-Bernoulli limit: no shear flexibility, no rotary inertia ----
b, err = predict(["--set", "GA=1e18", "--set", "rhoI=0"], band="200:3000")
rows = pp_rows(b) if b is not None else []
EI, rhoA, d = 6.42e6, 60.0, 0.6
feb = (math.pi / d) ** 2 * math.sqrt(EI / rhoA) / (2 * math.pi)
got = rows[0][b.columns.index("freq_hz")] if len(rows) else float("nan")
t.ok(len(rows) >= 1 and abs(got - feb) < 1e-7 * feb,
     "stiff shear, no rotary inertia: Euler-Bernoulli (pi/d)^2 sqrt(EI/rhoA)"
     "/2pi = %.4f Hz (got %.4f)" % (feb, got), err)
# Shear and rotary inertia lower it: Timoshenko below Euler-Bernoulli.
t.ok(f1 < 0.8 * feb, "Timoshenko %.1f Hz well below Euler-Bernoulli %.1f Hz"
     % (f1, feb))

# --- It does not move with the speed ----------------------------------------
fs = []
for v in ("5", "40", "90"):
    res = run(["railmodel", "predict", "--speed", v, "--band", "400:1200"])
    bb = parse_stream(res.stdout)[0]
    fs.append(pp_rows(bb)[0][bb.columns.index("freq_hz")])
t.ok(max(fs) == min(fs), "the same at 5, 40 and 90 m/s: %s" % fs)

# --- railmatch: a peak at the pinned-pinned frequency is explained --------
def peaks_block(record, freqs, speed):
    s = ("# rail-stream 1\n# table: peaks\n# record: %s\n# speed_mps: %r\n"
         "# band_lo_hz: 400\n# band_hi_hz: 1200\n# df_hz: 5\n"
         "# columns: freq_hz\tprominence_db\n# units: Hz\tdB\n" % (record, speed))
    return s + "".join("%r\t6\n" % float(f) for f in freqs)


text = "".join(peaks_block("r%d/ch1" % i, [f1 * (1 + 0.004 * (i - 1)), 777.0], v)
               for i, v in enumerate((12.0, 20.0, 30.0)))
res = run(["railmatch", "--summary"], input=text)
blocks = parse_stream(res.stdout) if res.returncode == 0 else []
ok = len(blocks) == 4
for mb in blocks[:3]:
    kinds = mb.col("pred_kind")
    ok = ok and kinds[0] == 3 and np.isnan(kinds[1])
    ok = ok and any("kind=3" in v and "order=1" in v
                    for k, v in mb.meta.items() if k.startswith("prediction_"))
t.ok(ok, "railmatch: the peak at %.1f Hz is paired with the pinned-pinned "
     "prediction (pred_kind 3, prediction_N kind=3)" % f1, res.stderr.decode())
s = blocks[-1] if blocks else None
if s is not None:
    a = s.array()
    pp = a[a[:, s.columns.index("kind")] == 3]
    un = a[a[:, s.columns.index("kind")] == 1]
    t.ok(len(pp) == 1 and pp[0][s.columns.index("n_observed")] == 3 and
         abs(pp[0][s.columns.index("pred_hz")] - f1) < 1e-9 and
         s.meta.get("kind_3") == "pinned-pinned" and
         all(abs(r[s.columns.index("freq_mean_hz")] - f1) > 50 for r in un),
         "summary: one kind 3 row observed in 3 records, not unexplained")
else:
    t.ok(False, "summary present", res.stderr.decode())

# --- Bad spacing: a usage error ------------------------------------------
for bad in ("d=0", "d=-0.6", "d=0.6kg"):
    res = run(["railmodel", "predict", "--speed", "20", "--set", bad])
    t.ok(res.returncode == 2 and res.stderr.decode().startswith("railmodel: "),
         "--set %s: usage error" % bad, res.stderr.decode())

t.done()
