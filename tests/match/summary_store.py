"""The summary stored as record campaign is the store's (issue 23 item 10):
railmatch --summary run on batches of a store's records under xargs -P
used to store each batch's summary over the last, so that h5py and
pandas users read a summary of one batch.  A batch's summary is now
written to the stream but not stored, with a message and exit 1; the
summary of the whole store (railstore export -a | railmatch --summary -o)
is stored, and h5py reads a summary of every record."""

import os
import subprocess
import tempfile

import h5py
import numpy as np

from railtest import Tap, command, parse_stream, run

t = Tap()

with tempfile.TemporaryDirectory() as d:
    store = os.path.join(d, "survey.h5")
    wavs = []
    for i in range(6):
        w = os.path.join(d, "p%02d.wav" % i)
        run(["railsynth", "-s", str(i + 1), "-d", "4s", "--full-scale",
             "50", "--noise", "0.02:pink", "--resonance",
             "%g:80:1.5" % (656 if i % 2 else 598), w], expect=0)
        wavs.append(w)
    # Every recording's PSD in the store first, then the batches: each
    # batch's records are some of the store's.
    run(command(["railwelch", "-q", "--scale", "50", "--meta",
                 "speed=60km/h", "-o", store]) + wavs, expect=0)
    script = "%s | %s | %s" % (
        " ".join(command(["railwelch", "-q", "--scale", "50", "--meta",
                          "speed=60km/h", "-o", store])) + ' "$@"',
        " ".join(command(["railpeaks"])),
        " ".join(command(["railmatch", "--summary"])))
    p = subprocess.run(["xargs", "-P", "3", "-n", "2", "bash", "-c",
                        "set -o pipefail; " + script + " > /dev/null", "sh"],
                       input="\n".join(wavs).encode(), stderr=subprocess.PIPE)
    err = p.stderr.decode()
    with h5py.File(store, "r") as f:
        has = "summary" in f["records"].get("campaign", {})
        nrec = len([k for k in f["records"] if k != "campaign"])
    t.ok(p.returncode != 0 and not has and nrec == 6 and
         err.count("summary: not stored: it covers 2 of the 6 records") == 3,
         "three batches of 2 under xargs -P 3: no batch's summary stored "
         "(h5py), each said, the failure visible", err)

    exp = subprocess.run(command(["railstore", "export", "-a", store,
                                  "peaks"]), stdout=subprocess.PIPE,
                         check=True).stdout
    p = run(["railmatch", "--summary", "-o", store], input=exp)
    out = [b for b in parse_stream(p.stdout) if b.table == "summary"]
    with h5py.File(store, "r") as f:
        g = f["records/campaign/summary"]
        n = int(g.attrs["n_records"])
        cols = {c: g[c][()] for c in out[0].columns} if out else {}
    t.ok(p.returncode == 0 and len(out) == 1 and n == 6 and
         all(np.array_equal(cols[c], out[0].col(c), equal_nan=True)
             for c in out[0].columns),
         "the summary of the whole store stored: 6 records, as the stream's",
         p.stderr.decode())

    # A batch after that, too, leaves the stored summary alone.
    p = subprocess.run("%s | %s | %s" % (
        " ".join(command(["railwelch", "-q", "--scale", "50", "--meta",
                          "speed=60km/h", "-o", store, wavs[0]])),
        " ".join(command(["railpeaks"])),
        " ".join(command(["railmatch", "--summary"]))),
        shell=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    with h5py.File(store, "r") as f:
        n = int(f["records/campaign/summary"].attrs["n_records"])
    t.ok(p.returncode == 1 and n == 6 and
         "covers 1 of the 6 records" in p.stderr.decode(),
         "one record's summary later: not stored over the store's",
         p.stderr.decode())

    # A summary of no record at all (no peaks block in the input) covers
    # none of the store's: not stored, said; and no undefined behaviour
    # (qsort and bsearch on an empty list: a sanitizer build's runtime
    # error on stderr).
    p = run(["railmatch", "--summary", "-o", store], input=b"")
    with h5py.File(store, "r") as f:
        n = int(f["records/campaign/summary"].attrs["n_records"])
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and n == 6 and
         "summary: not stored: it covers 0 of the 6 records" in err and
         "runtime error" not in err,
         "a summary of no record: not stored over the store's, said", err)

t.done()
