"""railplot's campaign picture of 300 records: wall time, median of 5.

    /usr/bin/python3 bench/plot/run.py [BUILD] [RECORDS] [RUNS] [OTHER]

Writes a stream of RECORDS psd blocks (2049 bins, 0-5 kHz, a resonance
whose frequency follows the record's speed, chi-square scatter as Welch
gives with 20 degrees of freedom, psd_lo/psd_hi) with their peaks, then
times `railplot -o camp.png` and `-o camp.svg` on it (a median and 10-90 %
band beyond five records), RUNS times each, and prints the median.  With
OTHER (another railplot binary, e.g. one built from an older commit) the
two are run in turn, so that a busy machine weighs on both alike.

Recorded on the 2-core shared machine, 300 records, 5 runs each, the two
binaries in turn (PLplot's is main 48d7ed8, before the one engine):
    PLplot  png 0.984 s  svg 0.992 s   (median)
    engine  png 0.982 s  svg 0.883 s
Most of the time is reading the 34 MB stream and the median (strtod,
the sort of each bin's values), the same in both."""

import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

build = sys.argv[1] if len(sys.argv) > 1 else "build"
nrec = int(sys.argv[2]) if len(sys.argv) > 2 else 300
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
rng = np.random.default_rng(7)
nbin, fs = 2049, 10000.0
f = np.arange(nbin) * fs / (2 * (nbin - 1))
railplot = os.path.join(build, "tools", "railplot")
other = sys.argv[4] if len(sys.argv) > 4 else None

with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "camp.txt")
    with open(path, "w") as fh:
        for i in range(nrec):
            v = 12 + 15 * i / max(nrec - 1, 1)
            f0 = v / 0.025
            p = 1e-3 / (1 + (f / 1000) ** 2) * (1 + 30 / (1 + ((f - f0) / 15) ** 2))
            p *= rng.chisquare(20, nbin) / 20
            name = "runs/p%03d/ch1" % i
            fh.write("# rail-stream 1\n# table: psd\n# record: %s\n"
                     "# fs_hz: 10000\n# nfft: 4096\n# speed_mps: %.3f\n"
                     "# confidence: 0.95\n"
                     "# columns: freq_hz\tpsd\tpsd_lo\tpsd_hi\n"
                     "# units: Hz\tm2 s-4 Hz-1\tm2 s-4 Hz-1\tm2 s-4 Hz-1\n"
                     % (name, v))
            fh.write("".join("%.9g\t%.9g\t%.9g\t%.9g\n" % (a, b, 0.6 * b, 1.8 * b)
                             for a, b in zip(f, p)))
    exes = [("", railplot)] + ([(" (other)", other)] if other else [])
    for ext in ("png", "svg"):
        out = os.path.join(d, "camp." + ext)
        times = {name: [] for name, _ in exes}
        for _ in range(runs):
            for name, exe in exes:
                t0 = time.perf_counter()
                subprocess.run([exe, "-o", out, path], check=True)
                times[name].append(time.perf_counter() - t0)
        for name, _ in exes:
            v = times[name]
            print("railplot%s -o camp.%s, %d records: median %.3f s of %d "
                  "(min %.3f, max %.3f)" % (name, ext, nrec, statistics.median(v),
                                            runs, min(v), max(v)))
