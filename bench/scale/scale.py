#!/usr/bin/python3
"""The ways to use more cores (rail-store(5), CAMPAIGNS ON MANY MACHINES)
against one pipeline, side by side in one run (issue 22).

First each tool's start (TOOL --version, which touches no store) against
/bin/true, interleaved so that the machine's load falls on both alike:
median wall time and CPU time (user + system) per run.  Then the same
campaign of pass-bys (railsynth, short) through:

  one      railwelch -o survey.h5 --meta-file speeds.csv FILES |
           railpeaks | railmatch
  parallel GNU parallel -X -j J, one batch of files per job slot, into
           one store
  xargs    xargs -0 -P J -n N sh -c '...' into one store, N = files / J
  shards   GNU parallel -X -j J, a shard per job, then railstore merge
           (the recipe across machines)
  slurm    contrib/slurm/railstore-array.sh -t J with --slurm, on a
           cluster of one node started for it (tests/store/slurmlocal.py)

and a writer's fixed cost: one pipeline over 1 file against the cost per
file over all of them.  The ratio is one pipeline's wall time over the
recipe's: 1 is as fast, above 1 faster.  Give a reference build (e.g. of
the previous commit) to print its tool start beside these.

    /usr/bin/python3 bench/scale/scale.py [BUILD] [REF_BUILD] [-n 200]
        [-d 10] [-j 2] [--starts 300] [--repeat 3]
"""

import argparse
import os
import resource
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ap = argparse.ArgumentParser()
ap.add_argument("build", nargs="?", default="build")
ap.add_argument("ref", nargs="?")
ap.add_argument("-n", type=int, default=200, help="pass-bys")
ap.add_argument("-d", type=float, default=10, help="seconds each")
ap.add_argument("-j", type=int, default=os.cpu_count() or 2, help="jobs")
ap.add_argument("--starts", type=int, default=300,
                help="runs of each tool's start")
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--slurm", action="store_true",
                help="run the Slurm array too (needs a cluster)")
ap.add_argument("--keep", help="work folder to keep (and reuse)")
a = ap.parse_args()
src = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))
builds = [os.path.abspath(a.build)] + ([os.path.abspath(a.ref)] if a.ref
                                         else [])
work = a.keep or tempfile.mkdtemp(prefix="bench_scale.")
os.makedirs(work, exist_ok=True)
os.chdir(work)
TOOLS = ["railwelch", "railpeaks", "railmatch", "railstore", "railfit",
         "railmodel", "railsynth", "railplot", "railreport"]


def t(b, name):
    return os.path.join(b, "tools", name)


def label(b):
    return "/".join(b.rstrip("/").split("/")[-2:])[-21:]


def cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


