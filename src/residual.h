/* residual.h - what a fitted model gets wrong on one channel.
 *
 * Given the measured values y and the model's yhat at n frequencies, the
 * analysis puts the residual r = y - yhat into noise units z = r / sigma
 * and asks: is it random or structured (runs test, lag-1 autocorrelation),
 * does it hold localised peaks or dips, does it drift with frequency?  The
 * answers are numbers in a struct; the front end decides what to say.
 *
 * Also here: the information criteria used to compare a base model with an
 * extended one, the frequency blocks used to cross-validate them, and the
 * low-frequency checks that tell a mass error from a stiffness error. */
#ifndef BIODYN_RESIDUAL_H
#define BIODYN_RESIDUAL_H

#include "model.h"
#include "status.h"
#include "table.h"

#define RESIDUAL_MAX_FEATURES 8

/* Where the noise level sigma_k came from. */
enum residual_noise {
	RESIDUAL_NOISE_SD,		/* the measured standard deviations */
	RESIDUAL_NOISE_RELATIVE,	/* estimated, sigma_k = c |y_k| */
	RESIDUAL_NOISE_CONSTANT		/* estimated, sigma_k = c */
};

typedef struct residual_options {
	double alpha;		/* significance of the randomness tests: 0.01 */
	double feature_z;	/* a feature reaches this |smoothed z|: 3 */
	double feature_rel;	/* ... and this many times the median
				 * |smoothed z|, so that a misfit everywhere
				 * is not a list of features: 3 */
	double rel_floor;	/* least relative noise c: 1e-4 */
	double mag_floor;	/* |y| below this fraction of the median |y|
				 * counts as that fraction, so that a zero
				 * measured value has finite noise: 0.05 */
	double lowfreq_z;	/* low-frequency check: flag beyond this many
				 * noise units: 2 */
	int lowfreq_n;		/* lowest measured points it averages: 3 */
} residual_options;

/* A peak (measured above the model) or a dip (below) of the smoothed z. */
typedef struct residual_feature {
	double f_hz;		/* centre, parabolic interpolation on f */
	double width_hz;	/* full width at half maximum of smoothed z */
	double size;		/* smoothed z at the centre, signed, noise units */
	int sign;		/* +1 peak, -1 dip */
	int index;		/* input index of the extreme point */
	int open;		/* 1 when the half-maximum width runs into an
				 * end of the data (a lower bound then) */
} residual_feature;

/* Everything residual_analyse finds.  The three arrays have the input's
 * length n and are owned by the report (residual_report_free); entries of
 * points that were skipped are NAN. */
typedef struct residual_report {
	int n;			/* input length */
	int nused;		/* points with finite y, yhat (and sd > 0) */
	double *r;		/* y - yhat */
	double *sigma;		/* noise level used for each point */
	double *z;		/* r / sigma */

	/* noise */
	int noise;		/* enum residual_noise */
	double noise_c;		/* c of the estimated model (relative: a
				 * fraction of |y|; constant: units of y);
				 * NAN when sd was given */
	double noise_exponent;	/* slope of log |successive difference of r|
				 * on log |y|: near 1 for relative noise,
				 * near 0 for constant noise; NAN if unknown */
	double noise_exponent_se;	/* its standard error */

	/* size */
	double chi2;		/* sum of z^2 */
	double chi2_n;		/* chi2 / nused, without degrees of freedom */
	double rms_rel;		/* root mean square of r / |y| */

	/* randomness: Wald-Wolfowitz runs test on the signs of r */
	int npos, nneg;		/* positive and negative residuals (zeros
				 * are left out) */
	int runs;		/* number of runs of equal sign */
	double runs_expected;	/* 2 npos nneg / (npos + nneg) + 1 */
	double runs_z;		/* (runs - expected) / sd; negative when
				 * there are too few runs (long stretches) */
	double runs_p;		/* two-sided p value, erfc(|z| / sqrt 2);
				 * NAN when one sign is absent */
	/* lag-1 autocorrelation of z about zero, not about its mean: an
	 * offset is structure too.  Under white noise it is about
	 * N(0, 1/nused). */
	double acf1;
	double acf1_z;		/* acf1 sqrt(nused) */
	double acf1_p;		/* two-sided p value */
	int structured;		/* runs_p or acf1_p below alpha */

	/* localised features, largest |size| first */
	int nfeature;
	residual_feature feature[RESIDUAL_MAX_FEATURES];
	int nfeature_all;	/* how many there were before the cut at 8 */

	/* trends: least-squares slopes with scatter-based t statistics */
	double slope_z_logf;	/* dz / d ln f, noise units a neper of f */
	double t_z_logf;
	double slope_rel_f;	/* d (r/|y|) / d f, per Hz, weights
				 * (|y| / sigma)^2 */
	double t_rel_f;
} residual_report;

/* Result of the low-frequency asymptote check of one channel. */
typedef struct residual_lowfreq {
	int npts;		/* lowest measured points averaged */
	double f_hi;		/* highest frequency among them */
	double mean;		/* their mean measured value */
	double model_mean;	/* the model's mean at the same points */
	double sigma_mean;	/* noise of the mean */
	double expected;	/* STHT: 1; APMS: the model's total mass */
	double dev;		/* (mean - expected) / sigma_mean */
	double supported_mass;	/* APMS: mass the seat carries = mean, kg;
				 * NAN for STHT */
	int flag;		/* STHT: |dev| > lowfreq_z; APMS: dev >
				 * lowfreq_z (more mass than the model has) */
} residual_lowfreq;

