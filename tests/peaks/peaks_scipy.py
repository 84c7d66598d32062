"""railpeaks against scipy.signal.find_peaks on many PSD-like curves, the
sub-bin frequency of tones between bins, the significance flag, bands at or
beyond the edges of the PSD, and the errors."""

import math
import os
import tempfile
import warnings

import numpy as np
import scipy.signal as ss

from railtest import Tap, parse_stream, run

# scipy warns about zero prominences and widths; they are expected here.
warnings.filterwarnings("ignore", message="some peaks have")
t = Tap()
rng = np.random.default_rng(20240601)


def fmt(v):
    return repr(float(v))


def psd_block(record, f, p, meta=None, lo=None, hi=None):
    lines = ["# rail-stream 1", "# table: psd", "# record: " + record]
    for k, v in (meta or {}).items():
        lines.append("# %s: %s" % (k, v))
    cols = ["freq_hz", "psd"] + (["psd_lo", "psd_hi"] if lo is not None else [])
    lines.append("# columns: " + "\t".join(cols))
    lines.append("# units: " + "\t".join(["Hz"] + ["m2 s-4 Hz-1"] * (len(cols) - 1)))
    for i in range(len(f)):
        row = [f[i], p[i]] + ([lo[i], hi[i]] if lo is not None else [])
        lines.append("\t".join(fmt(v) for v in row))
    return "\n".join(lines) + "\n"


def db(p):
    """10 log10 with the C library's log10 (math.log10 is libm's), -inf at 0."""
    return np.array([10 * math.log10(v) if v > 0 else -math.inf for v in p])


def reference(f, p, df, band, prom=3.0, wlen_hz=0, dist_hz=0, nmax=0,
              width_hz=(None, None), rel_height=0.5, **more):
    """scipy.signal.find_peaks on the whole dB curve, then the band, then
    the nmax most prominent (ties: lower frequency first).  more: scipy's
    own height, threshold, plateau_size, as given."""
    y = db(p)
    width = tuple(None if w is None else w / df for w in width_hz)
    kw = dict(prominence=prom, width=width, rel_height=rel_height, **more)
    if wlen_hz:
        kw["wlen"] = wlen_hz / df
    if dist_hz and dist_hz / df >= 1:
        kw["distance"] = dist_hz / df
    pk, pr = ss.find_peaks(y, **kw)
    sel = (f[pk] >= band[0]) & (f[pk] <= band[1])
    idx = np.nonzero(sel)[0]
    if nmax and len(idx) > nmax:
        order = sorted(idx, key=lambda i: (-pr["prominences"][i], pk[i]))
        idx = np.sort(np.array(order[:nmax]))
    return pk[idx], {k: v[idx] for k, v in pr.items()}, y


def random_psd(n, fs, quantise=True):
    """A PSD-like curve: smooth background with resonances, chi-square
    scatter of random dof; sometimes quantised (plateaus), sometimes a zero
    at DC."""
    f = np.arange(n) * (fs / (2 * (n - 1)))
    shape = 1e-3 / (1 + (f / (fs / 8)) ** 2) + 1e-6
    for _ in range(rng.integers(0, 8)):
        f0 = rng.uniform(0, fs / 2)
        g = (fs / 2) * rng.uniform(0.002, 0.03)
        shape += rng.uniform(1e-5, 1e-2) / (1 + ((f - f0) / g) ** 2)
    dof = rng.choice([2, 4, 10, 30, 100])
    p = shape * rng.chisquare(dof, n) / dof
    if quantise and rng.random() < 0.25:
        p = 10 ** (np.round(10 * np.log10(p) * 2) / 20)   # 0.5 dB steps
    if rng.random() < 0.2:
        p[0] = 0.0
    return f, p


