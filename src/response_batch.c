/* response_batch.c - what the engines share once a batch's complex
 * responses are known: moduli, sensor resonances, phases, adjoint
 * weights, the rows of a Jacobian and singular frequencies.  Below
 * response_full.c and response_axes.c, which call it; it calls neither.
 * response_int.h lists the files. */
#include <math.h>
#include <string.h>
#if defined(__GNUC__) && defined(__x86_64__) && !defined(BIODYN_NO_CLONES)
#include <immintrin.h>
#endif

/* a b + c may be one instruction (FMA): faster, and no less exact.  In
 * ISO C mode GCC keeps them apart unless told.  Above the includes
 * below, so that their inline functions are built the same way. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize ("fp-contract=fast")
#else
#pragma STDC FP_CONTRACT ON
#endif

#include "response_int.h"
#include "util.h"

const double resp_lane_one[LANES] = { 1, 1, 1, 1, 1, 1, 1, 1 };
const double resp_lane_zero[LANES];
_Static_assert(LANES == 8, "resp_lane_one holds 8 lanes");

/* w[l] = 2 pi freq[k0 + l]; the lanes past nl repeat the last frequency,
 * so that every lane holds a well-posed problem. */
void
resp_batch_omega(const double *freq, int k0, int nl, double *w)
{
	int l;

	for (l = 0; l < LANES; l++)
		w[l] = 2.0 * M_PI * freq[k0 + (l < nl ? l : nl - 1)];
}

/* sqrt of the n doubles at x, in place; n is a multiple of LANES.
 * sqrt() may set errno, so a compiler keeps a loop of it scalar; on
 * x86-64 the vector instructions are called directly instead, the widest
 * the processor has. */
#if defined(__GNUC__) && defined(__x86_64__) && !defined(BIODYN_NO_CLONES)
__attribute__((target("avx512f"))) static void
sqrt_avx512(double *x, int n)
{
	int i;

	for (i = 0; i < n; i += 8)
		_mm512_storeu_pd(x + i, _mm512_sqrt_pd(_mm512_loadu_pd(x + i)));
}

__attribute__((target("avx"))) static void
sqrt_avx(double *x, int n)
{
	int i;

	for (i = 0; i < n; i += 4)
		_mm256_storeu_pd(x + i, _mm256_sqrt_pd(_mm256_loadu_pd(x + i)));
}

static void
lane_sqrt(double *x, int n)
{
	int i;

	if (__builtin_cpu_supports("avx512f"))
		sqrt_avx512(x, n);
	else if (__builtin_cpu_supports("avx"))
		sqrt_avx(x, n);
	else
		for (i = 0; i < n; i += 2)
			_mm_storeu_pd(x + i, _mm_sqrt_pd(_mm_loadu_pd(x + i)));
}
#else
static void
lane_sqrt(double *x, int n)
{
	int i;

	for (i = 0; i < n; i++)
		x[i] = sqrt(x[i]);
}
#endif

/* Sensor resonance gain 1 / |1 - r^2 + 2 i zeta r|, r = f / fs, of
 * channel ch (which has one) on every lane, and the derivatives of its
 * logarithm with respect to fs and zeta. */
LANE_INLINE void
sensor_gain(const model *m, const double *v, int ch,
    const double *restrict f, double *restrict g, double *restrict dlf,
    double *restrict dlz)
{
	double fs = v[m->sensor[ch].f], z = v[m->sensor[ch].zeta];
	int l;

	for (l = 0; l < LANES; l++) {
		double r = f[l] / fs, u = 1.0 - r * r;
		double q = u * u + 4.0 * z * z * r * r;

		/* dq/dr = -4 r u + 8 zeta^2 r, dr/dfs = -r / fs */
		dlf[l] = r * (-4.0 * r * u + 8.0 * z * z * r) / (2.0 * q * fs);
		dlz[l] = -4.0 * z * r * r / q;
		g[l] = q;
	}
	lane_sqrt(g, LANES);
	for (l = 0; l < LANES; l++)
		g[l] = 1.0 / g[l];
}

