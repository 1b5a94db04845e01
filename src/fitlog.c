/* fitlog.c - the log of the fits of a session (fitlog.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fitlog.h"
#include "objective.h"
#include "poles.h"
#include "residual.h"
#include "response.h"

struct fitlog {
	fitlog_entry *e;
	int n, cap;
};

fitlog *
fitlog_alloc(void)
{
	return calloc(1, sizeof(fitlog));
}

void
fitlog_free(fitlog *log)
{
	int k;

	if (log == NULL)
		return;
	for (k = 0; k < log->n; k++) {
		free(log->e[k].m);
		free(log->e[k].per);
	}
	free(log->e);
	free(log);
}

int
fitlog_count(const fitlog *log)
{
	return log->n;
}

const fitlog_entry *
fitlog_at(const fitlog *log, int k)
{
	return k >= 0 && k < log->n ? &log->e[k] : NULL;
}

const fitlog_entry *
fitlog_find(const fitlog *log, int num)
{
	int k;

	for (k = 0; k < log->n; k++)
		if (log->e[k].num == num)
			return &log->e[k];
	return NULL;
}

/* The class of m, or -1 when its poles cannot be computed. */
static int
class_of(const model *m)
{
	poles_report *pr = malloc(sizeof *pr);
	poles_summary ps;
	int cls = -1;

	if (pr != NULL && poles_compute(m, NULL, pr, NULL) == BD_OK &&
	    pr->n > 0) {
		poles_summarise(pr, &ps);
		cls = ps.cls;
	}
	free(pr);
	return cls;
}

/* Appends e, with a copy of m when m is not NULL (and its class) and
 * of e's per values, under the next number.  On error the log is as it
 * was. */
static int
append(fitlog *log, fitlog_entry *e, const model *m, bd_error *err)
{
	if (log->n == log->cap) {
		int cap = log->cap ? 2 * log->cap : 16;
		fitlog_entry *ne = realloc(log->e, (size_t)cap * sizeof *ne);

		if (ne == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "fits: out of memory");
		log->e = ne;
		log->cap = cap;
	}
	e->m = NULL;
	if (e->nper > 0) {
		joint_entry *per = malloc(sizeof *per * (size_t)e->nper);

		if (per == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "fits: out of memory");
		memcpy(per, e->per, sizeof *per * (size_t)e->nper);
		e->per = per;
	} else
		e->per = NULL;
	if (m != NULL) {
		if ((e->m = malloc(sizeof *e->m)) == NULL) {
			free(e->per);
			return bd_fail(err, BD_ERR_NOMEM, "fits: out of memory");
		}
		memcpy(e->m, m, sizeof *m);
		e->cls = class_of(m);
	}
	if (e->num <= 0)
		e->num = log->n ? log->e[log->n - 1].num + 1 : 1;
	log->e[log->n++] = *e;
	return BD_OK;
}

/* The J lines of r into e. */
static void
put_J(fitlog_entry *e, const objective_result *r)
{
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++) {
		e->have[ch] = r->have[ch];
		e->J[ch] = r->have[ch] ? r->J[ch] : 0.0;
	}
	e->J_total = r->total;
}

/* An entry of kind for the model named name, with nothing known yet. */
static void
entry_init(fitlog_entry *e, const char *kind, const char *name)
{
	memset(e, 0, sizeof *e);
	snprintf(e->kind, sizeof e->kind, "%s", kind);
	snprintf(e->model, sizeof e->model, "%s", name);
	e->chi2 = NAN;
	e->constraint = -1;
	e->seed = -1;
	e->converged = -1;
	e->cls = -1;
}

/* What a fit of kind e->kind ran into e: its value chi2, o's constraint
 * and seed (not a refine's), its starts, whether its refine (not a
 * ga's) ended "converged" by message, and its time. */
static void
put_run(fitlog_entry *e, const fit_options *o, double chi2, int nstarts,
    const char *message, double time_s)
{
	e->chi2 = chi2;
	e->constraint = o->constraint;
	e->margin = o->margin;
	e->resolved = o->resolved;
	if (strcmp(e->kind, "refine") != 0)
		e->seed = (long long)o->ga.seed;
	e->starts = nstarts;
	if (strcmp(e->kind, "ga") != 0)
		e->converged = strncmp(message, "converged", 9) == 0;
	e->time_s = time_s;
}

int
fitlog_add_fit(fitlog *log, const char *kind, const model *m,
    const fit_options *o, const fit_result *res, int nstarts,
    bd_error *err)
{
	fitlog_entry e;

	entry_init(&e, kind, m->name);
	put_J(&e, &res->r);
	put_run(&e, o, res->final_value, nstarts, res->message, res->time_s);
	return append(log, &e, m, err);
}

/* Set s of j into e->sets[s] and its J into e's sums; its per-set
 * values onto e->per (room for them there). */
