"""What railfit fits, computed independently of lib/: the maxima of the
rail acceleration PSD at the half vehicle's first contact point (the PSD
railsynth --model synthesises) near each interference frequency of
railmodel predict, from numpy's model (tests/model/npmodel.py): the
largest of ln S on a grid over 2 % either side of the prediction, refined
by Newton steps on its central differences; a prediction with no
maximum inside that reach (a spacing the half vehicle lacks) is kept."""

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


def roots(V, sets=(), band="400:1000"):
    """railmodel predict's interference frequencies (kind 0) at V."""
    args = ["railmodel", "predict", "--speed", repr(float(V)) + "m/s",
            "--band", band]
    for s in sets:
        args += ["--set", s]
    b = parse_stream(run(args, expect=0).stdout)[0]
    a = b.array()
    return a[a[:, b.columns.index("kind")] == 0][:, b.columns.index("freq_hz")]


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
    for f0 in roots(V, sets, band):
        m = maximum(f0, V, t, v)
        out.append(f0 if m is None else m)
    return np.sort(np.array(out))
