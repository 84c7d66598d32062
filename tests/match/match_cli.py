"""railmatch as a tool: where the speed comes from, the tolerance options,
the prediction list, several records in one stream, storing, and the
errors (no speed, garbage, reversed band, unknown options)."""

import os
import re
import tempfile

import numpy as np

import railtest
from railtest import Tap, run


def parse_stream(text):
    """The blocks of railmatch's output but its predictions tables (tested
    on their own at the end)."""
    return [b for b in railtest.parse_stream(text) if b.table != "predictions"]

t = Tap()


def peaks(record, freqs, meta=None, prom=None):
    m = {"band_lo_hz": "400", "band_hi_hz": "1000", "df_hz": "5"}
    m.update(meta or {})
    lines = ["# rail-stream 1", "# table: peaks", "# record: " + record]
    lines += ["# %s: %s" % kv for kv in m.items() if kv[1] is not None]
    lines += ["# columns: freq_hz\tprominence_db\tlevel_db\tsignificant",
              "# units: Hz\tdB\tdB\t1"]
    for i, f in enumerate(freqs):
        lines.append("%r\t%r\t-30\t1" % (float(f), float(prom[i] if prom else 6)))
    return "\n".join(lines) + "\n"


def preds(block):
    out = []
    for i in range(1, int(block.meta["n_predictions"]) + 1):
        kv = dict(x.split("=") for x in block.meta["prediction_%d" % i].split())
        out.append({k: float(v) for k, v in kv.items()})
    return out


# --- The speed: --speed, speed_mps, speed with units ----------------------
base = ["railmatch", "--spacing", "2.5m"]
r1 = run(base + ["--speed", "60km/h"], input=peaks("a/ch1", [660]), expect=0)
r2 = run(base, input=peaks("a/ch1", [660], {"speed_mps": repr(60 / 3.6)}),
         expect=0)
r3 = run(base, input=peaks("a/ch1", [660], {"speed": "60km/h"}), expect=0)
b1, b2, b3 = (parse_stream(r.stdout)[0] for r in (r1, r2, r3))
t.ok(preds(b1) == preds(b2) == preds(b3) and len(preds(b1)) > 0,
     "speed from --speed, speed_mps or speed (units): same predictions")
r4 = run(base + ["--speed", "80km/h"],
         input=peaks("a/ch1", [660], {"speed_mps": repr(60 / 3.6)}), expect=0)
b4 = parse_stream(r4.stdout)[0]
t.ok(float(b4.meta["speed_mps"]) == 80 / 3.6 and preds(b4) != preds(b1),
     "--speed overrides the stream's speed")
t.close(b1.col("wavelength_m"), [(60 / 3.6) / 660], 1e-15, "wavelength V/f")

res = run(base, input=peaks("nospeed/ch1", [660]))
err = res.stderr.decode()
t.ok(res.returncode == 1 and err.startswith("railmatch: -: record nospeed/ch1: no speed")
     and "--speed" in err, "no speed: clear error naming the record, exit 1", err)
# One record without a speed does not stop the others.
res = run(base, input=peaks("x/ch1", [660]) +
          peaks("y/ch1", [660], {"speed": "16.6667m/s"}))
t.ok(res.returncode == 1 and [b.record for b in parse_stream(res.stdout)] == ["y/ch1"],
     "the next record is still matched, exit 1", res.stderr.decode())
res = run(base, input=peaks("z/ch1", [660], {"speed": "fast"}))
t.ok(res.returncode == 1 and "speed" in res.stderr.decode(),
     "unreadable speed: data error", res.stderr.decode())

# --- The predictions in the metadata ----------------------------------------
p = preds(b1)
tol = lambda f: max(2 * 5, 0.03 * f)
t.ok(all(400 - tol(400) <= q["freq_hz"] <= 1000 + tol(1000) for q in p) and
     all(q["eta_r_mag"] >= 0.3 and q["spacing_m"] == 2.5 for q in p) and
     all(abs(q["amplification"] - 1 / (1 - q["eta_r_mag"])) < 1e-12 for q in p) and
     [q["freq_hz"] for q in p] == sorted(q["freq_hz"] for q in p),
     "predictions: in the band widened by the tolerance, ascending, "
     "amplification 1/(1-|eta_r|)", str(p))
