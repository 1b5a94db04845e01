#!/usr/bin/env python3
"""peer_psd_scipy.py - a passive fit of Table 1 continued with SciPy.

The paper's 15-DoF model as peer_scipy.py writes it, with every K and C
written as L L^T (L lower triangular, its 6 entries free and unbounded),
so every model it tries is passive.  It starts from a biodyn parameter
file (say the result of `constrain psd` then `fit seed=1`), factors each
K and C, and runs scipy.optimize.least_squares (MINPACK
Levenberg-Marquardt, forward differences) on the L entries, restarting
every 5000 evaluations, until BUDGET_S seconds of CPU time are spent.

It prints `name value unit` lines: the J1+J2+J3 it starts from and ends
at, a trace of the best J against CPU seconds, the smallest damping
ratio of any mode, and between_ratio, the largest ratio of the model's
STHT inside an interval between two measured frequencies (16 points in
each, and the damped frequency of every mode) to the larger of its two
values at the interval's ends, as biodyn's eval reports it.  With OUT it
writes the final K and C into a copy of PARAMS, for biodyn's
`load params`.

With RESOLVED=1 in the environment the fit is under biodyn's
`resolved` as well: a row 30 max(0, re lambda + pi Delta(f) + 0.01) for
each mode (Delta the data's spacing at the mode's damped frequency f,
ramped to 0 within one spacing outside the band, as fitmap_stable.c
has it), the rows sorted by size; the best point is the one of least J
plus those rows, and peer_psd_resolved_miss is the largest shortfall
at the end over the rate asked (0 when every mode is resolved).

usage: peer_psd_scipy.py TABLE1 PARAMS [BUDGET_S] [OUT]
"""
import os

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import sys
import time

import numpy as np
from scipy.optimize import least_squares

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer_scipy as P  # noqa: E402

TRI = [(0, 0), (1, 0), (1, 1), (2, 0), (2, 1), (2, 2)]
AXES = "xyz"


def entry_name(i, t, r, c):
    return "%s%d[%s,%s]" % ("KC"[t], i + 1, AXES[r], AXES[c])


def read_params(path):
    """The 108 K and C entries of a biodyn parameter file."""
    val = {}
    with open(path) as f:
        for line in f:
            w = line.split()
            if w and not w[0].startswith("#"):
                val[w[0]] = float(w[1])
    x = np.zeros(P.NVAR)
    for i in range(P.NCONN):
        for t in range(2):
            for r in range(3):
                for c in range(3):
                    x[18 * i + 9 * t + 3 * r + c] = val[entry_name(i, t, r, c)]
    return x


def to_x(l):
    """L entries (..., 72) -> K and C entries (..., 108)."""
    l = np.asarray(l)
    L = np.zeros(l.shape[:-1] + (P.NCONN, 2, 3, 3))
    ll = l.reshape(l.shape[:-1] + (P.NCONN, 2, 6))
    for q, (r, c) in enumerate(TRI):
        L[..., r, c] = ll[..., q]
    return np.einsum("...rk,...ck->...rc", L, L).reshape(
        l.shape[:-1] + (P.NVAR,))


def to_l(x):
    """Each K and C's symmetric part, factored (nudged when singular)."""
    l = np.zeros(12 * P.NCONN)
    for i in range(P.NCONN):
        for t in range(2):
            a = x[18 * i + 9 * t: 18 * i + 9 * t + 9].reshape(3, 3)
            a = 0.5 * (a + a.T)
            f = np.linalg.cholesky(a + 1e-12 * np.trace(a) * np.eye(3))
            for q, (r, c) in enumerate(TRI):
                l[12 * i + 6 * t + q] = f[r, c]
    return l


def poles(x):
    """Eigenvalues of the state matrix of x (base fixed)."""
    k = x.reshape(P.NCONN, 2, 3, 3)
    kbig = np.einsum("iuv,irc->urvc", P.E, k[:, 0]).reshape(P.N3, P.N3)
    cbig = np.einsum("iuv,irc->urvc", P.E, k[:, 1]).reshape(P.N3, P.N3)
    minv = np.linalg.inv(P.MBIG)
    a = np.block([[np.zeros((P.N3, P.N3)), np.eye(P.N3)],
                  [-minv @ kbig, -minv @ cbig]])
    return np.linalg.eigvals(a)


STABLE_W = 30.0
STABLE_RATE = 0.01


def resolved_ask(freq, f):
    """The decay rate resolved asks of a mode at f Hz (fitmap_stable.c)."""
    x, n = freq, len(freq)
    d0, d1 = x[1] - x[0], x[n - 1] - x[n - 2]
    if n == 2 or f <= 0.5 * (x[0] + x[1]):
        d = d0
    elif f >= 0.5 * (x[n - 2] + x[n - 1]):
        d = d1
    else:
        i = 1
        while i + 1 < n and f > 0.5 * (x[i] + x[i + 1]):
            i += 1
        m0, m1 = 0.5 * (x[i - 1] + x[i]), 0.5 * (x[i] + x[i + 1])
        s0, s1 = x[i] - x[i - 1], x[i + 1] - x[i]
        d = s0 + (s1 - s0) / (m1 - m0) * (f - m0)
    w = 1.0
    if f < x[0] - d0 or f > x[n - 1] + d1:
        w = 0.0
    elif f < x[0]:
        w = 1.0 - (x[0] - f) / d0
    elif f > x[n - 1]:
        w = 1.0 - (f - x[n - 1]) / d1
    return np.pi * d * w


