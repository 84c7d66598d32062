"""railfit as a tool: the fit block and its rows, storing it as record
campaign, and the errors (options, streams that are not peaks, no speed,
nothing paired)."""

import os
import tempfile

import numpy as np

from fitmodel import maxima
from railtest import Tap, parse_stream, run

t = Tap()
DF = 10000 / 2048


def truth(V, sets=("s=45e6",)):
    return maxima(V, sets)


def peaks(record, V, freqs, meta=None):
    m = {"speed_mps": repr(V), "band_lo_hz": "400", "band_hi_hz": "1000",
         "df_hz": repr(DF)}
    m.update(meta or {})
    s = "# rail-stream 1\n# table: peaks\n# record: %s\n" % record
    s += "".join("# %s: %s\n" % kv for kv in m.items() if kv[1] is not None)
    s += "# columns: freq_hz\n# units: Hz\n"
    return s + "".join("%r\n" % float(f) for f in freqs)


rng = np.random.default_rng(3)
speeds = [11.0, 14.5, 19.0, 24.0, 28.0]
good = "".join(peaks("p%d/ch1" % i, V, truth(V) + rng.normal(0, 0.4, len(truth(V))))
               for i, V in enumerate(speeds))

# --- The fit block -----------------------------------------------------------
res = run(["railfit", "--fit", "s"], input=good)
b = parse_stream(res.stdout)[0] if res.returncode == 0 else None
t.ok(b is not None and b.table == "fit" and b.record == "campaign" and
     int(b.meta["n_records"]) == 5 and b.meta["converged"] == "yes",
     "one fit block, record campaign, 5 records, converged", res.stderr.decode())
if b is not None:
    s, lo, hi = (float(b.meta[k]) for k in ("fit_s", "fit_s_lo", "fit_s_hi"))
    t.ok(lo < s < hi and lo <= 45e6 <= hi and
         float(b.meta["fit_s_start"]) == float(b.meta["param_s"]) and
         abs(float(b.meta["param_s"]) - 40e6 / 0.6) < 1 and
         b.meta["fit_s_status"] == "determined",
         "fit_s %.4g in [%.4g, %.4g] holds the true 45e6; start = param_s" %
         (s, lo, hi))
    a = b.array()
    c = {n: a[:, b.columns.index(n)] for n in b.columns}
    t.ok(len(a) == int(b.meta["n_paired"]) and
         set(c["record_index"]) == set(range(5)) and
         all(c["speed_mps"][c["record_index"] == i][0] == V
             for i, V in enumerate(speeds)) and
         np.allclose(c["residual_hz"], c["freq_hz"] - c["pred_fit_hz"]) and
         np.all(np.abs(c["pred_start_hz"] - c["freq_hz"]) >
                np.abs(c["pred_fit_hz"] - c["freq_hz"]) - 1e-9) and
         np.sqrt(np.mean(c["residual_hz"] ** 2)) < 1.0 and
         abs(float(b.meta["residual_rms_hz"]) -
             np.sqrt(np.mean(c["residual_hz"][c["used"] == 1] ** 2))) < 1e-9,
         "rows per paired peak: record index, speed, measured, predicted "
         "before and after (closer), residual rms %.3f Hz" %
         np.sqrt(np.mean(c["residual_hz"] ** 2)))
    t.ok(b.meta.get("train") == "train-metro3" and
         b.meta.get("spacings_m") == "2.5,3.55,13.2" and
         b.meta.get("tolerance") == "max(2 bins, 3%)" and
         "param_kc" in b.meta and b.units[b.columns.index("freq_hz")] == "Hz",
         "the model in the metadata, as railmatch writes it")

# Two parameters: their correlation, in [-1, 1].
res = run(["railfit", "--fit", "s,EI"], input=good)
b = parse_stream(res.stdout)[0] if res.returncode == 0 else None
t.ok(b is not None and -1 <= float(b.meta["corr_s_EI"]) <= 1 and
     float(b.meta["fit_EI_lo"]) < float(b.meta["fit_EI"]) < float(b.meta["fit_EI_hi"]),
     "--fit s,EI: both fitted, corr_s_EI %s" % (b.meta.get("corr_s_EI") if b else "?"),
     res.stderr.decode())

