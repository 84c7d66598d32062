"""Frequencies no model can be evaluated at (issue 12 finding 6): a
predict band below the floor RAIL_PREDICT_MIN_HZ (0.1 Hz) is refused
instead of turning a NaN phase into an integer (undefined behaviour, an
empty table with exit 0); a band that starts below the floor gives the
same predictions as one starting at 0; a reflection that is not finite
(eta at 1e-300 Hz) and forces that overflow there are an error, not
rows of NaN; railsynth's harmonic
count is range-checked before it becomes an int."""
import os
import tempfile

from railtest import Tap, parse_stream, run

t = Tap()
os.chdir(tempfile.mkdtemp(prefix="predict-band-"))
BASE = ["railmodel", "predict", "--spacing", "2.5m", "--speed", "60km/h"]


def rm(args):
    p = run(args, timeout=120)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


for band in ("1e-300:1e-299", "0:0.09", "0.01:0.05"):
    st, out, err = rm(BASE + ["--band", band])
    t.ok(st == 2 and out == b"" and err.startswith(
        "railmodel: --band: %s: predictions start at 0.1 Hz\n" % band),
         "--band %s: a usage error below the floor, the band as given, "
         "exit 2 as above the ceiling" % band, err)

st0, out0, err0 = rm(BASE + ["--band", "0:1000"])
st1, out1, err1 = rm(BASE + ["--band", "1e-300:1000"])
b0, b1 = parse_stream(out0), parse_stream(out1)
t.ok(st0 == 0 and st1 == 0 and len(b0) == 1 and len(b1) == 1 and
     len(b0[0].rows) > 0, "--band 0:1000 and 1e-300:1000: exit 0",
     err0 + err1)
if len(b0) == 1 and len(b1) == 1:
    t.ok(b0[0].rows == b1[0].rows,
         "a band from 1e-300 Hz predicts what one from 0 Hz does "
         "(%d rows)" % len(b0[0].rows))

st, out, err = rm(["railmodel", "eta", "--speed", "60km/h", "--spacing",
                   "2.5m", "--freq", "1e-300,1e-299"])
t.ok(st == 1 and "the reflection is not finite at 1e-300 Hz" in err,
     "eta at 1e-300 Hz: an error, not rows of NaN", err)

st, out, err = rm(["railmodel", "forces", "--speed", "60km/h", "--freq",
                   "1e-300,1e-299"])
t.ok(st == 1 and out == b"" and "1e-300 Hz: the forces are not finite" in err,
     "forces at 1e-300 Hz: an error, not rows of NaN with exit 0", err)

st, out, err = rm(["railsynth", "--hum", "0.1:50:1e300", "h.csv"])
t.ok(st == 2 and err.startswith("railsynth: --hum: N must be a whole "
                                "number from 1 to 1000"),
     "railsynth --hum with 1e300 harmonics: a usage error", err)
t.done()