def resolved_gaps(freq, lam):
    """Each mode's shortfall and the rate asked of it."""
    ask = np.array([(resolved_ask(freq, abs(z.imag) / (2 * np.pi))
                     if z.imag != 0 else 0.0) + STABLE_RATE for z in lam])
    return lam.real + ask, ask


def between_ratio(x, freq, lam):
    """The largest model STHT inside an interval over the larger end."""
    fd = np.abs(lam.imag) / (2 * np.pi)
    sub = np.linspace(0, 1, 18)[1:-1]
    worst, where = 0.0, None
    for k in range(len(freq) - 1):
        lo, hi = freq[k], freq[k + 1]
        f = np.concatenate([lo + (hi - lo) * sub,
                            fd[(fd > lo) & (fd < hi)]])
        ends = P.stht(x, 2 * np.pi * np.array([lo, hi]))
        inside = P.stht(x, 2 * np.pi * f)
        for a in range(3):
            r = inside[a].max() / max(ends[a].max(), 1e-300)
            if r > worst:
                worst = r
                where = (AXES[a], f[np.argmax(inside[a])], lo, hi)
    return worst, where


def write_params(src, out, x):
    with open(src) as f:
        lines = f.read().splitlines()
    names = {entry_name(i, t, r, c): x[18 * i + 9 * t + 3 * r + c]
             for i in range(P.NCONN) for t in range(2)
             for r in range(3) for c in range(3)}
    with open(out + ".tmp", "w") as f:
        for line in lines:
            w = line.split()
            if w and w[0] in names:
                w[1] = repr(float(names[w[0]]))
                if len(w) >= 5 and float(w[1]) > float(w[4]):
                    w[4] = repr(float(w[1]))
                if len(w) >= 5 and float(w[1]) < float(w[3]):
                    w[3] = repr(float(w[1]))
                line = " ".join(w)
            f.write(line + "\n")
    os.replace(out + ".tmp", out)


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    freq, data = P.load_table(argv[1])
    x0 = read_params(argv[2])
    budget = float(argv[3]) if len(argv) > 3 else 120.0
    w = 2 * np.pi * freq
    t0 = time.process_time()
    best = [np.inf, to_l(x0)]
    trace = []

    resolved = os.environ.get("RESOLVED", "") not in ("", "0")

    def penalty(x):
        g, _ = resolved_gaps(freq, poles(x))
        return STABLE_W * np.sort(np.maximum(g, 0.0))[::-1]

    def res(l):
        x = to_x(l)
        r = P.stht(x, w) - data
        r = r.reshape(r.shape[:-2] + (-1,))
        if not resolved:
            return r
        if r.ndim == 1:
            return np.concatenate([r, penalty(x)])
        return np.hstack([r, np.array([penalty(v) for v in x])])

    def fun(l):
        r = res(l)
        j = float(r @ r)
        if j < best[0]:
            best[0], best[1] = j, l.copy()
            trace.append((time.process_time() - t0, j))
        if time.process_time() - t0 > budget:
            raise TimeoutError
        return r

    def jac(l):
        h = 1e-7 * np.maximum(np.abs(l), 1.0)
        r0 = res(l)
        return ((res(l[None, :] + np.diag(h)) - r0[None, :]) /
                h[:, None]).T

    try:
        while True:
            least_squares(fun, best[1], jac=jac, method="lm", ftol=1e-15,
                          xtol=1e-15, gtol=1e-15, max_nfev=5000)
    except TimeoutError:
        pass
    x = to_x(best[1])
    lam = poles(x)
    zeta = -lam.real / np.abs(lam)
    ratio, where = between_ratio(x, freq, lam)
    nd = data.size

    def jpart(l):
        r = res(l)[:nd]
        return float(r @ r)

    j0 = jpart(to_l(x0))
    print("peer_psd_J_start %.6g -" % j0)
    for t, j in trace[:: max(1, len(trace) // 20)]:
        print("peer_psd_trace %.1f %.6g" % (t, j))
    print("peer_psd_time_s %.1f s" % (time.process_time() - t0))
    print("peer_psd_J_total %.6g -" % jpart(best[1]))
    if resolved:
        g, ask = resolved_gaps(freq, lam)
        print("peer_psd_objective %.6g -" % best[0])
        print("peer_psd_resolved_miss %.3g -" % max(0.0, (g / ask).max()))
    print("peer_psd_zeta_min %.3g -" % zeta.min())
    print("peer_psd_between_ratio %.3g x" % ratio)
    if where is not None:
        print("peer_psd_between_peak stht_%s at %.4g Hz, between %g and %g"
              % where)
    if len(argv) > 4:
        write_params(argv[2], argv[4], x)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
