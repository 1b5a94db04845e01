/* cmd_diag.c - diagnose, extend, compare: what the fit gets wrong, and
 * which extended model explains the data better. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_report.h"
#include "cmd_diag_report.h"
#include "diagnose.h"
#include "export.h"
#include "fit.h"
#include "fitlog.h"
#include "objective.h"
#include "util.h"

/* diagnose ------------------------------------------------------------ */

/* Where diagnose's progress goes.  At a terminal it is one line that
 * each report rewrites (a carriage return, then clear to its end); in
 * batch mode a line when the stage changes, so a long diagnosis prints
 * a few lines, not one a GA round. */
typedef struct diag_progress {
	session *s;
	int tty;		/* rewrite one line on stderr */
	int shown;		/* something is on that line */
	char last[32];		/* batch: the stage last printed */
	double t0;
} diag_progress;

static int
on_diag_progress(const char *stage, int done, int total, void *ctx)
{
	diag_progress *p = ctx;
	const char *who = p->s->interactive ? "biodyn" : p->s->script;
	char what[96];

	if (p->s->quiet)
		return session_interrupted;
	if (strcmp(stage, "round") == 0)
		snprintf(what, sizeof what, "GA round %d, %d candidates",
		    done, total);
	else
		snprintf(what, sizeof what, "%s (%d)", stage, total);
	if (p->tty) {
		fprintf(stderr, "\r%s: diagnose: %s, %.0f s\033[K", who, what,
		    util_now() - p->t0);
		fflush(stderr);
		p->shown = 1;
	} else if (strcmp(stage, p->last) != 0) {
		fprintf(stderr, "%s: diagnose: %s\n", who, what);
		snprintf(p->last, sizeof p->last, "%s", stage);
	}
	return session_interrupted;
}

/* Clears the terminal's progress line. */
static void
diag_progress_done(diag_progress *p)
{
	if (p->shown)
		fprintf(stderr, "\r\033[K");
	p->shown = 0;
}

enum { D_KINDS, D_ITER, D_START, D_BLOCKS, D_AICC, D_BIC, D_CV, D_SHARE,
	D_THREADS, D_BUDGET, D_ROUNDS, D_BASE, D_SEED, D_CONF, D_N };

static const char *const diag_keys[] = {
	"kinds", "max_iter", "start_iter", "blocks", "aicc", "bic", "cv",
	"cv_share", "threads", "budget", "rounds", "base_starts", "seed",
	"confidence", NULL
};

static int
parse_kinds(session *s, const char *v, unsigned *kinds)
{
	char *buf = strdup(v), *w, *save = NULL;

	if (buf == NULL)
		return cmd_error(s, "out of memory");
	*kinds = 0;
	for (w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
		int k = extend_kind_find(w);

		if (k < 0) {
			cmd_error(s, "kinds: unknown cause '%s'", w);
			free(buf);
			return CMD_FAIL;
		}
		*kinds |= 1u << k;
	}
	free(buf);
	return CMD_OK;
}

