"""railreport says what the campaign says (issue 23 item 10, issue 26 item
11): a record's peak on a fixed wavelength of the campaign is called that
(with the polygon order for a wheel diameter), not "unexplained"; a peak
that a fixed wavelength and an interference prediction both explain gets
both, the one seen in more of the campaign's records first; the fit is in
the units a user reads (MN/m2, GN/m), "1 outlier"; a wavelength's sd
below 0.1 mm is "< 0.1 mm", not "0.0000 m"; an infinite prominence reads
"inf" in a record's line and in the campaign alike.

The campaign: railsynth pass-bys at 50 to 90 km/h over a corrugation of
30 mm (a tone at V / 0.03 m), which at 70 km/h (648 Hz) lies within the
tolerance of the metro's n=3 wheelbase line (656 Hz) and at 90 km/h
(833 Hz) of the n=5 line of its 3.55 m spacing (818 Hz)."""

import math
import os
import re
import subprocess
import tempfile

import h5py
import numpy as np

from campaign import sh_words
from railtest import Tap, block_text, run

t = Tap()
LAM = 0.03
SPEEDS = [50, 60, 70, 80, 90]
WHEEL_D = 0.84


def record_lines(text):
    """{record name: [its peak lines]} of a text report."""
    out, cur = {}, None
    for ln in text.split("\n"):
        if ln and not ln.startswith(" ") and not ln.startswith("Campaign"):
            cur = ln
            out[cur] = []
        elif cur and re.match(r"^ +\d+\.\d +", ln):
            out[cur].append(ln)
        elif cur and ln.startswith(" " * 24) and out[cur]:
            out[cur][-1] += " " + ln.strip()
        elif ln.startswith("Campaign"):
            break
    return out


with tempfile.TemporaryDirectory() as d:
    os.mkdir(os.path.join(d, "runs"))
    store = os.path.join(d, "survey.h5")
    for i, v in enumerate(SPEEDS):
        wav = os.path.join(d, "runs", "p%d.wav" % v)
        run(["railsynth", "-s", str(i + 1), "-d", "12s", "--full-scale", "50",
             "--noise", "0.02:pink", "--passage", "2:10", "--tone",
             "%r:0.5" % (v / 3.6 / LAM), wav], expect=0)
        subprocess.run(" | ".join([
            sh_words(["railwelch", "-q", "--scale", "50", "--meta",
                      "speed=%dkm/h" % v, "-o", store, wav]),
            sh_words(["railpeaks", "--prominence", "6"]),
            sh_words(["railmatch"])]), shell=True, check=True,
            stdout=subprocess.DEVNULL)
    subprocess.run("%s | %s" % (
        sh_words(["railstore", "export", "-a", store, "peaks"]),
        sh_words(["railmatch", "--summary", "--wheel-diameter", "840mm",
                  "-o", store])), shell=True, check=True,
        stdout=subprocess.DEVNULL)

    # What the store holds, read with h5py: each record's peaks, speed,
    # and which were paired.
    lam, paired = {}, {}
    with h5py.File(store, "r") as f:
        for v in SPEEDS:
            g = f["records/runs/p%d/ch1" % v]
            V = float(g.attrs["speed_mps"])
            fr = g["matches/freq_hz"][()]
            ph = g["matches/pred_hz"][()]
            lam[v] = V / fr
            paired[v] = ~np.isnan(ph)
    on_line = {v: np.abs(lam[v] - LAM) / LAM < 0.03 for v in SPEEDS}
    # The campaign's wavelength: every record's peak on it, paired with
    # an interference prediction or not.
    loose = np.concatenate([lam[v][on_line[v]] for v in SPEEDS])
    with h5py.File(store, "r") as f:
        g = f["records/campaign/summary"]
        k2 = np.nonzero(g["kind"][()] == 2)[0]
        n_obs = g["n_observed"][()][k2]

    p = run(["railreport", store])
    text = p.stdout.decode()
    recs = record_lines(text)
    t.ok(p.returncode == 0 and len(recs) == 5 and
         all(on_line[v].sum() == 1 for v in SPEEDS),
         "the report of 5 records, one corrugation peak each", text +
         p.stderr.decode())
    want = "fixed wavelength %.4f m" % loose.mean()
    order = "polygon order %.1f" % (math.pi * WHEEL_D / loose.mean())
    lines = {v: recs.get("runs/p%d/ch1" % v, []) for v in SPEEDS}
    t.ok(all(len(lines[v]) == 1 and want in lines[v][0] and
             order in lines[v][0] and "unexplained" not in lines[v][0]
             for v in SPEEDS),
         "every record's corrugation peak: '%s', '%s' (numpy: mean of V/f "
         "of the peaks on it; pi D / lambda)" % (want, order),
         "\n".join(sum(lines.values(), [])))
    both = [v for v in SPEEDS if paired[v].any()]
    t.ok(70 in both and all(
        re.search(r"fixed wavelength [^;]*; or n=\d interference", lines[v][0])
        for v in both),
         "peaks on the corrugation and an interference line (%s km/h): "
         "both said, the wavelength (seen in %d of 5 records) before the "
         "interference (1 of 5)" % (both, 5),
         "\n".join(lines[v][0] for v in both if lines[v]))
    npaired = sum(int(paired[v].sum()) for v in SPEEDS)
    t.ok(all(re.search(r"1 peak, %d explained, 1 on a fixed wavelength" %
                       int(paired[v].sum()), text) for v in SPEEDS) and
         "Campaign: 5 records, 5 peaks, %d explained, 5 on a fixed "
         "wavelength" % npaired in text,
         "each heading and the campaign count the peaks on a fixed "
         "wavelength")
    t.ok(len(k2) == 1 and n_obs[0] == 5 and
         re.search(r"lambda %.4f m, [^\n]* in 5 of 5 records" % loose.mean(),
                   text),
         "the stored summary (h5py) and the report: the wavelength in 5 of "
         "5 records, the two paired with a prediction too", text)
    sd = np.std(loose, ddof=1)
    sd_text = "< 0.1 mm" if sd < 5e-5 else "%.1f mm" % (1e3 * sd)
    t.ok("lambda %.4f m, sd %s" % (loose.mean(), sd_text) in text and
         "0.0000 m" not in text,
         "the wavelength's sd %.3g m as '%s'" % (sd, sd_text), text)

    # The same in the HTML page.
    page = os.path.join(d, "r.html")
    p = run(["railreport", "-o", page, store])
    html = open(page, encoding="utf-8").read()
    t.ok(p.returncode == 0 and html.count(want) >= 5 and
         "<td>%s</td>" % sd_text.replace("<", "&lt;") in html,
         "the page says it too", p.stderr.decode())

