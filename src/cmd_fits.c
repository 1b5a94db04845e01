/* cmd_fits.c - the log of fits at the command line: fits lists it, adds
 * to it and reads it back from a session file; diff compares two models
 * or two logged fits (fitlog.h holds the log). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "fitlog.h"
#include "objective.h"
#include "poles.h"
#include "response.h"
#include "ties.h"

/* The constraint of e in constrain's words ("none resolved"), or "-". */
static const char *
constraint_text(char *buf, size_t n, int constraint, double margin,
    int resolved)
{
	char mg[32] = "";

	if (constraint < 0) {
		snprintf(buf, n, "-");
		return buf;
	}
	if (margin > 0.0)
		snprintf(mg, sizeof mg, " margin=%g", margin);
	snprintf(buf, n, "%s%s%s", cmd_constraint_names[constraint], mg,
	    resolved ? " resolved" : "");
	return buf;
}

/* The class of a model in a word: passive, stable (not passive) or
 * unstable; "-" unknown. */
static const char *
class_text(int cls)
{
	static const char *const word[] = { "passive", "stable", "unstable" };

	return cls < 0 ? "-" : word[cls];
}

/* What a fit ran, in a word: "fit N" (its starts), ga, refine, eval or
 * diagnose. */
static const char *
run_text(char *buf, size_t n, const fitlog_entry *e)
{
	if (strcmp(e->kind, "fit") == 0 && e->starts > 0)
		snprintf(buf, n, "fit %d", e->starts);
	else
		snprintf(buf, n, "%s", e->kind);
	return buf;
}

/* The sets of joint fit e, under its row: each set's J and chi2, and the
 * entries fitted per set. */
static void
print_sets(const fitlog_entry *e)
{
	int i;

	printf("      sets");
	for (i = 0; i < e->nsets; i++)
		printf("%s %s J %.4g chi2 %.4g", i ? "," : "", e->sets[i].name,
		    e->sets[i].J, e->sets[i].chi2);
	printf("; per set:");
	for (i = 0; i < e->nper && strcmp(e->per[i].set, e->sets[0].name) == 0;
	    i++)
		printf(" %s", e->per[i].par);
	printf("%s\n", i == 0 ? " none" : "");
}

/* fits: a title, then one line a logged fit, within 80 columns for
 * model names of up to 10 characters (a time below 1000 s). */
static void
print_log(const fitlog *log)
{
	int k, n = fitlog_count(log), w = 5;
	char con[64], seed[24], run[32], time[24], chi2[24], num[16];

	if (n == 0) {
		printf("fits: none yet in this session (each ga, refine and fit "
		    "adds one; 'fits add' the current model)\n");
		return;
	}
	for (k = 0; k < n; k++)
		if ((int)strlen(fitlog_at(log, k)->model) > w)
			w = (int)strlen(fitlog_at(log, k)->model);
	printf("fits: %d in this session (diff fit:N fit:M shows what "
	    "differs):\n", n);
	printf("%-5s %-*s %7s %7s %-13s %4s %-8s %4s %5s %s\n", "fit", w,
	    "model", "J total", "chi2", "constraint", "seed", "run", "conv",
	    "time", "class");
	for (k = 0; k < n; k++) {
		const fitlog_entry *e = fitlog_at(log, k);

		snprintf(num, sizeof num, "fit:%d", e->num);
		snprintf(chi2, sizeof chi2, isnan(e->chi2) ? "-" : "%.4g",
		    e->chi2);
		snprintf(seed, sizeof seed, e->seed < 0 ? "-" : "%lld",
		    e->seed);
		snprintf(time, sizeof time, e->constraint < 0 ? "-" : "%.1fs",
		    e->time_s);
		printf("%-5s %-*s %7.4g %7s %-13s %4s %-8s %4s %5s %s\n", num, w,
		    e->model, e->J_total, chi2, constraint_text(con, sizeof con,
		    e->constraint, e->margin, e->resolved), seed,
		    run_text(run, sizeof run, e), e->converged < 0 ? "-" :
		    e->converged ? "yes" : "no", time, class_text(e->cls));
		if (e->nsets > 0)
			print_sets(e);
	}
}

static const char *const record_keys[] = { "num", "kind", "model", "J",
	"total", "chi2", "constraint", "margin", "resolved", "seed", "starts",
	"converged", "time", "class", "params", "sets", "per", NULL };

