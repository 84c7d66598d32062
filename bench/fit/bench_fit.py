#!/usr/bin/python3
"""railfit --fit s,kc on a campaign of 300 records at 300 different speeds
against scipy.optimize.least_squares driving a vectorised numpy model of
the same predictions (tests/model/npmodel.py's half vehicle on the track,
written independently of lib/), in the same run; prints times and ratios
and checks that both land on the same values.

usage: bench/fit/bench_fit.py [BUILD_DIR]   (default: build)

The campaign: the peaks railfit fits, the maxima of the rail PSD near the
interference frequencies of railmodel predict (tests/fit/fitmodel.py;
s = 50 MN/m2, kc = 1.8 GN/m, Table 1 and 2 otherwise) at speeds drawn
from 10 to 30 m/s, with 0.4 Hz of Gaussian scatter, 15 % of the peaks
missing and 0.4 spurious peaks per record; the fit starts from Table 1.

railfit's time is the whole process (reading 300 blocks, pairing, the
fit, its output), best of 5, wall clock and CPU (user + system; the
machine may be shared).  The reference is given railfit's own final
pairing and inlier set, which spares it the pairing and the robust
phase.  At every evaluation it moves each paired prediction as railfit
does: the root of Arg(eta_r) = 0 by vectorised Newton steps from the last
roots, and, where the prediction is a maximum of the PSD (railfit's start
prediction is not the root), that maximum by vectorised Newton steps on
the central differences of ln S from the last maxima, all peaks at once
at their own speeds.  least_squares (trf, 2-point Jacobian) starts from
the same Table 1 values.  Its time is the fit alone, after numpy and scipy
are loaded.
"""
import os
import resource
import subprocess
import sys
import time

import numpy as np
from scipy.optimize import least_squares

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SRC, "tests", "model"))
sys.path.insert(0, os.path.join(SRC, "tests", "fit"))
sys.path.insert(0, os.path.join(SRC, "tests"))
BUILD = sys.argv[1] if len(sys.argv) > 1 else "build"
TOOLS = os.path.join(BUILD, "tools")
os.environ["RAIL_BUILD"] = BUILD
os.environ["RAIL_SRC"] = SRC
import npmodel  # noqa: E402
import fitmodel  # noqa: E402
from railtest import parse_stream  # noqa: E402

RUNS = 5
NREC = 300
TRUE = {"s": 50e6, "kc": 1.8e9}
DF = 10000 / 2048


def truth(V):
    return fitmodel.maxima(V, ["%s=%r" % kv for kv in TRUE.items()])


def campaign(rng):
    out = []
    for r in range(NREC):
        V = float(rng.uniform(10, 30))
        f = truth(V)
        f = f + rng.normal(0, 0.4, f.size)
        f = f[rng.random(f.size) > 0.15]
        f = np.sort(np.r_[f, rng.uniform(400, 1000, rng.poisson(0.4))])
        s = ("# rail-stream 1\n# table: peaks\n# record: b%03d/ch1\n"
             "# speed_mps: %r\n# band_lo_hz: 400\n# band_hi_hz: 1000\n"
             "# df_hz: %r\n# columns: freq_hz\n# units: Hz\n" % (r, V, DF))
        out.append(s + "".join("%r\n" % x for x in f))
    return "".join(out)


def cpu_children():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_c(text):
    best_wall = best_cpu = float("inf")
    out = None
    for _ in range(RUNS):
        c0 = cpu_children()
        t0 = time.perf_counter()
        p = subprocess.run([os.path.join(TOOLS, "railfit"), "--fit", "s,kc"],
                           input=text.encode(), stdout=subprocess.PIPE)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            sys.exit("railfit failed")
        best_wall = min(best_wall, wall)
        best_cpu = min(best_cpu, cpu_children() - c0)
        out = p.stdout
    return best_wall, best_cpu, out


# --- The numpy model of the same predictions ---------------------------------
def eta_r(f, V, L, s, kc):
    t = dict(npmodel.TRACK, s=s)
    k, r = npmodel.residues(f, V, t)
    def H(x):
        ahead = -1j * (r[:, 2] * np.exp(-1j * x * k[:, 2]) +
                       r[:, 3] * np.exp(-1j * x * k[:, 3]))
        behind = 1j * (r[:, 0] * np.exp(-1j * x * k[:, 0]) +
                       r[:, 1] * np.exp(-1j * x * k[:, 1]))
        return np.where(x >= 0, ahead, behind)
    w = 2 * np.pi * f
    d = -1 / (npmodel.VEHICLE["mw"] * w * w) + H(np.zeros_like(f)) + 1 / kc
    return H(L) * H(-L) / (d * d)


