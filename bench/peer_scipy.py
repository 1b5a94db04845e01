#!/usr/bin/env python3
"""peer_scipy.py - the same fit as bench_fit, written with SciPy.

The paper's 15-DoF matrix model (DESIGN.md section 1): 5 segments with the
masses of eq. 24, 6 connections with full 3x3 K and C, STHT_a = |P5_a/P0_a|
with the base moving along axis a alone.  All 108 K and C entries are
fitted to Table 1's STHT x, y, z from the default start (diagonal K 2e4
N/m, C 200 N s/m, off-diagonal entries zero):

  1. scipy.optimize.differential_evolution on the signed-log coordinates
     of biodyn's GA, u = sign(x) log10(1 + |x| / x_ref), with the GA's box
     (x_ref = M 10^-4, |x| <= M 10^4, M = max(|x0|, 1)), seed 1, a fixed
     number of generations, the default start in the first population;
  2. scipy.optimize.least_squares (MINPACK Levenberg-Marquardt) from the
     best point, on the raw entries like biodyn's Ceres refine, with a
     forward-difference Jacobian evaluated as one batched solve.

Times are this process's CPU seconds (numpy is held to one thread).  It
prints `name value unit` lines.  Given biodyn's trace (bench_fit's
TRACEFILE: `t_s J` lines), it also prints the time each needed to reach
the same objective X, the larger of the two final values, and their
ratio.

usage: peer_scipy.py TABLE1 [BIODYN_TRACE] [BUDGET_S]
"""
import os

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = "1"

import sys
import time

import numpy as np
from scipy.optimize import differential_evolution, least_squares

MASS = np.array([13.416, 8.66, 19.971, 8.28, 5.237])
SEAT, BACK = -1, -2
CONN = [(SEAT, 0), (0, 1), (1, 2), (2, 3), (BACK, 2), (2, 4)]
HEAD = 4
NSEG, NCONN = 5, 6
N3 = 3 * NSEG
NVAR = 18 * NCONN          # per connection: K (9, row-major x y z), C (9)
DE_GENS = 150              # generations of differential evolution
DE_POP = 1                 # scipy's popsize: times the number of variables


def load_table(path):
    """freq (n,), stht (3, n) in axis order x, y, z."""
    names = None
    rows = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0].strip()
            if not line:
                continue
            if names is None:
                names = line.split()
                continue
            rows.append([float(v) for v in line.split()])
    a = np.array(rows)
    col = {n: i for i, n in enumerate(names)}
    return a[:, col["freq_hz"]], np.array(
        [a[:, col["stht_" + ax]] for ax in "xyz"])


def incidence():
    """E[i] (5x5) and base rows b[i] (5,) of each connection."""
    e = np.zeros((NCONN, NSEG, NSEG))
    b = np.zeros((NCONN, NSEG))
    for i, (u, v) in enumerate(CONN):
        e[i, v, v] += 1
        if u >= 0:
            e[i, u, u] += 1
            e[i, u, v] -= 1
            e[i, v, u] -= 1
        else:
            b[i, v] = 1
    return e, b


E, BASE = incidence()
MBIG = np.kron(np.diag(MASS), np.eye(3))


def stht(x, w):
    """|H_head,aa| for parameter vectors x (..., 108) at w (nf,):
    shape (..., 3, nf)."""
    x = np.asarray(x)
    k = x[..., :].reshape(x.shape[:-1] + (NCONN, 2, 3, 3))
    kk, cc = k[..., 0, :, :], k[..., 1, :, :]
    # A = Kbig + s Cbig + s^2 M; B = Kb + s Cb (15 x 3)
    kbig = np.einsum("iuv,...irc->...urvc", E, kk).reshape(
        x.shape[:-1] + (N3, N3))
    cbig = np.einsum("iuv,...irc->...urvc", E, cc).reshape(
        x.shape[:-1] + (N3, N3))
    kb = np.einsum("iu,...irc->...urc", BASE, kk).reshape(
        x.shape[:-1] + (N3, 3))
    cb = np.einsum("iu,...irc->...urc", BASE, cc).reshape(
        x.shape[:-1] + (N3, 3))
    s = 1j * w
    sh = x.shape[:-1] + (len(w),)
    a = (kbig[..., None, :, :] + s[:, None, None] * cbig[..., None, :, :]
         + (s * s)[:, None, None] * MBIG)
    b = kb[..., None, :, :] + s[:, None, None] * cb[..., None, :, :]
    h = np.linalg.solve(np.broadcast_to(a, sh + (N3, N3)),
                        np.broadcast_to(b, sh + (N3, 3)))
    y = np.abs(h[..., 3 * HEAD + np.arange(3), np.arange(3)])  # (..., nf, 3)
    return np.moveaxis(y, -1, -2)