/* The number v of key into *out, or CMD_FAIL after saying why. */
static int
record_number(session *s, const char *key, const char *v, double *out)
{
	char *end;

	if (v == NULL)
		return cmd_error(s, "fits record: %s= is missing", key);
	*out = strtod(v, &end);
	if (end == v || *end != '\0')
		return cmd_error(s, "fits record: %s=%s: expected a number",
		    key, v);
	return CMD_OK;
}

/* The J= field of fits record: one number a channel, empty where the
 * data had none. */
static int
record_J(session *s, const char *v, fitlog_entry *e)
{
	const char *p = v;
	char *end;
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++) {
		if (*p != ',' && *p != '\0') {
			e->J[ch] = strtod(p, &end);
			if (end == p)
				break;
			e->have[ch] = 1;
			p = end;
		}
		if (ch < CH_COUNT - 1 && *p++ != ',')
			break;
	}
	if (ch < CH_COUNT || *p != '\0')
		return cmd_error(s, "fits record: J=%s: expected %d numbers or "
		    "empty fields, separated by commas", v, CH_COUNT);
	return CMD_OK;
}

/* The params= field of fits record (fitlog.h) over a copy of the
 * session's model named e->model, into *out (malloc'd).  Leaves *out
 * NULL, and says nothing, when there is no such model or it has another
 * number of parameters: the fit is then logged without its model.
 * Returns CMD_FAIL on a malformed field or no memory. */
static int
record_params(session *s, const char *v, const fitlog_entry *e,
    model **out)
{
	const char *p = v;
	char *end;
	model *m;
	double x[4];
	int i = session_find_model(s, e->model), k, n;

	*out = NULL;
	if (i < 0)
		return CMD_OK;
	if ((m = malloc(sizeof *m)) == NULL)
		return cmd_error(s, "out of memory");
	memcpy(m, s->models[i], sizeof *m);
	for (n = 0;; n++) {
		for (k = 0; k < 4; k++) {
			x[k] = strtod(p, &end);
			if (end == p || (*end != (k < 3 ? '/' : ',') &&
			    !(k == 3 && *end == '\0'))) {
				free(m);
				return cmd_error(s, "fits record: params=: entry "
				    "%d: expected value/lo/hi/frozen", n + 1);
			}
			p = *end ? end + 1 : end;
		}
		if (n < m->np) {
			m->par[n].value = x[0];
			m->par[n].lo = x[1];
			m->par[n].hi = x[2];
			m->par[n].frozen = x[3] != 0.0;
		}
		if (*end == '\0')
			break;
	}
	if (n + 1 == m->np)
		*out = m;
	else
		free(m);	/* another model now: logged without it */
	return CMD_OK;
}

/* The sets= field of fits record: NAME:J:chi2 a set, separated by
 * commas, into e. */
static int
record_sets(session *s, const char *v, fitlog_entry *e)
{
	const char *p = v;
	char *end;
	size_t len;

	for (e->nsets = 0; *p != '\0'; e->nsets++) {
		fitlog_set *f = &e->sets[e->nsets];

		len = strcspn(p, ":");
		if (e->nsets == JOINT_MAX_SETS || len == 0 ||
		    len >= sizeof f->name || p[len] != ':')
			break;
		snprintf(f->name, sizeof f->name, "%.*s", (int)len, p);
		f->J = strtod(p + len + 1, &end);
		if (end == p + len + 1 || *end != ':')
			break;
		p = end + 1;
		f->chi2 = strtod(p, &end);
		if (end == p || (*end != ',' && *end != '\0'))
			break;
		p = *end ? end + 1 : end;
	}
	if (*p != '\0' || e->nsets == 0)
		return cmd_error(s, "fits record: sets=%s: expected NAME:J:chi2 "
		    "a set, separated by commas", v);
	return CMD_OK;
}

/* The per= field of fits record: ENTRY@SET:VALUE, separated by
 * semicolons, into e->per (malloc'd, the caller frees it). */
