/* response_rot.c - the engine for models with rotations: the system of
 * rotation.h in generalised coordinates (3 nseg + nrot of them, the mass
 * matrix no longer diagonal), a complex LU a frequency.
 *
 * The decoupled-axes engine does not serve these models: pitch couples x
 * with the angle and roll y, so the per-axis problems are no longer
 * scalar ones on a tree.  But when the terms at the call's values split
 * the coordinates into independent blocks (every off-diagonal K and C
 * entry 0: x with the pitch angles, y with the roll angles, z), each
 * block is factored alone, which costs a few times less than one LU of
 * the whole.  The blocks are found from the terms with a non-zero
 * coefficient; RESPONSE_COUPLED (response_set_engine) keeps one block of
 * every coordinate, the reference the tests compare with.  One LU a
 * frequency serves the three excitation axes and every adjoint.
 *
 * Outputs, excitation along a (P0 = e_a):
 *   STHT_a = q[3 head + a] + g_s q[head's angle for a]   (rotation.h)
 *   F_a    = sum over force connections of Z_i (e_a - q_to), row a
 * Derivatives.  With A q~ = 0 (the base columns hold -B e_a) and y =
 * g^T q + y0(p), dy/dp = dy0/dp + dg/dp . q - lambda^T (dA/dp q~), where
 * A^T lambda = g: one transposed solve per channel, the terms of
 * rot_param_terms for each parameter.  The modulus rows are Re(w dy/dp)
 * with the batch's weights w (response_batch.c), the phase rows Im(dy/dp
 * / y). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "response_int.h"
#include "rotation.h"

typedef double complex cx;

/* What one call keeps: the system's and each parameter's terms, the
 * blocks, the matrix, its LU, and the derivatives of a batch.  The
 * matrix is held with the coordinates in block order: coordinate c is
 * row and column pos[c], ord[pos[c]] = c, block b is [blk[b], blk[b +
 * 1]); the base columns stay n .. n + 2. */
typedef struct rot_work {
	int n, nb, np;		/* coordinates, columns with the base, params */
	rot_term *sys;		/* the system's terms */
	int nsys;
	rot_term *pt;		/* every parameter's terms, in order */
	int *pt0;		/* parameter j's are pt[pt0[j] .. pt0[j + 1]) */
	int *ord, *pos, *blk;	/* n, n and nblk + 1 entries */
	int nblk;
	cx *a;			/* n x nb, row-major, in block order */
	cx *dinv;		/* the inverse of U's diagonal */
	int *piv;		/* row k was swapped with row piv[k] */
	cx *q;			/* 3 x nb: the motion for each excitation */
	cx *lam, *g, *tmp;	/* n each */
	cx *dy;			/* [ch][np][LANES] */
} rot_work;

static void
work_free(rot_work *w)
{
	free(w->sys);
	free(w->pt);
	free(w->pt0);
	free(w->ord);
	free(w->a);
	free(w->piv);
	free(w->q);
	free(w->lam);
	free(w->dy);
}

static int
uf_root(int *up, int i)
{
	while (up[i] != i)
		i = up[i] = up[up[i]];
	return i;
}

/* Splits the coordinates into the blocks that the system's non-zero
 * terms couple (one block when one is asked for), in the order of their
 * first coordinate, each keeping its coordinates' order.  up is scratch
 * of n entries. */
static void
find_blocks(rot_work *w, int one, int *up)
{
	int n = w->n, i, b, k = 0;

	for (i = 0; i < n; i++)
		up[i] = one ? 0 : i;
	for (i = 0; !one && i < w->nsys; i++) {
		const rot_term *t = &w->sys[i];
		int r, c;

		if (t->col >= n)
			continue;
		r = uf_root(up, t->row);
		c = uf_root(up, t->col);
		if (r != c)
			up[r > c ? r : c] = r < c ? r : c;
	}
	for (i = 0; i < n; i++)
		up[i] = uf_root(up, i);
	w->nblk = 0;
	for (b = 0; b < n; b++) {
		if (up[b] != b)
			continue;
		w->blk[w->nblk++] = k;
		for (i = b; i < n; i++)
			if (up[i] == b) {
				w->pos[i] = k;
				w->ord[k++] = i;
			}
	}
	w->blk[w->nblk] = n;
}