static int
put_set(fitlog_entry *e, const joint *j, int s, const char *name,
    const unsigned char *per, bd_error *err)
{
	const joint_set *js = &j->set[s];
	objective_result r;
	residual_ic ic;
	response_ws *ws = response_alloc(js->m, js->t->n);
	int rc, ch, p;

	if (ws == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "fits: out of memory");
	rc = objective_eval(js->m, NULL, js->t, NULL, &r, ws);
	response_free(ws);
	if (rc != BD_OK)
		return bd_fail(err, rc, "fits: set %s: the response cannot be "
		    "solved (%s)", name, bd_strerror(rc));
	if ((rc = residual_criteria(js->m, js->t, js->fp.constraint,
	    js->fp.objective, 0, &ic, err)) != BD_OK)
		return rc;
	snprintf(e->sets[s].name, sizeof e->sets[s].name, "%s", name);
	e->sets[s].J = r.total;
	e->sets[s].chi2 = ic.chi2;
	for (ch = 0; ch < CH_COUNT; ch++)
		if (r.have[ch]) {
			e->have[ch] = 1;
			e->J[ch] += r.J[ch];
		}
	e->J_total += r.total;
	for (p = 0; p < js->m->np; p++)
		if (per[p]) {
			joint_entry *v = &e->per[e->nper++];

			snprintf(v->set, sizeof v->set, "%s", name);
			model_param_name(js->m, p, v->par, sizeof v->par);
			v->v = js->m->par[p].value;
		}
	return BD_OK;
}

int
fitlog_add_joint(fitlog *log, const char *kind, const model *m,
    const fit_options *o, const joint *j, const char *const *names,
    const unsigned char *per, const joint_result *res, int nstarts,
    bd_error *err)
{
	fitlog_entry e;
	joint_entry *buf = NULL;
	int s, p, nper = 0, rc = BD_OK;

	entry_init(&e, kind, m->name);
	for (p = 0; p < m->np; p++)
		nper += per[p] != 0;
	if (nper > 0 && (buf = malloc(sizeof *buf * (size_t)nper *
	    (size_t)j->nsets)) == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "fits: out of memory");
	e.per = buf;	/* append copies it */
	e.nsets = j->nsets;
	for (s = 0; s < j->nsets && rc == BD_OK; s++)
		rc = put_set(&e, j, s, names[s], per, err);
	put_run(&e, o, res->final_value, nstarts, res->message, res->time_s);
	if (rc == BD_OK)
		rc = append(log, &e, m, err);
	free(buf);
	return rc;
}

int
fitlog_add_model(fitlog *log, const char *kind, const char *name,
    const model *m, const table *t, const double *jstar, bd_error *err)
{
	fitlog_entry e;
	objective_result r;
	response_ws *ws;
	int rc;

	if (t == NULL)
		return bd_fail(err, BD_ERR_NODATA, "no data loaded (use 'load "
		    "data FILE')");
	if ((ws = response_alloc(m, t->n)) == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "fits: out of memory");
	rc = objective_eval(m, NULL, t, jstar, &r, ws);
	response_free(ws);
	if (rc != BD_OK)
		return bd_fail(err, rc, "fits: %s: the response cannot be "
		    "solved (%s)", name, bd_strerror(rc));
	entry_init(&e, kind, name);
	put_J(&e, &r);
	return append(log, &e, m, err);
}

int
fitlog_add_entry(fitlog *log, const fitlog_entry *e, const model *m,
    bd_error *err)
{
	fitlog_entry c = *e;
	int cls = e->cls, rc;

	if (log->n > 0 && c.num <= log->e[log->n - 1].num)
		c.num = 0;	/* taken: the next number */
	rc = append(log, &c, m, err);
	if (rc == BD_OK)
		log->e[log->n - 1].cls = cls;	/* as it was logged */
	return rc;
}

void
fitlog_write_script(const fitlog *log, FILE *fp)
{
	int k, ch, i;

	for (k = 0; k < log->n; k++) {
		const fitlog_entry *e = &log->e[k];

		fprintf(fp, "fits record num=%d kind=%s model=%s J=", e->num,
		    e->kind, e->model);
		/* one field a channel, in enum channel's order, empty where
		 * the data had none */
		for (ch = 0; ch < CH_COUNT; ch++) {
			if (ch)
				fputc(',', fp);
			if (e->have[ch])
				fprintf(fp, "%.17g", e->J[ch]);
		}
		fprintf(fp, " total=%.17g chi2=%.17g constraint=%d margin=%.17g "
		    "resolved=%d seed=%lld starts=%d converged=%d time=%.17g "
		    "class=%d", e->J_total, e->chi2, e->constraint, e->margin,
		    e->resolved, e->seed, e->starts, e->converged, e->time_s,
		    e->cls);
		for (i = 0; i < e->nsets; i++)
			fprintf(fp, "%s%s:%.17g:%.17g", i ? "," : " sets=",
			    e->sets[i].name, e->sets[i].J, e->sets[i].chi2);
		for (i = 0; i < e->nper; i++)
			fprintf(fp, "%s%s@%s:%.17g", i ? ";" : " per=",
			    e->per[i].par, e->per[i].set, e->per[i].v);
		fputs(e->m != NULL ? " params=" : "", fp);
		for (i = 0; e->m != NULL && i < e->m->np; i++) {
			const model_param *p = &e->m->par[i];

			fprintf(fp, "%s%.17g/%.17g/%.17g/%d", i ? "," : "",
			    p->value, p->lo, p->hi, p->frozen);
		}
		fputc('\n', fp);
	}
}
