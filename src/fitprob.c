/* fitprob.c - a fitting problem's data, weights, residuals and objective
 * values.  How the variables map onto the parameters under each
 * constraint is the map's (fitmap.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "fitmap.h"
#include "noise.h"
#include "poles.h"
#include "ties.h"
#include "util.h"

/* The method table of constraint; FIT_FREE's for an unknown one. */
static const struct fit_map *
map_of(int constraint)
{
	switch (constraint) {
	case FIT_SYMMETRIC:
		return &fitmap_sym;
	case FIT_PSD:
		return &fitmap_psd;
	case FIT_STABLE:
		return &fitmap_stable;
	default:
		return &fitmap_free;
	}
}

int
fitprob_objective_auto(const table *t)
{
	int ch, stht = 0, apms = 0, sd = 0;

	for (ch = 0; ch < CH_COUNT; ch++) {
		if (t == NULL || table_count(t, ch) == 0)
			continue;
		*(ch < CH_APMS_X ? &stht : &apms) = 1;
		sd |= t->sd[ch] != NULL || t->ph_sd[ch] != NULL;
		/* a channel whose noise cannot be told (too few values, or
		 * all of them zero) leaves the paper's sum */
		if (t->sd[ch] == NULL &&
		    isnan(noise_relative(t->freq, t->val[ch], t->n)))
			return FIT_OBJ_SUM;
	}
	return sd || (stht && apms) ? FIT_OBJ_NOISE : FIT_OBJ_SUM;
}

int
fitprob_weighted_check(const table *t, bd_error *err)
{
	char cols[CH_COUNT * 16] = "";
	int ch, n = 0;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count(t, ch) > 0 && t->sd[ch] == NULL) {
			size_t len = strlen(cols);

			snprintf(cols + len, sizeof cols - len, "%s%s_sd",
			    n++ ? ", " : "", channel_name(ch));
		}
	if (n == 0) {
		int k;

		/* A measured value with a missing sd would weigh 0 (N-W1). */
		for (ch = 0; ch < CH_COUNT; ch++)
			for (k = 0; t->sd[ch] != NULL && k < t->n; k++)
				if (!isnan(t->val[ch][k]) && isnan(t->sd[ch][k]))
					return bd_fail(err, BD_ERR_INVAL,
					    "objective weighted: %s at %g Hz has "
					    "no sd; give one, or use objective "
					    "noise", channel_name(ch),
					    t->freq[k]);
		return BD_OK;
	}
	return bd_fail(err, BD_ERR_INVAL, "objective weighted needs standard "
	    "deviations: the data have no %s column%s", cols, n > 1 ? "s" : "");
}

double
fitprob_phase_weight(double y, double ph, double ph_sd, double wy,
    int objective)
{
	if (isnan(ph) || isnan(y))
		return 0.0;
	if (ph_sd > 0.0 && objective != FIT_OBJ_SUM)
		return 180.0 / (M_PI * ph_sd);
	return y * wy;
}

