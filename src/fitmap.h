/* fitmap.h - how a constraint maps the variables onto the parameters
 * (private to fitprob.c and the fitmap_*.c files).
 *
 * Each constraint of fitprob.h is a method table, as GSL's solvers are:
 *
 *   fitmap_free.c    FIT_FREE: one variable per free parameter;
 *   fitmap_sym.c     FIT_SYMMETRIC: the free parameters, with each
 *                    off-diagonal pair of K and C tied;
 *   fitmap_psd.c     FIT_PSD: the free parameters outside K and C, and
 *                    the entries of L in K = L L^T (and C likewise), with
 *                    the caps on the diagonals as a penalty;
 *   fitmap_stable.c  FIT_STABLE: FIT_FREE's mapping with the stability
 *                    penalty on by default; and that penalty, which any
 *                    map adds under a margin (fitprob_set_margin).
 *
 * fitprob.c keeps what does not depend on the mapping: the data, the
 * weights, the residuals and their assembly.  A map's variables are
 * FITVAR_PARAM ones (handled by the fitmap_param_* functions, which
 * every map shares) and its own kinds. */
#ifndef BIODYN_FITMAP_H
#define BIODYN_FITMAP_H

#include <stddef.h>

#include "fitprob.h"

/* What expand leaves for chain_row and penalty, per point: under FIT_PSD
 * the L matrices, 9 doubles each.  fitprob keeps one of these per
 * thread (scratch_L); this many doubles are enough for any map. */
#define FITMAP_STATE_SIZE(m) (18 * (size_t)(m)->nconn + 1)

struct fit_map {
	/* Adds the variables (fitmap_add_var) from fp->p0, which holds the
	 * model's values, and sets up the map's own state (fp->state) and
	 * penalty count (fp->ncap).  Returns BD_OK or BD_ERR_NOMEM (free
	 * then releases what it took). */
	int (*alloc)(fitprob *fp);
	/* The value of variable i that represents fp->p0, before the
	 * bounds clip it. */
	double (*start)(const fitprob *fp, int i);
	/* The full parameter vector p (m->np) for x, leaving the point's
	 * state in L (FITMAP_STATE_SIZE). */
	void (*expand)(const fitprob *fp, const double *x, double *p,
	    double *L);
	/* d(a row of the full Jacobian)/d x_v, the row's entry for
	 * parameter i being jrow[i * stride], at the point expand left in
	 * L. */
	double (*chain_row)(const fitprob *fp, const double *jrow,
	    size_t stride, const double *L, int v);
	/* Narrows the GA's box [*lo, *hi] of variable i (the bounds on
	 * entry); NULL keeps the bounds. */
	void (*box)(const fitprob *fp, int i, double *lo, double *hi);
	/* The map's penalty at p: fp->ncap residuals into r (when not
	 * NULL), their rows over the variables into jac (when not NULL);
	 * returns their sum of squares.  NULL when the map has none. */
	double (*penalty)(const fitprob *fp, const double *p,
	    const double *L, double *r, double *jac);
	/* Name of variable i into buf; returns buf. */
	char *(*var_name)(const fitprob *fp, int i, char *buf, size_t size);
	/* Brings p back within the bounds the penalty lets a fit pass;
	 * returns 1 when it changed p.  NULL when nothing needs it. */
	int (*clamp)(const fitprob *fp, double *p);
	/* Releases fp->state; NULL when the map keeps none. */
	void (*free)(fitprob *fp);
	/* The stability margin zeta when the caller asks for none: 0, or
	 * FITPROB_STABLE_ZETA under FIT_STABLE. */
	double margin;
};

extern const struct fit_map fitmap_free, fitmap_sym, fitmap_psd,
    fitmap_stable;

/* Appends variable v with bounds lo, hi to fp; returns its index. */
int fitmap_add_var(fitprob *fp, fitvar v, double lo, double hi,
    int logscale);

/* The variables that represent fp->p0 (fitprob_start): each map's
 * start, clipped to the bounds. */
void fitmap_start(const fitprob *fp, double *x);

/* Whether parameter kind kind is an entry of K or C. */
int fitmap_is_matrix(int kind);

/* The FITVAR_PARAM variables, shared by every map (fitmap_free.c): the
 * start p0[v.p] (also a pair's), p = p0 with each FITVAR_PARAM variable
 * set, d/dx of a row through one parameter, and the parameter's name. */
double fitmap_param_start(const fitprob *fp, int i);
void fitmap_param_expand(const fitprob *fp, const double *x, double *p);
double fitmap_param_chain(const fitprob *fp, const double *jrow,
    size_t stride, const double *L, int v);
char *fitmap_param_name(const fitprob *fp, int i, char *buf, size_t size);

/* FIT_FREE's methods, which FIT_STABLE shares. */
void fitmap_free_expand(const fitprob *fp, const double *x, double *p,
    double *L);
int fitmap_free_alloc(fitprob *fp);
#define FITMAP_FREE_METHODS \
	.alloc = fitmap_free_alloc, \
	.start = fitmap_param_start, \
	.expand = fitmap_free_expand, \
	.chain_row = fitmap_param_chain, \
	.var_name = fitmap_param_name

/* The stability penalty of fitprob.h at p (fitmap_stable.c): its fp->nstab
 * residuals into r, and, when jac is not NULL, their rows over the
 * variables through the map.  Returns the sum of squares, or HUGE_VAL
 * when the eigenvalues cannot be computed. */
double fitmap_stability_penalty(const fitprob *fp, const double *p,
    const double *L, double *r, double *jac);

#endif
