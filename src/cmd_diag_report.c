/* cmd_diag_report.c - what diagnose prints of the model as given, of
 * how sure its verdict is and of a flexible base (cmd_diag_report.h). */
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
