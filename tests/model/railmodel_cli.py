"""railmodel as a tool: bad input (messages and exit status), metadata,
units on the command line, the moving-irregularity variant, and the
predictions against an independent search on a dense eta grid."""
import os
import tempfile

import numpy as np

from railtest import SRC, Tap, parse_stream, run

NAMES = ("EI GA kappa rhoA rhoI s eta_s eta_rail mb Jb mt Jt mw a b k1 c1 "
         "k2 c2 kc fra_class fra_k fra_Av fra_Oc").split()


def bad(t, args, status, what, needle=None):
    p = run(["railmodel"] + args)
    err = p.stderr.decode()
    good = p.returncode == status and err.startswith("railmodel: ")
    if needle is not None:
        good = good and needle in err
    t.ok(good and p.stdout == b"", "%s -> exit %d" % (what, status),
         "exit %d, stderr %r" % (p.returncode, err))


def main():
    t = Tap()
    bad(t, ["frobnicate"], 2, "unknown subcommand", "unknown subcommand")
    bad(t, [], 2, "no subcommand", "missing subcommand")
    bad(t, ["poles", "--freq", "1:x:2"], 2, "bad --freq", "--freq")
    bad(t, ["poles", "--freq", "10:1:1"], 2, "--freq HI below LO")
    bad(t, ["poles", "--set", "nosuch=3"], 2, "unknown --set name",
        "unknown parameter 'nosuch'")
    bad(t, ["poles", "--set", "k1=-1"], 2, "negative stiffness",
        "must be positive")
    bad(t, ["poles", "--set", "fra_class=9"], 2, "FRA class 9",
        "outside 1 to 6")
    bad(t, ["poles", "--speed", "fast"], 2, "bad --speed")
    bad(t, ["poles", "--speed", "3kg"], 2, "--speed with a wrong unit")
    bad(t, ["poles", "--track", "/nonexistent/track.params"], 1,
        "unreadable parameter file", "/nonexistent/track.params")
    bad(t, ["forces", "--excitation", "sideways"], 2, "bad --excitation")
    bad(t, ["forces", "--excitation", "active:5"], 2, "active wheel 5 of 4")
    bad(t, ["forces", "--wheels", "3", "--positions", "0,-1"], 2,
        "positions for the wrong number of wheels")
    bad(t, ["eta", "--spacing", "-2"], 2, "negative spacing")
    bad(t, ["poles", "--freq", "300", "--speed", "900"], 1,
        "beyond the critical speed", "critical speed")
    bad(t, ["poles", "--freq", "300", "--set", "eta_s=0", "--set",
            "eta_rail=0"], 1, "no damping", "real axis")
    bad(t, ["predict", "--band", "500:400"], 2, "bad --band")
    bad(t, ["poles", "--nosuch"], 2, "unknown option")

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "bad.params")
        with open(path, "w") as f:
            f.write("# a track\nEI = 6.42 MN m2\ns = -5 MN/m2\n")
        bad(t, ["poles", "--track", path], 1, "negative value in a file",
            path + ": line 3: s:")
        with open(path, "w") as f:
            f.write("EI = 6.42 MN m2\nfoo = 1\n")
        bad(t, ["poles", "--track", path], 1, "unknown name in a file",
            path + ": line 2: unknown parameter 'foo'")
        good = os.path.join(d, "soft.params")
        with open(good, "w") as f:
            f.write("s = 10 MN/m / 0.6 m   # soft pads\n")
        p = run(["railmodel", "poles", "--freq", "300", "--track", good],
                expect=0)
        b = parse_stream(p.stdout)[0]
        t.close(float(b.meta["s"]), 10e6 / 0.6, 1e-15,
                "a track file overrides s (unit quotient)")

    # $RAILTOOLS_DATA comes first in the search for presets.
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(SRC, "data", "track-viaduct.params")) as f:
            text = f.read()
        with open(os.path.join(d, "track-viaduct.params"), "w") as f:
            f.write(text.replace("s        = 40 MN/m / 0.6 m",
                                 "s        = 20 MN/m / 0.6 m"))
        env = dict(os.environ, RAILTOOLS_DATA=d)
        p = run(["railmodel", "poles", "--freq", "300"], env=env, expect=0)
        b = parse_stream(p.stdout)[0]
        t.close(float(b.meta["s"]), 20e6 / 0.6, 1e-15,
                "$RAILTOOLS_DATA overrides the data folder")

    p = run(["railmodel", "--help"], expect=0)
    t.ok(p.stdout.startswith(b"usage: railmodel"), "--help on stdout")
    p = run(["railmodel", "-V"], expect=0)
    t.ok(b"railmodel" in p.stdout, "--version")

    p = run(["railmodel", "predict", "--speed", "60km/h", "--set",
             "kc=1.2GN/m"], expect=0)
    b = parse_stream(p.stdout)[0]
    t.ok(b.table == "predict" and all(n in b.meta for n in NAMES),
         "predict metadata names every parameter")
    t.close(float(b.meta["speed_mps"]), 60 / 3.6, 1e-15, "speed in m/s")
    t.close(float(b.meta["kc"]), 1.2e9, 1e-15, "--set with a unit")
    sp = sorted(set(b.col("spacing_m")))
    t.close(np.array(sp), np.array([2.5, 13.2, 15.7, 18.2]), 1e-12,
            "predict without --spacing: every spacing of the vehicle")
    t.close(b.col("wavelength_m"), 60 / 3.6 / b.col("freq_hz"), 1e-15,
            "wavelength V/f")
    p = run(["railmodel", "predict", "--vehicle", "train-metro3",
             "--band", "400:1000"], expect=0)
    b = parse_stream(p.stdout)[0]
    x = np.array([0, -2.5, -15.7, -18.2, -21.75, -24.25, -37.45, -39.95,
                  -43.5, -46, -59.2, -61.7])
    d = np.unique(np.round(np.abs(x[:, None] - x[None, :]), 9))
    d = d[d > 0]
    got = np.unique(b.col("spacing_m"))
    t.ok(len(got) == len(d) and np.allclose(got, d, rtol=0, atol=1e-9),
         "a three-car train: predictions for all its %d spacings" % len(d),
         "got %s" % got)

    # Moving irregularity: V = 0 in the receptance, V kept in the excitation.
    a = parse_stream(run(["railmodel", "receptance", "--freq", "100:900:100",
                          "--xi", "-2.5,0,2.5", "--speed", "100",
                          "--moving-irregularity"], expect=0).stdout)[0]
    z = parse_stream(run(["railmodel", "receptance", "--freq", "100:900:100",
                          "--xi", "-2.5,0,2.5", "--speed", "0"],
                         expect=0).stdout)[0]
    t.ok(np.array_equal(a.array(), z.array()),
         "--moving-irregularity receptance is the V = 0 one")
    fm = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                           "--speed", "300", "--moving-irregularity"],
                          expect=0).stdout)[0]
    fl = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                           "--speed", "300"], expect=0).stdout)[0]
    t.ok(fm.meta["moving_irregularity"] == "yes" and
         not np.array_equal(fm.col("psd"), fl.col("psd")),
         "moving load and moving irregularity differ at 300 m/s")
    rel = np.max(np.abs(fm.col("psd") / fl.col("psd") - 1))
    fm40 = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                             "--speed", "10", "--moving-irregularity"],
                            expect=0).stdout)[0]
    fl40 = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                             "--speed", "10"], expect=0).stdout)[0]
    rel40 = np.max(np.abs(fm40.col("psd") / fl40.col("psd") - 1))
    t.ok(rel40 < rel, "the Doppler effect on the forces grows with speed "
         "(%.2g at 10 m/s, %.2g at 300 m/s)" % (rel40, rel))

    # Predictions against a dense grid of eta, unwrapped by numpy.
    for L, V in ((2.5, 40.0), (5.0, 0.0), (3.55, 100.0)):
        e = parse_stream(run(["railmodel", "eta", "--spacing", repr(L),
                              "--speed", repr(V), "--freq", "1:1000:0.01"],
                             expect=0).stdout)[0]
        ph = np.unwrap(e.col("eta_r_arg"))
        fr = e.col("freq_hz")
        ref = []
        for i in range(len(ph) - 1):
            lo, hi = sorted((ph[i], ph[i + 1]))
            for m in range(int(np.ceil(lo / (2 * np.pi))),
                           int(np.floor(hi / (2 * np.pi))) + 1):
                if ph[i + 1] == ph[i]:
                    continue
                u = (2 * np.pi * m - ph[i]) / (ph[i + 1] - ph[i])
                if 0 < u <= 1:
                    ref.append((-m, fr[i] + u * (fr[i + 1] - fr[i])))
        ref = [r for r in ref if 100 <= r[1] <= 1000]
        p = parse_stream(run(["railmodel", "predict", "--spacing", repr(L),
                              "--speed", repr(V), "--band", "100:1000"],
                             expect=0).stdout)[0]
        got = list(zip(p.col("order").astype(int), p.col("freq_hz")))
        same = len(got) == len(ref) and all(
            a[0] == b[0] and abs(a[1] - b[1]) < 0.01
            for a, b in zip(got, ref))
        t.ok(same, "predict L = %g m, V = %g m/s: %d frequencies, orders "
             "and positions (0.01 Hz) as found on a 0.01 Hz grid" % (
                 L, V, len(got)), "got %s\nref %s" % (got, ref))
    t.done()


if __name__ == "__main__":
    main()
