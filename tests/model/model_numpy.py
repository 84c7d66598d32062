"""railmodel against the independent numpy implementation of npmodel.py:
poles, receptances, the 10-DOF vehicle forces (every excitation), free
wheels, the moving-irregularity variant, and the rail PSD."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import npmodel  # noqa: E402
from railtest import Tap, parse_stream, run


def by_wheel(b, col, n):
    w = b.col("wheel")
    return np.stack([b.col(col)[w == i + 1] for i in range(n)], axis=1)


def main():
    t = Tap()
    f = np.arange(2.0, 1500.0, 3.7)
    grid = "2:1500:3.7"

    for V in (0.0, 40.0, 150.0):
        b = parse_stream(run(["railmodel", "poles", "--freq", grid,
                              "--speed", repr(V) + "m/s"], expect=0).stdout)[0]
        k = npmodel.poles(b.col("freq_hz"), V)
        for n in range(4):
            kc = b.col("k%d_re" % (n + 1)) + 1j * b.col("k%d_im" % (n + 1))
            t.ok(np.max(np.abs(kc - k[:, n]) / np.abs(k[:, n])) < 1e-12,
                 "pole k%d at %g m/s agrees with numpy" % (n + 1, V))
        t.close(b.col("decay4_db_m"), 20 / np.log(10) * np.abs(k[:, 3].imag),
                1e-12, "decay4_db_m = 8.686 |Im k4| at %g m/s" % V)

    xis = [-5.0, -1.25, 0.0, 2.5, 7.0]
    b = parse_stream(run(["railmodel", "receptance", "--freq", grid,
                          "--speed", "60km/h", "--xi",
                          ",".join(map(repr, xis))], expect=0).stdout)[0]
    H = npmodel.receptance(np.array(xis), f, 60 / 3.6)
    for j, xi in enumerate(xis):
        sel = b.col("xi_m") == xi
        h = b.col("re")[sel] + 1j * b.col("im")[sel]
        t.ok(np.max(np.abs(h - H[:, j]) / np.abs(H[:, j])) < 1e-10,
             "receptance at %g m, 60 km/h agrees with numpy" % xi)

    cases = [
        (["--wheels", "vehicle"], dict()),
        (["--wheels", "vehicle", "--excitation", "active:3"],
         dict(excitation="active", active=2)),
        (["--wheels", "vehicle", "--excitation", "correlated"],
         dict(excitation="correlated")),
        (["--wheels", "vehicle", "--moving-irregularity"],
         dict(moving_irregularity=True)),
        (["--wheels", "2", "--excitation", "active:1"],
         dict(vehicle=False, x=[0, -2.5], excitation="active")),
        (["--wheels", "1"], dict(vehicle=False, x=[0.0])),
        (["--wheels", "4", "--positions", "0,-2.5,-6.05,-8.55",
          "--excitation", "active:3"],
         dict(vehicle=False, x=[0, -2.5, -6.05, -8.55], excitation="active",
              active=2)),
    ]
    for V in (40.0, 100.0):
        for args, kw in cases:
            p = run(["railmodel", "forces", "--freq", grid, "--speed",
                     repr(V) + "m/s"] + args, expect=0)
            b = parse_stream(p.stdout)[0]
            n = int(b.meta["n_wheels"])
            psd, upsd = npmodel.forces(f, V, **kw)
            got = by_wheel(b, "psd", n)
            # Correlated excitation has deep interference dips, where only
            # the absolute error (relative to the curve's peak) is small.
            floor = 1e-9 * psd.max(axis=0)
            rel = np.max(np.abs(got - psd) / np.maximum(psd, floor))
            t.ok(rel < 1e-9, "forces %s at %g m/s: rel %.2g vs numpy" % (
                " ".join(args), V, rel))
            gotu = by_wheel(b, "rail_psd", n)
            flu = 1e-9 * upsd.max(axis=0)
            relu = np.max(np.abs(gotu - upsd) / np.maximum(upsd, flu))
            t.ok(relu < 1e-9, "rail PSD %s at %g m/s: rel %.2g vs numpy" % (
                " ".join(args), V, relu))
    t.done()


if __name__ == "__main__":
    main()