# ---------------------------------------------------------------- start-up
def starts(cmds, n):
    """Median wall and mean CPU seconds of each argv, runs interleaved."""
    wall = [[] for _ in cmds]
    cpus = [0.0] * len(cmds)
    for _ in range(n):
        for i, c in enumerate(cmds):
            c0, w0 = cpu(), time.perf_counter()
            subprocess.run(c, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
            wall[i].append(time.perf_counter() - w0)
            cpus[i] += cpu() - c0
    return [(statistics.median(w), c / n) for w, c in zip(wall, cpus)]


def nlibs(path):
    p = subprocess.run(["ldd", path], stdout=subprocess.PIPE,
                       stderr=subprocess.DEVNULL)
    return sum(1 for l in p.stdout.decode().splitlines() if "=>" in l)


print("Tool start (--version, no store), %d runs each, interleaved with "
      "/bin/true; ms" % a.starts)
cmds = [["/bin/true"]]
rows = [("/bin/true", "", 1)]
for b in builds:
    for name in TOOLS:
        if os.path.exists(t(b, name)):
            cmds.append([t(b, name), "--version"])
            rows.append((name, label(b), nlibs(t(b, name))))
res = starts(cmds, a.starts)
true_w, true_c = res[0]
print("%-11s %-21s %5s %8s %8s %9s %9s" % ("tool", "build", "libs",
                                           "wall", "cpu", "wall-true",
                                           "cpu-true"))
for (name, bl, nl), (w, c) in zip(rows, res):
    print("%-11s %-21s %5d %8.2f %8.2f %9.2f %9.2f" % (
        name, bl, nl, w * 1e3, c * 1e3, (w - true_w) * 1e3,
        (c - true_c) * 1e3))
par = shutil.which("parallel")
if par:
    r = starts([["/bin/true"], ["sh", "-c", "parallel -j1 true ::: 1"],
                ["sh", "-c", "parallel -j1 true ::: 1 2 3 4 5 6 7 8 9 10 "
                 "11"]], max(10, a.starts // 20))
    print("GNU parallel: %.1f ms a job (11 jobs against 1), %.0f ms its "
          "own start (one job)" % ((r[2][0] - r[1][0]) / 10 * 1e3,
                                   (r[1][0] - r[0][0]) * 1e3))

# ---------------------------------------------------------------- campaign
B = builds[0]
W, P, M, S = (t(B, x) for x in ("railwelch", "railpeaks", "railmatch",
                                "railstore"))
os.makedirs("runs", exist_ok=True)
files = []
with open("speeds.csv", "w") as f:
    f.write("file,speed [km/h]\n")
    for i in range(a.n):
        # Names as a campaign has them, some with a space and a quote.
        w = "runs/run%03d.wav" % i if i % 50 else "runs/run %03d 'x'.wav" % i
        files.append(w)
        f.write('"%s",%d\n' % (os.path.basename(w), 40 + i % 60))
        if not os.path.exists(w):
            subprocess.run([t(B, "railsynth"), "-d", str(a.d), "-s",
                            str(i + 1), "-E", "pcm24", "--full-scale", "1000",
                            "--model", "--speed", "%dkm/h" % (40 + i % 60),
                            w], check=True, stdout=subprocess.DEVNULL)
with open("files.txt", "w") as f:
    f.write("".join(x + "\n" for x in files))
with open("files.nul", "wb") as f:
    f.write(b"".join(x.encode() + b"\0" for x in files))
J = a.j
N = -(-len(files) // J)
q = shlex.quote
pipe = "%s -o survey.h5 --meta-file speeds.csv" % q(W)
tail = "| %s | %s" % (q(P), q(M))
recipes = [
    ("one", "%s runs/*.wav %s > m.txt" % (pipe, tail)),
    ("parallel", "parallel -X -j %d -a files.txt '%s {} %s' > m.txt"
     % (J, pipe, tail)),
    ("xargs", "xargs -0 -r -P %d -n %d -a files.nul sh -c '%s -- \"$@\" %s' "
     "sh > m.txt" % (J, N, pipe, tail)),
    ("shards", "parallel -X -j %d -a files.txt '%s -o shard{%%}.h5 "
     "--meta-file speeds.csv {} %s' > m.txt && %s merge -o survey.h5 "
     "shard*.h5 2>/dev/null" % (J, q(W), tail, q(S))),
]
# The merge of the shards alone (made by the shards recipe just before).
MERGE = "%s merge -o survey.h5 shard*.h5 2>/dev/null" % q(S)
if not par:
    recipes = [r for r in recipes if r[0] not in ("parallel", "shards")]
cluster = None
if a.slurm:
    # The test's cluster of one node (tests/store/slurmlocal.py), started
    # here and stopped at the end.
    sys.path.insert(0, os.path.join(src, "tests", "store"))
    from slurmlocal import Cluster, missing
    if missing():
        sys.exit("bench: --slurm: not installed: " + " ".join(missing()))
    cluster = Cluster(tempfile.mkdtemp(prefix="bench_slurm."),
                      os.path.join(B, "tools"))
    if not cluster.start():
        cluster.stop()
        sys.exit("bench: --slurm: the cluster did not start")
    for k in ("SLURM_CONF", "SBATCH_MEM_PER_NODE", "SBATCH_TIMELIMIT"):
        os.environ[k] = cluster.env[k]
    script = os.path.join(src, "contrib", "slurm", "railstore-array.sh")
    recipes.append(("slurm", "PATH=%s:$PATH RAILSTORE_WAIT=1 bash %s -t %d "
                    "files.txt survey.h5 --meta-file speeds.csv > /dev/null"
                    % (q(os.path.join(B, "tools")), q(script), J)))


def clean():
    for x in os.listdir("."):
        if x.startswith(("survey.", "shard", "railstore-")):
            p = os.path.join(".", x)
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)


def clock(cmd, keep_shards=False):
    if keep_shards:
        for x in os.listdir("."):
            if x.startswith("survey."):
                p = os.path.join(".", x)
                shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)
    else:
        clean()
    c0, w0 = cpu(), time.monotonic()
    p = subprocess.run(cmd, shell=True, stderr=subprocess.PIPE,
                       executable="/bin/bash")
    w, c = time.monotonic() - w0, cpu() - c0
    if p.returncode != 0:
        sys.exit("bench: %s: exit %d\n%s" % (cmd, p.returncode,
                                             p.stderr.decode()[-2000:]))
    n = subprocess.run([S, "ls", "survey.h5"], stdout=subprocess.PIPE,
                       check=True).stdout.decode().count("matches")
    if n != len(files):
        sys.exit("bench: %s: %d complete records of %d" % (cmd, n,
                                                          len(files)))
    return w, c


def slurm_latency(reps=5):
    """Slurm's own cost on this cluster, with jobs that do nothing: the
    median submit-to-end time of one job (sbatch --wait), of an array of J
    tasks and of 5 J (the time of a task beyond one per core), and the delay from the end of a job to the start of one that
    depends on it (afterany), each job's times taken by the jobs
    themselves (date)."""
    sb = shutil.which("sbatch") or "/usr/bin/sbatch"
    one, arr, arr5, dep = [], [], [], []
    for _ in range(reps):
        w0 = time.monotonic()
        subprocess.run([sb, "--wait", "-o", "/dev/null", "--wrap", "true"],
                       check=True, stdout=subprocess.DEVNULL)
        one.append(time.monotonic() - w0)
        w0 = time.monotonic()
        subprocess.run([sb, "--wait", "-o", "/dev/null", "--array=0-%d"
                        % (J - 1), "--wrap", "true"], check=True,
                       stdout=subprocess.DEVNULL)
        arr.append(time.monotonic() - w0)
        w0 = time.monotonic()
        subprocess.run([sb, "--wait", "-o", "/dev/null", "--array=0-%d"
                        % (5 * J - 1), "--wrap", "true"], check=True,
                       stdout=subprocess.DEVNULL)
        arr5.append(time.monotonic() - w0)
        a = subprocess.run([sb, "--parsable", "-o", "/dev/null", "--wrap",
                            "date +%s.%N > lat.a"], check=True,
                           stdout=subprocess.PIPE).stdout.decode().strip()
        subprocess.run([sb, "--wait", "-o", "/dev/null",
                        "--dependency=afterany:" + a.split(";")[0],
                        "--wrap", "date +%s.%N > lat.b"], check=True,
                       stdout=subprocess.DEVNULL)
        with open("lat.a") as fa, open("lat.b") as fb:
            dep.append(float(fb.read()) - float(fa.read()))
    return (statistics.median(one), statistics.median(arr),
            statistics.median(dep), statistics.median(arr5))


print("\n%d pass-bys of %g s, %d jobs (%d files each), %d cores; best of "
      "%d, s" % (len(files), a.d, J, N, os.cpu_count(), a.repeat))
best = {}
try:
    for _ in range(a.repeat):
        for name, cmd in recipes:
            w, c = clock(cmd)
            if name not in best or w < best[name][0]:
                best[name] = (w, c)
            if name == "shards":
                w, c = clock(MERGE, keep_shards=True)
                if "merge" not in best or w < best["merge"][0]:
                    best["merge"] = (w, c)
    lat = slurm_latency() if cluster is not None else None
finally:
    if cluster is not None:
        cluster.stop()
one = best["one"][0]
print("%-9s %8s %8s %9s" % ("recipe", "wall", "cpu", "one/this"))
for name in [r[0] for r in recipes] + (["merge"] if "merge" in best
                                       else []):
    w, c = best[name]
    print("%-9s %8.3f %8.3f %9.2f%s" % (name, w, c, one / w,
                                       "  (the shards' merge alone)"
                                       if name == "merge" else ""))

# A writer's fixed cost: one file, one pipeline, against the cost per file.
w1 = []
for _ in range(max(5, a.repeat * 3)):
    clean()
    w0 = time.monotonic()
    subprocess.run("%s %s %s > /dev/null" % (pipe, q(files[1]), tail),
                   shell=True, check=True)
    w1.append(time.monotonic() - w0)
w0 = []
for _ in range(max(5, a.repeat * 3)):
    w = time.monotonic()
    subprocess.run("%s %s %s > /dev/null" % (
        q(W) + " --meta-file speeds.csv", q(files[1]), tail), shell=True,
        check=True)
    w0.append(time.monotonic() - w)
print("\none file, one pipeline: %.1f ms into a new store, %.1f ms without "
      "a store; over all files %.1f ms a file" % (
          statistics.median(w1) * 1e3, statistics.median(w0) * 1e3,
          one / len(files) * 1e3))

# Where the time of the recipes goes, and what it allows (rail-store(5)):
# a recipe of J jobs takes about  T(n) = L + n * wJ + M(n)  for n files,
# with L its fixed start (GNU parallel's; Slurm's task start and the merge
# job's dependency wait), wJ the time a file of J pipelines at once, and
# M(n) = n * m the merge of the shards; one pipeline takes n * w1.  The
# ratio one/recipe is then n * w1 / T(n), which tends to w1 / (wJ + m) as
# the campaign grows; 0.9 of one pipeline is reached from
# n = 0.9 * L / (w1 - 0.9 * (wJ + m)) files on, when that is positive.
n = len(files)
w1 = one / n
wJ = best["xargs"][0] / n
m = best["merge"][0] / n if "merge" in best else 0.0


def reach(L, per):
    d = w1 - 0.9 * per
    return "never (%.2f at most)" % (w1 / per) if d <= 0 else \
        "from %d files" % max(1, int(0.9 * L / d + 0.999))


print("\nmodel T(n) = L + n * wJ + n * m; w1 = %.2f ms a file (one "
      "pipeline), wJ = %.2f ms (%d at once, xargs), m = %.2f ms a record "
      "(merge)" % (w1 * 1e3, wJ * 1e3, J, m * 1e3))
if par and "parallel" in best:
    Lp = best["parallel"][0] - n * wJ
    print("  parallel: L = %.0f ms (its wall less xargs'): 0.9x %s" % (
        Lp * 1e3, reach(max(Lp, 0), wJ)))
print("  shards:   merge %.0f ms for %d records: 0.9x %s" % (
    m * n * 1e3, n, reach(0, wJ + m)))
if lat is not None:
    L = lat[1] + lat[2]
    print("  slurm: an empty job %.2f s from submit to end, an array of %d "
          "empty tasks %.2f s, of %d %.2f s (%.2f s more for each task a "
          "core runs after its first), a dependent job starts %.2f s after the end of the one it "
          "waits for; L = %.2f s: 0.9x %s" % (
              lat[0], J, lat[1], 5 * J, lat[3], (lat[3] - lat[1]) / 4,
              lat[2], L, reach(L, wJ + m)))