/* Builds the terms, the blocks and the room of a call; returns BD_OK or
 * BD_ERR_NOMEM. */
static int
work_init(rot_work *w, const model *m, const double *v, int jac, int one)
{
	rot_term tmp[ROT_MAX_PTERMS];
	int i, j, npt = 0;

	memset(w, 0, sizeof *w);
	w->n = rot_ncoord(m);
	w->nb = w->n + 3;
	w->np = m->np;
	w->sys = malloc(sizeof *w->sys * (size_t)(rot_max_terms(m) + 1));
	w->ord = malloc(sizeof *w->ord * 4 * (size_t)(w->n + 1));
	w->a = malloc(sizeof *w->a * (size_t)(w->n * w->nb + w->n));
	w->piv = malloc(sizeof *w->piv * (size_t)w->n);
	w->q = malloc(sizeof *w->q * 3 * (size_t)w->nb);
	w->lam = malloc(sizeof *w->lam * 3 * (size_t)w->n);
	w->pt0 = malloc(sizeof *w->pt0 * (size_t)(m->np + 1));
	if (!w->sys || !w->ord || !w->a || !w->piv || !w->q || !w->lam ||
	    !w->pt0)
		return BD_ERR_NOMEM;
	w->pos = w->ord + w->n;
	w->blk = w->pos + w->n;
	w->dinv = w->a + (size_t)w->n * w->nb;
	w->g = w->lam + w->n;
	w->tmp = w->g + w->n;
	w->nsys = rot_system_terms(m, v, w->sys);
	/* a term of all-zero coefficients adds nothing */
	for (i = j = 0; i < w->nsys; i++) {
		const rot_term *t = &w->sys[i];

		if (t->m != 0.0 || t->c != 0.0 || t->k != 0.0 || t->ke != 0.0)
			w->sys[j++] = *t;
	}
	w->nsys = j;
	find_blocks(w, one, w->blk + w->n + 1);
	if (!jac)
		return BD_OK;
	for (j = 0; j < m->np; j++)
		npt += rot_param_terms(m, v, j, tmp);
	w->pt = malloc(sizeof *w->pt * (size_t)(npt + 1));
	w->dy = calloc((size_t)CH_COUNT * m->np * LANES, sizeof *w->dy);
	if (!w->pt || !w->dy)
		return BD_ERR_NOMEM;
	for (j = npt = 0; j < m->np; j++) {
		w->pt0[j] = npt;
		npt += rot_param_terms(m, v, j, w->pt + npt);
	}
	w->pt0[m->np] = npt;
	return BD_OK;
}

/* A term's value at s = i om. */
static inline cx
term_at(const rot_term *t, double om)
{
	return CMPLX(t->k - t->m * om * om, t->ke + t->c * om);
}

/* |re| + |im|, the pivot's size. */
static inline double
cx_size(cx z)
{
	return fabs(creal(z)) + fabs(cimag(z));
}

/* 1 / z without the library's guarded division. */
static inline cx
cx_inv(cx z)
{
	double r = creal(z), i = cimag(z), d = r * r + i * i;

	return CMPLX(r / d, -i / d);
}

/* Factors block [b0, b1) of A in place (partial pivoting); the base
 * columns are carried along.  Returns 0, or -1 on a zero or non-finite
 * pivot. */
