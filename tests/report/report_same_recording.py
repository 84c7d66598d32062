"""One file under several names is one recording (SPEC §6): railwelch
reads it once, with "the same file as p1.wav" on stderr, instead of
writing two records of one pass-by that railfit counted twice (narrowing
its interval) and railmatch --summary counted twice in "seen".  The names:
a symbolic link, a hard link, ./p1.wav beside p1.wav.

The reference is the campaign of the distinct recordings alone (p1, p2),
made by the same tools: the campaign with the other names must be it."""

import os
import tempfile

import numpy as np

from railtest import Tap, parse_stream, run

t = Tap()


def synth(path, seed):
    run(["railsynth", "-s", str(seed), "-d", "12s", "--full-scale", "50",
         "--noise", "0.02:pink", "--passage", "2:10", "--resonance",
         "656:80:1.5", path], expect=0)


WELCH = ["railwelch", "-q", "--meta", "speed=50km/h"]


def chain(sources):
    """psd, peaks, matches (with --summary) and railfit --fit s output of
    railwelch on sources; each stage's stderr."""
    w = run(WELCH + sources)
    pk = run(["railpeaks"], input=w.stdout, expect=0)
    m = run(["railmatch", "--summary"], input=pk.stdout)
    f = run(["railfit", "--fit", "s"], input=pk.stdout)
    return w, pk, m, f


def fit_meta(stdout):
    b = [x for x in parse_stream(stdout) if x.table == "fit"]
    return {k: v for k, v in b[0].meta.items() if k.startswith("fit_s")} \
        if b else None


def records(stdout, table):
    return [b.record for b in parse_stream(stdout) if b.table == table]


with tempfile.TemporaryDirectory() as d:
    os.chdir(d)
    synth("p1.wav", 1)
    synth("p2.wav", 2)
    os.symlink("p1.wav", "link1.wav")
    os.link("p1.wav", "hard1.wav")

    rw, rpk, rm, rf = chain(["p1.wav", "p2.wav"])
    t.ok(rw.returncode == 0 and rm.returncode == 0 and rf.returncode == 0
         and records(rm.stdout, "matches") == ["p1/ch1", "p2/ch1"],
         "the reference campaign: p1 and p2", rf.stderr)
    ref_fit = fit_meta(rf.stdout)
    ref_summary = [b for b in parse_stream(rm.stdout)
                   if b.table == "summary"][0]
    t.ok(ref_fit is not None and ref_summary.meta.get("n_records") == "2",
         "the reference has a fit of s and 2 records", ref_fit)

    # --- The same file under three more names ------------------------
    w, pk, m, f = chain(["p1.wav", "link1.wav", "./p1.wav", "hard1.wav",
                         "p2.wav"])
    err = w.stderr.decode()
    t.ok(w.returncode == 0 and w.stdout == rw.stdout,
         "railwelch p1 link1 ./p1 hard1 p2: exit 0, the stream of p1 p2 "
         "byte for byte", err)
    for name in ("link1.wav", "./p1.wav", "hard1.wav"):
        t.ok("railwelch: %s: the same file as p1.wav: read once" % name
             in err, "%s: said to be the same file as p1.wav" % name, err)
    t.ok(fit_meta(f.stdout) == ref_fit, "railfit: the fit of p1 p2",
         (fit_meta(f.stdout), ref_fit))
    summ = [b for b in parse_stream(m.stdout) if b.table == "summary"][0]
    t.ok(m.returncode == 0 and summ.meta.get("n_records") == "2" and
         summ.columns == ref_summary.columns and
         np.array_equal(summ.array(), ref_summary.array(), equal_nan=True),
         "railmatch --summary: the summary of p1 p2",
         (summ.meta.get("n_records"), m.stderr))


t.done()
