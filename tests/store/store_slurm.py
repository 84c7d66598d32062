"""The shipped Slurm script (contrib/slurm/railstore-array.sh, rail-store(5))
on a real Slurm cluster of one node that this test starts on localhost:
munged, slurmctld and slurmd with a configuration, state and spool folders
and ports of its own, all stopped at the end.  A campaign whose names hold
a space and a quote goes through the array and its merge; one task is
killed with SIGKILL while it runs; the documented recovery (run the same
command again) completes the survey, the rerun skips what its shards have
complete, and the survey then holds the records, peaks and matches that
one process gives, each once (read with h5py).

RAIL_SLURM_SCRIPT: another script to try in its place (the same command
line), e.g. the recipe an earlier rail-store(5) gave."""

import os
import shutil
import signal
import subprocess
import tempfile
import time

import h5py

from railtest import SRC, Tap, run, tool
from slurmlocal import Cluster, missing, which
from storegen import records, same_bits

t = Tap()
lack = missing()
if lack:
    t.ok(False, "Slurm and MUNGE installed (slurm-wlm and munge in "
         ".ci/packages)", "missing: " + " ".join(lack))
    t.done()

SCRIPT = os.environ.get("RAIL_SLURM_SCRIPT") or os.path.join(
    SRC, "contrib", "slurm", "railstore-array.sh")
tmp = tempfile.mkdtemp(prefix="store_slurm.")
os.chmod(tmp, 0o755)
cluster = Cluster(os.path.join(tmp, "cluster"), tool(""))
env = cluster.env
state = cluster.state


def ended(p):
    """Stop a submitter that timed out, and its sbatch --wait (its own
    process group): (stdout, stderr)."""
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    return p.communicate()


def read_store(path):
    """{record: {dataset path: array}} and the record attributes."""
    out, attrs = {}, {}
    with h5py.File(path, "r") as f:
        for r in records(f):
            g = f["records/" + r]
            d = {}
            g.visititems(lambda n, o: d.__setitem__(n, o[()])
                         if isinstance(o, h5py.Dataset) else None)
            out[r] = d
            attrs[r] = {k: repr(v) for k, v in g.attrs.items()
                        if k != "created"}
    return out, attrs


