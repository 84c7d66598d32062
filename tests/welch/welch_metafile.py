"""railwelch --meta-file: a campaign's speed log gives each recording its
own speed and metadata.  A folder of exports (WAV and logger CSV) and a
log whose rows come in another order, naming the recordings by path, by
path relative to the current folder, by base name and by stem; a unit in
the header or in the cell; ';' with decimal commas; TSV.  speed_mps is
checked against the speed converted here, and flows through railpeaks and
railmatch.  The failure paths: a speed without a unit (usage error), a
column railwelch writes itself, a row naming two recordings (usage error),
two rows for one recording (an error of that recording only), a recording
without a row (a warning), --meta overriding the file."""
import os
import tempfile

import numpy as np
import scipy.io.wavfile

from railtest import Tap, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-metafile-")
os.chdir(tmp)
rng = np.random.default_rng(5)
os.makedirs("runs")
os.makedirs("day1")
os.makedirs("day2")
fs = 10000
for name in ["runs/r01.wav", "runs/r02.wav", "runs/r03.wav", "runs/r04.wav",
             "day1/pass.wav", "day2/pass.wav"]:
    x = 0.1 * rng.standard_normal(3 * fs)
    scipy.io.wavfile.write(name, fs, x.astype(np.float32))
with open("runs/r05.csv", "w") as f:
    f.write('"Zeit [s]";"MP2 [m/s\u00b2]"\n')
    for i in range(3 * fs):
        f.write(("%.4f;%.6f\n" % (i / fs, rng.standard_normal())).replace(
            ".", ","))

KMH = 1000 / 3600.0


def welch(args):
    p = run(["railwelch", "-q", "--nperseg", "1024"] + args)
    return p.returncode, parse_stream(p.stdout), p.stderr.decode()


def by_source(blocks):
    return {b.meta["source"]: b for b in blocks}


# ---- rows in any order, named four ways, units in header or cell ----
with open("speeds.csv", "w") as f:
    f.write("# campaign Br\u00fccke 7, 14 May 2024\n")
    f.write("file,speed [km/h],train_name,axles\n")
    f.write("r05.csv,100,S-Bahn 423,16\n")           # base name
    f.write("r03,72 m/s,\"IC, Wagen 5\",\n")         # stem; unit in the cell
    f.write("./runs/r01.wav,60,ICE 3,32\n")          # relative, with ./
    f.write("%s,80,RE 7,\n" % os.path.abspath("runs/r02.wav"))  # absolute
st, b, err = welch(["--meta-file", "speeds.csv", "runs/r01.wav",
                    "runs/r02.wav", "runs/r03.wav", "runs/r05.csv"])
s = by_source(b)
t.ok(st == 0 and err == "" and len(b) == 4, "four recordings, four rows: "
     "exit 0", err)
want = {"runs/r01.wav": 60 * KMH, "runs/r02.wav": 80 * KMH,
        "runs/r03.wav": 72.0, "runs/r05.csv": 100 * KMH}
for src, v in want.items():
    got = float(s[src].meta.get("speed_mps", "nan")) if src in s else None
    t.ok(got is not None and abs(got - v) <= 1e-12 * v,
         "%s: speed_mps %.6g" % (src, v), got)
t.ok(s["runs/r03.wav"].meta.get("train_name") == "IC, Wagen 5" and
     "axles" not in s["runs/r03.wav"].meta and
     s["runs/r01.wav"].meta.get("axles") == "32" and
     s["runs/r05.csv"].meta.get("train_name") == "S-Bahn 423",
     "other columns as metadata; quoted cell with a comma; empty cell sets "
     "nothing", [x.meta for x in b])
# Downstream: railpeaks and railmatch see each speed.
p = run(["railwelch", "-q", "--meta-file", "speeds.csv", "runs/r01.wav",
         "runs/r02.wav"])
p2 = run(["railpeaks"], input=p.stdout)
p3 = run(["railmatch"], input=p2.stdout)
m = [x for x in parse_stream(p3.stdout) if x.table == "matches"]
t.ok(p3.returncode == 0 and [abs(float(x.meta["speed_mps"]) - v) < 1e-9
     for x, v in zip(m, [60 * KMH, 80 * KMH])] == [True, True],
     "railmatch uses each recording's speed", p3.stderr)