t.ok(b1.meta["n_predictions"] == str(len(p)) and b1.meta["tolerance"] ==
     "max(2 bins, 3%)" and b1.meta["n_matched"] == "1",
     "n_predictions, tolerance, n_matched")
res = run(base + ["--speed", "60km/h", "--min-eta", "0"],
          input=peaks("a/ch1", [660]), expect=0)
t.ok(len(preds(parse_stream(res.stdout)[0])) >= len(p),
     "--min-eta 0 lists at least as many predictions")
res = run(base + ["--speed", "60km/h", "--band", "100:2000"],
          input=peaks("a/ch1", [660]), expect=0)
t.ok(len(preds(parse_stream(res.stdout)[0])) > len(p),
     "--band widens the predictions beyond the peaks' band")
nobad = peaks("nb/ch1", [660], {"band_lo_hz": None, "band_hi_hz": None})
res = run(base + ["--speed", "60km/h"], input=nobad)
t.ok(res.returncode == 1 and "band" in res.stderr.decode(),
     "no band in the stream and no --band: data error", res.stderr.decode())

# --- The tolerance ------------------------------------------------------------
f0 = [q["freq_hz"] for q in p if 400 <= q["freq_hz"] <= 1000][0]
for opt, off, matched in [("5Hz", 4.9, True), ("5Hz", 5.1, False),
                          ("1%", 0.0099 * f0, True), ("1%", 0.0102 * f0, False),
                          (None, 0.029 * f0, True), (None, 0.031 * f0, False)]:
    args = base + ["--speed", "60km/h"] + (["--tolerance", opt] if opt else [])
    res = run(args, input=peaks("t/ch1", [f0 + off]), expect=0)
    b = parse_stream(res.stdout)[0]
    # The reach is relative to the measured peak: 1 % of f0 + off.
    t.ok((not np.isnan(b.col("pred_hz")[0])) == matched,
         "tolerance %s: %.2f Hz off is %s" % (opt or "default", off,
                                             "matched" if matched else "not matched"))
# Two bins beat 3 % at low frequency: df 50 Hz, peak 60 Hz off at 660 Hz.
res = run(base + ["--speed", "60km/h"],
          input=peaks("t/ch1", [f0 + 60], {"df_hz": "50"}), expect=0)
t.ok(not np.isnan(parse_stream(res.stdout)[0].col("pred_hz")[0]),
     "default tolerance: 2 bins when they exceed 3 %")

# --- Several records, columns carried ---------------------------------------
text = "".join(peaks("r%d/ch1" % i, [f0 + i, 811, 900 + i], {"speed": "60km/h"},
                     prom=[5 + i, 4, 3]) for i in range(4))
res = run(base, input=text, expect=0)
bl = parse_stream(res.stdout)
t.ok(len(bl) == 4 and all(b.table == "matches" for b in bl) and
     all(list(b.col("prominence_db")) == [5 + i, 4, 3] for i, b in enumerate(bl)) and
     all(list(b.col("significant")) == [1, 1, 1] for b in bl) and
     all(list(b.col("level_db")) == [-30] * 3 for b in bl),
     "four records: one matches block each, prominence/level/significant carried")
need = ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m", "eta_r_mag",
        "amplification", "prominence_db", "wavelength_m"]
t.ok(all(c in bl[0].columns for c in need), "columns: %s" % " ".join(bl[0].columns))

# --- Summary over those four ------------------------------------------------
res = run(base + ["--summary"], input=text, expect=0)
bl = parse_stream(res.stdout)
s = bl[-1]
t.ok(len(bl) == 5 and s.table == "summary" and s.record == "campaign",
     "--summary: one summary block after the records")