static int
factor_block(rot_work *w, int b0, int b1)
{
	int n = w->n, nb = w->nb, i, j, k;
	cx *a = w->a;

	for (k = b0; k < b1; k++) {
		int p = k;
		double best = cx_size(a[k * nb + k]);
		cx d;

		for (i = k + 1; i < b1; i++)
			if (cx_size(a[i * nb + k]) > best) {
				best = cx_size(a[i * nb + k]);
				p = i;
			}
		if (!(best > 0.0) || !isfinite(best))
			return -1;
		w->piv[k] = p;
		if (p != k)
			for (j = b0; j < nb; j = j + 1 == b1 ? n : j + 1) {
				cx t = a[k * nb + j];

				a[k * nb + j] = a[p * nb + j];
				a[p * nb + j] = t;
			}
		d = w->dinv[k] = cx_inv(a[k * nb + k]);
		for (i = k + 1; i < b1; i++) {
			cx f = a[i * nb + k] * d;

			a[i * nb + k] = f;
			if (f == 0.0)
				continue;
			for (j = k + 1 < b1 ? k + 1 : n; j < nb;
			    j = j + 1 == b1 ? n : j + 1)
				a[i * nb + j] -= f * a[k * nb + j];
		}
	}
	return 0;
}

/* Assembles A at om and factors each block.  Returns 0, or -1 on a zero
 * or non-finite pivot. */
static int
assemble_lu(rot_work *w, double om)
{
	int n = w->n, nb = w->nb, i, b;
	cx *a = w->a;

	memset(a, 0, sizeof *a * (size_t)n * nb);
	for (i = 0; i < w->nsys; i++) {
		const rot_term *t = &w->sys[i];
		int c = t->col < n ? w->pos[t->col] : t->col;

		a[w->pos[t->row] * nb + c] += term_at(t, om);
	}
	for (b = 0; b < w->nblk; b++)
		if (factor_block(w, w->blk[b], w->blk[b + 1]) != 0)
			return -1;
	return 0;
}

/* The motion for excitation along ax into q (nb entries: q~).  The base
 * column, eliminated with the rest, is the right-hand side's negative. */
static void
solve_motion(const rot_work *w, int ax, cx *q)
{
	int n = w->n, nb = w->nb, i, j, b;
	const cx *a = w->a;
	cx *x = w->tmp;

	for (b = 0; b < w->nblk; b++) {
		int b0 = w->blk[b], b1 = w->blk[b + 1];

		for (i = b1 - 1; i >= b0; i--) {
			cx s = -a[i * nb + n + ax];

			for (j = i + 1; j < b1; j++)
				s -= a[i * nb + j] * x[j];
			x[i] = s * w->dinv[i];
		}
	}
	for (i = 0; i < n; i++)
		q[w->ord[i]] = x[i];
	for (j = 0; j < 3; j++)
		q[n + j] = j == ax;
}

/* lambda = A^-T g: in each block where g is not 0, U^T z = g, L^T y = z,
 * then the row swaps undone in reverse order. */
static void
solve_adjoint(const rot_work *w, const cx *g, cx *lam)
{
	int n = w->n, nb = w->nb, i, j, b;
	const cx *a = w->a;
	cx *x = w->tmp;

	for (b = 0; b < w->nblk; b++) {
		int b0 = w->blk[b], b1 = w->blk[b + 1], nz = 0;

		for (i = b0; i < b1; i++)
			nz |= (x[i] = g[w->ord[i]]) != 0.0;
		if (!nz)
			continue;
		for (i = b0; i < b1; i++) {
			cx s = x[i];

			for (j = b0; j < i; j++)
				s -= a[j * nb + i] * x[j];
			x[i] = s * w->dinv[i];
		}
		for (i = b1 - 1; i >= b0; i--)
			for (j = i + 1; j < b1; j++)
				x[i] -= a[j * nb + i] * x[j];
		for (i = b1 - 1; i >= b0; i--)
			if (w->piv[i] != i) {
				cx t = x[i];

				x[i] = x[w->piv[i]];
				x[w->piv[i]] = t;
			}
	}
	for (i = 0; i < n; i++)
		lam[w->ord[i]] = x[i];
}

/* Z_i[r][c] of connection i at om. */
static inline cx
conn_z(const model *m, const double *v, int i, int r, int c, double om)
{
	const model_conn *cn = &m->conn[i];
	double k = v[cn->k + 3 * r + c];
	double eta = cn->eta >= 0 ? v[cn->eta] : 0.0;

	return CMPLX(k, eta * k + om * v[cn->c + 3 * r + c]);
}

