/* cmd_diag_report.c - what diagnose prints of the model as given, of
 * its candidates and verdict, of how sure the verdict is and of a
 * flexible base (cmd_diag_report.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cmd_diag_report.h"

void
diag_print_residuals(const diag_report *r)
{
	int ch, i;

	printf("residuals of the model as given (z = residual / noise):\n");
	printf("  %-7s %-9s %8s %7s %7s %7s %s\n", "channel", "noise",
	    "level", "chi2/n", "runs_p", "acf1", "verdict");
	for (ch = 0; ch < CH_COUNT; ch++) {
		const residual_report *p = &r->ch[ch].rep;
		char lvl[32], runs[16];

		if (!r->ch[ch].have)
			continue;
		if (p->noise == RESIDUAL_NOISE_SD && !isnan(r->ch[ch].noise_c))
			snprintf(lvl, sizeof lvl, "%.3g%%", 100 *
			    r->ch[ch].noise_c);
		else if (p->noise == RESIDUAL_NOISE_SD)
			snprintf(lvl, sizeof lvl, "given");
		else if (p->noise == RESIDUAL_NOISE_RELATIVE)
			snprintf(lvl, sizeof lvl, "%.3g%%", 100 * p->noise_c);
		else
			snprintf(lvl, sizeof lvl, "%.3g", p->noise_c);
		/* a runs test needs residuals of both signs */
		if (isnan(p->runs_p))
			snprintf(runs, sizeof runs, "-");
		else
			snprintf(runs, sizeof runs, "%.2g", p->runs_p);
		printf("  %-7s %-9s %8s %7.3g %7s %7.2f %s\n",
		    channel_name(ch), p->noise == RESIDUAL_NOISE_SD &&
		    !isnan(r->ch[ch].noise_c) ? "data" :
		    residual_noise_name(p->noise), lvl,
		    p->chi2_n, runs, p->acf1,
		    p->structured ? "structured" : "random");
		for (i = 0; i < p->nfeature; i++)
			printf("    %s at %.3g Hz, width %.3g Hz%s, %+.1f noise "
			    "units\n", p->feature[i].sign > 0 ? "peak" : "dip",
			    p->feature[i].f_hz, p->feature[i].width_hz,
			    p->feature[i].open ? "+" : "", p->feature[i].size);
		if (fabs(p->t_z_logf) > 3.0)
			printf("    trend: %+.2g noise units per neper of f "
			    "(t = %.1f)\n", p->slope_z_logf, p->t_z_logf);
		if (r->ch[ch].have_lowfreq) {
			const residual_lowfreq *lf = &r->ch[ch].lf;

			if (ch < CH_APMS_X)
				printf("    low frequency: %.4g below %.3g Hz, "
				    "expected 1 (%+.1f noise units)%s\n",
				    lf->mean, lf->f_hi, lf->dev, lf->flag ?
				    "  FLAG" : "");
			else
				printf("    low frequency: seat carries %.4g kg "
				    "below %.3g Hz, model total %.4g kg%s\n",
				    lf->supported_mass, lf->f_hi, lf->expected,
				    lf->flag ? "  FLAG: more than the model's "
				    "mass" : "");
		}
	}
}

void
diag_print_checks(const diag_report *r, const model *m)
{
	char nm[64];
	int i;

	printf("physical checks:\n");
	if (r->have_poles && !r->poles.stable && r->poles.nunstable == 0)
		printf("  poles: not shown stable (%d on the imaginary axis "
		    "within the solver's resolution), %s\n",
		    r->poles.nmarginal, r->poles.passive ? "passive" :
		    "not passive");
	else if (r->have_poles)
		printf("  poles: %s (%d unstable), %s\n", r->poles.stable ?
		    "stable" : "UNSTABLE", r->poles.nunstable,
		    r->poles.passive ? "passive" : "not passive");
	printf("  total mass %.4g kg\n", r->total_mass);
	for (i = 0; i < r->nbound; i++)
		printf("  %s at its %s bound\n", model_param_name(m,
		    r->bound_par[i], nm, sizeof nm), r->bound_hi[i] ?
		    "upper" : "lower");
	if (r->nnull > 0) {
		printf("  %d unidentifiable directions, led by", r->nnull);
		for (i = 0; i < r->nnull && i < 3; i++)
			printf(" %s", r->null_main[i]);
		printf("\n");
	} else if (r->nnull == 0)
		printf("  every free parameter is identifiable\n");
}

