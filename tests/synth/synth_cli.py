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
    (["--speed", "10", "--full-scale", "2", out], "--speed without --model"),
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
    r = run(["railsynth", "--model", "--speed", "10", opt, "nosuch-params",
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
r = run(["railsynth", "-V"])
tap.ok(r.returncode == 0 and r.stdout.startswith(b"railsynth (railtools) "), "--version")
tap.done()
