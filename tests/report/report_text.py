"""railreport's text on a campaign with known peaks (campaign.py): each
peak of each record and its explanation, checked against the store read by
h5py; the campaign summary against what the recordings were made of; lines
of at most 100 columns, records in a stable order, --record, the same
report from the store and from the stream, and the errors."""

import os
import re
import tempfile

import h5py
import numpy as np

import campaign
from railtest import Tap, block_text, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_text.", dir=os.environ.get("TMPDIR"))
store, stream = campaign.make(d)
names = ["runs/%s/ch1" % p[0] for p in campaign.PASSES]

p = run(["railreport", store], expect=0)
text = p.stdout.decode()
lines = text.split("\n")
t.ok(p.stderr == b"" and all(len(x) <= 100 for x in lines),
     "every line at most 100 columns", max(lines, key=len))
heads = [x for x in lines if x.startswith("runs/")]
t.ok(heads == names, "one section per record, in order", heads)

# Each record's section: its peaks, as h5py reads the matches.
sections = text.split("\n\n")
ok, why = True, []
with h5py.File(store, "r") as f:
    for name, (_, speed, res) in zip(names, campaign.PASSES):
        sec = [s for s in sections if s.startswith(name + "\n")][0]
        m = f["records/" + name + "/matches"]
        rows = [x for x in sec.split("\n") if re.match(r"^ +\d+\.\d ", x)]
        fr, ph = m["freq_hz"][()], m["pred_hz"][()]
        if len(rows) != len(fr):
            ok = False
            why.append("%s: %d rows, %d peaks" % (name, len(rows), len(fr)))
            continue
        kmh = float(speed.replace("km/h", ""))
        if "%.1f km/h" % kmh not in sec:
            ok, _ = False, why.append("%s: no speed %s" % (name, speed))
        for row, i in zip(rows, range(len(fr))):
            cells = row.split()
            ok &= float(cells[0]) == round(fr[i], 1)
            ok &= float(cells[1]) == round(m["prominence_db"][i], 1)
            ok &= cells[2] == ("yes" if m["significant"][i] == 1 else "no")
            if np.isnan(ph[i]):
                ok &= row.endswith("unexplained")
                # The recordings' unexplained resonance.
                ok &= abs(fr[i] - campaign.UNEXPLAINED) < 5
                continue
            order, spacing = campaign.EXPLAINED[min(
                campaign.EXPLAINED, key=lambda r: abs(r - fr[i]))]
            want = "n=%d interference of the %.2f m %s, predicted %.1f Hz, " \
                "x%.1f" % (order, spacing, "wheelbase" if spacing == 2.5
                           else "spacing", ph[i], 1 / (1 - m["eta_r_mag"][i]))
            if not row.endswith(want):
                ok = False
                why.append("%r does not end in %r" % (row, want))
t.ok(ok, "each peak: frequency, prominence, significance and explanation "
     "(n, spacing, predicted, 1/(1-|eta_r|)) as stored", "\n".join(why))

# The summary: what the recordings were made of.
summ = text.split("Campaign:")[1]
t.ok(summ.startswith(" 4 records, 9 peaks, 6 explained"),
     "summary: 4 records, 9 peaks (2 + 3 + 2 + 2), 6 explained",
     summ.split("\n")[0])


def seen(f0):
    m = re.search(r"^ +(%d\.\d) Hz +n=\d+ .*? (\d+) of (\d+) " % int(f0),
                  summ, re.M)
    return m and (int(m.group(2)), int(m.group(3)))


n656 = sum(656.0 in p[2] for p in campaign.PASSES)
n598 = sum(598.0 in p[2] for p in campaign.PASSES)
n520 = sum(520.0 in p[2] for p in campaign.PASSES)
t.ok(seen(656) == (n656, 4) and seen(597) == (n598, 4),
     "summary: the wheelbase's n=3 seen in 4 of 4, the car gap's n=4 in 2 "
     "of 4", "%s %s" % (seen(656), seen(597)))
t.ok(seen(403) == (0, 4) and seen(966) == (0, 4) and "not seen" in summ,
     "summary: predictions never seen are listed, 0 of 4")
un = re.findall(r"^ +(\d+\.\d) Hz, sd \d+\.\d Hz in (\d+) of (\d+) records", summ,
                re.M)
t.ok(len(un) == 1 and abs(float(un[0][0]) - 520) < 3 and
     un[0][1:] == (str(n520), "4"),
     "summary: the recurring unexplained peak near 520 Hz, in 3 of 4", un)

# The same report from the stream: railstore export of every table.
ex = run(["railstore", "export", "-a", store], expect=0).stdout
t.ok(run(["railreport"], input=ex, expect=0).stdout.decode() == text,
     "the same report from the exported stream (stdin) as from the store")
# A stream in another order gives the same report (stable order).
from railtest import parse_stream  # noqa: E402
blocks = ex.decode().split("# rail-stream 1\n")[1:]
rev = "".join("# rail-stream 1\n" + b for b in reversed(blocks))
t.ok(run(["railreport", "-"], input=rev, expect=0).stdout.decode() == text,
     "records in reverse order in the stream: the same report")
# The railmatch stream alone (no psd): the same peaks and summary.
t.ok(run(["railreport"], input=stream, expect=0).stdout.decode() == text,
     "railmatch's stream alone: the same report")

# A stream without predictions tables (railmatch before they existed):
# the same records, and the summary of the predictions the peaks met.
old = "".join("# rail-stream 1\n" + b for b in blocks
              if "# table: predictions\n" not in b)
p = run(["railreport"], input=old, expect=0)
o2 = p.stdout.decode()
t.ok(o2 == text, "without predictions tables (the prediction_N strings of "
     "the matches): the same report", o2.split("Campaign:")[1])