k = s.col("kind")
i0 = [i for i in range(len(k)) if k[i] == 0 and abs(s.col("pred_hz")[i] - f0) < 1e-9]
t.ok(len(i0) == 1 and s.col("n_observed")[i0[0]] == 4 and
     abs(s.col("freq_mean_hz")[i0[0]] - (f0 + 1.5)) < 1e-9 and
     abs(s.col("freq_std_hz")[i0[0]] - np.std([0, 1, 2, 3], ddof=1)) < 1e-9 and
     abs(s.col("prominence_mean_db")[i0[0]] - 6.5) < 1e-12,
     "summary: the prediction at %.1f Hz seen 4 times, mean and std" % f0)
un = [i for i in range(len(k)) if k[i] == 1]
t.ok(any(abs(s.col("freq_mean_hz")[i] - 811) < 1e-9 and s.col("n_observed")[i] == 4
         for i in un), "summary: 811 Hz unexplained in 4 records")
t.ok(s.meta.get("kind_0") == "interference" and s.meta.get("kind_1") == "fixed frequency, unexplained",
     "summary: kinds named in the metadata")

# --- Peaks that are not significant do not recur ----------------------------
# Unmatched peaks at 811 Hz in four records: with significant 0 (below the
# PSD's confidence bounds) they are noise and make no row; with nan (no
# bounds: cannot tell) or 1 they do.
for sg, rows in (("0", 0), ("nan", 1), ("1", 1)):
    txt = "".join(peaks("s%d/ch1" % i, [811], {"speed_mps": "16.7"})
                  .replace("-30\t1\n", "-30\t%s\n" % sg) for i in range(4))
    res = run(base + ["--summary"], input=txt, expect=0)
    sm = [b for b in parse_stream(res.stdout) if b.table == "summary"][0]
    n811 = sum(1 for i in range(sm.nrows if hasattr(sm, "nrows") else
                                len(sm.col("kind")))
               if abs(sm.col("freq_mean_hz")[i] - 811) < 1 and
               sm.col("kind")[i] in (1, 2))
    t.ok(n811 == rows, "summary: unmatched peaks with significant %s make "
         "%d row(s) (%d)" % (sg, rows, n811))

# --- Errors -------------------------------------------------------------------
for args, desc in [(["--band", "1000:400"], "reversed band"),
                   (["--frobnicate"], "unknown option"),
                   (["--tolerance", "-3"], "negative tolerance"),
                   (["--tolerance", "3m"], "tolerance in metres"),
                   (["--speed", "-1m/s"], "negative speed"),
                   (["--speed", "60kg"], "speed in kg"),
                   (["--spacing", "0"], "zero spacing"),
                   (["--set", "nosuch=1"], "unknown parameter"),
                   (["--min-eta", "1.5"], "--min-eta out of range"),
                   (["--spacing", "2.5", "--train", "train-metro3"], "--spacing with --train"),
                   (["-o", "x.h5", "--no-store"], "--store with --no-store")]:
    res = run(["railmatch"] + args, input="")
    t.ok(res.returncode == 2 and res.stderr.decode().startswith("railmatch: "),
         "%s: usage error, exit 2" % desc, res.stderr.decode())