/* The interval of key j as "LO..HI" into buf, or "" without one. */
static void
interval_text(const diag_conf *cf, int j, char *buf, size_t size)
{
	buf[0] = '\0';
	if (isfinite(cf->lo[j]) && isfinite(cf->hi[j]))
		snprintf(buf, size, "%.4g..%.4g", cf->lo[j], cf->hi[j]);
}

void
diag_conf_print(const diag_report *r, const diag_conf *cf)
{
	char iv[64];
	int j;

	if (cf == NULL || cf->nasked < 1)
		return;
	printf("confidence: on %d data sets drawn from the %s model with "
	    "the estimated noise, the same cause (%s) won %d of %d",
	    cf->nasked, cf->verdict >= 0 ? "extended" : "base",
	    cf->verdict >= 0 ? r->cand[cf->verdict].label : "none",
	    cf->same, cf->n);
	if (cf->rival >= 0)
		printf("; its nearest rival %s won %d", r->cand[cf->rival].label,
		    cf->rival_wins);
	printf(" (%.1f s)\n", cf->time_s);
	if (cf->n < cf->nasked)
		printf("confidence: %d of the resamples could not be refitted "
		    "or were interrupted\n", cf->nasked - cf->n);
	for (j = 0; j < cf->nkey; j++) {
		interval_text(cf, j, iv, sizeof iv);
		printf("  %s %.4g, 95 %% interval %s\n", cf->key[j],
		    cf->value[j], iv[0] ? iv : "(too few resamples)");
	}
}

void
diag_conf_verdict(const diag_conf *cf)
{
	char iv[64];
	int j;

	if (cf == NULL || cf->nasked < 1)
		return;
	printf(" same_cause=%d/%d", cf->same, cf->n);
	for (j = 0; j < cf->nkey; j++) {
		interval_text(cf, j, iv, sizeof iv);
		if (iv[0] != '\0')
			printf(" %s_ci=%s", cf->key[j], iv);
	}
}

void
diag_conf_outcome(session *s, const diag_conf *cf)
{
	char iv[64], col[40];
	int j;

	if (cf == NULL || cf->nasked < 1)
		return;
	cmd_outcome_num(s, "same_cause", cf->n > 0 ? (double)cf->same /
	    cf->n : NAN);
	for (j = 0; j < cf->nkey; j++) {
		interval_text(cf, j, iv, sizeof iv);
		snprintf(col, sizeof col, "%s_ci", cf->key[j]);
		cmd_outcome_key(s, col, iv);
	}
}

void
diag_flex_print(const diag_flex *fx, char *note, size_t size)
{
	printf("the base has %d free entries; %d directions undetermined: "
	    "the data do not fix them, and they can absorb a missing "
	    "cause, so diagnose also diagnoses the diagonal base\n",
	    fx->nfree, fx->nnull);
	snprintf(note, size, "read the verdict of the diagonal base (the "
	    "next line): the base as given has %d free entries and %d "
	    "directions undetermined, which can absorb what is missing",
	    fx->nfree, fx->nnull);
}