# --- The fit in reading units ------------------------------------------------
COLS = ["freq_hz", "pred_hz", "delta_hz", "order", "spacing_m", "eta_r_mag",
        "amplification", "prominence_db", "level_db", "significant",
        "pred_kind"]
inf, nan = float("inf"), float("nan")


def matches(record, v, prom):
    return block_text("matches", record, COLS, ["1"] * len(COLS),
                      [[655.1, 656.0, -0.9, 3, 2.5, 1e-3, 5.8, prom, 80, 1, 0]],
                      [("speed_mps", repr(v)), ("param_b", "1.25"),
                       ("source", record.split("/")[0] + ".wav")])


fit = ("# rail-stream 1\n# table: fit\n# record: campaign\n"
       "# fit_s: 99060000\n# fit_s_lo: 95700000\n# fit_s_hi: 102500000\n"
       "# fit_s_status: determined\n# fit_kc: 1485000000\n"
       "# fit_kc_lo: 1.41e9\n# fit_kc_hi: 1.56e9\n"
       "# n_used: 21\n# n_paired: 22\n# n_outliers: 1\n"
       "# residual_rms_hz: 2.0\n# columns: freq_hz\n# units: Hz\n")
inp = matches("a/ch1", 16.7, inf) + matches("b/ch1", 22.2, 40.0) + fit
p = run(["railreport"], input=inp)
text = p.stdout.decode()
t.ok(p.returncode == 0 and
     "s = 99.06 MN/m² (95 %: 95.7 to 102.5 MN/m²), determined" in text and
     "kc = 1.485 GN/m (95 %: 1.41 to 1.56 GN/m)" in text,
     "the fit in MN/m² and GN/m", text + p.stderr.decode())
t.ok("21 peaks used of 22 paired, 1 outlier;" in text,
     "'1 outlier', singular", text)
# An infinite prominence (a peak over a PSD of zero): the same word in
# the record's line and in the campaign's mean.
a_line = [ln for ln in text.split("\n") if ln.strip().startswith("655.1")]
t.ok(len(a_line) == 2 and a_line[0].split()[1] == "inf" and
     a_line[1].split()[1] == "40.0" and "656.2 Hz" not in text and
     re.search(r"656\.0 Hz .* 2 of 2 .*; inf dB", text),
     "inf prominence: 'inf' in the record's line and 'inf dB' in the "
     "campaign", text)
with tempfile.TemporaryDirectory() as d:
    page = os.path.join(d, "f.html")
    p = run(["railreport", "-o", page], input=inp)
    html = open(page, encoding="utf-8").read()
    t.ok(p.returncode == 0 and "<td>inf</td>" in html and
         "<td>99.06</td>" in html and "<td class=\"t\">MN/m²</td>" in html and
         "1 outlier;" in html,
         "the page: inf, the fit in MN/m² with its unit, 1 outlier",
         p.stderr.decode())

t.done()