/* The phase of sensor resonance 1 / (1 - r^2 + 2 i zeta r) of channel ch
 * on every lane, -atan2(2 zeta r, 1 - r^2), and its derivatives with
 * respect to fs and zeta. */
static void
sensor_phase(const model *m, const double *v, int ch, const double *f,
    double *th, double *dtf, double *dtz)
{
	double fs = v[m->sensor[ch].f], z = v[m->sensor[ch].zeta];
	int l;

	for (l = 0; l < LANES; l++) {
		double r = f[l] / fs, u = 1.0 - r * r;
		double q = u * u + 4.0 * z * z * r * r;

		th[l] = -atan2(2.0 * z * r, u);
		/* dth/dr = -2 zeta (1 + r^2) / q, dr/dfs = -r / fs */
		dtf[l] = 2.0 * z * r * (1.0 + r * r) / (q * fs);
		dtz[l] = -2.0 * r * u / q;
	}
}

/* The phases of the channels of phout on the lanes in ok into
 * bo->ph: arg y for STHT, arg(-F) for APMS (F / s^2 = -F / w^2), plus
 * the sensor's; and what the phase rows need into br (ps, pdf, pdz).
 * atan2 costs more than a decoupled solve: only the channels asked for
 * get one. */
static void
batch_phases(const model *m, const double *v, const batch_out *bo, int k0,
    int nl, unsigned ok, const vc3 *const *y, unsigned phout,
    batch_res *br)
{
	double th[LANES];
	int ch, l;

	for (ch = 0; ch < CH_COUNT; ch++) {
		double sg = ch < 3 ? 1.0 : -1.0;

		if (!(phout >> ch & 1))
			continue;
		for (l = 0; l < LANES; l++) {
			th[l] = 0.0;
			br->ps[ch][l] = br->o[ch][l] > 0.0 ? 1.0 / br->o[ch][l] :
			    0.0;
		}
		if (m->sensor[ch].f >= 0)
			sensor_phase(m, v, ch, br->f, th, br->pdf[ch],
			    br->pdz[ch]);
		for (l = 0; l < nl; l++)
			if (ok >> l & 1)
				bo->ph[ch * bo->nf + k0 + l] = util_wrap_near(
				    atan2(sg * y[ch / 3]->im[ch % 3][l],
				    sg * y[ch / 3]->re[ch % 3][l]) + th[l]);
	}
}

/* c = a b on every lane. */
LANE_INLINE void
lane_mul(double *restrict c, const double *restrict a,
    const double *restrict b)
{
	int l;

	for (l = 0; l < LANES; l++)
		c[l] = a[l] * b[l];
}

/* From the complex responses ys (STHT) and yf (seat force F) of the nl
 * frequencies from k0: fills br (with the adjoint weights conj(y) / |y|
 * times the gain when bo asks for a Jacobian) and stores the outputs
 * that bo asks for.  Returns the mask of lanes whose solve succeeded
 * (not in bad) and whose responses are finite; the others are left for
 * resp_batch_nan. */
