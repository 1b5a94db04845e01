/* ties.c - parameters that follow others (ties.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "selector.h"
#include "ties.h"
#include "util.h"

int
ties_find(const model *m, int i)
{
	int t;

	for (t = 0; t < m->ntie; t++)
		if (m->tie[t].target == i)
			return t;
	return -1;
}

/* Whether parameter i is the source or factor of a tie. */
static int
feeds_a_tie(const model *m, int i)
{
	int t;

	for (t = 0; t < m->ntie; t++)
		if (m->tie[t].source == i || m->tie[t].factor == i)
			return 1;
	return 0;
}

static double
tie_value(const model_tie *t, const double *p)
{
	return t->c * (t->factor >= 0 ? p[t->factor] : 1.0) * p[t->source];
}

/* The reasons a tie target = c [factor] source cannot be, in m as it
 * stands (the target's own tie, if any, aside). */
static int
tie_refused(const model *m, int target, int source, int factor, double c,
    bd_error *err)
{
	char a[64], b[64];

	model_param_name(m, target, a, sizeof a);
	model_param_name(m, source, b, sizeof b);
	if (!isfinite(c))
		return bd_fail(err, BD_ERR_INVAL, "tie %s: the number must be "
		    "finite", a);
	if (target == source)
		return bd_fail(err, BD_ERR_INVAL, "tie %s: an entry cannot "
		    "follow itself", a);
	if (model_param_absent(m, target) || model_param_absent(m, source))
		return bd_fail(err, BD_ERR_INVAL, "tie %s = %s: the connection "
		    "does not have that entry", a, b);
	if (m->par[target].kind == PAR_FACTOR)
		return bd_fail(err, BD_ERR_INVAL, "tie %s: a factor cannot be "
		    "tied", a);
	if (factor >= 0 && m->par[factor].kind != PAR_FACTOR)
		return bd_fail(err, BD_ERR_INVAL, "tie %s: only a factor can "
		    "multiply the source", a);
	if (ties_find(m, source) >= 0 || (factor >= 0 &&
	    ties_find(m, factor) >= 0))
		return bd_fail(err, BD_ERR_INVAL, "tie %s = %s: %s is tied "
		    "itself (ties do not chain: tie %s to what %s follows)",
		    a, b, b, a, b);
	if (feeds_a_tie(m, target))
		return bd_fail(err, BD_ERR_INVAL, "tie %s: other entries "
		    "follow %s (ties do not chain: untie them first)", a, a);
	return BD_OK;
}

int
ties_check(const model *m, int t, bd_error *err)
{
	const model_tie *tie = &m->tie[t];
	const model_param *q = &m->par[tie->target];
	double p[MODEL_MAX_PARAM];

	model_get_values(m, p);
	return params_check(m, tie->target, tie_value(tie, p), q->lo, q->hi,
	    err);
}

int
ties_check_set(const model *m, int i, double v, bd_error *err)
{
	double p[MODEL_MAX_PARAM];
	int t, rc;

	model_get_values(m, p);
	p[i] = v;
	for (t = 0; t < m->ntie; t++) {
		const model_tie *tie = &m->tie[t];
		const model_param *q = &m->par[tie->target];

		if ((tie->source == i || tie->factor == i) &&
		    (rc = params_check(m, tie->target, tie_value(tie, p), q->lo,
		    q->hi, err)) != BD_OK)
			return rc;
	}
	return BD_OK;
}

int
ties_add(model *m, int target, int source, int factor, double c,
    bd_error *err)
{
	model_tie *tie;
	int t, rc;

	if ((rc = tie_refused(m, target, source, factor, c, err)) != BD_OK)
		return rc;
	if ((t = ties_find(m, target)) < 0) {
		if (m->ntie >= MODEL_MAX_TIE)
			return bd_fail(err, BD_ERR_INVAL, "too many ties (%d)",
			    MODEL_MAX_TIE);
		t = m->ntie++;
	}
	tie = &m->tie[t];
	tie->target = target;
	tie->source = source;
	tie->factor = factor;
	tie->c = c;
	m->par[target].frozen = 1;
	ties_refresh(m);
	return BD_OK;
}

