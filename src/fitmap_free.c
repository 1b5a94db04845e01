/* fitmap_free.c - FIT_FREE: one variable per free parameter.  Its
 * FITVAR_PARAM variables, and the bookkeeping of the variables, are the
 * base every other map (fitmap.h) builds on. */
#include <string.h>

#include "fitmap.h"

int
fitmap_is_matrix(int kind)
{
	return kind == PAR_K || kind == PAR_C;
}

int
fitmap_add_var(fitprob *fp, fitvar v, double lo, double hi, int logscale)
{
	fp->var[fp->n] = v;
	fp->lo[fp->n] = lo;
	fp->hi[fp->n] = hi;
	fp->logscale[fp->n] = logscale;
	return fp->n++;
}

void
fitmap_start(const fitprob *fp, double *x)
{
	int i;

	for (i = 0; i < fp->n; i++) {
		x[i] = fp->map->start(fp, i);
		if (x[i] < fp->lo[i])
			x[i] = fp->lo[i];
		if (x[i] > fp->hi[i])
			x[i] = fp->hi[i];
	}
}

double
fitmap_param_start(const fitprob *fp, int i)
{
	return fp->p0[fp->var[i].p];
}

void
fitmap_param_expand(const fitprob *fp, const double *x, double *p)
{
	int i;

	memcpy(p, fp->p0, sizeof *p * (size_t)fp->m->np);
	for (i = 0; i < fp->n; i++)
		if (fp->var[i].kind == FITVAR_PARAM)
			p[fp->var[i].p] = x[i];
}

double
fitmap_param_chain(const fitprob *fp, const double *jrow, size_t stride,
    const double *L, int v)
{
	(void)L;
	return jrow[fp->var[v].p * stride];
}

char *
fitmap_param_name(const fitprob *fp, int i, char *buf, size_t size)
{
	model_param_name(fp->m, fp->var[i].p, buf, size);
	return buf;
}

int
fitmap_free_alloc(fitprob *fp)
{
	const model *m = fp->m;
	int i;

	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];
		fitvar v = { FITVAR_PARAM, i, -1, -1, 0, 0 };

		if (!p->frozen)
			fitmap_add_var(fp, v, p->lo, p->hi,
			    fitmap_is_matrix(p->kind));
	}
	return BD_OK;
}

void
fitmap_free_expand(const fitprob *fp, const double *x, double *p,
    double *L)
{
	(void)L;
	fitmap_param_expand(fp, x, p);
}

const struct fit_map fitmap_free = {
	FITMAP_FREE_METHODS,
	.margin = 0.0,
};