LANE_CLONES unsigned
resp_batch_outputs(const model *m, const double *v, const batch_out *bo, int k0,
    int nl, unsigned bad, const vc3 *restrict ys, const vc3 *restrict yf,
    batch_res *restrict br)
{
	const vc3 *y[2] = { ys, yf };
	const double *gp[CH_COUNT];
	double g[CH_COUNT][LANES], r[CH_COUNT][LANES], fin[LANES], iw2[LANES];
	vc3 fs;
	unsigned ok = 0;
	int a, ch, l, nf = bo->nf;

	/* whole vectors where the batch is whole: a vector read of values
	 * just stored one by one waits for the stores */
	if (nl == LANES)
		memcpy(br->f, bo->freq + k0, sizeof br->f);
	else
		for (l = 0; l < LANES; l++)
			br->f[l] = bo->freq[k0 + (l < nl ? l : nl - 1)];
	for (l = 0; l < LANES; l++) {
		br->w[l] = 2.0 * M_PI * br->f[l];
		br->w2[l] = br->w[l] * br->w[l];
		iw2[l] = 1.0 / br->w2[l];
	}
	/* The seat mass m.seat moves with the base, which pushes it with
	 * m.seat s^2 P0_a = -m.seat w^2 along every axis a: it adds to the
	 * seat force F_a. */
	if (m->seatmass >= 0) {
		fs = *yf;
		for (a = 0; a < 3; a++)
			for (l = 0; l < LANES; l++)
				fs.re[a][l] -= v[m->seatmass] * br->w2[l];
		y[1] = &fs;
	}
	/* the gain of each channel: its sensor's, over w^2 for APMS */
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (m->sensor[ch].f < 0) {
			gp[ch] = ch < 3 ? resp_lane_one : iw2;
			continue;
		}
		sensor_gain(m, v, ch, br->f, g[ch], br->dlf[ch], br->dlz[ch]);
		for (l = 0; l < LANES && ch >= 3; l++)
			g[ch][l] *= iw2[l];
		gp[ch] = g[ch];
	}
	/* STHT is |y|, APMS |F| / w^2 (eqs. 10-15); fin is 0 on the lanes
	 * where every response is finite, NAN elsewhere */
	for (l = 0; l < LANES; l++)
		fin[l] = 0.0;
	for (a = 0; a < 3; a++)
		for (l = 0; l < LANES; l++) {
			double sr = ys->re[a][l], si = ys->im[a][l];
			double fr = y[1]->re[a][l], fi = y[1]->im[a][l];

			r[a][l] = sr * sr + si * si;
			r[3 + a][l] = fr * fr + fi * fi;
			fin[l] += ((sr - sr) + (si - si)) + ((fr - fr) + (fi - fi));
		}
	lane_sqrt(r[0], CH_COUNT * LANES);
	for (ch = 0; ch < CH_COUNT; ch++)
		lane_mul(br->o[ch], r[ch], gp[ch]);
	for (l = 0; l < nl; l++)
		if (!(bad >> l & 1) && fin[l] == 0.0)
			ok |= 1u << l;
	if (bo->out && ok == (1u << LANES) - 1)
		for (ch = 0; ch < CH_COUNT; ch++)
			memcpy(bo->out + ch * nf + k0, br->o[ch], sizeof br->o[ch]);
	else if (bo->out)
		for (l = 0; l < nl; l++)
			for (ch = 0; ch < CH_COUNT && (ok >> l & 1); ch++)
				bo->out[ch * nf + k0 + l] = br->o[ch][l];
	for (l = 0; l < nl && (bo->cs || bo->ca); l++) {
		int k = k0 + l;

		if (!(ok >> l & 1))
			continue;
		for (a = 0; a < 3; a++) {
			if (bo->cs) {
				bo->cs[(a * nf + k) * 2] = ys->re[a][l];
				bo->cs[(a * nf + k) * 2 + 1] = ys->im[a][l];
			}
			if (bo->ca) {
				/* F / s^2 = -F / w^2 */
				bo->ca[(a * nf + k) * 2] = -y[1]->re[a][l] *
				    iw2[l];
				bo->ca[(a * nf + k) * 2 + 1] = -y[1]->im[a][l] *
				    iw2[l];
			}
		}
	}
	if (bo->ph != NULL)
		batch_phases(m, v, bo, k0, nl, ok, y, bo->phout, br);
	br->phase = 0;
	if (bo->jac == NULL)
		return ok;
	/* conj(y) / |y| times the gain, or 0 where y = 0 */
	for (ch = 0; ch < CH_COUNT; ch++) {
		vc3 *wt = ch < 3 ? &br->wS : &br->wF;

		for (l = 0; l < LANES; l++) {
			double pos = r[ch][l] > 0.0;
			double s = pos * gp[ch][l] / (r[ch][l] + (1.0 - pos));

			wt->re[ch % 3][l] = y[ch / 3]->re[ch % 3][l] * s;
			wt->im[ch % 3][l] = -y[ch / 3]->im[ch % 3][l] * s;
		}
	}
	return ok;
}

/* Points row[l] at the Jacobian row of channel ch at frequency k0 + l,
 * l < nl, of a Jacobian by rows.  response_compute has zeroed the rows:
 * the engines write the entries that are not zero. */
