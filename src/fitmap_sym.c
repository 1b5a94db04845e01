/* fitmap_sym.c - FIT_SYMMETRIC: K[r,c] and K[c,r] are one variable (and
 * C likewise), carried by the entry with r < c, whose flags govern. */
#include <stdio.h>

#include "fitmap.h"

/* Index of the [x,x] entry of the matrix parameter i belongs to. */
static int
matrix_base(const model *m, int i)
{
	const model_param *p = &m->par[i];
	const model_conn *c = &m->conn[p->owner];

	return p->kind == PAR_K ? c->k : c->c;
}

/* The index of the entry mirroring matrix parameter i. */
static int
mirror(const model *m, int i)
{
	const model_param *p = &m->par[i];

	return matrix_base(m, i) + 3 * p->col + p->row;
}

static int
sym_alloc(fitprob *fp)
{
	const model *m = fp->m;
	int i;

	/* Free pairs start from their mean. */
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		if (fitmap_is_matrix(p->kind) && p->row < p->col &&
		    !p->frozen) {
			int q = mirror(m, i);

			fp->p0[i] = fp->p0[q] = 0.5 * (fp->p0[i] + fp->p0[q]);
		}
	}
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];
		fitvar v = { FITVAR_PARAM, i, -1, -1, 0, 0 };

		if (fitmap_is_matrix(p->kind) && p->row != p->col) {
			if (p->row > p->col || p->frozen)
				continue;
			v.kind = FITVAR_PAIR;
			v.q = mirror(m, i);
		} else if (p->frozen)
			continue;
		fitmap_add_var(fp, v, p->lo, p->hi, fitmap_is_matrix(p->kind));
	}
	return BD_OK;
}

static void
sym_expand(const fitprob *fp, const double *x, double *p, double *L)
{
	int i;

	(void)L;
	fitmap_param_expand(fp, x, p);
	for (i = 0; i < fp->n; i++)
		if (fp->var[i].kind == FITVAR_PAIR)
			p[fp->var[i].p] = p[fp->var[i].q] = x[i];
}

static double
sym_chain(const fitprob *fp, const double *jrow, size_t stride,
    const double *L, int v)
{
	const fitvar *fv = &fp->var[v];

	if (fv->kind != FITVAR_PAIR)
		return fitmap_param_chain(fp, jrow, stride, L, v);
	return jrow[fv->p * stride] + jrow[fv->q * stride];
}

static char *
sym_name(const fitprob *fp, int i, char *buf, size_t size)
{
	const fitvar *v = &fp->var[i];
	char a[64], b[64];

	if (v->kind != FITVAR_PAIR)
		return fitmap_param_name(fp, i, buf, size);
	snprintf(buf, size, "%s=%s", model_param_name(fp->m, v->p, a,
	    sizeof a), model_param_name(fp->m, v->q, b, sizeof b));
	return buf;
}

const struct fit_map fitmap_sym = {
	.alloc = sym_alloc,
	.start = fitmap_param_start,	/* a pair carries its value in p */
	.expand = sym_expand,
	.chain_row = sym_chain,
	.var_name = sym_name,
	.margin = 0.0,
};