static int
parse_diag_options(session *s, int argc, char **argv, diag_options *o,
    int *nconf)
{
	const char *v[D_N] = { NULL };
	double d;

	*o = diag_default_options();
	/* diagnose's fits keep the session's constraint but not its margin
	 * or resolved: under resolved its refits of a diagonal base fail in
	 * Ceres (invalid steps), so they stay as the paper's fits for now */
	o->constraint = s->constraint;
	o->threads = s->threads;
	o->seed = s->seed;
	if (cmd_parse_options(s, argc, argv, 1, diag_keys, v) != CMD_OK)
		return CMD_FAIL;
	if (v[D_KINDS] && parse_kinds(s, v[D_KINDS], &o->kinds) != CMD_OK)
		return CMD_FAIL;
	if (v[D_ITER]) {
		if (cmd_opt_whole(s, "max_iter", v[D_ITER], 1, 1e6, &d))
			return CMD_FAIL;
		o->max_iter = (int)d;
	}
	if (v[D_START]) {
		if (cmd_opt_whole(s, "start_iter", v[D_START], 1, 1e6, &d))
			return CMD_FAIL;
		o->start_iter = (int)d;
	}
	if (v[D_BLOCKS]) {
		if (cmd_opt_whole(s, "blocks", v[D_BLOCKS], 2, 50, &d))
			return CMD_FAIL;
		o->nblocks = (int)d;
	}
	if (v[D_AICC] && cmd_opt_number(s, "aicc", v[D_AICC], -1e6, 0,
	    &o->aicc_max))
		return CMD_FAIL;
	if (v[D_BIC] && cmd_opt_number(s, "bic", v[D_BIC], -1e6, 0,
	    &o->bic_max))
		return CMD_FAIL;
	if (v[D_CV] && cmd_opt_number(s, "cv", v[D_CV], -1, 1, &o->cv_min))
		return CMD_FAIL;
	if (v[D_SHARE] && cmd_opt_number(s, "cv_share", v[D_SHARE], 0, 1e6,
	    &o->cv_share))
		return CMD_FAIL;
	if (v[D_THREADS]) {
		if (cmd_opt_whole(s, "threads", v[D_THREADS], 0, 256, &d))
			return CMD_FAIL;
		o->threads = (int)d;
	}
	if (v[D_BUDGET] && cmd_opt_number(s, "budget", v[D_BUDGET], 0.1, 1e6,
	    &o->budget_s))
		return CMD_FAIL;
	if (v[D_ROUNDS]) {
		if (cmd_opt_whole(s, "rounds", v[D_ROUNDS], 1, 10000, &d))
			return CMD_FAIL;
		o->rounds = (int)d;
	}
	if (v[D_BASE]) {
		if (cmd_opt_whole(s, "base_starts", v[D_BASE], 1, 10000, &d))
			return CMD_FAIL;
		o->base_starts = (int)d;
	}
	if (v[D_SEED]) {
		if (cmd_opt_whole(s, "seed", v[D_SEED], 0, 4294967295.0, &d))
			return CMD_FAIL;
		o->seed = (unsigned long)d;
	}
	*nconf = 0;
	if (v[D_CONF]) {
		if (cmd_opt_whole(s, "confidence", v[D_CONF], 0, 10000, &d))
			return CMD_FAIL;
		*nconf = (int)d;
	}
	return CMD_OK;
}

/* One diagnosis of m with o and nconf resamples, printed, its verdict
 * line named vname and note (when not NULL) printed before it.  Returns
 * the diagnosis's status (BD_OK, BD_ERR_INTERRUPTED, or an error
 * reported with cmd_error). */
static int
diagnose_one(session *s, const model *m, const diag_options *o, int nconf,
    const char *vname, const char *note)
{
	diag_report *r;
	diag_work *w;
	bd_error err;
	char name[MODEL_NAME_MAX], head[512];
	diag_progress prog = { s, 0, 0, "", util_now() };
	diag_conf cf;
	int rc;

	prog.tty = s->interactive && isatty(STDERR_FILENO);
	r = calloc(1, sizeof *r);
	w = diag_alloc(o);
	if (r == NULL || w == NULL) {
		free(r);
		diag_free(w);
		cmd_error(s, "out of memory");
		return BD_ERR_NOMEM;
	}
	/* the stages of diagnose.h; Ctrl-C ends the rounds, and what was
	 * found is still compared */
	diag_set_progress(w, on_diag_progress, &prog, &session_interrupted);
	rc = diag_init(w, m, s->data, &err);
	while (rc == BD_OK)
		rc = diag_iterate(w, &err);
	if (rc == DIAG_DONE || rc == BD_ERR_INTERRUPTED)
		rc = diag_finish(w, r, &err);
	memset(&cf, 0, sizeof cf);
	if (rc == BD_OK && nconf > 0) {
		/* a confidence run cut by Ctrl-C keeps the verdict */
		on_diag_progress("confidence", 0, nconf, &prog);
		if (diag_confidence(w, r, nconf, &cf, &err) ==
		    BD_ERR_INTERRUPTED) {
			session_use_interrupt(s);
			cmd_warn(s, "confidence interrupted: %d of %d "
			    "resamples ran", cf.n, nconf);
		}
	}
	diag_progress_done(&prog);
	diag_free(w);
	if (rc == BD_ERR_INTERRUPTED)
		session_use_interrupt(s);
	if (rc != BD_OK && rc != BD_ERR_INTERRUPTED) {
		free(r);
		cmd_error(s, "%s", err.msg);
		return rc;
	}
	diag_print_residuals(r);
	diag_print_checks(r, m);
	diag_print_candidates(r);
	if (rc == BD_ERR_INTERRUPTED)
		cmd_warn(s, "interrupted: the comparison is incomplete");
	if (r->verdict >= 0) {
		const diag_candidate *c = &r->cand[r->verdict];

		diag_model_name(m->name, c->kind, name, sizeof name);
		if (cmd_keep_model(s, c->m, name) >= 0) {
			printf("kept the extended model as %s (see 'models', "
			    "'use %s', 'compare')\n", name, name);
			if (fitlog_add_model(s->fits, "diagnose", name, c->m,
			    s->data, s->jstar, &err) != BD_OK)
				cmd_warn(s, "%s; it is not logged", err.msg);
		}
	}
	printf("diagnose took %.1f s\n", r->time_s);
	printf("diagnose: %d GA round%s, to %.1f s; the refits and the "
	    "cross-validation took %.1f s", r->rounds, r->rounds == 1 ? "" :
	    "s", r->rounds_end_s, r->tail_s);
	if (r->tail_cut > 0)
		printf(" (the budget cut %d of their refits short; budget= "
		    "gives more time)", r->tail_cut);
	printf("\n");
	cmd_outcome_verdict(s, rc == BD_ERR_INTERRUPTED ? "interrupted" :
	    r->verdict >= 0 ? extend_kind_name(r->cand[r->verdict].kind) :
	    "none");
	diag_conf_outcome(s, &cf);
	cmd_outcome_seed(s, o->seed);
	/* the note goes just before the verdict line, after its reasons */
	snprintf(head, sizeof head, "%s%s%s", note != NULL ? note : "",
	    note != NULL ? "\n" : "", vname);
	diag_print_verdict(s, r, r->base_model, rc == BD_ERR_INTERRUPTED, &cf, head);
	diag_report_free(r);
	free(r);
	return rc;
}

