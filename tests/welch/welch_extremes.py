"""railwelch at the edges of its numbers (issue 12 findings 5, 10, 11):
a segment longer than the recording is refused before it is allocated
(memory follows the recording, measured as the child's peak RSS); a
segment longer than the first buffer still gives scipy's PSD; samples
whose squares overflow or underflow doubles (--scale 1e200 / 1e-200,
float64 WAV samples of 1e300, CSV cells of +-1e308) are a data error for
their channel only, while a large but representable scale gives scipy's
PSD times its square; --start/--end far beyond any recording are refused
or warned about, with and without --passage."""
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.io.wavfile
from scipy import signal

from railtest import Tap, command, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-extremes-")
os.chdir(tmp)
rng = np.random.default_rng(12)
FS = 10000
x = 0.1 * rng.standard_normal(2 * FS)
scipy.io.wavfile.write("two.wav", FS, x.astype(np.float32))
np.savetxt("two.csv", x, fmt="%.17g")
x32 = x.astype(np.float32).astype(np.float64)


def welch(args, stdin=None):
    p = run(["railwelch"] + args, input=stdin, timeout=120)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


def peak_rss_mb(args):
    """Status, stderr and peak resident memory (MB) of one tool run, in a
    fresh Python so that no earlier child counts."""
    code = ("import resource, subprocess, sys\n"
            "p = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL,"
            " stderr=subprocess.PIPE)\n"
            "sys.stderr.write(p.stderr.decode())\n"
            "print(p.returncode, resource.getrusage("
            "resource.RUSAGE_CHILDREN).ru_maxrss)\n")
    p = subprocess.run([sys.executable, "-c", code] + command(args),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=300)
    st, kb = p.stdout.split()
    return int(st), p.stderr.decode(errors="replace"), int(kb) / 1024


# ---- 5. --nperseg longer than the recording
wrapped = bool(os.environ.get("RAIL_TOOL_WRAPPER"))
for n in (67108864, 1 << 30):
    for src, extra in (("two.wav", []), ("two.csv", ["--rate", "10kHz"])):
        st, err, mb = peak_rss_mb(["railwelch", "--nperseg", str(n)] +
                                  extra + [src])
        want = ("railwelch: %s: shorter than one segment: 20000 samples, "
                "nperseg %d\n" % (src, n))
        t.ok(st == 1 and err == want,
             "--nperseg %d on a 2 s %s: refused, exit 1" % (n, src), err)
        t.ok(wrapped or mb < 150,
             "--nperseg %d on %s: peak memory %.0f MB follows the "
             "recording (< 150 MB), not the segment (%d MB)" %
             (n, src, mb, 8 * n >> 20))
st, out, err = welch(["--nperseg", str(1 << 30), "-"],
                     stdin=open("two.wav", "rb").read())
t.ok(st == 1 and "shorter than one segment: 20000 samples" in err,
     "--nperseg 2^30 on stdin: refused", err)

# A segment longer than the first buffer (65536 samples): the buffer grows
# and the estimate is scipy's, for the mean and for the median.
y = rng.standard_normal(300001)
np.savetxt("long.csv", y, fmt="%.17g")
for avg in ("mean", "median"):
    st, out, err = welch(["--rate", "10kHz", "--nperseg", "100000",
                          "--average", avg, "long.csv"])
    b = parse_stream(out)
    f, p = signal.welch(y, fs=FS, nperseg=100000, average=avg)
    t.ok(st == 0 and len(b) == 1, "nperseg 100000, %s: exit 0" % avg, err)
    if len(b) == 1:
        t.close(b[0].col("psd"), p, 1e-9, "nperseg 100000, %s: scipy's "
                "PSD" % avg, atol=1e-12 * p.max())

# ---- 10. overflow and underflow of the squares
for scale in ("1e200", "1e-200"):
    st, out, err = welch(["--scale", scale, "two.wav"])
    word = "large" if scale == "1e200" else "small"
    t.ok(st == 1 and out == b"" and err.count("\n") == 1 and
         err.startswith("railwelch: two.wav: channel 1: samples of ") and
         "are too %s" % word in err,
         "--scale %s: a data error naming the channel, no PSD" % scale, err)
st, out, err = welch(["--scale", "1e100", "two.wav"])
b = parse_stream(out)
f, p = signal.welch(x32 * 1e100, fs=FS, nperseg=2048)
t.ok(st == 0 and len(b) == 1 and err == "",
     "--scale 1e100: representable, exit 0", err)
if len(b) == 1:
    t.close(b[0].col("psd"), p, 1e-9, "--scale 1e100: scipy's PSD of the "
            "scaled samples")
st, out, err = welch(["--scale", "1e-100", "two.wav"])
b = parse_stream(out)
f, p = signal.welch(x32 * 1e-100, fs=FS, nperseg=2048)
t.ok(st == 0 and len(b) == 1, "--scale 1e-100: representable, exit 0", err)
if len(b) == 1:
    t.close(b[0].col("psd"), p, 1e-9, "--scale 1e-100: scipy's PSD")

# float64 WAV samples near the largest double, one channel of two
two = np.column_stack([x, x * 1e300])
scipy.io.wavfile.write("big64.wav", FS, two)
st, out, err = welch(["big64.wav"])
b = parse_stream(out)
t.ok(st == 1 and len(b) == 1 and b[0].meta.get("channel") == "1" and
     err.startswith("railwelch: big64.wav: channel 2: samples of up to ") and
     err.count("\n") == 1,
     "float64 WAV, channel 2 at 1e300: channel 2 refused, channel 1 written, "
     "exit 1", err)
if len(b) == 1:
    t.close(b[0].col("psd"), signal.welch(x, fs=FS, nperseg=2048)[1], 1e-9,
            "the good channel's PSD is scipy's")
# CSV cells of +-1e308
open("huge.csv", "w").write("".join("%s\n" % ("1e308" if v > 0 else
                                              "-1e308") for v in x))
st, out, err = welch(["--rate", "10kHz", "huge.csv"])
t.ok(st == 1 and out == b"" and
     err.startswith("railwelch: huge.csv: channel 1: samples of up to 1e+308"),
     "CSV of +-1e308: a data error, not a PSD of NaN", err)
for v in parse_stream(out):
    t.ok(np.all(np.isfinite(v.array())), "no non-finite number written")

# ---- 11. --start and --end beyond any recording
for src, extra in (("two.wav", []), ("two.csv", ["--rate", "10kHz"])):
    for opts in (["--start", "1e15"], ["--passage", "--start", "1e15"],
                 ["--start", "1e300"]):
        st, out, err = welch(extra + opts + [src])
        t.ok(st == 1 and out == b"" and
             err.startswith("railwelch: %s: --start " % src) and
             "is beyond the end (2 s)" in err,
             "%s %s: refused as beyond the end" % (" ".join(opts), src), err)
    st, out, err = welch(extra + ["--end", "1e300", src])
    b = parse_stream(out)
    t.ok(st == 0 and len(b) == 1 and
         err == "railwelch: %s: --end 1e+300 s is beyond the end of the "
         "recording (2 s)\n" % src and
         float(b[0].meta["start_s"]) == 0 and
         float(b[0].meta["end_s"]) == 2,
         "--end 1e300 on %s: warned, the whole recording analysed" % src,
         err)
t.done()
