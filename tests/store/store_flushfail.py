"""A flush to disk that fails (syncfs(2) gives EIO: a failing disk) is
told, never lost: a writer that stored records through a group whose disk
commit failed reports each of them, with the reason, and exits 1; a run
whose only failure is its last flush says so once and exits 1.  syncfs is
made to fail by a shim preloaded into the writer."""

import os
import subprocess
import tempfile
import time

from railtest import Tap, parse_stream, tool
from storegen import psd_block

t = Tap()
tmp = tempfile.mkdtemp(prefix="store_flushfail.")
os.chdir(tmp)
with open("shim.c", "w") as fh:
    fh.write("#include <errno.h>\n"
             "int syncfs(int fd) { (void)fd; errno = EIO; return -1; }\n")
cc = os.environ.get("RAIL_CC", "cc")
subprocess.run([cc, "-shared", "-fPIC", "-o", "shim.so", "shim.c"],
               check=True)
env = dict(os.environ, LD_PRELOAD=os.path.abspath("shim.so"))
# (a sanitizer build wants its runtime first; the shim defines one symbol)
env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + \
    ":verify_asan_link_order=0"


def writer(store, blocks, pause):
    p = subprocess.Popen([tool("railstore"), "put", store],
                         stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=env)
    for b in blocks:
        p.stdin.write(b.encode())
        p.stdin.flush()
        time.sleep(pause)
    out, err = p.communicate()
    return p.returncode, parse_stream(out.decode()), err.decode()


def lines(err):
    return [ln for ln in err.splitlines() if ln.strip()]


# Three records at once: one group, stored at the end; the flush of the
# run fails at its end.
rc, out, err = writer("a.h5", [psd_block("f/r%d/ch1" % i, "f/r%d.wav" % i, i,
                                         n=65) for i in range(3)], 0)
t.ok(rc == 1 and len(lines(err)) == 1 and "cannot flush to disk" in err and
     "Input/output error" in err,
     "the last flush fails: said once, with the reason, exit 1", (rc, err))

# Records that come slowly: the disk commit comes due (a second after the
# first write) inside a group; each record of that group is told, with
# the reason, and is not passed on as stored.
rc, out, err = writer("b.h5", [psd_block("s/r%02d/ch1" % i, "s/r%02d.wav" % i,
                                         i, n=65) for i in range(12)], 0.18)
bad = lines(err)
t.ok(rc == 1 and bad and all("cannot flush to disk: Input/output error" in ln
                             for ln in bad),
     "a group's disk commit fails: every message says why (%d)" % len(bad),
     err)
t.ok(len(out) + len(bad) >= 12 and len(out) < 12,
     "every record is passed on or told (%d passed on, %d told)" %
     (len(out), len(bad)), err)
t.done()
