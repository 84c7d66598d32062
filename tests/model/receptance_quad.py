"""The residue sum of railmodel (Eq. 7) against direct numerical integration
of the Fourier integral of Eq. 6 with scipy.integrate.quad, at many
(xi, f, V).  M(k) and N(k) are written here again from Eq. 4-5, with the
complex stiffnesses of SPEC §5; nothing of the C code is reused.

The integrand M/N e^{-ik xi} decays like 1/(a2 k^2), a2 = GA kappa - rhoA V^2.
Its asymptote 1/(a2 (k^2 + alpha^2)) is subtracted and integrated in closed
form (e^{-alpha|xi|} / (2 alpha a2) after the 1/2pi); the remainder, O(1/k^3),
is folded onto [0, inf) as even and odd parts and integrated with quad's
Fourier weights (QAWO on [0, K], QAWF on [K, inf)), split at the poles.
"""
import math

import numpy as np
from scipy import integrate

from railtest import Tap, parse_stream, run

TRACK = dict(EI=6.42e6, GA=617e6, kappa=0.4, rhoA=60.0, rhoI=0.240,
             s=40e6 / 0.6, eta_s=0.15, eta_rail=0.02)


def mn(k, f, V, t=TRACK):
    w = 2 * math.pi * f
    GAk = t["GA"] * t["kappa"] * (1 + 1j * t["eta_rail"])
    EI = t["EI"] * (1 + 1j * t["eta_rail"])
    s = t["s"] * (1 + 1j * t["eta_s"])
    om = k * V + w
    M = GAk + EI * k * k - t["rhoI"] * om * om
    N = (GAk * k * k + s - t["rhoA"] * om * om) * M - GAk * GAk * k * k
    return M, N


def quad_receptance(xi, f, V, t=TRACK):
    GAk = t["GA"] * t["kappa"] * (1 + 1j * t["eta_rail"])
    a2 = GAk - t["rhoA"] * V * V
    alpha = 1.0
    scale = abs(a2)

    def r(k):
        M, N = mn(k, f, V, t)
        return scale * (M / N - 1 / (a2 * (k * k + alpha * alpha)))

    def even(k):
        return r(k) + r(-k)

    def odd(k):
        return r(k) - r(-k)

    # Real parts of the poles: where the remainder has its peaks.
    ks = np.linspace(-60, 60, 240001)
    M, N = mn(ks, f, V, t)
    g = np.abs(M / N)
    peaks = ks[1:-1][(g[1:-1] > g[:-2]) & (g[1:-1] > g[2:])]
    pts = sorted(set([0.0] + [abs(p) for p in peaks]))
    edges = [0.0]
    for p in pts:
        for d in (-0.3, -0.05, 0.0, 0.05, 0.3):
            if p + d > edges[-1] + 1e-6:
                edges.append(p + d)
    K = max(40.0, edges[-1] + 5)
    edges.append(K)
    edges = sorted(set(edges))
    opts = dict(limit=400, epsabs=1e-14, epsrel=1e-11)

    def part(fun, weight):
        total = 0.0
        for comp in (np.real, np.imag):
            def h(k, comp=comp):
                return comp(fun(k))
            v = 0.0
            for a, b in zip(edges[:-1], edges[1:]):
                if xi == 0:
                    v += integrate.quad(h, a, b, **opts)[0] if \
                        weight == "cos" else 0.0
                else:
                    v += integrate.quad(h, a, b, weight=weight,
                                        wvar=abs(xi), **opts)[0]
            if xi == 0:
                if weight == "cos":
                    v += integrate.quad(h, K, np.inf, **opts)[0]
            else:
                v += integrate.quad(h, K, np.inf, weight=weight,
                                    wvar=abs(xi), limlst=200,
                                    epsabs=1e-14)[0]
            total = total + (v if comp is np.real else 1j * v)
        return total

    sgn = 1.0 if xi >= 0 else -1.0
    integral = part(even, "cos") - 1j * sgn * part(odd, "sin")
    rem = integral / scale / (2 * math.pi)
    asym = math.exp(-alpha * abs(xi)) / (2 * alpha * a2)
    return rem + asym


def main():
    t = Tap()
    xis = [-4.0, -2.5, -0.6, 0.0, 0.6, 2.5, 4.0]
    worst = 0.0
    n = 0
    for V in (0.0, 40.0, 100.0):
        for f in (20.0, 150.0, 300.0, 700.0, 1200.0):
            p = run(["railmodel", "receptance", "--freq", repr(f),
                     "--speed", repr(V) + "m/s", "--xi", ",".join(map(repr, xis))],
                    expect=0)
            b = parse_stream(p.stdout)[0]
            H = b.col("re") + 1j * b.col("im")
            xs = b.col("xi_m")
            h0 = abs(H[xs == 0][0])
            for xi, h in zip(xs, H):
                q = quad_receptance(float(xi), f, V)
                err = abs(h - q) / max(abs(q), 1e-9 * h0)
                worst = max(worst, err)
                n += 1
                t.ok(err < 1e-6, "H(%g m, %g Hz, %g m/s): residues vs "
                     "quadrature, rel %.2g" % (xi, f, V, err),
                     "residues %r, quadrature %r" % (h, q))
    # The comparison resolves the Doppler asymmetry: H(xi) is not H(-xi).
    p = run(["railmodel", "receptance", "--freq", "300", "--speed", "100m/s",
             "--xi", "2.5"], expect=0)
    b = parse_stream(p.stdout)[0]
    h = b.col("re")[0] + 1j * b.col("im")[0]
    q = quad_receptance(-2.5, 300.0, 100.0)
    t.ok(abs(h - q) > 1e-3 * abs(q), "the check can fail: H(2.5 m) differs "
         "from the quadrature at -2.5 m by %.2g (rel)" % (abs(h - q) / abs(q)))
    t.ok(n == 105, "%d points, worst relative difference %.3g" % (n, worst))
    t.done()


if __name__ == "__main__":
    main()
