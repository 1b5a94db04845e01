/* cli_report.c - what the command modules share (see cli_report.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "export.h"
#include "fit.h"
#include "frontend.h"
#include "objective.h"
#include "poles.h"
#include "response.h"
#include "response_check.h"
#include "selector.h"

unsigned
data_channels(const table *t)
{
	unsigned mask = 0;
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(t, ch) > 0)
			mask |= 1u << ch;
	return mask;
}

/* J sums squared relative errors (eqs. 16-21), so a response off by a
 * relative 1e-3 moves J and a figure by about as much; below that the
 * loss is round-off in digits nobody reads, which 'eval check' still
 * counts against RESPONSE_CHECK_RTOL. */
#define J_RTOL 1e-3

int
cmd_check_accuracy(session *s, const model *m)
{
	response_accuracy acc;
	response_ws *ws;
	unsigned mask;
	int rc;

	if (s->data == NULL)
		return 0;
	mask = data_channels(s->data);
	ws = response_alloc(m, s->data->n);
	if (ws == NULL)
		return 0;
	rc = response_check(m, NULL, s->data->freq, s->data->n, mask, ws,
	    &acc);
	response_free(ws);
	if (rc != BD_OK || acc.nbad == 0 || acc.worst_rel <= J_RTOL)
		return 0;
	cmd_warn(s, "the response solve keeps too few digits at %d "
	    "frequencies: %s at %g Hz is off by %.2g relative to a "
	    "long-double solve, so J is not reliable; stiffnesses that span "
	    "many decades cause this (see 'show params', 'bound')", acc.nbad,
	    channel_name(acc.worst_ch), acc.worst_freq, acc.worst_rel);
	return 1;
}

int
cmd_check_peaks(session *s, const model *m)
{
	const table *t = s->data;
	response_peaks pk;
	unsigned char *has;
	unsigned mask;
	char zeta[64] = "";
	int ch, k, rc;

	if (t == NULL || t->n < 2)
		return 0;
	has = malloc((size_t)CH_COUNT * t->n);
	if (has == NULL)
		return 0;
	mask = data_channels(t);
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; k < t->n; k++)
			has[ch * t->n + k] = (mask & 1u << ch) &&
			    !isnan(t->val[ch][k]);
	rc = response_peaks_check(m, NULL, t->freq, t->n, mask, has, &pk);
	free(has);
	if (rc != BD_OK || pk.npeak == 0)
		return 0;
	if (!isnan(pk.zeta))
		snprintf(zeta, sizeof zeta, " (a mode of damping ratio %.2g "
		    "there)", pk.zeta);
	cmd_warn(s, "the model peaks between the measured frequencies: "
	    "%s reaches %.3g at %.4g Hz%s, %.3g times the larger of its "
	    "values at the measured %g and %g Hz; %d such peak%s over the "
	    "channels.  J, "
	    "taken at the measured frequencies alone, does not see them, "
	    "and the data cannot confirm them (see 'poles'; a fit under "
	    "'constrain none resolved', or psd or stable with resolved, "
	    "keeps every mode as wide as the data's spacing)",
	    channel_name(pk.ch), pk.value, pk.freq, zeta,
	    pk.ratio, pk.lo, pk.hi, pk.npeak, pk.npeak == 1 ? "" : "s");
	return 1;
}

void
cmd_print_J(const objective_result *r)
{
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (r->have[ch])
			printf("J %s %.10g\n", channel_name(ch), r->J[ch]);
	for (ch = 0; ch < CH_COUNT; ch++)
		if (r->have_ph[ch])
			printf("J %s_phase %.10g\n", channel_name(ch),
			    r->Jph[ch]);
	printf("J total %.10g\n", r->total);
	if (!isnan(r->global))
		printf("J global %.10g\n", r->global);
}