static int
record_per(session *s, const char *v, fitlog_entry *e)
{
	const char *p = v, *at, *colon;
	joint_entry *x;
	char *end;
	int n = 1;

	for (at = v; *at; at++)
		n += *at == ';';
	if ((e->per = calloc((size_t)n, sizeof *e->per)) == NULL)
		return cmd_error(s, "out of memory");
	for (e->nper = 0; e->nper < n; e->nper++) {
		x = &e->per[e->nper];
		colon = strchr(p, ':');
		at = colon != NULL ? memchr(p, '@', (size_t)(colon - p)) : NULL;
		if (at == NULL || at == p || colon == at + 1 ||
		    at - p >= (int)sizeof x->par ||
		    colon - at - 1 >= (int)sizeof x->set)
			break;
		snprintf(x->par, sizeof x->par, "%.*s", (int)(at - p), p);
		snprintf(x->set, sizeof x->set, "%.*s", (int)(colon - at - 1),
		    at + 1);
		x->v = strtod(colon + 1, &end);
		if (end == colon + 1 || (*end != ';' && *end != '\0'))
			break;
		p = end + 1;
	}
	if (e->nper < n)
		return cmd_error(s, "fits record: per=%s: expected ENTRY@SET:"
		    "VALUE, separated by semicolons", v);
	return CMD_OK;
}

/* fits record k=v...: one entry as save session writes it. */
static int
fits_record(session *s, int argc, char **argv)
{
	const char *v[17] = { NULL };
	model *m = NULL;
	double x[11];
	fitlog_entry e;
	bd_error err;
	int i;

	if (cmd_parse_options(s, argc, argv, 2, record_keys, v) != CMD_OK)
		return CMD_FAIL;
	memset(&e, 0, sizeof e);
	if (v[1] == NULL || v[2] == NULL || v[3] == NULL)
		return cmd_error(s, "fits record: kind=, model= and J= are "
		    "needed");
	if (record_J(s, v[3], &e) != CMD_OK)
		return CMD_FAIL;
	for (i = 0; i < 11; i++)
		if (record_number(s, record_keys[i < 1 ? 0 : i + 3],
		    v[i < 1 ? 0 : i + 3], &x[i]) != CMD_OK)
			return CMD_FAIL;
	snprintf(e.kind, sizeof e.kind, "%s", v[1]);
	snprintf(e.model, sizeof e.model, "%s", v[2]);
	e.num = (int)x[0];
	e.J_total = x[1];
	e.chi2 = x[2];
	e.constraint = (int)x[3];
	e.margin = x[4];
	e.resolved = (int)x[5];
	e.seed = (long long)x[6];
	e.starts = (int)x[7];
	e.converged = (int)x[8];
	e.time_s = x[9];
	e.cls = (int)x[10];
	if (e.constraint < -1 || e.constraint > FIT_STABLE || e.cls < -1 ||
	    e.cls > POLES_UNSTABLE)
		return cmd_error(s, "fits record: constraint= or class= out of "
		    "range");
	if ((v[15] != NULL && record_sets(s, v[15], &e) != CMD_OK) ||
	    (v[16] != NULL && record_per(s, v[16], &e) != CMD_OK) ||
	    (v[14] != NULL && record_params(s, v[14], &e, &m) != CMD_OK)) {
		free(e.per);
		return CMD_FAIL;
	}
	i = fitlog_add_entry(s->fits, &e, m, &err);
	free(m);
	free(e.per);
	if (i != BD_OK)
		return cmd_error(s, "%s", err.msg);
	return CMD_OK;
}

static int
cmd_fits(session *s, int argc, char **argv)
{
	const fitlog_entry *e;
	bd_error err;

	if (argc >= 2 && strcmp(argv[1], "record") == 0)
		return fits_record(s, argc, argv);
	if (argc == 2 && strcmp(argv[1], "add") == 0) {
		if (fitlog_add_model(s->fits, "eval", S_MODEL(s)->name,
		    S_MODEL(s), s->data, s->jstar, &err) != BD_OK)
			return cmd_error(s, "%s", err.msg);
		e = fitlog_at(s->fits, fitlog_count(s->fits) - 1);
		printf("fits: logged %s as fit:%d: J total %.4g, %s\n",
		    e->model, e->num, e->J_total, class_text(e->cls));
		return CMD_OK;
	}
	if (argc != 1)
		return cmd_usage(s, cmd_find("fits"));
	print_log(s->fits);
	return CMD_OK;
}

/* diff ---------------------------------------------------------------- */

