"""railwelch's standard input and sound-file opening (issue 12 finding 9,
issue 11's "no fork per opened sound file"): stdin is judged by its first
bytes before anything is copied (an endless stream of zeros is refused at
once), a WAV file is copied only as far as its header announces (a
recording followed by an endless stream is read as the recording), the
copy honours TMPDIR and is bounded by --stdin-max; a WAV file whose LIST
chunk would make libsndfile 1.2 loop is read, its samples intact, without
a child process.  PSDs are checked against scipy.signal.welch."""
import os
import struct
import subprocess
import tempfile

import numpy as np
import scipy.io.wavfile
from scipy import signal

from railtest import Tap, command, parse_stream, run

t = Tap()
tmp = tempfile.mkdtemp(prefix="welch-stdin-")
os.chdir(tmp)
rng = np.random.default_rng(5)
FS = 8000
x = (0.2 * np.sin(2 * np.pi * 440 * np.arange(4 * FS) / FS) +
     0.01 * rng.standard_normal(4 * FS)).astype(np.float32)
scipy.io.wavfile.write("a.wav", FS, x)
f_ref, p_ref = signal.welch(x.astype(np.float64), fs=FS, nperseg=2048)


def psd_ok(out, desc, err=""):
    b = parse_stream(out)
    if not t.ok(len(b) == 1 and len(b[0].rows) == len(f_ref), desc, err):
        return
    t.close(b[0].col("psd"), p_ref, 1e-9, desc + ": the PSD is scipy's",
            atol=1e-12 * p_ref.max())