with tempfile.TemporaryDirectory() as d:
    # --- Storing: -o, then the store read back with h5py -------------------
    st = os.path.join(d, "survey.h5")
    res = run(["railfit", "--fit", "s", "-o", st], input=good)
    out = parse_stream(res.stdout)
    ok = res.returncode == 0 and len(out) == 1 and out[0].meta.get("store") == st
    if ok:
        import h5py
        with h5py.File(st, "r") as h:
            g = h["records/campaign/fit"]
            ok = all(np.array_equal(g[c][()], out[0].col(c)) for c in out[0].columns)
    t.ok(ok, "-o STORE: stored as record campaign, columns equal the stream's",
         res.stderr.decode())
    res = run(["railfit", "--fit", "s", "--no-store"],
              input=good.replace("# speed_mps", "# store: %s\n# speed_mps" %
                                 os.path.join(d, "other.h5"), 1))
    t.ok(res.returncode == 0 and not os.path.exists(os.path.join(d, "other.h5")),
         "--no-store: the stream's store is not written", res.stderr.decode())

    # --- Errors --------------------------------------------------------------
    g = os.path.join(d, "garbage.txt")
    with open(g, "w") as fh:
        fh.write("not a stream\n")
    p = os.path.join(d, "good.txt")
    with open(p, "w") as fh:
        fh.write(good)
    res = run(["railfit", "--fit", "s", g, p])
    err = res.stderr.decode()
    t.ok(res.returncode == 1 and err.startswith("railfit: %s: line 1: " % g) and
         len(parse_stream(res.stdout)) == 1,
         "garbage file: reported, the good file still fitted, exit 1", err)
    res = run(["railfit", "--fit", "s", g])
    t.ok(res.returncode == 1 and "no peaks blocks" in res.stderr.decode() and
         res.stdout == b"", "nothing to fit: exit 1, no output",
         res.stderr.decode())

nospeed = peaks("n/ch1", 20.0, [600.0], {"speed_mps": None})
res = run(["railfit", "--fit", "s"], input=nospeed + good)
t.ok(res.returncode == 1 and "record n/ch1: no speed" in res.stderr.decode() and
     len(parse_stream(res.stdout)) == 1,
     "a block without speed: reported, the others fitted, exit 1",
     res.stderr.decode())
wrong = good.split("# rail-stream 1")[1].replace("table: peaks", "table: psd")
res = run(["railfit", "--fit", "s"], input="# rail-stream 1" + wrong + good)
t.ok(res.returncode == 1 and "not a peaks table" in res.stderr.decode(),
     "a psd block: refused, exit 1", res.stderr.decode())
# Peaks far from the predictions of the start: the global stage looks over
# the whole range of real pads, where some s may pair two of them, but none
# places all three within their uncertainty.
far = peaks("far/ch1", 20.0, [430.0, 700.0, 890.0])
res = run(["railfit", "--fit", "s"], input=far)
t.ok(res.returncode == 1 and ("nothing to fit" in res.stderr.decode() or
                              "does not fit" in res.stderr.decode()),
     "no s explains the peaks: exit 1", res.stderr.decode())
res = run(["railfit", "--fit", "eta_s", "--set", "eta_s=0"], input=good)
t.ok(res.returncode == 1 and "start positive" in res.stderr.decode(),
     "a parameter starting at 0 cannot be fitted in logarithms: exit 1",
     res.stderr.decode())
for bad in ([], ["--fit", "frobnicate"], ["--fit", "s,s"], ["--fit", ","],
            ["--fit", "s,EI,GA,kappa,rhoA,rhoI,kc,mw,eta_s"],
            ["--fit", "s", "--fit", "kc"], ["--fit", "s", "--min-eta", "1"],
            ["--fit", "s", "--tolerance", "-1"], ["--fit", "s", "--bogus"],
            ["--fit", "fra_class"], ["--fit", "s", "--set", "s=-1"]):
    res = run(["railfit"] + bad, input=good)
    t.ok(res.returncode == 2 and res.stderr.decode().startswith("railfit: ") and
         res.stdout == b"", "railfit %s: usage error, exit 2" % " ".join(bad),
         res.stderr.decode())

t.done()
