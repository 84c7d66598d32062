"""PSDs of different units are never drawn on one axis silently.  A field
campaign: five recordings processed with their scale (PSD in m2 s-4
Hz-1) and one whose full scale was given in volts and no sensitivity (PSD
in V2 Hz-1), all in one store.  Under one "dB re 1 m2 s-4 Hz-1" label the
volt record would sit tens of dB off with no word.

railplot refuses the overlay, the campaign median and the waterfall
(exit 1, no picture, every record named with its unit); --grid, a panel
and an axis per record, draws each in its own unit; the five of one unit
plot as before.  railreport -o x.html draws its campaign pictures of the
five (the majority unit), labelled with that unit, says on the page and
on stderr which record it left out and why, and still shows that record
in its own picture under its own unit."""
import os
import re
import subprocess
import tempfile

import railtest
from railtest import Tap, command, run

railtest.plot_suppressions()
t = Tap()
ACC, VOLT = "m2 s-4 Hz-1", "V2 Hz-1"
with tempfile.TemporaryDirectory(prefix="plot_units.") as d:
    store = os.path.join(d, "survey.h5")
    names = []
    for i in range(6):
        wav = os.path.join(d, "p%d.wav" % i)
        run(["railsynth", "-s", str(i + 1), "-d", "4s", "--full-scale", "50",
             "--noise", "0.02:pink", "--resonance", "656:80:1.5", wav],
            expect=0)
        # p3 as a file processed without its sensitivity: volts.
        scale = ["--full-scale", "5V"] if i == 3 else ["--scale", "50"]
        sh = "%s | %s | %s" % (
            " ".join(command(["railwelch", "-q", "--meta", "speed=%dkm/h" %
                              (50 + 5 * i), "-o", store] + scale + [wav])),
            " ".join(command(["railpeaks"])),
            " ".join(command(["railmatch"])))
        subprocess.run(sh, shell=True, check=True, stdout=subprocess.DEVNULL)
        names.append("p%d/ch1" % i)
    exp = run(["railstore", "export", "-a", store, "psd"], expect=0).stdout
    units = dict(zip(re.findall(rb"^# record: (\S+)$", exp, re.M),
                     [u.split(b"\t")[1].decode() for u in
                      re.findall(rb"^# units: (.*)$", exp, re.M)]))
    t.ok(units == {n.encode(): (VOLT if n == "p3/ch1" else ACC)
                   for n in names},
         "the store: five PSDs in %s, p3's in %s" % (ACC, VOLT), units)

    # Three records overlaid; the six (more than five: their median); the
    # waterfall.  Three records of a unit are named, the rest counted.
    out = os.path.join(d, "x.svg")
    for mode, args, want in (
            ("overlay of p0, p1, p3", [store, "p0/ch1", "p1/ch1", "p3/ch1"],
             "records in %s: p0/ch1, p1/ch1; record in %s: p3/ch1 " %
             (ACC, VOLT)),
            ("median of the six", [store],
             "records in %s: p0/ch1, p1/ch1, p2/ch1 and 2 more; record in "
             "%s: p3/ch1 " % (ACC, VOLT)),
            ("waterfall", ["--waterfall", store],
             "records in %s: p0/ch1, p1/ch1, p2/ch1 and 2 more; record in "
             "%s: p3/ch1 " % (ACC, VOLT))):
        p = run(["railplot", "-o", out] + args)
        err = p.stderr.decode()
        t.ok(p.returncode == 1 and not os.path.exists(out) and
             "records of different PSD units, not drawn on one axis: " +
             want in err,
             "railplot, %s: refused, exit 1, no picture, the records and "
             "their units named" % mode, err)
    out = os.path.join(d, "grid.svg")
    p = run(["railplot", "--grid", "-o", out, store])
    svg = open(out, encoding="utf-8").read() if os.path.exists(out) else ""
    t.ok(p.returncode == 0 and "PSD (dB re 1 %s)" % VOLT in svg and
         "PSD (dB re 1 %s)" % ACC in svg,
         "railplot --grid: drawn, each panel in its own unit", p.stderr)
    out = os.path.join(d, "five.svg")
    p = run(["railplot", "-o", out, store] + [n for n in names
                                              if n != "p3/ch1"])
    t.ok(p.returncode == 0 and os.path.exists(out) and p.stderr == b"",
         "railplot of the five of one unit: drawn, not a word", p.stderr)

    # --- railreport -o x.html ---------------------------------------------
    html = os.path.join(d, "report.html")
    p = run(["railreport", "-o", html, store])
    err = p.stderr.decode()
    page = open(html, encoding="utf-8").read() if os.path.exists(html) \
        else ""
    t.ok(p.returncode == 0 and "show the 5 records whose PSD is in %s" % ACC
         in err and "left out, in another unit: p3/ch1 (%s)" % VOLT in err,
         "railreport: p3 left out of the campaign pictures, said on stderr",
         err)
    t.ok("left out, in another unit: p3/ch1 (%s)" % VOLT in page,
         "... and on the page")
    pics = re.findall(r'<svg\b[^>]*aria-label="([^"]*)"(.*?)</svg>', page,
                      re.S)
    # The report's pictures are railplot's: titled as railplot titles them.
    camp = [body for lab, body in pics if re.match(r"\d+ records$", lab)]
    labels = [lab for lab, _ in pics]
    t.ok("5 records" in labels and camp and
         "PSD (dB re 1 %s)" % ACC in camp[0] and VOLT not in camp[0],
         "the campaign PSD: the 5 records, labelled dB re 1 %s" % ACC,
         labels)
    own = [body for lab, body in pics if lab.split(",")[0] == "p3/ch1"]
    t.ok(own and "PSD (dB re 1 %s)" % VOLT in own[0],
         "p3's own picture: in %s" % VOLT)
t.done()
