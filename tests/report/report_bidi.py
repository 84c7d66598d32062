"""Names that would reorder or control what is shown (issue 26 item 12):
a bidirectional override (U+202E, UAX #9) in a file name reversed the
text of the HTML report's page after it, and C1 controls (U+009B, CSI to a
terminal; U+0085, NEL) reached railstore ls, the text report, the stream's
record line and stderr as they were.  Every C1 control and bidirectional
formatting character (Unicode's Bidi_Control list) and the line and
paragraph separators are shown %XX-escaped wherever text from a user is
shown, and the page isolates each name in a <bdi>.  The layout is checked
in Debian's chromium: the page's own words after a name ("channel",
"km/h") are drawn left to right, measured character by character with
Range.getBoundingClientRect; Python's own %-decoding and unicodedata are
the references."""

import html
import json
import os
import re
import shutil
import subprocess
import tempfile
import unicodedata
from urllib.parse import unquote_to_bytes

import campaign
from railtest import Tap, parse_stream, program, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_bidi.", dir=os.environ.get("TMPDIR"))

# Unicode's Bidi_Control characters, C1 controls, LS and PS.
BIDI = "\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067" \
    "\u2068\u2069"
UNSAFE = set(BIDI) | {chr(c) for c in range(0x80, 0xa0)} | {"\u2028",
                                                            "\u2029"}
# Every character of an explicit bidi class (UAX #9's embeddings,
# overrides and isolates) is in the set, and the marks are format
# characters of their strong class.
EXPLICIT = {"LRE", "RLE", "LRO", "RLO", "PDF", "LRI", "RLI", "FSI", "PDI"}
explicit = {chr(c) for c in range(0x110000)
            if unicodedata.bidirectional(chr(c)) in EXPLICIT}
t.ok(explicit and explicit <= set(BIDI) and
     all(unicodedata.category(c) == "Cf" for c in BIDI) and
     [unicodedata.bidirectional(c) for c in "\u200e\u200f\u061c"] ==
     ["L", "R", "AL"] and
     all(unicodedata.category(chr(c)) == "Cc" for c in range(0x80, 0xa0)),
     "the reference set: unicodedata's explicit bidi classes, the marks, "
     "the C1 controls", sorted(explicit - set(BIDI)))

RLO = "evil\u202eval.wav"          # shows as "evil" + "vaw.lav" reversed
C1 = "csi\u009b31mred\u0085nel"
SEP = "ls\u2028ps\u2029alm\u061crli\u2067x"
HEB = "\u05e9\u05dc\u05d5\u05dd 12"  # Hebrew letters and a number
NAMES = [RLO.replace(".wav", ""), C1, SEP, HEB]
passes = [(n, "%dkm/h" % (50 + 10 * i), [656.0, 520.0])
          for i, n in enumerate(NAMES)]
store, stream = campaign.make(d, passes)


def unsafe_in(text):
    return sorted({"U+%04X" % ord(c) for c in text if c in UNSAFE})


def esc(s):
    """%XX of every byte of each unsafe character, as the tools write."""
    return "".join("".join("%%%02X" % b for b in c.encode()) if c in UNSAFE
                   else c for c in s)


# --- the stream: record lines escaped, values round-trip ----------------
text = stream.decode()
recs = re.findall(r"^# record: (.*)$", text, re.M)
t.ok(not unsafe_in(text) and
     {r.split("/")[1] for r in recs} == {esc(n) for n in NAMES},
     "stream: no unsafe character; record lines with them %XX-escaped",
     (unsafe_in(text), sorted(set(recs))))
srcs = {b.meta["source"] for b in parse_stream(text)}
t.ok(srcs == {os.path.join(d, "runs", n + ".wav") for n in NAMES},
     "stream: a source read back (%-decoded by Python) is the file's "
     "name exactly", sorted(srcs))

wav = os.path.join(d, "runs", RLO)
p = run(["railwelch", "-q", "--scale", "50", wav], expect=0)
recs = re.findall(r"^# record: (.*)$", p.stdout.decode(), re.M)
t.ok(recs == ["evil%E2%80%AEval/ch1"] and not unsafe_in(p.stdout.decode())
     and parse_stream(p.stdout)[0].meta["source"] == wav,
     "stream without a store: the record line escaped, the source exact",
     recs)

# --- railstore ls ----------------------------------------------------------
ls = run(["railstore", "ls", store], expect=0).stdout.decode()
t.ok(not unsafe_in(ls) and
     all(esc(n) in ls for n in NAMES) and HEB in ls,
     "ls: names and sources escaped; Hebrew letters as they are",
     unsafe_in(ls))

# --- the text report ------------------------------------------------------
rep = run(["railreport", store], expect=0).stdout.decode()
t.ok(not unsafe_in(rep) and "runs/evil%E2%80%AEval.wav, channel 1" in rep
     and "csi%C2%9B31mred%C2%85nel" in rep,
     "text report: no unsafe character; shown as %XX", unsafe_in(rep))

