/* cmd_eval.c - eval, poles and export: how good and how physical a model
 * is, on screen and as tables for R and pandas (export.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "curves.h"
#include "export.h"
#include "fit.h"
#include "objective.h"
#include "poles.h"
#include "poles_ci.h"
#include "response.h"
#include "response_check.h"

/* Evaluates the current model against the data into r.  Reports errors
 * and returns CMD_FAIL; a singular system is reported as a warning. */
int
cmd_objective(session *s, objective_result *r)
{
	response_ws *ws;
	int rc;

	if (s->data == NULL)
		return cmd_error(s, "no data loaded (use 'load data FILE')");
	ws = response_alloc(S_MODEL(s), s->data->n);
	if (ws == NULL)
		return cmd_error(s, "out of memory");
	rc = objective_eval(S_MODEL(s), NULL, s->data, s->jstar, r, ws);
	response_free(ws);
	if (rc == BD_ERR_SINGULAR) {
		cmd_warn(s, "the system is singular at a data frequency");
		return CMD_OK;
	}
	if (rc != BD_OK)
		return cmd_error(s, "eval: %s", bd_strerror(rc));
	return CMD_OK;
}

/* eval check: J of the long-double reference solve, and how far the
 * engine's moduli are from it. */
static int
eval_reference(session *s)
{
	const table *t = s->data;
	const model *m = S_MODEL(s);
	double *out = malloc(sizeof *out * (size_t)(CH_COUNT * t->n + 1));
	objective_result J;
	response_accuracy acc;
	response_ws *ws = response_alloc(m, t->n);
	unsigned mask = data_channels(t);
	int ch, rc;

	if (out == NULL || ws == NULL) {
		free(out);
		response_free(ws);
		return cmd_error(s, "out of memory");
	}
	rc = response_reference(m, NULL, t->freq, t->n, out);
	if (rc == BD_OK)
		rc = response_check(m, NULL, t->freq, t->n, mask, ws, &acc);
	response_free(ws);
	if (rc == BD_OK)	/* eqs. 16-21 on the reference moduli */
		rc = objective_of_values(t, out, NULL, NULL, &J);
	free(out);
	if (rc != BD_OK)
		return cmd_error(s, "eval check: %s", bd_strerror(rc));
	for (ch = 0; ch < CH_COUNT; ch++)
		if (J.have[ch])
			printf("reference J %s %.10g\n", channel_name(ch),
			    J.J[ch]);
	printf("reference J total %.10g\n", J.total);
	printf("accuracy: worst relative difference %.3g (%s at %g Hz), "
	    "%d of %d frequencies above %g\n", acc.worst_rel,
	    channel_name(acc.worst_ch), acc.worst_freq, acc.nbad, t->n,
	    RESPONSE_CHECK_RTOL);
	return CMD_OK;
}

static int
cmd_eval(session *s, int argc, char **argv)
{
	objective_result r;
	int ch, check = argc == 2 && strcmp(argv[1], "check") == 0;

	if (argc != 1 && !check)
		return cmd_usage(s, cmd_find("eval"));
	if (cmd_objective(s, &r) != CMD_OK)
		return CMD_FAIL;
	if (!check) {
		cmd_check_accuracy(s, S_MODEL(s));
		cmd_check_peaks(s, S_MODEL(s));
	}
	cmd_print_J(&r);
	/* An infinite J (an overflow, a singular system, a subnormal J_i*)
	 * is no result: the command fails, after showing which J (W5). */
	for (ch = 0; ch < CH_COUNT; ch++)
		if (r.have[ch] && !isfinite(r.J[ch]))
			return cmd_error(s, "eval: J %s is %g: no finite "
			    "objective", channel_name(ch), r.J[ch]);
	if (!isfinite(r.total) || (!isnan(r.global) && !isfinite(r.global)))
		return cmd_error(s, "eval: J %s is %g: no finite objective",
		    isfinite(r.total) ? "global" : "total",
		    isfinite(r.total) ? r.global : r.total);
	return check ? eval_reference(s) : CMD_OK;
}

