"""A vectorised numpy implementation of the model of the reference paper
(track §3, vehicle and coupling §4), written independently of lib/ for the
cross-check in model_numpy.py and for bench/model/bench_forces.py.

Conventions as in railmodel(1): time factor e^{i omega t}; wheels at x_i,
leading first, H_t[i, j] = H(x_i - x_j); the FRA spectrum of Eq. 10,
one-sided, per Hz: 2 pi S_r(omega / V) / V.
"""
import math

import numpy as np

TRACK = dict(EI=6.42e6, GA=617e6, kappa=0.4, rhoA=60.0, rhoI=0.240,
             s=40e6 / 0.6, eta_s=0.15, eta_rail=0.02)
VEHICLE = dict(mb=2.045e4, Jb=8.994e5, mt=2.223e3, Jt=1.629e3, mw=8.94e2,
               a=7.85, b=1.25, k1=1.22e6, c1=1.5e4, k2=3.4e5, c2=2.0e4,
               kc=1.5e9)
FRA6 = dict(fra_k=1.0, fra_Av=0.0339e-4, fra_Oc=0.8245)


def poly_mn(f, V, t=TRACK):
    """Coefficients (lowest first) of N(k) and M(k), per frequency."""
    w = 2 * np.pi * np.asarray(f, dtype=float)
    G = t["GA"] * t["kappa"] * (1 + 1j * t["eta_rail"])
    EI = t["EI"] * (1 + 1j * t["eta_rail"])
    s = t["s"] * (1 + 1j * t["eta_s"])
    rA, rI = t["rhoA"], t["rhoI"]
    one = np.ones_like(w)
    # A(k) = G k^2 + s - rA (kV + w)^2, B(k) = G + EI k^2 - rI (kV + w)^2
    A = np.stack([s - rA * w * w, -2 * rA * V * w, (G - rA * V * V) * one])
    B = np.stack([G - rI * w * w, -2 * rI * V * w, (EI - rI * V * V) * one])
    N = np.zeros((5,) + w.shape, dtype=complex)
    for i in range(3):
        for j in range(3):
            N[i + j] += A[i] * B[j]
    N[2] -= G * G
    return N, B


def poles(f, V, t=TRACK):
    """The four poles per frequency, labelled as the paper does."""
    N, _ = poly_mn(f, V, t)
    nf = N.shape[1]
    C = np.zeros((nf, 4, 4), dtype=complex)
    C[:, 1:, :3] = np.eye(3)
    C[:, :, 3] = -(N[:4] / N[4]).T
    k = np.linalg.eigvals(C)
    for _ in range(3):      # Newton on N
        p = np.zeros_like(k)
        dp = np.zeros_like(k)
        for c in N[::-1]:
            dp = dp * k + p
            p = p * k + c[:, None]
        k = k - p / dp
    up = np.imag(k) > 0
    if not np.all(up.sum(axis=1) == 2):
        raise ValueError("not two poles in each half plane")
    # sort: upper first, then by |Re| within each half
    # upper half first, then by |Re| within each half
    order = np.lexsort((np.abs(np.real(k)), ~up), axis=-1)
    return np.take_along_axis(k, order, axis=1)


def residues(f, V, t=TRACK):
    N, B = poly_mn(f, V, t)
    k = poles(f, V, t)
    dN = sum(i * N[i][:, None] * k ** (i - 1) for i in range(1, 5))
    M = sum(B[i][:, None] * k ** i for i in range(3))
    return k, M / dN


def receptance(xi, f, V, t=TRACK):
    """H(xi, f) for an array xi (any shape) and frequencies f: (nf,) + xi."""
    k, r = residues(f, V, t)
    xi = np.asarray(xi, dtype=float)
    x = xi[None, ...]
    ex = lambda n: r[:, n].reshape((-1,) + (1,) * xi.ndim) * np.exp(
        -1j * x * k[:, n].reshape((-1,) + (1,) * xi.ndim))
    ahead = -1j * (ex(2) + ex(3))
    behind = 1j * (ex(0) + ex(1))
    return np.where(x >= 0, ahead, behind)


