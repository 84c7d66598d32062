"""railplot -x speed_mps -y freq_hz with --xrange or --yrange that hold no
peak, and -x -y of columns with a --yrange that holds no value: "When no curve has anything to draw, that is an error"
(railplot(1)): exit 1, a message that says so, no picture (the predicted
lines and their labels alone are not one).  Peaks tables of three passes at
50, 60 and 70 km/h, written here as a logger's pipeline writes them."""
import os
import tempfile

import railtest
from railtest import Tap, block_text, run

railtest.plot_suppressions()
t = Tap()
with tempfile.TemporaryDirectory(prefix="plot_empty_range.") as d:
    src = os.path.join(d, "peaks.txt")
    text = ""
    for i, kmh in enumerate((50, 60, 70)):
        # A 30 mm corrugation: f = v / lambda, and a second peak.
        f = kmh / 3.6 / 0.030
        text += block_text("peaks", "pass%d/ch1" % (i + 1),
                           ["freq_hz", "psd"], ["Hz", "m2 s-4 Hz-1"],
                           [(f, 1e-3), (f * 1.7, 2e-4)],
                           [("speed_mps", "%.17g" % (kmh / 3.6)),
                            ("band_lo_hz", "400"), ("band_hi_hz", "1000")])
    open(src, "w").write(text)
    out = os.path.join(d, "e.svg")
    for args, why in ((["--xrange", "200:300"], "--xrange beyond every speed"),
                      (["--yrange", "5000:6000"], "--yrange above every peak"),
                      (["--xrange", "200:300", "--yrange", "5000:6000"],
                       "both")):
        r = run(["railplot", "-o", out, "-x", "speed_mps", "-y", "freq_hz"] +
                args + [src])
        err = r.stderr.decode()
        t.ok(r.returncode == 1 and "nothing to draw" in err and
             err.startswith("railplot: ") and err.count("\n") == 1 and
             not os.path.exists(out),
             "%s: exit 1, one message, no picture" % why,
             (r.returncode, err, os.path.exists(out)))
    # The same data within the ranges: drawn (the check above is not the
    # tool refusing the input).
    r = run(["railplot", "-o", out, "-x", "speed_mps", "-y", "freq_hz",
             "--xrange", "40:80", src])
    t.ok(r.returncode == 0 and os.path.exists(out) and
         "points: 6 " in open(out).read(),
         "--xrange 40:80 holding the six peaks: drawn", r.stderr)
    # An x-y picture of columns: a --yrange above every value.
    os.remove(out)
    xy = os.path.join(d, "sweep.txt")
    open(xy, "w").write(block_text(
        "sweep", "rig/ch1", ["freq_hz", "resp"], ["Hz", "m s-2"],
        [(10.0 + 5 * k, 1e-3 * (10.0 + 5 * k)) for k in range(20)]))
    for args in (["--yrange", "100:200"], ["--logy", "--yrange", "100:200"],
                 ["--yrange", "-5:-1"]):
        r = run(["railplot", "-o", out, "-x", "freq_hz", "-y", "resp"] +
                args + [xy])
        err = r.stderr.decode()
        t.ok(r.returncode == 1 and "nothing to draw" in err and
             err.count("\n") == 1 and not os.path.exists(out),
             "-x freq_hz -y resp %s (values 0.01 to 0.105): exit 1, no "
             "picture" % " ".join(args), (r.returncode, err))
    r = run(["railplot", "-o", out, "-x", "freq_hz", "-y", "resp",
             "--yrange", "0.05:200", xy])
    t.ok(r.returncode == 0 and os.path.exists(out),
         "-x freq_hz -y resp --yrange 0.05:200 (part of the values): drawn",
         r.stderr)
t.done()
