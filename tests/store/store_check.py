"""railstore check: what a campaign lacks, and what writers left, judged
by their locks (issues 22, 23 item 11, 26 item 16).

1. --inputs LIST names every recording without a complete record (psd,
   peaks and matches): one whose pipeline stopped after railwelch -o, one
   never processed, and not one with a space and quotes in its name that
   is complete; from a file, from standard input, NUL-separated.
2. A file that the index does not name, seen while a writer holds the
   store's lock (rail-store(5): a writer renames a record into place and
   links it under that lock), is the writer's and is not blamed on an
   interrupted one; the same file with no writer is.
3. A writer at work (railwelch -o blocked on a FIFO) has its record's file
   in .tmp: check says a writer is at work; once it is killed (kill -9),
   check names that record as written but never stored.
4. A recording of the same bytes as a stored one (silent recordings) is
   found by its content only when the store moved (no stored source is
   there any more), and a stored source for one input only.
5. What check could not look at again under the lock says why (no .lock);
   memory that runs out while it lists the linked files is an error.
The expected sets come from how the campaign was made, the store's state
from h5py and the folder itself."""

import fcntl
import os
import shutil
import signal
import subprocess
import tempfile
import time

import h5py

from railtest import Tap, command, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_check.", dir=os.environ.get("TMPDIR"))
os.chdir(tmp)
os.mkdir("runs")
slow = 20 if os.environ.get("RAIL_TOOL_WRAPPER") else 1


def synth(name, seed):
    run(["railsynth", "-s", str(seed), "-d", "3s", "--full-scale", "50",
         "--resonance", "656:80:1.5", "--noise", "0.02", name], expect=0)


def pipeline(store, wavs, stages=("railpeaks", "railmatch")):
    """railwelch -o STORE WAVS | stages..., as a shell pipeline would."""
    procs = [subprocess.Popen(
        command(["railwelch", "-q", "--scale", "50", "--meta",
                 "speed=60km/h", "-o", store] + list(wavs)),
        stdout=subprocess.PIPE, stderr=subprocess.PIPE)]
    for s in stages:
        procs.append(subprocess.Popen(command([s]), stdin=procs[-1].stdout,
                                      stdout=subprocess.PIPE,
                                      stderr=subprocess.PIPE))
        procs[-2].stdout.close()
    procs[-1].communicate()
    for p in procs[:-1]:
        p.wait()
    return [p.returncode for p in procs]


def tables(store):
    """{source: set of tables} of every record, read with h5py."""
    out = {}
    with h5py.File(store, "r") as f:
        stack = [f["records"]]
        while stack:
            g = stack.pop()
            for k in g:
                obj = g[k]      # follows the external links
                if "source" in obj.attrs:
                    src = obj.attrs["source"]
                    src = src.decode() if isinstance(src, bytes) else src
                    out.setdefault(src, set()).update(obj.keys())
                elif isinstance(obj, h5py.Group):
                    stack.append(obj)
    return out


# --- 1. completeness of a campaign ------------------------------------
ODD = "runs/with space 'q\".wav"
NL = "runs/new\nline.wav"
DONE, CUT, NEVER = "runs/a.wav", "runs/cut.wav", "runs/never.wav"
for i, w in enumerate([DONE, ODD, NL, CUT, NEVER]):
    synth(w, i + 1)
t.ok(pipeline("c.h5", [DONE, ODD, NL]) == [0, 0, 0],
     "three recordings through the whole pipeline")
# The pipeline of CUT stopped after railwelch -o (its next tool gone).
t.ok(pipeline("c.h5", [CUT], stages=()) == [0], "one through railwelch -o")
tab = tables("c.h5")
full = {"psd", "peaks", "matches"}
t.ok(all(full <= tab.get(w, set()) for w in (DONE, ODD, NL)) and
     tab.get(CUT) == {"psd"} and NEVER not in tab,
     "h5py: three complete, one psd only, one absent", tab)

LIST = [DONE, ODD, CUT, NEVER, "runs/nowhere.wav"]
with open("list.txt", "w") as f:
    f.write("".join(x + "\r\n" if x == CUT else x + "\n" for x in LIST))
    f.write("\n")
