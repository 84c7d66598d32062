"""railmodel as a tool: bad input (messages and exit status), metadata,
units on the command line, the moving-irregularity variant, and the
predictions against an independent search on a dense eta grid."""
import os
import re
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
    # The vehicle's wheels are at +-a +-b (rail_vehicle_wheels), anywhere.
    veh = ["forces", "--freq", "50", "--set", "a=8", "--set", "b=1.5"]
    bad(t, veh + ["--positions", "9.5,6.5,-6.5,-9.6"], 2,
        "vehicle positions off its +-a +-b", "+-a +-b")
    bad(t, veh + ["--positions", "9.5,6.4,-6.5,-9.5"], 2,
        "vehicle positions with a wrong wheelbase", "+-a +-b")
    p = run(["railmodel"] + veh + ["--positions", "19.5,16.5,3.5,0.5"])
    t.ok(p.returncode == 0 and len(parse_stream(p.stdout)) == 1,
         "vehicle positions +-a +-b shifted by 10 m: accepted",
         p.stderr.decode())
    bad(t, ["eta", "--spacing", "-2"], 2, "negative spacing")
    bad(t, ["poles", "--freq", "300", "--speed", "900m/s"], 1,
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
        # Train files go through the same strict reader: a line without
        # '=' and a line too long to read whole are errors, not skipped or
        # split.
        train = os.path.join(d, "t.params")
        with open(train, "w") as f:
            f.write("train = t\nwheels = 0, -2.5\nbogus line\n")
        bad(t, ["predict", "--train", train], 1, "a train file line without '='",
            train + ": line 3: expected NAME = VALUE")
        with open(train, "w") as f:
            f.write("wheels = " + ", ".join(str(-0.5 * i) for i in range(2000)) + "\n")
        bad(t, ["predict", "--train", train], 1, "a train file line too long",
            train + ": line 1: line too long")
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
        # A list, as PATH is: the first folder that has the file wins.
        with tempfile.TemporaryDirectory() as e:
            with open(os.path.join(e, "track-viaduct.params"), "w") as f:
                f.write(text.replace("s        = 40 MN/m / 0.6 m",
                                     "s        = 30 MN/m / 0.6 m"))
            for dirs, want in (([d, e], 20e6), ([e, d], 30e6),
                               (["", "/nonexistent", e], 30e6)):
                env = dict(os.environ, RAILTOOLS_DATA=":".join(dirs))
                p = run(["railmodel", "poles", "--freq", "300"], env=env,
                        expect=0)
                b = parse_stream(p.stdout)[0]
                t.close(float(b.meta["s"]), want / 0.6, 1e-15,
                        "RAILTOOLS_DATA=%s: the first folder with the file"
                        % ":".join(os.path.basename(x) for x in dirs))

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
    sp = [float(v) for v in b.meta["spacings_m"].split(",")]
    t.close(np.array(sp), np.array([2.5, 3.55, 13.2]), 1e-12,
            "predict without --spacing: railmatch's train-metro3, its "
            "neighbouring spacings")
    t.ok(b.meta["all_spacings"] == "no" and b.meta["min_eta"] == "0.5" and
         b.meta["max_spacing_m"] == "20" and b.meta["train"] == "train-metro3",
         "predict: railmatch's defaults (train-metro3, neighbours, "
         "|eta_r| >= 0.5, 20 m)")
    t.ok(len(b.rows) > 0 and np.all(b.col("eta_r_mag") >= 0.5),
         "predict: only |eta_r| >= 0.5 by default")
    t.close(b.col("wavelength_m"), 60 / 3.6 / b.col("freq_hz"), 1e-15,
            "wavelength V/f")
    b = parse_stream(run(["railmodel", "predict", "--vehicle",
                          "vehicle-metro"], expect=0).stdout)[0]
    t.ok(b.meta["train"] == "train-metro3" and
         b.meta["spacings_m"] == "2.5,3.55,13.2",
         "predict --vehicle reads parameters only, as in railmatch: the "
         "layout stays train-metro3", b.meta["spacings_m"])
    b = parse_stream(run(["railmodel", "predict", "--train", "vehicle-metro",
                          "--all-spacings", "--min-eta", "0"],
                         expect=0).stdout)[0]
    t.close(np.unique(b.col("spacing_m")), np.array([2.5, 13.2, 15.7, 18.2]),
            1e-12, "predict --all-spacings --min-eta 0: every spacing of "
            "the vehicle")
    t.ok(list(b.col("freq_hz")) == sorted(b.col("freq_hz")),
         "predict: rows ascend in frequency")
    x = np.array([0, -2.5, -15.7, -18.2, -21.75, -24.25, -37.45, -39.95,
                  -43.5, -46, -59.2, -61.7])
    d = np.unique(np.round(np.abs(x[:, None] - x[None, :]), 9))
    d = d[d > 0]
    for opt in ("--train",):
        p = run(["railmodel", "predict", opt, "train-metro3", "--band",
                 "400:1000"], expect=0)
        b = parse_stream(p.stdout)[0]
        adj = np.unique(np.round(-np.diff(x), 9))
        got = np.array([float(v) for v in b.meta["spacings_m"].split(",")])
        t.ok(len(got) == len(adj) and np.allclose(got, adj, rtol=0, atol=1e-9)
             and np.all(b.col("eta_r_mag") >= 0.5) and len(b.rows) > 0,
             "predict %s train-metro3: the neighbouring spacings %s and "
             "|eta_r| >= 0.5 only" % (opt, adj), "got %s, eta %s" % (
                 got, b.col("eta_r_mag")))
    # The same predictions railmatch pairs peaks with, for the same
    # options: the (spacing, frequency) sets are equal.
    for opts in ([], ["--speed", "60km/h"],
                 ["--speed", "40m/s", "--band", "300:1200", "--all-spacings",
                  "--max-spacing", "30", "--min-eta", "0.2"],
                 ["--speed", "20m/s", "--spacing", "2.5", "--spacing",
                  "3.55,6.05", "--tolerance", "5Hz"],
                 ["--speed", "30m/s", "--train", "vehicle-metro", "--set",
                  "kc=2GN/m", "--vehicle", "vehicle-metro", "--track",
                  "track-viaduct"],
                 ["--speed", "50m/s", "--tolerance", "1%", "--min-eta", "0",
                  "--set", "fra_class=3", "--set", "mw=700"]):
        mine = parse_stream(run(["railmodel", "predict"] + opts,
                                expect=0).stdout)[0]
        mset = sorted(zip(mine.col("spacing_m"), mine.col("freq_hz")))
        # railmatch reads the band from the peaks block, as railpeaks
        # leaves it (400:1000 by default), and needs a positive speed.
        mopts = opts if "--speed" in opts else opts + ["--speed", "40m/s"]
        pk = ("# rail-stream 1\n# table: peaks\n# record: a/ch1\n"
              "# band_lo_hz: 400\n# band_hi_hz: 1000\n"
              "# columns: freq_hz\n# units: Hz\n650\n")
        m = parse_stream(run(["railmatch"] + mopts, input=pk,
                             expect=0).stdout)[0]
        rset = []
        for i in range(1, int(m.meta["n_predictions"]) + 1):
            kv = dict(v.split("=") for v in m.meta["prediction_%d" %
                                                   i].split())
            rset.append((float(kv["spacing_m"]), float(kv["freq_hz"])))
        rset.sort()
        t.ok(len(mset) > 0 and mset == rset and
             mine.meta["spacings_m"] == m.meta["spacings_m"] and
             mine.meta["train"] == m.meta["train"],
             "predict %s: exactly railmatch's %d predictions, spacings and "
             "train" % (" ".join(opts) or "(defaults)", len(rset)),
             "railmatch %s\nrailmodel %s" % (rset, mset))
    p = run(["railmodel", "predict", "--train", "train-metro3",
             "--all-spacings", "--max-spacing", "100", "--min-eta", "0",
             "--band", "400:1000"], expect=0)
    b = parse_stream(p.stdout)[0]
    got = np.unique(b.col("spacing_m"))
    t.ok(len(got) == len(d) and np.allclose(got, d, rtol=0, atol=1e-9),
         "a three-car train, --all-spacings --max-spacing 100 --min-eta 0: "
         "predictions for all its %d spacings" % len(d), "got %s" % got)
    p = run(["railmodel", "predict", "--train", "train-metro3",
             "--max-spacing", "3"], expect=0)
    t.ok(parse_stream(p.stdout)[0].meta["spacings_m"] == "2.5",
         "--max-spacing 3: the wheelbase alone")
    bad(t, ["predict", "--train", "train-metro3", "--spacing", "2.5"], 2,
        "--train with --spacing", "exclude")
    bad(t, ["predict", "--min-eta", "1"], 2, "--min-eta 1", "--min-eta")
    bad(t, ["predict", "--max-spacing", "0"], 2, "--max-spacing 0",
        "--max-spacing")
    bad(t, ["predict", "--train", "train-metro3", "--max-spacing", "1"], 1,
        "no spacing up to --max-spacing", "train-metro3: no wheel spacing")

    # Speed 0: V/f is undefined, so no wavelength column (never nan).
    p = run(["railmodel", "predict", "--spacing", "2.5", "--speed", "0"],
            expect=0)
    b = parse_stream(p.stdout)[0]
    t.ok("wavelength_m" not in b.columns and "speed 0" in
         b.meta.get("wavelength", "") and len(b.rows) > 0 and
         np.all(np.isfinite(b.array())) and p.stderr == b"",
         "predict --speed 0: no wavelength_m column, the metadata says why, "
         "no nan", "columns %s" % b.columns)
    p = run(["railmodel", "predict", "--spacing", "2.5", "--speed", "40m/s",
             "--moving-irregularity"], expect=0)
    b = parse_stream(p.stdout)[0]
    t.close(b.col("wavelength_m"), 40 / b.col("freq_hz"), 1e-15,
            "--moving-irregularity keeps V/f of the train's speed")

    # -0 is printed 0.
    for extra in ([], ["--positions", "-0,-2.5"]):
        p = run(["railmodel", "forces", "--wheels", "2", "--freq", "100"] +
                extra, expect=0)
        t.ok(parse_stream(p.stdout)[0].meta["positions_m"] == "0,-2.5",
             "forces --wheels 2 %s: positions_m 0,-2.5" % " ".join(extra))

    # Files: named once; a file that sets nothing is an error.
    for opt in ("--track", "--vehicle"):
        p = run(["railmodel", "poles", opt, "nosuch"])
        err = p.stderr.decode()
        t.ok(p.returncode == 1 and err.startswith("railmodel: nosuch: ") and
             err.count("nosuch") == 1, "%s nosuch: the name once" % opt, err)
    p = run(["railmodel", "predict", "--train", "nosuch"])
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and err.startswith("railmodel: nosuch: ") and
         err.count("nosuch") == 1, "--train nosuch: the name once", err)
    with tempfile.TemporaryDirectory() as tmp:
        empty = os.path.join(tmp, "empty.params")
        open(empty, "w").close()
        comments = os.path.join(tmp, "comments.params")
        with open(comments, "w") as fh:
            fh.write("# nothing\n\n")
        for opt in ("--track", "--vehicle"):
            for f in ("/dev/null", empty, comments):
                p = run(["railmodel", "poles", "--freq", "300", opt, f])
                err = p.stderr.decode()
                t.ok(p.returncode == 1 and p.stdout == b"" and
                     err == "railmodel: %s: no parameters in this file\n" % f,
                     "%s %s: 'no parameters in this file', exit 1" % (opt, f),
                     err)
        p = run(["railmodel", "poles", "--track", tmp])
        t.ok(p.returncode == 1 and b"folder" in p.stderr,
             "--track FOLDER: exit 1", p.stderr.decode())

    # Moving irregularity: V = 0 in the receptance, V kept in the excitation.
    a = parse_stream(run(["railmodel", "receptance", "--freq", "100:900:100",
                          "--xi", "-2.5,0,2.5", "--speed", "100m/s",
                          "--moving-irregularity"], expect=0).stdout)[0]
    z = parse_stream(run(["railmodel", "receptance", "--freq", "100:900:100",
                          "--xi", "-2.5,0,2.5", "--speed", "0"],
                         expect=0).stdout)[0]
    t.ok(np.array_equal(a.array(), z.array()),
         "--moving-irregularity receptance is the V = 0 one")
    fm = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                           "--speed", "300m/s", "--moving-irregularity"],
                          expect=0).stdout)[0]
    fl = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                           "--speed", "300m/s"], expect=0).stdout)[0]
    t.ok(fm.meta["moving_irregularity"] == "yes" and
         not np.array_equal(fm.col("psd"), fl.col("psd")),
         "moving load and moving irregularity differ at 300 m/s")
    rel = np.max(np.abs(fm.col("psd") / fl.col("psd") - 1))
    fm40 = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                             "--speed", "10m/s", "--moving-irregularity"],
                            expect=0).stdout)[0]
    fl40 = parse_stream(run(["railmodel", "forces", "--freq", "100:900:100",
                             "--speed", "10m/s"], expect=0).stdout)[0]
    rel40 = np.max(np.abs(fm40.col("psd") / fl40.col("psd") - 1))
    t.ok(rel40 < rel, "the Doppler effect on the forces grows with speed "
         "(%.2g at 10 m/s, %.2g at 300 m/s)" % (rel40, rel))

    # Values given on the command line that the subcommand does not take
    # are usage errors (2), found before any output; the model's own
    # failures stay 1.
    for args, needle in (
            (["receptance", "--freq", "-5"], "--freq: -5 Hz"),
            (["poles", "--freq", "10,-1"], "--freq: -1 Hz"),
            (["eta", "--freq", "0"], "--freq: 0 Hz"),
            (["eta", "--freq", "0:100:10"], "--freq: 0 Hz"),
            (["forces", "--freq", "0"], "--freq: 0 Hz"),
            (["predict", "--band", "1:60000"], "--band: "),
            (["predict", "--band", "40000:48001"], "--band: "),
            (["predict", "--tolerance", "0"], "--tolerance: "),
            (["predict", "--tolerance", "150%"], "--tolerance: "),
            (["predict", "--spacing", "2.5,-1"], "--spacing: "),
            (["eta", "--spacing", "2.5", "--spacing", "5"], "--spacing: "),
            (["eta", "--spacing", "2.5,5"], "--spacing: "),
            (["forces", "--wheels", "4", "--spacing", "3"], "--spacing: "),
            (["forces", "--wheels", "2", "--spacing", "3", "--positions",
              "0,-3"], "--spacing: "),
            (["forces", "--wheels", "2.5"], "--wheels: "),
            (["poles", "--xi", "1"], "--xi: not an option of poles"),
            (["predict", "--freq", "100"], "--freq: not an option"),
            (["receptance", "--band", "1:2"], "--band: not an option"),
            (["eta", "--train", "train-metro3"], "--train: not an option"),
            (["poles", "--wheels", "2"], "--wheels: not an option"),
            (["poles", "--set", "b=10"], "--set: "),
            (["poles", "--set", "fra_class=2.5"], "--set: ")):
        bad(t, args, 2, " ".join(args), "railmodel: " + needle)
    bad(t, ["poles", "--freq", "300", "--speed", "900m/s"], 1,
        "beyond the critical speed: the model's failure, 1")
    with tempfile.TemporaryDirectory() as d:
        veh = os.path.join(d, "overlap.params")
        with open(veh, "w") as f:
            f.write("b = 9 m\n")
        bad(t, ["poles", "--freq", "10", "--vehicle", veh], 1,
            "a vehicle file with b > a: a data error, 1", "a = ")

    # A file option named twice is a usage error, not the last one read.
    for opt, a, b in (("--track", "track-viaduct", "track-viaduct"),
                      ("--vehicle", "vehicle-metro", "train-metro3"),
                      ("--train", "train-metro3", "vehicle-metro")):
        sub = "predict" if opt == "--train" else "poles"
        bad(t, [sub, opt, a, opt, b], 2, "%s given twice" % opt,
            "railmodel: %s: given twice" % opt)

    # The inclusive end of a grid is the decimal given, exactly.
    b = parse_stream(run(["railmodel", "receptance", "--freq", "0.3:0.9:0.3"],
                         expect=0).stdout)[0]
    t.ok(list(b.col("freq_hz")) == [0.3, 0.6, 0.9],
         "--freq 0.3:0.9:0.3: 0.3, 0.6 and 0.9 exactly", b.col("freq_hz"))
    b = parse_stream(run(["railmodel", "receptance", "--freq", "100",
                          "--xi", "-0.3:0.3:0.1"], expect=0).stdout)[0]
    t.ok(list(b.col("xi_m")) == [-0.3, -0.2, -0.1, 0, 0.1, 0.2, 0.3],
         "--xi -0.3:0.3:0.1: the decimals exactly, 0 in the middle",
         b.col("xi_m"))

    # -0 is 0 in the metadata.
    for sub in (["poles", "--freq", "100"], ["predict", "--spacing", "2.5"]):
        b = parse_stream(run(["railmodel"] + sub + ["--speed", "-0m/s"],
                             expect=0).stdout)[0]
        t.ok(b.meta["speed_mps"] == "0", "%s --speed -0: speed_mps 0" %
             sub[0], b.meta["speed_mps"])

    # --set: the class first, then explicit constants, in any order.
    def meta(sets):
        args = ["railmodel", "poles", "--freq", "100"]
        for x in sets:
            args += ["--set", x]
        return parse_stream(run(args, expect=0).stdout)[0].meta
    a = meta(["fra_Av=1e-6", "fra_class=4"])
    c = meta(["fra_class=4", "fra_Av=1e-6"])
    k4 = meta(["fra_class=4"])
    t.ok(float(a["fra_Av"]) == float(c["fra_Av"]) == 1e-6 and
         a["fra_class"] == c["fra_class"] == "4" and
         a["fra_Oc"] == c["fra_Oc"] == k4["fra_Oc"] and
         k4["fra_Av"] != a["fra_Av"],
         "--set fra_Av=1e-6 --set fra_class=4 = --set fra_class=4 --set "
         "fra_Av=1e-6: Av 1e-6, Oc of class 4", "%s %s" % (a["fra_Av"],
                                                          c["fra_Av"]))
    a = meta(["fra_Oc=2", "fra_Av=3e-6", "fra_class=1"])
    t.ok(float(a["fra_Oc"]) == 2 and float(a["fra_Av"]) == 3e-6 and
         a["fra_class"] == "1", "--set fra_Oc, fra_Av, then fra_class: the "
         "constants hold", "%s %s" % (a["fra_Oc"], a["fra_Av"]))
    # In a parameter file too.
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "irr.params")
        with open(path, "w") as f:
            f.write("fra_Av = 2e-6 m\nfra_class = 2\n")
        a = parse_stream(run(["railmodel", "poles", "--freq", "100",
                              "--track", path], expect=0).stdout)[0].meta
        t.ok(float(a["fra_Av"]) == 2e-6 and
             a["fra_class"] == "2", "a file with fra_Av before fra_class: "
             "the constant holds", a["fra_Av"])

    # The man page renders each quote by itself: no nested quotes.
    man = run(["mandoc", "-T", "utf8", os.path.join(SRC, "man",
                                                    "railmodel.1")],
              expect=0).stdout.decode()
    man = re.sub(".\b", "", man)   # overstrike (bold, underline) off
    t.ok("\u2019\u2019" not in man and "\u2018\u2018" not in man,
         "railmodel(1) renders no nested quotes", [
             l for l in man.split("\n") if "\u2019\u2019" in l])
    t.ok("\u2018yes\u2019, \u2018no\u2019 or \u2018given\u2019" in
         man.replace("\u00ad", ""), "railmodel(1): 'yes', 'no' or 'given' "
         "quoted one by one")

    # Predictions against a dense grid of eta, unwrapped by numpy.
    for L, V in ((2.5, 40.0), (5.0, 0.0), (3.55, 100.0)):
        e = parse_stream(run(["railmodel", "eta", "--spacing", repr(L),
                              "--speed", repr(V) + "m/s", "--freq", "1:1000:0.01"],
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
                              "--speed", repr(V) + "m/s", "--band", "100:1000",
                              "--min-eta", "0"],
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
