"""The fit in the HTML report says what the text report says (issue 23,
finding 10): under a parameter's row, its other fit when the peaks cannot
tell two apart (railfit's alt_NAME) and the three held parameters it
depends on most (assumes_NAME, sens_NAME_HELD: "assumes rhoA = 60: 1 %
more rhoA moves s by +22 %").  The fit block is written here, with
elasticities of known value, beside a campaign's matches; the lines are
worked out here from those numbers (1 % more of a parameter of elasticity
e moves the fitted value by 1.01^e - 1)."""

import html
import html.parser
import os
import re
import tempfile

import campaign
from railtest import Tap, block_text, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_fit_notes.", dir=os.environ.get("TMPDIR"))
_, matches = campaign.make(d, campaign.PASSES[:2])
# The held parameters in railfit's order (largest elasticity first), four
# of them: the report shows three.
sens = [("rhoA", 20.345302798344502, 60), ("EI", -10.472301067032575,
                                            6420000),
        ("kc", -3.7838762610929333, 2.5e9), ("mw", 0.28136089054148034,
                                              600)]
meta = [("n_records", 2), ("n_paired", 4), ("n_used", 4), ("n_outliers", 1),
        ("residual_rms_hz", 1.5), ("fit_s", 67176126.41887715),
        ("fit_s_lo", 62325641.47782558), ("fit_s_hi", 72404099.71954294),
        ("fit_s_status", "ambiguous"), ("alt_s", 1.93e8),
        ("alt_s_lo", 1.71e8), ("alt_s_hi", 2.2e8)]
meta += [("sens_s_%s" % n, e) for n, e, _ in sens]
meta += [("assumes_s", ",".join(n for n, _, _ in sens))]
meta += [("param_%s" % n, v) for n, _, v in sens]
fit = block_text("fit", "campaign", ["parameter"], [""], [], meta)
src = os.path.join(d, "matches.txt")
with open(src, "wb") as f:
    f.write(matches + fit.encode())

want = ["or s = %.4g (95 %%: %.4g to %.4g): the peaks cannot tell which"
        % (1.93e8, 1.71e8, 2.2e8)]
want += ["assumes %s = %.4g: 1 %% more %s moves s by %+.2g %%"
         % (n, v, n, 100 * (1.01 ** e - 1)) for n, e, v in sens[:3]]
t.ok(want[1] == "assumes rhoA = 60: 1 % more rhoA moves s by +22 %",
     "the expected line, worked by hand for rhoA", want[1])

text = run(["railreport", src], expect=0).stdout.decode()
flat = re.sub(r"\s+", " ", text)
t.ok(all(w in flat for w in want) and "mw" not in flat.split("Fit")[-1],
     "the text report: the other fit and three held parameters under s",
     text.split("Fit")[-1])

out = os.path.join(d, "r.html")
run(["railreport", "-o", out, src], expect=0)


class Rows(html.parser.HTMLParser):
    """The rows of the fit table, each as its cells' texts."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.table, self.rows, self.cell = None, [], None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.table = dict(attrs).get("class")
        if self.table == "fit" and tag == "tr":
            self.rows.append([])
        if self.table == "fit" and tag in ("td", "th"):
            self.cell = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None:
            self.rows[-1].append(self.cell.strip())
            self.cell = None
        if tag == "table":
            self.table = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell += data


p = Rows()
p.feed(open(out, encoding="utf-8").read())
body = p.rows[1:]
t.ok(len(body) == 5 and body[0][:2] == ["s", "67.18"] and
     [r[0] for r in body[1:]] == want and all(len(r) == 1 for r in body[1:]),
     "the HTML fit table: the row of s, then the same four lines as the "
     "text, each a row of its own", body)
t.done()
