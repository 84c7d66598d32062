"""End to end: synthetic pass-bys made here with numpy (resonances of known
frequency from filtered noise, a broadband background, a pass-by envelope,
a DC offset and a 50 Hz hum), written as WAV with scipy.io.wavfile, through
railwelch | railpeaks | railmatch."""

import os
import subprocess
import tempfile

import numpy as np
import scipy.io.wavfile
import scipy.signal as ss

from railtest import Tap, parse_stream, run, tool

t = Tap()
rng = np.random.default_rng(7)
FS = 10000
DF = FS / 2048
SPEED = "60km/h"


def predictions(block):
    """The predictions listed in a matches block's metadata."""
    out = []
    for i in range(1, int(block.meta["n_predictions"]) + 1):
        kv = dict(x.split("=") for x in block.meta["prediction_%d" % i].split())
        out.append({k: float(v) for k, v in kv.items()})
    return out


# The predictions for a 2.5 m spacing at 60 km/h, asked of railmatch itself
# with an empty peaks block: the resonances are planted next to them.
empty = ("# rail-stream 1\n# table: peaks\n# record: probe/ch1\n"
         "# band_lo_hz: 400\n# band_hi_hz: 1000\n# df_hz: %r\n"
         "# columns: freq_hz\tprominence_db\n" % DF)
res = run(["railmatch", "--speed", SPEED, "--spacing", "2.5m"], input=empty,
          expect=0)
pred = predictions(parse_stream(res.stdout)[0])
inband = [p for p in pred if 400 <= p["freq_hz"] <= 1000]
t.ok(len(inband) >= 2, "2.5 m at 60 km/h: %d predictions in 400-1000 Hz (%s)"
     % (len(inband), ", ".join("%.1f" % p["freq_hz"] for p in inband)))
near = [inband[0]["freq_hz"] + 4.0, inband[-1]["freq_hz"] - 5.0]
far = [p["freq_hz"] for p in pred]
# A decoy half way between the two predictions, far from every one.
decoy = 0.5 * (inband[0]["freq_hz"] + inband[-1]["freq_hz"])
t.ok(min(abs(decoy - f) for f in far) > 0.06 * decoy,
     "decoy %.1f Hz is far from every prediction" % decoy)
extra = 520.0 if min(abs(520 - f) for f in far) > 0.06 * 520 else 470.0


def resonance(n, f0, bw, level):
    """Noise through a resonator of centre f0 and bandwidth bw (Hz)."""
    b, a = ss.iirpeak(f0, f0 / bw, FS)
    return level * ss.lfilter(b, a, rng.standard_normal(n))


def passby(planted, seconds=16.0):
    n = int(FS * seconds)
    tt = np.arange(n) / FS
    # Broadband background, falling with frequency, and the resonances.
    b, a = ss.butter(1, 300, fs=FS)
    x = ss.lfilter(b, a, rng.standard_normal(n)) * 3.0 + 0.05 * rng.standard_normal(n)
    for f0 in planted:
        x += resonance(n, f0, 8.0, 5.0)
    # The pass-by envelope: the train goes by between 3 s and 13 s.
    env = np.clip(np.sin(np.pi * (tt - 3) / 10), 0, None) ** 2 + 0.02
    x *= env
    x += 0.2 * np.sin(2 * np.pi * 50 * tt) + 0.3       # hum and DC offset
    return (x / (1.2 * np.max(np.abs(x)))).astype(np.float32)