# Without those strings either: the predictions the peaks met.
bare = re.sub(r"# (prediction_\d+|n_predictions): [^\n]*\n", "", old)
o3 = run(["railreport"], input=bare, expect=0).stdout.decode()
t.ok(o3.split("Campaign:")[0] == text.split("Campaign:")[0] and
     re.search(r"656\.0 Hz +n=3 .* 4 of 4", o3) and "403.3" not in o3,
     "with neither: the same records, the summary of the predictions met",
     o3.split("Campaign:")[1])
# --record GLOB: those records, and a summary of them alone.
p = run(["railreport", "--record", "runs/pass0[12]/*", store], expect=0)
s2 = p.stdout.decode()
t.ok([x for x in s2.split("\n") if x.startswith("runs/")] == names[:2] and
     "Campaign: 2 records, 5 peaks, 3 explained" in s2 and
     re.search(r"656\.\d Hz +n=3 .* 2 of 2", s2) is not None,
     "--record GLOB: two records and their own summary", s2)
p = run(["railreport", "-r", "runs/pass01/*", "-r", "*pass04*", store],
        expect=0)
t.ok([x for x in p.stdout.decode().split("\n") if x.startswith("runs/")] ==
     [names[0], names[3]], "-r twice: either pattern")

# A record name longer than a line: broken over lines of 100 columns.
long = "site-" + "x" * 150 + "/ch1"
pk = block_text("peaks", long, ["freq_hz", "prominence_db", "level_db",
                                "significant"], ["Hz", "dB", "dB", "1"],
                [[656.0, 12.0, -20.0, 1.0], [712.3, 7.0, -30.0, 0.0]],
                meta=[("band_lo_hz", "400"), ("band_hi_hz", "1000"),
                      ("df_hz", "5"), ("speed_mps", "16.6")])
mt = run(["railmatch"], input=pk, expect=0).stdout
p = run(["railreport"], input=mt, expect=0)
out = p.stdout.decode().split("\n")
t.ok(all(len(x) <= 100 for x in out) and
     "".join(x.strip() for x in out[:3]).startswith(long),
     "a 159-character record name: broken over lines of at most 100 columns",
     "\n".join(out[:4]))
t.ok(any(x.rstrip().endswith("no  unexplained") and "712.3" in x
         for x in out), "a peak that is not significant: 'no'")
# A heading longer than a line breaks between its parts, not inside one;
# a long name of folders breaks after a '/'.
src = "/data/messkampagne-2026/viadukt-nord/gleis-1/" + \
    "zugdurchfahrt_001_mikrofon_links.flac"
deep = "/".join(["campaign-2026-viaduct-north"] * 4) + "/pass001/ch1"
pk2 = pk.replace("# record: " + long, "# record: " + deep).replace(
    "# band_lo_hz", "# source: %s\n# channel: 1\n# band_lo_hz" % src)
out = run(["railreport"], input=run(["railmatch"], input=pk2,
                                    expect=0).stdout,
          expect=0).stdout.decode().split("\n")
head = out[:out.index("") if "" in out else 6]
t.ok(all(len(x) <= 100 for x in head) and
     not any(x.lstrip().startswith((",", ";")) for x in head) and
     any("2 peaks, 1 explained" in x for x in head) and
     head[0].endswith("/") and "".join(x.strip() for x in head).startswith(
         deep) and any(x.strip() == src + ", channel 1, 59.8 km/h;" or
                       x.strip().startswith(src) for x in head),
     "a long heading breaks between its parts, a long name after a '/'",
     "\n".join(head))

# Errors.
psd_only = run(["railstore", "export", store, names[0], "psd"],
               expect=0).stdout
for args, inp, code, msg in (
        ([], psd_only, 1, "railreport: no matches table"),
        ([os.path.join(d, "nosuch")], None, 1,
         "railreport: %s: No such file" % os.path.join(d, "nosuch")),
        (["-r", "nomatch*", store], None, 1,
         "railreport: %s: no record matches --record 'nomatch*'" % store),
        ([], b"garbage\n", 1, "railreport: -: line 1"),
        (["--title", "x", store], None, 2, "--title"),
        (["--bogus"], None, 2, "unknown option '--bogus'"),
        (["-r"], None, 2, "needs an argument")):
    p = run(["railreport"] + args, input=inp)
    err = p.stderr.decode()
    t.ok(p.returncode == code and err.startswith("railreport: ") and
         msg.replace("railreport: ", "") in err.split("\n")[0] and
         p.stdout == b"", "railreport %s: exit %d, %r" %
         (" ".join(args), code, msg), p.stderr.decode())
# No input could be read: its error alone, not a second line "no matches
# table in the input" after it.
for args, inp in (([os.path.join(d, "nosuch.h5")], None),
                  ([os.path.join(d, "nosuch"), os.path.join(d, "nosuch2")],
                   None), ([], b"garbage\n")):
    p = run(["railreport"] + args, input=inp)
    lines = p.stderr.decode().splitlines()
    t.ok(p.returncode == 1 and len(lines) == max(1, len(args)) and
         "no matches table" not in p.stderr.decode(),
         "railreport %s, nothing readable: exit 1, only the error(s) of the "
         "input(s)" % (" ".join(args) or "-"), p.stderr.decode())
# One bad file among good ones: the others reported, exit 1.
good = os.path.join(d, "m.stream")
open(good, "wb").write(stream)
p = run(["railreport", os.path.join(d, "nosuch"), good])
t.ok(p.returncode == 1 and p.stdout.decode() == text,
     "a missing file among others: said, the rest reported, exit 1")
t.done()
