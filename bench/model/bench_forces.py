#!/usr/bin/python3
"""railmodel forces --wheels vehicle on 20,000 frequencies against the
vectorised numpy implementation of the same model (tests/model/npmodel.py),
in the same run; prints times and ratios, and checks that both agree.

usage: bench/model/bench_forces.py [BUILD_DIR]   (default: build)

Times are the best of 5 runs, wall clock and CPU (user + system; the
machine may be shared).  The railmodel time is the whole process: option
parsing, the model, and writing 80,000 rows of 5 columns (shortest exact
numbers, lib/core/dtoa.c); the library alone and the output alone are timed by
forces_lib.c.  The numpy
time is the model alone, and again with the same table written by
numpy.savetxt, after the interpreter and numpy are loaded.
"""
import glob
import io
import os
import resource
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
# A program linked to librail finds the presets through $RAILTOOLS_DATA.
DATA_ENV = dict(os.environ, RAILTOOLS_DATA=os.path.join(SRC, "data"))
sys.path.insert(0, os.path.join(SRC, "tests", "model"))
sys.path.insert(0, os.path.join(SRC, "tests"))
import npmodel  # noqa: E402
from railtest import parse_stream  # noqa: E402

RUNS = 5


def run_c(exe, args):
    best_wall = best_cpu = float("inf")
    out = None
    for _ in range(RUNS):
        t0 = time.perf_counter()
        p = subprocess.Popen([exe] + args, stdout=subprocess.PIPE)
        data = p.stdout.read()
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        if status != 0:
            sys.exit("railmodel failed")
        best_wall = min(best_wall, wall)
        best_cpu = min(best_cpu, ru.ru_utime + ru.ru_stime)
        out = data
    return best_wall, best_cpu, out


def run_np(f, V, write):
    best_wall = best_cpu = float("inf")
    res = None
    for _ in range(RUNS):
        c0 = time.process_time()
        t0 = time.perf_counter()
        psd, upsd = npmodel.forces(f, V)
        if write:
            buf = io.StringIO()
            n = psd.shape[1]
            rows = np.column_stack([np.tile(f, n),
                                    np.repeat(np.arange(1, n + 1), len(f)),
                                    psd.T.ravel(), upsd.T.ravel(),
                                    np.zeros(psd.size)])
            np.savetxt(buf, rows, fmt="%.17g", delimiter="\t")
        best_wall = min(best_wall, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.process_time() - c0)
        res = psd
    return best_wall, best_cpu, res


def run_lib(build):
    """The library alone, and the stream output alone, if a C compiler is
    at hand: (rail_forces CPU s, output CPU s) or None."""
    exe = os.path.join(build, "bench-forces-lib")
    lib = os.path.join(build, "lib")
    # librail.a (one library since issue 11), or the two parts before it.
    archives = ["librail.a"] if os.path.exists(os.path.join(lib, "librail.a")) \
        else ["librail_model.a", "librail_core.a"]
    # lib/ holds the headers of an older tree, lib/*/ those of the layers.
    cmd = ["cc", "-O2"] + ["-I" + d for d in [os.path.join(SRC, "lib")] +
                           glob.glob(os.path.join(SRC, "lib", "*", ""))] + ["-I" + build,
           os.path.join(HERE, "forces_lib.c")] + \
        [os.path.join(lib, a) for a in archives] + \
        ["-llapacke", "-lm", "-o", exe]
    if subprocess.run(cmd).returncode != 0:
        return None
    model = output = float("inf")
    for _ in range(RUNS):
        p = subprocess.run([exe, "20000", "out"], env=DATA_ENV, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, check=True)
        output = min(output, float(p.stderr.split()[0]))
        out = subprocess.run([exe, "20000"], env=DATA_ENV, stdout=subprocess.PIPE,
                             check=True).stdout.split()
        model = min(model, float(out[0]))
    return model, output


# Why the 50x goal of issue 3 is not reached (CPU times of one run on the
# shared 2-CPU machine, 20,000 frequencies; see the closing notes):
#
# - The whole process writes 80,000 rows of 5 numbers that read back to
#   the same doubles (rail-stream(5)).  lib/core/dtoa.c makes the shortest
#   such text (Schubfach) at about 45 ns a number (glibc's %.17g takes
#   about 500 ns; bench/fmt), and the table still costs 13 to 16 ms: a sixteenth of
#   the numpy model's 0.26 s.  With a model that cost nothing the ratio
#   could not pass about 16x; 50x would need the output alone under 5 ms.
# - The model, rail_forces, is about 1.3 us a frequency (10x numpy): a
#   quartic and its poles (Ferrari, Newton polish), 8 complex exponentials
#   for the 12 wheel distances, the vehicle's modal condensation, and one
#   4x4 LU with four right-hand sides by LAPACK (zgetf2, zgetrs), which
#   alone is about a quarter of the instructions.  50x numpy would need
#   0.26 us a frequency.  The issue asks for LAPACKE rather than
#   hand-written elimination, so the LU stays.


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(SRC, "build")
    exe = os.path.join(build, "tools", "railmodel")
    V = 40.0
    f = np.arange(1, 20001) * 0.05
    args = ["forces", "--wheels", "vehicle", "--speed", "40m/s",
            "--freq", "0.05:1000:0.05"]
    cw, cc, out = run_c(exe, args)
    nw, nc, psd = run_np(f, V, False)
    ow, oc, _ = run_np(f, V, True)
    lib = run_lib(build)
    b = parse_stream(out)[0]
    got = np.stack([b.col("psd")[b.col("wheel") == i + 1] for i in range(4)],
                   axis=1)
    rel = np.max(np.abs(got - psd) / psd)
    print("railmodel forces --wheels vehicle, %d frequencies, best of %d"
          % (len(f), RUNS))
    print("  railmodel (whole process)   wall %8.4f s   cpu %8.4f s" % (cw, cc))
    if lib is not None:
        print("  rail_forces alone (librail)                 cpu %8.4f s"
              "   (%.2f us per frequency)" % (lib[0], lib[0] / len(f) * 1e6))
        print("  output alone (lib/core/stream.c, 80,000 rows)    cpu %8.4f s"
              % lib[1])
    print("  numpy model alone           wall %8.4f s   cpu %8.4f s" % (nw, nc))
    print("  numpy model + savetxt       wall %8.4f s   cpu %8.4f s" % (ow, oc))
    print("ratios (numpy / C, cpu):")
    print("  numpy model / railmodel whole process    %6.1fx" % (nc / cc))
    print("  numpy + savetxt / railmodel whole process %5.1fx" % (oc / cc))
    if lib is not None:
        print("  numpy model / rail_forces alone          %6.1fx" % (nc / lib[0]))
        print("  numpy model / output alone               %6.1fx"
              "   (ceiling of the whole-process ratio)" % (nc / lib[1]))
    print("agreement: max relative difference of the force PSDs %.2g" % rel)


if __name__ == "__main__":
    main()