void
ties_remove(model *m, int t)
{
	if (t < 0 || t >= m->ntie)
		return;
	memmove(&m->tie[t], &m->tie[t + 1], sizeof m->tie[0] *
	    (size_t)(m->ntie - t - 1));
	m->ntie--;
}

void
ties_apply(const model *m, double *p)
{
	int t;

	for (t = 0; t < m->ntie; t++)
		p[m->tie[t].target] = tie_value(&m->tie[t], p);
}

void
ties_refresh(model *m)
{
	double p[MODEL_MAX_PARAM];
	int t;

	model_get_values(m, p);
	for (t = 0; t < m->ntie; t++) {
		m->par[m->tie[t].target].value = tie_value(&m->tie[t], p);
		m->par[m->tie[t].target].frozen = 1;
	}
}

void
ties_fold(const model *m, const double *p, double *row, size_t stride)
{
	int t;

	for (t = 0; t < m->ntie; t++) {
		const model_tie *tie = &m->tie[t];
		double d = row[(size_t)tie->target * stride];
		double f = tie->factor >= 0 ? p[tie->factor] : 1.0;

		row[(size_t)tie->source * stride] += tie->c * f * d;
		if (tie->factor >= 0)
			row[(size_t)tie->factor * stride] += tie->c *
			    p[tie->source] * d;
		row[(size_t)tie->target * stride] = 0.0;
	}
}

char *
ties_expr(const model *m, int t, char *buf, size_t size)
{
	const model_tie *tie = &m->tie[t];
	char c[40], n[32], f[64], s[64];

	model_param_name(m, tie->source, s, sizeof s);
	if (tie->factor >= 0) {
		model_param_name(m, tie->factor, f, sizeof f);
		strcat(f, "*");
	} else
		f[0] = '\0';
	if (tie->c == 1.0)
		c[0] = '\0';
	else if (tie->c == -1.0)
		snprintf(c, sizeof c, "-");
	else
		snprintf(c, sizeof c, "%s*", util_format_exact(n, sizeof n,
		    tie->c));
	snprintf(buf, size, "%s%s%s", c, f, s);
	return buf;
}

/* The right-hand side's parts, split at '*' (words joined first). */
#define RHS_MAX 3

typedef struct rhs {
	double c;
	int factor;		/* parameter index, -1 none, -2 to make */
	char fname[MODEL_NAME_MAX];
	char source[128];	/* the source's selector word */
} rhs;

/* Parses "PART*PART..." into r. */
static int
parse_rhs(const model *m, const char *text, rhs *r, bd_error *err)
{
	char buf[256], *part[RHS_MAX + 1], *s;
	int n = 0, i, have_c = 0;

	if (strlen(text) >= sizeof buf)
		return bd_fail(err, BD_ERR_PARSE, "tie: '%s' is too long",
		    text);
	strcpy(buf, text);
	r->c = 1.0;
	r->factor = -1;
	r->source[0] = '\0';
	s = buf;
	if (*s == '-') {
		r->c = -1.0;
		s++;
	}
	for (part[n++] = s; (s = strchr(s, '*')) != NULL && n <= RHS_MAX;
	    part[n++] = ++s)
		*s = '\0';
	if (n > RHS_MAX)
		return bd_fail(err, BD_ERR_PARSE, "tie: '%s': at most NUMBER*"
		    "FACTOR*SOURCE", text);
	for (i = 0; i < n; i++) {
		double v;
		int f;

		if (part[i][0] == '\0')
			return bd_fail(err, BD_ERR_PARSE, "tie: '%s': a '*' "
			    "with nothing beside it", text);
		if (util_parse_double(part[i], &v) == BD_OK) {
			if (have_c++)
				return bd_fail(err, BD_ERR_PARSE, "tie: '%s': "
				    "one number at most", text);
			r->c *= v;
			continue;
		}
		f = model_param_find(m, part[i]);
		if (i < n - 1 && ((f >= 0 && m->par[f].kind == PAR_FACTOR) ||
		    (f < 0 && model_factor_name_ok(part[i])))) {
			if (r->factor != -1)
				return bd_fail(err, BD_ERR_PARSE, "tie: '%s': "
				    "one factor at most", text);
			r->factor = f >= 0 ? f : -2;
			snprintf(r->fname, sizeof r->fname, "%s", part[i]);
			continue;
		}
		if (r->source[0] != '\0')
			return bd_fail(err, BD_ERR_PARSE, "tie: '%s': one "
			    "source at most (the right-hand side is SOURCE, "
			    "NUMBER*SOURCE or FACTOR*SOURCE)", text);
		snprintf(r->source, sizeof r->source, "%s", part[i]);
	}
	if (r->source[0] == '\0')
		return bd_fail(err, BD_ERR_PARSE, "tie: '%s' names no source "
		    "entry", text);
	return BD_OK;
}

