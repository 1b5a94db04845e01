/* response_check.c - a dense long-double solve of eqs. 4-15 as the
 * reference for the response engine.
 *
 * The system is assembled as response.c documents it: the diagonal block
 * of segment j is m_j s^2 I plus Z_i of every connection touching j, the
 * block between the two ends of a connection is -Z_i (the same matrix at
 * both ends, DESIGN.md section 1), and a connection from the base puts Z_i
 * on the right-hand side.  Z_i = K_i (1 + i eta_i) + s C_i.  The three
 * excitation axes are the three columns of the right-hand side.  Complex
 * numbers are written out as pairs of long doubles, so the arithmetic
 * stays in extended precision (C99's long double complex would too, but
 * its multiplication goes through a library call for infinities). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "poles.h"
#include "response_check.h"
#include "rotation.h"
#include "util.h"

typedef struct lcx {
	long double re, im;
} lcx;

static inline lcx
lcx_mul(lcx a, lcx b)
{
	lcx r = { a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re };
	return r;
}

static inline long double
lcx_abs2(lcx a)
{
	return a.re * a.re + a.im * a.im;
}

/* a / b */
static inline lcx
lcx_div(lcx a, lcx b)
{
	long double d = lcx_abs2(b);
	lcx r = { (a.re * b.re + a.im * b.im) / d,
		(a.im * b.re - a.re * b.im) / d };
	return r;
}

/* Z_i(s) at w = 2 pi f into z (9 entries, row-major). */
static void
conn_z(const model *m, const double *v, int i, long double w, lcx *z)
{
	const model_conn *c = &m->conn[i];
	long double eta = c->eta >= 0 ? v[c->eta] : 0.0;
	int j;

	for (j = 0; j < 9; j++) {
		z[j].re = v[c->k + j];
		z[j].im = eta * v[c->k + j] + w * v[c->c + j];
	}
}

/* Sensor gain of channel ch at f (1 without a sensor), as response.c. */
static long double
gain(const model *m, const double *v, int ch, long double f)
{
	long double r, u;

	if (m->sensor[ch].f < 0)
		return 1.0L;
	r = f / v[m->sensor[ch].f];
	u = 1.0L - r * r;
	return 1.0L / sqrtl(u * u + 4.0L * v[m->sensor[ch].zeta] *
	    v[m->sensor[ch].zeta] * r * r);
}

/* Solves A X = B at one frequency (n = 3 nseg unknowns, 3 right-hand
 * sides, both row-major in a and b) by LU with partial pivoting; X
 * overwrites b.  Returns 0, or -1 on a zero pivot. */
static int
lu_solve(int n, lcx *a, lcx *b)
{
	int i, j, k, c;

	for (k = 0; k < n; k++) {
		int piv = k;
		lcx t;

		for (i = k + 1; i < n; i++)
			if (lcx_abs2(a[i * n + k]) > lcx_abs2(a[piv * n + k]))
				piv = i;
		if (!(lcx_abs2(a[piv * n + k]) > 0.0L))
			return -1;
		if (piv != k) {
			for (j = 0; j < n; j++) {
				t = a[k * n + j];
				a[k * n + j] = a[piv * n + j];
				a[piv * n + j] = t;
			}
			for (c = 0; c < 3; c++) {
				t = b[k * 3 + c];
				b[k * 3 + c] = b[piv * 3 + c];
				b[piv * 3 + c] = t;
			}
		}
		for (i = k + 1; i < n; i++) {
			lcx f = lcx_div(a[i * n + k], a[k * n + k]);

			for (j = k + 1; j < n; j++) {
				lcx p = lcx_mul(f, a[k * n + j]);
				a[i * n + j].re -= p.re;
				a[i * n + j].im -= p.im;
			}
			for (c = 0; c < 3; c++) {
				lcx p = lcx_mul(f, b[k * 3 + c]);
				b[i * 3 + c].re -= p.re;
				b[i * 3 + c].im -= p.im;
			}
		}
	}
	for (k = n - 1; k >= 0; k--)
		for (c = 0; c < 3; c++) {
			lcx s = b[k * 3 + c];

			for (j = k + 1; j < n; j++) {
				lcx p = lcx_mul(a[k * n + j], b[j * 3 + c]);
				s.re -= p.re;
				s.im -= p.im;
			}
			b[k * 3 + c] = lcx_div(s, a[k * n + k]);
		}
	return 0;
}