/* The damping ratio of eigenvalue re + i im; 0 (not -0) on the axis. */
static double
zeta_of(double re, double im)
{
	double w = hypot(re, im);

	return w > 0 ? 0.0 - re / w : 0.0;
}

/* Writes every eigenvalue of r as a row of path, in the columns that
 * poles prints: re, im (rad/s), fn_hz (undamped, |lambda| / 2 pi, the one
 * papers quote), zeta, fd_hz (damped, |im| / 2 pi) and stability.  Prints
 * "poles: wrote FILE". */
static int
write_poles(session *s, const poles_report *r, const char *path)
{
	static const char *const head[] = { "re_rad_s", "im_rad_s", "fn_hz",
	    "zeta", "fd_hz", "stability" };
	export_table t;
	bd_error err;
	int i;

	if (export_open(&t, path, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	export_header(&t, head, 6);
	for (i = 0; i < r->n; i++) {
		double re = r->re[i], im = r->im[i];

		export_num(&t, re);
		export_num(&t, im);
		export_num(&t, hypot(re, im) / (2 * M_PI));
		export_num(&t, zeta_of(re, im));
		export_num(&t, fabs(im) / (2 * M_PI));
		export_text(&t, re > 0.0 ? "unstable" : re == 0.0 ? "marginal" :
		    "stable");
		export_end_row(&t);
	}
	if (export_commit(&t, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	printf("poles: wrote %s (%d eigenvalues)\n", path, r->n);
	return CMD_OK;
}

static const char *const eval_words[] = { "check", NULL };

/* An interval lo..hi as %.4g, or "-" when it is undefined. */
static const char *
interval_text(double lo, double hi, char *buf, size_t size)
{
	if (isnan(lo) || isnan(hi))
		snprintf(buf, size, "-");
	else
		snprintf(buf, size, "%.4g..%.4g", lo, hi);
	return buf;
}

/* poles confidence=B: each mode's fn and zeta with its resampled and its
 * local 95 % interval (poles_ci.h), and what the marks mean. */
static int
poles_confidence(session *s, int nb)
{
	poles_ci_options o = poles_ci_default_options();
	poles_ci_report *r;
	bd_error err;
	char a[64], b[64], c[64], d[64];
	int i, rc, untrusted = 0, unmatched = 0;

	o.nb = nb;
	o.constraint = s->constraint;
	o.objective = s->objective;
	o.margin = s->margin;
	o.resolved = s->resolved;
	o.jstar = s->jstar;
	o.seed = s->seed;
	o.threads = s->threads;
	r = malloc(sizeof *r);
	if (r == NULL)
		return cmd_error(s, "out of memory");
	if (s->nsets > 1)
		printf("data set %s\n", session_data_name(s));
	rc = poles_ci_compute(S_MODEL(s), s->data, &o, &session_interrupted,
	    r, &err);
	if (rc == BD_ERR_INTERRUPTED) {
		session_use_interrupt(s);
		cmd_warn(s, "poles: confidence interrupted: %d of %d resamples "
		    "ran", r->nran, nb);
	} else if (rc != BD_OK) {
		free(r);
		return cmd_error(s, "poles: %s", err.msg);
	}
	printf("confidence: %d of %d data sets drawn from the model with the "
	    "data's noise, each refitted from it (%.1f s)\n", r->nran, nb,
	    r->time_s);
	printf("%10s %-19s %-19s %8s %-17s %-17s %s\n", "fn (Hz)",
	    "95% resampled", "95% local", "zeta", "95% resampled",
	    "95% local", "matched");
	for (i = 0; i < r->nmode; i++) {
		const poles_ci_mode *md = &r->mode[i];
		int bad = r->nran > 0 && !md->local_trust &&
		    !isnan(md->fn_se) && !isnan(md->fn_lo);

		printf("%10.4g %-19s %-19s %8.3g %-17s %-17s %d/%d%s%s\n",
		    md->fn, interval_text(md->fn_lo, md->fn_hi, a, sizeof a),
		    interval_text(md->fn - POLES_CI_Z * md->fn_se, md->fn +
		    POLES_CI_Z * md->fn_se, b, sizeof b), md->zeta,
		    interval_text(md->zeta_lo, md->zeta_hi, c, sizeof c),
		    interval_text(md->zeta - POLES_CI_Z * md->zeta_se,
		    md->zeta + POLES_CI_Z * md->zeta_se, d, sizeof d), md->n,
		    r->nran, md->n < r->nran ? "  unmatched in some" : "",
		    bad ? "  local untrusted" : "");
		untrusted += bad;
		unmatched += md->n < r->nran;
	}
	printf("(resampled: 2.5 and 97.5 %% quantiles over the resamples in "
	    "which the mode was matched; local: +-1.96 standard errors from "
	    "the fit's covariance, as report computes it%s)\n", r->local ?
	    "" : ", which could not be had");
	if (r->left_out != 0) {
		printf("(left out of the resamples, their noise unknown: no sd "
		    "column, and too few or only zero values:");
		for (i = 0; i < CH_COUNT; i++)
			if (r->left_out & (1u << i))
				printf(" %s", channel_name(i));
		printf(")\n");
	}
	if (unmatched > 0)
		printf("(%d %s could not be matched to a mode of the refit in "
		    "some resamples: the interval is over those matched)\n",
		    unmatched, unmatched == 1 ? "mode" : "modes");
	if (untrusted > 0)
		printf("(%d %s: the local interval disagrees with the resampled "
		    "one, more than twice or less than half as wide or off "
		    "its middle: the local one is not to be trusted)\n",
		    untrusted, untrusted == 1 ? "mode is local untrusted" :
		    "modes are local untrusted");
	free(r);
	return CMD_OK;
}

static int
cmd_poles(session *s, int argc, char **argv)
{
	const model *m = S_MODEL(s);
	poles_report *r;
	bd_error err;
	const char *to = NULL;
	int i, all = 0, nb = 0;

	if (cmd_take_to(s, &argc, argv, &to) != CMD_OK)
		return CMD_FAIL;
	for (i = 1; i < argc; i++) {
		double v;

		if (strcmp(argv[i], "all") == 0 && !all)
			all = 1;
		else if (strncmp(argv[i], "confidence=", 11) == 0 && nb == 0) {
			if (cmd_opt_whole(s, "confidence", argv[i] + 11, 2,
			    10000, &v) != CMD_OK)
				return CMD_FAIL;
			nb = (int)v;
		} else
			return cmd_usage(s, cmd_find("poles"));
	}
	if (nb > 0 && to != NULL)
		return cmd_error(s, "poles: confidence= prints its intervals; "
		    "it cannot go with 'to FILE'");
	if (nb > 0 && s->data == NULL)
		return cmd_error(s, "poles: confidence=%d needs the data the "
		    "model was fitted to (use 'load data FILE')", nb);
	r = malloc(sizeof *r);
	if (r == NULL)
		return cmd_error(s, "out of memory");
	if (poles_compute(m, NULL, r, &err) != BD_OK) {
		free(r);
		return cmd_error(s, "%s", err.msg);
	}
	if (to != NULL) {
		int rc = write_poles(s, r, to);

		if (rc == CMD_OK)
			printf("passive: %s\nstable: %s\n", r->passive ? "yes" :
			    "no", r->stable ? "yes" : "no");
		free(r);
		return rc;
	}
	/* fn = |lambda| / 2 pi is the undamped natural frequency papers
	 * quote; fd = |im| / 2 pi the damped one. */
	printf("%-24s %10s %8s %10s\n", "eigenvalue (rad/s)", "fn (Hz)",
	    "zeta", "fd (Hz)");
	for (i = 0; i < r->n; i++) {
		double re = r->re[i], im = r->im[i];

		/* Conjugate pairs: show the one with im > 0 unless asked. */
		if (!all && im < 0.0)
			continue;
		printf("%11.4g %+11.4gi %10.4g %8.3g %10.4g%s\n", re, im,
		    hypot(re, im) / (2 * M_PI), zeta_of(re, im),
		    fabs(im) / (2 * M_PI),
		    re > 0.0 ? "  unstable" : re == 0.0 ? "  marginal" : "");
	}
	for (i = 0; i < m->nconn; i++)
		if (!r->k_symmetric[i] || !r->k_psd[i] || !r->c_symmetric[i] ||
		    !r->c_psd[i])
			printf("connection %d (%s->%s):%s%s%s%s\n", i + 1,
			    model_node_name(m, m->conn[i].from),
			    model_node_name(m, m->conn[i].to),
			    r->k_symmetric[i] ? "" : " K asymmetric",
			    r->k_psd[i] ? "" : " K not PSD",
			    r->c_symmetric[i] ? "" : " C asymmetric",
			    r->c_psd[i] ? "" : " C not PSD");
	cmd_print_unconstrained(m, r);
	if (nb > 0 && poles_confidence(s, nb) != CMD_OK) {
		free(r);
		return CMD_FAIL;
	}
	printf("passive: %s\n", r->passive ? "yes" : "no");
	/* The verdict stands alone on the last line (the scripting
	 * contract); its reasons come on the line before. */
	if (r->n == 0)
		printf("(no connection reaches any degree of freedom: every "
		    "mode is a rigid-body mode at 0 rad/s, which neither "
		    "decays nor grows)\n");
	else if (r->stable && r->certified && r->nmarginal)
		printf("(passive, K and C positive definite: stable by theorem; "
		    "%d slow modes are below the solver's resolution)\n",
		    r->nmarginal);
	else if (!r->stable && r->nunstable == 0 && r->nmarginal > 0)
		printf("(not shown stable: %d on the imaginary axis within the "
		    "solver's resolution, none growing)\n", r->nmarginal);
	else if (!r->stable)
		printf("(%d unstable, %d marginal eigenvalues)\n", r->nunstable,
		    r->nmarginal);
	printf("stable: %s\n", r->stable ? "yes" : "no");
	free(r);
	return CMD_OK;
}

/* export ---------------------------------------------------------- */

/* The rows of an export: the data's frequencies and, with grid > 0,
 * grid frequencies evenly spaced over the data's span (0.5-20 Hz without
 * data), merged in order.  Stores in *row the data row of each frequency
 * or -1.  Returns the malloc'd frequencies and their count in *n, or
 * NULL when out of memory. */
static double *
export_freqs(const table *t, long grid, int **row, int *n)
{
	int nd = t != NULL ? t->n : 0, i = 0, k = 0;
	double lo, hi, *fg = malloc(((size_t)grid + 1) * sizeof *fg);
	double *f = malloc(((size_t)nd + (size_t)grid + 1) * sizeof *f);
	long g = 0;

	*row = malloc(((size_t)nd + (size_t)grid + 1) * sizeof **row);
	if (f == NULL || *row == NULL || fg == NULL) {
		free(f);
		free(*row);
		free(fg);
		return NULL;
	}
	curves_span(t, 0, &lo, &hi);
	if (grid > 0)
		curves_grid(CURVES_LINEAR, lo, hi, (int)grid, fg);
	while (i < nd || g < grid) {
		double x = g < grid ? fg[g] : INFINITY;

		if (i < nd && t->freq[i] <= x) {
			if (fabs(t->freq[i] - x) <= 1e-12 * x)
				g++;	/* the same frequency once */
			f[k] = t->freq[i];
			(*row)[k++] = i++;
		} else {
			f[k] = x;
			(*row)[k++] = -1;
			g++;
		}
	}
	free(fg);
	*n = k;
	return f;
}

/* What an export writes. */
typedef struct export_req {
	const char *path;
	long grid;		/* grid=N, 0 for none */
	int measured, residuals;
	int phase;		/* phase columns: asked, or the data have them */
} export_req;

/* The columns of measured channel ch of t that an export of r writes:
 * their name suffixes into suf and the table column each copies into
 * col, or NULL for a residual (of the modulus, or of the phase when its
 * suffix is "_phase_residual"); returns how many. */
static const char phase_residual[] = "_phase_residual";

static int
export_measured(const export_req *r, const table *t, int ch,
    const char **suf, const double **col)
{
	int n = 0, ph = r->phase && t->ph[ch] != NULL;

	if (r->measured) {
		suf[n] = "_measured";
		col[n++] = t->val[ch];
		if (t->sd[ch] != NULL) {
			suf[n] = "_measured_sd";
			col[n++] = t->sd[ch];
		}
		if (ph) {
			suf[n] = "_measured_phase";
			col[n++] = t->ph[ch];
		}
		if (ph && t->ph_sd[ch] != NULL) {
			suf[n] = "_measured_phase_sd";
			col[n++] = t->ph_sd[ch];
		}
	}
	if (r->residuals) {
		suf[n] = "_residual";
		col[n++] = NULL;
		if (ph) {
			suf[n] = phase_residual;
			col[n++] = NULL;
		}
	}
	return n;
}

/* Writes the export of r: model responses at f (out, CH_COUNT x n; ph,
 * the phases in radians, when r asks for phase columns), and the
 * measured values and residuals of the data rows.  Phases are in
 * degrees, as in a data table; a phase residual is measured minus
 * model, wrapped to (-180, 180]. */
static int
write_export(session *s, const export_req *r, const double *f,
    const int *row, int n, const double *out, const double *ph)
{
	const table *t = s->data;
	char names[9 * CH_COUNT + 1][40];
	const char *head[9 * CH_COUNT + 1], *suf[6];
	const double *col[6];
	export_table x;
	bd_error err;
	int ch, k, j, nh = 0, nm;

	snprintf(names[nh++], sizeof names[0], "freq_hz");
	for (ch = 0; ch < CH_COUNT; ch++)
		snprintf(names[nh++], sizeof names[0], "%s", channel_name(ch));
	for (ch = 0; ch < CH_COUNT && r->phase; ch++)
		snprintf(names[nh++], sizeof names[0], "%s_phase",
		    channel_name(ch));
	for (ch = 0; ch < CH_COUNT && t != NULL; ch++) {
		if (table_count(t, ch) == 0)
			continue;
		nm = export_measured(r, t, ch, suf, col);
		for (j = 0; j < nm; j++)
			snprintf(names[nh++], sizeof names[0], "%s%s",
			    channel_name(ch), suf[j]);
	}
	for (k = 0; k < nh; k++)
		head[k] = names[k];
	cmd_warn_replaces_data(s, r->path);
	if (export_open(&x, r->path, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	export_header(&x, head, nh);
	for (k = 0; k < n; k++) {
		int i = row[k];

		export_num(&x, f[k]);
		for (ch = 0; ch < CH_COUNT; ch++)
			export_num(&x, out[(size_t)ch * n + k]);
		for (ch = 0; ch < CH_COUNT && r->phase; ch++)
			export_num(&x, ph[(size_t)ch * n + k] * (180.0 / M_PI));
		for (ch = 0; ch < CH_COUNT && t != NULL; ch++) {
			if (table_count(t, ch) == 0)
				continue;
			nm = export_measured(r, t, ch, suf, col);
			for (j = 0; j < nm; j++) {
				double v = NAN;

				if (i >= 0 && col[j] != NULL)
					v = col[j][i];
				else if (i >= 0 && suf[j] != phase_residual)
					v = t->val[ch][i] - out[(size_t)ch * n + k];
				else if (i >= 0)
					v = util_wrap_angle(t->ph[ch][i] *
					    (M_PI / 180.0) - ph[(size_t)ch * n +
					    k]) * (180.0 / M_PI);
				export_num(&x, v);
			}
		}
		export_end_row(&x);
	}
	if (export_commit(&x, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	return CMD_OK;
}

/* Reads the words after "export model FILE". */
static int
parse_export(session *s, int argc, char **argv, export_req *r)
{
	int i;

	memset(r, 0, sizeof *r);
	if (argc < 3 || strcmp(argv[1], "model") != 0)
		return cmd_usage(s, cmd_find("export"));
	r->path = argv[2];
	for (i = 3; i < argc; i++) {
		if (strcmp(argv[i], "measured") == 0)
			r->measured = 1;
		else if (strcmp(argv[i], "phase") == 0)
			r->phase = 1;
		else if (strcmp(argv[i], "residuals") == 0)
			r->residuals = 1;
		else if (strncmp(argv[i], "grid=", 5) == 0) {
			double n;

			if (cmd_opt_whole(s, "grid", argv[i] + 5, 2, 1000000,
			    &n) != CMD_OK)
				return CMD_FAIL;
			r->grid = (long)n;
		} else
			return cmd_error(s, "export model: unexpected word '%s' "
			    "(expected grid=N, measured, residuals or phase)",
			    argv[i]);
	}
	r->phase |= s->data != NULL && table_has_phase(s->data);
	if (s->data == NULL && (r->measured || r->residuals))
		return cmd_error(s, "export model: %s needs data (use 'load "
		    "data FILE')", r->measured ? "measured" : "residuals");
	if (s->data == NULL && r->grid == 0)
		return cmd_error(s, "export model: no data loaded (the model is "
		    "written at the data's frequencies; give grid=N for N "
		    "frequencies from 0.5 to 20 Hz)");
	return CMD_OK;
}

static int
cmd_export(session *s, int argc, char **argv)
{
	const model *m = S_MODEL(s);
	export_req r;
	response_ws *ws = NULL;
	double *f, *out = NULL, *ph = NULL;
	int *row = NULL, n = 0, rc;

	if (parse_export(s, argc, argv, &r) != CMD_OK)
		return CMD_FAIL;
	f = export_freqs(s->data, r.grid, &row, &n);
	if (f != NULL) {
		ws = response_alloc(m, n);
		out = malloc(sizeof *out * CH_COUNT * (size_t)n);
		ph = malloc(sizeof *ph * CH_COUNT * (size_t)n);
	}
	if (f == NULL || ws == NULL || out == NULL || ph == NULL) {
		rc = cmd_error(s, "out of memory");
		goto done;
	}
	rc = response_phase(m, NULL, f, n, out, ph, ws);
	if (rc == BD_ERR_SINGULAR)
		cmd_warn(s, "the system is singular at some frequencies; those "
		    "values are empty");
	if (rc == BD_OK || rc == BD_ERR_SINGULAR)
		rc = write_export(s, &r, f, row, n, out, ph);
	else
		rc = cmd_error(s, "export model: %s", bd_strerror(rc));
done:
	response_free(ws);
	free(out);
	free(ph);
	free(f);
	free(row);
	return rc;
}

static const char *const poles_words[] = { "all", "to", NULL };
static const char *const poles_keys[] = { "confidence", NULL };
static const char *const export_words[] = { "model", NULL };
static const char *const export_keys[] = { "grid", NULL };
static const char *const export_flags[] = { "measured", "residuals",
	"phase", NULL };

static const cmd_sub export_subs[] = {
	{ "model", CMD_ARG1(ARG_FILE) }, { NULL, 0 }
};

const cmd cmd_table_eval[] = {
	{ "eval", "eval [check]", "errors J_i against the data; warns of "
	  "lost digits and of peaks between the measured frequencies",
	  "Prints 'J CHANNEL VALUE' for each measured channel (eqs. 16-21),\n"
	  "'J CHANNEL_phase VALUE' for each with phase columns (squared phase\n"
	  "errors in rad^2, each wrapped to (-pi, pi]), 'J total VALUE' (the\n"
	  "sum of the J_i) and, when the J_i* are known, 'J global VALUE'\n"
	  "(eq. 22).  Warns when a dense long-double solve\n"
	  "of the same equations disagrees with the response by more than\n"
	  "1e-6 relative (the solve has lost its digits), and when the model\n"
	  "peaks between the measured frequencies (above twice its value at\n"
	  "the measured frequency either side: a mode narrower than the\n"
	  "data's spacing, which J cannot see).  fit, refine and ga warn the\n"
	  "same after their result.  check: also prints 'reference J ...'\n"
	  "from that solve and the worst difference.",
	  cmd_eval, eval_words, NULL, NULL, CMD_READS_DATA, NULL },
	{ "poles", "poles [all] [confidence=B] [to FILE]", "eigenvalues of "
	  "the state matrix: fn, zeta, fd (with intervals); stability, "
	  "passivity",
	  "Lists one eigenvalue of each conjugate pair (all: both) with its\n"
	  "undamped natural frequency fn = |lambda|/2pi, damping ratio zeta =\n"
	  "-re/|lambda| and damped frequency fd = |im|/2pi; flags each K and C\n"
	  "that is asymmetric or not positive semidefinite; names the\n"
	  "unconstrained axes (no connection reaches them: x and y of a\n"
	  "vertical-only model), which the verdict leaves out; and ends with\n"
	  "'passive: yes|no' and 'stable: yes|no'.  to FILE writes every\n"
	  "eigenvalue as a table (re_rad_s, im_rad_s, fn_hz undamped, zeta,\n"
	  "fd_hz damped, stability; .csv commas, else tabs) and prints the\n"
	  "passive and\n"
	  "stable lines.\n"
	  "confidence=B (B >= 2; needs the data) adds each mode's fn and zeta\n"
	  "with two 95 % intervals: resampled, from B data sets drawn from\n"
	  "the model with the data's noise (its sd columns, else the noise\n"
	  "estimated from the measured values), each refitted from the\n"
	  "current values with the session's objective and constraint, whose\n"
	  "modes are paired with the model's (an optimal assignment on\n"
	  "|ln lambda - ln mu|, so two close modes never take the same one);\n"
	  "and local, +-1.96 standard errors by the delta method from the\n"
	  "eigenvalue derivatives and the covariance that report uses.\n"
	  "matched says in how many refits a mode was found ('unmatched in\n"
	  "some' when not all); 'local untrusted' marks a mode whose local\n"
	  "interval is more than twice or less than half as wide as the\n"
	  "resampled one, or off its middle.  The seed is the session's.",
	  cmd_poles, poles_words, poles_keys, NULL, 0, NULL },
	{ "export", "export model FILE [grid=N] [measured] [residuals] [phase]",
	  "write the model's responses as a table for R, pandas or 'load data'",
	  "Columns freq_hz and the six responses of the current model at the\n"
	  "data's frequencies, then their phases (CHANNEL_phase, degrees,\n"
	  "negative for a lag) when the data have phase columns or phase is\n"
	  "given.  grid=N adds N frequencies evenly spaced over the data's\n"
	  "span (0.5-20 Hz without data).  measured adds each measured\n"
	  "channel (CHANNEL_measured, _measured_sd, _measured_phase,\n"
	  "_measured_phase_sd), residuals measured minus model\n"
	  "(CHANNEL_residual, and CHANNEL_phase_residual wrapped to\n"
	  "(-180, 180]).  A .csv file gets commas, any other name tabs; a\n"
	  "missing value is an empty field.  Without measured and residuals\n"
	  "the file is a data table biodyn can load.",
	  cmd_export, export_words, export_keys, export_flags, CMD_READS_DATA,
	  export_subs },
	{ NULL }
};
