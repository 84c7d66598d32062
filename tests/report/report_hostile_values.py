"""Values a tool cannot have written, in the tables a campaign tool reads,
are refused naming the record, the column and the row, exit 1
(SECURITY.md: a stream is untrusted), instead of a report with a
nonsense frequency, order or explanation and exit 0.

A real stream is made (railsynth -> railwelch -> railpeaks -> railmatch
--summary) of two records, each with a peak on the n=3 wheelbase line of
the metro at 60 km/h (656 Hz) and one that no prediction explains
(740 Hz); then one cell at a time is changed, as awk would, and
railreport is run on the result (railmatch on changed peaks).  What nan
means in each column (railmatch(1), railpeaks(1)) stays accepted: no
prediction on the unexplained row, significant without bounds."""

import math
import os
import re
import tempfile

import numpy as np

from railtest import Tap, parse_stream, run

t = Tap()


def synth(path, seed):
    run(["railsynth", "-s", str(seed), "-d", "12s", "--full-scale", "50",
         "--noise", "0.02:pink", "--passage", "2:10",
         "--resonance", "656:80:1.5", "--resonance", "740:80:1.5", path],
        expect=0)


def change(text, table, record, col, row, value):
    """text with the cell (col, 1-based row) of the block (table, record)
    set to value, the rest byte for byte."""
    out, cur, cols, n, done = [], None, [], 0, False
    for ln in text.split("\n"):
        if ln == "# rail-stream 1":
            cur, cols, n = {}, [], 0
        elif ln.startswith("# table: "):
            cur["table"] = ln[9:]
        elif ln.startswith("# record: "):
            cur["record"] = ln[10:]
        elif ln.startswith("# columns: "):
            cols = ln[11:].split("\t")
        elif ln and not ln.startswith("#") and cur is not None and \
                cur.get("table") == table and cur.get("record") == record:
            n += 1
            if n == row:
                cells = ln.split("\t")
                cells[cols.index(col)] = value
                ln = "\t".join(cells)
                done = True
        out.append(ln)
    assert done, (table, record, col, row)
    return "\n".join(out)


