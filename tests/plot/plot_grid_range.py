"""railplot --grid: every panel has its own y axis in its record's unit,
its range by the rule of a record drawn alone (railplot(1)): the bottom a
whole 10 dB at least 3 dB under the data, the top the data's highest plus
1 dB and 8 % of the range, up to a whole 5 dB.  Records in two units, and
records of one unit 30 dB apart, each get the range worked here from
their own values (numpy), the same as when each is drawn alone."""
import os
import re
import tempfile
import xml.etree.ElementTree as ET

import numpy as np

import railtest
from railtest import Tap, block_text, run

railtest.plot_suppressions()
t = Tap()
NS = "{http://www.w3.org/2000/svg}"


def expected(psd):
    db = 10 * np.log10(psd)
    lo = 10 * np.floor((db.min() - 3) / 10)
    top = db.max() + 1
    return lo, 5 * np.ceil((top + 0.08 * (top - lo)) / 5)


def ranges(path):
    desc = ET.parse(path).getroot().find(NS + "desc").text
    return [(float(a), float(b)) for a, b in
            re.findall(r"y range: (-?[\d.]+) to (-?[\d.]+) dB", desc)]


f = np.arange(5.0, 2000.0, 5.0)
# A falling spectrum with a resonance at 650 Hz (no peaks table, no
# predictions: nothing but the data sets the range).
shape = 1.0 / (1 + (f / 300.0) ** 2) + 4.0 / (1 + ((f - 650) / 20.0) ** 2)
with tempfile.TemporaryDirectory(prefix="plot_grid_range.") as d:
    for case, recs in (
            ("two units", [("acc/ch1", "m2 s-4 Hz-1", 3e-3 * shape),
                           ("volt/ch1", "V2 Hz-1", 2e-8 * shape)]),
            ("one unit, 30 dB apart", [("quiet/ch1", "m2 s-4 Hz-1",
                                        1e-4 * shape),
                                       ("loud/ch1", "m2 s-4 Hz-1",
                                        1e-1 * shape)])):
        src = os.path.join(d, "in.txt")
        open(src, "w").write("".join(
            block_text("psd", name, ["freq_hz", "psd"], ["Hz", unit],
                       np.column_stack([f, p]),
                       [("sample_rate_hz", "8000")])
            for name, unit, p in recs))
        out = os.path.join(d, "g.svg")
        run(["railplot", "-o", out, "--grid", src], expect=0)
        got = ranges(out)
        want = [expected(p) for _, _, p in recs]
        t.ok(len(got) == len(want) and
             all(np.allclose(g, w) for g, w in zip(got, want)),
             "--grid, %s: each panel's y range from its own data" % case,
             "got %s, want %s" % (got, want))
        alone = []
        for name, _, _ in recs:
            one = os.path.join(d, "one.svg")
            sel = os.path.join(d, "sel.txt")
            open(sel, "w").write(block_text(
                "psd", name, ["freq_hz", "psd"], ["Hz", dict(
                    (n, u) for n, u, _ in recs)[name]],
                np.column_stack([f, dict((n, p) for n, _, p in recs)[name]]),
                [("sample_rate_hz", "8000")]))
            run(["railplot", "-o", one, sel], expect=0)
            alone += ranges(one)
        t.ok(got == alone, "--grid, %s: each panel as its record alone" % case,
             "grid %s, alone %s" % (got, alone))
t.done()