/* Component r of node's motion for excitation a (the base moves as e_a). */
static lcx
node_motion(const lcx *x, int node, int r, int a)
{
	lcx u = { node < 0 ? (long double)(r == a) : 0.0L, 0.0L };

	return node < 0 ? u : x[(3 * node + r) * 3 + a];
}

/* The system of a model with rotations at w into a and b, from the terms
 * of rotation.h: a base column goes to the right-hand side, negated. */
static void
rot_system(const model *m, long double w, lcx *a, lcx *b, const rot_term *t,
    int nt)
{
	int n = rot_ncoord(m), i;

	for (i = 0; i < nt; i++) {
		long double re = t[i].k - (long double)t[i].m * w * w;
		long double im = t[i].ke + (long double)t[i].c * w;

		if (t[i].col < n) {
			a[t[i].row * n + t[i].col].re += re;
			a[t[i].row * n + t[i].col].im += im;
		} else {
			b[t[i].row * 3 + t[i].col - n].re -= re;
			b[t[i].row * 3 + t[i].col - n].im -= im;
		}
	}
}

/* The six moduli at one frequency into o.  A model with rotations has
 * its nt terms in t (rotation.h). */
static int
one_freq(const model *m, const double *v, double f, lcx *a, lcx *b,
    double *o, const rot_term *t, int nt)
{
	int n = rot_ncoord(m), i, j, r, c, q, ax, ch;
	long double w = 2.0L * (long double)M_PI * f;
	lcx z[9];

	memset(a, 0, sizeof *a * (size_t)n * n);
	memset(b, 0, sizeof *b * (size_t)n * 3);
	if (m->nrot > 0) {
		rot_system(m, w, a, b, t, nt);
		goto solve;
	}
	for (j = 0; j < m->nseg; j++)
		for (r = 0; r < 3; r++)
			a[(3 * j + r) * n + 3 * j + r].re -= w * w *
			    v[m->seg[j].mass];
	for (i = 0; i < m->nconn; i++) {
		int u = m->conn[i].from, e = m->conn[i].to;

		conn_z(m, v, i, w, z);
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				lcx zz = z[3 * r + c];
				lcx *d = &a[(3 * e + r) * n + 3 * e + c];

				d->re += zz.re;
				d->im += zz.im;
				if (u < 0) {
					b[(3 * e + r) * 3 + c].re += zz.re;
					b[(3 * e + r) * 3 + c].im += zz.im;
					continue;
				}
				d = &a[(3 * u + r) * n + 3 * u + c];
				d->re += zz.re;
				d->im += zz.im;
				d = &a[(3 * u + r) * n + 3 * e + c];
				d->re -= zz.re;
				d->im -= zz.im;
				d = &a[(3 * e + r) * n + 3 * u + c];
				d->re -= zz.re;
				d->im -= zz.im;
			}
	}
solve:
	if (lu_solve(n, a, b) != 0)
		return -1;
	for (ax = 0; ax < 3; ax++) {
		lcx h = b[(3 * m->head + ax) * 3 + ax], fsum = { 0.0L, 0.0L };
		int th = rot_head_coord(m, ax);

		/* the head sensor's height and tilt (rotation.h), in long
		 * double: h.sensor - g / w^2 with the tilt */
		if (th >= 0) {
			long double gs = m->sensor_h >= 0 ? v[m->sensor_h] : 0.0;

			if (m->tilt)
				gs -= (long double)MODEL_G / (w * w);
			h.re += gs * b[th * 3 + ax].re;
			h.im += gs * b[th * 3 + ax].im;
		}

		o[ax] = (double)(sqrtl(lcx_abs2(h)) * gain(m, v, ax, f));
		for (q = 0; q < m->nforce; q++) {
			int k = m->force[q];

			conn_z(m, v, k, w, z);
			for (c = 0; c < 3; c++) {
				lcx pu = node_motion(b, m->conn[k].from, c, ax);
				lcx pe = node_motion(b, m->conn[k].to, c, ax);
				lcx d = { pu.re - pe.re, pu.im - pe.im };
				lcx t = lcx_mul(z[3 * ax + c], d);

				fsum.re += t.re;
				fsum.im += t.im;
			}
		}
		/* the seat mass moves with the base: F_a += m.seat s^2 P0_a,
		 * as in response.c */
		if (m->seatmass >= 0)
			fsum.re -= (long double)v[m->seatmass] * w * w;
		o[3 + ax] = (double)(sqrtl(lcx_abs2(fsum)) / (w * w) *
		    gain(m, v, 3 + ax, f));
	}
	for (ch = 0; ch < CH_COUNT; ch++)
		if (!isfinite(o[ch]))
			return -1;
	return 0;
}