# --- stderr ---------------------------------------------------------------
p = run(["railwelch", os.path.join(d, "no\u009b[2Jsuch\u202e.wav")])
err = p.stderr.decode()
t.ok(p.returncode == 1 and not unsafe_in(err) and
     "no%C2%9B[2Jsuch%E2%80%AE.wav" in err,
     "stderr: a file name's C1 control and override as %XX", err)
BAD = ("# rail-stream 1\n# table: psd\n# record: a/ch1\n# columns: "
       "freq_hz\tpsd\n# units: Hz\t1\n1\tx\u202ey\u009b\n")
for tool in ("railpeaks", "railreport"):
    p = run([tool], input=BAD)
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and not unsafe_in(err) and
         "'x%E2%80%AEy%C2%9B' is not a number" in err,
         "%s: a stream's bad cell quoted back escaped" % tool, err)
p = run(["railstore", "export", "--format", "c\u202esv", store, "psd"])
t.ok(p.returncode == 2 and not unsafe_in(p.stderr.decode()) and
     b"'c%E2%80%AEsv'" in p.stderr, "a usage error's argument escaped",
     p.stderr)
p = run(["railstore", "put", store], input="# rail-stream 1\n# table: "
        "summary\n# record: camp\u202eaign\n# columns: x\n# units: 1\n1\n")
t.ok(p.returncode == 1 and b"bidirectional override" in p.stderr and
     not unsafe_in(p.stderr.decode()),
     "a stream's own record name with an override is not stored", p.stderr)

# --- the HTML report ------------------------------------------------------
page_path = os.path.join(d, "report.html")
run(["railreport", "-o", page_path, "--title", "Survey \u202eA\u009b",
     store], expect=0)
page = open(page_path, encoding="utf-8").read()
t.ok(not unsafe_in(page), "HTML: no unsafe character in the page",
     unsafe_in(page))
metas = re.findall(r'<p class="meta">(.*?)</p>', page)
t.ok(len(metas) == len(NAMES) and all(
    re.fullmatch(r"<bdi>[^<]+</bdi>, channel <bdi>1</bdi>, [0-9.]+ km/h", m)
    for m in metas) and all("<h3><bdi>" in page for _ in NAMES) and
     "<h1><bdi>" in page,
     "HTML: each source, channel, record name and the title in a <bdi>",
     metas)
t.ok(any(html.unescape(m).startswith("<bdi>" + os.path.join(
    d, "runs", HEB + ".wav").replace("%", "%25")) for m in metas),
     "HTML: the Hebrew name as it is", metas)

# The page's layout, as chromium draws it: a copy of the page with a
# script that measures each character of the page's own words.
PROBE = """<script>
function order(p, word) {
  var out = [];
  var w = document.createTreeWalker(p, NodeFilter.SHOW_TEXT);
  for (var n = w.nextNode(); n; n = w.nextNode()) {
    if (n.parentNode.closest('bdi')) continue;
    var i = n.data.indexOf(word);
    if (i < 0) continue;
    var xs = [];
    for (var k = 0; k < word.length; k++) {
      if (word[k] == ' ') continue;
      var r = document.createRange();
      r.setStart(n, i + k); r.setEnd(n, i + k + 1);
      xs.push(r.getBoundingClientRect().left);
    }
    out.push(xs);
  }
  return out;
}
var res = [];
document.querySelectorAll('p.meta').forEach(function (p) {
  var ps = order(p, 'channel'), pk = order(p, 'km/h');
  var b = p.querySelector('bdi');
  res.push({text: p.textContent, channel: ps, kmh: pk,
            name_left: b ? b.getBoundingClientRect().left : null});
});
var pre = document.createElement('pre');
pre.id = 'probe';
pre.textContent = JSON.stringify(res);
document.body.appendChild(pre);
</script>"""
# In a real browser: without chromium this fails with its package, not skips.
exe = program("chromium")
probe = os.path.join(d, "probe.html")
with open(probe, "w", encoding="utf-8") as f:
    f.write(page.replace("</body>", PROBE + "</body>"))
prof = tempfile.mkdtemp(prefix="chromium.", dir=d)
p = subprocess.run(
    [exe, "--headless", "--no-sandbox", "--disable-gpu",
     "--disable-quic", "--no-first-run",
     "--disable-background-networking", "--disable-component-update",
     "--disable-sync", "--user-data-dir=" + prof,
     "--window-size=1100,1600", "--dump-dom", "file://" + probe],
    stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=240)
shutil.rmtree(prof, ignore_errors=True)
m = re.search(r'<pre id="probe">(.*?)</pre>', p.stdout.decode())
res = json.loads(html.unescape(m.group(1))) if m else []

def ltr(runs):
    return runs and all(len(x) > 1 and
                        all(a < b for a, b in zip(x, x[1:]))
                        for x in runs)

t.ok(len(res) == len(NAMES) and
     all(ltr(r["channel"]) and ltr(r["kmh"]) and
         (r["name_left"] is None or r["channel"][0][0] > r["name_left"])
         for r in res),
     "chromium: 'channel' and 'km/h' after every name drawn left to "
     "right, right of the name", res if res else p.stderr[-500:])
t.done()
