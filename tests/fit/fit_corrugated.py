"""railfit --fit s,kc on a corrugated campaign made as a user makes one
(railsynth --model, seven WAV pass-bys at 50-110 km/h over a 35 mm
corrugation, a speed log, railwelch --passage, railpeaks' defaults): the
peaks that --fit s and --fit kc each hold at chi^2/dof 0.9 from the
default start must not be called "does not fit" when both are fitted.
The global stage ranked a basin pairing the corrugation's peaks with
interference roots above the start's (the grid's cost caps a bad pairing
at an unpaired peak's), its local fit ended at chi^2/dof 10, and railfit
said the model does not fit (found by the acceptance re-check)."""

import os
import tempfile

from railtest import Tap, parse_stream, run

t = Tap()
d = tempfile.mkdtemp(prefix="fit_corrugated.", dir=os.environ.get("TMPDIR"))
speeds = [50, 62, 70, 80, 90, 100, 110]
with open(os.path.join(d, "log.csv"), "w") as fh:
    fh.write("file,speed,line\n")
    for i, v in enumerate(speeds):
        fh.write("run_%d.wav,%d km/h,S1\n" % (i, v))
wavs = []
for i, v in enumerate(speeds):
    w = os.path.join(d, "run_%d.wav" % i)
    run(["railsynth", "-r", "10kHz", "-d", "15s", "--full-scale", "300",
         "--model", "--track", "track-viaduct", "--vehicle", "vehicle-metro",
         "--corrugation", "35mm:0.3um", "--noise", "0.05:pink", "--hum",
         "0.02", "--passage", "4:11", "--speed", "%dkm/h" % v, "--seed",
         str(201 + i), w], expect=0)
    wavs.append(w)
psd = run(["railwelch", "-q", "--passage", "--meta-file",
           os.path.join(d, "log.csv")] + wavs, expect=0).stdout
peaks = run(["railpeaks"], input=psd, expect=0).stdout


def fit(names):
    p = run(["railfit", "--no-store", "--fit", names], input=peaks)
    return p, parse_stream(p.stdout.decode())[0] if p.stdout else None


for names in ("s", "kc", "s,kc"):
    p, b = fit(names)
    ok = (p.returncode == 0 and b is not None and
          b.meta["verdict"] != "does not fit" and
          float(b.meta["residual_chi2_dof"]) <=
          float(b.meta["chi2_dof_limit"]))
    t.ok(ok, "--fit %s: exit 0, the peaks held (%s, chi2/dof %s)" % (
        names, b.meta.get("verdict") if b else "?",
        b.meta.get("residual_chi2_dof") if b else "?"), p.stderr.decode())
t.done()
