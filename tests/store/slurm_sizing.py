"""How contrib/slurm/railstore-array.sh sizes its array (rail-store(5)):
-b FILES makes as many tasks as batches of FILES the list needs, -t TASKS
at most TASKS tasks, each of the batch ceil(n / TASKS) that the longest
of TASKS tasks would have (so as soon done, with fewer tasks to start:
6 recordings and -t 4 make 3 tasks of 2), the list's non-empty lines
counted, names with spaces and quotes among them;
a number that is not a positive integer is refused with a message and
exit 1, nothing submitted.  Only the submission is looked at here, with
an sbatch of the test's own on PATH that records what it was asked (the
real cluster: store_slurm.py, bench/scale/scale.py --slurm)."""
import os
import shutil
import stat
import subprocess
import tempfile

from railtest import SRC, Tap

t = Tap()
SCRIPT = os.path.join(SRC, "contrib", "slurm", "railstore-array.sh")
tmp = tempfile.mkdtemp(prefix="slurm_sizing.")
os.chdir(tmp)
os.makedirs("bin")
with open("bin/sbatch", "w") as f:
    f.write("#!/bin/sh\nprintf '%s\\n' \"$*\" >> \"$SBATCH_LOG\"\necho 7\n")
os.chmod("bin/sbatch", stat.S_IRWXU)
env = dict(os.environ, PATH=os.path.abspath("bin") + os.pathsep +
           os.environ.get("PATH", ""), SBATCH_LOG=os.path.abspath("log"))
env.pop("RAILSTORE_WAIT", None)
names = ["runs/a.wav", "runs/b c.wav", "", "runs/d 'q'.wav", "runs/e.wav",
         'runs/f "g".wav', "runs/h.wav", ""]
with open("list.txt", "w") as f:
    f.write("".join(n + "\n" for n in names))
n = sum(1 for x in names if x)      # 6 recordings


def submit(*opts):
    if os.path.exists("log"):
        os.remove("log")
    p = subprocess.run(["bash", SCRIPT] + list(opts) + ["list.txt",
                       "survey.h5", "--meta-file", "speeds.csv"], env=env,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    calls = open("log").read().splitlines() if os.path.exists("log") else []
    return p, calls


for opts, tasks, per in [(("-t", "4"), 3, 2), (("-t", "3"), 3, 2), (("-t", "2"), 2, 3),
                         (("-t", "1"), 1, 6), (("-t", "9"), 6, 1),
                         (("-b", "4"), 2, 4), ((), 1, 25)]:
    p, calls = submit(*opts)
    arr = [c for c in calls if "--array=" in c]
    want = "--array=0-%d %s task list.txt survey.h5 %d --meta-file " \
        "speeds.csv" % (tasks - 1, SCRIPT, per)
    t.ok(p.returncode == 0 and len(calls) == 2 and len(arr) == 1 and
         want in arr[0] and "dependency=afterany:7" in calls[1],
         "%s for %d recordings: %d tasks of %d, then the merge after any "
         "outcome" % (" ".join(opts) or "no option", n, tasks, per),
         "exit %d, %s\n%s" % (p.returncode, p.stderr.decode(), calls))
for opts in (("-t", "0"), ("-t", "x"), ("-t", "-2"), ("-b", "0"),
             ("-b", "07")):
    p, calls = submit(*opts)
    err = p.stderr.decode()
    t.ok(p.returncode == 1 and err.startswith("railstore-array.sh: %s %s:"
                                              % opts) and not calls,
         "%s %s: refused with a message, nothing submitted" % opts,
         "exit %d, %s, %s" % (p.returncode, err, calls))
shutil.rmtree(tmp)
t.done()