int
response_reference(const model *m, const double *p, const double *freq,
    int nf, double *out)
{
	int n = rot_ncoord(m), k, ch, rc = BD_OK, nt = 0;
	double *v = NULL, o[CH_COUNT];
	lcx *a, *b;
	rot_term *t = NULL;

	if (m->nseg < 1 || m->head < 0 || m->head >= m->nseg || nf < 0)
		return BD_ERR_INVAL;
	a = malloc(sizeof *a * ((size_t)n * n + (size_t)n * 3));
	if (p == NULL && (v = malloc(sizeof *v * (size_t)(m->np + 1))) != NULL) {
		model_get_values(m, v);
		p = v;
	}
	if (a == NULL || p == NULL) {
		free(a);
		free(v);
		return BD_ERR_NOMEM;
	}
	b = a + (size_t)n * n;
	if (m->nrot > 0) {
		t = malloc(sizeof *t * (size_t)rot_max_terms(m));
		if (t == NULL) {
			free(a);
			free(v);
			return BD_ERR_NOMEM;
		}
		nt = rot_system_terms(m, p, t);
	}
	for (k = 0; k < nf; k++) {
		if (!(freq[k] > 0.0) || one_freq(m, p, freq[k], a, b, o, t,
		    nt) != 0) {
			for (ch = 0; ch < CH_COUNT; ch++)
				out[ch * nf + k] = NAN;
			rc = freq[k] > 0.0 ? BD_ERR_SINGULAR : BD_ERR_INVAL;
			continue;
		}
		for (ch = 0; ch < CH_COUNT; ch++)
			out[ch * nf + k] = o[ch];
	}
	free(t);
	free(a);
	free(v);
	return rc;
}

int
response_check(const model *m, const double *p, const double *freq, int nf,
    unsigned channels, response_ws *ws, response_accuracy *acc)
{
	double *eng = malloc(sizeof *eng * (size_t)(2 * CH_COUNT * nf + 1));
	double *ref = eng + CH_COUNT * nf;
	int k, ch, rc;

	memset(acc, 0, sizeof *acc);
	if (eng == NULL)
		return BD_ERR_NOMEM;
	rc = response_eval(m, p, freq, nf, eng, ws);
	if (rc == BD_OK)
		rc = response_reference(m, p, freq, nf, ref);
	for (k = 0; rc == BD_OK && k < nf; k++) {
		int bad = 0;

		for (ch = 0; ch < CH_COUNT; ch++) {
			double e = eng[ch * nf + k], r = ref[ch * nf + k], d;

			if (!(channels & 1u << ch))
				continue;
			d = fabs(e - r) / (fabs(r) > 1e-300 ? fabs(r) : 1.0);
			if (!(d <= acc->worst_rel)) {
				acc->worst_rel = isnan(d) ? HUGE_VAL : d;
				acc->worst_freq = freq[k];
				acc->worst_ch = ch;
			}
			bad |= !(d <= RESPONSE_CHECK_RTOL);
		}
		acc->nbad += bad;
	}
	free(eng);
	return rc;
}

/* The points where response_peaks_check evaluates the model: every
 * measured frequency, RESPONSE_PEAK_SUB inside each interval, and the
 * damped frequencies of the modes in (freq[0], freq[nf - 1]). */