/* One side of a diff: a model of the session or a logged fit. */
typedef struct side {
	const char *label;
	const model *m;		/* NULL: a fit read from a session file */
	int have[CH_COUNT];
	double J[CH_COUNT], J_total;	/* J_total NAN: no data to say */
	char constraint[64];
	int cls;
	const fitlog_entry *e;	/* the logged fit, or NULL for a model */
} side;

/* Resolves word into d: "fit:N" is logged fit N, anything else a model
 * of the session (its J on the session's data, the session's
 * constraint).  Reports and returns CMD_FAIL when there is none. */
static int
side_of(session *s, const char *word, side *d)
{
	const fitlog_entry *e;
	fitlog_entry ev;
	fitlog *tmp;
	bd_error err;
	char *end;
	int i;

	memset(d, 0, sizeof *d);
	d->label = word;
	if (strncmp(word, "fit:", 4) == 0) {
		long num = strtol(word + 4, &end, 10);

		e = end == word + 4 || *end ? NULL : fitlog_find(s->fits,
		    (int)num);
		if (e == NULL)
			return cmd_error(s, "diff: %s: no such fit in the log "
			    "('fits' lists them as fit:N)", word);
		d->m = e->m;
		d->e = e;
	} else {
		i = session_find_model(s, word);
		if (i < 0)
			return cmd_error(s, "diff: %s: no model or logged fit of "
			    "that name ('models', 'fits')", word);
		d->m = s->models[i];
		/* the J and class a model would be logged with */
		if ((tmp = fitlog_alloc()) == NULL)
			return cmd_error(s, "out of memory");
		memset(&ev, 0, sizeof ev);
		ev.J_total = NAN;
		ev.cls = -1;
		if (s->data != NULL && fitlog_add_model(tmp, "eval", word,
		    d->m, s->data, s->jstar, &err) == BD_OK)
			ev = *fitlog_at(tmp, 0);
		ev.constraint = s->constraint;
		ev.margin = s->margin;
		ev.resolved = s->resolved;
		ev.m = NULL;
		memcpy(d->have, ev.have, sizeof d->have);
		memcpy(d->J, ev.J, sizeof d->J);
		d->J_total = ev.J_total;
		d->cls = ev.cls;
		constraint_text(d->constraint, sizeof d->constraint,
		    ev.constraint, ev.margin, ev.resolved);
		fitlog_free(tmp);
		return CMD_OK;
	}
	memcpy(d->have, e->have, sizeof d->have);
	memcpy(d->J, e->J, sizeof d->J);
	d->J_total = e->J_total;
	d->cls = e->cls;
	constraint_text(d->constraint, sizeof d->constraint, e->constraint,
	    e->margin, e->resolved);
	return CMD_OK;
}

/* The rows of a diff, printed under a header the first time. */
typedef struct rows {
	const side *a, *b;
	int n, w;
} rows;

static void
row(rows *r, const char *what, const char *va, const char *vb)
{
	if (strcmp(va, vb) == 0)
		return;
	if (r->n++ == 0)
		printf("  %-22s %-*s %s\n", "", r->w, r->a->label,
		    r->b->label);
	printf("  %-22s %-*s %s\n", what, r->w, va, vb);
}

/* A number as a row's value, to 10 significant digits: numbers that
 * agree to as many count as equal, so that round-off makes no row. */
static void
row_numbers(rows *r, const char *what, double a, double b)
{
	char va[32], vb[32];

	snprintf(va, sizeof va, "%.10g", a);
	snprintf(vb, sizeof vb, "%.10g", b);
	row(r, what, va, vb);
}

static void
bounds_text(char *buf, size_t n, const model_param *p)
{
	snprintf(buf, n, "[%g, %g]", p->lo, p->hi);
}

/* What entry i of m follows ("= 0.5*K3[x,y]"), or "no tie". */
static void
tie_text(char *buf, size_t n, const model *m, int i)
{
	char e[160];
	int t = ties_find(m, i);

	if (t < 0)
		snprintf(buf, n, "no tie");
	else
		snprintf(buf, n, "= %s", ties_expr(m, t, e, sizeof e));
}

/* The parameter rows: value, frozen, bounds and tie of each entry that
 * differs, and the entries one side lacks. */