try:
    up = cluster.start()
    t.ok(up, "munged, slurmctld and slurmd on 127.0.0.1 (linuxproc, no "
         "cgroup)", cluster.log("slurmctld.log")[-3000:] +
         cluster.log("slurmd.log")[-3000:])
    if not up:
        raise SystemExit

    camp = os.path.join(tmp, "campaign")
    os.makedirs(os.path.join(camp, "runs"))
    os.chdir(camp)
    names = ["runs/run%02d.wav" % i for i in range(1, 9)]
    names[4] = "runs/run 05 'x'.wav"    # a space and a quote
    slow = names[7]                     # task 3's second recording
    with open("speeds.csv", "w") as f:
        f.write("file,speed [km/h]\n")
        for i, n in enumerate(names):
            f.write('"%s",%d\n' % (os.path.basename(n), 50 + 5 * i))
    os.makedirs("incoming")
    for i, n in enumerate(names):
        run(["railsynth", "-d", "3", "-s", str(i + 1), "--full-scale", "1",
             "--tone", "%d:0.1" % (520 + 40 * i), "--noise", "0.01",
             "incoming/" + os.path.basename(n) if n == slow else n],
            expect=0)
    with open("list.txt", "w") as f:
        f.write("".join(n + "\n" for n in names))
    # While task 3 runs, its second recording is still being copied: a
    # FIFO that no one writes blocks its railwelch until the task is
    # killed.
    os.mkfifo(slow)
    cmd = ["bash", SCRIPT, "-b", "2", "list.txt", "survey.h5",
           "--meta-file", "speeds.csv"]
    wenv = dict(env, RAILSTORE_WAIT="1")
    sub = subprocess.Popen(cmd, env=wenv, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, start_new_session=True)
    first = sub.stdout.readline().decode()
    job = first.split()[2].rstrip(":") if first.startswith("array job") \
        else ""
    t.ok(job.isdigit() and "4 tasks" in first,
         "the array sized from the list: 4 tasks of 2", first)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and state(job + "_3") != "RUNNING":
        time.sleep(0.2)
    time.sleep(1.0)
    t.ok(state(job + "_3") == "RUNNING", "task 3 runs, blocked on its "
         "recording", state(job + "_3"))
    # The FIFO goes first (its railwelch stays blocked on it): the merge
    # after the kill must not block on it in turn.
    os.remove(slow)
    subprocess.run([which("scancel"), "--full", "--signal=KILL",
                    job + "_3"], env=env, timeout=20)
    try:
        out, err = sub.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        out, err = ended(sub)
    merge_log = "".join(open(x, errors="replace").read()
                        for x in sorted(os.listdir("."))
                        if x.startswith("survey.merge-"))
    t.ok(sub.returncode == 1 and "run08.wav" in merge_log,
         "after the kill the merge ran (afterany) and failed, naming the "
         "recording without its record", "exit %s\n%s%s" % (
             sub.returncode, merge_log, err.decode()))

    # Recovery as rail-store(5) gives it: the recording is complete now;
    # the same command again.
    os.rename("incoming/" + os.path.basename(slow), slow)
    for x in os.listdir("."):
        if x.startswith("survey.merge-"):
            os.remove(x)
    before = set(x for x in os.listdir(".") if x.startswith("railstore-"))
    q = subprocess.Popen(cmd, env=wenv, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, start_new_session=True)
    try:
        qerr = q.communicate(timeout=180)[1].decode()
        rc = q.returncode
    except subprocess.TimeoutExpired:
        qerr, rc = "timed out\n" + ended(q)[1].decode(), None
    merge_log = "".join(open(x, errors="replace").read()
                        for x in sorted(os.listdir("."))
                        if x.startswith("survey.merge-"))
    t.ok(rc == 0, "the same command again: the merge and its check "
         "(railstore check --inputs) pass", "exit %s\n%s%s" % (
             rc, merge_log, qerr))
    logs = {}
    for x in set(os.listdir(".")) - before:
        if x.startswith("railstore-") and x.endswith(".out"):
            logs[int(x[:-4].rsplit("_", 1)[1])] = open(
                x, errors="replace").read()
    t.ok(all("task %d: 0 of its recordings to do" % i in logs.get(i, "")
             for i in (0, 1, 2)) and "task 3: 0 of" not in logs.get(3, ""),
         "the rerun skips the complete records (tasks 0-2: nothing to "
         "do; task 3 redoes its own)", logs)

    # The whole campaign in one process, the reference: a store in the
    # survey's folder, so that its records have the same names.
    p = subprocess.run(
        "railwelch -o ref.h5 --meta-file speeds.csv -- %s | railpeaks | "
        "railmatch > /dev/null" % " ".join(
            "'%s'" % n.replace("'", "'\\''") for n in names), shell=True,
        env=env, stderr=subprocess.PIPE)
    t.ok(p.returncode == 0, "one process: the reference", p.stderr.decode())
    p = subprocess.run(["railstore", "check", "--inputs", "list.txt",
                        "ref.h5"], env=env, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE)
    t.ok(p.returncode == 0, "railstore check --inputs LIST, which the "
         "script's merge and rerun use, finds the one-process store "
         "complete", p.stderr.decode())
    want, wattrs = read_store("ref.h5")
    got, gattrs = read_store("survey.h5") if os.path.exists("survey.h5") \
        else ({}, {})
    t.ok(len(want) == len(names) and sorted(got) == sorted(want),
         "every recording has its record in the survey, each once (a name "
         "with a space and a quote too)",
         "missing %s, extra %s" % (sorted(set(want) - set(got)),
                                   sorted(set(got) - set(want))))
    shas = [gattrs[r]["source_sha256"] for r in got]
    t.ok(len(set(shas)) == len(shas) == len(names),
         "no recording twice (source_sha256 unique)", shas)
    bad = []
    for r in want:
        if r not in got:
            bad.append("%s: missing" % r)
            continue
        g = got[r]
        for k in want[r]:
            if not (k in g and same_bits(g[k], want[r][k])):
                bad.append("%s %s" % (r, k))
        if gattrs.get(r) != wattrs[r]:
            bad.append("%s: attributes %s against %s" % (r, gattrs.get(r),
                                                         wattrs[r]))
        if sorted(g) != sorted(want[r]):
            bad.append("%s: tables %s against %s" % (r, sorted(g),
                                                     sorted(want[r])))
    t.ok(not bad and all(len(want[r].get("peaks/freq_hz", [])) > 0
                         for r in want),
         "psd, peaks and matches of every record as one process gives, "
         "bit for bit", bad)
finally:
    try:
        cluster.stop()
    finally:
        os.chdir("/")
        shutil.rmtree(tmp, ignore_errors=True)
t.done()
