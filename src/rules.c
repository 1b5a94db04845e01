/* rules.c - the rules for a parameter's value (see rules.h). */
#include <stdio.h>

#include "params.h"
#include "rules.h"

int
rules_mirror(const model *m, int i, int symmetric)
{
	const model_param *p;
	int base, j;

	if (!symmetric || i < 0 || i >= m->np)
		return -1;
	p = &m->par[i];
	if ((p->kind != PAR_K && p->kind != PAR_C) || p->row == p->col)
		return -1;
	base = i - (3 * p->row + p->col);
	j = base + 3 * p->col + p->row;
	return j >= 0 && j < m->np && m->par[j].kind == p->kind &&
	    m->par[j].owner == p->owner ? j : -1;
}

/* Checks v for parameter i alone: the one check of values that every
 * way in uses (params_check). */
static int
check_one(const model *m, int i, double v, bd_error *err)
{
	return params_check(m, i, v, m->par[i].lo, m->par[i].hi, err);
}

int
rules_check(const model *m, int i, double v, int symmetric, bd_error *err)
{
	int j = rules_mirror(m, i, symmetric), rc;

	if ((rc = check_one(m, i, v, err)) != BD_OK)
		return rc;
	if (j >= 0 && (rc = check_one(m, j, v, err)) != BD_OK) {
		char name[64], why[BD_ERROR_MAX];

		model_param_name(m, i, name, sizeof name);
		snprintf(why, sizeof why, "%s", err->msg);
		return bd_fail(err, rc, "%s (its mirror %s under the symmetric "
		    "constraint)", why, name);
	}
	return BD_OK;
}

int
rules_set(model *m, int i, double v, int symmetric, bd_error *err)
{
	int j = rules_mirror(m, i, symmetric), rc;

	if ((rc = rules_check(m, i, v, symmetric, err)) != BD_OK)
		return rc;
	m->par[i].value = v;
	if (j >= 0)
		m->par[j].value = v;
	return BD_OK;
}