/* The k-th selected index of mask, or -1. */
static int
kth(const unsigned char *mask, int np, int k)
{
	int i;

	for (i = 0; i < np; i++)
		if (mask[i] && k-- == 0)
			return i;
	return -1;
}

int
ties_parse(model *m, int nw, char **words, bd_error *err)
{
	unsigned char tmask[MODEL_MAX_PARAM], smask[MODEL_MAX_PARAM];
	char text[256] = "", *src[1];
	model *work;
	rhs r;
	int eq, i, nt, ns, rc, made = 0;

	for (eq = 0; eq < nw && strcmp(words[eq], "=") != 0; eq++)
		;
	if (eq == 0 || eq >= nw - 1)
		return bd_fail(err, BD_ERR_PARSE, "usage: tie TARGET... = "
		    "[NUMBER*][FACTOR*]SOURCE");
	for (i = eq + 1; i < nw; i++)
		if (strlen(text) + strlen(words[i]) + 1 < sizeof text)
			strcat(text, words[i]);
	if ((rc = parse_rhs(m, text, &r, err)) != BD_OK)
		return rc;
	if ((nt = selector_match(m, eq, words, tmask, err)) < 0)
		return nt;
	src[0] = r.source;
	if ((ns = selector_match(m, 1, src, smask, err)) < 0)
		return ns;
	if (ns != 1 && ns != nt)
		return bd_fail(err, BD_ERR_INVAL, "tie: %d targets and %d "
		    "sources (give one source, or as many as targets)", nt,
		    ns);
	/* every tie on a copy first, so that a refusal changes nothing */
	if ((work = malloc(sizeof *work)) == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	*work = *m;
	if (r.factor == -2) {
		double sum = 0.0;
		int n = 0, k;

		for (k = 0; k < nt; k++) {
			int a = kth(tmask, m->np, k), b = kth(smask, m->np,
			    ns == 1 ? 0 : k);
			double den = r.c * m->par[b].value;

			if (den != 0.0 && isfinite(m->par[a].value / den)) {
				sum += m->par[a].value / den;
				n++;
			}
		}
		rc = model_add_factor(work, r.fname, n > 0 ? sum / n : 1.0,
		    err);
		r.factor = rc >= 0 ? rc : -1;
	} else
		rc = BD_OK;
	for (i = 0; rc >= 0 && i < nt; i++) {
		int a = kth(tmask, m->np, i), b = kth(smask, m->np,
		    ns == 1 ? 0 : i);

		rc = ties_add(work, a, b, r.factor, r.c, err);
		if (rc == BD_OK && (rc = ties_check(work, ties_find(work, a),
		    err)) == BD_OK)
			made++;
	}
	if (rc >= 0)
		*m = *work;
	free(work);
	return rc < 0 ? rc : made;
}