void
cmd_print_unconstrained(const model *m, const poles_report *r)
{
	int count[AX_COUNT] = { 0 }, i, q;

	if (r->nunconstrained == 0)
		return;
	for (i = 0; i < r->nunconstrained; i++)
		count[r->unconstrained[i] % 3]++;
	printf("unconstrained:");
	for (q = 0; q < AX_COUNT; q++)
		if (count[q] == m->nseg)
			printf(" %c", axis_letter[q]);
	for (i = 0; i < r->nunconstrained; i++) {
		q = r->unconstrained[i];
		if (count[q % 3] != m->nseg)
			printf(" %s.%c", m->seg[q / 3].name, axis_letter[q % 3]);
	}
	printf(" (no connection reaches %s; left out of the stability "
	    "verdict)\n", r->nunconstrained == 1 ? "it" : "them");
}

/* The modes of pr on the imaginary axis (marginal) that sit at zero:
 * rigid-body modes, a motion that no spring resists. */
static int
rigid_modes(const poles_report *pr)
{
	double big = 0.0;
	int i, n = 0;

	for (i = 0; i < pr->n; i++)
		big = fmax(big, hypot(pr->re[i], pr->im[i]));
	for (i = 0; i < pr->n; i++)
		n += hypot(pr->re[i], pr->im[i]) <= 1e-9 * big;
	return n;
}

/* See cli_report.h. */
void
cmd_print_verdict(session *s, const model *m, const poles_report *pr)
{
	const char *pas = pr->passive ? "passive" : "not passive";
	int neutral = !pr->stable && pr->nunstable == 0;
	int rigid = neutral ? rigid_modes(pr) : 0;
	char what[160];
	poles_summary ps;

	snprintf(what, sizeof what, "%d rigid-body mode%s at zero", rigid,
	    rigid == 1 ? "" : "s");
	if (pr->nmarginal > rigid)
		snprintf(what + strlen(what), sizeof what - strlen(what),
		    "%s%d undamped mode%s on the imaginary axis", rigid ?
		    ", " : "", pr->nmarginal - rigid, pr->nmarginal - rigid == 1
		    ? "" : "s");
	if (rigid == 0 && pr->nmarginal == 0)
		snprintf(what, sizeof what, "no mode decays");
	if (neutral)
		printf("model: neutrally stable (%s), %s\n", what, pas);
	else
		printf("model: %s, %s\n", pr->stable ? "stable" : "UNSTABLE",
		    pas);
	cmd_print_unconstrained(m, pr);
	if (pr->n > 0) {
		poles_summarise(pr, &ps);
		if (neutral)
			printf("class: neutrally stable, %s", pas);
		else
			printf("class: %s", poles_class_names[ps.cls]);
		printf("; smallest damping ratio %.3g at %.3g Hz; ",
		    ps.zeta_min, ps.zeta_min_hz);
		if (ps.slow_re > 0.0 && pr->nunstable > 0)
			printf("fastest-growing mode grows at %.3g 1/s (time "
			    "constant %.3g s)", ps.slow_re, 1.0 / ps.slow_re);
		else if (neutral)
			printf("slowest mode neither decays nor grows");
		else
			printf("slowest mode decays at %.3g 1/s (time constant "
			    "%.3g s)", -ps.slow_re, -1.0 / ps.slow_re);
		printf(" at %.3g Hz\n", ps.slow_hz);
	}
	if (pr->nunstable > 0)
		cmd_warn(s, "the fitted model is unstable (%d unstable "
		    "eigenvalues): %s; %s", pr->nunstable,
		    s->data != NULL && table_has_phase(s->data) ?
		    "phases rule out unstable modes only where the "
		    "data see them, not outside the measured band or "
		    "where a mode barely shows" :
		    "moduli alone cannot tell",
		    /* the advice of a constraint not in force already */
		    s->constraint == FIT_STABLE && s->margin < 1 ?
		    "try a larger margin ('constrain stable margin=M', "
		    "up to 1), or 'constrain psd'" :
		    s->constraint == FIT_STABLE ? "the stability penalty "
		    "fell short in this fit: try a longer one (budget=, "
		    "max_iter=) or 'constrain psd'" :
		    s->constraint == FIT_PSD ? "try a longer fit (budget=, "
		    "max_iter=)" :
		    "try 'constrain stable' or 'constrain psd'");
	else if (neutral)
		cmd_warn(s, "the fitted model is neutrally stable, not "
		    "asymptotically: %s, within the solver's resolution "
		    "(see 'poles')", what);
}