res = run(["railmatch", "--help"], expect=0)
t.ok(b"usage: railmatch" in res.stdout, "--help: usage on stdout, exit 0")
with tempfile.TemporaryDirectory() as d:
    g = os.path.join(d, "junk")
    with open(g, "w") as fh:
        fh.write("# rail-stream 1\n# table: peaks\n# record: j\n# columns: freq_hz\n1 2\n")
    res = run(["railmatch", "--speed", "10m/s", g])
    err = res.stderr.decode()
    t.ok(res.returncode == 1 and err.startswith("railmatch: %s: line 5: " % g),
         "garbage stream: 'railmatch: FILE: line 5: ...', exit 1", err)
    res = run(["railmatch", "--speed", "10m/s"], input="\x00\x01binary")
    t.ok(res.returncode == 1 and "line 1" in res.stderr.decode(),
         "binary input: exit 1", res.stderr.decode())
    res = run(["railmatch", "--speed", "10m/s", os.path.join(d, "missing")])
    t.ok(res.returncode == 1, "missing file: exit 1")
    psd = peaks("p/ch1", [660]).replace("table: peaks", "table: psd")
    res = run(["railmatch", "--speed", "10m/s"], input=psd)
    t.ok(res.returncode == 1 and "not a peaks table" in res.stderr.decode(),
         "a psd block is refused", res.stderr.decode())
    res = run(["railmatch", "--speed", "10m/s", "--track", os.path.join(d, "nope")],
              input="")
    t.ok(res.returncode == 1 and res.stderr.decode().startswith("railmatch: "),
         "missing --track file: exit 1", res.stderr.decode())
    res = run(["railmatch", "--speed", "10m/s", "--train", "no-such-train"], input="")
    t.ok(res.returncode == 1, "unknown train preset: exit 1", res.stderr.decode())
    res = run(["railmatch", "--speed", "1000m/s"], input=peaks("c/ch1", [660]))
    t.ok(res.returncode == 1 and "record c/ch1" in res.stderr.decode(),
         "speed above the critical speed: data error", res.stderr.decode())

    # --- Peaks that are not at a positive frequency: a data error -------------
    for bad in (-5, float("nan"), 0, float("inf")):
        res = run(base + ["--speed", "60km/h"],
                  input=peaks("bad/ch1", [660, bad]) + peaks("ok/ch1", [660]))
        err = res.stderr.decode()
        bl = parse_stream(res.stdout)
        t.ok(res.returncode == 1 and err.startswith(
            "railmatch: -: record bad/ch1: freq_hz is %g at row 2" % bad) and
            [b.record for b in bl] == ["ok/ch1"] and
            np.all(np.isfinite(bl[0].col("wavelength_m"))),
            "a peak at %g Hz: 'railmatch: -: record R: freq_hz ...', the "
            "block skipped, the next one matched, exit 1" % bad, err)

    # --- Parameter and train files: named once; a file that sets nothing -----
    for opt in ("--track", "--vehicle", "--train"):
        res = run(["railmatch", "--speed", "10m/s", opt, "nosuch"], input="")
        err = res.stderr.decode()
        t.ok(res.returncode == 1 and err.startswith("railmatch: nosuch: ") and
             err.count("nosuch") == 1, "%s nosuch: the name once" % opt, err)
    empty = os.path.join(d, "empty.params")
    open(empty, "w").close()
    comments = os.path.join(d, "comments.params")
    with open(comments, "w") as fh:
        fh.write("# nothing here\n\n   # still nothing\n")
    for opt in ("--track", "--vehicle"):
        for f in ("/dev/null", empty, comments):
            res = run(["railmatch", "--speed", "60km/h", "--spacing", "2.5",
                       opt, f], input=peaks("e/ch1", [660]))
            err = res.stderr.decode()
            t.ok(res.returncode == 1 and res.stdout == b"" and
                 err == "railmatch: %s: no parameters in this file\n" % f,
                 "%s %s: 'no parameters in this file', exit 1" % (opt, f), err)
    res = run(base + ["--speed", "60km/h", "--track", "track-viaduct",
                      "--vehicle", "vehicle-metro"], input=peaks("a/ch1", [660]),
              expect=0)
    t.ok(preds(parse_stream(res.stdout)[0]) == preds(b1),
         "--track and --vehicle take presets, as railmodel does")

    # --- The man page lists the columns in the order of the output -----------
    page = open(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                             "..", "..", "man", "railmatch.1")).read()
    sec = page.split("Its columns, one row per peak")[1].split(".El")[0]
    listed = [c.strip() for line in sec.splitlines()
              if line.startswith(".It Li ")
              for c in line[len(".It Li "):].split(",")]
    out = parse_stream(run(base + ["--speed", "60km/h"],
                           input=peaks("a/ch1", [660]), expect=0).stdout)[0]
    t.ok(listed == out.columns, "railmatch.1 lists the columns in the output's "
         "order", "page %s\noutput %s" % (listed, out.columns))

    # --- --output is --store ----------------------------------------------------
    st2 = os.path.join(d, "o.h5")
    res = run(base + ["--speed", "60km/h", "--output", st2],
              input=peaks("s/ch1", [660]))
    bl = parse_stream(res.stdout)
    t.ok(len(bl) == 1 and bl[0].meta.get("store") == st2,
         "--output STORE: the same as -o", res.stderr.decode())
    res = run(["railmatch", "--output", st2, "--no-store"], input="")
    t.ok(res.returncode == 2, "--output with --no-store: usage error")

    # --- Storing ----------------------------------------------------------------
    st = os.path.join(d, "s.h5")
    res = run(base + ["--speed", "60km/h", "-o", st, "--summary"],
              input=peaks("s/ch1", [660]))
    bl = parse_stream(res.stdout)
    t.ok(len(bl) == 2 and all(b.meta.get("store") == st for b in bl),
         "-o STORE: matches and summary name the store")
    if res.returncode == 0:
        import h5py
        with h5py.File(st, "r") as h:
            t.ok("records/s/ch1/matches" in h and "records/campaign/summary" in h,
                 "stored: matches under the record, summary under campaign")
    else:
        t.ok("storing the matches" in res.stderr.decode(),
             "store failure: a clear message, exit 1, stdout kept",
             res.stderr.decode())
    res = run(base + ["--speed", "60km/h", "--no-store"],
              input=peaks("s/ch1", [660], {"store": os.path.join(d, "u.h5")}))
    t.ok(res.returncode == 0 and not os.path.exists(os.path.join(d, "u.h5")),
         "--no-store: nothing stored")
    # A store that cannot take the matches takes no predictions either.
    bad = os.path.join(d, "bad.h5")
    with open(bad, "w") as f:
        f.write("not a store\n")
    res = run(base + ["--speed", "60km/h", "-o", bad],
              input=peaks("s/ch1", [660]))
    err = res.stderr.decode()
    t.ok(res.returncode == 1 and err.count("storing the matches") == 1 and
         "storing the predictions" not in err and
         re.findall(r"^# table: (\w+)$", res.stdout.decode(), re.M) ==
         ["matches", "predictions"],
         "matches not stored: the predictions not stored either (one "
         "message), both still written", err)

