"""Peaks on a campaign's fixed wavelength are drawn as such, not as
"unexplained" (issue 23, finding 10): a campaign made by railsynth
--corrugation 0.05 m at six speeds (50 to 100 km/h: V / 0.05 m = 278 to
556 Hz), with a resonance the model explains (656 Hz, n = 3 of the 2.5 m
wheelbase) and one it does not (520 Hz).  At 70 km/h the corrugation
(389 Hz) also meets the n = 2 wheelbase line, and railmatch pairs it with
that; the campaign has the wavelength in every record and that line in
one, so the wavelength comes first.

In railplot -x speed_mps -y freq_hz's SVG and in the HTML report's speed
picture, every corrugation peak is a fixed-wavelength marker (the green of
the fixed-wavelength line, its tip "fixed wavelength 0.0500 m"), none an
unexplained one; the counts of each kind are those of the stored matches
read with h5py against the known wavelength.  A record's PSD (railplot
STORE RECORD, the report's record picture, railplot of a stream with the
summary) tells the three kinds apart in its markers and legend."""

import os
import re
import subprocess
import tempfile

import h5py
import numpy as np

import svgread
import railtest
from campaign import sh_words
from railtest import Tap, run

t = Tap()
railtest.plot_suppressions()
d = tempfile.mkdtemp(prefix="report_wavelength_peaks.",
                     dir=os.environ.get("TMPDIR"))
LAMBDA = 0.05
SPEEDS = [50, 60, 70, 80, 90, 100]      # km/h
store = os.path.join(d, "survey.h5")
for v in SPEEDS:
    wav = os.path.join(d, "p%d.wav" % v)
    run(["railsynth", "-s", str(v), "-d", "12s", "--full-scale", "100",
         "--noise", "0.02:pink", "--passage", "2:10", "--speed", "%dkm/h" % v,
         "--corrugation", "%gm:2um" % LAMBDA, "--resonance", "656:80:1.5",
         "--resonance", "520:80:1.5", wav], expect=0)
    sh = " | ".join([
        sh_words(["railwelch", "-q", "--scale", "100", "--meta",
                  "speed=%dkm/h" % v, "-o", store, wav]),
        sh_words(["railpeaks", "--prominence", "6", "--band", "200:1300"]),
        sh_words(["railmatch"])])
    subprocess.run(sh, shell=True, stdout=subprocess.DEVNULL, check=True)
sh = "%s | %s" % (sh_words(["railstore", "export", "-a", store, "peaks"]),
                  sh_words(["railmatch", "--summary", "-o", store]))
subprocess.run(sh, shell=True, stdout=subprocess.DEVNULL, check=True)

# The reference: the stored matches, by h5py, against V / lambda.
want = {"wl": set(), "ex": set(), "un": set()}
both = set()
with h5py.File(store, "r") as f:
    for v in SPEEDS:
        m = f["records/p%d/ch1/matches" % v]
        fr, ph = m["freq_hz"][()], m["pred_hz"][()]
        for a, b in zip(fr, ph):
            on = abs(a - v / 3.6 / LAMBDA) < 0.01 * a
            key = (v, round(float(a), 2))
            want["wl" if on else "ex" if np.isfinite(b) else "un"].add(key)
            if on and np.isfinite(b):
                both.add(key)
t.ok(len(want["wl"]) == len(SPEEDS) and len(want["un"]) >= 4 and
     len(want["ex"]) >= 4 and len(both) >= 1,
     "the store: a corrugation peak in each of the %d records (%d of them "
     "paired with a prediction), %d explained, %d unexplained" %
     (len(SPEEDS), len(both), len(want["ex"]), len(want["un"])), want)

FILL = {"wl": svgread.WL, "ex": svgread.PEAK, "un": svgread.UNEXP}
TIP = re.compile(r"^([\d.]+) km/h ([\d.]+) Hz: (.*)$")


def kinds(pic):
    """{kind: {(km/h, Hz)}} of the picture's markers, by their fill, and
    {(km/h, Hz): tip}."""
    got, tips = {k: set() for k in FILL}, {}
    for mk in pic.markers:
        m = TIP.match(mk["tip"] or "")
        if not m:
            continue
        key = (int(round(float(m.group(1)))), round(float(m.group(2)), 2))
        tips[key] = m.group(3)
        for k, c in FILL.items():
            if mk["fill"] == c:
                got[k].add(key)
    return got, tips