# --- Many random curves, several option sets, one stream each ----------------
option_sets = [
    ([], dict()),
    (["-p", "0"], dict(prom=0.0)),
    (["--prominence", "1.5dB", "--wlen", "60Hz"], dict(prom=1.5, wlen_hz=60.0)),
    (["-p", "0.5", "--distance", "25Hz"], dict(prom=0.5, dist_hz=25.0)),
    (["-p", "0", "--max", "4", "-w", "0.2kHz"], dict(prom=0.0, nmax=4, wlen_hz=200.0)),
    (["-p", "2", "-d", "13", "-w", "41", "-n", "3"],
     dict(prom=2.0, dist_hz=13.0, wlen_hz=41.0, nmax=3)),
    # The rest of find_peaks: height, threshold, plateau size, width and
    # rel_height, alone and together with the others.
    (["-p", "0", "--height", "-45:-25dB"], dict(prom=0.0, height=(-45.0, -25.0))),
    (["-p", "0", "--height", ":-30", "--threshold", "0.5dB"],
     dict(prom=0.0, height=(None, -30.0), threshold=(0.5, None))),
    (["-p", "0", "--threshold", ":2"], dict(prom=0.0, threshold=(None, 2.0))),
    (["-p", "0", "--plateau-size", "2"], dict(prom=0.0, plateau_size=(2, None))),
    (["-p", "0", "--plateau-size", "1:1", "--rel-height", "0.8"],
     dict(prom=0.0, plateau_size=(1, 1), rel_height=0.8)),
    (["-p", "1", "--width", "20Hz", "--rel-height", "0.25"],
     dict(prom=1.0, width_hz=(20.0, None), rel_height=0.25)),
    (["-p", "0", "--width", ":15Hz", "--rel-height", "1"],
     dict(prom=0.0, width_hz=(None, 15.0), rel_height=1.0)),
    (["-p", "0.5", "--width", "10:0.1kHz", "--threshold", "0.1:3", "-d", "30",
      "--height", "-50:", "--rel-height", "2", "-w", "300"],
     dict(prom=0.5, width_hz=(10.0, 100.0), threshold=(0.1, 3.0),
          dist_hz=30.0, height=(-50.0, None), rel_height=2.0, wlen_hz=300.0)),
]
bands = [(400.0, 1000.0), (0.0, 6400.0), (150.5, 2500.0), (400.0, 1000.0),
         (0.0, 6400.0), (37.0, 777.0), (0.0, 6400.0), (0.0, 6400.0),
         (100.0, 5000.0), (0.0, 6400.0), (0.0, 6400.0), (0.0, 6400.0),
         (0.0, 6400.0), (200.0, 4000.0)]