def vehicle_matrices(v=VEHICLE):
    """M, C, K of the half vehicle written out entry by entry.  DOFs: body
    bounce and pitch, bogie 1 and 2 bounce and pitch, wheels 1-4."""
    a, b = v["a"], v["b"]
    M = np.diag([v["mb"], v["Jb"], v["mt"], v["Jt"], v["mt"], v["Jt"],
                 v["mw"], v["mw"], v["mw"], v["mw"]])

    def stiff(k1, k2):
        K = np.zeros((10, 10))
        K[0, 0] = 2 * k2
        K[1, 1] = 2 * k2 * a * a
        K[0, 2] = K[2, 0] = -k2
        K[0, 4] = K[4, 0] = -k2
        K[1, 2] = K[2, 1] = -k2 * a
        K[1, 4] = K[4, 1] = k2 * a
        for bog, (z, th) in enumerate(((2, 3), (4, 5))):
            K[z, z] = k2 + 2 * k1
            K[th, th] = 2 * k1 * b * b
            for wi, xb in ((6 + 2 * bog, b), (7 + 2 * bog, -b)):
                K[wi, wi] = k1
                K[z, wi] = K[wi, z] = -k1
                K[th, wi] = K[wi, th] = -k1 * xb
        return K

    return M, stiff(v["c1"], v["c2"]), stiff(v["k1"], v["k2"])


def wheel_frf(f, v=VEHICLE):
    M, C, K = vehicle_matrices(v)
    w = 2 * np.pi * np.asarray(f, dtype=float)[:, None, None]
    D = -M * w * w + 1j * w * C + K
    E = np.zeros((10, 4))
    E[6:, :] = np.eye(4)
    X = np.linalg.solve(D, np.broadcast_to(E, D.shape[:1] + E.shape))
    return X[:, 6:, :]


def fra_hz(f, V, fra=FRA6):
    W = 2 * np.pi * np.asarray(f, dtype=float) / V
    oc2 = fra["fra_Oc"] ** 2
    return 2 * np.pi / V * fra["fra_k"] * fra["fra_Av"] * oc2 / (
        W * W * (W * W + oc2))


def forces(f, V, x=None, vehicle=True, excitation="uncorrelated",
           active=0, moving_irregularity=False, t=TRACK, v=VEHICLE,
           fra=FRA6):
    """Force PSDs (nf, n) and rail PSDs at the contacts (nf, n)."""
    f = np.asarray(f, dtype=float)
    if x is None:
        a, b = v["a"], v["b"]
        x = np.array([a + b, a - b, -a + b, -a - b])
    x = np.asarray(x, dtype=float)
    n = len(x)
    Vr = 0.0 if moving_irregularity else V
    Ht = receptance(x[:, None] - x[None, :], f, Vr, t)
    w = 2 * np.pi * f
    if vehicle:
        Hw = wheel_frf(f, v)
    else:
        Hw = -np.eye(n)[None] / (v["mw"] * w[:, None, None] ** 2)
    A = Hw + Ht + np.eye(n)[None] / v["kc"]
    Kd = np.linalg.inv(A)
    if excitation == "uncorrelated":
        Bm = np.broadcast_to(np.eye(n), (len(f), n, n))
    elif excitation == "active":
        Bm = np.zeros((len(f), n, n))
        Bm[:, active, active] = 1
    else:
        Bm = np.exp(1j * w[:, None, None] * (x[None, None, :] -
                                             x[None, :, None]) / V)
    Sr = fra_hz(f, V, fra)[:, None, None]
    Sf = np.conj(Kd) @ (Bm * Sr) @ np.transpose(Kd, (0, 2, 1))
    G = Ht @ Kd
    Su = np.conj(G) @ (Bm * Sr) @ np.transpose(G, (0, 2, 1))
    return (np.real(np.diagonal(Sf, axis1=1, axis2=2)),
            np.real(np.diagonal(Su, axis1=1, axis2=2)))