def near(a, b):
    """The markers' (km/h, Hz) against the stored ones (%.6g in the tip)."""
    return all(any(x[0] == y[0] and abs(x[1] - y[1]) < 0.02 for y in b)
               for x in a) and len(a) == len(b)


def check(who, pic):
    got, tips = kinds(pic)
    for k, what in (("wl", "fixed wavelength"), ("ex", "explained"),
                    ("un", "unexplained")):
        t.ok(near(got[k], want[k]), "%s: the %s peaks drawn as %s (%d)" %
             (who, what, what, len(want[k])),
             "drawn %s, stored %s" % (sorted(got[k]), sorted(want[k])))
    wl_tips = [tips.get(k, "") for k in want["wl"]]
    t.ok(len(tips) > 0 and all(x.startswith("fixed wavelength 0.0500 m")
                               for x in wl_tips) and
         not any("unexplained" in x for x in wl_tips),
         "%s: every corrugation peak's tip says fixed wavelength 0.0500 m" %
         who, wl_tips)
    bt = [tips.get(k, "") for k in both]
    t.ok(bt and all(re.match(r"fixed wavelength 0\.0500 m, or n=2 2\.50 m$",
                             x) for x in bt),
         "%s: the peak also paired with n=2 2.50 m says both, the "
         "wavelength first" % who, bt)
    t.ok("peak, fixed wavelength" in pic.legend and
         "fixed wavelength" in pic.legend,
         "%s: the legend has the fixed-wavelength peaks and line" % who,
         pic.legend)


svg = os.path.join(d, "speed.svg")
run(["railplot", "-x", "speed_mps", "-y", "freq_hz", "-o", svg, store],
    expect=0)
check("railplot", svgread.Picture(open(svg, encoding="utf-8").read()))
page = os.path.join(d, "report.html")
run(["railreport", "-o", page, store], expect=0)
speed = [p for p in svgread.pictures(open(page, encoding="utf-8").read())
         if "Peak frequency against speed" in p.title + p.desc]
t.ok(len(speed) == 1, "the report has one speed picture", len(speed))
if speed:
    check("the report", speed[0])

# A record's PSD: railplot STORE RECORD (which reads the campaign's
# summary too), the same record's picture in the report, and railplot of
# the record's tables with the summary as a stream: its three kinds of
# peak told apart, in the markers and in the legend.
stream = b"".join(run(["railstore", "export", store, "p70/ch1", tab],
                      expect=0).stdout for tab in ("psd", "peaks", "matches"))
stream += run(["railstore", "export", store, "campaign", "summary"],
              expect=0).stdout
one = os.path.join(d, "p70.svg")
run(["railplot", "-o", one, store, "p70/ch1"], expect=0)
two = os.path.join(d, "p70s.svg")
run(["railplot", "-o", two, "-"], input=stream, expect=0)
recs = svgread.records(open(page, encoding="utf-8").read())
f70 = 70 / 3.6 / LAMBDA
for who, pic in (("railplot STORE p70/ch1",
                  svgread.Picture(open(one, encoding="utf-8").read())),
                 ("the report's p70/ch1", recs.get("p70/ch1")),
                 ("railplot of a stream with the summary",
                  svgread.Picture(open(two, encoding="utf-8").read()))):
    fills = []
    for mk in pic.markers if pic else []:
        m = re.match(r"peak ([\d.]+) Hz", mk["tip"] or "")
        if m:
            fills.append((float(m.group(1)), mk["fill"], mk["tip"]))
    ok = len(fills) == 3
    for fr, fill, tip in fills:
        want_fill = svgread.WL if abs(fr - f70) < 0.01 * f70 else \
            svgread.UNEXP if abs(fr - 520) < 10 else \
            svgread.PEAK if abs(fr - 656) < 10 else None
        ok &= fill == want_fill
    ok &= any(abs(fr - f70) < 0.01 * f70 and tip.endswith(
        "fixed wavelength 0.0500 m, or n=2 2.50 m") for fr, _, tip in fills)
    t.ok(ok, "%s: the corrugation (%.0f Hz) green, 'fixed wavelength "
         "0.0500 m, or n=2 2.50 m'; 520 Hz unexplained, 656 Hz explained" %
         (who, f70), fills)
    t.ok(pic is not None and all(x in pic.legend for x in (
        "peak, explained", "peak, unexplained", "peak, fixed wavelength")),
         "%s: the legend tells the three kinds apart" % who,
         pic.legend if pic else None)
t.done()