/* Fills fp->wk, the weight of each measured value. */
static int
setup_weights(fitprob *fp, bd_error *err)
{
	const table *t = fp->t;
	const int nf = t->n;
	double *sigma = NULL;
	int ch, k;

	if (fp->objective == FIT_OBJ_NOISE) {
		sigma = malloc(sizeof *sigma * CH_COUNT * (size_t)nf);
		if (sigma == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		noise_sigma(t, sigma, fp->noise_c);
	} else
		for (ch = 0; ch < CH_COUNT; ch++)
			fp->noise_c[ch] = NAN;
	if (fp->objective == FIT_OBJ_WEIGHTED &&
	    fitprob_weighted_check(t, err) != BD_OK) {
		free(sigma);
		return BD_ERR_INVAL;
	}
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (!fp->have[ch])
			continue;
		if (fp->objective == FIT_OBJ_NOISE && t->sd[ch] == NULL &&
		    isnan(fp->noise_c[ch])) {
			free(sigma);
			return bd_fail(err, BD_ERR_INVAL, "objective noise: "
			    "%s has too few values to estimate its noise "
			    "(give a %s_sd column, or use objective sum)",
			    channel_name(ch), channel_name(ch));
		}
		for (k = 0; k < nf; k++) {
			double w = 1.0, y = t->val[ch][k];

			if (isnan(y))
				w = 0.0;
			else if (fp->objective == FIT_OBJ_WEIGHTED)
				w = t->sd[ch][k] > 0.0 ? 1.0 / t->sd[ch][k] :
				    0.0;
			else if (fp->objective == FIT_OBJ_NOISE)
				w = sigma[ch * nf + k] > 0.0 ? 1.0 /
				    sigma[ch * nf + k] : 0.0;
			fp->wk[ch * nf + k] = w;
		}
	}
	free(sigma);
	/* the phases' (fitprob.h): 1 / phase sd, or |y| times the modulus
	 * weight */
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; fp->have_ph[ch] && k < nf; k++) {
			double w = fitprob_phase_weight(t->val[ch][k],
			    t->ph[ch][k], t->ph_sd[ch] ? t->ph_sd[ch][k] : NAN,
			    fp->wk[ch * nf + k], fp->objective);

			fp->wk[(CH_COUNT + ch) * nf + k] = w;
			fp->ph_meas[ch * nf + k] = w > 0.0 ? util_wrap_angle(
			    t->ph[ch][k] * (M_PI / 180.0)) : NAN;
		}
	return BD_OK;
}

static int
setup_residuals(fitprob *fp, bd_error *err)
{
	const table *t = fp->t;
	int ch, k, n = 0, rc;

	if ((rc = setup_weights(fp, err)) != BD_OK)
		return rc;
	for (ch = 0; ch < 2 * CH_COUNT; ch++) {
		if (!(ch < CH_COUNT ? fp->have[ch] : fp->have_ph[ch - CH_COUNT]))
			continue;
		if (fp->objective == FIT_OBJ_GLOBAL && !(fp->jstar[ch] > 0.0))
			return bd_fail(err, BD_ERR_INVAL, "objective global "
			    "needs J* for %s", channel_name(ch));
		for (k = 0; k < t->n; k++)
			n += fp->wk[ch * t->n + k] > 0.0;
	}
	if (fp->objective == FIT_OBJ_GLOBAL) {
		n = 0;
		for (ch = 0; ch < CH_COUNT; ch++)
			n += fp->have[ch];
	}
	fp->res_ch = malloc(sizeof(int) * (size_t)(n + 1));
	fp->res_k = malloc(sizeof(int) * (size_t)(n + 1));
	fp->res_w = malloc(sizeof(double) * (size_t)(n + 1));
	if (!fp->res_ch || !fp->res_k || !fp->res_w)
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	fp->nres = 0;
	for (ch = 0; ch < 2 * CH_COUNT; ch++) {
		if (!(ch < CH_COUNT ? fp->have[ch] : fp->have_ph[ch - CH_COUNT]))
			continue;
		if (fp->objective == FIT_OBJ_GLOBAL) {
			fp->res_ch[fp->nres] = ch;
			fp->res_k[fp->nres] = -1;
			fp->res_w[fp->nres++] = 1.0 / fp->jstar[ch];
			continue;
		}
		for (k = 0; k < t->n; k++) {
			double w = fp->wk[ch * t->n + k];

			if (!(w > 0.0))
				continue;
			fp->res_ch[fp->nres] = ch;
			fp->res_k[fp->nres] = k;
			fp->res_w[fp->nres++] = w;
		}
	}
	return BD_OK;
}

/* Under psd a K or C entry comes from K = L L^T, under symmetric an
 * off-diagonal one from its pair: neither can follow a tie. */
static int
ties_allowed(const model *m, int constraint, bd_error *err)
{
	char a[64];
	int t;

	for (t = 0; t < m->ntie; t++) {
		const model_param *q = &m->par[m->tie[t].target];

		if (!fitmap_is_matrix(q->kind) || (constraint != FIT_PSD &&
		    (constraint != FIT_SYMMETRIC || q->row == q->col)))
			continue;
		return bd_fail(err, BD_ERR_INVAL, "%s is tied, and constrain "
		    "%s sets it itself: untie it, or fit under constrain "
		    "none or stable", model_param_name(m, m->tie[t].target,
		    a, sizeof a), constraint == FIT_PSD ? "psd" :
		    "symmetric");
	}
	return BD_OK;
}