# ---- ';' with decimal commas, TSV ----
with open("speeds_semi.csv", "w") as f:
    f.write("Datei;speed [km/h]\nr01.wav;72,5\nr02.wav;\"90,25\"\n")
st, b, err = welch(["--meta-file", "speeds_semi.csv", "runs/r01.wav",
                    "runs/r02.wav"])
t.ok(st == 0 and [round(float(x.meta["speed_mps"]) / KMH, 9) for x in b] ==
     [72.5, 90.25], "';' table, first column, decimal commas", err)
with open("speeds.tsv", "w") as f:
    f.write("speed\tfile\n16.5 m/s\truns/r04.wav\n")
st, b, err = welch(["--meta-file", "speeds.tsv", "runs/r04.wav"])
t.ok(st == 0 and len(b) == 1 and float(b[0].meta["speed_mps"]) == 16.5,
     "TSV with the file column second, unit in the cell", err)

# ---- --meta overrides the file ----
p = run(["railwelch", "--nperseg", "1024", "--meta-file", "speeds.csv",
         "--meta", "speed=90km/h", "--meta", "train_name=X", "runs/r01.wav"])
b = parse_stream(p.stdout)
t.ok(p.returncode == 0 and len(b) == 1 and
     abs(float(b[0].meta["speed_mps"]) - 25) < 1e-12 and
     b[0].meta["train_name"] == "X" and b[0].meta["speed"] == "90km/h" and
     b[0].meta["axles"] == "32", "--meta speed and train_name override the row, "
     "the other columns stay", b[0].meta if b else p.stderr)

# ---- a recording without a row: a warning ----
p = run(["railwelch", "--nperseg", "1024", "--meta-file", "speeds.csv",
         "runs/r01.wav", "runs/r04.wav"])
b = parse_stream(p.stdout)
t.ok(p.returncode == 0 and len(b) == 2 and "speed_mps" not in b[1].meta and
     p.stderr.decode() == "railwelch: runs/r04.wav: no row in the meta-file "
     "speeds.csv\n", "a recording without a row: warned, processed",
     p.stderr)

# ---- usage errors: nothing is processed ----
cases = [
    ("file,speed\nr01.wav,60\n", "line 2: speed '60' has no unit: give a "
     "unit: 60km/h or 16.7m/s"),
    ("file,speed [kg]\nr01.wav,60\n", "line 2: speed:"),
    ("file,fs_hz\nr01.wav,3\n", "column 'fs_hz' is a key written by "
     "railwelch: give the column another name"),
    ("file,sp/eed\nr01.wav,3\n", "column 'sp/eed' is not a metadata key"),
    ("file,speed\n\"r01.wav,60 km/h\n", "line 2: a quote is not closed"),
    ("file,a\nr01.wav,1,2\n", "line 2: 3 cells, the header has 2"),
    # Two file columns (names compared as the file column is found): the
    # last one was used, nothing matched, exit 0.
    ("file;speed [km/h];File\nr01.wav;60;r02.wav\n",
     "line 1: column 'file' twice ('file' and 'File')"),
    # A trailing delimiter: its empty column holds nothing, or it is
    # refused.
    ("file;speed [km/h];\nr01.wav;60;\nr02.wav;70;x\n",
     "line 3: 'x' in column 3, which the header leaves without a name"),
]
for text, msg in cases:
    with open("bad.csv", "w") as f:
        f.write(text)
    p = run(["railwelch", "--meta-file", "bad.csv", "runs/r01.wav"])
    err = p.stderr.decode()
    t.ok(p.returncode == 2 and p.stdout == b"" and
         err.startswith("railwelch: --meta-file bad.csv: ") and msg in err,
         "meta-file %r: usage error" % text.splitlines()[-1], err)
p = run(["railwelch", "--meta-file", "nosuch.csv", "runs/r01.wav"])
t.ok(p.returncode == 2 and b"nosuch.csv: No such file" in p.stderr,
     "a missing meta-file: usage error", p.stderr)
with open("pass.csv", "w") as f:
    f.write("file,speed\npass.wav,50km/h\n")
p = run(["railwelch", "--meta-file", "pass.csv", "day1/pass.wav",
         "day2/pass.wav"])