with tempfile.TemporaryDirectory() as d:
    plans = {
        "run01": near + [decoy],
        "run02": near + [decoy, extra],
        "run03": near + [decoy, extra],
    }
    files = []
    for name, planted in plans.items():
        path = os.path.join(d, name + ".wav")
        scipy.io.wavfile.write(path, FS, passby(planted))
        files.append(path)

    def pipeline(match_args):
        p1 = subprocess.Popen([tool("railwelch"), "-q", "--meta",
                               "speed=" + SPEED] + files,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        p2 = subprocess.Popen([tool("railpeaks")], stdin=p1.stdout,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        p1.stdout.close()
        p3 = subprocess.run([tool("railmatch")] + match_args, stdin=p2.stdout,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        p2.stdout.close()
        e1 = p1.wait()
        e2 = p2.wait()
        err = p1.stderr.read() + p2.stderr.read() + p3.stderr
        return (e1, e2, p3.returncode), p3.stdout, err.decode()

    codes, out, err = pipeline(["--spacing", "2.5m", "--summary"])
    blocks = parse_stream(out)
    t.ok(codes == (0, 0, 0), "railwelch | railpeaks | railmatch: exit 0",
         "%s\n%s" % (codes, err))
    per = [b for b in blocks if b.table == "matches"]
    summ = [b for b in blocks if b.table == "summary"]
    t.ok(len(per) == 3 and [b.record for b in per] ==
         ["run01/ch1", "run02/ch1", "run03/ch1"] and len(summ) == 1 and
         blocks[-1].table == "summary", "three records then one summary")

    for b in per:
        planted = plans[b.record.split("/")[0]]
        f = b.col("freq_hz")
        found = [np.min(np.abs(f - p)) / DF if len(f) else 99 for p in planted]
        t.ok(max(found) <= 2, "%s: every planted peak found within 2 bins "
             "(worst %.2f bins)" % (b.record, max(found)), str(f))
        spurious = [x for x in f if np.min(np.abs(np.array(planted) - x)) > 2 * DF]
        t.ok(len(spurious) <= 2, "%s: %d spurious peaks" % (b.record, len(spurious)),
             str(spurious))
        row = lambda target: int(np.argmin(np.abs(f - target)))
        for target, p in zip(near, (inband[0], inband[-1])):
            i = row(target)
            t.ok(b.col("pred_hz")[i] == p["freq_hz"] and
                 b.col("order")[i] == p["order"] and b.col("spacing_m")[i] == 2.5,
                 "%s: peak at %.1f Hz matched to n=%d at %.1f Hz" % (
                     b.record, f[i], p["order"], p["freq_hz"]))
            t.close(b.col("delta_hz")[i], f[i] - p["freq_hz"], 1e-12,
                    "%s: delta_hz = measured - predicted" % b.record)
            t.close(b.col("wavelength_m")[i], (60 / 3.6) / f[i], 1e-12,
                    "%s: wavelength V/f" % b.record)
        i = row(decoy)
        t.ok(np.isnan(b.col("pred_hz")[i]) and np.isnan(b.col("order")[i]),
             "%s: the decoy at %.1f Hz stays unmatched" % (b.record, f[i]))
        t.ok(b.meta.get("speed_mps") == repr(60 / 3.6) and
             b.meta.get("source", "").endswith(".wav") and
             b.meta.get("table") == "matches" and "window" in b.meta and
             "band_lo_hz" in b.meta and "param_EI" in b.meta and
             b.meta.get("spacings_m") == "2.5",
             "%s: metadata of railwelch, railpeaks and the model" % b.record)

    s = summ[0]
    a = s.array()
    kind = s.col("kind")
    t.ok(s.record == "campaign" and s.meta.get("n_records") == "3",
         "summary: record campaign, 3 records")
    for p in (inband[0], inband[-1]):
        k = np.nonzero((kind == 0) & (s.col("order") == p["order"]))[0]
        ok = len(k) == 1 and s.col("n_observed")[k[0]] == 3 and \
            s.col("n_records")[k[0]] == 3
        t.ok(ok, "summary: n=%d observed in 3 of 3 records" % p["order"])
        if ok:
            ms = []
            for b in per:
                sel = np.nonzero(b.col("order") == p["order"])[0]
                j = sel[np.argmax(b.col("prominence_db")[sel])]
                ms.append(b.col("freq_hz")[j])
            t.close(s.col("freq_mean_hz")[k[0]], np.mean(ms), 1e-12,
                    "summary: mean measured frequency of n=%d" % p["order"])
            t.close(s.col("freq_std_hz")[k[0]], np.std(ms, ddof=1), 1e-9,
                    "summary: spread (sample std) of n=%d" % p["order"],
                    atol=1e-12)
    un = np.nonzero(kind == 1)[0]
    fm = s.col("freq_mean_hz")[un]
    got_decoy = [i for i in un if abs(s.col("freq_mean_hz")[i] - decoy) < 2 * DF]
    got_extra = [i for i in un if abs(s.col("freq_mean_hz")[i] - extra) < 2 * DF]
    t.ok(len(got_decoy) == 1 and s.col("n_observed")[got_decoy[0]] == 3,
         "summary: the decoy recurs, unexplained, in 3 records", str(fm))
    t.ok(len(got_extra) == 1 and s.col("n_observed")[got_extra[0]] == 2,
         "summary: the extra resonance recurs in 2 records", str(fm))
    t.ok(all(np.isnan(s.col("order")[un])) and all(np.isnan(s.col("pred_hz")[un])),
         "summary: unexplained rows have no order or prediction")

    # The default train (train-metro3): neighbouring wheels only, so the
    # spacings are the 2.5 m wheelbase, the 3.55 m between coupled cars and
    # the 13.2 m between the bogies of a car; the wheelbase takes the
    # planted peak next to it.
    codes, out, err = pipeline([])
    per = [b for b in parse_stream(out) if b.table == "matches"]
    t.ok(codes == (0, 0, 0) and len(per) == 3, "default train: exit 0", err)
    for b in per[:1]:
        f = b.col("freq_hz")
        i = int(np.argmin(np.abs(f - near[0])))
        t.ok(b.col("spacing_m")[i] == 2.5 and b.col("order")[i] == inband[0]["order"],
             "default train: %.1f Hz is the 2.5 m wheelbase, n=%d (amplification %.2f)"
             % (f[i], inband[0]["order"], b.col("amplification")[i]))
        preds = predictions(b)
        sp = sorted(float(x) for x in b.meta["spacings_m"].split(","))
        t.ok(b.meta.get("train") == "train-metro3" and sp == [2.5, 3.55, 13.2] and
             all(p["eta_r_mag"] >= 0.5 for p in preds),
             "default train: neighbour spacings %s, |eta_r| >= 0.5" % sp)

    # Every wheel pair and weaker interferences: several predictions are in
    # reach of the planted peak, and the nearest wins (SPEC 5).
    codes, out, err = pipeline(["--all-spacings", "--min-eta", "0.3"])
    per = [b for b in parse_stream(out) if b.table == "matches"]
    t.ok(codes == (0, 0, 0) and len(per) == 3, "all spacings: exit 0", err)
    for b in per[:1]:
        f = b.col("freq_hz")
        i = int(np.argmin(np.abs(f - near[0])))
        preds = predictions(b)
        reach = [p for p in preds if abs(p["freq_hz"] - f[i]) <= max(2 * DF, 0.03 * f[i])]
        nearest = min(reach, key=lambda p: (abs(p["freq_hz"] - f[i]),
                                            -p["amplification"]))
        t.ok(len(reach) >= 2 and b.col("spacing_m")[i] == nearest["spacing_m"]
             and b.col("pred_hz")[i] == nearest["freq_hz"],
             "all spacings: %d predictions in reach, the nearest (%g m, "
             "%.2f Hz) chosen" % (len(reach), nearest["spacing_m"],
                                 nearest["freq_hz"]))
        t.ok(all(0 < float(x) <= 20 for x in b.meta["spacings_m"].split(",")) and
             len(b.meta["spacings_m"].split(",")) > 3 and
             all(p["eta_r_mag"] >= 0.3 for p in preds),
             "all spacings: every pair up to 20 m, |eta_r| >= 0.3")

t.done()
