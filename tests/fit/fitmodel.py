"""What railfit fits, computed independently of lib/: the maxima of the
rail acceleration PSD at the half vehicle's first contact point (the PSD
railsynth --model synthesises) near each interference frequency of
railmodel predict, from numpy's model (tests/model/npmodel.py): the
largest of ln S on a grid over 2 % either side of the prediction, refined
by Newton steps on its central differences; a prediction with no
maximum inside that reach, or of a spacing no two wheels of the half
vehicle have (the gap between cars), is kept."""

import os
import sys

import numpy as np

from railtest import SRC, parse_stream, run

sys.path.insert(0, os.path.join(SRC, "tests", "model"))
import npmodel  # noqa: E402


def params(sets):
    """npmodel's track and vehicle dictionaries with the NAME=VALUE sets."""
    t, v = dict(npmodel.TRACK), dict(npmodel.VEHICLE)
    for a in sets:
        k, x = a.split("=")
        (t if k in t else v)[k] = float(x)
    return t, v


def rail_psd(f, V, t, v):
    f = np.asarray(f, dtype=float)
    _, su = npmodel.forces(f, V, t=t, v=v)
    return su[:, 0] * (2 * np.pi * f) ** 4


def roots(V, sets=(), band="400:1000", spacings=False):
    """railmodel predict's interference frequencies (kind 0) at V (and
    their spacings)."""
    args = ["railmodel", "predict", "--speed", repr(float(V)) + "m/s",
            "--band", band]
    for s in sets:
        args += ["--set", s]
    b = parse_stream(run(args, expect=0).stdout)[0]
    a = b.array()
    a = a[a[:, b.columns.index("kind")] == 0]
    f = a[:, b.columns.index("freq_hz")]
    return (f, a[:, b.columns.index("spacing_m")]) if spacings else f


def half_vehicle(L, v):
    """Whether two wheels of the half vehicle (at +-a +-b) are L apart."""
    w = [v["a"] + v["b"], v["a"] - v["b"], v["b"] - v["a"], -v["a"] - v["b"]]
    return any(abs(abs(x - y) - L) <= 1e-6 * L for i, x in enumerate(w)
               for y in w[i + 1:])


def maximum(f0, V, t, v, reach=0.02):
    """The maximum of ln S within reach of f0, or None."""
    f = np.linspace((1 - reach) * f0, (1 + reach) * f0, 801)
    i = int(np.argmax(np.log(rail_psd(f, V, t, v))))
    if i == 0 or i == f.size - 1:
        return None
    x = f[i]
    for _ in range(3):
        h = 1e-4 * x
        um, u0, up = np.log(rail_psd([x - h, x, x + h], V, t, v))
        x -= 0.5 * h * (up - um) / (up - 2 * u0 + um)
    return float(x)


def maxima(V, sets=(), band="400:1000"):
    """The frequencies railfit pairs and fits at V, ascending."""
    t, v = params(sets)
    out = []
    for f0, L in zip(*roots(V, sets, band, spacings=True)):
        m = maximum(f0, V, t, v) if half_vehicle(L, v) else None
        out.append(f0 if m is None else m)
    return np.sort(np.array(out))


def welch_estimate(m, V, sets=(), fs=10000.0, nperseg=2048):
    """What railpeaks finds of the maximum m in the expectation of a Welch
    PSD (periodic Hann segments of nperseg at fs, bins k fs/nperseg): the
    model's PSD convolved with the segments' spectral window |W|^2 (by the
    DTFT of the window on a grid of 0.02 Hz over +-40 Hz), its highest bin
    and the parabola through the dB values there."""
    t, v = params(sets)
    n = np.arange(nperseg)
    w = 0.5 - 0.5 * np.cos(2 * np.pi * n / nperseg)
    nu = np.arange(-40, 40.00001, 0.02)
    K = np.abs(np.exp(-2j * np.pi * np.outer(nu, n) / fs) @ w) ** 2
    K /= K.sum()
    df = fs / nperseg
    k0 = int(round(m / df))
    ks = np.arange(k0 - 3, k0 + 4)
    fine = np.arange(ks[0] * df - 41, ks[-1] * df + 41, 0.02)
    S = rail_psd(fine, V, t, v)
    E = np.array([np.sum(K * np.interp(k * df - nu, fine, S)) for k in ks])
    y = 10 * np.log10(E)
    i = int(np.argmax(y[1:-1])) + 1
    d = 0.5 * (y[i - 1] - y[i + 1]) / (y[i - 1] - 2 * y[i] + y[i + 1])
    return float((ks[i] + d) * df)
