"""Record names in a stream are unique per source, and a campaign tool
given one name twice says so (SPEC section 6; issue 26, items 1 and 3).

Two recordings of one file name in two folders (a/run.wav, b/run.wav), as
a logger's day folders make them, processed without a store: railwelch
names their records by their paths (a/run/ch1, b/run/ch1: what -o names
them), and railmatch --summary and railreport count both.  A stream
made before (both blocks "run/ch1"), or two railmatch runs at two speeds
of one record, are refused by railreport, railmatch --summary and railfit
naming the record, instead of keeping whichever came last; a block given
twice (cat x x) counts once, with a word on stderr."""

import os
import subprocess
import tempfile

import h5py

from railtest import Tap, command, parse_stream, run

t = Tap()


def sh(cmds, cwd, input=None):
    """A pipeline of tool commands (lists) in folder cwd."""
    procs, prev = [], subprocess.PIPE if input is not None else None
    for i, c in enumerate(cmds):
        p = subprocess.Popen(command(c), cwd=cwd,
                             stdin=prev if i else (subprocess.PIPE if input
                                                   is not None else None),
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        if i and procs:
            procs[-1].stdout.close()
        procs.append(p)
        prev = p.stdout
    if input is not None:
        procs[0].stdin.write(input)
        procs[0].stdin.close()
    out = procs[-1].stdout.read()
    err = b""
    for p in procs:
        err += p.stderr.read()
        p.wait()
    return [p.returncode for p in procs], out, err.decode()


def synth(path, seed, res):
    run(["railsynth", "-s", str(seed), "-d", "12s", "--full-scale", "50",
         "--noise", "0.02:pink", "--passage", "2:10", "--resonance",
         "%g:80:1.5" % res, path], expect=0)


def raw_blocks(stream):
    """The blocks of a stream as text, in order."""
    return [b"# rail-stream 1\n" + x for x in
            stream.split(b"# rail-stream 1\n")[1:]]


def raw_table(raw):
    return raw.split(b"\n")[1].split(b": ", 1)[1]


def heading_sources(text):
    """The sources of the record headings of a text report."""
    return [ln.split(",")[0].strip() for ln in text.splitlines()
            if ln.startswith("  ") and ", channel " in ln]


with tempfile.TemporaryDirectory() as d:
    for sub in ("a", "b"):
        os.mkdir(os.path.join(d, sub))
    # 656 Hz: the n=3 wheelbase line of the metro at 60 km/h; 598 Hz the
    # n=4 line of its 3.55 m spacing (tests/report/campaign.py).
    synth(os.path.join(d, "a", "run.wav"), 1, 656.0)
    synth(os.path.join(d, "b", "run.wav"), 2, 598.0)
    welch = ["railwelch", "-q", "--scale", "50", "--meta", "speed=60km/h"]

    # --- Without a store: the names a store would give -------------------
    rc, psd, err = sh([welch + ["a/run.wav", "b/run.wav"]], d)
    names = [b.record for b in parse_stream(psd)]
    t.ok(rc == [0] and names == ["a/run/ch1", "b/run/ch1"],
         "railwelch a/run.wav b/run.wav: records %s" % names, err)
    rc, _, err = sh([welch + ["-o", "survey.h5", "a/run.wav", "b/run.wav"]],
                    d)
    with h5py.File(os.path.join(d, "survey.h5"), "r") as f:
        stored = sorted("%s/%s/%s" % (x, y, z) for x in f["records"]
                        for y in f["records"][x]
                        for z in f["records"][x][y])
    t.ok(rc == [0] and stored == names,
         "the same names as the store's (h5py: %s)" % stored, err)
    # A stem of one source alone stays the stem.
    rc, one, err = sh([welch + ["a/run.wav"]], d)
    t.ok([b.record for b in parse_stream(one)] == ["run/ch1"],
         "one source: its stem, run/ch1", err)

    rc, out, err = sh([welch + ["a/run.wav", "b/run.wav"], ["railpeaks"],
                       ["railmatch", "--summary"], ["railreport"]], d)
    text = out.decode()
    t.ok(rc == [0, 0, 0, 0] and "Campaign: 2 records" in text and
         heading_sources(text) == ["a/run.wav", "b/run.wav"],
         "| railpeaks | railmatch --summary | railreport: both records, "
         "a/run.wav and b/run.wav", text + err)
    rc, out, err = sh([welch + ["a/run.wav", "b/run.wav"], ["railpeaks"],
                       ["railmatch", "--summary"]], d)
    summ = [b for b in parse_stream(out) if b.table == "summary"]
    t.ok(len(summ) == 1 and summ[0].meta["n_records"] == "2",
         "railmatch --summary counts 2 records", err)
    peaks_ab = sh([welch + ["a/run.wav", "b/run.wav"], ["railpeaks"]], d)[1]

    # Two files of one stem side by side: still one name; the second is
    # refused, not lost into the first.
    run(["railsynth", "-s", "3", "-d", "3s", "--noise", "0.02",
         os.path.join(d, "a", "run.csv")], expect=0)
    rc, out, err = sh([welch + ["a/run.wav", "a/run.csv"]], d)
    t.ok(rc == [1] and [b.record for b in parse_stream(out)] == ["a/run/ch1"]
         and "a/run.csv: its records would be named like those of "
         "a/run.wav" in err,
         "a/run.wav a/run.csv: the second refused with a message, exit 1", err)

    # --- Streams that name two blocks alike ------------------------------
    # As railwelch made them before: both records "run/ch1".
    old = psd.replace(b"# record: a/run/ch1", b"# record: run/ch1").replace(
        b"# record: b/run/ch1", b"# record: run/ch1")
    old_m = sh([["railpeaks"], ["railmatch"]], d, input=old)[1]
    ob = raw_blocks(old_m)
    for order, inp in (("a, b", old_m), ("b, a", b"".join(ob[2:] + ob[:2]))):
        p = run(["railreport"], input=inp)
        err = p.stderr.decode()
        t.ok(p.returncode == 1 and p.stdout == b"" and
             "two different matches blocks named run/ch1" in err and
             "a/run.wav" in err and "b/run.wav" in err and "no report" in err,
             "railreport, blocks in the order %s: exit 1, no report, the "
             "record and both sources named" % order, err)
    old_p = sh([["railpeaks"]], d, input=old)[1]
    p = run(["railmatch", "--summary"], input=old_p)
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and
         not [b for b in parse_stream(p.stdout) if b.table == "summary"] and
         "two different peaks blocks named run/ch1" in err,
         "railmatch --summary: no summary, exit 1, the record named", err)
    p = run(["railmatch"], input=old_p)
    err = p.stderr.decode()
    ms = [b for b in parse_stream(p.stdout) if b.table == "matches"]
    t.ok(p.returncode == 1 and len(ms) == 2 and
         [b.meta["source"] for b in ms] == ["a/run.wav", "b/run.wav"] and
         "record run/ch1: two different peaks blocks named run/ch1" in err,
         "railmatch without --summary: both matched (nothing lost), said, "
         "exit 1", err)
    p = run(["railmatch"], input=peaks_ab + peaks_ab)
    ms = [b for b in parse_stream(p.stdout) if b.table == "matches"]
    t.ok(p.returncode == 0 and [b.record for b in ms] ==
         ["a/run/ch1", "b/run/ch1"],
         "railmatch of the peaks twice: each record's matches once",
         p.stderr.decode())
    p = run(["railfit", "--fit", "s"], input=old_p)
    t.ok(p.returncode == 1 and p.stdout == b"" and
         "two different peaks blocks named run/ch1" in p.stderr.decode(),
         "railfit: no fit, exit 1", p.stderr.decode())

    # One record matched at two speeds: railreport m60 m100 and the
    # reverse gave two different campaigns.
    pk = sh([welch + ["a/run.wav"], ["railpeaks"]], d)[1]
    for v in ("60km/h", "100km/h"):
        with open(os.path.join(d, "m%s.txt" % v[:-4]), "wb") as fh:
            fh.write(sh([["railmatch", "-s", v]], d, input=pk)[1])
    for files in (["m60.txt", "m100.txt"], ["m100.txt", "m60.txt"]):
        p = run(["railreport"] + [os.path.join(d, x) for x in files])
        err = p.stderr.decode()
        t.ok(p.returncode == 1 and p.stdout == b"" and
             "two different matches blocks named run/ch1, both of "
             "a/run.wav" in err,
             "railreport %s: the record at two speeds refused" %
             " ".join(files), err)

    # --- A block given twice counts once ----------------------------------
    full = sh([["railmatch", "--summary"]], d, input=peaks_ab)[1]
    per = b"".join(x for x in raw_blocks(full) if raw_table(x) != b"summary")
    once = run(["railreport"], input=per)
    twice = run(["railreport"], input=per + per)
    err = twice.stderr.decode()
    t.ok(once.returncode == 0 and twice.returncode == 0 and
         twice.stdout == once.stdout and err.count("\n") == 1 and
         "railreport: -: record a/run/ch1: its matches block and 3 more are "
         "given twice: each counted once" in err,
         "railreport of the stream twice: the report of once, the copies "
         "said in one line", err)
    one = raw_blocks(per)[0]
    p = run(["railreport"], input=per + one)
    t.ok(p.returncode == 0 and p.stdout == once.stdout and
         p.stderr.decode() == "railreport: -: record a/run/ch1: its matches "
         "block is given twice: counted once\n",
         "one block twice: that block named", p.stderr.decode())
    s1 = [x for x in raw_blocks(full) if raw_table(x) == b"summary"]
    p = run(["railmatch", "--summary"], input=peaks_ab * 3)
    s3 = [x for x in raw_blocks(p.stdout) if raw_table(x) == b"summary"]
    t.ok(p.returncode == 0 and len(s3) == 1 and s3 == s1 and
         b"# n_records: 2\n" in s3[0] and
         len([b for b in parse_stream(p.stdout) if b.table == "matches"])
         == 2,
         "railmatch --summary of the peaks three times: 2 records, the "
         "summary of once, each record's matches once", p.stderr.decode())

    # A peak given twice within a block.
    lines = raw_blocks(peaks_ab)[0].split(b"\n")
    row = [i for i, x in enumerate(lines) if x and not x.startswith(b"#")][0]
    dup = b"\n".join(lines[:row + 1] + lines[row:])
    p = run(["railmatch", "--summary"], input=dup)
    err = p.stderr.decode()
    s = [b for b in parse_stream(p.stdout) if b.table == "summary"]
    t.ok(p.returncode == 1 and "record a/run/ch1: rows 1 and 2 have the "
         "same freq_hz" in err and s and s[0].meta["n_records"] == "0",
         "railmatch --summary: a block with a row given twice refused", err)
    # ... and then the record's corrected block (the logger's file fixed
    # and run again, appended to the stream): the corrected one is taken,
    # not refused as another block of the name.
    p = run(["railmatch", "--summary"], input=dup + peaks_ab)
    err = p.stderr.decode()
    s = [b for b in parse_stream(p.stdout) if b.table == "summary"]
    ms = [b.record for b in parse_stream(p.stdout) if b.table == "matches"]
    t.ok(p.returncode == 1 and "rows 1 and 2 have the same freq_hz" in err
         and "two different" not in err and s and
         s[0].meta["n_records"] == "2" and
         ms == ["a/run/ch1", "b/run/ch1"],
         "railmatch --summary: a refused block, then its record's corrected "
         "one: the corrected one counted (2 records)", err)
    nospeed = b"\n".join(ln for ln in raw_blocks(peaks_ab)[0].split(b"\n")
                         if not ln.startswith(b"# speed"))
    p = run(["railmatch", "--summary"], input=nospeed + peaks_ab)
    err = p.stderr.decode()
    s = [b for b in parse_stream(p.stdout) if b.table == "summary"]
    t.ok(p.returncode == 1 and "speed" in err and "two different" not in err
         and s and s[0].meta["n_records"] == "2",
         "railmatch --summary: a block without a speed, then the corrected "
         "one: the corrected one counted", err)
    # railreport: a matches block with a row given twice, then the
    # corrected stream: the report of the corrected stream.
    mlines = raw_blocks(per)[0].split(b"\n")
    row = [i for i, x in enumerate(mlines) if x and not x.startswith(b"#")][0]
    mdup = b"\n".join(mlines[:row + 1] + mlines[row:])
    p = run(["railreport"], input=mdup + per)
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and "have the same freq_hz" in err and
         "two different" not in err and p.stdout == once.stdout,
         "railreport: a refused matches block, then the corrected one: the "
         "report of the corrected stream", err)

t.done()
