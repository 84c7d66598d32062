"""rail_sha256 against Python's hashlib, with each of its implementations
(the portable code, and the SHA extensions where the CPU has them): every
length from 0 to 300 bytes (all the padding cases: 55, 56, 63, 64, 119,
120 ...), 24 random lengths up to 256 KiB and one of 1 MiB, whole and fed
in odd chunks so that blocks straddle the updates."""
import hashlib
import os
import random
import subprocess
import tempfile

from railtest import BUILD, Tap

t = Tap()
prog = os.path.join(BUILD, "tests", "core", "sha256sum")
rng = random.Random(16)
d = tempfile.mkdtemp(prefix="sha256.")
files = []
for n in list(range(0, 301)) + [rng.randrange(301, 1 << 18)
                                for _ in range(24)] + [1 << 20]:
    f = os.path.join(d, "m%d" % len(files))
    with open(f, "wb") as fh:
        fh.write(rng.randbytes(n))
    files.append(f)
want = [hashlib.sha256(open(f, "rb").read()).hexdigest() for f in files]

for flag, name in [("-p", "portable code"), ("-n", "SHA extensions"),
                   (None, "the code chosen by default")]:
    for chunk in (0, 1, 63, 65, 4097):
        args = [prog] + ([flag] if flag else []) + ["-c", str(chunk)]
        # (one byte at a time: the short files only)
        some = files if chunk != 1 else files[:301]
        p = subprocess.run(args + some, stdout=subprocess.PIPE)
        if p.returncode == 77:
            t.n += 1
            print("ok %d - # SKIP %s: the CPU has no SHA extensions" %
                  (t.n, name))
            break
        got = p.stdout.decode().split()
        bad = [(os.path.getsize(f), g, w) for f, g, w in
               zip(some, got, want) if g != w]
        t.ok(p.returncode == 0 and len(got) == len(some) and not bad,
             "%s, %s: %d messages (0 to %d bytes) as hashlib hashes them" %
             (name, "whole" if chunk == 0 else "in chunks of %d" % chunk,
              len(some), max(os.path.getsize(f) for f in some)),
             "exit %d; first differences (size, got, hashlib): %s" %
             (p.returncode, bad[:3]))
t.done()