static int
peak_points(const double *freq, int nf, const poles_report *pr, int npr,
    double *pt)
{
	int k, j, n = 0;

	for (k = 0; k < nf; k++) {
		pt[n++] = freq[k];
		if (k + 1 == nf)
			break;
		for (j = 1; j <= RESPONSE_PEAK_SUB; j++)
			pt[n++] = freq[k] + (freq[k + 1] - freq[k]) * j /
			    (RESPONSE_PEAK_SUB + 1.0);
	}
	for (j = 0; j < npr; j++) {
		double fd = pr->im[j] / (2.0 * M_PI);

		if (pr->im[j] > 0.0 && fd > freq[0] && fd < freq[nf - 1])
			pt[n++] = fd;
	}
	return n;
}

/* The damping ratio of the mode whose damped frequency is nearest f. */
static double
nearest_zeta(const poles_report *pr, int npr, double f)
{
	double best = HUGE_VAL, zeta = NAN;
	int j;

	for (j = 0; j < npr; j++) {
		double fd = pr->im[j] / (2.0 * M_PI);
		double mag = hypot(pr->re[j], pr->im[j]);

		if (pr->im[j] > 0.0 && fabs(fd - f) < best && mag > 0.0) {
			best = fabs(fd - f);
			zeta = -pr->re[j] / mag;
		}
	}
	return zeta;
}

int
response_peaks_check(const model *m, const double *p, const double *freq,
    int nf, unsigned channels, const unsigned char *has,
    response_peaks *pk)
{
	poles_report *pr = malloc(sizeof *pr);
	double *pt = NULL, *out = NULL;
	response_ws *ws = NULL;
	int npr = 0, npt, rc = BD_ERR_NOMEM, ch, k;

	memset(pk, 0, sizeof *pk);
	pk->zeta = NAN;
	if (nf < 2) {
		free(pr);
		return BD_OK;
	}
	if (pr != NULL && poles_compute(m, p, pr, NULL) == BD_OK)
		npr = pr->n;
	pt = malloc(sizeof *pt * ((size_t)nf * (RESPONSE_PEAK_SUB + 1) +
	    POLES_MAX));
	if (pr == NULL || pt == NULL)
		goto out;
	npt = peak_points(freq, nf, pr, npr, pt);
	qsort(pt, (size_t)npt, sizeof *pt, util_cmp_double);
	out = malloc(sizeof *out * (size_t)CH_COUNT * npt);
	ws = response_alloc(m, npt);
	if (out == NULL || ws == NULL)
		goto out;
	rc = response_eval(m, p, pt, npt, out, ws);
	if (rc != BD_OK)
		goto out;
	for (ch = 0; ch < CH_COUNT; ch++) {
		const double *y = out + (size_t)ch * npt;
		int prev = -1, i = 0;

		if (!(channels & 1u << ch))
			continue;
		for (k = 0; k < nf; k++) {
			int at, top = -1;
			double ends;

			if (has != NULL && !has[ch * nf + k])
				continue;
			while (pt[i] < freq[k])
				i++;
			at = i;
			if (prev >= 0) {
				int j;

				ends = fmax(y[prev], y[at]);
				for (j = prev + 1; j < at; j++)
					if (top < 0 || y[j] > y[top])
						top = j;
				if (top >= 0 && ends > 0.0 &&
				    y[top] > RESPONSE_PEAK_RATIO * ends)
					pk->npeak++;
				if (top >= 0 && ends > 0.0 &&
				    y[top] / ends > pk->ratio) {
					pk->ratio = y[top] / ends;
					pk->freq = pt[top];
					pk->value = y[top];
					pk->end_value = ends;
					pk->lo = pt[prev];
					pk->hi = pt[at];
					pk->ch = ch;
				}
			}
			prev = at;
		}
	}
	if (pk->ratio > 0.0 && npr > 0)
		pk->zeta = nearest_zeta(pr, npr, pk->freq);
out:
	response_free(ws);
	free(out);
	free(pt);
	free(pr);
	return rc;
}
