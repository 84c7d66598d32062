"""Bytes that are not UTF-8 in the HTML report: a recording whose file
name is in Latin-1 ("Br\\xfccke.wav": u-umlaut as the one byte 0xFC) and
a PSD whose unit a Latin-1 tool wrote ("(m/s\\xb2)\\xb2/Hz": the superscript
two as the byte 0xB2).  Every picture's SVG is well-formed XML, as
xml.etree reads it, each such byte shown as U+FFFD (REPLACEMENT
CHARACTER), as the controls are; it used to be written as it was, and an
SVG with a byte that is not UTF-8 is not XML.  The whole page is UTF-8."""

import os
import re
import subprocess
import tempfile
import xml.etree.ElementTree as ET

from railtest import Tap, command, run

t = Tap()
d = tempfile.mkdtemp(prefix="report_latin1.", dir=os.environ.get("TMPDIR"))
wav = os.path.join(os.fsencode(d), b"Br\xfccke.wav")
run(["railsynth", "-s", "3", "-d", "12s", "--full-scale", "50", "--noise",
     "0.02:pink", "--passage", "2:10", "--resonance", "656:80:1.5",
     "--resonance", "520:80:1.5", os.fsdecode(wav)], expect=0)
psd = run(["railwelch", "-q", "--scale", "50", "--meta", "speed=60km/h",
           os.fsdecode(wav)], expect=0).stdout
matches = subprocess.run(
    command(["railpeaks"]), input=psd, stdout=subprocess.PIPE,
    check=True).stdout
matches = subprocess.run(
    command(["railmatch"]), input=matches, stdout=subprocess.PIPE,
    check=True).stdout
# The PSD's unit as a Latin-1 tool writes it.
head, sep, rest = psd.partition(b"\n# units: ")
units, nl, body = rest.partition(b"\n")
t.ok(sep and b"m2 s-4 Hz-1" in units, "the PSD block's units line", units)
latin = head + sep + units.replace(b"m2 s-4 Hz-1", b"(m/s\xb2)\xb2/Hz") + \
    nl + body
with open(os.path.join(d, "psd.txt"), "wb") as fh:
    fh.write(latin)
with open(os.path.join(d, "matches.txt"), "wb") as fh:
    fh.write(matches)
out = os.path.join(d, "report.html")
p = run(["railreport", "-o", out, os.path.join(d, "psd.txt"),
         os.path.join(d, "matches.txt")])
t.ok(p.returncode == 0, "railreport -o report.html: exit 0", p.stderr)
page = open(out, "rb").read()
pics = re.findall(rb"<svg\b.*?</svg>", page, re.S)
bad, texts = [], []
for i, s in enumerate(pics):
    try:
        root = ET.fromstring(s)
        texts.extend(root.itertext())
    except ET.ParseError as e:
        bad.append((i, str(e)))
t.ok(len(pics) >= 2 and not bad,
     "each of the %d pictures' SVG is well-formed XML" % len(pics), bad[:3])
t.ok("PSD (dB re 1 (m/s\ufffd)\ufffd/Hz)" in texts,
     "the unit in the PSD's axis label, each byte 0xB2 shown as U+FFFD",
     [x for x in texts if "PSD" in x][:3])
try:
    page.decode("utf-8")
    why = None
except UnicodeDecodeError as e:
    why = str(e)
t.ok(why is None, "the whole page is UTF-8", why)
t.done()