/* The seat force along ax for the motion q~. */
static cx
seat_force(const model *m, const double *v, int ax, const cx *q, int n,
    double om)
{
	cx f = 0.0;
	int k, c;

	for (k = 0; k < m->nforce; k++) {
		int i = m->force[k], to = m->conn[i].to;

		for (c = 0; c < 3; c++)
			f += conn_z(m, v, i, ax, c, om) * (q[n + c] - q[3 * to + c]);
	}
	return f;
}

/* g = d y / d q of channel ch at om (n entries). */
static void
channel_weights(const model *m, const double *v, int ch, double om, cx *g,
    int n)
{
	int ax = ch % 3, k, c, t;

	memset(g, 0, sizeof *g * (size_t)n);
	if (ch < 3) {
		g[3 * m->head + ax] = 1.0;
		if ((t = rot_head_coord(m, ax)) >= 0)
			g[t] += rot_sensor_gain(m, v, om);
		return;
	}
	for (k = 0; k < m->nforce; k++) {
		int i = m->force[k], to = m->conn[i].to;

		for (c = 0; c < 3; c++)
			g[3 * to + c] -= conn_z(m, v, i, ax, c, om);
	}
}

/* d y0 / d v[j] of channel ch: what the output reads of v[j] directly
 * (h.sensor on STHT, the force connections' entries on APMS). */
static cx
direct_term(const model *m, const double *v, int ch, int j, const cx *q,
    int n, double om)
{
	const model_param *p = &m->par[j];
	int ax = ch % 3, t, k, c;
	cx d = 0.0;

	if (ch < 3)
		return j == m->sensor_h && (t = rot_head_coord(m, ax)) >= 0 ?
		    q[t] : 0.0;
	if (p->kind != PAR_K && p->kind != PAR_C && p->kind != PAR_ETA)
		return 0.0;
	for (k = 0; k < m->nforce; k++) {
		int i = m->force[k], to = m->conn[i].to;
		const model_conn *cn = &m->conn[i];

		if (p->owner != i)
			continue;
		if (p->kind == PAR_ETA) {
			for (c = 0; c < 3; c++)
				d += I * v[cn->k + 3 * ax + c] *
				    (q[n + c] - q[3 * to + c]);
		} else if (p->row == ax) {
			double eta = cn->eta >= 0 ? v[cn->eta] : 0.0;
			cx dz = p->kind == PAR_K ? CMPLX(1.0, eta) : CMPLX(0.0, om);

			d += dz * (q[n + p->col] - q[3 * to + p->col]);
		}
	}
	return d;
}

/* The derivatives of channel ch on lane l into w->dy. */
static void
channel_derivs(const model *m, const double *v, rot_work *w, int ch, int l,
    double om)
{
	const cx *q = w->q + (size_t)(ch % 3) * w->nb;
	cx *dy = w->dy + (size_t)ch * w->np * LANES;
	int j, e;

	channel_weights(m, v, ch, om, w->g, w->n);
	solve_adjoint(w, w->g, w->lam);
	for (j = 0; j < w->np; j++) {
		cx d = direct_term(m, v, ch, j, q, w->n, om);

		/* in a system of blocks most terms meet a 0 of lambda or q */
		for (e = w->pt0[j]; e < w->pt0[j + 1]; e++) {
			const rot_term *t = &w->pt[e];

			if (w->lam[t->row] != 0.0 && q[t->col] != 0.0)
				d -= w->lam[t->row] * term_at(t, om) *
				    q[t->col];
		}
		dy[(size_t)j * LANES + l] = d;
	}
}

/* Whether the rows of parameter j are written here (the sensor and seat
 * mass rows are resp_batch_sensor_rows's). */
static int
own_row(const model *m, int j)
{
	int k = m->par[j].kind;

	return k != PAR_SENSOR_F && k != PAR_SENSOR_ZETA && k != PAR_SEAT_MASS;
}

/* The modulus rows (phase 0) or the phase rows (phase 1, into bo as
 * batch_phase_out gives it) of the channels in mask. */
