"""railpeaks against scipy.signal.find_peaks, side by side in one run.

    /usr/bin/python3 bench/peaks/run.py [BUILD] [RECORDS] [BINS]

Writes a stream of RECORDS psd blocks of BINS bins (default 1000 x 4097),
times railpeaks on it (reading, finding, writing; CPU time) with every peak
and with the defaults, and scipy on the same data: find_peaks with
prominence and widths on 10 log10(psd), alone, and with the stream parsed
by numpy.loadtxt and the peaks written by numpy.savetxt.  Prints the CPU
times and the ratios."""

import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.signal as ss

build = sys.argv[1] if len(sys.argv) > 1 else "build"
nrec = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
nbin = int(sys.argv[3]) if len(sys.argv) > 3 else 4097
rng = np.random.default_rng(1)
fs = 10000.0
nfft = 2 * (nbin - 1)
f = np.arange(nbin) * fs / nfft
curves = [1e-3 / (1 + (f / 1000) ** 2) * rng.chisquare(20, nbin) / 20
          for _ in range(nrec)]

with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "psd.txt")
    with open(path, "w") as fh:
        for i, p in enumerate(curves):
            fh.write("# rail-stream 1\n# table: psd\n# record: b%d/ch1\n"
                     "# fs_hz: %r\n# nfft: %d\n# columns: freq_hz\tpsd\n" % (i, fs, nfft))
            fh.write("".join("%.17g\t%.17g\n" % (a, b) for a, b in zip(f, p)))
    # CPU times (user + system), so that a busy machine does not skew them.
    for label, args, prom, band in [
            ("-p 0 --band 0:5000 (every peak)", ["-p", "0", "--band", "0:5000"], 0, (0, 5000)),
            ("defaults (3 dB, 400-1000 Hz)", [], 3, (400, 1000))]:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([os.path.join(build, "tools", "railpeaks")] + args + [path],
                       stdout=subprocess.DEVNULL, check=True)
        ru = resource.getrusage(resource.RUSAGE_CHILDREN)
        t_rail = ru.ru_utime + ru.ru_stime - before.ru_utime - before.ru_stime

        t0 = time.process_time()
        for p in curves:
            pk, pr = ss.find_peaks(10 * np.log10(p), prominence=prom, width=(None, None))
            pk[(f[pk] >= band[0]) & (f[pk] <= band[1])]
        t_scipy = time.process_time() - t0

        # The same with the text stream parsed and the peaks written.
        t0 = time.process_time()
        with open(path) as fh:
            blocks = fh.read().split("# rail-stream 1\n")[1:]
        with open(os.devnull, "w") as out:
            for blk in blocks:
                a = np.loadtxt(blk.splitlines(), comments="#")
                pk, pr = ss.find_peaks(10 * np.log10(a[:, 1]), prominence=prom,
                                       width=(None, None))
                k = (f[pk] >= band[0]) & (f[pk] <= band[1])
                np.savetxt(out, np.column_stack([f[pk][k], pk[k], a[pk[k], 1],
                           pr["prominences"][k], pr["widths"][k]]), fmt="%.17g")
        t_io = time.process_time() - t0
        print("%d records x %d bins, %s" % (nrec, nbin, label))
        print("  railpeaks (read, find, write):        %.3f s" % t_rail)
        print("  scipy find_peaks alone:               %.3f s  railpeaks/scipy %.2f" % (t_scipy, t_rail / t_scipy))
        print("  numpy loadtxt + find_peaks + savetxt: %.3f s  railpeaks/numpy %.2f" % (t_io, t_rail / t_io))
