"""railsynth's usage and data errors: message form and exit status."""

import os
import tempfile

from railtest import Tap, run

tap = Tap()
tmp = tempfile.mkdtemp(prefix="synth-cli-")
out = os.path.join(tmp, "x.wav")

usage = [
    (["--tone", "440:1", out], "needs --full-scale"),
    (["--tone", "6kHz:1", "--full-scale", "2", out], "above Nyquist"),
    (["--tone", "440", "--full-scale", "2", out], "tone without amplitude"),
    (["--resonance", "500:0.1:1", "--full-scale", "2", out], "Q below 0.5"),
    (["--noise", "1:purple", "--full-scale", "2", out], "unknown colour"),
    (["--passage", "5:2", "--full-scale", "2", out], "passage backwards"),
    (["--rate", "fast", "--full-scale", "2", out], "bad rate"),
    (["--duration", "-1s", "--full-scale", "2", out], "negative duration"),
    (["--model", "--full-scale", "2", out], "--model without --speed"),
    (["--speed", "10m/s", "--full-scale", "2", out], "--speed without --model"),
    (["--full-scale", "2", os.path.join(tmp, "x.ogg")], "unknown extension"),
    (["--full-scale", "2", "-f", "mp3", out], "unknown --format"),
    (["-E", "float", "-f", "flac", out], "float FLAC"),
    (["--full-scale", "2"], "no output file"),
    (["--clip", "3", "--full-scale", "2", out], "--clip beyond full scale"),
    (["--bogus", out], "unknown option"),
]
for args, what in usage:
    r = run(["railsynth"] + args)
    tap.ok(r.returncode == 2 and r.stderr.startswith(b"railsynth: ") or
           (what == "unknown option" and r.returncode == 2),
           "usage error 2: %s" % what, r.stderr.decode())
    tap.ok(not os.path.exists(out), "no file left: %s" % what)

r = run(["railsynth", "--tone", "50:3", "--full-scale", "2", out])
tap.ok(r.returncode == 1 and r.stderr.decode().startswith("railsynth: %s: " % out)
       and not os.path.exists(out), "clipping: exit 1, 'railsynth: FILE: ...', no file",
       r.stderr.decode())
r = run(["railsynth", "--tone", "50:1", "--full-scale", "2",
         os.path.join(tmp, "no", "dir.wav")])
tap.ok(r.returncode == 1 and b"dir.wav" in r.stderr, "unwritable: exit 1", r.stderr.decode())
bad = os.path.join(tmp, "bad.txt")
with open(bad, "w") as fh:
    fh.write("# rail-stream 1\n# table: psd\n# record: a\n# columns: freq_hz\tpsd\n2\t1\n1\t1\n")
r = run(["railsynth", "--psd", bad, "-E", "float", out])
tap.ok(r.returncode == 1 and b"increase" in r.stderr, "--psd with decreasing freq: exit 1",
       r.stderr.decode())
r = run(["railsynth", "--tone", "50:1", "-d", "1ms", "-"])
tap.ok(r.returncode == 0 and r.stdout.startswith(b"t,accel\n0,0\n"), "CSV to stdout")
r = run(["railsynth", "--tone", "50:1", "--full-scale", "2", "-f", "wav", "-"])
tap.ok(r.returncode == 1, "WAV to stdout refused")
# Messages name the option and its argument, or the file, once.
r = run(["railsynth", "--tone", "6000:1", "--full-scale", "2", out])
tap.ok(r.returncode == 2 and r.stderr.decode().startswith(
    "railsynth: --tone 6000:1: tone frequency") and b"Nyquist" in r.stderr,
    "--tone above Nyquist: 'railsynth: --tone 6000:1: ... Nyquist ...'",
    r.stderr.decode())
r = run(["railsynth", "--resonance", "6kHz:3:1", "--full-scale", "2", out])
tap.ok(r.returncode == 2 and r.stderr.decode().startswith(
    "railsynth: --resonance 6kHz:3:1: ") and b"Nyquist" in r.stderr,
    "--resonance above Nyquist names the option", r.stderr.decode())
for opt in ("--track", "--vehicle"):
    r = run(["railsynth", "--model", "--speed", "10m/s", opt, "nosuch-params",
             "--full-scale", "2", out])
    e = r.stderr.decode()
    tap.ok(r.returncode == 1 and e.startswith("railsynth: nosuch-params: ")
           and e.count("nosuch-params") == 1,
           "%s nosuch: the file named once" % opt, e)
for enc in ("pcm16", "pcm24", "float"):
    r = run(["railsynth", "-f", "csv", "-E", enc, "--tone", "50:1", "-d",
             "1ms", os.path.join(tmp, "x.csv")])
    tap.ok(r.returncode == 2 and b"--encoding" in r.stderr and
           not os.path.exists(os.path.join(tmp, "x.csv")),
           "-f csv -E %s: usage error" % enc, r.stderr.decode())
r = run(["railsynth", "-E", "float", "--tone", "50:1", "-d", "1ms", "-"])
tap.ok(r.returncode == 2, "-E with CSV on stdout: usage error")
# Byte for byte the same output for the same options, whenever it is made:
# no timestamp (libsndfile's PEAK chunk of float WAV carries one).
import time
encodings = [("wav", "pcm16"), ("wav", "pcm24"), ("wav", "float"),
             ("flac", "pcm16"), ("flac", "pcm24"), ("csv", None)]
first = {}
for fmt, enc in encodings:
    args = ["--tone", "100:1", "--noise", "0.1", "-d", "1s", "-c", "2"]
    if enc is not None:
        args += ["-E", enc, "--full-scale", "4"]
    path = os.path.join(tmp, "r1-%s-%s.%s" % (fmt, enc, fmt))
    run(["railsynth"] + args + [path], expect=0)
    first[(fmt, enc)] = (args, path)
