"""A small campaign made the way the field makes it, for the report tests:
pass-bys at several speeds in runs/, each with hum, a DC offset, pink noise
and resonances at known frequencies -- 656 Hz and 598 Hz, where the model
predicts the interference of the metro's 2.5 m wheelbase (n = 3) and 3.55 m
gap between cars (n = 4), and 520 Hz, which nothing predicts -- processed by
railwelch -o | railpeaks | railmatch --summary into one store."""

import os
import shlex
import subprocess

from railtest import command, run

# (file, speed, resonances (Hz)): 520 Hz in three passes, 598 Hz in two.
PASSES = [
    ("pass01", "40km/h", [656.0, 520.0]),
    ("pass02", "60km/h", [656.0, 598.0, 520.0]),
    ("pass03", "80km/h", [656.0, 598.0]),
    ("pass04", "100km/h", [656.0, 520.0]),
]
EXPLAINED = {656.0: (3, 2.5), 598.0: (4, 3.55)}
UNEXPLAINED = 520.0


def sh_words(args):
    """A tool's command line for the shell, every word quoted."""
    return " ".join(shlex.quote(str(a)) for a in command(args))


def make(d, passes=PASSES, peaks_args=()):
    """Build the campaign in folder d; returns the store's path and the
    railmatch stream (bytes).  peaks_args: more options of railpeaks."""
    os.makedirs(os.path.join(d, "runs"), exist_ok=True)
    store = os.path.join(d, "survey.h5")
    out = b""
    for i, (name, speed, res) in enumerate(passes):
        wav = os.path.join(d, "runs", name + ".wav")
        args = ["railsynth", "-s", str(11 + i), "-d", "12s", "--full-scale",
                "50", "--noise", "0.02:pink", "--hum", "0.05", "--dc", "0.3",
                "--passage", "2:10"]
        for f in res:
            args += ["--resonance", "%g:80:1.5" % f]
        run(args + [wav], expect=0)
        sh = " | ".join([
            sh_words(["railwelch", "-q", "--scale", "50", "--meta",
                      "speed=" + speed, "-o", store, wav]),
            sh_words(["railpeaks", "--prominence", "6"] + list(peaks_args)),
            sh_words(["railmatch"])])
        p = subprocess.run(sh, shell=True, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, check=True)
        out += p.stdout
    return store, out


def summary(d, store):
    """railmatch --summary over the stored peaks of every record, stored
    as record campaign; returns the stream."""
    sh = "%s | %s" % (sh_words(["railstore", "export", "-a", store, "peaks"]),
                      sh_words(["railmatch", "--summary", "-o", store]))
    return subprocess.run(sh, shell=True, stdout=subprocess.PIPE,
                          check=True).stdout
