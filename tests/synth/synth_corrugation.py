"""railsynth --corrugation: one line at V/wavelength whose amplitude is the
rail acceleration at the first contact of the half vehicle under the same
sinusoidal profile at every wheel, checked against the independent numpy
model (tests/model/npmodel.py: the correlated excitation of Eq. 23, rail
displacement PSD over profile PSD) and read back with scipy; the line moves
with the speed at a fixed wavelength; the option's errors are usage errors."""
import os
import sys
import tempfile

import numpy as np
from scipy.io import wavfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "model"))
import npmodel  # noqa: E402
from railtest import Tap, run  # noqa: E402

t = Tap()
tmp = tempfile.mkdtemp(prefix="synth_corr.")
fs = 10000.0
for kmh, lam, amp in ((72.0, 0.03, 5e-6), (90.0, 0.03, 5e-6), (60.0, 0.05, 2e-6)):
    V = kmh / 3.6
    f0 = V / lam
    path = os.path.join(tmp, "c%d.wav" % kmh)
    p = run(["railsynth", "-E", "float", "-d", "2s", "--speed", "%gkm/h" % kmh,
             "--corrugation", "%gm:%gum" % (lam, amp * 1e6), path])
    if not t.ok(p.returncode == 0, "railsynth --corrugation %g m at %g km/h"
                % (lam, kmh), p.stderr):
        continue
    rate, x = wavfile.read(path)
    x = x.astype(float)
    n = np.arange(len(x)) / rate
    # Least squares on sin and cos at the expected frequency: the amplitude,
    # and what is left over (nothing, if the line is there alone).
    A = np.column_stack([np.sin(2 * np.pi * f0 * n), np.cos(2 * np.pi * f0 * n)])
    coef, *_ = np.linalg.lstsq(A, x, rcond=None)
    got = float(np.hypot(*coef))
    rest = float(np.sqrt(np.mean((x - A @ coef) ** 2)))
    _, su = npmodel.forces(np.array([f0]), V, excitation="correlated")
    want = (2 * np.pi * f0) ** 2 * amp * np.sqrt(su[0, 0] / npmodel.fra_hz(np.array([f0]), V)[0])
    t.close(got, want, 1e-5, "%g km/h, %g m: the line's amplitude is the "
            "numpy model's %.4g m s-2 at %.2f Hz" % (kmh, lam, want, f0))
    t.ok(rest < 1e-6 * got, "%g km/h: one line at V/wavelength = %.2f Hz, "
         "nothing else (rest %.2g)" % (kmh, f0, rest / got))
# 0.03 m at 72 and 90 km/h above: the line moves with the speed, at V/0.03 m.
for args, why in ((["--corrugation", "30mm:5um"], "needs --speed"),
                  (["--speed", "60km/h", "--corrugation", "30mm"], "at least 2"),
                  (["--speed", "60km/h", "--corrugation", "-30mm:5um"], "positive"),
                  (["--speed", "0km/h", "--corrugation", "30mm:5um"], "positive speed"),
                  # 100 km/h over 5 mm: 5556 Hz; 36 km/h over 2 mm: 5000 Hz,
                  # Nyquist itself at the default 10 kHz; 20 mm at 1 kHz.
                  (["--speed", "100km/h", "--corrugation", "5mm:5um"],
                   "line at 5555.56 Hz, at or above the Nyquist frequency 5000 Hz"),
                  (["--speed", "36km/h", "--corrugation", "2mm:5um"],
                   "line at 5000 Hz, at or above the Nyquist frequency 5000 Hz"),
                  (["--rate", "1000", "--speed", "36km/h", "--corrugation",
                    "20mm:5um"], "at or above the Nyquist frequency 500 Hz")):
    p = run(["railsynth", "-E", "float"] + args + [os.path.join(tmp, "x.wav")])
    t.ok(p.returncode == 2 and why.encode() in p.stderr,
         "railsynth %s: usage error (%s)" % (" ".join(args), why), p.stderr)
t.done()