for (args, kw), band in zip(option_sets, bands):
    text, cases = [], []
    for r in range(120):
        # --wlen must span more than a bin: no coarse grids then.
        n = int(rng.choice([257, 513, 1025, 2049] if "wlen_hz" in kw else
                           [65, 129, 257, 513, 1025, 2049]))
        fs = float(rng.choice([2000, 5000, 10000, 12800]))
        # Equal heights (plateaus of a quantised curve) are ranked for
        # --distance by numpy's unstable argsort; railpeaks takes the
        # higher frequency first.  Compare ties only without --distance.
        f, p = random_psd(n, fs, quantise="dist_hz" not in kw)
        nfft = 2 * (n - 1)
        meta = {"fs_hz": fmt(fs), "nfft": nfft}
        lo = hi = None
        if r % 2:
            # Confidence bounds of a random width per bin.
            lo = p / rng.uniform(1.2, 3.0, n)
            hi = p * rng.uniform(1.2, 3.0, n)
        text.append(psd_block("c%d/ch1" % r, f, p, meta, lo, hi))
        cases.append((f, p, fs / nfft, lo, hi))
    res = run(["railpeaks", "--band", "%r:%r" % band] + args,
              input="".join(text))
    ok = res.returncode == 0
    blocks = parse_stream(res.stdout) if ok else []
    bad = []
    npk = 0
    if len(blocks) != len(cases):
        bad.append("%d blocks for %d records" % (len(blocks), len(cases)))
    for (f, p, df, lo, hi), b in zip(cases, blocks):
        pk, pr, y = reference(f, p, df, band, **kw)
        npk += len(pk)
        a = b.array()
        got = a[:, b.columns.index("bin")].astype(int) if len(a) else np.array([], int)
        if not np.array_equal(got, pk):
            bad.append("%s: bins %s, scipy %s" % (b.record, got, pk))
            continue
        if len(pk) == 0:
            continue
        c = lambda name: a[:, b.columns.index(name)]
        checks = [
            ("prominence", c("prominence_db"), pr["prominences"]),
            ("width", c("width_hz") / df, pr["widths"]),
            ("width height", c("width_height_db"), pr["width_heights"]),
            ("left ips", c("left_ips_hz"), f[0] + pr["left_ips"] * df),
            ("right ips", c("right_ips_hz"), f[0] + pr["right_ips"] * df),
            ("left base", c("left_base_hz"), f[pr["left_bases"]]),
            ("right base", c("right_base_hz"), f[pr["right_bases"]]),
            ("level", c("level_db"), y[pk]),
            ("psd", c("psd"), p[pk]),
        ]
        for name, u, v in checks:
            if not np.allclose(u, v, rtol=1e-9, atol=1e-9, equal_nan=True):
                bad.append("%s: %s %s vs %s" % (b.record, name, u, v))
        if lo is None:
            if not np.all(np.isnan(c("significant"))):
                bad.append("%s: significant without bounds" % b.record)
        else:
            top = np.maximum(hi[pr["left_bases"]], hi[pr["right_bases"]])
            if not np.array_equal(c("significant"), (lo[pk] > top).astype(float)):
                bad.append("%s: significant %s" % (b.record, c("significant")))
        if int(b.meta["n_peaks"]) != len(pk):
            bad.append("%s: n_peaks" % b.record)
    t.ok(ok and not bad, "railpeaks %s = find_peaks on 120 random curves "
         "(%d peaks)" % (" ".join(args) or "(defaults)", npk),
         "\n".join(bad[:5]) + res.stderr.decode())

# --- Bands partly or wholly outside the PSD --------------------------------
for band in [(3000.0, 9000.0), (0.0, 50.0), (4900.0, 6000.0)]:
    f = np.arange(1025) * (10000 / 2048)
    _, p = random_psd(1025, 10000.0)
    res = run(["railpeaks", "-p", "0", "--band", "%r:%r" % band],
              input=psd_block("edge/ch1", f, p,
                              {"fs_hz": "10000", "nfft": 2048}))
    b = parse_stream(res.stdout)
    pk, pr, _ = reference(f, p, 10000 / 2048, band, prom=0.0)
    got = b[0].col("bin").astype(int) if res.returncode == 0 and b and b[0].rows else np.array([], int)
    t.ok(res.returncode == 0 and np.array_equal(got, pk),
         "band %g:%g partly outside 0:5000 Hz: the overlap (%d peaks)" % (band + (len(pk),)),
         res.stderr.decode())

res = run(["railpeaks", "--band", "6000:7000"],
          input=psd_block("empty/ch1", f, p, {"fs_hz": "10000", "nfft": 2048}))
b = parse_stream(res.stdout)
t.ok(res.returncode == 0 and len(b) == 1 and b[0].rows == [] and
     b[0].meta.get("n_peaks") == "0" and b[0].table == "peaks" and
     "freq_hz" in b[0].columns,
     "band beyond the PSD: an empty peaks block, exit 0", res.stderr.decode())

# --- Metadata carried along, in order, then railpeaks' own ----------------
meta = {"source": "runs/x.wav", "channel": "1", "fs_hz": "10000",
        "nfft": "2048", "window": "hann", "speed": "60km/h",
        "speed_mps": "16.666666666666668"}
res = run(["railpeaks"], input=psd_block("x/ch1", f, p, meta))
b = parse_stream(res.stdout)[0]
keys = list(b.meta)
t.ok(all(b.meta[k] == v for k, v in meta.items()) and
     keys.index("speed_mps") < keys.index("band_lo_hz") and
     b.meta["df_hz"] == fmt(10000 / 2048) and b.meta["band_lo_hz"] == "400" and
     b.meta["band_hi_hz"] == "1000" and b.meta["min_prominence_db"] == "3" and
     b.meta["interpolation"] == "parabolic-db" and b.record == "x/ch1",
     "metadata inherited in order, then band, prominence, df, interpolation",
     str(b.meta))
