/* cmd_fit.c - jstar, seed, threads, ga, refine, fit, report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli_report.h"
#include "cmd_data.h"
#include "cmd_joint.h"
#include "fit.h"
#include "fitlog.h"
#include "options.h"
#include "params.h"
#include "poles.h"
#include "residual.h"
#include "search.h"
#include "tui_monitor.h"
#include "util.h"


/* Progress ---------------------------------------------------------- */

typedef struct progress_ctx {
	session *s;
	tui_monitor *mon;
	const char *stage;	/* the monitor's stage */
	long last_step;
	double t0;		/* batch: when the command started */
	monitor_plan plan;	/* ga, refine, fit: one monitor for the run */
} progress_ctx;

/* Feeds the run monitor (tui_monitor.h).  At a terminal each stage (a GA
 * run, a refinement) gets its own screen; in batch mode one monitor
 * covers the whole command, so a long fit prints only a few lines. */
static int
on_progress(const fit_progress *p, void *ctx)
{
	progress_ctx *pc = ctx;
	monitor_state st;
	int ch;

	if (!pc->s->interactive || pc->plan.starts > 0) {
		/* One monitor for the run; it follows the stages. */
		if (pc->mon == NULL) {
			pc->mon = tui_monitor_open(pc->s, "run", 0);
			tui_monitor_set_plan(pc->mon, &pc->plan);
			pc->t0 = util_now();
		}
	} else if (pc->mon == NULL || p->stage != pc->stage ||
	    p->step < pc->last_step) {
		tui_monitor_close(pc->mon, NULL);
		pc->mon = tui_monitor_open(pc->s, p->stage, p->total);
		pc->stage = p->stage;
	}
	pc->last_step = p->step;
	memset(&st, 0, sizeof st);
	st.step = p->step;
	st.best = p->best;
	st.elapsed = p->elapsed_s;
	if (!pc->s->interactive || pc->plan.starts > 0) {
		st.elapsed = util_now() - pc->t0;
		st.stage = p->stage;
		st.total = p->total;
	}
	for (ch = 0; ch < CH_COUNT && p->have_J; ch++) {
		st.have[ch] = p->J.have[ch];
		st.J[ch] = p->J.J[ch];
		st.have_ph[ch] = p->J.have_ph[ch];
		st.Jph[ch] = p->J.Jph[ch];
	}
	tui_monitor_update(pc->mon, &st);
	return session_interrupted;
}

static void
progress_done(progress_ctx *pc)
{
	tui_monitor_close(pc->mon, NULL);
	pc->mon = NULL;
	pc->stage = NULL;
}

/* Options ------------------------------------------------------------ */

/* Reporting ---------------------------------------------------------- */

/* Says what was minimised when the session's objective is auto or
 * noise: the choice, and the noise estimated per channel; and that
 * objective global leaves the phases out. */
static void
print_objective(session *s, const fit_result *res)
{
	int ch, any = 0;

	if (res->objective == FIT_OBJ_GLOBAL && s->data != NULL &&
	    table_has_phase(s->data))
		printf("objective: global (eq. 22) weighs the moduli alone; "
		    "the phase columns are not fitted\n");
	if (s->objective != FIT_OBJ_AUTO && s->objective != FIT_OBJ_NOISE)
		return;
	printf("objective: %s%s", cmd_objective_names[res->objective],
	    s->objective == FIT_OBJ_AUTO ? " (auto)" : "");
	for (ch = 0; ch < CH_COUNT; ch++)
		if (res->r.have[ch] && res->objective == FIT_OBJ_NOISE) {
			if (isnan(res->noise_c[ch]))
				printf("%s %s sd", any++ ? "," : "; noise",
				    channel_name(ch));
			else
				printf("%s %s %.2g%%", any++ ? "," : "; noise",
				    channel_name(ch), 100.0 * res->noise_c[ch]);
		}
	putchar('\n');
}

/* Prints the J lines of r and the physical verdict of m.  A result that
 * is no usable model (no finite objective, W3; a value m cannot hold,
 * such as a mass at 0) is an error instead: m gets back the values of
 * before (model_get_values) and CMD_FAIL is returned. */