static void
diff_params(rows *r, const model *a, const model *b)
{
	char pn[64], what[80], va[168], vb[168];
	int i, j;

	for (i = 0; i < a->np; i++) {
		const model_param *p = &a->par[i], *q;

		model_param_name(a, i, pn, sizeof pn);
		if ((j = model_param_find(b, pn)) < 0) {
			snprintf(va, sizeof va, "%.10g", p->value);
			row(r, pn, va, "(none)");
			continue;
		}
		q = &b->par[j];
		snprintf(what, sizeof what, "%s (%s)", pn, cmd_unit_of(pn));
		row_numbers(r, what, p->value, q->value);
		snprintf(what, sizeof what, "%s frozen", pn);
		row(r, what, p->frozen ? "yes" : "no", q->frozen ? "yes" : "no");
		snprintf(what, sizeof what, "%s bounds", pn);
		bounds_text(va, sizeof va, p);
		bounds_text(vb, sizeof vb, q);
		row(r, what, va, vb);
		snprintf(what, sizeof what, "%s tie", pn);
		tie_text(va, sizeof va, a, i);
		tie_text(vb, sizeof vb, b, j);
		row(r, what, va, vb);
	}
	for (j = 0; j < b->np; j++) {
		model_param_name(b, j, pn, sizeof pn);
		if (model_param_find(a, pn) < 0) {
			snprintf(vb, sizeof vb, "%.10g", b->par[j].value);
			row(r, pn, "(none)", vb);
		}
	}
}

/* The sets of d, comma separated, or "-" for one set. */
static void
sets_text(char *buf, size_t n, const side *d)
{
	size_t len = 0;
	int i;

	snprintf(buf, n, "-");
	for (i = 0; d->e != NULL && i < d->e->nsets && len < n; i++)
		len += snprintf(buf + len, n - len, "%s%s", i ? "," : "",
		    d->e->sets[i].name);
}

/* A per-set value of a joint fit: entry ENTRY@SET of d, or NULL. */
static const joint_entry *
per_of(const side *d, const char *par, const char *set)
{
	int i;

	for (i = 0; d->e != NULL && i < d->e->nper; i++)
		if (strcmp(d->e->per[i].par, par) == 0 &&
		    strcmp(d->e->per[i].set, set) == 0)
			return &d->e->per[i];
	return NULL;
}

/* A row of x's number against y's (NULL: y has none), in the order a
 * then b (flip: x is b's). */
static void
row_side(rows *r, const char *what, double x, const double *y, int flip)
{
	char vx[32];

	if (y != NULL) {
		row_numbers(r, what, flip ? *y : x, flip ? x : *y);
		return;
	}
	snprintf(vx, sizeof vx, "%.10g", x);
	row(r, what, flip ? "(none)" : vx, flip ? vx : "(none)");
}

/* The rows of joint fit x against y (flip: x is b): each set's J and
 * chi2, and the per-set values; what both have is a's row alone. */
static void
diff_sets(rows *r, const side *x, const side *y, int flip)
{
	const fitlog_entry *e = x->e, *o = y->e;
	const joint_entry *w;
	char what[104];
	int i, m;

	for (i = 0; e != NULL && i < e->nsets; i++) {
		const fitlog_set *f = &e->sets[i], *g = NULL;

		for (m = 0; o != NULL && m < o->nsets; m++)
			if (strcmp(o->sets[m].name, f->name) == 0)
				g = &o->sets[m];
		if (g != NULL && flip)
			continue;
		snprintf(what, sizeof what, "J %s", f->name);
		row_side(r, what, f->J, g != NULL ? &g->J : NULL, flip);
		snprintf(what, sizeof what, "chi2 %s", f->name);
		row_side(r, what, f->chi2, g != NULL ? &g->chi2 : NULL, flip);
	}
	for (i = 0; e != NULL && i < e->nper; i++) {
		w = per_of(y, e->per[i].par, e->per[i].set);
		if (w != NULL && flip)
			continue;
		snprintf(what, sizeof what, "%s@%s", e->per[i].par,
		    e->per[i].set);
		row_side(r, what, e->per[i].v, w != NULL ? &w->v : NULL, flip);
	}
}