t.ok(b.units[b.columns.index("psd")] == "m2 s-4 Hz-1" and
     b.units[b.columns.index("freq_hz")] == "Hz" and
     b.units[b.columns.index("prominence_db")] == "dB",
     "units: psd keeps the unit of the PSD, dB, Hz", str(b.units))

# --- Tones between bins: the parabolic sub-bin frequency ---------------------
# The bias of a parabola through three dB values of a Hann-windowed tone,
# worked out here from the window's transform (independent of railpeaks).
N = 2048
w = ss.get_window("hann", N)
nn = np.arange(N)


def kernel_db(off):
    return [10 * np.log10(abs(np.sum(w * np.exp(-2j * np.pi * (k - off) * nn / N))) ** 2)
            for k in (-1, 0, 1)]


offs = np.linspace(-0.5, 0.5, 41)
bias = []
for off in offs:
    a, b_, c = kernel_db(off)
    bias.append(0.5 * (a - c) / (a - 2 * b_ + c) - off)
bias_max = float(np.max(np.abs(bias)))
t.ok(0.01 < bias_max < 0.02, "Hann: parabolic-dB bias at most %.4f bin "
     "(documented 0.016)" % bias_max)

fs = 10000.0
df = fs / N
errs = []
blocks = []
tones = []
for i, off in enumerate(np.linspace(-0.45, 0.45, 19)):
    f0 = (123 + off) * df + 0.0 * i
    tt = np.arange(int(fs * 4)) / fs
    x = np.sin(2 * np.pi * f0 * tt + rng.uniform(0, 6.28)) + 1e-5 * rng.standard_normal(tt.size)
    ff, pp = ss.welch(x, fs, window="hann", nperseg=N)
    blocks.append(psd_block("tone%d/ch1" % i, ff, pp, {"fs_hz": "10000", "nfft": N}))
    tones.append((f0, ff, pp))
res = run(["railpeaks", "--max", "1"], input="".join(blocks))
out = parse_stream(res.stdout)
ok = res.returncode == 0 and len(out) == len(tones)
worst_formula = 0.0
for (f0, ff, pp), b in zip(tones, out):
    if len(b.rows) != 1:
        ok = False
        continue
    fr, k = b.col("freq_hz")[0], int(b.col("bin")[0])
    errs.append((fr - f0) / df)
    y = db(pp)
    a, b_, c = y[k - 1], y[k], y[k + 1]
    worst_formula = max(worst_formula, abs(fr - (ff[k] + 0.5 * (a - c) / (a - 2 * b_ + c) * df)))
errs = np.array(errs)
t.ok(ok and np.max(np.abs(errs)) <= bias_max * 1.05 + 1e-3,
     "19 tones between bins: sub-bin error %.4f bin <= bias %.4f" % (
         np.max(np.abs(errs)) if len(errs) else -1, bias_max))
t.ok(ok and worst_formula < 1e-9 * df, "freq_hz is the vertex of the dB parabola "
     "(max deviation %.3g Hz)" % worst_formula)
errs_bin = [abs((f0 - ff[int(np.argmax(pp))]) / df) for f0, ff, pp in tones]
t.ok(ok and np.mean(np.abs(errs)) < 0.2 * np.mean(errs_bin),
     "interpolation beats the bin frequency (%.4f vs %.4f bin)" % (
         np.mean(np.abs(errs)), np.mean(errs_bin)))

# --- significant: psd_lo at the peak against the larger psd_hi of the bases --
f = np.arange(101) * 10.0
p = np.full(101, 1.0)
peaks_at = {20: 4.0, 40: 4.0, 60: 4.0, 80: 4.0}
for k, v in peaks_at.items():
    p[k] = v