static int
print_result(session *s, const char *what, const fit_result *res,
    model *m, const double *before)
{
	poles_report *pr;
	bd_error err;
	int finite = isfinite(res->final_value) && isfinite(res->r.total) &&
	    (isnan(res->r.global) || isfinite(res->r.global));

	if (!finite || params_check_model(m, &err) != BD_OK) {
		model_set_values(m, before);
		return cmd_error(s, "%s: %s; the parameters are as before", what,
		    finite ? err.msg : "no finite objective (every model "
		    "tried gives an infinite J)");
	}
	pr = malloc(sizeof *pr);

	/* A fit interrupted before its full refine ran none of it. */
	if (res->steps == 0 && res->status == BD_ERR_INTERRUPTED)
		printf("%s: %s, %.1f s; objective %.6g -> %.6g\n", what,
		    res->message, res->time_s, res->start_value,
		    res->final_value);
	else
		printf("%s: %s after %d %s, %.1f s; objective %.6g -> %.6g\n",
		    what, res->message, res->steps, strcmp(what, "ga") == 0 ?
		    "generations" : "iterations", res->time_s,
		    res->start_value, res->final_value);
	print_objective(s, res);
	if (s->constraint == FIT_FREE && s->margin <= 0.0 && !s->resolved)
		printf("constraint: none (as in the paper): the model may be "
		    "unstable; the default 'constrain none resolved' keeps it "
		    "stable\n");
	cmd_print_J(&res->r);
	if (pr != NULL && poles_compute(m, NULL, pr, NULL) == BD_OK)
		cmd_print_verdict(s, m, pr);
	free(pr);
	if (res->mode.broken)
		cmd_warn(s, "the constraint does not hold: the mode at %.3g Hz "
		    "decays at %.3g 1/s, %.3g short of the %.3g 1/s asked "
		    "(tolerance %g%%)", res->mode.hz, res->mode.rate,
		    res->mode.ask - res->mode.rate, res->mode.ask,
		    100.0 * FITPROB_STABLE_TOL);
	cmd_check_accuracy(s, m);
	cmd_check_peaks(s, m);
	return CMD_OK;
}

/* "start K of N" into buf (size n), or "start K" when N is not known
 * (an anytime fit, budget= alone). */
static const char *
start_name(char *buf, size_t n, int k, const fit_options *o)
{
	if (o->starts > 0)
		snprintf(buf, n, "start %d of %d", k + 1, o->starts);
	else
		snprintf(buf, n, "start %d", k + 1);
	return buf;
}

static const char *const cut_stage[] = { "", "ga", "refine" };

/* One start's line: what it ran, or where the interrupt cut it. */
static void
print_start(const fit_options *o, const search_result *sr, int k)
{
	const search_start *st = &sr->start[k];
	int cap = o->screen_iter < o->refine.max_iter ? o->screen_iter :
	    o->refine.max_iter;	/* each start's refine, as search.c has it */
	char name[48];

	printf("%s: objective %.6g ", start_name(name, sizeof name, k, o),
	    sr->value[k]);
	if (st->cut == SEARCH_CUT_GA)
		printf("(cut in its ga at generation %d of %d, before its "
		    "refine)\n", st->ga_steps, o->ga.gens);
	else if (st->cut == SEARCH_CUT_REFINE)
		printf("(cut after %d ga generations and %d of %d refine "
		    "iterations)\n", st->ga_steps, st->refine_steps, cap);
	else
		printf("after %d ga generations and %d refine iterations\n",
		    st->ga_steps, st->refine_steps);
}

/* After an interrupt (Ctrl-C, SIGINT): the starts it cut, each as
 * "start K of N" with the stage it was in, or the full refine it cut;
 * that the best so far is kept; and that best's J. */
