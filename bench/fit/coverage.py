#!/usr/bin/python3
"""railfit's coverage on campaigns made as a user makes them: 108
campaigns of five `railsynth --model` pass-bys (20 s, pink noise of 5 %,
speeds drawn from 10 to 30 m/s, each its own seed) for every s of 45, 100
and 150 MN/m2 and kc of 1.0, 1.5 and 2.2 GN/m, six of each, through
railwelch and railpeaks, once with railpeaks' defaults and once with
`-b 350:1000 -p 1` (peaks down to 1 dB of prominence).  Each campaign is
fitted from the default start with --fit s,kc, with --fit s (kc held at
its truth, as a user who knows it gives it) and with --fit s with kc left
at the default (the fit then assumes a wrong kc for two thirds of them).

usage: bench/fit/coverage.py [BUILD_DIR] [--seed N] [--dir DIR] [-v]
  (default build, seed 77: the validation set; DIR caches the campaigns,
  default /tmp/railfit-coverage-SEED)

Each fit is one of
  right        verdict fits, every truth inside its 95 % interval;
  missed       verdict fits, a truth outside, but by less than the
               tolerance: nearer the interval than its own half-width
               (|ln(truth/fit)| <= 2 h, h the half-width of the interval
               in ln; an honest interval misses so by chance, 5 % in
               all, 0.01 % beyond);
  wrong        verdict fits and a truth beyond that: confidently wrong;
  cannot tell  the verdict ambiguous or does not fit, exit 1, or an
               interval without bound (0 to inf).
The coverage is the fraction of the fits with a verdict fits whose
intervals hold the truths.
"""
import math
import os
import re
import subprocess
import sys

import numpy as np

args = sys.argv[1:]
seed, cache, verbose, build = 77, None, False, "build"
while args:
    a = args.pop(0)
    if a == "--seed":
        seed = int(args.pop(0))
    elif a == "--dir":
        cache = args.pop(0)
    elif a == "-v":
        verbose = True
    else:
        build = a
TOOLS = os.path.join(build, "tools")
cache = cache or "/tmp/railfit-coverage-%d" % seed
os.makedirs(cache, exist_ok=True)


def tool(name, *a, **kw):
    return subprocess.run([os.path.join(TOOLS, name)] + list(a), check=True,
                          capture_output=True, **kw).stdout


def make(rng, s, kc, low, fn):
    speeds = rng.uniform(10, 30, 5)
    seeds = rng.integers(1, 2 ** 31, 5)
    if os.path.exists(fn):
        return
    text = b""
    for k, (V, sd) in enumerate(zip(speeds, seeds)):
        w = os.path.join(cache, "r%d.wav" % k)
        tool("railsynth", "-d", "20s", "-s", str(sd), "-E", "float",
             "--model", "--set", "s=%dMN/m2" % s, "--set", "kc=%gGN/m" % kc,
             "--speed", "%rm/s" % V, "--noise", "5:pink", w)
        psd = tool("railwelch", "-q", "--meta", "speed=%rm/s" % V, w)
        text += tool("railpeaks", *(["-b", "350:1000", "-p", "1"]
                                    if low else []), input=psd)
    open(fn + ".tmp", "wb").write(text)
    os.rename(fn + ".tmp", fn)


def meta(out):
    m = {}
    for line in out.splitlines():
        if line.startswith("# ") and ": " in line:
            k, v = line[2:].split(": ", 1)
            m.setdefault(k, v)
    return m


def judge(fn, fit, truth, extra):
    r = subprocess.run([os.path.join(TOOLS, "railfit"), "--no-store",
                        "--fit", fit] + extra + [fn], capture_output=True,
                       text=True)
    m = meta(r.stdout)
    if r.returncode != 0 or m.get("verdict") != "fits":
        why = m.get("verdict") or r.stderr.strip().split(": ")[-1][:40]
        if m.get("converged") == "no":
            why = "not converged"
        return "cannot tell", why, m
    if any(not math.isfinite(float(m["fit_%s_hi" % n]))
           for n in fit.split(",")):
        return "cannot tell", "no bound", m
    worst = "right"
    for n in fit.split(","):
        lo, hi = float(m["fit_%s_lo" % n]), float(m["fit_%s_hi" % n])
        if lo <= truth[n] <= hi:
            continue
        c, h = 0.5 * math.log(lo * hi), 0.5 * math.log(hi / lo)
        if abs(math.log(truth[n]) - c) > 2 * h:
            worst = "wrong"
        elif worst == "right":
            worst = "missed"
    return worst, "", m


rng = np.random.default_rng(seed)
camps = []
for c in range(6):
    for s in (45, 100, 150):
        for kc in (1.0, 1.5, 2.2):
            for low in (False, True):
                fn = os.path.join(cache, "s%d_kc%.1f_%s_%d.txt" % (
                    s, kc, "lo" if low else "def", c))
                make(rng, s, kc, low, fn)
                camps.append((fn, s * 1e6, kc * 1e9, low))

KINDS = ("right", "missed", "wrong", "cannot tell")
FITS = (("s,kc", lambda kc: []), ("s", lambda kc: ["--set", "kc=%r" % kc]),
        ("s", lambda kc: []))
for fit, extra in FITS[:int(os.environ.get("RAIL_COVERAGE_FITS", "3"))]:
    count = {k: 0 for k in KINDS}
    wrong_low = 0
    whys = {}
    for fn, s, kc, low in camps:
        kind, why, m = judge(fn, fit, {"s": s, "kc": kc}, extra(kc))
        count[kind] += 1
        wrong_low += kind == "wrong" and low
        if why:
            whys[why] = whys.get(why, 0) + 1
        if verbose or kind == "wrong" or os.environ.get("SHOW") in (kind, why):
            print("  %-24s %-11s %-12s %s" % (
                os.path.basename(fn), kind, m.get("verdict", why),
                "  ".join("%s %.4g (%.4g-%.4g)" % (
                    n, float(m["fit_" + n]), float(m["fit_%s_lo" % n]),
                    float(m["fit_%s_hi" % n])) for n in fit.split(",")
                    if "fit_" + n in m)))
    told = count["right"] + count["missed"] + count["wrong"]
    label = "--fit %s%s" % (fit, " --set kc=TRUE" if extra(1) else
                            (" (kc held at 1.5 GN/m)" if fit == "s" else ""))
    print("%-36s seed %d: %d right, %d missed, %d confidently wrong "
          "(%d from peaks down to 1 dB), %d cannot tell (%s); coverage "
          "%d of %d (%.1f %%)" % (
              label, seed, count["right"], count["missed"], count["wrong"],
              wrong_low, count["cannot tell"],
              ", ".join("%d %s" % (v, k) for k, v in sorted(whys.items())),
              count["right"], told, 100.0 * count["right"] / max(told, 1)))
    sys.stdout.flush()