# --- railpeaks -o and railmatch -o name the blocks as the store does ----------
with tempfile.TemporaryDirectory() as d2:
    os.makedirs(os.path.join(d2, "runs"))
    wav = os.path.join(d2, "runs", "r1.wav")
    st = os.path.join(d2, "s.h5")
    run(["railsynth", "-s", "1", "--full-scale", "1", "--noise", "0.1",
         "-d", "2s", wav], expect=0)
    psd = run(["railwelch", "-q", wav], expect=0).stdout
    pk = run(["railpeaks", "-o", st], input=psd, expect=0).stdout
    mt = run(["railmatch", "--speed", "60km/h"], input=pk, expect=0).stdout
    ls = run(["railstore", "ls", st], expect=0).stdout.decode().split("\t")[0]
    t.ok(parse_stream(psd)[0].record == "r1/ch1" and
         parse_stream(pk)[0].record == ls == "runs/r1/ch1" and
         parse_stream(mt)[0].record == ls,
         "railpeaks -o renames the block to its record in the store, "
         "and railmatch follows", "%s %s" % (parse_stream(pk)[0].record, ls))

# --- The summary follows a prediction by its frequency, not its order ---------
# At 30 m/s the 2.5 m interference near 656 Hz is n = 3, at 40 m/s n = 4
# (the unwrapped phase passes a near-zero of eta_r at about 140 Hz on one
# side or the other); it is one prediction across the campaign.
txt = "".join(peaks("v%d/ch1" % v, [656], {"speed_mps": str(v),
                                           "df_hz": "4.8828125"})
              for v in (30, 40))
