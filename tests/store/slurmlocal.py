"""A Slurm cluster of one node on localhost, for tests/store/store_slurm.py
and bench/scale/scale.py: munged, slurmctld and slurmd with a
configuration, MUNGE key, state and spool folders of their own under a
given folder, on free ports of 127.0.0.1, run in the foreground as
children and stopped by stop().  No cgroups (a container has none of its
own): processes are followed by their parents (proctrack/linuxproc) and
tasks are not bound (task/none)."""

import os
import pwd
import shutil
import signal
import socket
import subprocess
import time

DAEMONS = ["munged", "slurmctld", "slurmd"]
CLIENTS = ["sbatch", "squeue", "scancel", "sinfo"]

CONF = """ClusterName=railtest
SlurmctldHost={host}(127.0.0.1)
SlurmUser={user}
SlurmdUser={user}
SlurmctldPort={cp}
SlurmdPort={dp}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={cl}/munge/munge.socket
StateSaveLocation={cl}/state
SlurmdSpoolDir={cl}/spool
SlurmctldPidFile={cl}/slurmctld.pid
SlurmdPidFile={cl}/slurmd.pid
SlurmctldLogFile={cl}/log/slurmctld.log
SlurmdLogFile={cl}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
MpiDefault=none
ReturnToService=2
MinJobAge=300
KillWait=2
InactiveLimit=0
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory=2000 State=UNKNOWN
PartitionName=debug Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


def which(name):
    return shutil.which(name) or next(
        (p for p in ("/usr/sbin/" + name, "/sbin/" + name)
         if os.access(p, os.X_OK)), None)


def missing():
    """The programs of Slurm and MUNGE that are not installed."""
    return [n for n in DAEMONS + CLIENTS if which(n) is None]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Cluster:
    def __init__(self, folder, tools):
        """The cluster's files under folder (made); tools: a folder put
        first on the PATH of its jobs."""
        self.cl = cl = os.path.abspath(folder)
        for d in ("munge", "state", "spool", "log"):
            os.makedirs(os.path.join(cl, d))
        # munged wants its socket's folder reachable by all, written by
        # none but its owner.
        os.chmod(os.path.join(cl, "munge"), 0o711)
        self.key = os.path.join(cl, "munge", "munge.key")
        with open(self.key, "wb") as f:
            f.write(os.urandom(128))
        os.chmod(self.key, 0o600)
        self.host = socket.gethostname().split(".")[0]
        self.user = pwd.getpwuid(os.getuid()).pw_name
        cp, dp = free_port(), free_port()
        while dp == cp:
            dp = free_port()
        self.conf = os.path.join(cl, "slurm.conf")
        with open(self.conf, "w") as f:
            f.write(CONF.format(host=self.host, user=self.user, cp=cp,
                                dp=dp, cl=cl, cpus=os.cpu_count() or 1))
        self.env = dict(os.environ, SLURM_CONF=self.conf,
                        PATH=os.path.abspath(tools) + os.pathsep +
                        os.environ.get("PATH", ""),
                        # The script's #SBATCH lines ask for 2G, more than
                        # this node gives (sbatch(1): the environment
                        # overrides the script).
                        SBATCH_MEM_PER_NODE="100M", SBATCH_TIMELIMIT="10")
        for k in list(self.env):
            if k.startswith("SLURM_") and k != "SLURM_CONF":
                del self.env[k]
        self.procs = []

    def log(self, name):
        try:
            return open(os.path.join(self.cl, "log", name),
                        errors="replace").read()
        except OSError:
            return ""

    def start(self, timeout=60):
        """True when the node is idle, within timeout seconds."""
        cl, env = self.cl, self.env
        self.procs.append(subprocess.Popen(
            [which("munged"), "-F", "-f", "--key-file", self.key,
             "--socket", cl + "/munge/munge.socket", "--pid-file",
             cl + "/munge/munged.pid", "--log-file", cl + "/log/munged.log",
             "--seed-file", cl + "/munge/munged.seed"], env=env,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for _ in range(100):
            if os.path.exists(cl + "/munge/munge.socket"):
                break
            time.sleep(0.1)
        self.procs.append(subprocess.Popen(
            [which("slurmctld"), "-D", "-i"], env=env,
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT))
        time.sleep(1)
        self.procs.append(subprocess.Popen(
            [which("slurmd"), "-D", "-N", self.host], env=env,
            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT))
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            p = subprocess.run([which("sinfo"), "-h", "-o", "%T"], env=env,
                               stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, timeout=20)
            if p.stdout.decode().strip() == "idle":
                return True
            if any(x.poll() is not None for x in self.procs):
                break
            time.sleep(0.5)
        return False

    def state(self, job):
        """squeue's state of a job ("" once it has left)."""
        p = subprocess.run([which("squeue"), "-h", "-j", job, "-o", "%T"],
                           env=self.env, stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL, timeout=20)
        return p.stdout.decode().strip()

    def stop(self):
        """Cancel every job and wait (30 s at most) until they have left,
        stop the daemons, then end any job step of this cluster that is
        left (a slurmstepd outlives slurmd): in bounded time."""
        if self.procs:
            subprocess.run([which("scancel"), "--user", self.user],
                           env=self.env, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, timeout=20)
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline:
                p = subprocess.run([which("squeue"), "-h", "-o", "%i"],
                                   env=self.env, stdout=subprocess.PIPE,
                                   stderr=subprocess.DEVNULL, timeout=20)
                if p.returncode != 0 or not p.stdout.strip():
                    break
                time.sleep(0.5)
        for p in reversed(self.procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in reversed(self.procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.procs = []
        for pid in steps(self.conf):
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass


def steps(conf):
    """The slurmstepd processes of the cluster whose configuration is
    conf (found by the SLURM_CONF of their environment)."""
    want = b"SLURM_CONF=" + os.fsencode(conf)
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/comm" % d, "rb") as f:
                if not f.read().startswith(b"slurmstepd"):
                    continue
            with open("/proc/%s/environ" % d, "rb") as f:
                if want in f.read().split(b"\0"):
                    out.append(int(d))
        except OSError:
            continue
    return out
