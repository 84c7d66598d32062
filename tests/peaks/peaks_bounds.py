"""A psd block's confidence bounds are checked before railpeaks believes
them (SECURITY.md: a stream is untrusted).  At each row psd_lo and psd_hi
are finite with 0 <= psd_lo <= psd <= psd_hi, or nan (no bound there);
anything else -- inf, a negative bound, an upper bound of 0 or below the
psd, a lower bound above it -- is refused naming the record, the column
and the row, exit 1, instead of a significant column computed from it.

The PSD is written here: a flat floor of 1e-6 with one peak of 1e-4 at
100 Hz, bins of 1 Hz, bounds a factor 2 either side (so the peak, 20 dB
above its bases, is significant: 0.5e-4 > 2e-6)."""

import numpy as np

from railtest import Tap, block_text, parse_stream, run

t = Tap()

f = np.arange(0.0, 201.0)
psd = np.full(f.size, 1e-6)
psd[100] = 1e-4
psd[99] = psd[101] = 1e-5
lo, hi = psd / 2, psd * 2
UNITS = ["Hz", "m2 s-4 Hz-1", "m2 s-4 Hz-1", "m2 s-4 Hz-1"]
META = [("source", "run07.wav"), ("channel", "1"), ("fs_hz", "400")]


def stream(lo, hi):
    return block_text("psd", "run07/ch1", ["freq_hz", "psd", "psd_lo",
                                           "psd_hi"], UNITS,
                      np.column_stack([f, psd, lo, hi]), META)


p = run(["railpeaks", "--band", "10:190"], input=stream(lo, hi))
t.ok(p.returncode == 0, "the unmodified block: exit 0", p.stderr)
pk = parse_stream(p.stdout)
t.ok(len(pk) == 1 and pk[0].array().shape[0] == 1 and
     abs(pk[0].col("freq_hz")[0] - 100) < 0.5 and
     pk[0].col("significant")[0] == 1,
     "one significant peak at 100 Hz", p.stdout.decode()[-400:])

# nan is "no bound at that row": taken, and the peak's significance is
# nan there (railpeaks(1), Significance).
nlo = lo.copy()
nlo[100] = np.nan
p = run(["railpeaks", "--band", "10:190"], input=stream(nlo, hi))
pk = parse_stream(p.stdout)
t.ok(p.returncode == 0 and np.isnan(pk[0].col("significant")[0]),
     "a nan lower bound at the peak: exit 0, significant nan", p.stderr)

ROW = 101  # 1-based row of the peak, 100 Hz
bad = [("psd_lo", np.inf), ("psd_lo", -np.inf), ("psd_lo", -1.0),
       ("psd_lo", 2e-4), ("psd_hi", np.inf), ("psd_hi", 0.0),
       ("psd_hi", -1.0), ("psd_hi", 5e-5)]
for col, v in bad:
    a, b = lo.copy(), hi.copy()
    (a if col == "psd_lo" else b)[ROW - 1] = v
    p = run(["railpeaks", "--band", "10:190"], input=stream(a, b))
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and "record run07/ch1" in err and
         "%s is" % col in err and "row %d" % ROW in err and
         parse_stream(p.stdout) == [],
         "%s %g at the peak: refused, exit 1, record, column and row named"
         % (col, v), "exit %d: %s" % (p.returncode, err))

# A bound on a row of its own, away from any peak, is checked as well.
a = lo.copy()
a[10] = -1e-9
p = run(["railpeaks", "--band", "10:190"], input=stream(a, hi))
t.ok(p.returncode == 1 and "row 11" in p.stderr.decode(),
     "a negative lower bound away from the peak: refused", p.stderr)

t.done()