residual_options residual_default_options(void);

/* Analyses one channel.  f (Hz, increasing), y and yhat have n entries;
 * y is NAN where nothing was measured.  sd is NULL or the measured
 * standard deviations; a point whose sd is not positive is skipped.
 * Without sd the noise is estimated (see residual.c) and rep->noise says
 * how.  opt may be NULL for the defaults.  On success rep owns three
 * arrays to be released with residual_report_free.  Returns BD_OK,
 * BD_ERR_NODATA with fewer than 4 usable points, BD_ERR_NOMEM, or
 * BD_ERR_INVAL (also when f is not positive and strictly increasing); on
 * error rep holds nothing to free. */
int residual_analyse(const double *f, const double *y, const double *yhat,
    const double *sd, int n, const residual_options *opt,
    residual_report *rep, bd_error *err);
void residual_report_free(residual_report *rep);

/* Low-frequency asymptote of channel ch (enum channel of model.h).
 * STHT tends to 1 as f -> 0; APMS tends to the mass the seat supports,
 * which cannot exceed total_mass.  sigma is the noise of each point (for
 * example rep->sigma); y NAN or sigma not positive skips a point.  yhat
 * may be NULL.  Returns BD_OK, BD_ERR_NODATA or BD_ERR_INVAL. */
int residual_lowfreq_check(int ch, const double *f, const double *y,
    const double *yhat, const double *sigma, int n, double total_mass,
    const residual_options *opt, residual_lowfreq *out, bd_error *err);

/* Information criteria of a least-squares fit with unknown noise variance,
 * rss the residual sum of squares of n points, k fitted parameters:
 *   AIC  = n ln(rss/n) + 2k
 *   AICc = AIC + 2k(k+1) / (n-k-1)	(+inf when n-k-1 <= 0)
 *   BIC  = n ln(rss/n) + k ln n
 * Smaller is better; only differences between fits of the same data mean
 * anything.  NAN when n < 1 or rss is not positive. */
double residual_aic(double rss, int n, int k);
double residual_aicc(double rss, int n, int k);
double residual_bic(double rss, int n, int k);

/* The criteria of m's fit to t, counted one way for report, compare,
 * diagnose and the --results rows:
 *   n     the measured values the objective weighs: moduli, and phases
 *         where they are fitted; never the penalty rows of psd or stable;
 *   k     the free variables under the constraint (72, not 84, for the
 *         off-diagonal pairs tied by symmetric or psd), + 1 for the noise
 *         level, + extra (a fitted number that is no parameter);
 *   chi2  the sum of the squared data residuals of the objective: noise
 *         units under weighted and noise, the plain sum of J_i under sum
 *         (and under global or channel, which have no residual a value).
 * objective FIT_OBJ_AUTO is resolved for t.  A model with nothing free
 * has k = 1 + extra.  Returns BD_OK, or fitprob_init's error (no data,
 * weighted without sd, out of memory), ic then untouched. */
typedef struct residual_ic {
	int n, k;
	double chi2, aicc, bic;
	int trust;		/* residual_aicc_trust(n, k) */
} residual_ic;
int residual_criteria(const model *m, const table *t, int constraint,
    int objective, int extra, residual_ic *ic, bd_error *err);

/* How far AICc can be trusted with k parameters (counted as above) for n
 * points.  RESIDUAL_AICC_MEANINGLESS when n - k - 1 <= 0: AICc is +inf
 * and compares nothing.  RESIDUAL_AICC_UNRELIABLE when 2k > n, fewer
 * than two points a parameter: the correction 2k(k+1)/(n-k-1) is then
 * larger than AIC's own penalty 2k and grows without bound as k nears
 * n, so it, not the fit, decides a comparison; the standard errors rest
 * on rss/(n-k), a variance with fewer degrees of freedom than there are
 * parameters.  RESIDUAL_AICC_OK otherwise. */
enum { RESIDUAL_AICC_OK, RESIDUAL_AICC_UNRELIABLE,
	RESIDUAL_AICC_MEANINGLESS };
int residual_aicc_trust(int n, int k);

/* Splits indices 0..n-1 into nblocks contiguous blocks of sizes that
 * differ by at most one, in order: block_of[i] = floor(i nblocks / n).
 * Returns BD_OK, or BD_ERR_INVAL unless 1 <= nblocks <= n. */
int residual_cv_blocks(int n, int nblocks, int *block_of);

/* Splits indices 0..n-1 into nfolds interleaved folds: fold_of[i] =
 * i mod nfolds, so that every fold spans the whole frequency range and a
 * held-out point always has measured neighbours.  Contiguous blocks make
 * cross-validation an extrapolation test, which a resonance near the end
 * of a block fails whatever the model.  Returns BD_OK, or BD_ERR_INVAL
 * unless 1 <= nfolds <= n. */
int residual_cv_interleaved(int n, int nfolds, int *fold_of);

/* Short name of a noise model: "sd", "relative", "constant". */
const char *residual_noise_name(int noise);

#endif