/* On a base whose free entries the data do not determine, the base as
 * given is diagnosed with 0.3 of the budget, then the diagonal base
 * (off-diagonal entries 0 and frozen, refitted by the diagnosis's own
 * search) with what is left: its verdict is the one to read, and the
 * last line, and the only one confidence= tests. */
static int
cmd_diagnose(session *s, int argc, char **argv)
{
	const model *m = S_MODEL(s);
	diag_options o, o2;
	diag_flex fx;
	bd_error err;
	model *dm;
	char note[400];
	double t0 = util_now();
	int rc, nconf;

	if (s->data == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	if (parse_diag_options(s, argc, argv, &o, &nconf) != CMD_OK)
		return CMD_FAIL;
	if (diag_base_flex(m, s->data, o.constraint, &fx, &err) != BD_OK ||
	    !fx.flexible) {
		rc = diagnose_one(s, m, &o, nconf, "verdict", NULL);
		return rc == BD_OK ? CMD_OK : CMD_FAIL;
	}
	if ((dm = malloc(sizeof *dm)) == NULL)
		return cmd_error(s, "out of memory");
	diag_flex_print(&fx, note, sizeof note);
	o2 = o;
	o.budget_s *= 0.3;
	rc = diagnose_one(s, m, &o, 0, "verdict on the base as given", NULL);
	if (rc == BD_OK) {
		diag_diagonal_base(m, dm);
		snprintf(dm->name, sizeof dm->name, "%.*s-diag",
		    MODEL_NAME_MAX - 6, m->name);
		o2.budget_s = fmax(0.1, o2.budget_s - (util_now() - t0));
		printf("the diagonal base (off-diagonal entries 0 and frozen), "
		    "refitted and diagnosed:\n");
		rc = diagnose_one(s, dm, &o2, nconf, "verdict", note);
	}
	free(dm);
	return rc == BD_OK ? CMD_OK : CMD_FAIL;
}

/* extend -------------------------------------------------------------- */

static int
parse_conns(session *s, const model *m, int argc, char **argv, int first,
    int *conns)
{
	int i;
	long v;

	for (i = first; i < argc; i++) {
		if (util_parse_long(argv[i], 1, m->nconn, &v) != BD_OK) {
			cmd_error(s, "%s: expected a connection number 1..%d",
			    argv[i], m->nconn);
			return -1;
		}
		conns[i - first] = (int)v - 1;
	}
	return argc - first;
}

static int
ext_number(session *s, const char *what, const char *v, double *out)
{
	if (util_parse_double(v, out) != BD_OK)
		return cmd_error(s, "%s: '%s' is not a number", what, v);
	return CMD_OK;
}

/* ext_number, and positive and finite: each argument named. */
static int
ext_positive(session *s, const char *what, const char *v, double *out)
{
	if (ext_number(s, what, v, out) != CMD_OK)
		return CMD_FAIL;
	if (!(*out > 0) || !isfinite(*out))
		return cmd_error(s, "%s %s: must be positive and finite", what,
		    v);
	return CMD_OK;
}

/* Applies extension kind with its arguments argv[2..] to m. */
static int
apply_extension(session *s, model *m, int kind, int argc, char **argv,
    extend_result *er, bd_error *err)
{
	int conns[MODEL_MAX_CONN], n;
	double a, b, c = 0.2;

	switch (kind) {
	case EXT_MISSING_SEGMENT: {
		int att;

		if (argc < 5 || argc > 6)
			return cmd_usage(s, cmd_find("extend"));
		att = model_find_node(m, argv[2]);
		if (att == -100)
			return cmd_error(s, "no segment '%s'", argv[2]);
		if (ext_positive(s, "MASS", argv[3], &a) ||
		    ext_positive(s, "F_HZ", argv[4], &b) ||
		    (argc == 6 && ext_positive(s, "ZETA (the damping ratio)",
		    argv[5], &c)))
			return CMD_FAIL;
		if (!(extend_segment_k(b, a) > 0) ||
		    !isfinite(extend_segment_k(b, a)))
			return cmd_error(s, "MASS %s and F_HZ %s give a "
			    "stiffness of %g N/m, not a positive finite one",
			    argv[3], argv[4], extend_segment_k(b, a));
		n = extend_segment(m, att, a, extend_segment_k(b, a),
		    extend_segment_c(c, extend_segment_k(b, a), a), NULL, er,
		    err);
		break;
	}
	case EXT_MASS_MISMATCH:
		if (argc > 3)
			return cmd_usage(s, cmd_find("extend"));
		if (argc == 3) {
			if (ext_number(s, "FACTOR", argv[2], &a))
				return CMD_FAIL;
			n = extend_mass_scale(m, a, er, err);
		} else
			n = extend_free_masses(m, er, err);
		break;
	case EXT_SENSOR_RESONANCE: {
		int ch;

		if (argc < 4 || argc > 5)
			return cmd_usage(s, cmd_find("extend"));
		ch = channel_find(argv[2]);
		if (ch < 0)
			return cmd_error(s, "no channel '%s'", argv[2]);
		c = 0.1;
		if (ext_number(s, "F_HZ", argv[3], &a) ||
		    (argc == 5 && ext_number(s, "ZETA", argv[4], &c)))
			return CMD_FAIL;
		n = extend_sensor(m, ch, a, c, er, err);
		break;
	}
	case EXT_HYSTERETIC_DAMPING:
	case EXT_AXIS_COUPLING:
		n = parse_conns(s, m, argc, argv, 2, conns);
		if (n < 0)
			return CMD_FAIL;
		n = kind == EXT_AXIS_COUPLING ? extend_coupling(m,
		    n ? conns : NULL, n, er, err) : extend_hysteretic(m,
		    n ? conns : NULL, n, 0.1, er, err);
		break;
	case EXT_ROTATION: {
		int conn, ax, tilt = argc > 4 && strcmp(argv[argc - 1],
		    "tilt") == 0;

		if (argc < 4 || argc - tilt > 5)
			return cmd_usage(s, cmd_find("extend"));
		if (parse_conns(s, m, 3, argv, 2, &conn) != 1)
			return CMD_FAIL;
		ax = rot_axis_find(argv[3]);
		if (ax < 0)
			return cmd_error(s, "no rotation axis '%s' (pitch, roll)",
			    argv[3]);
		a = EXTEND_ROT_HZ0;
		if (argc - tilt == 5 && ext_positive(s, "F_HZ", argv[4], &a))
			return CMD_FAIL;
		n = extend_rotation(m, conn, ax, a, EXTEND_ROT_H0,
		    EXTEND_ROT_SENSOR_H0, tilt, er, err);
		break;
	}
	case EXT_SEAT_CUSHION:
		if (argc != 4)
			return cmd_usage(s, cmd_find("extend"));
		if (ext_number(s, "K", argv[2], &a) ||
		    ext_number(s, "C", argv[3], &b))
			return CMD_FAIL;
		n = extend_cushion(m, a, b, er, err);
		break;
	default:
		return cmd_usage(s, cmd_find("extend"));
	}
	if (n != BD_OK)
		return cmd_error(s, "extend %s: %s", argv[1], err->msg);
	return CMD_OK;
}

static int
cmd_extend(session *s, int argc, char **argv)
{
	model *m;
	extend_result er;
	bd_error err;
	char name[MODEL_NAME_MAX], pn[64];
	int kind, i;

	if (argc < 2)
		return cmd_usage(s, cmd_find("extend"));
	kind = extend_kind_find(argv[1]);
	if (kind < 0)
		return cmd_error(s, "unknown extension '%s' (missing-segment, "
		    "mass-mismatch, sensor-resonance, hysteretic-damping, "
		    "seat-cushion, axis-coupling, rotation)", argv[1]);
	m = malloc(sizeof *m);
	if (m == NULL)
		return cmd_error(s, "out of memory");
	memcpy(m, S_MODEL(s), sizeof *m);
	if (apply_extension(s, m, kind, argc, argv, &er, &err) != CMD_OK) {
		free(m);
		return CMD_FAIL;
	}
	diag_model_name(S_MODEL(s)->name, kind, name, sizeof name);
	i = cmd_keep_model(s, m, name);
	if (i >= 0) {
		s->cur = i;
		printf("model %s: %s; total mass %.4g kg; new or thawed:",
		    name, extend_describe(kind), er.total_mass);
		for (i = 0; i < er.npar; i++)
			printf(" %s", model_param_name(m, er.par[i], pn,
			    sizeof pn));
		printf("\n");
	}
	free(m);
	return i >= 0 ? CMD_OK : CMD_FAIL;
}

/* compare ------------------------------------------------------------- */

/* Prints the compare row of m, or adds it to x when x is not NULL. */
static int
compare_one(session *s, const model *m, export_table *x)
{
	response_ws *ws = response_alloc(m, s->data->n);
	objective_result r;
	residual_ic ic;
	bd_error err;
	int ch;

	if (ws == NULL)
		return cmd_error(s, "out of memory");
	if (objective_eval(m, NULL, s->data, s->jstar, &r, ws) != BD_OK) {
		response_free(ws);
		if (x != NULL)
			cmd_compare_row(x, s->data, m->name, NULL, 0, 0, 0, 0);
		else
			printf("%-28s cannot be evaluated (singular)\n",
			    m->name);
		return CMD_OK;
	}
	response_free(ws);
	if (residual_criteria(m, s->data, s->constraint, s->objective, 0,
	    &ic, &err) != BD_OK)
		return cmd_error(s, "%s: %s", m->name, err.msg);
	if (x != NULL) {
		cmd_compare_row(x, s->data, m->name, &r, ic.chi2, ic.aicc,
		    ic.bic, ic.k - 1);
		return CMD_OK;
	}
	printf("%-24s", m->name);
	for (ch = 0; ch < CH_COUNT; ch++)
		if (r.have[ch])
			printf(" %10.4g", r.J[ch]);
	printf(" %10.4g %10.2f %10.2f %5d\n", ic.chi2, ic.aicc, ic.bic,
	    ic.k - 1);
	return CMD_OK;
}

static int
cmd_compare(session *s, int argc, char **argv)
{
	export_table x;
	const char *to;
	int i, ch;

	if (cmd_take_to(s, &argc, argv, &to) != CMD_OK)
		return CMD_FAIL;
	if (s->data == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	for (i = 1; i < argc; i++)
		if (session_find_model(s, argv[i]) < 0)
			return cmd_error(s, "no model '%s' (see 'models')",
			    argv[i]);
	if (to != NULL) {	/* a table instead (cmd_eval.c) */
		if (cmd_compare_open(s, &x, to) != CMD_OK)
			return CMD_FAIL;
		for (i = 0; i < (argc == 1 ? s->nmodels : argc - 1); i++)
			compare_one(s, s->models[argc == 1 ? i :
			    session_find_model(s, argv[i + 1])], &x);
		return cmd_compare_commit(s, &x, to);
	}
	printf("%-24s", "model");
	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(s->data, ch) > 0)
			printf(" %10s", channel_name(ch));
	printf(" %10s %10s %10s %5s\n", "RSS", "AICc", "BIC", "free");
	if (argc == 1)
		for (i = 0; i < s->nmodels; i++)
			compare_one(s, s->models[i], NULL);
	for (i = 1; i < argc; i++)
		compare_one(s, s->models[session_find_model(s, argv[i])], NULL);
	return CMD_OK;
}

static const char *const extend_words[] = {
	"missing-segment", "mass-mismatch", "sensor-resonance",
	"hysteretic-damping", "seat-cushion", "axis-coupling", "rotation",
	NULL
};

static const cmd_sub extend_subs[] = {
	{ "sensor-resonance", CMD_ARG1(ARG_CHANNEL) }, { NULL, 0 }
};

const cmd cmd_table_diag[] = {
	{ "diagnose", "diagnose [budget=S] [rounds=N] [confidence=B] [k=v...]",
	  "what the fit gets wrong, and which extension explains it",
	  "Analyses the residuals of the current model per channel (noise\n"
	  "from _sd columns, else estimated from the measured values alone),\n"
	  "checks poles, passivity, bounds and identifiability, then searches\n"
	  "the base (base_starts=, default 8) and every candidate extension\n"
	  "globally in noise units: from the base optimum with the extension\n"
	  "switched off, from a grid over its frequency, mass or factor, and\n"
	  "from GA starts in rounds while budget= lasts (seconds for the whole\n"
	  "diagnosis, default 90, within which the last refits are cut short\n"
	  "where they must be; rounds=N runs exactly N rounds and cuts\n"
	  "nothing, for a result that does not depend on the machine's\n"
	  "speed).  A cause is named\n"
	  "only when dAICc < aicc (-10), dBIC < bic (-10) and the gain on\n"
	  "held-out frequencies (every fifth, blocks= folds) exceeds cv (0.1)\n"
	  "or, in noise units, is at least cv_share (0.25) of the gain on\n"
	  "the fitted ones.\n"
	  "The chosen model is kept as BASE+CAUSE.\n"
	  "confidence=B refits the verdict and its nearest rival on B data\n"
	  "sets drawn from the fitted model with the noise, says in how many\n"
	  "the same cause wins (same_cause=S/N) and gives 95 % intervals of\n"
	  "its key values (freq_hz_ci=, mass_kg_ci=, mass_factor_ci=).  On a\n"
	  "base whose free entries the data do not determine (all 108 free)\n"
	  "it says so, also diagnoses the diagonal base, and says to read its\n"
	  "verdict, the last line.\n"
	  "Other options: kinds=K,K... base_starts=N max_iter=N start_iter=N\n"
	  "blocks=N aicc=D bic=D cv=G cv_share=S seed=N threads=N\n"
	  "confidence=B.\n"
	  "Last line: verdict: CAUSE delta_aicc=D cv_gain=G ..., or after\n"
	  "Ctrl-C verdict: interrupted best=CAUSE ...",
	  cmd_diagnose, NULL, diag_keys, NULL,
	  CMD_CHANGES_MODELS | CMD_LOGS_RESULT | CMD_READS_DATA, NULL },
	{ "extend", "extend KIND [ARGS...]",
	  "extend the current model into a new model BASE+KIND",
	  "extend missing-segment ATTACH MASS F_HZ [ZETA]\n"
	  "extend mass-mismatch [FACTOR]   (no FACTOR: free the masses)\n"
	  "extend sensor-resonance CHANNEL F_HZ [ZETA]\n"
	  "extend hysteretic-damping [CONN...]\n"
	  "extend seat-cushion K C\n"
	  "extend axis-coupling [CONN...]\n"
	  "extend rotation CONN pitch|roll [F_HZ] [tilt]   (the `to` segment\n"
	  "  of CONN; Kr, Cr, h.SEG and for the head h.sensor free; tilt:\n"
	  "  count the head sensor's tilt)\n"
	  "The new model becomes current.",
	  cmd_extend, extend_words, NULL, NULL,
	  CMD_CHANGES_MODELS, extend_subs },
	{ "compare", "compare [MODEL...] [to FILE]",
	  "J per channel, RSS, AICc, BIC and free parameters of models",
	  "Without names, every model of the session.  RSS is the chi2 of\n"
	  "the objective (noise units under noise and weighted, the sum of\n"
	  "J_i under sum) over the measured values; free counts the\n"
	  "variables of the constraint, and AICc and BIC use k = free + 1,\n"
	  "as report and diagnose do.  to FILE writes the same as a table\n"
	  "(.csv commas, else tabs).",
	  cmd_compare, NULL, NULL, cmd_to_word,
	  CMD_ARGS(ARG_MODEL) | CMD_READS_DATA, NULL },
	{ NULL }
};