res = run(["railmatch", "--spacing", "2.5m", "--summary"], input=txt, expect=0)
bl = parse_stream(res.stdout)
orders = [b.col("order")[0] for b in bl if b.table == "matches"]
sm = [b for b in bl if b.table == "summary"][0]
k, sp, ph = sm.col("kind"), sm.col("spacing_m"), sm.col("pred_hz")
rows = [i for i in range(len(k)) if k[i] == 0 and sp[i] == 2.5]
near = [i for i in rows if abs(ph[i] - 656) < 20]
t.ok(sorted(orders) == [3, 4] and len(near) == 1 and
     sm.col("n_records")[near[0]] == 2 and sm.col("n_observed")[near[0]] == 2
     and all(not (700 < ph[i] < 900) for i in rows),
     "summary: the 656 Hz interference is one row (n = 3 at 30 m/s, 4 at "
     "40 m/s), observed twice; nothing averaged between it and 966 Hz",
     "orders %s, rows %s" % (orders, [(ph[i], sm.col("order")[i]) for i in rows]))

# --- A band far beyond the data: ends at Nyquist, or is refused ----------------
import subprocess  # noqa: E402
try:
    res = run(base + ["--speed", "60km/h"], timeout=60,
              input=peaks("n/ch1", [660], {"fs_hz": "10000",
                                           "band_hi_hz": "1e12"}))
    bl = parse_stream(res.stdout)
    t.ok(res.returncode == 0 and len(bl) == 1 and
         all(p["freq_hz"] <= 5000 * 1.03 for p in preds(bl[0])),
         "band_hi_hz 1e12 with fs_hz 10000: predictions end at Nyquist",
         res.stderr.decode())
except subprocess.TimeoutExpired:
    t.ok(False, "band_hi_hz 1e12 with fs_hz 10000: did not finish in 60 s")
try:
    res = run(base + ["--speed", "60km/h", "--band", "400:1e9"], timeout=60,
              input=peaks("n/ch1", [660]))
    t.ok(res.returncode == 2 and b"predictions go up to 48000 Hz" in res.stderr,
         "--band 400:1e9: refused at once, a usage error", res.stderr.decode())
except subprocess.TimeoutExpired:
    t.ok(False, "--band 400:1e9: did not finish in 60 s")
res = run(base + ["--speed", "60km/h"], input=peaks("n/ch1", [660],
          {"fs_hz": "1000", "band_lo_hz": "600", "band_hi_hz": "900"}))
t.ok(res.returncode == 1 and b"above the Nyquist frequency" in res.stderr,
     "a band above Nyquist: refused", res.stderr.decode())
res = run(["railmodel", "predict", "--spacing", "2.5", "--speed", "40m/s",
           "--band", "100:1e6"], timeout=60)
t.ok(res.returncode == 2 and b"predictions go up to 48000 Hz" in res.stderr,
     "railmodel predict --band 100:1e6: a usage error", res.stderr.decode())

# --- Bad command-line values are usage errors, as in railmodel ---------------
for args, why in ((["--band", "400:1e9"], "predictions go up to 48000 Hz"),
                  (["--track", "track-viaduct", "--track", "track-viaduct"],
                   "--track given twice"),
                  (["--vehicle", "vehicle-metro", "--vehicle", "vehicle-metro"],
                   "--vehicle given twice"),
                  (["--train", "train-metro3", "--train", "train-metro3"],
                   "--train given twice"),
                  (["--set", "s=-5"], "must be positive"),
                  (["--set", "a=1", "--set", "b=2"], "--set")):
    res = run(["railmatch", "--speed", "60km/h"] + args,
              input=peaks("u/ch1", [660]))
    t.ok(res.returncode == 2 and why.encode() in res.stderr and res.stdout == b"",
         "railmatch %s: usage error (%s)" % (" ".join(args), why),
         res.stderr.decode())
