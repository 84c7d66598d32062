"""railplot's axis ranges at the ends of what a double holds: --xrange or
--yrange -1e308:1e308 (its width, 2e308, overflows: the SVG had -nan in
place of every position) is a usage error naming the option, with no
picture written; --log --xrange 1e-300:1e300 (600 decades; log10(hi/lo)
overflowed and ceil(inf) was cast to int) draws an axis whose labelled
decades reach both ends, every position a number; data as wide fails
with a message.  A waterfall with no finite dB in it is an error.  The input is a rail
stream written here."""

import os
import re
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

import railtest
from railtest import Tap, block_text, run

tap = Tap()
railtest.plot_suppressions()
tmp = tempfile.mkdtemp(prefix="plot-ranges-")
NS = "{http://www.w3.org/2000/svg}"
src = os.path.join(tmp, "psd.txt")
f = np.linspace(0, 5000, 101)
with open(src, "w") as fh:
    fh.write(block_text("psd", "r1/ch1", ["freq_hz", "psd"],
                        ["Hz", "m2 s-4 Hz-1"],
                        np.c_[f, 1e-2 * (1 + f / 1000)], [("fs_hz", "10000")]))

for opt in ("--xrange", "--yrange"):
    out = os.path.join(tmp, "wide%s.svg" % opt)
    r = run(["railplot", "-o", out, opt, "-1e308:1e308", src])
    err = r.stderr.decode()
    tap.ok(r.returncode == 2 and err.startswith("railplot: %s" % opt)
           and "wider" in err and not os.path.exists(out),
           "%s -1e308:1e308: a usage error (exit 2) naming the option, "
           "no picture" % opt, "exit %d: %s" % (r.returncode, err))

out = os.path.join(tmp, "decades.svg")
r = run(["railplot", "-o", out, "--log", "--xrange", "1e-300:1e300", src])
text = open(out).read() if r.returncode == 0 else ""
tap.ok(r.returncode == 0 and not re.search(r"nan|inf", text, re.I),
       "--log --xrange 1e-300:1e300: drawn, no NaN or infinity in the SVG",
       "exit %d: %s" % (r.returncode, r.stderr.decode()))
# The labelled decades of the x axis: numbers of the form 1e+N; with 600
# decades on the axis they must reach both ends (within a label's step).
labels = []
if text:
    for t in ET.fromstring(text).iter(NS + "text"):
        m = re.fullmatch(r"1e([+-]\d+)", (t.text or "").strip())
        if m:
            labels.append(int(m.group(1)))
tap.ok(len(labels) >= 4 and min(labels) == -300 and max(labels) >= 300 - 75,
       "the labelled decades span the axis: 1e-300 to near 1e+300",
       "decades labelled: %s" % sorted(labels))

# Data as wide: an x-y picture of a column from -1e308 to 1e308 fails
# (exit 1, a message) rather than draw NaN positions.
wide = os.path.join(tmp, "wide.txt")
with open(wide, "w") as fh:
    fh.write(block_text("t", "r1", ["a", "b"], ["s", "m"],
                        [(-1e308, 1), (1e308, 2)]))
out = os.path.join(tmp, "widedata.svg")
r = run(["railplot", "-o", out, "-x", "a", "-y", "b", wide])
err = r.stderr.decode()
tap.ok(r.returncode == 1 and "wider than a number can hold" in err
       and not os.path.exists(out),
       "-x a -y b of data from -1e308 to 1e308: exit 1 with a message, "
       "no picture", "exit %d: %s" % (r.returncode, err))

# A waterfall of PSDs that are zero everywhere has no finite dB, so no
# colour scale: an error as for fewer than two frequencies (it was a blank
# picture, exit 0, "colour scale: nan-nan dB").
zero = os.path.join(tmp, "zero.txt")
with open(zero, "w") as fh:
    for i in range(3):
        fh.write(block_text("psd", "r%d/ch1" % i, ["freq_hz", "psd"],
                            ["Hz", "m2 s-4 Hz-1"], np.c_[f, np.zeros_like(f)],
                            [("speed_mps", str(10 + i))]))
for ext in ("svg", "png"):
    out = os.path.join(tmp, "zero." + ext)
    r = run(["railplot", "--waterfall", "-o", out, zero])
    err = r.stderr.decode()
    tap.ok(r.returncode == 1 and err.startswith("railplot: ") and
           "no finite PSD in the x range" in err and not os.path.exists(out),
           "--waterfall of PSDs of zeros (%s): exit 1, 'no finite PSD in the "
           "x range', no picture" % ext, "exit %d: %s" % (r.returncode, err))

# A column that no input has: the message is about the inputs, so the
# inputs are named in the "tool: file:" slot (it named the picture,
# "railplot: x.png: no table has the columns ...").
out = os.path.join(tmp, "nosuch.png")
for ins, name in (([src], src), ([src, wide], "%s, %s" % (src, wide)),
                  ([], "-")):
    r = run(["railplot", "-o", out, "-x", "freq_hz", "-y", "nosuch"] + ins,
            input=None if ins else open(src).read())
    err = r.stderr.decode()
    tap.ok(r.returncode == 1 and err == "railplot: %s: no table has the "
           "columns freq_hz and nosuch, nor a metadata entry freq_hz\n" % name
           and not os.path.exists(out),
           "-y nosuch of %d input(s): exit 1, the message under the input "
           "name(s) '%s', not the picture's" % (len(ins), name),
           "exit %d: %s" % (r.returncode, err))
r = run(["railplot", "--waterfall", "-o", out, zero])
err = r.stderr.decode()
tap.ok(r.returncode == 1 and err.startswith("railplot: %s: no finite PSD" %
                                            zero),
       "--waterfall of zeros: the message names the input", err)
tap.done()