def piped(producer, args, env=None, timeout=30):
    """producer | railwelch args; (status, stdout, stderr) or None on a
    timeout."""
    prod = subprocess.Popen(producer, stdout=subprocess.PIPE)
    try:
        p = subprocess.run(command(["railwelch"] + args), stdin=prod.stdout,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           env=env, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    finally:
        prod.stdout.close()
        prod.kill()
        prod.wait()
    return p.returncode, p.stdout, p.stderr.decode(errors="replace")


# ---- an endless stream that is no recording: refused from its first bytes
r = piped(["cat", "/dev/zero"], ["-"])
t.ok(r is not None and r[0] == 1 and r[1] == b"" and
     r[2].startswith("railwelch: stdin: not a sound file or a text table"),
     "cat /dev/zero | railwelch: refused at once, exit 1",
     "timeout" if r is None else r[2])
r = piped(["head", "-c", "100000000", "/dev/urandom"], ["-"])
t.ok(r is not None and r[0] == 1 and "not a sound file" in r[2],
     "100 MB of random bytes on stdin: refused without copying them",
     "timeout" if r is None else r[2])

# ---- a WAV file followed by anything: read as far as its header says
r = piped(["sh", "-c", "cat a.wav; cat /dev/zero"], ["-"])
t.ok(r is not None and r[0] == 0, "cat a.wav /dev/zero | railwelch: exit 0",
     "timeout" if r is None else r[2])
if r is not None:
    psd_ok(r[1], "a WAV file then zeros on stdin")
    b = parse_stream(r[1])
    t.ok(len(b) == 1 and b[0].meta.get("n_samples") == str(len(x)),
         "n_samples is the recording's, not the stream's")

# ---- TMPDIR is honoured (valgrind, when it wraps the tool, cannot start
# without a usable TMPDIR of its own)
if os.environ.get("RAIL_TOOL_WRAPPER", "").startswith("valgrind"):
    print("ok %d - # SKIP a missing TMPDIR under valgrind" % (t.n + 1))
    t.n += 1
else:
    env = dict(os.environ, TMPDIR=os.path.join(tmp, "no-such-dir"))
    p = run(["railwelch", "-"], input=open("a.wav", "rb").read(), env=env,
            timeout=60)
    err = p.stderr.decode(errors="replace")
    t.ok(p.returncode == 1 and p.stdout == b"" and
         err.startswith("railwelch: stdin: cannot make a temporary file for "
                        "stdin in %s (TMPDIR): " % env["TMPDIR"]),
         "TMPDIR naming a missing folder: the copy is not made elsewhere", err)
os.mkdir("spool")
env = dict(os.environ, TMPDIR=os.path.join(tmp, "spool"))
p = run(["railwelch", "-"], input=open("a.wav", "rb").read(), env=env,
        timeout=60)
t.ok(p.returncode == 0 and os.listdir("spool") == [],
     "TMPDIR a folder: read, and nothing left in it",
     p.stderr.decode(errors="replace"))
psd_ok(p.stdout, "a WAV file on stdin with TMPDIR")

# ---- the bound of the copy
csv = "".join("%.6f\n" % v for v in x[:30000])     # about 270 kB
p = run(["railwelch", "--rate", "8kHz", "--stdin-max", "64k", "-"],
        input=csv, timeout=60)
err = p.stderr.decode(errors="replace")
t.ok(p.returncode == 1 and p.stdout == b"" and err ==
     "railwelch: stdin: stdin holds more than 65536 bytes, the bound of its "
     "copy; give the recording as a file\n",
     "--stdin-max 64k: a 270 kB CSV on stdin is refused, exit 1", err)
p = run(["railwelch", "--rate", "8kHz", "--stdin-max", "1M", "-"],
        input=csv, timeout=60)
t.ok(p.returncode == 0 and len(parse_stream(p.stdout)) == 1,
     "--stdin-max 1M: the same CSV is read", p.stderr)
p = run(["railwelch", "--stdin-max", "64k", "-"],
        input=open("a.wav", "rb").read(), timeout=60)
t.ok(p.returncode == 1 and b"more than 65536 bytes" in p.stderr,
     "--stdin-max 64k: a 128 kB WAV on stdin is refused", p.stderr)
for bad in ("0", "12x", "-5", "1e30"):
    p = run(["railwelch", "--stdin-max", bad, "a.wav"], timeout=60)
    t.ok(p.returncode == 2 and p.stderr.startswith(b"railwelch: --stdin-max"),
         "--stdin-max %s: a usage error" % bad, p.stderr)


# ---- LIST chunks that are not well formed
# The hang of libsndfile issue #1118 (tests/fuzz/regress/sound, checked in
# welch_edge_cases) is a 'data' sub-chunk inside a LIST whose size overruns
# the list: libsndfile backs out of the list and takes it for the data.
# After the samples, the same chunk makes libsndfile 1.2 refuse a good
# recording ("SF_INFO struct incomplete"); shown as padding, it is read.
def chunk(name, body):
    return name + struct.pack("<I", len(body)) + body + b"\0" * (len(body) & 1)


def riff(chunks):
    body = b"WAVE" + b"".join(chunks)
    return b"RIFF" + struct.pack("<I", len(body)) + body


fmt = chunk(b"fmt ", struct.pack("<HHIIHH", 3, 1, FS, 4 * FS, 4, 32))
data = chunk(b"data", x.tobytes())
isft = chunk(b"ISFT", b"railsynth (railtools)\0")
broken = b"INFO" + isft + b"data" + struct.pack("<I", 0xffffd79a) + b"\0" * 8
open("list.wav", "wb").write(riff([fmt, data, chunk(b"LIST", broken)]))
p = run(["railwelch", "list.wav"], timeout=20)
t.ok(p.returncode == 0, "a WAV file with a broken LIST chunk after its "
     "samples: read, exit 0", p.stderr)
psd_ok(p.stdout, "a WAV file with a broken LIST chunk")
p = run(["railwelch", "-"], input=open("list.wav", "rb").read(), timeout=20)
t.ok(p.returncode == 0, "the same on stdin", p.stderr)
psd_ok(p.stdout, "a broken LIST chunk on stdin")
# Sub-chunk names that are not names, before the data; a good LIST next
# to them is read as it is.
good = b"INFO" + isft + chunk(b"ICMT", b"site 12, up track\0")
nul = b"INFO" + isft + b"\0PEA" + struct.pack("<I", 6219) + b"\0" * 32
open("list2.wav", "wb").write(riff([fmt, chunk(b"LIST", good),
                                    chunk(b"LIST", nul), data,
                                    chunk(b"LIST", broken)]))
p = run(["railwelch", "list2.wav"], timeout=20)
t.ok(p.returncode == 0, "good and broken LIST chunks before and after the "
     "data: read, exit 0", p.stderr)
psd_ok(p.stdout, "LIST chunks around the data")

# ---- no child process per opened file
# (LeakSanitizer cannot ptrace a process strace already traces.)
env = dict(os.environ, ASAN_OPTIONS=os.environ.get("ASAN_OPTIONS", "") +
           ":detect_leaks=0")
p = run(["strace", "-f", "-e", "trace=clone,clone3,fork,vfork", "-o",
         "trace.txt", command(["railwelch"])[-1], "a.wav", "list.wav"],
        env=env, timeout=60) if os.path.exists("/usr/bin/strace") else None
if p is None:
    print("ok %d - # SKIP strace is not installed" % (t.n + 1))
    t.n += 1
else:
    # A new process: fork/vfork, or a clone without CLONE_VM (threads and
    # the sanitizers' helper tasks share the address space).
    calls = [l for l in open("trace.txt") if "fork(" in l or
             (("clone(" in l or "clone3(" in l) and "CLONE_VM" not in l)]
    t.ok(p.returncode == 0 and calls == [],
         "railwelch opens two sound files without starting a process",
         "".join(calls) + p.stderr.decode(errors="replace"))
t.done()
