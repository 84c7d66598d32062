"""The campaign recipes of rail-store(5), run as the page writes them: the
speed log, the GNU parallel pipeline and the Slurm array script (each task
run here with its SLURM_ARRAY_TASK_ID, as Slurm would), then the merge.
Every record must reach railmatch with the speed of its row in the log
(not a failure for want of a speed), and the merged survey must hold every
record with that speed (h5py)."""
import os
import re
import shutil
import subprocess
import tempfile

import h5py

from railtest import SRC, Tap, parse_stream, program, run, tool

t = Tap()
page = open(os.path.join(SRC, "man", "rail-store.5"), encoding="utf-8").read()


def literal_after(marker):
    """The first .Bd -literal block after marker, as plain text."""
    at = page.index(marker)
    m = re.search(r"^\.Bd -literal[^\n]*\n(.*?)^\.Ed$", page[at:],
                  re.S | re.M)
    return m.group(1).replace("\\e", "\\")


log = literal_after("Each recording's speed")
par = literal_after("With GNU parallel")
slurm = literal_after("With a Slurm job array")
merge = "railstore merge -o survey.h5 shard*.h5"
t.ok(merge in par and "--meta-file speeds.csv" in par and
     "--meta-file speeds.csv" in slurm, "the recipes pass the speed log")

KMH = 1000 / 3600.0
rows = [l.split(",") for l in log.strip().splitlines()]
speeds = {r[0]: float(r[1]) * KMH for r in rows[1:]}
t.ok(rows[0][:2] == ["file", "speed [km/h]"] and len(speeds) >= 2,
     "the page's log has a speed per file", log)

env = dict(os.environ)
env["PATH"] = os.path.abspath(tool("")) + os.pathsep + env["PATH"]


def campaign(tag):
    d = tempfile.mkdtemp(prefix="recipe-%s-" % tag)
    os.makedirs(os.path.join(d, "runs"))
    with open(os.path.join(d, "speeds.csv"), "w") as f:
        f.write(log)
    for i, name in enumerate(sorted(speeds)):
        run(["railsynth", "--model", "--speed", "%.17gm/s" % speeds[name],
             "-d", "3s", "-E", "float", "-s", str(i + 1),
             os.path.join(d, "runs", name)], expect=0)
    return d


def check_survey(d, desc):
    with h5py.File(os.path.join(d, "survey.h5"), "r") as f:
        for name, v in speeds.items():
            rec = "records/runs/%s/ch1" % os.path.splitext(name)[0]
            got = f[rec].attrs.get("speed_mps") if rec in f else None
            t.ok(got is not None and abs(got - v) <= 1e-12 * v,
                 "%s: %s in the survey with speed_mps %.6g" % (desc, rec, v),
                 got)


def check_matches(text, desc):
    b = [x for x in parse_stream(text) if x.table == "matches"]
    got = {x.record: float(x.meta["speed_mps"]) for x in b}
    want = {"runs/%s/ch1" % os.path.splitext(n)[0]: v
            for n, v in speeds.items()}
    t.ok(set(got) == set(want) and all(abs(got[k] - want[k]) <= 1e-12 *
         want[k] for k in want), "%s: one matches block per recording, "
         "each at its own speed" % desc, got)


# ---- GNU parallel, as written ----
program("parallel")  # the recipe calls it: missing, it fails with its package
d = campaign("parallel")
p = subprocess.run(["sh", "-c", par], cwd=d, env=env, stdout=subprocess.PIPE,
                   stderr=subprocess.PIPE, timeout=300)
err = p.stderr.decode()
t.ok(p.returncode == 0 and "railmatch" not in err and "railwelch" not in err,
     "GNU parallel recipe: exit 0, no tool complains", err)
check_matches(open(os.path.join(d, "matches.txt")).read(), "GNU parallel")
check_survey(d, "GNU parallel")
shutil.rmtree(d)

# ---- Slurm array script: every task of the array, then the merge ----
d = campaign("slurm")
script = os.path.join(d, "job.sh")
with open(script, "w") as f:
    f.write(slurm)
m = re.search(r"#SBATCH --array=(\d+)-(\d+)", slurm)
ok = True
for task in range(int(m.group(1)), int(m.group(2)) + 1):
    e = dict(env, SLURM_ARRAY_TASK_ID=str(task))
    p = subprocess.run(["sh", script], cwd=d, env=e, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=120)
    if p.returncode != 0 or p.stderr:
        ok = t.ok(False, "Slurm task %d: exit 0, silent" % task,
                  p.stderr.decode())
        break
t.ok(ok, "Slurm: every task of the array runs clean (empty ones too)")
p = subprocess.run(["sh", "-c", merge], cwd=d, env=env,
                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
t.ok(p.returncode == 0, "Slurm: the merge", p.stderr)
out = "".join(open(os.path.join(d, "out", f)).read()
              for f in sorted(os.listdir(os.path.join(d, "out"))))
check_matches(out, "Slurm")
check_survey(d, "Slurm")
shutil.rmtree(d)
t.done()