lo = p / 1.5
hi = p * 1.5
# Peak 20: lo 2.67 > hi 1.5 at both bases -> 1.
# Peak 40: raise the right base's upper bound above the peak's lower bound.
# Peak 60: raise the left base's upper bound -> 0 (the larger of the two counts).
# Peak 80: bounds nan at the peak -> nan.
base_pk, base_pr, _ = reference(f, p, 10.0, (0, 1000), prom=0.0)
bases = dict(zip(base_pk, zip(base_pr["left_bases"], base_pr["right_bases"])))
hi[bases[40][1]] = 3.0
hi[bases[60][0]] = 3.0
lo[80] = np.nan
res = run(["railpeaks", "-p", "0", "--band", "0:1000"],
          input=psd_block("sig/ch1", f, p, {}, lo, hi))
b = parse_stream(res.stdout)[0] if res.returncode == 0 else None
got = dict(zip(b.col("bin").astype(int), b.col("significant"))) if b else {}
t.ok(b is not None and got.get(20) == 1 and got.get(40) == 0 and got.get(60) == 0
     and np.isnan(got.get(80, 0)), "significant: 1, 0 (right base), 0 (left "
     "base), nan (no bound)", str(got) + res.stderr.decode())

# --- scipy's own find_peaks tests, ported ----------------------------------
# The cases of scipy.signal's TestFindPeaks that a PSD can carry: the curve
# x becomes a PSD of 10**x on a 1 Hz grid, whose dB curve is exactly 10 x
# (checked), so every level, threshold and height of the case is scaled by
# 10 and widths in samples are widths in Hz.  (Exactly for the integers;
# within an ulp or two elsewhere, where no case sits on a boundary.)  The expected values are
# scipy's test's own, not railpeaks' output.
def curve_block(record, x):
    x = np.asarray(x, float)
    p = 10.0 ** x
    assert np.allclose(db(p), 10 * x, rtol=1e-14, atol=1e-13), record
    return psd_block(record, np.arange(x.size) * 1.0, p)


def ported(name, x, args, peaks, cols=None):
    res = run(["railpeaks", "--band", "0:1e6", "-p", "0"] + args,
              input=curve_block("case/ch1", x))
    b = parse_stream(res.stdout) if res.returncode == 0 else []
    ok = len(b) == 1
    got = b[0].col("bin").astype(int) if ok and b[0].rows else np.array([], int)
    ok = ok and np.array_equal(got, np.asarray(peaks, int))
    for col, want in (cols or {}).items():
        ok = ok and len(got) and np.allclose(b[0].col(col), want, rtol=1e-12)
    t.ok(ok, "scipy %s: railpeaks %s finds %s" % (name, " ".join(args) or
         "(all)", list(peaks)), "%s %s" % (got, res.stderr.decode()))


ported("test_constant", np.ones(10), [], [])
sizes = np.array([1, 2, 3, 4, 8, 20, 111])
x = np.zeros(sizes.size * 2 + 1)
x[1::2] = sizes
rep = np.ones(x.size, dtype=int)
rep[1::2] = x[1::2]
x = np.repeat(x, rep)
ported("test_plateau_size", x, [], [1, 3, 7, 11, 18, 33, 100])
ported("test_plateau_size", x, ["--plateau-size", "4"], [11, 18, 33, 100])
ported("test_plateau_size", x, ["--plateau-size", ":3.5"], [1, 3, 7])
ported("test_plateau_size", x, ["--plateau-size", "5:50"], [18, 33])
x = (0., 1/3, 0., 2.5, 0, 4., 0)
ported("test_height_condition", x, [], [1, 3, 5],
       {"level_db": [10 / 3, 25, 40]})