/* The rows of a joint fit: its sets, then diff_sets both ways. */
static void
diff_joint(rows *r, const side *a, const side *b)
{
	char va[256], vb[256];

	sets_text(va, sizeof va, a);
	sets_text(vb, sizeof vb, b);
	row(r, "sets", va, vb);
	diff_sets(r, a, b, 0);
	diff_sets(r, b, a, 1);
}

static int
cmd_diff(session *s, int argc, char **argv)
{
	side a, b;
	rows r = { &a, &b, 0, 18 };
	char what[40];
	int ch;

	if (argc != 3)
		return cmd_usage(s, cmd_find("diff"));
	if (side_of(s, argv[1], &a) != CMD_OK ||
	    side_of(s, argv[2], &b) != CMD_OK)
		return CMD_FAIL;
	if ((int)strlen(a.label) > r.w)
		r.w = (int)strlen(a.label);
	printf("diff %s %s:\n", a.label, b.label);
	if (!isnan(a.J_total) && !isnan(b.J_total)) {
		row_numbers(&r, "J total", a.J_total, b.J_total);
		for (ch = 0; ch < CH_COUNT; ch++)
			if (a.have[ch] && b.have[ch]) {
				snprintf(what, sizeof what, "J %s",
				    channel_name(ch));
				row_numbers(&r, what, a.J[ch], b.J[ch]);
			}
	}
	row(&r, "class", class_text(a.cls), class_text(b.cls));
	row(&r, "constraint", a.constraint, b.constraint);
	if ((a.e != NULL && a.e->nsets > 0) || (b.e != NULL && b.e->nsets > 0))
		diff_joint(&r, &a, &b);
	if (a.m != NULL && b.m != NULL)
		diff_params(&r, a.m, b.m);
	else
		printf("  (%s was read from a session file without its model: "
		    "only its J, constraint and class are compared)\n",
		    a.m == NULL ? a.label : b.label);
	if (r.n == 0)
		printf("  no differences\n");
	else
		printf("  %d row%s differ\n", r.n, r.n == 1 ? "" : "s");
	return CMD_OK;
}

static const char *const fits_subwords[] = { "add", "record", NULL };

const cmd cmd_table_fits[] = {
	{ "fits", "fits [add]", "list every fit of the session: model, J, "
	  "chi2, constraint, seed, starts, converged, time, class",
	  "Each ga, refine and fit that ends with a usable model is logged as\n"
	  "fit:N, numbered in the order of the session, with a copy of the\n"
	  "model it gave (undo leaves the log as it is); diagnose logs the\n"
	  "extended model it keeps.  run is\n"
	  "what ran: fit N (N starts), ga, refine, eval or diagnose.  chi2 is\n"
	  "the value the fit minimised (lmfit's chisqr); conv says whether\n"
	  "its refine ended at a stationary point (converged); class is\n"
	  "passive, stable (but not passive) or unstable.  'fits add' logs\n"
	  "the current model as it is (an imported or hand-set parameter\n"
	  "set), with its J on the data.  A joint fit (sets=) has a second\n"
	  "line: each set's J and chi2 (they add up to the row's), and the\n"
	  "entries fitted per set.  save session keeps the log, each\n"
	  "fit's parameters too: it writes a 'fits record' line a fit, which\n"
	  "load session reads (over the model of the fit's name, which the\n"
	  "session loads first; a fit whose model is gone or has changed its\n"
	  "shape keeps its J and the rest, not its parameters).",
	  cmd_fits, fits_subwords, NULL, NULL, 0, NULL },
	{ "diff", "diff A B", "what differs between two models or logged fits "
	  "(fit:N): J, class, constraint, values, frozen, bounds, ties",
	  "A and B name models of the session or logged fits, fit:N as\n"
	  "'fits' lists them.  Prints one row for each thing that differs: J\n"
	  "total and J per channel (a model's on the session's data), the\n"
	  "class, the constraint (a model's is the session's), and each\n"
	  "entry's value, frozen mark, bounds and tie; of joint fits also the\n"
	  "sets, each set's J and chi2 and each per-set value (K1[z,z]@a).  An\n"
	  "entry one side lacks\n"
	  "shows as (none).  Numbers that agree to 10 significant digits\n"
	  "count as equal.  Equal sides print 'no differences'.",
	  cmd_diff, NULL, NULL, NULL, CMD_ARGS(ARG_MODEL), NULL },
	{ NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL }
};
