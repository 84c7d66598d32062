"""Units that cannot be mistaken (issue 13), in every tool: a speed
without a unit is a usage error (railmatch, railmodel, railsynth, and
railwelch --meta speed=), a stream's speed key without one a data error
for its record; a model parameter outside the range of real tracks and
vehicles warns naming the likely mistake, from --set or from a parameter
file, in railmodel, railmatch and railsynth, and the defaults do not."""
import os
import tempfile

import numpy as np
import scipy.io.wavfile

from railtest import Tap, run

t = Tap()
os.chdir(tempfile.mkdtemp(prefix="units-cli-"))
scipy.io.wavfile.write("a.wav", 10000, (0.1 * np.random.default_rng(3)
                                        .standard_normal(20000))
                       .astype(np.float32))
MSG = "'60' has no unit: give a unit: 60km/h or 16.7m/s"
PEAKS = ("# rail-stream 1\n# table: peaks\n# record: r/ch1\n"
         "# band_lo_hz: 400\n# band_hi_hz: 1000\n# df_hz: 1\n%s"
         "# columns: freq_hz\tpsd\tprominence\n# units: Hz\tm2 s-4 Hz-1\t"
         "m2 s-4 Hz-1\n660\t1\t1\n")


def tool(args, stdin=None):
    p = run(args, input=stdin, timeout=120)
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


# ---- speeds
for args, opt in ((["railmatch", "--speed", "60"], "--speed"),
                  (["railmodel", "poles", "--freq", "300", "--speed", "60"],
                   "--speed"),
                  (["railsynth", "--model", "--speed", "60", "x.csv"],
                   "--speed"),
                  (["railwelch", "--meta", "speed=60", "a.wav"],
                   "--meta speed")):
    st, out, err = tool(args, stdin="")
    t.ok(st == 2 and out == b"" and
         err.startswith("%s: %s: %s\n" % (args[0], opt, MSG)),
         "%s %s 60: a usage error asking for a unit" % (args[0], opt), err)
st, out, err = tool(["railwelch", "--meta", "speed=60km/h", "a.wav"])
t.ok(st == 0 and b"# speed_mps: 16.66666666666666" in out,
     "railwelch --meta speed=60km/h sets speed_mps", err)
for v in ("0km/h", "0", "-3m/s"):
    st, out, err = tool(["railwelch", "--meta", "speed=" + v, "a.wav"])
    t.ok(st == 2 and out == b"" and err.startswith(
        "railwelch: --meta speed: %s is not positive\n" % v),
        "railwelch --meta speed=%s: a usage error, as railmatch's" % v, err)
st, out, err = tool(["railmodel", "poles", "--freq", "300", "--speed", "0"])
t.ok(st == 0, "railmodel --speed 0 needs no unit", err)
st, out, err = tool(["railmatch"], stdin=PEAKS % "# speed: 60\n")
t.ok(st == 1 and out == b"" and MSG in err,
     "a stream's 'speed: 60' is a data error asking for a unit", err)
st, out, err = tool(["railmatch"], stdin=PEAKS % "# speed: 60km/h\n")
t.ok(st == 0 and b"# table: matches" in out, "a stream's 'speed: 60km/h' is "
     "matched", err)

# ---- implausible parameters
S40 = "s = 40 N/m2 is 10^6 below any track: did you mean 40MN/m2?"
for args in (["railmodel", "poles", "--freq", "300", "--speed", "0",
              "--set", "s=40"],
             ["railsynth", "--model", "--speed", "60km/h", "-d", "0.5s",
              "--set", "s=40", "m.csv"]):
    st, out, err = tool(args)
    t.ok(("railsynth: %s\n" % S40 if args[0] == "railsynth" else
          "railmodel: %s\n" % S40) in err,
         "%s --set s=40 warns: '%s'" % (args[0], S40), err)
st, out, err = tool(["railmatch", "--speed", "60km/h", "--set", "s=40"],
                    stdin=PEAKS % "")
t.ok(("railmatch: %s\n" % S40) in err, "railmatch --set s=40 warns", err)
for sets, want in (("mb=20.45", "mb = 20.45 kg is 10^3 below any vehicle: "
                    "did you mean 20.45t?"),
                   ("a=7850", "a = 7850 m is above any vehicle: did you "
                    "mean 7850mm?"),
                   ("EI=6.42", "EI = 6.42 N m2 is 10^6 below any rail: did "
                    "you mean 6.42MN m2?"),
                   ("kc=1e13", "kc = 1e+13 N/m is outside the range of real "
                    "wheel-rail contacts (1e+07 to 1e+11 N/m)")):
    st, out, err = tool(["railmodel", "receptance", "--freq", "300",
                         "--speed", "0", "--set", sets])
    t.ok(st == 0 and err == "railmodel: %s\n" % want,
         "--set %s: one warning naming the likely mistake" % sets, err)
open("soft.params", "w").write("# a track file with a unit left out\n"
                               "s = 40\n")
st, out, err = tool(["railmodel", "poles", "--freq", "300", "--speed", "0",
                     "--track", "soft.params"])
t.ok(st == 0 and err == "railmodel: %s\n" % S40,
     "a parameter file's s = 40 warns the same way", err)
st, out, err = tool(["railmodel", "poles", "--freq", "300", "--speed", "0",
                     "--set", "s=40MN/m2"])
t.ok(st == 0 and err == "", "s=40MN/m2 and the defaults: no warning", err)
t.done()
