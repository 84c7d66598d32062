"""railpeaks' data and usage errors: a PSD that cannot be one (inf,
negative or nan values, frequencies that are negative, not finite or do not
increase) is reported for its block only, in the form 'railpeaks: FILE:
record R: ...', exit 1; a zero PSD is legal; --prominence takes dB;
--output is --store."""

import math
import os
import tempfile

from railtest import Tap, parse_stream, run

t = Tap()
N = 96
DF = 12.5


def psd_block(record, f, p):
    lines = ["# rail-stream 1", "# table: psd", "# record: " + record,
             "# columns: freq_hz\tpsd", "# units: Hz\tm2 s-4 Hz-1"]
    lines += ["%r\t%r" % (float(a), float(b)) for a, b in zip(f, p)]
    return "\n".join(lines) + "\n"


# A resonance at 700 Hz on a flat floor: one clear peak in 400:1000 Hz.
F = [i * DF for i in range(N)]
P = [1e-6 + 1e-4 / (1 + ((f - 700) / 10) ** 2) for f in F]
good = psd_block("good/ch1", F, P)
d = tempfile.mkdtemp(prefix="peaks-cli-")


def write(name, text):
    path = os.path.join(d, name)
    with open(path, "w") as fh:
        fh.write(text)
    return path


ref = parse_stream(run(["railpeaks"], input=good, expect=0).stdout)[0]
t.ok(len(ref.rows) == 1 and abs(ref.col("freq_hz")[0] - 700) < DF,
     "the test PSD has its peak at 700 Hz")

# --- Bad PSD values: the block refused, the next one processed --------------
for desc, val, shown in (("inf", math.inf, "inf"), ("-inf", -math.inf, "-inf"),
                         ("negative", -1e-6, "-1e-06"),
                         ("nan", math.nan, "nan")):
    p = list(P)
    p[65] = val
    path = write("bad-%s.psd" % desc, psd_block("a/ch1", F, p) + good)
    r = run(["railpeaks", path])
    err = r.stderr.decode()
    bl = parse_stream(r.stdout)
    t.ok(r.returncode == 1 and err == "railpeaks: %s: record a/ch1: psd at "
         "812.5 Hz is %s (row 66)\n" % (path, shown) and
         [b.record for b in bl] == ["good/ch1"] and repr(bl[0].rows) == repr(ref.rows),
         "psd %s: 'railpeaks: FILE: record R: psd at 812.5 Hz is %s', the "
         "good block still processed, exit 1" % (desc, shown), err)
    t.ok(all(math.isfinite(v) for b in bl for v in b.col("prominence_db")),
         "psd %s: no infinite prominence in the output" % desc)

# --- Bad frequency columns ---------------------------------------------------
cases = [("negative", [f - 100 for f in F], "freq_hz is -100 at row 1"),
         ("nan", [math.nan] + F[1:], "freq_hz is nan at row 1"),
         ("inf", F[:-1] + [math.inf], "freq_hz is inf at row %d" % N),
         ("swapped", F[:3] + [F[4], F[3]] + F[5:],
          "freq_hz does not increase at row 5"),
         ("repeated", F[:10] + [F[9]] + F[11:],
          "freq_hz does not increase at row 11"),
         ("decreasing", F[::-1], "freq_hz does not increase at row 2")]
for desc, f, msg in cases:
    path = write("freq-%s.psd" % desc, psd_block("a/ch1", f, P) + good)
    r = run(["railpeaks", path])
    err = r.stderr.decode()
    t.ok(r.returncode == 1 and err.startswith("railpeaks: %s: record a/ch1: %s"
                                              % (path, msg)) and
         err.count(path) == 1 and
         [b.record for b in parse_stream(r.stdout)] == ["good/ch1"],
         "freq_hz %s: '%s', exit 1, the good block still processed" % (desc, msg),
         err)

# --- A zero PSD is legal (-inf dB, as scipy) ---------------------------------
p = list(P)
p[20] = 0.0
r = run(["railpeaks"], input=psd_block("z/ch1", F, p))
t.ok(r.returncode == 0 and r.stderr == b"" and
     len(parse_stream(r.stdout)[0].rows) == 1, "a zero PSD bin: accepted",
     r.stderr.decode())

# --- --prominence takes dB -----------------------------------------------------
for arg in ("3", "3dB", "3 dB"):
    r = run(["railpeaks", "--prominence", arg], input=good, expect=0)
    b = parse_stream(r.stdout)[0]
    t.ok(b.meta["min_prominence_db"] == "3" and repr(b.rows) == repr(ref.rows),
         "--prominence %s: 3 dB" % arg)
for arg in ("3Hz", "3 m", "dB", "x"):
    r = run(["railpeaks", "-p", arg], input=good)
    err = r.stderr.decode()
    t.ok(r.returncode == 2 and err.startswith("railpeaks: --prominence: ") and
         "dB" in err.splitlines()[0] and "expected 1" not in err,
         "-p %s: usage error that says --prominence takes dB" % arg, err)

# --- --output is a synonym of --store ----------------------------------------
st = os.path.join(d, "s.h5")
r = run(["railpeaks", "--output", st], input=good)
bl = parse_stream(r.stdout)
t.ok(len(bl) == 1 and bl[0].meta.get("store") == st, "--output STORE names the "
     "store, as -o and --store do", r.stderr.decode())
r = run(["railpeaks", "--output", st, "--no-store"], input=good)
t.ok(r.returncode == 2, "--output with --no-store: usage error")
t.done()