t.ok(p.returncode == 2 and p.stdout == b"" and p.stderr.decode().startswith(
     "railwelch: --meta-file pass.csv: line 2 names both day1/pass.wav and "
     "day2/pass.wav"), "a row naming two recordings: usage error", p.stderr)

# ---- a delimiter ending every line, as Excel writes a table ----
with open("excel.csv", "wb") as f:
    f.write("file;speed [km/h];train_name;\r\nr01.wav;60;ICE 3;\r\n"
            "r02.wav;72,5;;\r\n".encode("cp1252"))
st, b, err = welch(["--meta-file", "excel.csv", "runs/r01.wav",
                    "runs/r02.wav"])
s = by_source(b)
t.ok(st == 0 and err == "" and len(b) == 2 and
     abs(float(s["runs/r01.wav"].meta["speed_mps"]) - 60 * KMH) < 1e-12 and
     abs(float(s["runs/r02.wav"].meta["speed_mps"]) - 72.5 * KMH) < 1e-12
     and s["runs/r01.wav"].meta.get("train_name") == "ICE 3" and
     "train_name" not in s["runs/r02.wav"].meta,
     "a trailing ';' on every line (Excel): an empty last column, no key",
     (st, err, [x.meta for x in b]))

# ---- two rows for one recording: that recording's error only ----
with open("twice.csv", "w") as f:
    f.write("file,speed\nruns/r01.wav,50km/h\nr02.wav,60km/h\nr01,70km/h\n")
p = run(["railwelch", "--nperseg", "1024", "--meta-file", "twice.csv",
         "runs/r01.wav", "runs/r02.wav"])
b = parse_stream(p.stdout)
t.ok(p.returncode == 1 and [x.meta["source"] for x in b] ==
     ["runs/r02.wav"] and p.stderr.decode() == "railwelch: runs/r01.wav: "
     "lines 2 and 4 of the meta-file both name it\n",
     "two rows for one recording: its error, the other processed", p.stderr)
# ---- the speed column however written; none at all is warned about ----
for hdr, cell, mps in (("Speed (km/h)", "72", 20.0), ("SPEED [km/h]", "72",
                                                       20.0),
                       ("speed_kmh", "72", 20.0), ("speed_mps", "20", 20.0),
                       ("Speed", "36 km/h", 10.0)):
    with open("case.csv", "w") as f:
        f.write("File,%s\nr01.wav,%s\n" % (hdr, cell))
    st, b, err = welch(["--meta-file", "case.csv", "runs/r01.wav"])
    t.ok(st == 0 and err == "" and len(b) == 1 and
         abs(float(b[0].meta.get("speed_mps", "nan")) - mps) < 1e-9 and
         not any(k.lower().startswith("speed_k") or k == "Speed" or
                 k == "SPEED" for k in b[0].meta),
         "speed column '%s': speed_mps %g" % (hdr, mps),
         (st, err, b[0].meta if b else None))
with open("nospeed.csv", "w") as f:
    f.write("file,train_name\nr01.wav,ICE 3\n")
st, b, err = welch(["--meta-file", "nospeed.csv", "runs/r01.wav"])
t.ok(st == 0 and len(b) == 1 and err.startswith(
     "railwelch: nospeed.csv: no speed column") and
     "speed_mps" not in b[0].meta, "a meta-file without a speed column: "
     "a warning", err)
with open("abc.csv", "w") as f:
    f.write("file,speed [m/s]\nr01.wav,abc\n")
p = run(["railwelch", "--meta-file", "abc.csv", "runs/r01.wav"])
t.ok(p.returncode == 2 and p.stderr.decode().startswith(
     "railwelch: --meta-file abc.csv: line 2: speed 'abc' is not a number"),
     "a speed cell that is not a number says so", p.stderr)
# ---- a Latin-1 meta-file (Excel on Windows) is read as UTF-8 ----
with open("latin1.csv", "wb") as f:
    f.write("file;speed [km/h];site\nr01.wav;72;Br\u00fccke 7\n".encode(
        "latin-1"))
st, b, err = welch(["--meta-file", "latin1.csv", "runs/r01.wav"])
t.ok(st == 0 and err == "" and len(b) == 1 and
     b[0].meta.get("site") == "Br\u00fccke 7",
     "a Latin-1 meta-file: its values in UTF-8",
     (st, err, b[0].meta.get("site") if b else None))
t.done()
