"""What railfit takes from its input (issue 26, items 3 and 11): a record
given twice counts once -- the fit and its interval are those of the
record given once, not narrowed by the copy -- and two different blocks
of one name are refused; a block with a peak given twice within it, or
with a freq_sd_hz that is no uncertainty (negative, zero, nan, inf), is
refused with the row named, never silently replaced by df/sqrt(12)."""

import os
import tempfile

import h5py
import numpy as np

from fitmodel import maxima
from railtest import Tap, parse_stream, run

t = Tap()
DF = 10000 / 2048


def peaks(record, V, freqs, sd=None, meta=None):
    m = {"source": record.split("/")[0] + ".wav", "speed_mps": repr(V),
         "band_lo_hz": "400", "band_hi_hz": "1000", "df_hz": repr(DF)}
    m.update(meta or {})
    s = "# rail-stream 1\n# table: peaks\n# record: %s\n" % record
    s += "".join("# %s: %s\n" % kv for kv in m.items())
    if sd is None:
        s += "# columns: freq_hz\n# units: Hz\n"
        return s + "".join("%r\n" % float(f) for f in freqs)
    s += "# columns: freq_hz\tfreq_sd_hz\n# units: Hz\tHz\n"
    return s + "".join("%r\t%s\n" % (float(f), e) for f, e in zip(freqs, sd))


def fit(text, *extra):
    r = run(["railfit", "--fit", "s"] + list(extra), input=text)
    bl = parse_stream(r.stdout) if r.returncode == 0 else []
    return r, (bl[0] if bl else None)


def interval(b):
    return tuple(float(b.meta[k]) for k in ("fit_s", "fit_s_lo", "fit_s_hi"))


rng = np.random.default_rng(26)
speeds = [11.0, 14.5, 19.0, 24.0, 28.0]
true = {V: maxima(V, ("s=45e6",)) for V in speeds}
noisy = {V: true[V] + rng.normal(0, 0.4, len(true[V])) for V in speeds}
blocks = [peaks("p%d/ch1" % i, V, noisy[V]) for i, V in enumerate(speeds)]
once = "".join(blocks)

# --- A record given twice ----------------------------------------------------
r1, b1 = fit(once)
t.ok(b1 is not None and int(b1.meta["n_records"]) == 5,
     "the campaign once: a fit of 5 records", r1.stderr.decode())
for copies in (2, 5):
    r, b = fit(once * copies)
    err = r.stderr.decode()
    t.ok(b is not None and b1 is not None and r.returncode == 0 and
         interval(b) == interval(b1) and int(b.meta["n_records"]) == 5 and
         int(b.meta["n_paired"]) == int(b1.meta["n_paired"]),
         "the campaign given %d times: the same fit %s and 95 %% interval as "
         "once (%s), 5 records" % (copies, interval(b) if b else None,
                                    interval(b1) if b1 else None), err)
    t.ok(err.count("is given twice: counted once") == 5 * (copies - 1) and
         "record p0/ch1: its peaks block is given twice" in err,
         "each copy said on stderr, by record", err)

# The same record name with other numbers: which is the record, railfit
# cannot tell; nothing is fitted.
other = peaks("p0/ch1", speeds[0], noisy[speeds[0]] + 2.0)
r, b = fit(once + other)
err = r.stderr.decode()
t.ok(r.returncode == 1 and r.stdout == b"" and
     "two different peaks blocks named p0/ch1" in err and "no fit" in err,
     "another peaks block of a name read before: exit 1, no fit, the record "
     "named", err)
other = peaks("p0/ch1", speeds[0], noisy[speeds[0]], meta={"source": "b.wav"})
r, b = fit(once + other)
err = r.stderr.decode()
t.ok(r.returncode == 1 and "of p0.wav and of b.wav" in err,
     "the same numbers from another source: refused, both sources named", err)
other = peaks("p0/ch1", 12.5, noisy[speeds[0]])
r, b = fit(once + other)
t.ok(r.returncode == 1 and r.stdout == b"",
     "the same peaks at another speed: refused", r.stderr.decode())

# --- A peak given twice within a block ---------------------------------------
f = list(noisy[speeds[2]])
dup = peaks("p2/ch1", speeds[2], f[:2] + [f[1]] + f[2:])
r, b = fit("".join(blocks[:2]) + dup + "".join(blocks[3:]))
err = r.stderr.decode()
t.ok(r.returncode == 1 and "record p2/ch1: rows 2 and 3 have the same "
     "freq_hz %r" % f[1] in err and
     (b is None or int(b.meta["n_records"]) == 4),
     "a row given twice in a block: the block refused, rows named", err)

# ... and then the record's corrected block: the corrected one is fitted
# (the fit of the campaign once), not refused as another block of the name.
r = run(["railfit", "--fit", "s"],
        input="".join(blocks[:2]) + dup + "".join(blocks[2:]))
