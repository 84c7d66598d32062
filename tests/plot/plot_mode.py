"""railplot's files get the mode any new file gets under the caller's
umask (created 0666 and masked by the kernel: the library neither reads
nor changes the umask), and no temporary file is left next to them."""
import os
import stat
import tempfile

import railtest
from railtest import Tap, block_text, run

railtest.plot_suppressions()
t = Tap()
psd = block_text("psd", "site/r1", ["freq_hz", "psd"], ["Hz", "m2 s-4 Hz-1"],
                 [[f, 1e-6 * (1 + (f == 500))] for f in range(100, 1001, 50)])
with tempfile.TemporaryDirectory(prefix="plot_mode.") as tmp:
    for mask, want in ((0o027, 0o640), (0o077, 0o600), (0o022, 0o644)):
        out = os.path.join(tmp, "p%03o.png" % mask)
        old = os.umask(mask)
        try:
            p = run(["railplot", "-o", out], input=psd)
        finally:
            os.umask(old)
        mode = stat.S_IMODE(os.stat(out).st_mode) if os.path.exists(out) else None
        t.ok(p.returncode == 0 and mode == want,
             "umask %03o: the picture is %03o" % (mask, want),
             "exit %d, mode %s: %s" % (p.returncode,
                                       oct(mode) if mode is not None else None,
                                       p.stderr.decode()))
    t.ok(sorted(os.listdir(tmp)) == ["p022.png", "p027.png", "p077.png"],
         "no temporary file left", os.listdir(tmp))
t.done()
