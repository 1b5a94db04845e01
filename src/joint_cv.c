/* joint_cv.c - cross-validation of a joint fit on held-out frequencies
 * (joint_cv in joint.h), with diagnose's interleaved folds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "joint.h"
#include "residual.h"

/* The models and tables of one fold's refit. */
typedef struct fold {
	model *m[JOINT_MAX_SETS];
	table *t[JOINT_MAX_SETS];
	int *fold_of[JOINT_MAX_SETS];	/* each set's row: its fold */
} fold;

static void
fold_free(fold *f, int nsets)
{
	int s;

	for (s = 0; s < nsets; s++) {
		free(f->m[s]);
		table_free(f->t[s]);
		free(f->fold_of[s]);
	}
}

/* Each set's folds into f, copies of the models, and copies of the
 * tables to be masked.  Returns BD_OK, BD_ERR_NOMEM or BD_ERR_INVAL (a
 * set with fewer than 2 nfolds frequencies). */
static int
fold_init(fold *f, model *const *m, const table *const *t, int nsets,
    int nfolds, bd_error *err)
{
	int s;

	memset(f, 0, sizeof *f);
	for (s = 0; s < nsets; s++) {
		if (t[s]->n < 2 * nfolds)
			return bd_fail(err, BD_ERR_INVAL, "cross-validation: set "
			    "%d has %d frequencies, %d folds need %d", s + 1,
			    t[s]->n, nfolds, 2 * nfolds);
		f->m[s] = malloc(sizeof *f->m[s]);
		f->t[s] = table_copy(t[s]);
		f->fold_of[s] = malloc(sizeof *f->fold_of[s] * (size_t)t[s]->n);
		if (f->m[s] == NULL || f->t[s] == NULL || f->fold_of[s] == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		residual_cv_interleaved(t[s]->n, nfolds, f->fold_of[s]);
	}
	return BD_OK;
}

/* f's tables as t, but with fold b's rows unmeasured, and its models
 * as m. */
static void
fold_mask(fold *f, model *const *m, const table *const *t, int nsets, int b)
{
	int s, ch, k;

	for (s = 0; s < nsets; s++) {
		table *u = f->t[s];

		memcpy(f->m[s], m[s], sizeof *f->m[s]);
		for (ch = 0; ch < CH_COUNT; ch++)
			for (k = 0; k < u->n; k++) {
				int out = f->fold_of[s][k] == b;

				if (u->val[ch] != NULL)
					u->val[ch][k] = out ? NAN : t[s]->val[ch][k];
				if (u->ph[ch] != NULL)
					u->ph[ch][k] = out ? NAN : t[s]->ph[ch][k];
			}
	}
}

/* The squared error of the joint problem j (at its models' values) on
 * fold b of every set: its data residuals on those rows. */
static int
held_out(joint *j, fold *f, int b, double *e, bd_error *err)
{
	double *x = malloc(sizeof *x * (size_t)j->n);
	double *r = malloc(sizeof *r * (size_t)j->nres);
	int s, i, row = 0, rc = BD_OK;

	*e = 0.0;
	if (x == NULL || r == NULL)
		rc = bd_fail(err, BD_ERR_NOMEM, "out of memory");
	else {
		joint_start(j, x);
		if (joint_residuals(x, r, NULL, j) != 0)
			rc = bd_fail(err, BD_ERR_SINGULAR, "cross-validation: a "
			    "refit's model cannot be evaluated");
	}
	for (s = 0; rc == BD_OK && s < j->nsets; s++) {
		const fitprob *fp = &j->set[s].fp;

		for (i = 0; i < fp->ndata; i++)
			if (fp->res_k[i] >= 0 && f->fold_of[s][fp->res_k[i]] == b)
				*e += r[row + i] * r[row + i];
		row += fp->nres;
	}
	free(x);
	free(r);
	return rc;
}

/* Fold b: the refit without it, then its error on the full tables. */
static int
one_fold(fold *f, model *const *m, const table *const *t, int nsets,
    const unsigned char *per, const fit_options *o, int b,
    volatile sig_atomic_t *stop, double *e, bd_error *err)
{
	joint j;
	joint_result res;
	int rc;

	fold_mask(f, m, t, nsets, b);
	rc = joint_init(&j, f->m, (const table *const *)f->t, nsets, per, o,
	    err);
	if (rc != BD_OK)
		return rc;
	rc = joint_fit(&j, o, 0, 1, stop, &res, err);
	joint_free(&j);
	if (rc != BD_OK)
		return rc;
	if ((rc = joint_init(&j, f->m, t, nsets, per, o, err)) != BD_OK)
		return rc;
	rc = held_out(&j, f, b, e, err);
	joint_free(&j);
	return rc;
}

int
joint_cv(model *const *m, const table *const *t, int nsets,
    const unsigned char *per, const fit_options *o, int nfolds,
    volatile sig_atomic_t *stop, double *cv_err, bd_error *err)
{
	fold f;
	double e;
	int b, rc;

	*cv_err = 0.0;
	if (nsets < 1 || nsets > JOINT_MAX_SETS)
		return bd_fail(err, BD_ERR_INVAL, "cross-validation: %d sets",
		    nsets);
	rc = fold_init(&f, m, t, nsets, nfolds, err);
	for (b = 0; rc == BD_OK && b < nfolds; b++) {
		rc = one_fold(&f, m, t, nsets, per, o, b, stop, &e, err);
		*cv_err += e;
	}
	fold_free(&f, nsets);
	return rc;
}