int
fitprob_init(fitprob *fp, const model *m, const table *t, int constraint,
    int objective, int channel, const double *jstar, bd_error *err)
{
	int ch, i, nf, rc, any = 0;
	size_t np;

	memset(fp, 0, sizeof *fp);
	fp->m = m;
	fp->t = t;
	fp->constraint = constraint;
	fp->map = map_of(constraint);
	fp->channel = channel;
	if (t == NULL || t->n == 0)
		return bd_fail(err, BD_ERR_NODATA, "no data loaded");
	if (objective == FIT_OBJ_AUTO)
		objective = fitprob_objective_auto(t);
	fp->objective = objective;
	for (ch = 0; ch < CH_COUNT; ch++) {
		fp->jstar[ch] = jstar ? jstar[ch] : 0.0;
		fp->have[ch] = table_count(t, ch) > 0 &&
		    (objective != FIT_OBJ_CHANNEL || ch == channel);
		fp->have_ph[ch] = fp->have[ch] && table_count_phase(t, ch) > 0
		    && objective != FIT_OBJ_CHANNEL &&
		    objective != FIT_OBJ_GLOBAL;
		fp->phmask |= fp->have_ph[ch] ? 1u << ch : 0;
		any |= fp->have[ch];
	}
	if (!any)
		return bd_fail(err, BD_ERR_NODATA, objective == FIT_OBJ_CHANNEL
		    ? "no data for %s" : "the data has no channel%s",
		    objective == FIT_OBJ_CHANNEL ? channel_name(channel) : "");
	if ((rc = ties_allowed(m, constraint, err)) != BD_OK)
		return rc;
	np = (size_t)m->np;
	nf = t->n;
#ifdef _OPENMP
	fp->nthreads = omp_get_max_threads();
#else
	fp->nthreads = 1;
#endif
	fp->var = calloc(np, sizeof *fp->var);
	fp->lo = calloc(np, sizeof *fp->lo);
	fp->hi = calloc(np, sizeof *fp->hi);
	fp->logscale = calloc(np, sizeof *fp->logscale);
	fp->p0 = calloc(np, sizeof *fp->p0);
	fp->ws = calloc((size_t)fp->nthreads, sizeof *fp->ws);
	fp->scratch_p = calloc(np * (size_t)fp->nthreads, sizeof(double));
	fp->scratch_out = calloc((size_t)(CH_COUNT * nf * fp->nthreads),
	    sizeof(double));
	fp->scratch_ph = calloc((size_t)(CH_COUNT * nf * fp->nthreads),
	    sizeof(double));
	fp->scratch_L = calloc(FITMAP_STATE_SIZE(m) * (size_t)fp->nthreads,
	    sizeof(double));
	if (fp->phmask)
		fp->jac_ph = calloc((size_t)(CH_COUNT * nf) * np,
		    sizeof(double));
	if (m->ntie > 0 && (fp->jac_tied = calloc((size_t)(CH_COUNT * nf) *
	    np, sizeof(double))) == NULL) {
		fitprob_free(fp);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	fp->wk = calloc((size_t)(2 * CH_COUNT * nf), sizeof(double));
	fp->ph_meas = calloc((size_t)(CH_COUNT * nf), sizeof(double));
	if (!fp->var || !fp->lo || !fp->hi || !fp->logscale || !fp->p0 ||
	    !fp->ws || !fp->scratch_p || !fp->scratch_out || !fp->scratch_L ||
	    !fp->scratch_ph || (fp->phmask && !fp->jac_ph) || !fp->wk ||
	    !fp->ph_meas) {
		fitprob_free(fp);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	for (i = 0; i < fp->nthreads; i++)
		if ((fp->ws[i] = response_alloc(m, nf)) == NULL) {
			fitprob_free(fp);
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		}
	model_get_values(m, fp->p0);
	if (fp->map->alloc(fp) != BD_OK) {
		fitprob_free(fp);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	if (fp->n == 0) {
		fitprob_free(fp);
		return bd_fail(err, BD_ERR_INVAL, "no free parameters "
		    "(see 'thaw')");
	}
	rc = setup_residuals(fp, err);
	if (rc != BD_OK) {
		fitprob_free(fp);
		return rc;
	}
	fp->ndata = fp->nres;
	fp->stab_scale = 1.0;
	fitprob_set_margin(fp, 0.0, 0);
	return BD_OK;
}

void
fitprob_set_margin(fitprob *fp, double zeta, int resolved)
{
	if (!(zeta > 0.0))
		zeta = fp->map->margin;
	fp->margin = zeta > 0.0 ? zeta : 0.0;
	fp->resolved = resolved && fp->t->n >= 2;
	fp->nstab = fp->margin > 0.0 || fp->resolved ? poles_count(fp->m) : 0;
	fp->nres = fp->ndata + fp->ncap + fp->nstab;
	/* A fixed weight: scaled to the data's size it swamped the GA on
	 * data of small noise (tests/rotation.test); a fit whose modes
	 * still break the constraint raises it (fit_enforce). */
	fp->stab_w = FITPROB_STABLE_W * fp->stab_scale;
}

void
fitprob_free(fitprob *fp)
{
	int i;

	if (fp->map != NULL && fp->map->free != NULL)
		fp->map->free(fp);
	if (fp->ws)
		for (i = 0; i < fp->nthreads; i++)
			response_free(fp->ws[i]);
	free(fp->ws);
	free(fp->var);
	free(fp->lo);
	free(fp->hi);
	free(fp->logscale);
	free(fp->p0);
	free(fp->res_ch);
	free(fp->res_k);
	free(fp->res_w);
	free(fp->scratch_p);
	free(fp->scratch_out);
	free(fp->scratch_ph);
	free(fp->scratch_L);
	free(fp->jac_ph);
	free(fp->jac_tied);
	free(fp->wk);
	free(fp->ph_meas);
	memset(fp, 0, sizeof *fp);
}

/* The map's expansion of x, then the ties. */
static void
expand(const fitprob *fp, const double *x, double *p, double *L)
{
	fp->map->expand(fp, x, p, L);
	if (fp->m->ntie > 0)
		ties_apply(fp->m, p);
}

void
fitprob_expand(const fitprob *fp, const double *x, double *p)
{
	double L[18 * MODEL_MAX_CONN + 1];

	expand(fp, x, p, L);
}

void
fitprob_search_box(const fitprob *fp, double *lo, double *hi)
{
	int i;

	for (i = 0; i < fp->n; i++) {
		lo[i] = fp->lo[i];
		hi[i] = fp->hi[i];
		if (fp->map->box != NULL)
			fp->map->box(fp, i, &lo[i], &hi[i]);
	}
}

void
fitprob_start(const fitprob *fp, double *x)
{
	fitmap_start(fp, x);
}

int
fitprob_clamp(const fitprob *fp, double *p)
{
	return fp->map->clamp != NULL && fp->map->clamp(fp, p);
}

char *
fitprob_var_name(const fitprob *fp, int i, char *buf, size_t size)
{
	return fp->map->var_name(fp, i, buf, size);
}

/* The error of measured value k of slot ch (a channel, or CH_COUNT + a
 * channel for its phase) from the moduli out and phases ph; NAN where
 * nothing was measured (or, for a phase, where it weighs nothing).  A
 * phase error is wrapped to (-pi, pi] (objective.h). */
static double
value_error(const fitprob *fp, const double *out, const double *ph, int ch,
    int k)
{
	int nf = fp->t->n;

	if (ch < CH_COUNT)
		return out[ch * nf + k] - fp->t->val[ch][k];
	ch -= CH_COUNT;
	return util_wrap_near(ph[ch * nf + k] - fp->ph_meas[ch * nf + k]);
}

/* The paper's J per channel (eqs. 16-21) from the moduli in out
 * (CH_COUNT * nf), then the phase errors from the phases ph (radians)
 * of the channels in have_ph (J has 2 CH_COUNT entries); and, when Jw is
 * not NULL, the same sums with each error weighted as the objective
 * weights it. */
static void
channel_errors(const fitprob *fp, const double *out, const double *ph,
    double *J, double *Jw)
{
	int ch, k, nf = fp->t->n;

	for (ch = 0; ch < 2 * CH_COUNT; ch++) {
		J[ch] = 0.0;
		if (Jw != NULL)
			Jw[ch] = 0.0;
		if (!(ch < CH_COUNT ? fp->have[ch] : fp->have_ph[ch - CH_COUNT]))
			continue;
		for (k = 0; k < nf; k++) {
			double d = value_error(fp, out, ph, ch, k);
			double w = fp->wk[ch * nf + k];

			if (isnan(d))
				continue;
			J[ch] += d * d;
			if (Jw != NULL)
				Jw[ch] += w * w * d * d;
		}
	}
}

double
fitprob_value(fitprob *fp, const double *x, int thread,
    objective_result *r)
{
	const int nf = fp->t->n;
	double *p = fp->scratch_p + (size_t)thread * (size_t)fp->m->np;
	double *out = fp->scratch_out + (size_t)thread * CH_COUNT * nf;
	double *L = fp->scratch_L + (size_t)thread * (18 * (size_t)fp->m->nconn + 1);
	double *ph = fp->scratch_ph + (size_t)thread * CH_COUNT * nf;
	double J[2 * CH_COUNT], Jw[2 * CH_COUNT], value = 0.0;
	int ch, rc;

	expand(fp, x, p, L);
	rc = fp->phmask ? response_jacobian_phase(fp->m, p, fp->t->freq, nf, 0,
	    fp->phmask, out, NULL, ph, NULL, fp->ws[thread]) :
	    response_eval(fp->m, p, fp->t->freq, nf, out, fp->ws[thread]);
	if (rc != BD_OK)
		return HUGE_VAL;
	channel_errors(fp, out, ph, J, Jw);
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (!fp->have[ch])
			continue;
		if (fp->objective == FIT_OBJ_GLOBAL) {
			double g = (J[ch] - fp->jstar[ch]) / fp->jstar[ch];
			value += g * g;
		} else
			value += Jw[ch] + Jw[CH_COUNT + ch];
	}
	if (r != NULL) {
		r->total = 0.0;
		for (ch = 0; ch < CH_COUNT; ch++) {
			r->have[ch] = fp->have[ch];
			r->J[ch] = J[ch];
			r->Jw[ch] = fp->objective == FIT_OBJ_GLOBAL ? J[ch] :
			    Jw[ch];
			r->have_ph[ch] = fp->have_ph[ch];
			r->Jph[ch] = J[CH_COUNT + ch];
			r->Jwph[ch] = Jw[CH_COUNT + ch];
			r->total += J[ch];
		}
		r->global = objective_global(fp->have, J, fp->jstar);
	}
	if (fp->ncap > 0)
		value += fp->map->penalty(fp, p, L, NULL, NULL);
	if (fp->nstab > 0)
		value += fitmap_stability_penalty(fp, p, L, NULL, NULL);
	return isfinite(value) ? value : HUGE_VAL;
}

/* The Jacobians at p with the ties folded in (ties_fold): the moduli's
 * columns jc of the channels in mask copied to fp->jac_tied, the
 * phases' rows in place.  Returns the copy. */
static const double *
fold_ties(fitprob *fp, const double *p, const double *jc, unsigned mask)
{
	const size_t np = (size_t)fp->m->np, nf = (size_t)fp->t->n;
	size_t k;
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++) {
		double *col = fp->jac_tied + (size_t)ch * np * nf;

		if (mask >> ch & 1u) {
			memcpy(col, jc + (size_t)ch * np * nf,
			    sizeof *col * np * nf);
			for (k = 0; k < nf; k++)
				ties_fold(fp->m, p, col + k, nf);
		}
		if (fp->phmask >> ch & 1u)
			for (k = 0; k < nf; k++)
				ties_fold(fp->m, p, fp->jac_ph +
				    ((size_t)ch * nf + k) * np, 1);
	}
	return fp->jac_tied;
}

int
fitprob_residuals(fitprob *fp, const double *x, double *res, double *jac)
{
	const table *t = fp->t;
	const int nf = t->n, np = fp->m->np;
	double *p = fp->scratch_p, *out = fp->scratch_out, *L = fp->scratch_L;
	double *ph = fp->scratch_ph;
	const double *jc = NULL;
	int i, v, rc, ch;
	unsigned mask;

	expand(fp, x, p, L);
	for (ch = 0, mask = 0; ch < CH_COUNT; ch++)
		mask |= fp->have[ch] ? 1u << ch : 0;
	/* only the channels with data are read below; the Jacobian of the
	 * moduli is by columns, jc[(ch * np + i) * nf + k], in the
	 * workspace, and that of the phases by rows in fp->jac_ph */
	if (jac != NULL)
		rc = response_jacobian_cols_phase(fp->m, p, t->freq, nf, mask,
		    fp->phmask, out, &jc, ph, fp->jac_ph, fp->ws[0]);
	else if (fp->phmask)
		rc = response_jacobian_phase(fp->m, p, t->freq, nf, mask,
		    fp->phmask, out, NULL, ph, NULL, fp->ws[0]);
	else
		rc = response_eval(fp->m, p, t->freq, nf, out, fp->ws[0]);
	if (rc != BD_OK)
		return -1;
	if (jac != NULL && fp->m->ntie > 0)
		jc = fold_ties(fp, p, jc, mask);
	if (fp->objective == FIT_OBJ_GLOBAL) {
		double J[2 * CH_COUNT];

		channel_errors(fp, out, ph, J, NULL);
		for (i = 0; i < fp->ndata; i++) {
			ch = fp->res_ch[i];
			res[i] = (J[ch] - fp->jstar[ch]) * fp->res_w[i];
			if (jac == NULL)
				continue;
			for (v = 0; v < fp->n; v++) {
				double d = 0.0;
				int k;
				for (k = 0; k < nf; k++) {
					double y = t->val[ch][k];
					if (isnan(y))
						continue;
					d += 2.0 * (out[ch * nf + k] - y) *
					    fp->map->chain_row(fp, jc +
					    (size_t)ch * np * nf + k, nf, L, v);
				}
				jac[(size_t)i * fp->n + v] = d * fp->res_w[i];
			}
		}
	} else
		for (i = 0; i < fp->ndata; i++) {
			int ph_row = fp->res_ch[i] >= CH_COUNT;
			int c = fp->res_ch[i] - ph_row * CH_COUNT;
			/* a phase row by rows, a modulus row by columns */
			const double *jrow = ph_row ? fp->jac_ph +
			    ((size_t)c * nf + fp->res_k[i]) * np : jc +
			    (size_t)c * np * nf + fp->res_k[i];
			size_t stride = ph_row ? 1 : (size_t)nf;

			res[i] = value_error(fp, out, ph, fp->res_ch[i],
			    fp->res_k[i]) * fp->res_w[i];
			if (jac == NULL)
				continue;
			for (v = 0; v < fp->n; v++)
				jac[(size_t)i * fp->n + v] = fp->res_w[i] *
				    fp->map->chain_row(fp, jrow, stride, L,
				    v);
		}
	if (fp->ncap > 0)
		fp->map->penalty(fp, p, L, res + fp->ndata, jac ? jac +
		    (size_t)fp->ndata * fp->n : NULL);
	if (fp->nstab > 0 && !isfinite(fitmap_stability_penalty(fp, p, L,
	    res + fp->ndata + fp->ncap, jac ? jac + (size_t)(fp->ndata +
	    fp->ncap) * fp->n : NULL)))
		return -1;
	for (i = 0; i < fp->nres; i++)
		if (!isfinite(res[i]))
			return -1;
	return 0;
}

