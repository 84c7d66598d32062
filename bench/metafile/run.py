#!/usr/bin/env python3
"""railwelch with a meta-file against railwelch without one, on the same
recordings, side by side: what matching the log's rows to the recordings
costs.  Two layouts: runs/pNNN/run.wav (every row has the same base name,
so that each row is compared with every recording by path) and
runs/rNNNNN.wav (distinct names).  Prints the times and their ratio.

    /usr/bin/python3 bench/metafile/run.py [BUILD] [N...]

(N: recordings; default 100 1000.)  Issue 26.6: 1000 recordings in the
first layout took 23 s with the log against 0.15 s without."""
import os
import struct
import subprocess
import sys
import tempfile
import time
import wave

build = sys.argv[1] if len(sys.argv) > 1 else "build"
sizes = [int(a) for a in sys.argv[2:]] or [100, 1000]
welch = os.path.abspath(os.path.join(build, "tools", "railwelch"))


def wav(path, seed):
    """0.2 s of a little noise at 10 kHz, 16-bit."""
    x, frames = seed * 2654435761 % 2 ** 32, bytearray()
    for _ in range(2000):
        x = (1103515245 * x + 12345) % 2 ** 31
        frames += struct.pack("<h", (x >> 16) % 2000 - 1000)
    with wave.open(path, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(10000)
        w.writeframes(bytes(frames))


def timed(args):
    t0 = time.perf_counter()
    p = subprocess.run(args, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE)
    if p.returncode != 0:
        sys.exit("%s: %s" % (" ".join(args[:4]), p.stderr.decode()[:300]))
    return time.perf_counter() - t0


print("%-22s %8s %10s %10s %7s" % ("layout", "files", "log (s)",
                                   "no log (s)", "ratio"))
for n in sizes:
    for layout in ("runs/p%03d/run.wav", "runs/r%05d.wav"):
        d = tempfile.mkdtemp(prefix="bench-metafile-")
        os.chdir(d)
        files = [layout % i for i in range(n)]
        for i, f in enumerate(files):
            os.makedirs(os.path.dirname(f), exist_ok=True)
            wav(f, i)
        with open("log.csv", "w") as f:
            f.write("file,speed [km/h]\n")
            for i, name in enumerate(reversed(files)):
                f.write("%s,%d\n" % (name, 40 + i % 60))
        base = [welch, "-q", "--nperseg", "1024"]
        best = {}
        for _ in range(3):
            for k, extra in (("log", ["--meta-file", "log.csv"]),
                             ("none", [])):
                t = timed(base + extra + files)
                best[k] = min(best.get(k, t), t)
        print("%-22s %8d %10.3f %10.3f %7.2f" % (
            layout.replace("%03d", "NNN").replace("%05d", "NNNNN"), n,
            best["log"], best["none"], best["log"] / best["none"]))