ported("test_height_condition", x, ["--height", "5"], [3, 5])
ported("test_height_condition", x, ["--height", ":30"], [1, 3])
ported("test_height_condition", x, ["--height", "20:30"], [3])
x = (0, 2, 1, 4, -1)
ported("test_threshold_condition", x, ["--threshold", "20"], [3])
ported("test_threshold_condition", x, ["--threshold", "35"], [])
ported("test_threshold_condition", x, ["--threshold", ":50"], [1, 3])
ported("test_threshold_condition", x, ["--threshold", ":40"], [1])
ported("test_threshold_condition", x, ["--threshold", "20:40"], [])
pk = np.arange(1, 21, 3)
x = np.zeros(21)
x[pk] += np.linspace(1, 2, pk.size)
ported("test_distance_condition", x, ["--distance", "3"], pk)
ported("test_distance_condition", x, ["--distance", "3.0001"], pk[::2])
ported("test_distance_condition", [-2, 1, -1, 0, -3], ["--distance", "10"], [1])
x = np.linspace(0, 10, 100)
pk = np.arange(1, 99, 2)
x[pk] += np.linspace(1, 10, pk.size)
prom = 10 * (x[pk] - x[pk + 1])
keep = prom >= 30
assert not np.any(np.abs(prom - 30) < 1e-9)
ported("test_prominence_condition (min only)", x, ["-p", "30"], pk[keep],
       {"prominence_db": prom[keep], "left_base_hz": 0.0,
        "right_base_hz": pk[keep] + 1.0})
ported("test_width_condition", [1, 0, 1, 2, 1, 0, -1, 4, 0],
       ["--width", ":2", "--rel-height", "0.75"], [7],
       {"width_hz": 1.35, "width_height_db": 10.0, "left_ips_hz": 6.4,
        "right_ips_hz": 7.75})
ported("test_wlen_smaller_plateau", [0, 1, 1, 1, 0], ["--wlen", "2"], [2],
       {"prominence_db": 0.0, "width_hz": 0.0, "width_height_db": 10.0,
        "left_base_hz": 2.0, "right_base_hz": 2.0, "left_ips_hz": 2.0,
        "right_ips_hz": 2.0})
# The conditions are recorded in the metadata, SI and dB, None left empty.
res = run(["railpeaks", "--band", "0:1e6", "--height", "-5:", "--width",
           ":0.1kHz", "--plateau-size", "2:3", "--threshold", "1dB:2dB",
           "--rel-height", "0.75"], input=curve_block("m/ch1", [0, 1, 0]))
m = parse_stream(res.stdout)[0].meta if res.returncode == 0 else {}
t.ok(m.get("height_db") == "-5:" and m.get("width_hz") == ":100" and
     m.get("plateau_size") == "2:3" and m.get("threshold_db") == "1:2" and
     float(m.get("rel_height", "nan")) == 0.75,
     "conditions in the metadata: height_db, width_hz, plateau_size, "
     "threshold_db, rel_height", str(m))

# --- Errors --------------------------------------------------------------------
res = run(["railpeaks", "--band", "1000:400"], input="")
t.ok(res.returncode == 2 and res.stderr.decode().startswith("railpeaks: "),
     "reversed band: usage error, exit 2", res.stderr.decode())
res = run(["railpeaks", "--frobnicate"], input="")
t.ok(res.returncode == 2, "unknown option: exit 2", res.stderr.decode())
for bad in (["-p", "-3"], ["--wlen", "0"], ["--max", "0"], ["--band", "a:b"],
            ["--height", ":"], ["--height", "3:1"], ["--height", "1:2:3"],
            ["--threshold", "-1"], ["--width", "-5Hz"], ["--width", "5s"],
            ["--rel-height", "-0.5"], ["--rel-height", "nan"],
            ["--plateau-size", "x"], ["--height", "inf"]):
    res = run(["railpeaks"] + bad, input="")
    t.ok(res.returncode == 2, "usage error for %s" % " ".join(bad), res.stderr.decode())
