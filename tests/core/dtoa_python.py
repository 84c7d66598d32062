"""The stream's numbers against Python's repr, which prints the shortest
text that reads back to the same double (David Gay's dtoa, mode 0): on a
sample of a million doubles of every kind, streamcat (the C reader and
writer) must print the very digits repr does, laid out as repr lays them
out (exponent form below 1e-4 and from 1e16), except that a whole number
has no ".0" and -0.0 is "-0".  Also: lib/core/dtoa_table.h is what
lib/core/dtoa_table.py computes with Python's exact integers."""
import os
import subprocess
import sys

import numpy as np

from railtest import BUILD, SRC, Tap

t = Tap()
cat = os.path.join(BUILD, "tests", "core", "streamcat")
rng = np.random.default_rng(20180618)
N = 250000 if os.environ.get("RAIL_TEST_QUICK", "0") not in ("", "0") else 1000000

bits = rng.integers(0, 2**64, N // 4, dtype=np.uint64, endpoint=False)
anybits = bits.view(np.float64)
anybits = anybits[np.isfinite(anybits)]
logu = 10.0 ** rng.uniform(-12, 8, N // 4) * rng.choice([-1.0, 1.0], N // 4)
# Decimals as loggers write them: 1..17 significant digits.
nd = rng.integers(1, 18, N // 4)
mant = (rng.random(N // 4) * 10.0 ** nd).astype(np.int64)
dec = np.array([float("%de%d" % (m, e)) for m, e in
                zip(mant, rng.integers(-25, 25, N // 4))])
# Neighbours of powers of 2 and 10 (the asymmetric intervals), subnormals.
special = []
for k in range(-1074, 1024):
    x = 2.0 ** k
    special += [x, np.nextafter(x, 0), np.nextafter(x, np.inf)]
for k in range(-323, 309):
    special.append(float("1e%d" % k))
special += [float(v) for v in (np.arange(1, 20000) * 5e-324)]
x = np.concatenate([anybits, logu, dec, np.array(special), [0.0, -0.0]])

text = ("# rail-stream 1\n# table: t\n# record: r\n# columns: x\n# units: \n"
        + "\n".join(repr(float(v)) for v in x) + "\n")
p = subprocess.run([cat], input=text.encode(), stdout=subprocess.PIPE,
                   stderr=subprocess.PIPE)
t.ok(p.returncode == 0, "streamcat reads %d numbers" % len(x), p.stderr)
rows = p.stdout.decode().split("\n")[5:-1]
t.ok(len(rows) == len(x), "as many rows out (%d)" % len(rows))


def repr_form(v):
    r = repr(float(v))
    if r == "-0.0":
        return "-0"
    return r[:-2] if r.endswith(".0") else r


want = [repr_form(v) for v in x]
bad = [(w, g) for w, g in zip(want, rows) if w != g]
t.ok(not bad, "every number as Python's repr prints it (%d of %d differ)"
     % (len(bad), len(x)), "first: repr %r, rail %r" % bad[0] if bad else None)
back = np.array([float(g) for g in rows])
t.ok(np.array_equal(back.view(np.uint64), x.view(np.uint64)),
     "every text reads back (float) to the same bits")
ex = {3.55: "3.55", 0.1: "0.1", 9.974192767631532e-09: "9.974192767631532e-09"}
sample = subprocess.run([cat], input=("# rail-stream 1\n# table: t\n# record: r\n"
                        "# columns: x\n# units: \n" + "\n".join(
                            "%.17g" % v for v in ex) + "\n").encode(),
                        stdout=subprocess.PIPE).stdout.decode().split("\n")[5:-1]
t.ok(sample == list(ex.values()), "3.55, 0.1 and 9.974192767631532e-09 as the "
     "issue spells them, from their %.17g text", sample)

gen = subprocess.run([sys.executable, os.path.join(SRC, "lib", "core", "dtoa_table.py")],
                     stdout=subprocess.PIPE, stderr=subprocess.PIPE)
with open(os.path.join(SRC, "lib", "core", "dtoa_table.h")) as f:
    have = f.read()
t.ok(gen.returncode == 0 and gen.stdout.decode() == have,
     "lib/core/dtoa_table.h is what lib/core/dtoa_table.py computes (and its checks "
     "of the log formulas pass)", gen.stderr.decode())
t.done()