p = run(["railstore", "check", "--inputs", "list.txt", "c.h5"])
out, err = p.stdout.decode(), p.stderr.decode()
t.ok(p.returncode == 1 and out.split("\n") ==
     [CUT, NEVER, "runs/nowhere.wav", ""],
     "--inputs: exit 1; stdout is exactly the inputs to run again, as "
     "given (a CRLF line too)", (p.returncode, out, err))
t.ok("input %s: incomplete: record runs/cut/ch1 has no peaks or matches"
     % CUT in err and "input %s: no record" % NEVER in err and
     "no such file" in err and "with space" not in err and
     "runs/a.wav" not in err and
     "5 of 5 inputs" not in err and "3 of 5 inputs without a complete "
     "record" in err, "--inputs: why, on stderr, for those alone", err)
p = run(["railstore", "check", "--inputs", "-", "c.h5"],
        input="%s\n%s\n" % (ODD, DONE))
t.ok(p.returncode == 0 and p.stdout == b"",
     "--inputs - (standard input): the complete ones, exit 0, nothing out",
     (p.returncode, p.stdout, p.stderr))
p = run(["railstore", "check", "--inputs0", "-", "c.h5"],
        input="\0".join([NL, CUT, DONE]) + "\0")
t.ok(p.returncode == 1 and p.stdout == (CUT + "\0").encode(),
     "--inputs0: a name with a line break; the list NUL-terminated",
     (p.returncode, p.stdout, p.stderr))
p = run(["railstore", "check", "c.h5"])
t.ok(p.returncode == 0 and b"4 records, 0 damaged, 1 incomplete" in
     p.stdout and b"record runs/cut/ch1: incomplete: a psd without peaks "
     b"or matches" in p.stderr,
     "check without a list: the psd-only record is incomplete, exit 0",
     (p.stdout, p.stderr))
p = run(["railstore", "check", "--inputs", "-", "none.h5"],
        input="%s\n%s\n" % (DONE, ODD))
t.ok(p.returncode == 1 and p.stdout.decode() == "%s\n%s\n" % (DONE, ODD)
     and b"none.h5" in p.stderr,
     "a store that does not exist: every input is to run again, exit 1",
     (p.stdout, p.stderr))
p = run(["railstore", "check", "--format", "csv", "c.h5"])
q = run(["railstore", "check", "--inputs"])
t.ok(p.returncode == 2 and b"check: its options are --inputs and --inputs0"
     in p.stderr and q.returncode == 2 and b"needs an argument" in q.stderr,
     "usage errors: another command's option, a missing list: exit 2",
     (p.stderr, q.stderr))
for opts in (["--inputs", "list.txt", "--inputs0", "-"],
             ["--inputs0", "-", "--inputs", "list.txt"],
             ["--inputs", "list.txt", "--inputs", "list.txt"]):
    p = run(["railstore", "check"] + opts + ["c.h5"], input="")
    t.ok(p.returncode == 2 and p.stdout == b"" and
         b"one list of inputs (--inputs or --inputs0, once)" in p.stderr,
         "usage error: %s" % " ".join(opts), (p.returncode, p.stderr))
p = run(["railstore", "check", "--inputs", "absent.txt", "c.h5"])
t.ok(p.returncode == 1 and b"absent.txt" in p.stderr and p.stdout == b"",
     "a list that cannot be read: exit 1, said", p.stderr)
# The documented recovery: run the pipeline again on what check named.
t.ok(pipeline("c.h5", [CUT, NEVER]) == [0, 0, 0], "the rerun")
p = run(["railstore", "check", "--inputs", "-", "c.h5"],
        input="%s\n%s\n%s\n%s\n" % (DONE, ODD, CUT, NEVER))
t.ok(p.returncode == 0 and p.stdout == b"" and
     b"0 of 4 inputs" in p.stderr, "after the rerun: complete, exit 0",
     (p.stdout, p.stderr))