void
diag_print_candidates(const diag_report *r)
{
	int i, j, ch;

	printf("base refitted in noise units: chi2 %.4g over %d values, "
	    "k %d, AICc %.2f, BIC %.2f, held-out chi2 %.4g\n", r->base.rss,
	    r->base.n, r->base.k, r->base.aicc, r->base.bic, r->base.cv_err);
	printf("search: base %d starts (%d within 1%% of the best), "
	    "candidates %d GA round%s%s", r->base_starts, r->base_near,
	    r->rounds, r->rounds == 1 ? "" : "s", r->budget_hit ?
	    ", budget spent" : "");
	if (r->base_improved > 0)
		printf("; %d candidate search%s bettered the base", 
		    r->base_improved, r->base_improved == 1 ? "" : "es");
	putchar('\n');
	printf("%-28s %5s %9s %9s %8s  %s\n", "candidate", "k+", "dAICc",
	    "dBIC", "cv_gain", "dchi2 per channel");
	for (i = 0; i < r->ncand; i++) {
		const diag_candidate *c = &r->cand[i];

		if (c->skip[0] != '\0' || !c->fit.ok) {
			printf("%-28s skipped: %s\n", c->label, c->skip[0] ?
			    c->skip : "the refit failed");
			continue;
		}
		printf("%-28s %5d %9.2f %9.2f %8.3f ", c->label,
		    c->fit.k - r->base.k, c->daicc, c->dbic, c->cv_gain);
		for (ch = 0; ch < CH_COUNT; ch++)
			if (r->ch[ch].have)
				printf(" %s %+.3g", channel_name(ch),
				    c->dchi2[ch]);
		printf("%s\n", c->significant ? "  *" : "");
		printf("    ");
		if (c->kind == EXT_MISSING_SEGMENT)
			printf("main resonance %.3g Hz along %c, mass %.3g kg; ",
			    c->freq_hz, axis_letter[c->axis], c->mass_kg);
		if (c->kind == EXT_MASS_MISMATCH)
			printf("total mass %.4g kg; ", c->mass_kg);
		if (c->kind == EXT_SENSOR_RESONANCE)
			printf("resonance %.3g Hz on %s; ", c->freq_hz,
			    channel_name(c->channel));
		if (c->kind == EXT_ROTATION)
			printf("%s mode %.3g Hz on a fixed joint, tilt %s; ",
			    rot_axis_name[c->axis], c->freq_hz, c->tilt ?
			    "counted" : "not counted");
		for (j = 0; j < c->npar; j++)
			printf("%s%s=%.4g", j ? " " : "", c->parname[j],
			    c->parval[j]);
		printf("  (%d starts, %d within 1%%)\n", c->starts,
		    c->near);
	}
}

/* Prints " key=value" for the verdict line, v with fmt, and records v
 * for the --results row's column of that name. */
static void
found_num(session *s, const char *key, const char *fmt, double v)
{
	printf(" %s=", key);
	printf(fmt, v);
	cmd_outcome_num(s, key, v);
}

static void
found_text(session *s, const char *key, const char *text)
{
	printf(" %s=%s", key, text);
	cmd_outcome_key(s, key, text);
}

/* The values that say what candidate c found, " key=value" each. */
static void
print_found(session *s, const diag_candidate *c, const model *base)
{
	char axes[3] = { 0, 0, 0 };

	switch (c->kind) {
	case EXT_MISSING_SEGMENT:
		found_text(s, "attach", model_node_name(base, c->attach));
		found_num(s, "freq_hz", "%.3g", c->freq_hz);
		axes[0] = axis_letter[c->axis];
		found_text(s, "axis", axes);
		found_num(s, "mass_kg", "%.3g", c->mass_kg);
		break;
	case EXT_MASS_MISMATCH:
		found_num(s, "mass_kg", "%.4g", c->mass_kg);
		break;
	case EXT_SENSOR_RESONANCE:
		found_text(s, "channel", channel_name(c->channel));
		found_num(s, "freq_hz", "%.3g", c->freq_hz);
		break;
	case EXT_ROTATION:
		found_text(s, "segment", model_node_name(base, c->attach));
		found_text(s, "axis", rot_axis_name[c->axis]);
		found_num(s, "freq_hz", "%.3g", c->freq_hz);
		found_text(s, "tilt", c->tilt ? "yes" : "no");
		found_num(s, "conn", "%.0f", c->conn + 1.0);
		break;
	case EXT_AXIS_COUPLING:
		if (c->conn >= 0) {
			found_num(s, "conn", "%.0f", c->conn + 1.0);
			axes[0] = axis_letter[c->axes[0]];
			axes[1] = axis_letter[c->axes[1]];
			found_text(s, "axes", axes);
		}
		break;
	}
}

/* " delta_aicc=... delta_bic=... cv_gain=..." of c (delta_bic only when
 * bic), printed and recorded as print_found does. */
static void
print_scores(session *s, double daicc, const double *dbic, double cv_gain)
{
	found_num(s, "delta_aicc", "%.2f", daicc);
	if (dbic != NULL)
		found_num(s, "delta_bic", "%.2f", *dbic);
	found_num(s, "cv_gain", "%.3f", cv_gain);
}

