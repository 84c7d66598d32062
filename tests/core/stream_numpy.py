"""The stream against numpy: a block written by librail loads with
numpy.loadtxt as is, and random doubles survive the C round trip exactly."""
import subprocess

import numpy as np

from railtest import BUILD, Tap, parse_stream
import os
import io

t = Tap()
cat = os.path.join(BUILD, "tests", "core", "streamcat")
rng = np.random.default_rng(7)
x = np.concatenate([rng.standard_normal(500) * 10.0 ** rng.integers(-300, 300, 500),
                    [0.0, -0.0, 5e-324, 1.7976931348623157e308, np.nan]])
lines = ["# rail-stream 1", "# table: psd", "# record: a/ch1", "# fs_hz: 10000",
         "# columns: freq_hz\tpsd", "# units: Hz\tm2 s-4 Hz-1"]
lines += ["%d\t%r" % (i, float(v)) for i, v in enumerate(x)]
text = "\n".join(lines) + "\n"
p = subprocess.run([cat], input=(text * 2).encode(), stdout=subprocess.PIPE,
                   stderr=subprocess.PIPE)
t.ok(p.returncode == 0, "streamcat reads a two-block stream", p.stderr)
out = p.stdout.decode()
blocks = parse_stream(out)
t.ok(len(blocks) == 2, "two blocks out")
y = blocks[0].col("psd")
same = np.array_equal(x.view(np.uint64)[~np.isnan(x)], y.view(np.uint64)[~np.isnan(y)]) \
    and np.isnan(y[-1])
t.ok(same, "doubles round-trip bit for bit through the C reader and writer")
t.ok(blocks[0].meta.get("fs_hz") == "10000", "metadata carried")
one = out[:out.index("# rail-stream 1", 1)]
arr = np.loadtxt(io.StringIO(one))
t.ok(arr.shape == (len(x), 2), "numpy.loadtxt loads one block as is")
t.ok(np.array_equal(arr[:-1, 1], x[:-1]) and np.isnan(arr[-1, 1]),
     "numpy.loadtxt sees the same numbers")
p = subprocess.run([cat, "junk"], input=b"\x00\x01garbage\n", stdout=subprocess.PIPE,
                   stderr=subprocess.PIPE)
t.ok(p.returncode == 1 and b"junk: line 1" in p.stderr, "garbage is refused with a line number", p.stderr)
t.done()
