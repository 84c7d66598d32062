"""railwelch refuses every lossy encoding libsndfile decodes (Vorbis and
Opus in Ogg, MP3, GSM 6.10, the ADPCMs, u-law and A-law), from a file or
from stdin, with one 'railwelch: FILE: CODEC audio is lossy, ...' line
and exit 1, while the other files of the run are still processed; the
lossless codecs (FLAC, ALAC, DWVW) are read, and their PSD agrees with
scipy's on the 16-bit samples written.  railwelch(1) names every refused
encoding.  The files are written by welch_helper through libsndfile; a
codec this libsndfile cannot write is skipped."""
import os
import re
import subprocess
import tempfile

import numpy as np
from scipy import signal

from railtest import BUILD, SRC, Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-lossy-")
os.chdir(tmp)
helper = os.path.join(BUILD, "tests", "welch", "welch_helper")
FS = 48000              # Opus takes 8, 12, 16, 24 or 48 kHz
rng = np.random.default_rng(23)
n = 3 * FS
x = (0.3 * np.sin(2 * np.pi * 1000 * np.arange(n) / FS) +
     0.05 * rng.standard_normal(n))


def write(fmt, name):
    p = subprocess.run([helper, "write", fmt, name, str(FS), "1"],
                       input=x.astype("<f8").tobytes(),
                       stderr=subprocess.PIPE)
    return p.returncode


def welch(args, stdin=None):
    p = run(["railwelch", "--nperseg", "8192"] + args, input=stdin,
            timeout=60)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


LOSSY = [("vorbis", "a.ogg", "Vorbis"), ("opus", "a.opus", "Opus"),
         ("mp3", "a.mp3", "MPEG Layer III (MP3)"),
         ("gsm610", "gsm.wav", "GSM 6.10"),
         ("ima-adpcm", "ima.wav", "IMA ADPCM"),
         ("ms-adpcm", "ms.wav", "Microsoft ADPCM"),
         ("g721", "g721.au", "G.721 ADPCM"),
         ("g723-24", "g723-24.au", "G.723 ADPCM"),
         ("g723-40", "g723-40.au", "G.723 ADPCM"),
         ("ulaw", "ulaw.wav", "u-law"), ("alaw", "alaw.wav", "A-law")]
good, good2 = "good.wav", "good2.wav"
for g in (good, good2):  # two files: one file named twice is read once
    subprocess.run([helper, "write", "wav16", g, str(FS), "1"],
                   input=np.round(x * 32767).astype("<f8").tobytes(), check=True)

for fmt, name, codec in LOSSY:
    rc = write(fmt, name)
    if rc == 3:
        print("ok %d - # SKIP libsndfile cannot write %s" % (t.n + 1, fmt))
        t.n += 1
        continue
    if not t.ok(rc == 0, "%s: written by libsndfile" % fmt):
        continue
    want = ("railwelch: %s: %s audio is lossy, not a measurement format: "
            "convert the recording to WAV or FLAC\n" % (name, codec))
    st, out, err = welch([name])
    t.ok(st == 1 and out == b"" and err == want,
         "%s: refused, exit 1, one message naming %s" % (fmt, codec), err)
    st, out, err = welch(["-"], stdin=open(name, "rb").read())
    t.ok(st == 1 and out == b"" and
         err == want.replace(name, "stdin", 1),
         "%s on stdin: refused the same way" % fmt, err)
    st, out, err = welch([good, name, good2])
    b = parse_stream(out)
    t.ok(st == 1 and len(b) == 2 and err == want,
         "%s between two good files: they are processed, exit 1" % fmt, err)

# The lossless codecs are read sample for sample: 16-bit values k are
# written exactly, read as k / 32768.
k16 = np.round(x * 32767)
ref = signal.welch(k16 / 32768, fs=FS, nperseg=8192)[1]
for fmt, name in (("flac16", "l.flac"), ("alac16", "l.caf"),
                  ("dwvw16", "l.aiff")):
    p = subprocess.run([helper, "write", fmt, name, str(FS), "1"],
                       input=k16.astype("<f8").tobytes(),
                       stderr=subprocess.PIPE)
    if p.returncode == 3:
        print("ok %d - # SKIP libsndfile cannot write %s" % (t.n + 1, fmt))
        t.n += 1
        continue
    st, out, err = welch(["-q", name])
    b = parse_stream(out)
    if t.ok(p.returncode == 0 and st == 0 and len(b) == 1,
            "%s (lossless): read, exit 0" % fmt, err):
        t.close(b[0].col("psd"), ref, 1e-9, "%s: PSD as scipy's on the "
                "16-bit samples" % fmt, atol=1e-12 * ref.max())

# railwelch(1) says which encodings are refused.
man = subprocess.run(["mandoc", "-Tascii",
                      os.path.join(SRC, "man", "railwelch.1")],
                     stdout=subprocess.PIPE, check=True).stdout.decode()
man = " ".join(re.sub(".\b", "", man).split())
m = re.search(r"Lossy encodings are refused(.*?)convert the recording", man)
t.ok(m is not None, "railwelch(1) has a sentence on lossy encodings")
for word in ("Vorbis", "Opus", "MP3", "GSM 6.10", "IMA ADPCM",
             "Microsoft ADPCM", "OKI/Dialogic ADPCM", "NMS ADPCM", "G.721",
             "G.723", "u-law", "A-law"):
    t.ok(m is not None and word in m.group(1),
         "railwelch(1) names %s among the refused encodings" % word)

t.done()