/* The verdict's lines, the last begun by vname (which may hold lines
 * of its own before it) and cf's confidence.  An interrupted diagnosis
 * names the best candidate it had, by dAICc, and says it was cut: its
 * comparison is incomplete, so it is no verdict of none either. */
void
diag_print_verdict(session *s, const diag_report *r, const model *base,
    int interrupted, const diag_conf *cf, const char *vname)
{
	const diag_candidate *c;

	if (interrupted) {
		int i, best = r->verdict;

		for (i = 0; i < r->ncand && r->verdict < 0; i++)
			if (r->cand[i].fit.ok && r->cand[i].m != NULL &&
			    (best < 0 || r->cand[i].daicc < r->cand[best].daicc))
				best = i;
		printf("the diagnosis was interrupted: the best candidate so "
		    "far is not a verdict\n");
		if (best < 0) {
			printf("%s: interrupted best=none\n", vname);
			return;
		}
		c = &r->cand[best];
		printf("%s: interrupted best=%s", vname,
		    extend_kind_name(c->kind));
		print_scores(s, c->daicc, &c->dbic, c->cv_gain);
		print_found(s, c, base);
		printf("\n");
		return;
	}
	if (r->verdict < 0) {
		double best = 0.0, cvg = 0.0;
		int i;

		for (i = 0; i < r->ncand; i++)
			if (r->cand[i].fit.ok && r->cand[i].daicc < best) {
				best = r->cand[i].daicc;
				cvg = r->cand[i].cv_gain;
			}
		printf("no candidate improves the fit clearly\n");
		diag_conf_print(r, cf);
		printf("%s: none", vname);
		print_scores(s, best, NULL, cvg);
		diag_conf_verdict(cf);
		printf("\n");
		return;
	}
	c = &r->cand[r->verdict];
	if (r->tie >= 0)
		printf("%s and %s explain the data about equally well "
		    "(dAICc %.2f and %.2f)\n", c->label, r->cand[r->tie].label,
		    c->daicc, r->cand[r->tie].daicc);
	if (r->where >= 0)
		printf("the location is uncertain: attached to %s fits about "
		    "as well (dAICc %.2f)\n", model_node_name(base,
		    r->cand[r->where].attach), r->cand[r->where].daicc);
	if (r->alt >= 0)
		printf("the %s is uncertain: %s fits about as well (dAICc "
		    "%.2f, cv_gain %.3f)\n", c->kind == EXT_SENSOR_RESONANCE ?
		    "channel" : c->kind == EXT_ROTATION ? "rotation's segment, "
		    "axis or tilt" : "connection", r->cand[r->alt].label,
		    r->cand[r->alt].daicc, r->cand[r->alt].cv_gain);
	if (r->over >= 0 && r->cand[r->over].fit.k == c->fit.k)
		printf("%s is chosen over %s (dAICc %.2f): it predicts the "
		    "held-out frequencies better (cv_gain %.3f against "
		    "%.3f)\n", c->label, r->cand[r->over].label,
		    r->cand[r->over].daicc, c->cv_gain,
		    r->cand[r->over].cv_gain);
	else if (r->over >= 0)
		printf("%s is chosen over %s (dAICc %.2f): it has %s "
		    "parameters and the lower BIC (dBIC %.2f against %.2f)\n",
		    c->label, r->cand[r->over].label, r->cand[r->over].daicc,
		    c->fit.k < r->cand[r->over].fit.k ? "fewer" : "more",
		    c->dbic, r->cand[r->over].dbic);
	diag_conf_print(r, cf);
	printf("%s: %s", vname, extend_kind_name(c->kind));
	print_scores(s, c->daicc, &c->dbic, c->cv_gain);
	print_found(s, c, base);
	/* also=: the near-equals, another kind by its name, the same
	 * kind elsewhere by its label */
	if (r->tie >= 0)
		printf(" also=%s", extend_kind_name(r->cand[r->tie].kind));
	if (r->alt >= 0)
		printf("%s%s", r->tie >= 0 ? "," : " also=",
		    r->cand[r->alt].label);
	diag_conf_verdict(cf);
	printf("\n");
}
