"""The manual as tests (jq's idea): every command line of the literal
blocks of the EXAMPLES section of every man/*.1 page runs, in a scratch
directory holding runs/run01.wav, runs/run02.wav and runs/run03.wav (10 kHz,
30 s, one channel, metro pass-bys made by railsynth), with the built tools
first on PATH, under bash with pipefail, and must exit 0.  One TAP line per example; the examples of
one page run in order in one directory, so that a later example may use the
files of an earlier one."""

import glob
import os
import re
import shutil
import subprocess
import tempfile

import railtest
from railtest import BUILD, SRC, Tap

TOOLS = ["railwelch", "railpeaks", "railmatch", "railmodel", "railsynth",
         "railplot", "railstore", "railreport", "railfit"]

railtest.plot_suppressions()

# mdoc escapes that may appear in a literal display.
ESCAPES = [("\\-", "-"), ("\\e", "\\"), ("\\&", ""), ("\\(ba", "|"),
           ("\\(ti", "~"), ("\\(ha", "^"), ("\\(aq", "'"), ("\\(dq", '"'),
           ("\\ ", " "), ("\\~", " "), ("\\(em", "--"), ("\\(en", "-")]


def examples(page):
    """The command lines of the literal blocks of .Sh EXAMPLES, in order."""
    out = []
    in_ex = in_bd = False
    with open(page, encoding="utf-8") as fh:
        for line in fh:
            line = line.rstrip("\n")
            if line.startswith(".Sh "):
                in_ex = line.split(None, 1)[1].strip() == "EXAMPLES"
                in_bd = False
                continue
            if not in_ex:
                continue
            if re.match(r"^\.Bd\s+-literal\s+-offset\s+indent\b", line):
                in_bd = True
                continue
            if line.startswith(".Ed"):
                in_bd = False
                continue
            if not in_bd or line.startswith(".") or line.startswith("\\\""):
                continue
            for a, b in ESCAPES:
                line = line.replace(a, b)
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            out.append(line)
    return out


def make_runs(dest):
    """Three metro pass-bys (railsynth), 10 kHz, 30 s, 1 channel."""
    os.makedirs(dest)
    synth = os.path.join(BUILD, "tools", "railsynth")
    for i, (res, seed) in enumerate(((655, 1), (720, 2), (965, 3)), 1):
        cmd = [synth, "-r", "10kHz", "-d", "30s", "-c", "1", "--seed", str(seed),
               "--model", "--speed", "60km/h",
               "--resonance", "%d:40:3" % res, "--noise", "0.5:pink",
               "--hum", "0.3", "--dc", "0.1", "--passage", "%d:%d" % (3 + i, 25 + i),
               "--full-scale", "200", os.path.join(dest, "run%02d.wav" % i)]
        p = subprocess.run(cmd, stderr=subprocess.PIPE)
        if p.returncode != 0:
            return p.stderr.decode(errors="replace")
    return None


def main():
    tap = Tap()
    pages = sorted(glob.glob(os.path.join(SRC, "man", "*.1")))
    work = tempfile.mkdtemp(prefix="man-examples-")
    runs = os.path.join(work, "runs-master")
    err = make_runs(runs)
    if not tap.ok(err is None, "railsynth makes runs/run0[123].wav", err):
        tap.done()
    names = [os.path.basename(p)[:-2] for p in pages]
    for t in TOOLS:
        tap.ok(t in names, "%s has a man page" % t)
    env = dict(os.environ)
    env["PATH"] = os.path.join(BUILD, "tools") + os.pathsep + env.get("PATH", "")
    for page in pages:
        name = os.path.basename(page)
        cmds = examples(page)
        tap.ok(len(cmds) > 0, "%s: has runnable EXAMPLES" % name)
        scratch = os.path.join(work, name)
        os.makedirs(scratch)
        shutil.copytree(runs, os.path.join(scratch, "runs"))
        for cmd in cmds:
            try:
                p = subprocess.run(["/bin/bash", "-o", "pipefail", "-c", cmd],
                                   cwd=scratch, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, timeout=120)
                rc, detail = p.returncode, p.stderr.decode(errors="replace")[-2000:]
            except subprocess.TimeoutExpired:
                rc, detail = -1, "timed out after 120 s"
            # With pipefail, 128 + SIGPIPE means that the rightmost failing
            # stage was killed because a later one (head) stopped reading,
            # and every stage after it succeeded: a success, as in a shell.
            if rc == 141:
                rc = 0
            tap.ok(rc == 0, "%s: %s" % (name, cmd),
                   "exit %d\n%s" % (rc, detail))
    shutil.rmtree(work, ignore_errors=True)
    tap.done()


main()