/* report and compare to FILE --------------------------------------- */

int
cmd_write_report(session *s, const fit_uncertainty *u, const char *path)
{
	static const char *const head[] = { "quantity", "unit", "value",
	    "std_error" };
	static const char *const what[] = { "residuals", "free_variables",
	    "rank", "condition", "rss", "aicc", "bic" };
	double v[7];
	export_table t;
	bd_error err;
	int i;

	v[0] = u->nres;
	v[1] = u->n;
	v[2] = u->rank;
	v[3] = u->cond;
	v[4] = u->rss;
	v[5] = u->aicc;
	v[6] = u->bic;
	if (export_open(&t, path, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	export_header(&t, head, 4);
	for (i = 0; i < 7; i++) {
		export_text(&t, what[i]);
		export_text(&t, "-");
		export_num(&t, v[i]);
		export_text(&t, NULL);
		export_end_row(&t);
	}
	for (i = 0; i < u->n; i++) {
		export_text(&t, u->name[i]);
		export_text(&t, cmd_unit_of(u->name[i]));
		export_num(&t, u->value[i]);
		export_num(&t, u->se[i]);
		export_end_row(&t);
	}
	if (export_commit(&t, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	printf("report: wrote %s (%d variables)\n", path, u->n);
	return CMD_OK;
}

int
cmd_compare_open(session *s, export_table *x, const char *path)
{
	bd_error err;
	int ch;

	if (export_open(x, path, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	export_text(x, "model");
	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(s->data, ch) > 0)
			export_text(x, channel_name(ch));
	export_text(x, "rss");
	export_text(x, "aicc");
	export_text(x, "bic");
	export_text(x, "free");
	export_end_row(x);
	return CMD_OK;
}

void
cmd_compare_row(export_table *x, const table *t, const char *name,
    const objective_result *r, double rss, double aicc, double bic,
    int nfree)
{
	int ch;

	export_text(x, name);
	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(t, ch) > 0)
			export_num(x, r != NULL && r->have[ch] ? r->J[ch] : NAN);
	export_num(x, r != NULL ? rss : NAN);
	export_num(x, r != NULL ? aicc : NAN);
	export_num(x, r != NULL ? bic : NAN);
	if (r != NULL)
		export_num(x, nfree);
	else
		export_text(x, NULL);
	export_end_row(x);
}

int
cmd_compare_commit(session *s, export_table *x, const char *path)
{
	bd_error err;

	if (export_commit(x, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	printf("compare: wrote %s\n", path);
	return CMD_OK;
}

/* For a selector that matched nothing: the parameter (one the model
 * has), matrix or group name nearest to the first word that fails alone
 * (edit distance <= 2), or NULL.  The name is in a static buffer. */
static const char *
nearest_selector(const model *m, int nw, char **w)
{
	static const char *const groups[] = { "K", "C", "diag", "offdiag",
	    "all", "masses", "free", "frozen" };
	static char names[MODEL_MAX_PARAM + 2 * MODEL_MAX_CONN + 8][48];
	static char found[48];
	const char *list[MODEL_MAX_PARAM + 2 * MODEL_MAX_CONN + 9], *near;
	unsigned char mask[MODEL_MAX_PARAM];
	bd_error err;
	int i, k, n = 0;

	for (k = 0; k < 8; k++)
		snprintf(names[n++], sizeof names[0], "%s", groups[k]);
	for (i = 0; i < m->nconn; i++) {
		snprintf(names[n++], sizeof names[0], "K%d", i + 1);
		snprintf(names[n++], sizeof names[0], "C%d", i + 1);
	}
	/* not the entries of axes a connection does not act along */
	for (i = 0; i < m->np; i++)
		if (!model_param_absent(m, i))
			model_param_name(m, i, names[n++], sizeof names[0]);
	for (i = 0; i < n; i++)
		list[i] = names[i];
	list[n] = NULL;
	for (k = 0; k < nw; k++)
		if (selector_match(m, 1, &w[k], mask, &err) < 0) {
			if ((near = cmd_nearest(w[k], list)) == NULL)
				return NULL;
			snprintf(found, sizeof found, "%s", near);
			return found;
		}
	return NULL;
}

/* Resolves the selector words argv[first..last) into mask.  Reports the
 * selector's error and returns -1, or returns the count. */
int
cmd_select(session *s, int nw, char **w, unsigned char *mask)
{
	bd_error err;
	int n;

	if (nw <= 0)
		return cmd_error(s, "no parameters selected"), -1;
	n = selector_match(S_MODEL(s), nw, w, mask, &err);
	if (n < 0) {
		const char *near = nearest_selector(S_MODEL(s), nw, w);

		if (near != NULL)
			return cmd_error(s, "%s (did you mean '%s'?)", err.msg,
			    near), -1;
		return cmd_error(s, "%s", err.msg), -1;
	}
	return n;
}

int
cmd_source(session *s, const char *path)
{
	const char *script = s->script;
	long line = s->line;
	FILE *fp;
	int rc;

	if (cmd_nesting() > 8)
		return cmd_error(s, "source: %s: scripts nested too deep", path);
	if (s->run_script == NULL)
		return cmd_error(s, "source: %s: no script runner", path);
	if ((fp = fopen(path, "r")) == NULL)
		return cmd_error(s, "source: %s: %s", path, strerror(errno));
	s->script = path;
	rc = s->run_script(s, fp);
	fclose(fp);
	s->script = script;
	s->line = line;
	s->quit = 0;	/* quit ends the script, not the session */
	if (rc == FRONTEND_INTERRUPTED)
		return cmd_error(s, "source: %s: interrupted", path);
	if (rc != 0)
		return cmd_error(s, "source: %s: %s", path, s->keep_going ?
		    "a command failed (see above)" : "stopped at the error "
		    "above");
	return CMD_OK;
}

/* Indexed by enum fit_objective. */
const char *const cmd_objective_names[] = {
	"sum", "weighted", "global", "noise", "auto", NULL
};
const char *const cmd_constraint_names[] = {
	"none", "symmetric", "psd", "stable", NULL
};

/* fit from=start: puts every free entry of m at its start value.
 * Returns whether the current values were another point (a warm start
 * under from=current). */
int
cmd_fit_from(model *m, int from)
{
	int i, moved = 0;

	for (i = 0; i < m->np; i++)
		if (!m->par[i].frozen && m->par[i].value != m->par[i].start) {
			moved = 1;
			if (from == FIT_FROM_START)
				m->par[i].value = m->par[i].start;
		}
	return moved && from == FIT_FROM_CURRENT;
}

/* Whether the fit o asks for can hold on m and the session's data: a
 * stability penalty needs some damping (a C entry free or not zero), and
 * resolved two measured frequencies.  Says why not (an error) and returns
 * CMD_FAIL, instead of fitting a penalty that cannot reach zero. */
int
cmd_check_constraint(session *s, const model *m, const fit_options *o)
{
	int i, j, damped = 0;

	if (o->margin <= 0.0 && !o->resolved && o->constraint != FIT_STABLE)
		return CMD_OK;
	for (i = 0; i < m->nconn && !damped; i++)
		for (j = 0; j < 9; j++)
			damped |= !m->par[m->conn[i].c + j].frozen ||
			    m->par[m->conn[i].c + j].value != 0.0;
	if (!damped)
		return cmd_error(s, "the model has no damping (every C entry "
		    "is 0 and frozen), so no mode can decay and the fit cannot "
		    "be stable; 'constrain none' fits without the constraint");
	if (o->resolved && s->data->n < 2)
		return cmd_error(s, "resolved needs two measured frequencies or "
		    "more and the data have %d; 'constrain %s unresolved' "
		    "keeps the fit stable without it", s->data->n,
		    cmd_constraint_names[o->constraint]);
	return CMD_OK;
}