# --set order: a class, then fra_Av, in either order, gives that fra_Av.
for args in (["--set", "fra_Av=1e-6", "--set", "fra_class=3"],
             ["--set", "fra_class=3", "--set", "fra_Av=1e-6"]):
    res = run(["railmatch", "--speed", "60km/h"] + args,
              input=peaks("u/ch1", [660]), expect=0)
    m = parse_stream(res.stdout)[0].meta
    t.ok(float(m["param_fra_Av"]) == 1e-6 and float(m["param_fra_class"]) == 3,
         "railmatch %s: fra_Av 1e-6 holds" % " ".join(args))

# --- The predictions table: one per record, after its matches ---------------
# Peaks at 660 Hz (the 2.5 m interference near 656 Hz) and at 811 Hz (no
# prediction near it) in each of two records.
txt = peaks("p1/ch1", [660, 811]) + peaks("p2/ch1", [811])
res = run(["railmatch", "--spacing", "2.5m", "--speed", "60km/h"], input=txt,
          expect=0)
allb = railtest.parse_stream(res.stdout)
t.ok([(b.table, b.record) for b in allb] ==
     [("matches", "p1/ch1"), ("predictions", "p1/ch1"),
      ("matches", "p2/ch1"), ("predictions", "p2/ch1")],
     "a predictions block follows each matches block, same record",
     [(b.table, b.record) for b in allb])
pm = allb[1]
t.ok(pm.columns == ["kind", "freq_hz", "order", "spacing_m", "eta_r_mag",
                    "amplification", "observed"] and
     pm.meta.get("kind_0") == "interference" and
     pm.meta.get("speed_mps") == allb[0].meta["speed_mps"] and
     not any(k.startswith("prediction_") for k in pm.meta),
     "predictions: columns, kind_0 interference, the matches' metadata "
     "without the prediction_N strings", pm.columns)
# The same predictions as railmodel predict over the band widened by the
# tolerance (3 % at each end).
mp = railtest.parse_stream(run(["railmodel", "predict", "--spacing", "2.5m",
                                "--speed", "60km/h", "--band",
                                "%r:%r" % (400 * 0.97, 1000 * 1.03)],
                               expect=0).stdout)[0]
keep = (mp.col("eta_r_mag") >= 0.5) & (mp.col("freq_hz") >= 400 * 0.97) & \
    (mp.col("freq_hz") <= 1000 * 1.03)
t.close(pm.col("freq_hz"), mp.col("freq_hz")[keep], 1e-12,
        "predictions: the frequencies railmodel predict gives (|eta_r| >= 0.5)")
t.ok(list(pm.col("order")) == list(mp.col("order")[keep]) and
     all(pm.col("spacing_m") == 2.5) and all(pm.col("kind") == 0),
     "predictions: orders, spacing, kind")
t.close(pm.col("amplification"), 1 / (1 - pm.col("eta_r_mag")), 1e-12,
        "predictions: amplification 1/(1 - |eta_r|) (Eq. 41)")
near = np.abs(pm.col("freq_hz") - 660) <= 0.03 * 660
t.ok(near.sum() == 1 and list(pm.col("observed")) == [float(x) for x in near]
     and not any(allb[3].col("observed")),
     "observed: 1 for the prediction the 660 Hz peak matched, 0 elsewhere "
     "and in the record without it", list(pm.col("observed")))
with tempfile.TemporaryDirectory() as d:
    st = os.path.join(d, "p.h5")
    run(["railmatch", "--spacing", "2.5m", "--speed", "60km/h", "-o", st],
        input=peaks("p1/ch1", [660, 811]), expect=0)
    import h5py
    with h5py.File(st, "r") as h:
        g = h["records/p1/ch1/predictions"]
        t.ok(list(g) == pm.columns and
             np.array_equal(g["freq_hz"][()], pm.col("freq_hz")) and
             np.array_equal(g["observed"][()], pm.col("observed")) and
             g["freq_hz"].attrs["units"] in ("Hz", b"Hz"),
             "the store holds the predictions table, column for column",
             list(g))

t.done()