def ln_psd(f, V, s, kc):
    _, su = npmodel.forces(f, V, t=dict(npmodel.TRACK, s=s),
                           v=dict(npmodel.VEHICLE, kc=kc))
    return np.log(su[:, 0] * (2 * np.pi * f) ** 4)


class Model:
    def __init__(self, V, L, f0, m0):
        self.V, self.L, self.f = V, L, f0.copy()
        self.m = m0.copy()
        self.peak = np.abs(m0 - f0) > 1e-6 * f0

    def roots(self, x):
        s, kc = np.exp(x)
        f = self.f.copy()
        for _ in range(6):
            g = np.angle(eta_r(f, self.V, self.L, s, kc))
            g1 = np.angle(eta_r(f * (1 + 1e-7), self.V, self.L, s, kc))
            f = f - g * f * 1e-7 / (g1 - g)
        self.f = f
        return f

    def predict(self, x):
        s, kc = np.exp(x)
        f0 = self.f[self.peak]
        out = self.roots(x).copy()
        # Each maximum from the last one, moved as its root moved; Newton
        # steps of at most 0.5 %.
        m = self.m[self.peak] + out[self.peak] - f0
        V = self.V[self.peak]
        for _ in range(5):
            h = 5e-5 * m
            u = ln_psd(np.concatenate([m - h, m, m + h]), np.tile(V, 3),
                       s, kc).reshape(3, -1)
            step = -0.5 * h * (u[2] - u[0]) / (u[2] - 2 * u[1] + u[0])
            m = m + np.clip(step, -5e-3 * m, 5e-3 * m)
        self.m[self.peak] = m
        out[self.peak] = m
        return out


def main():
    rng = np.random.default_rng(2024)
    text = campaign(rng)
    wall, cpu, out = run_c(text)
    b = parse_stream(out)[0]
    a = b.array()
    col = {n: a[:, b.columns.index(n)] for n in b.columns}
    use = col["used"] == 1
    V, L = col["speed_mps"][use], col["spacing_m"][use]
    fm, sd = col["freq_hz"][use], col["freq_sd_hz"][use]
    x0 = np.log([float(b.meta["fit_s_start"]), float(b.meta["fit_kc_start"])])

    best = float("inf")
    for _ in range(3):
        p0 = col["pred_start_hz"][use].copy()
        bad = np.isnan(p0)
        p0[bad] = fm[bad]
        # The roots at the start, from which railfit's start predictions
        # tell the maxima (they differ) from the roots kept.
        r0 = Model(V, L, p0, p0).roots(x0)
        m = Model(V, L, r0, p0)
        c1 = time.process_time()
        res = least_squares(lambda x: (fm - m.predict(x)) / sd, x0,
                            method="trf", x_scale=1.0)
        best = min(best, time.process_time() - c1)
    ref = np.exp(res.x)
    got = np.array([float(b.meta["fit_s"]), float(b.meta["fit_kc"])])
    hw = np.array([np.log(float(b.meta["fit_%s_hi" % n]) / float(b.meta["fit_%s" % n]))
                   for n in ("s", "kc")])
    print("campaign: %d records, %s peaks, %s paired, %s used" % (
        NREC, b.meta["n_peaks"], b.meta["n_paired"], b.meta["n_used"]))
    print("railfit   s = %.6g  kc = %.6g   (true %.6g, %.6g)" % (
        got[0], got[1], TRUE["s"], TRUE["kc"]))
    print("reference s = %.6g  kc = %.6g   (%d residual evaluations)" % (
        ref[0], ref[1], res.nfev))
    print("agreement: |ln ratio| / half-interval = %.3g, %.3g" % tuple(
        np.abs(np.log(got / ref)) / hw))
    print("railfit (whole process, best of %d): wall %.3f s, cpu %.3f s" % (
        RUNS, wall, cpu))
    print("scipy least_squares + numpy (fit alone, best of 3): cpu %.3f s" % best)
    print("ratio (reference cpu / railfit cpu): %.1fx" % (best / cpu))
    ok = wall <= 2.0 and best / cpu >= 20 and np.all(np.abs(np.log(got / ref)) < 0.1 * hw)
    print("goals (<= 2 s, >= 20x, same values): %s" % ("met" if ok else "NOT met"))


main()
