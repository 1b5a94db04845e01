/* diag_flex.c - a base with more free entries than the data determine
 * (diagnose.h, diag_base_flex): how many, and the diagonal base that
 * diagnose also tries. */
#include <string.h>

#include "diag_int.h"

/* Whether parameter p is an off-diagonal K or C entry. */
static int
offdiag(const model_param *p)
{
	return (p->kind == PAR_K || p->kind == PAR_C) && p->row != p->col;
}

int
diag_base_flex(const model *m, const table *t, int constraint,
    diag_flex *fx, bd_error *err)
{
	fit_uncertainty u;
	int i, rc, nonzero = 0;

	memset(fx, 0, sizeof *fx);
	fx->nnull = -1;
	for (i = 0; i < m->np; i++)
		if (!m->par[i].frozen) {
			fx->nfree++;
			fx->noffdiag += offdiag(&m->par[i]);
			nonzero += offdiag(&m->par[i]) &&
			    m->par[i].value != 0.0;
		}
	/* entries still at 0 do not change the moduli to first order, so
	 * the Jacobian cannot tell them from undetermined ones: only a
	 * base whose fit has moved some is judged */
	if (nonzero == 0)
		return BD_OK;
	rc = fit_uncertainty_compute(m, t, constraint, FIT_OBJ_AUTO, &u, err);
	if (rc != BD_OK)
		return rc;
	fx->nvar = u.n;
	fx->nnull = u.n - u.rank;
	fit_uncertainty_free(&u);
	fx->flexible = fx->nnull > 0;
	return BD_OK;
}

void
diag_diagonal_base(const model *m, model *out)
{
	int i;

	memcpy(out, m, sizeof *out);
	for (i = 0; i < out->np; i++)
		if (offdiag(&out->par[i])) {
			out->par[i].value = 0.0;
			out->par[i].frozen = 1;
		}
}
