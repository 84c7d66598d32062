"""The recipes of rail-store(5) for more cores on one machine, as the page
gives them (each literal block of its "More cores on one machine" section,
run under bash with pipefail, the built tools first on PATH), on a campaign
whose names hold spaces and quotes: every recording gets its complete
record, once, with the psd, peaks and matches that one process gives (read
with h5py)."""

import os
import shutil
import subprocess
import tempfile

import h5py

from railtest import SRC, Tap, program, run, tool
from storegen import records, same_bits

t = Tap()
program("parallel")  # the first recipe runs it: missing, it fails with its package


def blocks(page, section):
    """The literal blocks of a .Ss section, as shell text."""
    out, cur, inside, bd = [], None, False, False
    for line in open(page, encoding="utf-8"):
        line = line.rstrip("\n")
        if line.startswith((".Ss ", ".Sh ")):
            inside = line[4:].strip() == section
            continue
        if not inside:
            continue
        if line.startswith(".Bd -literal"):
            bd, cur = True, []
        elif line.startswith(".Ed") and bd:
            bd = False
            out.append("\n".join(cur) + "\n")
        elif bd:
            cur.append(line.replace("\\e", "\\").replace("\\&", ""))
    return out


recipes = blocks(os.path.join(SRC, "man", "rail-store.5"),
                 "More cores on one machine")
t.ok(len(recipes) == 2 and "parallel" in recipes[0] and
     "xargs" in recipes[1], "rail-store(5): the GNU parallel and the xargs "
     "recipe", recipes)
tmp = tempfile.mkdtemp(prefix="store_recipes.")
os.chdir(tmp)
os.makedirs("runs")
names = ["runs/run01.wav", "runs/run 02.wav", "runs/run03 'q'.wav",
         'runs/run04 "d".wav', "runs/run05.wav", "runs/run06.wav"]
with open("speeds.csv", "w") as f:
    f.write("file,speed [km/h]\n")
    for i, n in enumerate(names):
        f.write('"%s",%d\n' % (os.path.basename(n).replace('"', '""'),
                               50 + 7 * i))
for i, n in enumerate(names):
    run(["railsynth", "-d", "3", "-s", str(i + 1), "--full-scale", "1",
         "--tone", "%d:0.1" % (530 + 45 * i), "--noise", "0.01", n],
        expect=0)
env = dict(os.environ, PATH=os.path.abspath(tool("")) + os.pathsep +
           os.environ.get("PATH", ""))
p = subprocess.run(["bash", "-o", "pipefail", "-c", 'railwelch -o ref.h5 '
                    '--meta-file speeds.csv -- "$@" | railpeaks | railmatch '
                    '> /dev/null', "sh"] + names, env=env,
                   stderr=subprocess.PIPE)
t.ok(p.returncode == 0, "one process: the reference", p.stderr.decode())


def read_store(path):
    out = {}
    with h5py.File(path, "r") as f:
        for r in records(f):
            d = {}
            f["records/" + r].visititems(
                lambda n, o: d.__setitem__(n, o[()])
                if isinstance(o, h5py.Dataset) else None)
            out[r] = d
    return out


want = read_store("ref.h5")
for i, text in enumerate(recipes):
    for x in ("survey.h5", "survey.h5.d", "files.txt", "matches.txt"):
        if os.path.isdir(x):
            shutil.rmtree(x)
        elif os.path.exists(x):
            os.remove(x)
    p = subprocess.run(["bash", "-o", "pipefail", "-e", "-c", text],
                       env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=300)
    got = read_store("survey.h5") if os.path.exists("survey.h5") else {}
    bad = [r for r in want if r not in got or sorted(got[r]) !=
           sorted(want[r]) or not all(same_bits(got[r][k], want[r][k])
                                      for k in want[r])]
    t.ok(p.returncode == 0 and len(want) == len(names) and
         sorted(got) == sorted(want) and not bad and
         all("matches/freq_hz" in want[r] for r in want),
         "recipe %d: every recording's record, once, as one process gives "
         "it (names with spaces and quotes)" % (i + 1),
         "exit %d, %s\nmissing %s, extra %s, differ %s" % (
             p.returncode, p.stderr.decode()[-2000:],
             sorted(set(want) - set(got)), sorted(set(got) - set(want)),
             bad))
t.done()
