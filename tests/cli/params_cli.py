"""One parameter loading sequence, one exit status per cause, in every
tool that takes --track, --vehicle and --set (railmodel, railmatch,
railsynth): a parameter file that is missing, malformed or impossible with
the others is a data error (exit 1, a message naming the fault), a --set
that is malformed or makes the values impossible is a usage error (exit 2,
"--set: ..."); a --set that mends the files is accepted."""
import os
import tempfile

from railtest import Tap, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="params_cli.")
bad_track = os.path.join(tmp, "track.txt")
with open(bad_track, "w") as f:
    f.write("# a logger's export, not a track\r\nEI = -5 N m2\r\n")
overlap = os.path.join(tmp, "vehicle.txt")
with open(overlap, "w") as f:
    f.write("# bogies that would overlap\na = 1 m\nb = 2 m\n")
missing = os.path.join(tmp, "nonexistent.txt")
wav = os.path.join(tmp, "out.wav")

# How each tool is asked for a model, so that only the parameters decide.
TOOLS = {
    "railmodel": (["railmodel", "forces", "--freq", "10"], ""),
    "railmatch": (["railmatch", "--speed", "20m/s", "--no-store"], ""),
    "railsynth": (["railsynth", "--model", "--speed", "20m/s", "-d", "0.1",
                   "-E", "float", wav], None),
}
CASES = [
    ("--track naming a missing file", ["--track", missing], 1,
     "nonexistent.txt"),
    ("--track with an impossible value", ["--track", bad_track], 1,
     "EI"),
    ("--vehicle whose values are impossible together", ["--vehicle", overlap],
     1, "parameters: a = 1 m must exceed b = 2 m"),
    ("--set that is not NAME=VALUE", ["--set", "nonsense"], 2,
     "--set: 'nonsense'"),
    ("--set that makes a value impossible", ["--set", "EI=-1"], 2,
     "--set: EI"),
    ("--set of an unknown name", ["--set", "zeta=1"], 2, "--set: "),
]
for name, (base, stdin) in TOOLS.items():
    for what, args, status, msg in CASES:
        p = run(base + args, input=stdin)
        err = p.stderr.decode()
        t.ok(p.returncode == status and msg in err and
             err.startswith(name + ": ") and "Segmentation" not in err,
             "%s: %s: exit %d, %r" % (name, what, status, msg),
             "exit %d: %s" % (p.returncode, err))
    # A --set that mends the files is the user's fix: accepted.
    p = run(base + ["--vehicle", overlap, "--set", "a=3"], input=stdin)
    t.ok(p.returncode == 0, "%s: --set a=3 mends the overlapping bogies"
         % name, p.stderr.decode())
t.done()