with tempfile.TemporaryDirectory() as d:
    g = os.path.join(d, "garbage.txt")
    with open(g, "w") as fh:
        fh.write("hello\nworld\n")
    res = run(["railpeaks", g])
    err = res.stderr.decode()
    t.ok(res.returncode == 1 and err.startswith("railpeaks: %s: line 1: " % g),
         "garbage: 'railpeaks: FILE: line 1: ...', exit 1", err)
    # A good file and a broken one: the good one is processed, exit 1.
    good = os.path.join(d, "good.txt")
    with open(good, "w") as fh:
        fh.write(psd_block("g/ch1", f, p))
    broken = os.path.join(d, "broken.txt")
    with open(broken, "w") as fh:
        fh.write(psd_block("g/ch1", f, p).replace("\t1.0\n", "\tx\n", 1))
    res = run(["railpeaks", broken, good])
    err = res.stderr.decode()
    t.ok(res.returncode == 1 and len(parse_stream(res.stdout)) == 1 and
         ("railpeaks: %s: line " % broken) in err and "not a number" in err,
         "bad row: line-numbered error, the other file still processed", err)
    res = run(["railpeaks", os.path.join(d, "missing.txt")])
    t.ok(res.returncode == 1 and "missing.txt: " in res.stderr.decode(),
         "missing file: exit 1", res.stderr.decode())
    neg = psd_block("n/ch1", f, -p)
    res = run(["railpeaks"], input=neg)
    t.ok(res.returncode == 1 and "record n/ch1" in res.stderr.decode(),
         "negative psd: a data error naming the record", res.stderr.decode())
    res = run(["railpeaks"], input=psd_block("u/ch1", np.r_[0, 1, 3, 4.0],
                                             np.ones(4)))
    t.ok(res.returncode == 1 and "uniform" in res.stderr.decode(),
         "non-uniform frequencies: data error", res.stderr.decode())
    wrong = psd_block("w/ch1", f, p).replace("table: psd", "table: peaks")
    res = run(["railpeaks"], input=wrong + psd_block("ok/ch1", f, p))
    t.ok(res.returncode == 1 and len(parse_stream(res.stdout)) == 1 and
         "not a psd table" in res.stderr.decode(),
         "a non-psd block is refused, the next one processed", res.stderr.decode())
    res = run(["railpeaks", "--wlen", "5Hz"], input=psd_block("w/ch1", f, p))
    t.ok(res.returncode == 1 and "wlen" in res.stderr.decode(),
         "--wlen under one bin: data error", res.stderr.decode())

# --- Storing: a store named in the stream, or -o; failures keep stdout ------
    res = run(["railpeaks", "-o", os.path.join(d, "s.h5")],
              input=psd_block("st/ch1", f, p))
    out = parse_stream(res.stdout)
    t.ok(len(out) == 1 and out[0].meta.get("store") == os.path.join(d, "s.h5"),
         "-o STORE: the stream names the store (absolute)", str(out[0].meta if out else ""))
    if res.returncode == 0:
        import h5py
        with h5py.File(os.path.join(d, "s.h5"), "r") as h:
            g = h["records/st/ch1/peaks"]
            t.ok(all(np.array_equal(g[c][()], out[0].col(c), equal_nan=True)
                     for c in out[0].columns),
                 "stored peaks table = the stream's columns")
    else:
        t.ok("storing the peaks" in res.stderr.decode() and len(out) == 1,
             "store failure: message, exit 1, output kept", res.stderr.decode())
    # A store that cannot be written: a clear error, stdout kept, exit 1.
    bad = os.path.join(d, "not-a-store.h5")
    with open(bad, "w") as fh:
        fh.write("plain text, not HDF5\n")
    res = run(["railpeaks"], input=psd_block("st/ch1", f, p, {"store": bad}))
    t.ok(res.returncode == 1 and len(parse_stream(res.stdout)) == 1 and
         res.stderr.decode().startswith("railpeaks: -: record st/ch1: storing the peaks: "),
         "unwritable store: message, exit 1, the block still on stdout",
         res.stderr.decode())
    res = run(["railpeaks", "--no-store"],
              input=psd_block("st/ch1", f, p, {"store": os.path.join(d, "t.h5")}))
    t.ok(res.returncode == 0 and not os.path.exists(os.path.join(d, "t.h5")),
         "--no-store: nothing stored, exit 0", res.stderr.decode())

t.done()