with tempfile.TemporaryDirectory() as d:
    os.chdir(d)
    synth("q1.wav", 1)
    synth("q2.wav", 2)
    psd = run(["railwelch", "-q", "--scale", "50", "--meta",
               "speed=60km/h", "q1.wav", "q2.wav"], expect=0).stdout
    peaks = run(["railpeaks"], input=psd, expect=0).stdout
    m = run(["railmatch", "--summary"], input=peaks, expect=0).stdout
    mtext, ptext = m.decode(), peaks.decode()

    # --- The unmodified stream reports, with the stream's own numbers --
    blocks = [b for b in parse_stream(m) if b.table == "matches"]
    t.ok([b.record for b in blocks] == ["q1/ch1", "q2/ch1"] and
         all(b.array().shape[0] == 2 for b in blocks),
         "two records of two peaks each",
         [(b.record, b.array().shape) for b in blocks])
    # Which row is paired (656 Hz) and which is not (740 Hz), per record.
    rows = {}
    for b in blocks:
        ph = b.col("pred_hz")
        rows[b.record] = (int(np.flatnonzero(np.isfinite(ph))[0]) + 1,
                          int(np.flatnonzero(np.isnan(ph))[0]) + 1)
        t.ok(abs(b.col("freq_hz")[rows[b.record][0] - 1] - 656) < 2 and
             abs(b.col("freq_hz")[rows[b.record][1] - 1] - 740) < 2,
             "%s: 656 Hz explained, 740 Hz not" % b.record)
    p = run(["railreport", "-"], input=m)
    out = p.stdout.decode()
    f656 = [b.col("freq_hz")[rows[b.record][0] - 1] for b in blocks]
    want = "%.1f Hz, sd %.1f Hz" % (np.mean(f656), np.std(f656, ddof=1))
    t.ok(p.returncode == 0 and p.stderr == b"" and want in out,
         "the unmodified stream: exit 0, the campaign line of 656 Hz is the "
         "mean and sd of its peaks (%s)" % want,
         p.stderr.decode() + out[-800:])

    PAIRED, UNPAIRED = rows["q2/ch1"]
    bad = [("matches", "freq_hz", PAIRED, v) for v in
           ("-5", "0", "inf", "-inf", "nan")]
    bad += [("matches", "freq_hz", UNPAIRED, "-5")]
    bad += [("matches", "order", PAIRED, v) for v in
            ("3.5", "2147483647", "1e10", "-1e10", "inf", "nan")]
    bad += [("matches", "pred_kind", PAIRED, v) for v in
            ("7", "-1", "nan", "2.5", "1", "2", "inf")]
    bad += [("matches", "pred_kind", UNPAIRED, v) for v in ("7", "0.5")]
    bad += [("matches", "significant", r, v) for r in (PAIRED, UNPAIRED)
            for v in ("2", "-1", "0.5", "inf")]
    bad += [("matches", "amplification", PAIRED, v) for v in
            ("nan", "0.5", "-inf", "-3")]
    bad += [("matches", "spacing_m", PAIRED, v) for v in
            ("-1", "0", "inf", "nan")]
    bad += [("matches", "pred_hz", PAIRED, v) for v in ("-656", "inf")]
    bad += [("matches", "prominence_db", r, v) for r in (PAIRED, UNPAIRED)
            for v in ("-3", "-inf")]
    bad += [("matches", "eta_r_mag", PAIRED, v) for v in ("-0.5", "nan",
                                                           "inf")]
    bad += [("matches", "level_db", PAIRED, "inf"),
            ("matches", "wavelength_m", PAIRED, "-0.02"),
            ("matches", "delta_hz", PAIRED, "inf")]
    bad += [("predictions", "kind", 1, v) for v in ("5", "nan", "-1")]
    bad += [("predictions", "order", 2, v) for v in ("2.5", "1e10")]
    bad += [("predictions", "observed", 3, v) for v in ("2", "nan")]
    bad += [("predictions", "freq_hz", 1, v) for v in ("-400", "nan")]
    bad += [("predictions", "amplification", 1, v) for v in ("nan", "0")]
    for table, col, row, v in bad:
        p = run(["railreport", "-"], input=change(mtext, table, "q2/ch1",
                                                  col, row, v))
        err = p.stderr.decode()
        t.ok(p.returncode == 1 and "record q2/ch1: %s is " % col in err and
             "at row %d" % row in err,
             "%s %s = %s at row %d: refused, exit 1, record, column and row "
             "named" % (table, col, v, row), "exit %d: %s" % (p.returncode,
                                                             err))

    # The prediction_N strings of a matches block (what railreport reads
    # of a stream without predictions tables) follow the same rules.
    def change_pred(text, key, value):
        out, cur, done = [], None, False
        for ln in text.split("\n"):
            if ln.startswith("# table: "):
                cur = ln[9:]
            elif ln.startswith("# record: "):
                cur = (cur, ln[10:])
            elif (ln.startswith("# prediction_1: ") and not done and
                  cur == ("matches", "q2/ch1")):
                ln = re.sub(r" %s=\S+" % key, " %s=%s" % (key, value), ln)
                done = True
            out.append(ln)
        assert done
        return "\n".join(out)

    for key, v in [("order", "3.5"), ("order", "2147483647"),
                   ("kind", "7"), ("kind", "nan"), ("spacing_m", "-1"),
                   ("amplification", "0.5"), ("observed", "2"),
                   ("order", "x")]:
        p = run(["railreport", "-"], input=change_pred(mtext, key, v))
        err = p.stderr.decode()
        t.ok(p.returncode == 1 and
             "record q2/ch1: prediction_1: %s " % key in err,
             "matches prediction_1 %s=%s: refused, exit 1, record and key "
             "named" % (key, v), "exit %d: %s" % (p.returncode, err))

    # What nan or inf means in a column stays accepted: an undamped
    # interference (amplification inf, railmodel(1)), a peaks block
    # without bounds (significant nan), a prediction column of a peak no
    # prediction paired.
    good = [("matches", "amplification", PAIRED, "inf"),
            ("matches", "significant", PAIRED, "nan"),
            ("matches", "prominence_db", PAIRED, "inf"),
            ("matches", "level_db", UNPAIRED, "-inf"),
            ("matches", "order", PAIRED, "4")]
    for table, col, row, v in good:
        p = run(["railreport", "-"], input=change(mtext, table, "q2/ch1",
                                                  col, row, v))
        t.ok(p.returncode == 0 and p.stderr == b"",
             "%s %s = %s at row %d: accepted" % (table, col, v, row),
             p.stderr.decode())

    # --- railmatch: the peaks it pairs -------------------------------
    pk = [b for b in parse_stream(peaks) if b.record == "q2/ch1"][0]
    prow = int(np.argmin(np.abs(pk.col("freq_hz") - 656))) + 1
    for col, v in [("prominence_db", "-3"), ("prominence_db", "nan"),
                   ("prominence_db", "-inf"), ("significant", "2"),
                   ("significant", "0.5"), ("significant", "-inf"),
                   ("freq_hz", "-5"), ("level_db", "nan"),
                   ("level_db", "inf"), ("psd", "-1")]:
        p = run(["railmatch", "--summary"], input=change(
            ptext, "peaks", "q2/ch1", col, prow, v))
        err = p.stderr.decode()
        t.ok(p.returncode == 1 and "record q2/ch1: %s is " % col in err and
             "at row %d" % prow in err,
             "railmatch: peaks %s = %s: refused, exit 1, record, column and "
             "row named" % (col, v), "exit %d: %s" % (p.returncode, err))
    # significant nan is a peaks block without bounds (railpeaks(1)).
    p = run(["railmatch", "--summary"], input=change(
        ptext, "peaks", "q2/ch1", "significant", prow, "nan"))
    t.ok(p.returncode == 0 and any(
        b.table == "matches" and b.record == "q2/ch1" and
        math.isnan(b.col("significant")[prow - 1])
        for b in parse_stream(p.stdout)),
        "railmatch: peaks significant nan: accepted, carried as nan",
        p.stderr.decode())

t.done()