class Run:
    """Residuals with a record of the best J against CPU time."""

    def __init__(self, freq, data, budget):
        self.w = 2 * np.pi * freq
        self.data = data
        self.t0 = time.process_time()
        self.budget = budget
        self.best = np.inf
        self.trace = []

    def now(self):
        return time.process_time() - self.t0

    def residuals(self, x):
        r = stht(x, self.w) - self.data
        return r.reshape(r.shape[:-2] + (-1,))

    def note(self, j):
        j = np.nan_to_num(j, nan=np.inf)
        m = float(np.min(j))
        if m < self.best:
            self.best = m
            self.trace.append((self.now(), m))
        if self.now() > self.budget:
            raise TimeoutError

    def j_of(self, x):
        r = self.residuals(x)
        j = np.sum(r * r, axis=-1)
        self.note(j)
        return j


def start():
    x0 = np.zeros(NVAR)
    for i in range(NCONN):
        x0[18 * i: 18 * i + 9: 4] = 2e4
        x0[18 * i + 9: 18 * i + 18: 4] = 200.0
    return x0


def signed_log(x0, decades=4.0):
    """Map u -> x of biodyn's GA and the box in u."""
    mag = np.maximum(np.abs(x0), 1.0)
    xref = mag * 10.0 ** -decades
    umax = np.log10(1.0 + mag * 10.0 ** decades / xref)

    def to_x(u):
        return np.sign(u) * xref * (10.0 ** np.abs(u) - 1.0)

    def to_u(x):
        return np.sign(x) * np.log10(1.0 + np.abs(x) / xref)
    return to_x, to_u, umax


def fit(freq, data, budget):
    run = Run(freq, data, budget)
    x0 = start()
    to_x, to_u, umax = signed_log(x0)
    bounds = list(zip(-umax, umax))

    def de_cost(u):
        # vectorized: u is (NVAR, S)
        return run.j_of(to_x(np.asarray(u).T))

    xbest = x0
    run.j_of(x0)
    try:
        de = differential_evolution(
            de_cost, bounds, seed=1, maxiter=DE_GENS, popsize=DE_POP,
            tol=0, polish=False, init="latinhypercube", x0=to_u(x0),
            vectorized=True, updating="deferred")
        xbest = to_x(de.x)
    except TimeoutError:
        pass
    t_de, j_de = run.now(), run.best

    def fun(x):
        r = run.residuals(x)
        run.note(np.sum(r * r))
        return r

    def jac(x):
        h = 1e-7 * np.maximum(np.abs(x), 1.0)
        xs = x[None, :] + np.diag(h)
        r0 = run.residuals(x)
        return ((run.residuals(xs) - r0[None, :]) / h[:, None]).T

    if run.now() < budget:
        try:
            least_squares(fun, xbest, jac=jac, method="lm",
                          ftol=1e-10, xtol=1e-12, gtol=1e-12,
                          max_nfev=100000)
        except TimeoutError:
            pass
    return run, t_de, j_de


def time_to(trace, x):
    """First time at which the trace's J <= x, or None."""
    for t, j in trace:
        if j <= x:
            return t
    return None


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    budget = float(argv[3]) if len(argv) > 3 else 90.0
    freq, data = load_table(argv[1])
    run, t_de, j_de = fit(freq, data, budget)
    print("peer_scipy_de_time_s %.2f s" % t_de)
    print("peer_scipy_de_J %.6g -" % j_de)
    for t, j in run.trace[:: max(1, len(run.trace) // 20)]:
        print("peer_trace %.2f %.6g" % (t, j))
    print("peer_scipy_time_s %.2f s" % run.now())
    print("peer_scipy_J_total %.6g -" % run.best)
    if len(argv) < 3:
        return 0
    btrace = []
    with open(argv[2]) as f:
        for line in f:
            t, j = line.split()
            btrace.append((float(t), float(j)))
    target = max(run.best, min(j for _, j in btrace))
    tb, ts = time_to(btrace, target), time_to(run.trace, target)
    print("peer_target_J %.6g -" % target)
    print("peer_biodyn_time_to_target_s %.2f s" % tb)
    print("peer_scipy_time_to_target_s %.2f s" % ts)
    print("peer_time_ratio %.1f scipy/biodyn" % (ts / max(tb, 1e-3)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