void
resp_batch_rows(const batch_out *bo, int ch, int k0, int nl, double **row)
{
	int l;

	for (l = 0; l < nl; l++)
		row[l] = bo->jac + (size_t)(ch * bo->nf + k0 + l) * bo->np;
}

/* The sensor entries of channel ch: d out / d fs = out d ln g / d fs,
 * and likewise for zeta (in phase mode the phase's own derivatives);
 * and on APMS the seat mass's: dF_a / dm.seat =
 * -w^2, so d out / dm.seat = -w^2 Re(wF_a). */
void
resp_batch_sensor_rows(const model *m, const batch_res *br, const batch_out *bo,
    int ch, int k0, int nl)
{
	double t[LANES];
	int l;

	if (ch >= CH_APMS_X && m->seatmass >= 0) {
		for (l = 0; l < LANES; l++)
			t[l] = -br->w2[l] * br->wF.re[ch % 3][l];
		jac_put(bo, ch, m->seatmass, k0, nl, t);
	}
	if (m->sensor[ch].f < 0)
		return;
	for (l = 0; l < LANES; l++)
		t[l] = (br->phase ? 1.0 : br->o[ch][l]) * br->dlf[ch][l];
	jac_put(bo, ch, m->sensor[ch].f, k0, nl, t);
	for (l = 0; l < LANES; l++)
		t[l] = (br->phase ? 1.0 : br->o[ch][l]) * br->dlz[ch][l];
	jac_put(bo, ch, m->sensor[ch].zeta, k0, nl, t);
}

/* Turns br, whose modulus rows are done, into the phase's weights
 * (response_int.h): wF times -i / |out|, the sensor's phase
 * derivatives.  The engine scales its lambda likewise. */
void
resp_batch_phase_mode(const response_ws *ws, batch_res *br)
{
	int a;

	for (a = 0; a < 3; a++)
		if (ws->phmask >> (CH_APMS_X + a) & 1)
			lane_rot(br->wF.re[a], br->wF.im[a],
			    br->ps[CH_APMS_X + a]);
	memcpy(br->dlf, br->pdf, sizeof br->dlf);
	memcpy(br->dlz, br->pdz, sizeof br->dlz);
	br->phase = 1;
}

/* Marks frequency k as singular in every requested output: NAN in out,
 * cs, ca and ph, in the Jacobian rows of the channels asked for (by
 * columns, response_compute writes them once the engine is done) and in
 * every phase row. */
static void
put_nan(const model *m, int k, const batch_out *bo)
{
	int ch, a, i, nf = bo->nf;

	if (bo->jac && bo->bycol)
		bo->badk[k] = 1;
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (bo->out)
			bo->out[ch * nf + k] = NAN;
		if (bo->ph)
			bo->ph[ch * nf + k] = NAN;
		for (i = 0; i < m->np; i++) {
			if (bo->jac && !bo->bycol && (bo->chmask >> ch & 1))
				bo->jac[(size_t)(ch * nf + k) * m->np + i] = NAN;
			if (bo->jph)
				bo->jph[(size_t)(ch * nf + k) * m->np + i] = NAN;
		}
	}
	for (a = 0; a < 3; a++) {
		if (bo->cs)
			bo->cs[(a * nf + k) * 2] = bo->cs[(a * nf + k) * 2 + 1] =
			    NAN;
		if (bo->ca)
			bo->ca[(a * nf + k) * 2] = bo->ca[(a * nf + k) * 2 + 1] =
			    NAN;
	}
}

/* Puts NAN at the lanes of the batch not in ok; returns BD_OK when they
 * all are, else BD_ERR_SINGULAR. */
int
resp_batch_nan(const model *m, const batch_out *bo, int k0, int nl, unsigned ok)
{
	int l;

	if (ok == (1u << nl) - 1)
		return BD_OK;
	for (l = 0; l < nl; l++)
		if (!(ok >> l & 1))
			put_nan(m, k0 + l, bo);
	return BD_ERR_SINGULAR;
}