time.sleep(1.1)
for (fmt, enc), (args, path) in first.items():
    again = os.path.join(tmp, "r2-%s-%s.%s" % (fmt, enc, fmt))
    run(["railsynth"] + args + [again], expect=0)
    with open(path, "rb") as a, open(again, "rb") as b:
        tap.ok(a.read() == b.read(), "%s %s: two runs 1.1 s apart are "
               "identical, byte for byte" % (fmt, enc or ""))

# Bad values on the command line are usage errors (2) before any file is
# made; failures of the data or the model stay 1.
def usage_error(args, needle, what):
    target = args[-1]
    r = run(["railsynth"] + args)
    e = r.stderr.decode()
    tap.ok(r.returncode == 2 and e.startswith("railsynth: " + needle) and
           (target == "-" or not os.path.exists(target)) and r.stdout == b"",
           "usage error 2: %s" % what, "exit %d, %r" % (r.returncode, e))

usage_error(["-r", "10000.5", "--tone", "1:1", "--full-scale", "10", out],
            "--rate: ", "a rate of 10000.5 Hz for WAV")
usage_error(["-r", "10000.5", "--tone", "1:1", "--full-scale", "10",
             os.path.join(tmp, "x.flac")], "--rate: ", "10000.5 Hz for FLAC")
usage_error(["-r", "700kHz", "-d", "1ms", "--tone", "1:1", "--full-scale",
             "10", os.path.join(tmp, "x.flac")], "--rate: ",
            "a rate beyond FLAC's 655350 Hz")
usage_error(["-c", "9", "-d", "1ms", "--tone", "1:1", "--full-scale", "10",
             os.path.join(tmp, "x.flac")], "--channels: ",
            "9 channels of FLAC")
usage_error(["--model", "--speed", "0", "-d", "1s", "-f", "csv",
             os.path.join(tmp, "x.csv")], "--speed: ", "--model --speed 0")
usage_error(["--model", "--speed", "-0m/s", "-d", "1s", "-f", "csv",
             os.path.join(tmp, "x.csv")], "--speed: ", "--model --speed -0")
for opt in ("--track", "--vehicle"):
    usage_error(["--model", "--speed", "10m/s", opt, "track-viaduct", opt,
                 "vehicle-metro", "-f", "csv", os.path.join(tmp, "x.csv")],
                opt + ": ", "%s given twice" % opt)
usage_error(["--ramp", "0.5", "--tone", "10:1", "-f", "csv",
             os.path.join(tmp, "x.csv")], "--ramp: ", "--ramp without --passage")
usage_error(["--ramp", "3", "--passage", "1:6", "--tone", "10:1", "-f", "csv",
             os.path.join(tmp, "x.csv")], "--ramp: ",
            "--ramp beyond half the passage")
usage_error(["--colour", "pink", "--tone", "10:1", "-f", "csv",
             os.path.join(tmp, "x.csv")], "--colour: ", "--colour without --noise")
r = run(["railsynth", "--ramp", "2.5", "--passage", "1:6", "--colour", "pink",
         "--noise", "0.1", "--tone", "10:1", "-d", "1ms", "-"])
tap.ok(r.returncode == 0, "--ramp half the passage, --colour with --noise",
       r.stderr.decode())
r = run(["railsynth", "-r", "10000.5", "--tone", "1:1", "-d", "1ms", "-"])
tap.ok(r.returncode == 0 and r.stdout.startswith(b"t,accel\n"),
       "CSV takes any rate (10000.5 Hz)", r.stderr.decode())
r = run(["railsynth", "-r", "655350", "-d", "1ms", "--tone", "1:1",
         "--full-scale", "10", os.path.join(tmp, "ok.flac")])
tap.ok(r.returncode == 0, "FLAC at 655350 Hz", r.stderr.decode())
r = run(["railsynth", "-c", "8", "-d", "1ms", "--tone", "1:1",
         "--full-scale", "10", os.path.join(tmp, "ok8.flac")])
tap.ok(r.returncode == 0, "FLAC with 8 channels", r.stderr.decode())

# A sum that overflows is not written as inf: an error (1), no file.
for args, name in ((["--tone", "100:1e308", "--tone", "100:1e308"], "x.csv"),
                   (["--tone", "100:1e300", "-E", "float"], "x.wav")):
    path = os.path.join(tmp, name)
    r = run(["railsynth"] + args + ["-d", "10ms", path])
    e = r.stderr.decode()
    tap.ok(r.returncode == 1 and e.startswith("railsynth: %s: " % path) and
           not os.path.exists(path), "%s: a signal beyond %s is an error, "
           "no file" % (" ".join(args), "double" if name.endswith("csv")
                        else "32-bit float"), e)

# --set: a class first, then the constants, in any order.
def model_csv(sets):
    r = run(["railsynth", "--model", "--speed", "20m/s", "-d", "0.2s", "-r",
             "2kHz"] + sum((["--set", x] for x in sets), []) + ["-"],
            expect=0)
    return r.stdout
tap.ok(model_csv(["fra_Av=1e-6", "fra_class=4"]) ==
       model_csv(["fra_class=4", "fra_Av=1e-6"]) !=
       model_csv(["fra_class=4"]),
       "--set fra_Av=1e-6 --set fra_class=4: the same signal in either "
       "order, and not class 4's own")

r = run(["railsynth", "-V"])
tap.ok(r.returncode == 0 and r.stdout.startswith(b"railsynth (railtools) "), "--version")
tap.done()
