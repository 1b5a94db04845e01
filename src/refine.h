/* refine.h - bounded nonlinear least squares (Ceres Solver) behind a C API.
 *
 * Minimises 0.5 * sum_i rho(r_i(x)^2) over n variables within bounds, by
 * Ceres' trust-region Levenberg-Marquardt with a dense normal-equation
 * Cholesky solver.  rho is the identity or a robust loss.  The residuals
 * and their analytic Jacobian come from a callback.  Ceres prints nothing
 * through this
 * wrapper: its glog output is switched off (FLAGS_minloglevel = FATAL) the
 * first time a function here runs, and its own reports are silenced.
 *
 * Covariance and identifiability.  On request the solve also returns
 * (J^T J)^+ at the optimum (not scaled by a residual variance; multiply
 * by final_ssq / (m - rank) for that) and the singular values of J with
 * the numerical rank and the null-space directions: the right singular
 * vectors whose singular value is at most null_tol * the largest (these
 * are the eigenvectors of J^T J with eigenvalues below null_tol^2 times
 * the largest).  Scale the variables (e.g. relative to their values)
 * before reading much into them. */
#ifndef BIODYN_REFINE_H
#define BIODYN_REFINE_H

#include <signal.h>

#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

enum refine_loss {
	REFINE_LOSS_NONE,
	REFINE_LOSS_HUBER,	/* rho(s) = s for s <= a^2, 2a sqrt(s) - a^2 */
	REFINE_LOSS_CAUCHY	/* rho(s) = a^2 log(1 + s / a^2) */
};

/* Residuals r (m values) at x (n values) and, if jac is not NULL, their
 * Jacobian dr_i/dx_j at jac[i * n + j].  Returns 0 on success, non-zero
 * when x is infeasible (the solver then rejects the step).  Called from
 * one thread at a time, once per point (the wrapper keeps the last r and
 * J); it must give the same answer for the same x. */
typedef int (*refine_residual_fn)(const double *x, double *r, double *jac,
    void *ctx);

/* Called after each iteration with the cost at the current point (0.5 *
 * sum rho(r^2)); iteration 0 is the start.  Returns non-zero to stop. */
typedef int (*refine_progress_fn)(int iteration, double cost, void *ctx);

typedef struct refine_options {
	int max_iter;		/* iterations, >= 0 */
	double time_limit_s;	/* 0 = none */
	int loss;		/* enum refine_loss */
	double loss_scale;	/* a in the loss, > 0 */
	double function_tol;	/* relative decrease of the cost */
	double gradient_tol;	/* max norm of the projected gradient */
	double parameter_tol;	/* relative step size */
	int want_covariance;	/* fill covariance, singular values, null space */
	double null_tol;	/* relative singular value counted as zero */
	int threads;		/* Ceres threads; 0 = 1 */
	int stall_iter;		/* stop when the cost fell by less than
				   stall_rel of itself over the last
				   stall_iter iterations; 0 = never */
	double stall_rel;
	volatile sig_atomic_t *stop;	/* stop when *stop != 0; may be NULL */
	refine_progress_fn progress;	/* may be NULL */
	void *progress_ctx;
} refine_options;

#define REFINE_MSG_MAX 256

/* What refine_solve did.  The arrays belong to the summary: release them
 * with refine_summary_free. */
typedef struct refine_summary {
	int status;		/* same as refine_solve's return value */
	int converged;		/* at a stationary point: Ceres' gradient
				   tolerance met, or its step or function
				   tolerance met where no one variable's
				   Gauss-Newton step would remove more than
				   1e-10 of the cost */
	double initial_cost;	/* Ceres cost 0.5 * sum rho(r_i^2) at the start */
	double final_cost;	/* the same at the returned x */
	double initial_ssq;	/* sum r_i^2 (no loss) at the start */
	double final_ssq;	/* sum r_i^2 (no loss) at the returned x */
	int iterations;		/* iterations after the start */
	double time_s;		/* wall time in the solver */
	char message[REFINE_MSG_MAX];	/* how it ended, in biodyn's words
					   ("converged: ...", "stopped: ..."),
					   or the error */
	int n;			/* size of the arrays below */
	int have_covariance;
	double *covariance;	/* n x n row-major, or NULL */
	double *singular_values;	/* n, decreasing (zeros when m < n) */
	int rank;		/* singular values above null_tol * largest */
	int nnull;		/* n - rank */
	double *null_space;	/* nnull x n: row k is a unit null vector */
} refine_summary;

/* Defaults: 200 iterations, no time limit, no loss (scale 1), tolerances
 * 1e-10 (function), 1e-12 (gradient), 1e-10 (parameter), no covariance,
 * null_tol 1e-7, one thread, no stall test, no stop flag, no progress
 * callback. */
refine_options refine_default_options(void);

/* Minimises over x (n values: the start on entry, clipped into the bounds;
 * the result on return) within lo <= x <= hi (lo, hi may be NULL or hold
 * +-HUGE_VAL for no bound), with m residuals from f.  o may be NULL for the
 * defaults; s may be NULL.  Returns
 *   BD_OK               converged, or stopped by max_iter or the time limit
 *                       with a usable result (s->converged tells which);
 *   BD_ERR_INTERRUPTED  stopped by o->stop or the progress callback; x is
 *                       the best point so far;
 *   BD_ERR_INVAL        bad sizes, bounds or options, or an infeasible
 *                       start;
 *   BD_ERR_SOLVER       Ceres failed (s->message says why);
 *   BD_ERR_NOMEM.
 * When o->want_covariance is set and the solve succeeded, s also holds the
 * covariance, singular values, rank and null space (refine.h top).  If
 * the covariance cannot be computed have_covariance stays 0 and the
 * message says so; the status is unchanged. */
int refine_solve(const refine_options *o, int n, double *x,
    const double *lo, const double *hi, int m, refine_residual_fn f,
    void *ctx, refine_summary *s);

/* Frees the arrays of s and sets them to NULL.  Safe on a summary filled
 * by a failed refine_solve. */
void refine_summary_free(refine_summary *s);

/* Singular value analysis of the m x n row-major matrix jac.  Fills (each
 * may be NULL) sv[n] with the singular values in decreasing order (zeros
 * past min(m, n)), *rank with the number above rel_tol * sv[0], *nnull
 * with n - rank, and null_space (room for n x n) with the nnull unit
 * vectors of the null space, one per row, in the order of sv[rank..n-1];
 * each is signed so its largest component is positive.  Returns BD_OK,
 * BD_ERR_INVAL (bad sizes, rel_tol < 0, non-finite entries) or
 * BD_ERR_NOMEM. */
int refine_jacobian_analysis(int m, int n, const double *jac, double rel_tol,
    double *sv, int *rank, double *null_space, int *nnull);

#ifdef __cplusplus
}
#endif

#endif
