/* rules.c - the rules for a parameter's value (see rules.h). */
#include <stdio.h>

#include "params.h"
#include "rules.h"
#include "ties.h"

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
 * way in uses (params_check); a tied entry is refused, and the entries
 * that follow i must be able to hold what v gives them. */
static int
check_one(const model *m, int i, double v, bd_error *err)
{
	char name[64], e[160];
	int t, rc;

	if ((t = ties_find(m, i)) >= 0)
		return bd_fail(err, BD_ERR_RANGE, "%s is tied (= %s): untie it "
		    "first", model_param_name(m, i, name, sizeof name),
		    ties_expr(m, t, e, sizeof e));
	if ((rc = params_check(m, i, v, m->par[i].lo, m->par[i].hi, err)) !=
	    BD_OK)
		return rc;
	if ((rc = ties_check_set(m, i, v, err)) != BD_OK)
		return bd_prefix(err, rc, "%s: an entry tied to it cannot "
		    "follow: ", model_param_name(m, i, name, sizeof name));
	return BD_OK;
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
	ties_refresh(m);
	return BD_OK;
}