b = (parse_stream(r.stdout) or [None])[0]
err = r.stderr.decode()
t.ok(r.returncode == 1 and "rows 2 and 3 have the same freq_hz" in err and
     "two different" not in err and b is not None and b1 is not None and
     int(b.meta["n_records"]) == 5 and interval(b) == interval(b1),
     "a refused block, then its record's corrected one: the fit of the "
     "campaign once (%s)" % (interval(b) if b else None,), err)
nospeed = "".join(ln + "\n" for ln in blocks[2].splitlines()
                  if not ln.startswith("# speed_mps"))
r = run(["railfit", "--fit", "s"],
        input="".join(blocks[:2]) + nospeed + "".join(blocks[2:]))
b = (parse_stream(r.stdout) or [None])[0]
err = r.stderr.decode()
t.ok(r.returncode == 1 and "speed" in err and "two different" not in err
     and b is not None and b1 is not None and
     int(b.meta["n_records"]) == 5 and interval(b) == interval(b1),
     "a block without a speed, then the corrected one: the fit of the "
     "campaign once", err)

# --- freq_sd_hz that is no uncertainty ---------------------------------------
for bad in ("-0.5", "0", "nan", "inf"):
    sd = ["0.4"] * len(noisy[speeds[1]])
    sd[1] = bad
    blk = peaks("p1/ch1", speeds[1], noisy[speeds[1]], sd=sd)
    r, b = fit(blocks[0] + blk + "".join(blocks[2:]))
    err = r.stderr.decode()
    t.ok(r.returncode == 1 and "record p1/ch1: freq_sd_hz is " in err and
         "at row 2: not a positive, finite uncertainty" in err and
         (b is None or int(b.meta["n_records"]) == 4),
         "freq_sd_hz %s: the block refused with its row, exit 1" % bad, err)
# A good uncertainty is used as given: sd 0.4 Hz on every peak.
sd = [["0.4"] * len(noisy[V]) for V in speeds]
r, b = fit("".join(peaks("p%d/ch1" % i, V, noisy[V], sd=sd[i])
                   for i, V in enumerate(speeds)))
t.ok(r.returncode == 0 and b is not None and len(b.rows) > 0 and
     np.all(b.col("freq_sd_hz") == 0.4),
     "positive freq_sd_hz: fitted with it as given, exit 0",
     r.stderr.decode())

# A record without peaks in its band, its block with a freq_sd_hz column
# and no row (railpeaks writes one so): counted, nothing read from it (the
# copy of its empty column was a memcpy from NULL, which UBSan stops).
empty = peaks("p5/ch1", 21.0, [], sd=[])
r, b = fit("".join(peaks("p%d/ch1" % i, V, noisy[V], sd=sd[i])
                   for i, V in enumerate(speeds)) + empty)
t.ok(r.returncode == 0 and b is not None and
     int(b.meta["n_records"]) == len(speeds) + 1 and
     "runtime error" not in r.stderr.decode(),
     "a peaks block with freq_sd_hz and no row: counted, exit 0",
     r.stderr.decode())

# --- Storing is a choice (issue 23 item 10) -----------------------------------
# A stream that names a store (railwelch -o upstream) does not make every
# trial fit replace the stored one: only -o stores.
with tempfile.TemporaryDirectory() as d:
    st = os.path.join(d, "survey.h5")
    r = run(["railfit", "--fit", "s", "-o", st], input=once)
    with h5py.File(st, "r") as f:
        kept = dict(f["records/campaign/fit"].attrs)
    named = once.replace("# speed_mps", "# store: %s\n# speed_mps" % st)
    r2 = run(["railfit", "--fit", "s,EI"], input=named)
    with h5py.File(st, "r") as f:
        now = dict(f["records/campaign/fit"].attrs)
    t.ok(r.returncode == 0 and r2.returncode == 0 and
         "fit_EI" not in now and now.get("fit_s") == kept.get("fit_s") and
         "the fit is not stored (to keep it as the campaign's fit: -o" in
         r2.stderr.decode() and parse_stream(r2.stdout)[0].meta.get("store")
         == st,
         "a trial fit of s,EI on a stream naming the store: the stored fit "
         "of s kept (h5py), and said", r2.stderr.decode())
    r3 = run(["railfit", "--fit", "s,EI", "--no-store"], input=named)
    t.ok(r3.returncode == 0 and r3.stderr == b"",
         "--no-store: not a word", r3.stderr.decode())
    r4 = run(["railfit", "--fit", "s,EI", "-o", st], input=named)
    with h5py.File(st, "r") as f:
        now = dict(f["records/campaign/fit"].attrs)
    t.ok(r4.returncode == 0 and "fit_EI" in now,
         "-o STORE: that fit becomes the stored one", r4.stderr.decode())

t.done()