static void
warn_fit_interrupted(session *s, const fit_options *o,
    const search_result *sr, const fit_result *res)
{
	char cut[512] = "", name[48], best[96], rest[64] = "";
	int k, n = 0, left = o->starts - sr->nstarts;

	if (sr->best < 0)
		return;
	start_name(name, sizeof name, sr->best, o);
	if (sr->final_cut) {
		cmd_warn(s, "interrupted in the full refine of the best start "
		    "(%s) after %d iterations; its best point so far is kept: "
		    "J total %.6g ('refine' goes on from here)", name,
		    res->steps, res->r.total);
		return;
	}
	snprintf(best, sizeof best, "start %d%s%s%s", sr->best + 1,
	    sr->start[sr->best].cut ? " (cut in its " : "",
	    cut_stage[sr->start[sr->best].cut],
	    sr->start[sr->best].cut ? ")" : "");
	for (k = 0; k < sr->nstarts; k++) {
		size_t len = strlen(cut);

		if (sr->start[k].cut == SEARCH_RAN)
			continue;
		if (n++ == 0)
			start_name(name, sizeof name, k, o);
		else
			snprintf(name, sizeof name, "start %d", k + 1);
		snprintf(cut + len, sizeof cut - len, "%s%s (in its %s)",
		    n == 1 ? "" : n == sr->ncut ? " and " : ", ", name,
		    cut_stage[sr->start[k].cut]);
	}
	if (n == 0)
		snprintf(cut, sizeof cut, "between starts, after %s",
		    start_name(name, sizeof name, sr->nstarts - 1, o));
	if (left == 1)
		snprintf(rest, sizeof rest, "start %d and ", o->starts);
	else if (left > 1)
		snprintf(rest, sizeof rest, "starts %d to %d and ",
		    sr->nstarts + 1, o->starts);
	cmd_warn(s, "interrupted: %s%s; %d of the %d started ran in full; "
	    "the best so far, %s, is kept: J total %.6g; %sthe full refine "
	    "did not run ('refine' goes on from here)", cut, n == 0 ? "" :
	    n == 1 ? " was cut" : " were cut", sr->nstarts - sr->ncut,
	    sr->nstarts, best, res->r.total, rest);
}

/* What the starts of a fit found: how many ran, how many came within
 * 1 % of the best (a cheap sign of whether the global optimum was
 * found), and whether the budget or the iteration cap cut anything.
 * warm: every start began at the current values, an incumbent other
 * than the model's start, so the count says nothing and is not given. */
static void
print_starts(session *s, const fit_options *o, const search_result *sr,
    const fit_result *res, int warm)
{
	int k;

	if (sr->nstarts == 0)
		return;
	if (sr->nstarts <= 8)
		for (k = 0; k < sr->nstarts; k++)
			print_start(o, sr, k);
	if (warm)
		printf("starts: %d run, from the current values, not the "
		    "model's start, so 'within 1%%' is not counted (best: "
		    "start %d)", sr->nstarts, sr->best + 1);
	else
		printf("starts: %d run, %d within 1%% of the best (start %d; "
		    "each began at the model's start)", sr->nstarts, sr->near,
		    sr->best + 1);
	if (o->refine.max_iter > 0 && sr->status == BD_OK)
		printf("; its full refine: %d of at most %d iterations",
		    res->steps, o->refine.max_iter);
	printf("\n");
	if (sr->budget_hit && o->starts > 0)
		cmd_warn(s, "the budget of %g s stopped the fit after %d of %d "
		    "starts; the result depends on the machine's speed "
		    "(give budget= or starts=)", o->budget_s, sr->nstarts,
		    o->starts);
	if (sr->cap_hit)
		cmd_warn(s, "the full refine stopped at its cap of %d "
		    "iterations, not converged (objective %.6g); 'refine' "
		    "goes on from here", o->refine.max_iter, res->final_value);
}

/* Makes sure J_i* exist when the objective needs them. */
static int
ensure_jstar(session *s, const fit_options *o, progress_ctx *pc)
{
	bd_error err;
	int ch, missing = 0, rc;

	if (o->objective != FIT_OBJ_GLOBAL)
		return CMD_OK;
	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(s->data, ch) > 0 && !(s->jstar[ch] > 0.0))
			missing = 1;
	if (!missing)
		return CMD_OK;
	if (!s->quiet)
		fprintf(stderr, "%s: computing J_i* (one fit per channel)\n",
		    s->interactive ? "biodyn" : s->script);
	rc = fit_jstar(S_MODEL(s), s->data, o, on_progress, pc,
	    &session_interrupted, s->jstar, &err);
	progress_done(pc);
	if (rc == BD_ERR_INTERRUPTED)
		session_use_interrupt(s);
	if (rc != BD_OK)
		return cmd_error(s, "%s", err.msg);
	for (ch = 0; ch < CH_COUNT; ch++)
		if (s->jstar[ch] > 0.0)
			printf("jstar %s %.10g\n", channel_name(ch),
			    s->jstar[ch]);
	return CMD_OK;
}

/* Commands ----------------------------------------------------------- */

