"""Every window railwelch knows against scipy.signal.get_window (periodic,
fftbins=True), over odd and even lengths, and scipy's aliases."""
import os

import numpy as np
from scipy import signal

from railtest import BUILD, Tap, run

t = Tap()
helper = os.path.join(BUILD, "tests", "welch", "welch_helper")
specs = {"hann": "hann", "hamming": "hamming", "blackman": "blackman",
         "blackmanharris": "blackmanharris", "nuttall": "nuttall",
         "flattop": "flattop", "boxcar": "boxcar", "bartlett": "bartlett",
         "triang": "triang", "cosine": "cosine", "bohman": "bohman",
         "parzen": "parzen", "barthann": "barthann", "tukey": "tukey",
         "tukey:0": ("tukey", 0.0), "tukey:0.1": ("tukey", 0.1),
         "tukey:0.5": ("tukey", 0.5), "tukey:0.9": ("tukey", 0.9),
         "tukey:1": ("tukey", 1.0), "kaiser:0": ("kaiser", 0.0),
         "kaiser:5": ("kaiser", 5.0), "kaiser:14": ("kaiser", 14.0),
         "kaiser:38": ("kaiser", 38.0), "gaussian:0.7": ("gaussian", 0.7),
         "gaussian:50": ("gaussian", 50.0),
         "rect": "boxcar", "han": "hann", "blk": "blackman", "tri": "triang"}
for spec, ref in specs.items():
    bad = []
    for n in [1, 2, 3, 4, 5, 7, 8, 9, 16, 63, 64, 255, 256, 1001, 2048]:
        p = run([helper, "window", spec, str(n)], expect=0)
        w = np.array([float(v) for v in p.stdout.split()])
        r = signal.get_window(ref, n, fftbins=True)
        err = np.max(np.abs(w - r)) if len(w) == len(r) else np.inf
        if not err <= 4e-15 * max(1.0, np.max(np.abs(r))):
            bad.append("n=%d: max error %.3g" % (n, err))
    t.ok(not bad, "window %s equals get_window(%r, n, fftbins=True)" % (spec, ref),
         "\n".join(bad))
for spec in ["nosuch", "kaiser", "hann:3", "tukey:x", "gaussian:0"]:
    p = run([helper, "window", spec, "8"])
    t.ok(p.returncode == 1 and p.stderr.strip(), "window %r refused: %s" % (
        spec, p.stderr.decode().strip()))
t.done()
