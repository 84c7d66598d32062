"""railfit on a campaign its model cannot fit (an acceptance tester's): a
true s = 40 MN/m2 with a contact stiffness kc = 0.75 GN/m, fitted for s
and kc from the default start.  The fit ran s down to 260 N/m2, six
orders of magnitude below any track, and wrote it with exit 0 although
it had not converged.  Now no step leaves the range of real tracks and
vehicles (railmodel(1), PLAUSIBLE VALUES), and a fit that does not
converge is said so on stderr, with exit 1."""

import os
import tempfile

from railtest import Tap, parse_stream, run

t = Tap()
os.chdir(tempfile.mkdtemp(prefix="fit-runaway."))
text = b""
for i, v in enumerate((10, 15, 20, 25, 30)):
    w = "q%d.wav" % v
    run(["railsynth", "-d", "20s", "--model", "--speed", "%dm/s" % v,
         "--set", "s=40MN/m2", "--set", "kc=0.75GN/m", "--noise", "1:pink",
         "--full-scale", "1000", "-s", str(5101 + i), w], expect=0)
    text += run(["railwelch", "-q", "--meta", "speed=%dm/s" % v, w],
                expect=0).stdout
peaks = run(["railpeaks"], input=text, expect=0).stdout
res = run(["railfit", "--no-store", "--fit", "s,kc"], input=peaks)
b = parse_stream(res.stdout)[0] if res.stdout else None
err = res.stderr.decode()
t.ok(b is not None, "the fit is written", err)
if b is not None:
    s, kc = float(b.meta["fit_s"]), float(b.meta["fit_kc"])
    t.ok(1e6 <= s <= 1e9 and 1e7 <= kc <= 1e11,
         "the fitted values stay in the range of real tracks and vehicles "
         "(s = %.4g N/m2, kc = %.4g N/m)" % (s, kc))
    conv = b.meta["converged"] == "yes"
    t.ok(conv == (res.returncode == 0) and
         conv == ("did not converge" not in err),
         "converged %s: exit %d, %s" % (b.meta["converged"], res.returncode,
                                        err.strip() or "no message"))
t.done()
