"""railwelch --meta-file: which row is whose.

- Issue 26.6: the usual layout runs/pNNN/run.wav, every row with the same
  base name, named by path four ways (as given, "./", through "..",
  absolute) in shuffled order: each of 300 recordings gets its own row's
  speed (the log is now matched through an index of base names with one
  realpath per row and per recording; bench/metafile measures the time).
- Issue 26.15: a log typed composed (NFC) names files whose names macOS
  wrote decomposed (NFD), in Latin, Greek, Cyrillic, Vietnamese and
  Hangul; the normal forms come from Python's unicodedata.
- Issue 23.9: a speed column named in German, English or French, with its
  unit in brackets; --meta-speed-column names another; a row that names
  no recording given is warned about, one line naming it, unless most
  rows name none (a job over a part of the campaign)."""
import os
import random
import tempfile
import unicodedata

import numpy as np
import scipy.io.wavfile

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-metafile-match-")
os.chdir(tmp)
rng = np.random.default_rng(8)
fs = 10000
KMH = 1000 / 3600.0
noise = (0.1 * rng.standard_normal(fs // 2)).astype(np.float32)


def wav(path):
    if os.path.dirname(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
    scipy.io.wavfile.write(path, fs, noise)


def welch(args, quiet=True):
    p = run(["railwelch"] + (["-q"] if quiet else []) +
            ["--nperseg", "1024"] + args, timeout=300)
    return p.returncode, parse_stream(p.stdout), p.stderr.decode()


def speeds(blocks):
    return {b.meta["source"]: float(b.meta.get("speed_mps", "nan"))
            for b in blocks}


# ---- 26.6: one base name in many folders ----
N = 300
files = ["runs/p%03d/run.wav" % i for i in range(N)]
for f in files:
    wav(f)
want = {f: (40 + i) * KMH for i, f in enumerate(files)}
rows = []
for i, f in enumerate(files):
    name = [f, "./" + f, "runs/../" + f, os.path.abspath(f)][i % 4]
    rows.append("%s,%d" % (name, 40 + i))
random.Random(4).shuffle(rows)
with open("log.csv", "w") as fh:
    fh.write("file,speed [km/h]\n" + "\n".join(rows) + "\n")
st, b, err = welch(["--meta-file", "log.csv"] + files, quiet=False)
got = speeds(b)
t.ok(st == 0 and err == "" and len(b) == N, "%d recordings runs/pNNN/run.wav"
     ": exit 0, no warning" % N, err[:500])
t.ok(all(abs(got.get(f, np.nan) - v) < 1e-9 for f, v in want.items()),
     "each runs/pNNN/run.wav has its own row's speed (by path, ./, .., "
     "absolute)", [f for f, v in want.items() if not
                   abs(got.get(f, np.nan) - v) < 1e-9][:5])
# A row by the base name alone names all of them: a usage error.
with open("base.csv", "w") as fh:
    fh.write("file,speed [km/h]\nrun.wav,60\n")
p = run(["railwelch", "--meta-file", "base.csv"] + files[:3])
t.ok(p.returncode == 2 and p.stdout == b"" and p.stderr.decode().startswith(
     "railwelch: --meta-file base.csv: line 2 names both runs/p000/run.wav "
     "and runs/p001/run.wav"), "a base name shared by many: usage error",
     p.stderr)
# ---- 23.9: a row that names no recording given ----
with open("typo.csv", "w") as fh:
    fh.write("file,speed [km/h]\n")
    for i, f in enumerate(files[:20]):
        fh.write("%s,%d\n" % (f.replace("p007", "p07"), 40 + i))
st, b, err = welch(["--meta-file", "typo.csv"] + files[:20], quiet=False)
t.ok(st == 0 and len(b) == 20 and err ==
     "railwelch: typo.csv: line 9: 'runs/p07/run.wav' names none of the "
     "recordings given\n"
     "railwelch: runs/p007/run.wav: no row in the meta-file typo.csv\n",
     "a row naming no recording given: one line naming it", err)
st, b, err = welch(["--meta-file", "log.csv"] + files[:5], quiet=False)
t.ok(st == 0 and len(b) == 5 and err == "",
     "a part of the campaign (5 of %d rows): no warning of the others" % N,
     err[:300])
st, b, err = welch(["--meta-file", "typo.csv"] + files[:20])
t.ok(st == 0 and err == "", "-q: no warning", err)

# ---- 26.15: composed log, decomposed file names ----
names = ["Br\u00fccke", "\u00c9vry-Courcouronnes", "\u00c5lesund",
         "\u0160kofja Lo\u0161ka", "\u0398\u03b5\u03c3\u03c3\u03b1\u03bb"
         "\u03bf\u03bd\u03af\u03ba\u03b7", "\u0419\u043e\u0448\u043a"
         "\u0430\u0440-\u041e\u043b\u0430", "Vi\u1ec7t Tr\u00ec",
         "\ud55c\uad6d\ucca0\ub3c4", "\u1e92\u00ebbr\u00e5 \u01d6"]
nfd_files = []
for i, n in enumerate(names):
    nfd = unicodedata.normalize("NFD", n)
    t.ok(nfd != n, "%s decomposes (%d code points to %d)" % (
         n, len(n), len(nfd)))
    nfd_files.append("mac/%s/p%d.wav" % (nfd, i))
    wav(nfd_files[-1])
    # A decomposed base name too.
    nfd_files.append("mac/%s.wav" % nfd)
    wav(nfd_files[-1])
with open("nfc.csv", "w", encoding="utf-8") as fh:
    fh.write("file,speed [km/h]\n")
    for i, n in enumerate(names):
        fh.write("mac/%s/p%d.wav,%d\n" % (n, i, 50 + i))   # by path
        fh.write("%s,%d\n" % (n, 70 + i))                   # by stem
st, b, err = welch(["--meta-file", "nfc.csv"] + nfd_files, quiet=False)
got = speeds(b)
for i, n in enumerate(names):
    t.ok(abs(got.get(nfd_files[2 * i], np.nan) - (50 + i) * KMH) < 1e-9 and
         abs(got.get(nfd_files[2 * i + 1], np.nan) - (70 + i) * KMH) < 1e-9,
         "%s: the NFC rows name the NFD path and stem" % n,
         (got.get(nfd_files[2 * i]), got.get(nfd_files[2 * i + 1])))
t.ok(st == 0 and err == "", "NFC log, NFD files: no warning", err)
# And the other way round: a decomposed log, composed names.
nfc_files = ["linux/%s.wav" % n for n in names]
for f in nfc_files:
    wav(f)
with open("nfd.csv", "w", encoding="utf-8") as fh:
    fh.write("file,speed [km/h]\n")
    for i, n in enumerate(names):
        fh.write("%s,%d\n" % (unicodedata.normalize(
            "NFD", "./linux/%s.wav" % n), 90 + i))
st, b, err = welch(["--meta-file", "nfd.csv"] + nfc_files, quiet=False)
got = speeds(b)
t.ok(st == 0 and err == "" and all(
     abs(got.get(f, np.nan) - (90 + i) * KMH) < 1e-9
     for i, f in enumerate(nfc_files)), "NFD log, NFC files: each its row",
     (err, got))

# ---- 23.9: the speed column in German, English, French ----
wav("r01.wav")
for hdr, cell, mps in (("Geschwindigkeit [km/h]", "72", 20.0),
                       ("geschwindigkeit (m/s)", "20", 20.0),
                       ("Geschw. [km/h]", "72", 20.0),
                       ("Zuggeschwindigkeit [km/h]", "72", 20.0),
                       ("vitesse [km/h]", "72", 20.0),
                       ("Vitesse", "72 km/h", 20.0),
                       ("v [km/h]", "72", 20.0),
                       ("V [m/s]", "20", 20.0),
                       ("train speed [km/h]", "72", 20.0),
                       ("v_kmh", "72", 20.0)):
    with open("de.csv", "w", encoding="utf-8") as fh:
        fh.write("Datei;%s;Zug\nr01.wav;%s;ICE 3\n" % (hdr, cell))
    st, b, err = welch(["--meta-file", "de.csv", "r01.wav"], quiet=False)
    t.ok(st == 0 and err == "" and len(b) == 1 and
         abs(float(b[0].meta.get("speed_mps", "nan")) - mps) < 1e-9 and
         b[0].meta.get("Zug") == "ICE 3",
         "speed column '%s': speed_mps %g" % (hdr, mps),
         (st, err, b[0].meta if b else None))
# "v" without a speed's unit is not taken for the speed.
with open("v.csv", "w") as fh:
    fh.write("file,v [V],train_type\nr01.wav,3,ICE\n")
st, b, err = welch(["--meta-file", "v.csv", "r01.wav"], quiet=False)
t.ok(st == 0 and len(b) == 1 and b[0].meta.get("v") == "3 V" and
     "speed_mps" not in b[0].meta and "no speed column" in err,
     "'v [V]' is a key, not the speed", (err, b[0].meta if b else None))
# --meta-speed-column names it.
with open("own.csv", "w") as fh:
    fh.write("file,Tempo [km/h],v_soll [km/h]\nr01.wav,72,80\n")
st, b, err = welch(["--meta-file", "own.csv", "--meta-speed-column",
                    "tempo", "r01.wav"], quiet=False)
t.ok(st == 0 and err == "" and len(b) == 1 and
     abs(float(b[0].meta["speed_mps"]) - 20) < 1e-9 and
     b[0].meta.get("v_soll") == "80 km/h",
     "--meta-speed-column tempo: its column gives the speed",
     (err, b[0].meta if b else None))
for args, msg in (
        (["--meta-file", "own.csv", "--meta-speed-column", "speed"],
         "railwelch: --meta-file own.csv: line 1: no column 'speed' "
         "(--meta-speed-column)"),
        (["--meta-speed-column", "tempo"],
         "railwelch: --meta-speed-column needs --meta-file"),
        (["--meta-file", "de.csv", "--meta-speed-column", "Zug"],
         "railwelch: --meta-file de.csv: line 2: speed 'ICE 3' is not a "
         "number")):
    p = run(["railwelch"] + args + ["r01.wav"])
    t.ok(p.returncode == 2 and p.stdout == b"" and
         p.stderr.decode().startswith(msg), " ".join(args) + ": usage error",
         p.stderr)
with open("two.csv", "w") as fh:
    fh.write("file,speed [km/h],vitesse [km/h]\nr01.wav,72,72\n")
p = run(["railwelch", "--meta-file", "two.csv", "r01.wav"])
t.ok(p.returncode == 2 and p.stderr.decode().startswith(
     "railwelch: --meta-file two.csv: line 1: columns 2 and 3 ('vitesse "
     "[km/h]') both give the speed; name the one with --meta-speed-column"),
     "two speed columns: usage error naming both", p.stderr)
t.done()