static void
put_rows(const model *m, const double *v, const rot_work *w,
    const batch_out *bo, const batch_res *br, const vc3 *ys, const vc3 *yf,
    unsigned mask, int phase, int k0, int nl, unsigned ok)
{
	double t[LANES];
	int ch, j, l;

	for (ch = 0; ch < CH_COUNT; ch++) {
		const cx *dy = w->dy + (size_t)ch * w->np * LANES;
		const vc3 *wt = ch < 3 ? &br->wS : &br->wF;
		const vc3 *y = ch < 3 ? ys : yf;
		int a = ch % 3;

		if (!(mask >> ch & 1))
			continue;
		for (j = 0; j < w->np; j++) {
			if (!own_row(m, j))
				continue;
			for (l = 0; l < LANES; l++) {
				cx d = dy[(size_t)j * LANES + l], yy;

				t[l] = 0.0;
				if (!(ok >> l & 1))
					continue;
				if (!phase) {
					t[l] = creal(CMPLX(wt->re[a][l],
					    wt->im[a][l]) * d);
					continue;
				}
				yy = CMPLX(y->re[a][l], y->im[a][l]);
				/* the seat mass adds -m.seat w^2 to F */
				if (ch >= 3 && m->seatmass >= 0)
					yy -= v[m->seatmass] * br->w2[l];
				t[l] = yy != 0.0 ? cimag(d / yy) : 0.0;
			}
			jac_put(bo, ch, j, k0, nl, t);
		}
		resp_batch_sensor_rows(m, br, bo, ch, k0, nl);
	}
}

RESP_INTERNAL int
resp_rot_run(const model *m, const double *v, const batch_out *bo,
    response_ws *ws)
{
	rot_work w;
	batch_res br;
	vc3 ys, yf;
	double om[LANES];
	int k0, nl, l, a, ch, t, st = BD_OK, jac = bo->jac != NULL;

	ws->used = RESPONSE_DENSE;
	if (work_init(&w, m, v, jac, ws->engine == RESPONSE_COUPLED) !=
	    BD_OK) {
		work_free(&w);
		return BD_ERR_NOMEM;
	}
	for (k0 = 0; k0 < bo->nf; k0 += LANES) {
		unsigned bad = 0, ok;

		nl = bo->nf - k0 < LANES ? bo->nf - k0 : LANES;
		resp_batch_omega(bo->freq, k0, nl, om);
		memset(&ys, 0, sizeof ys);
		memset(&yf, 0, sizeof yf);
		for (l = 0; l < nl; l++) {
			if (assemble_lu(&w, om[l]) != 0) {
				bad |= 1u << l;
				continue;
			}
			for (a = 0; a < 3; a++) {
				cx *q = w.q + (size_t)a * w.nb, y;

				solve_motion(&w, a, q);
				y = q[3 * m->head + a];
				if ((t = rot_head_coord(m, a)) >= 0)
					y += rot_sensor_gain(m, v, om[l]) * q[t];
				ys.re[a][l] = creal(y);
				ys.im[a][l] = cimag(y);
				y = seat_force(m, v, a, q, w.n, om[l]);
				yf.re[a][l] = creal(y);
				yf.im[a][l] = cimag(y);
			}
			for (ch = 0; jac && ch < CH_COUNT; ch++)
				if (bo->chmask >> ch & 1)
					channel_derivs(m, v, &w, ch, l, om[l]);
		}
		ok = resp_batch_outputs(m, v, bo, k0, nl, bad, &ys, &yf, &br);
		if (jac) {
			put_rows(m, v, &w, bo, &br, &ys, &yf, bo->chmask, 0, k0,
			    nl, ok);
			if (ws->phmask) {
				batch_out po = batch_phase_out(bo);

				resp_batch_phase_mode(ws, &br);
				put_rows(m, v, &w, &po, &br, &ys, &yf, ws->phmask,
				    1, k0, nl, ok);
			}
		}
		if (resp_batch_nan(m, bo, k0, nl, ok) != BD_OK)
			st = BD_ERR_SINGULAR;
	}
	work_free(&w);
	return st;
}
