"""Bad input to railwelch: each case gives 'railwelch: FILE: message' (or a
usage message) and the documented exit status, never a crash or output
that looks valid; one bad file among good ones does not stop the others."""
import os
import tempfile

import numpy as np
import scipy.io.wavfile

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-bad-")


def path(name):
    return os.path.join(tmp, name)


rng = np.random.default_rng(3)
good = path("good.wav")
scipy.io.wavfile.write(good, 1000, (rng.standard_normal(5000) * 0.1).astype(np.float32))
data = open(good, "rb").read()
open(path("truncated.wav"), "wb").write(data[:len(data) // 3])
open(path("header.wav"), "wb").write(data[:30])
open(path("empty.wav"), "wb").close()
open(path("garbage.wav"), "wb").write(rng.integers(0, 256, 3000, dtype=np.uint8).tobytes())
x = (rng.standard_normal(5000) * 0.1).astype(np.float32)
x[1234] = np.nan
scipy.io.wavfile.write(path("nan.wav"), 1000, x)
scipy.io.wavfile.write(path("short.wav"), 1000, x[:100])
with open(path("badcell.csv"), "w") as f:
    f.write("t,a\n0,1\n0.001,2\n0.002,x3\n")
with open(path("nan.csv"), "w") as f:
    f.write("a\n1\n2\n3\nnan\n")
with open(path("cells.csv"), "w") as f:
    # (With a header: header-less "1,2" rows also read as decimal commas,
    # which is refused as ambiguous; see welch_text_exact.py.)
    f.write("a,b\n1,2\n3,4\n5\n")
with open(path("irregular.csv"), "w") as f:
    f.write("time,a\n")
    for i in range(3000):
        f.write("%.6f,%g\n" % (i * 0.001 + (0.0005 if i >= 2500 else 0), i % 7))
with open(path("norate.csv"), "w") as f:
    f.write("a,b\n" + "1,2\n" * 3000)
with open(path("longline.csv"), "w") as f:
    f.write("1," * (5 << 20) + "1\n")

cases = [
    # (description, args, stdin, exit status, text in stderr)
    ("missing file", [path("nosuch.wav")], None, 1, "nosuch.wav: No such file"),
    ("empty file", [path("empty.wav")], None, 1, "empty.wav: empty file"),
    ("truncated WAV", [path("truncated.wav")], None, 1, "truncated.wav: truncated"),
    ("header only", [path("header.wav")], None, 1, "header.wav: not a sound file"),
    ("garbage file", [path("garbage.wav")], None, 1, "garbage.wav: not a sound file"),
    ("a directory", [tmp], None, 1, "is a directory"),
    ("binary junk on stdin", ["-"], bytes(rng.integers(0, 256, 5000, dtype=np.uint8)),
     1, "railwelch: stdin: not a sound file"),
    ("empty stdin", [], b"", 1, "railwelch: stdin: empty input"),
    ("bad cell", [path("badcell.csv")], None, 1,
     "badcell.csv: line 4, column 2: 'x3' is not a number"),
    ("NaN in text", ["--rate", "1000", path("nan.csv")], None, 1,
     "nan.csv: line 5, column 1: NaN sample"),
    ("missing cell", ["--rate", "1000", path("cells.csv")], None, 1,
     "cells.csv: line 4: 1 cells, expected 2"),
    ("NaN in a float WAV", [path("nan.wav")], None, 1,
     "nan.wav: channel 1: NaN at sample 1234 (t = 1.234000 s)"),
    ("irregular time column", [path("irregular.csv")], None, 1,
     "irregular.csv: line 2502: time column not evenly spaced"),
    ("no rate", [path("norate.csv")], None, 1, "norate.csv: no sample rate"),
    ("shorter than one segment", [path("short.wav")], None, 1,
     "short.wav: shorter than one segment: 100 samples, nperseg 2048"),
    ("10 MB line", ["--rate", "1", path("longline.csv")], None, 1,
     "longline.csv: line 1: longer than"),
    ("no such channel", ["-c", "2", good], None, 1, "good.wav: no channel 2"),
    ("start beyond the end", ["--start", "9", good], None, 1, "beyond the end"),
    ("nperseg 0", ["--nperseg", "0", good], None, 2, "--nperseg"),
    ("noverlap >= nperseg", ["--nperseg", "64", "--noverlap", "64", good], None,
     2, "--noverlap 64 must be less than --nperseg 64"),
    ("nfft < nperseg", ["--nperseg", "64", "--nfft", "32", good], None, 2, "--nfft"),
    ("unknown window", ["--window", "hanningg", good], None, 2, "unknown window"),
    ("window without its parameter", ["--window", "kaiser", good], None, 2,
     "needs a parameter"),
    ("unknown option", ["--frobnicate", good], None, 2, "railwelch: "),
    ("bad detrend", ["--detrend", "quadratic", good], None, 2, "--detrend"),
    ("bad confidence", ["--confidence", "1.5", good], None, 2, "--confidence"),
    ("bad quantity", ["--rate", "10kg", good], None, 2, "--rate"),
    ("--meta without =", ["--meta", "speed", good], None, 2, "--meta"),
    ("--meta of an own key", ["--meta", "fs_hz=3", good], None, 2, "a key written by railwelch"),
    ("--meta speed not a speed", ["--meta", "speed=3kg", good], None, 2, "speed"),
    ("scale count", ["-c", "1", "--scale", "1,2", good], None, 2, "--scale"),
]
for desc, args, stdin, status, text in cases:
    p = run(["railwelch"] + args, input=stdin, timeout=60)
    err = p.stderr.decode(errors="replace")
    ok = p.returncode == status and text in err and p.stdout == b""
    if status == 1:
        ok = ok and err.startswith("railwelch: ") and err.count("\n") == 1
    t.ok(ok, "%s: exit %d, %r" % (desc, p.returncode, err.strip()[:150]),
         "expected exit %d and %r" % (status, text))

# One bad file among good ones: the others are still processed, exit 1.
# (Two good files: one file given twice is read once, railwelch(1).)
good2 = path("good2.wav")
scipy.io.wavfile.write(good2, 1000, (rng.standard_normal(5000) *
                                     0.1).astype(np.float32))
p = run(["railwelch", "-q", good, path("garbage.wav"), good2])
blocks = parse_stream(p.stdout)
err = p.stderr.decode()
t.ok(p.returncode == 1 and len(blocks) == 2 and
     err.strip() == "railwelch: %s: not a sound file or a text table "
     "(libsndfile: Format not recognised.)" % path("garbage.wav"),
     "a bad file among good ones: two blocks, one message, exit 1", err)
# Warnings: a clipped, offset recording.
y = np.clip(np.sin(np.arange(20000) * 0.3) * 1.5, -1, 1) + 0.0
scipy.io.wavfile.write(path("clip.wav"), 1000, (y * 32767).astype(np.int16))
p = run(["railwelch", path("clip.wav")], expect=0)
t.ok(b"channel 1: clipped (" in p.stderr, "clipping is warned about: %s" %
     p.stderr.decode().strip())
p = run(["railwelch", "-q", path("clip.wav")], expect=0)
t.ok(p.stderr == b"", "-q silences warnings")
scipy.io.wavfile.write(path("dc.wav"), 1000,
                       (0.3 + 0.01 * rng.standard_normal(5000)).astype(np.float32))
p = run(["railwelch", path("dc.wav")], expect=0)
t.ok(b"DC offset 0.3" in p.stderr, "a DC offset is warned about: %s" %
     p.stderr.decode().strip())
p = run(["railwelch", "--help"], expect=0)
t.ok(b"usage: railwelch" in p.stdout and p.stderr == b"", "--help to stdout, exit 0")
p = run(["railwelch", "-V"], expect=0)
t.ok(p.stdout.startswith(b"railwelch (railtools) "), "-V")
t.done()