static int
stage_words(session *s, int argc, char **argv, int do_ga, int do_refine)
{
	fit_options o;
	fit_result res;
	progress_ctx pc = { s, NULL, NULL, 0, 0.0, { NULL, 0, 0, 0, 0, 0 } };
	bd_error err;
	double before[MODEL_MAX_PARAM];
	int rc = BD_OK, shown, warned = 0, nstarts = 0;

	if (s->data == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	if (options_fit_read(s, argc, argv, &o) != CMD_OK ||
	    cmd_check_constraint(s, S_MODEL(s), &o) != CMD_OK)
		return CMD_FAIL;
	if (do_ga)
		cmd_outcome_seed(s, (unsigned long)o.ga.seed);
	if (ensure_jstar(s, &o, &pc) != CMD_OK)
		return CMD_FAIL;
	model_get_values(S_MODEL(s), before);
	pc.plan = tui_monitor_plan_of(argv[0], do_ga && do_refine ? o.starts :
	    1, do_ga ? o.ga.gens : 0, !do_refine ? 0 : do_ga ? o.screen_iter :
	    o.refine.max_iter, do_ga && do_refine ? o.refine.max_iter : 0);
	if (do_ga && do_refine) {
		search_result sr;
		int warm = cmd_fit_from(S_MODEL(s), o.from);

		rc = fit_run(S_MODEL(s), s->data, s->jstar, &o, on_progress, &pc,
		    &session_interrupted, &res, &sr, &err);
		progress_done(&pc);
		if (rc != BD_OK && rc != BD_ERR_INTERRUPTED) {
			model_set_values(S_MODEL(s), before);
			search_result_free(&sr);
			return cmd_error(s, "%s", err.msg);
		}
		print_starts(s, &o, &sr, &res, warm);
		shown = print_result(s, "fit", &res, S_MODEL(s), before);
		if (rc == BD_ERR_INTERRUPTED && shown == CMD_OK) {
			warn_fit_interrupted(s, &o, &sr, &res);
			warned = 1;
		}
		nstarts = sr.nstarts;
		search_result_free(&sr);
	} else if (do_ga) {
		rc = fit_ga(S_MODEL(s), s->data, s->jstar, &o, on_progress, &pc,
		    &session_interrupted, &res, &err);
		progress_done(&pc);
		if (rc != BD_OK && rc != BD_ERR_INTERRUPTED)
			return cmd_error(s, "%s", err.msg);
		shown = print_result(s, "ga", &res, S_MODEL(s), before);
	} else {
		rc = fit_refine(S_MODEL(s), s->data, s->jstar, &o, on_progress,
		    &pc, &session_interrupted, &res, &err);
		progress_done(&pc);
		if (rc != BD_OK && rc != BD_ERR_INTERRUPTED)
			return cmd_error(s, "%s", err.msg);
		if (rc == BD_OK)
			fit_enforce(S_MODEL(s), s->data, s->jstar, &o,
			    &session_interrupted, &res);
		shown = print_result(s, "refine", &res, S_MODEL(s), before);
	}
	if (shown == CMD_OK && fitlog_add_fit(s->fits, argv[0], S_MODEL(s), &o,
	    &res, nstarts, &err) != BD_OK)
		cmd_warn(s, "%s; this fit is not logged", err.msg);
	if (rc == BD_ERR_INTERRUPTED) {
		session_use_interrupt(s);
		if (shown == CMD_OK && !warned)
			cmd_warn(s, "interrupted; the best parameters found "
			    "are kept");
	}
	return shown;
}

/* ga, refine and fit, after their range= (cmd_data.h) */
static int
run_stage(session *s, int argc, char **argv, int do_ga, int do_refine)
{
	cmd_data_saved was;
	char **av = cmd_data_take_range(s, &argc, argv, &was);
	int rc;

	if (av == NULL)
		return CMD_FAIL;
	rc = cmd_joint_wanted(argc, av) ? cmd_joint_stage(s, argc, av, do_ga,
	    do_refine) : stage_words(s, argc, av, do_ga, do_refine);
	if (rc != CMD_OK)
		cmd_data_restore(s, &was);	/* a failed fit changes nothing */
	if (av != argv)
		free(av);
	return rc;
}

static int
cmd_ga(session *s, int argc, char **argv)
{
	return run_stage(s, argc, argv, 1, 0);
}

static int
cmd_refine(session *s, int argc, char **argv)
{
	return run_stage(s, argc, argv, 0, 1);
}

static int
cmd_fitc(session *s, int argc, char **argv)
{
	return run_stage(s, argc, argv, 1, 1);
}

static int
cmd_jstar(session *s, int argc, char **argv)
{
	int ch;
	double v;

	if (argc == 1) {
		for (ch = 0; ch < CH_COUNT; ch++)
			if (s->jstar[ch] > 0.0)
				printf("jstar %s %.10g\n", channel_name(ch),
				    s->jstar[ch]);
		return CMD_OK;
	}
	if (strcmp(argv[1], "compute") == 0) {
		fit_options o;
		progress_ctx pc = { s, NULL, NULL, 0, 0.0, { NULL, 0, 0, 0, 0, 0 } };
		double js[CH_COUNT];
		bd_error err;
		int rc;

		if (s->data == NULL)
			return cmd_error(s, "no data loaded");
		if (options_fit_read(s, argc - 1, argv + 1, &o) != CMD_OK)
			return CMD_FAIL;
		rc = fit_jstar(S_MODEL(s), s->data, &o, on_progress, &pc,
		    &session_interrupted, js, &err);
		progress_done(&pc);
		if (rc == BD_ERR_INTERRUPTED)
			session_use_interrupt(s);
		if (rc != BD_OK)
			return cmd_error(s, "%s", err.msg);
		memcpy(s->jstar, js, sizeof js);
		for (ch = 0; ch < CH_COUNT; ch++)
			if (js[ch] > 0.0)
				printf("jstar %s %.10g\n", channel_name(ch),
				    js[ch]);
		return CMD_OK;
	}
	if (argc != 3)
		return cmd_usage(s, cmd_find("jstar"));
	ch = channel_find(argv[1]);
	if (ch < 0)
		return cmd_error(s, "'%s': not a channel (stht_x ... apms_z)",
		    argv[1]);
	if (util_parse_double(argv[2], &v) != BD_OK || !(v > 0.0))
		return cmd_error(s, "'%s': J* must be a positive number",
		    argv[2]);
	s->jstar[ch] = v;
	if (s->data != NULL && s->data->val[ch] == NULL)
		cmd_warn(s, "jstar %s: the data have no %s column; J* is kept "
		    "for data that have one", channel_name(ch), channel_name(ch));
	return CMD_OK;
}

/* seed and threads: whole-number settings of options_session. */
static int
cmd_seed(session *s, int argc, char **argv)
{
	return options_setting_cmd(s, argc, argv);
}

/* Warns when the free variables come close to the residuals: AICc
 * (residual.h) is unreliable past half of them and meaningless from
 * n - k - 1 <= 0 on, with k counting the variance too. */
static void
warn_aicc(session *s, const fit_uncertainty *u)
{
	if (u->aicc_trust == RESIDUAL_AICC_MEANINGLESS)
		cmd_warn(s, "%d free variables for %d residuals: AICc is "
		    "meaningless (n - k - 1 <= 0, k = %d counting the "
		    "variance); freeze entries or add data", u->n, u->nvalues,
		    u->k);
	else if (u->aicc_trust == RESIDUAL_AICC_UNRELIABLE)
		cmd_warn(s, "%d free variables (and the variance) for %d "
		    "residuals, more than half: AICc and the standard errors "
		    "are unreliable; freeze entries or add data", u->n,
		    u->nvalues);
}

static int
cmd_report(session *s, int argc, char **argv)
{
	fit_uncertainty u;
	bd_error err;
	const char *to;
	int i, j, e, shown = 0, all;

	if (cmd_joint_wanted(argc, argv))
		return cmd_joint_report(s, argc, argv);
	if (cmd_take_to(s, &argc, argv, &to) != CMD_OK)
		return CMD_FAIL;
	all = argc == 2 && strcmp(argv[1], "all") == 0;
	if (argc != 1 + all)
		return cmd_usage(s, cmd_find("report"));
	if (s->data == NULL)
		return cmd_error(s, "no data loaded");
	if (fit_uncertainty_compute(S_MODEL(s), s->data, s->constraint,
	    s->objective, &u, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	warn_aicc(s, &u);
	cmd_check_peaks(s, S_MODEL(s));
	if (to != NULL) {	/* a table instead (cmd_eval.c) */
		i = cmd_write_report(s, &u, to);
		fit_uncertainty_free(&u);
		return i;
	}
	printf("residuals %d, free variables %d, rank %d, condition %.3g\n",
	    u.nres, u.n, u.rank, u.cond);
	printf("rss %.10g\naicc %.10g\nbic %.10g\n", u.rss, u.aicc, u.bic);
	printf("%-22s %-11s %14s %12s\n", "variable", "unit", "value",
	    "std error");
	for (i = 0; i < u.n; i++) {
		if (isnan(u.se[i]))
			printf("%-22s %-11s %14.6g %12s\n", u.name[i],
			    cmd_unit_of(u.name[i]), u.value[i], "unidentified");
		else
			printf("%-22s %-11s %14.6g %12.4g\n", u.name[i],
			    cmd_unit_of(u.name[i]), u.value[i], u.se[i]);
	}
	/* The strongest correlations among identifiable variables. */
	for (i = 0; i < u.n; i++)
		for (j = i + 1; j < u.n; j++) {
			double c = u.corr[(size_t)i * u.n + j];
			if (!isnan(c) && fabs(c) > 0.95 && (all || shown < 10)) {
				if (shown++ == 0)
					printf("strong correlations:\n");
				printf("  %s ~ %s: %+.3f\n", u.name[i],
				    u.name[j], c);
			}
		}
	if (u.nnull > 0) {
		printf("unidentifiable: %d %s the data cannot "
		    "determine:\n", u.nnull, u.nnull == 1 ?
		    "direction" : "directions");
		for (e = 0; e < u.nnull && (all || e < 12); e++) {
			const double *v = u.null + (size_t)e * u.n;
			int big = 0, printed = 0;

			for (i = 1; i < u.n; i++)
				if (fabs(v[i]) > fabs(v[big]))
					big = i;
			printf("  %d:", e + 1);
			for (i = 0; i < u.n && (all || printed < 6); i++)
				if (fabs(v[i]) > 0.2) {
					printf(" %+.2f %s", v[i], u.name[i]);
					printed++;
				}
			printf("  (freeze %s)\n", u.name[big]);
		}
		if (!all && u.nnull > 12)
			printf("  ... and %d more ('report all' lists them)\n",
			    u.nnull - 12);
	}
	fit_uncertainty_free(&u);
	return CMD_OK;
}

static const char *const report_words[] = { "all", "to", NULL };
static const char *const jstar_words[] = { "compute", "stht_x", "stht_y",
	"stht_z", "apms_x", "apms_y", "apms_z", NULL };

const cmd cmd_table_fit[] = {
	{ "jstar", "jstar [compute [k=v...]|CHANNEL VALUE]", "show, compute "
	  "or set the J_i* of eq. 22", NULL, cmd_jstar, jstar_words,
	  options_fit_keys, NULL, CMD_READS_DATA, NULL },
	{ "seed", "seed [N]", "show or set the default seed of ga and fit",
	  NULL, cmd_seed, NULL, NULL, NULL, 0, NULL },
	{ "threads", "threads [N]", "show or set the default threads of ga, "
	  "fit and diagnose",
	  "0, the default, lets OpenMP choose (one a core).  The threads=\n"
	  "option of ga, fit, jstar compute or diagnose overrides it for one\n"
	  "command.  save session keeps it when it is not 0.",
	  options_setting_cmd, NULL, NULL, NULL, 0, NULL },
	{ "ga", "ga [k=v...]", "genetic algorithm on the free entries",
	  "Options: pop= gens= seed= threads= time= (seconds) target=\n"
	  "pc= (crossover rate) pm= (mutation rate) elite=.  The same seed\n"
	  "gives the same result whatever the thread count.  Ctrl-C stops\n"
	  "and keeps the best individual.  refine's and fit's options\n"
	  "(max_iter=, starts= ...) are refused.", cmd_ga, NULL, options_ga_keys, NULL,
	  CMD_CHANGES_MODELS | CMD_SHOWS_MOVED | CMD_LOGS_RESULT |
	  CMD_READS_DATA, NULL },
	{ "refine", "refine [k=v...]", "Ceres least squares from the current "
	  "parameters",
	  "Options: max_iter= refine_time= (seconds) loss=none|huber|cauchy\n"
	  "loss_scale= ftol= gtol= ptol= (function, gradient and parameter\n"
	  "tolerances).  Analytic derivatives; bounds and frozen entries are\n"
	  "honoured.  ga's and fit's options (pop=, starts= ...) are refused.",
	  cmd_refine, NULL, options_refine_keys, NULL,
	  CMD_CHANGES_MODELS | CMD_SHOWS_MOVED | CMD_LOGS_RESULT |
	  CMD_READS_DATA, NULL },
	{ "fit", "fit [starts=N] [budget=S] [k=v...]", "parallel ga starts, "
	  "each refined; the best refined in full",
	  "Starts from the model's start (from=start, the default: every\n"
	  "free entry at its value when the model was read, by load model\n"
	  "or as built in), so a fit gives the same result whatever came\n"
	  "before; from=current starts from the current values instead.\n"
	  "Takes the options of ga and refine, and starts= (independent GA\n"
	  "runs, default 32; they run in parallel, one a core, and the same\n"
	  "seed gives the same result whatever the number of threads),\n"
	  "screen_iter= (refine iterations for each start, default 1500) and\n"
	  "budget= (seconds: with starts=, a cap on launching them, default\n"
	  "60; alone, an anytime fit that launches starts until the time is\n"
	  "spent).  Then the best start is refined in full (max_iter=,\n"
	  "default 20000; a budget of S seconds raises it to 1000 S and the\n"
	  "refine's time limit to S).  So budget=S is not a hard limit: the\n"
	  "starts running at S seconds finish, and the full refine may take\n"
	  "up to S more; expect up to about 2 S in all.  A refine says\n"
	  "converged only at a stationary point, else what stopped it.\n"
	  "Reports how many starts ran, how many\n"
	  "came within 1 % of the best (counted only when the starts began\n"
	  "at the model's start) and how many of its cap the full\n"
	  "refine used, J per channel and whether the result is stable and\n"
	  "passive;\n"
	  "warns when it is not, and when the budget or the cap cut it.\n"
	  "Ctrl-C keeps the best start so far; the warning names each start\n"
	  "it cut (start k of N, in its ga or its refine), gives the J kept\n"
	  "and says which starts and whether the full refine did not run.\n"
	  "range=LO:HI (fit, ga, refine) fits those frequencies alone and\n"
	  "keeps them as the data set's range (see 'help range').\n"
	  "sets=A,B,...|all (fit, ga, refine) fits the model to those data\n"
	  "sets at once, from the current values, the entries 'per' marks\n"
	  "per set (see 'help per'); the GA's box and the refine are fit's,\n"
	  "and fit sets= runs its starts= (with screen_iter= and budget=) in\n"
	  "parallel on threads=, the same for any thread count.",
	  cmd_fitc, NULL, options_fit_keys, NULL,
	  CMD_CHANGES_MODELS | CMD_SHOWS_MOVED | CMD_LOGS_RESULT |
	  CMD_READS_DATA, NULL },
	{ "report", "report [all] [to FILE]", "standard errors, correlations, "
	  "identifiability, RSS, AICc, BIC",
	  "Standard errors come from the Jacobian at the current parameters\n"
	  "(variables scaled by their magnitude).  Directions the data cannot\n"
	  "determine are named with the entries they combine and the one to\n"
	  "freeze; their entries get no standard error.  report shows the\n"
	  "first 12 directions (6 entries each) and 10 strong correlations;\n"
	  "report all shows every one.  A warning says when the k free\n"
	  "variables (and the variance) come close to the n residuals: AICc\n"
	  "and the standard errors are unreliable when 2k > n and AICc is\n"
	  "meaningless (inf) when n - k - 1 <= 0.  Another warns, as eval\n"
	  "does, when the model peaks between the measured frequencies.  to\n"
	  "FILE writes a table instead: quantity, unit, value, std_error\n"
	  "(.csv commas, else tabs).  report sets=A,B,...|all reports the\n"
	  "joint fit of those data sets (help per): its chi2, n, k, AICc and\n"
	  "BIC and each joint variable (ENTRY@SET per set) with its standard\n"
	  "error.  Each mode's fn and zeta with intervals: 'poles\n"
	  "confidence=B'.", cmd_report, report_words, NULL,
	  cmd_to_word, CMD_READS_DATA, NULL },
	{ NULL }
};