# --- 2. a file not in the index, while a writer holds the lock ---------
shutil.copy("c.h5.d/runs/a/ch1.h5", "c.h5.d/runs/z.h5")
lk = os.open("c.h5.d/.lock", os.O_RDWR)
fcntl.flock(lk, fcntl.LOCK_EX)
chk = subprocess.Popen(command(["railstore", "check", "c.h5"]),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
time.sleep(min(0.5 * slow, 3))     # check waits (at most 10 s)
# The writer links the file it renamed into place: a new index, renamed
# over the old one (as every writer writes it), then the lock released.
shutil.copy("c.h5", "c.h5.new")
with h5py.File("c.h5.new", "r+") as f:
    f["records/runs/z"] = h5py.ExternalLink("c.h5.d/runs/z.h5", "/")
os.rename("c.h5.new", "c.h5")
fcntl.flock(lk, fcntl.LOCK_UN)
out, err = chk.communicate(timeout=60 * slow)
t.ok(chk.returncode == 0 and b"interrupted" not in err and
     b"z.h5" not in err,
     "a file the writer at work links: not blamed on an interrupted writer",
     err)
shutil.copy("c.h5.d/runs/a/ch1.h5", "c.h5.d/runs/y.h5")
p = run(["railstore", "check", "c.h5"])
t.ok(p.returncode == 0 and b"runs/y.h5: note: file not in the index "
     b"(left by an interrupted writer; harmless)" in p.stderr and
     b"z.h5" not in p.stderr,
     "the same with no writer: left by an interrupted writer", p.stderr)
# A writer that keeps the lock (stopped, or on a dead file server) does
# not hang the check: after 10 s it says what it could not tell.
fcntl.flock(lk, fcntl.LOCK_EX)
t0 = time.time()
p = run(["railstore", "check", "c.h5"], timeout=60)
took = time.time() - t0
fcntl.flock(lk, fcntl.LOCK_UN)
t.ok(p.returncode == 0 and 9 < took < 30 * slow and
     b"runs/y.h5: note: file not in the index (left by an interrupted "
     b"writer, or one at work: the store's lock could not be taken within "
     b"10 s; harmless)" in p.stderr,
     "the lock held for good: the check ends after %.1f s, saying so" % took,
     p.stderr)
os.remove("c.h5.d/runs/y.h5")
os.close(lk)

# --- 3. a writer at work, then killed ---------------------------------
os.mkfifo("runs/fifo.wav")
synth("runs/b.wav", 9)
w = subprocess.Popen(command(["railwelch", "-q", "--scale", "50", "-o",
                              "c.h5", "runs/b.wav", "runs/fifo.wav"]),
                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
deadline = time.time() + 60 * slow
while not os.listdir("c.h5.d/.tmp") and time.time() < deadline:
    time.sleep(0.05)
left = os.listdir("c.h5.d/.tmp")
p = run(["railstore", "check", "c.h5"])
t.ok(len(left) == 1 and w.poll() is None and p.returncode == 0 and
     b"a writer is at work" in p.stderr and b"incomplete" not in p.stderr
     and b"interrupted" not in p.stderr,
     "railwelch -o blocked on a FIFO, its record in .tmp: a writer at work",
     (left, p.stderr))
w.send_signal(signal.SIGKILL)
w.wait()
p = run(["railstore", "check", "c.h5"])
t.ok(p.returncode == 0 and os.listdir("c.h5.d/.tmp") == left and
     (".tmp/%s: incomplete: a record of runs/b.wav, channel 1, written but "
      "never stored" % left[0]).encode() in p.stderr and
     b"0 damaged, 1 incomplete" in p.stdout,
     "killed (kill -9): its record in .tmp is named, incomplete, exit 0",
     (p.stdout, p.stderr))
p = run(["railstore", "check", "--inputs", "-", "c.h5"],
        input="runs/b.wav\n")
t.ok(p.returncode == 1 and p.stdout == b"runs/b.wav\n",
     "--inputs: that recording has no record", p.stderr)

# --- 4. recordings of equal bytes (silent, or a dead channel) ----------
# Three copies of one recording, processed; a fourth copy never was.  Its
# content is a stored one's, but the stored sources are all still there:
# it is no record's.  Moved with the store (no source where the records
# say), each copy is found by its content, a stored source for one input.
os.makedirs("camp/runs/new")
os.chdir("camp")
synth("tiny.wav", 5)
copies = ["runs/p%04d/run.wav" % i for i in (1, 2, 3)]
for c in copies:
    os.makedirs(os.path.dirname(c))
    shutil.copy("tiny.wav", c)
shutil.copy("tiny.wav", "runs/new/run.wav")
t.ok(pipeline("live.h5", copies) == [0, 0, 0] and
     all(full <= tables("live.h5").get(c, set()) for c in copies),
     "equal bytes: three copies, complete records (h5py)")
p = run(["railstore", "check", "--inputs", "-", "live.h5"],
        input="runs/new/run.wav\n")
t.ok(p.returncode == 1 and p.stdout == b"runs/new/run.wav\n" and
     b"input runs/new/run.wav: no record: not stored" in p.stderr,
     "a copy never processed, its sources still there: no record, exit 1",
     (p.returncode, p.stdout, p.stderr))
p = run(["railstore", "check", "--inputs", "-", "live.h5"],
        input="".join(c + "\n" for c in copies))
t.ok(p.returncode == 0 and p.stdout == b"",
     "the three processed: complete", (p.stdout, p.stderr))
os.chdir(tmp)
os.rename("camp", "moved")
os.chdir("moved")
p = run(["railstore", "check", "--inputs", "-", "live.h5"],
        input="".join(c + "\n" for c in copies))
t.ok(p.returncode == 0 and p.stdout == b"" and b"0 of 3 inputs" in
     p.stderr, "moved with its recordings: each found by its content",
     (p.stdout, p.stderr))
p = run(["railstore", "check", "--inputs", "-", "live.h5"],
        input="".join(c + "\n" for c in copies + ["runs/new/run.wav"]))
t.ok(p.returncode == 1 and p.stdout == b"runs/new/run.wav\n" and
     b"1 of 4 inputs" in p.stderr,
     "moved: four of equal bytes, three records: a record for one input "
     "only", (p.stdout, p.stderr))
os.chdir(tmp)
# --- 5. what check could not tell, and why ------------------------------
# A store copied without its dot files has no .lock: the note says that
# the lock file would not open, not that a writer kept the lock.
shutil.copy("c.h5.d/runs/a/ch1.h5", "c.h5.d/runs/y.h5")
os.rename("c.h5.d/.lock", "c.h5.d/.lock.away")
t0 = time.time()
p = run(["railstore", "check", "c.h5"])
took = time.time() - t0
os.rename("c.h5.d/.lock.away", "c.h5.d/.lock")
t.ok(p.returncode == 0 and took < 5 * slow and
     b"runs/y.h5: note: file not in the index (left by an interrupted "
     b"writer, or one at work: the store's lock file .lock could not be "
     b"opened: No such file or directory; harmless)" in p.stderr and
     b"within 10 s" not in p.stderr,
     "no .lock: said so at once (%.1f s), not as a lock held" % took,
     p.stderr)
os.remove("c.h5.d/runs/y.h5")
# Memory that runs out while the linked files are listed (strdup of one
# linked file's path fails, by a preloaded shim, on its 1st, 3rd, ... call:
# the lists of linked files, read twice, lose it, the list of candidates
# keeps it) is an error, exit 1: that file is never called a stray.
with open("shim.c", "w") as fh:
    fh.write("#include <errno.h>\n#include <stdlib.h>\n#include <string.h>\n"
             "static int calls;\n"
             "char *strdup(const char *s) {\n"
             "  const char *f = getenv(\"SHIM_FAIL_STRDUP\");\n"
             "  size_t n = strlen(s) + 1; char *p;\n"
             "  if (f != NULL && strcmp(s, f) == 0 && calls++ % 2 == 0) {\n"
             "    errno = ENOMEM; return NULL; }\n"
             "  if ((p = malloc(n)) != NULL) memcpy(p, s, n);\n"
             "  return p; }\n")
subprocess.run([os.environ.get("RAIL_CC", "cc"), "-shared", "-fPIC", "-o",
                "shim.so", "shim.c"], check=True)
env = dict(os.environ, LD_PRELOAD=os.path.abspath("shim.so"),
           SHIM_FAIL_STRDUP="runs/a/ch1.h5")
env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + \
    ":verify_asan_link_order=0"
p = run(["railstore", "check", "c.h5"], env=env)
t.ok(p.returncode == 1 and b"out of memory" in p.stderr and
     b"ch1.h5" not in p.stderr and b"not in the index" not in p.stderr,
     "out of memory listing the linked files: exit 1, no stray claimed",
     (p.returncode, p.stderr))
t.done()
