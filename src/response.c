/* response.c - the public face of the response engine (response.h): the
 * workspace, argument checks, the choice of engine and the Jacobian by
 * columns that the workspace keeps.  The engines are in response_full.c
 * (with response_tree.c and response_dense.c) and response_axes.c, what
 * they share in response_batch.c; response_int.h lists the files. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* a b + c may be one instruction (FMA): faster, and no less exact.  In
 * ISO C mode GCC keeps them apart unless told.  Above the includes
 * below, so that their inline functions are built the same way. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize ("fp-contract=fast")
#else
#pragma STDC FP_CONTRACT ON
#endif

#include "response_int.h"

/* ------------------------------------------------------------- workspace */

/* Lays the workspace's arrays out in one block at base and returns its
 * size in bytes; with base NULL it only measures.  Every array starts on
 * a 64-byte boundary. */
static size_t
ws_layout(response_ws *ws, char *base)
{
	size_t off = 0;
	int ns = ws->cap_seg, nc = ws->cap_conn, n3 = 3 * ws->cap_seg;

#define CARVE(field, count) do {					\
	size_t sz_ = ((size_t)(count) * sizeof *ws->field + 63) & ~(size_t)63; \
	if (base)							\
		ws->field = (void *)(base + off);			\
	off += sz_;							\
} while (0)
	CARVE(from, nc);
	CARVE(to, nc);
	CARVE(eu, nc);
	CARVE(ev, nc);
	CARVE(conn_edge, nc);
	CARVE(order, ns);
	CARVE(parent, ns);
	CARVE(pedge, ns);
	CARVE(mark, 2 * ns);
	CARVE(force, nc);
	CARVE(nfc, nc);
	CARVE(need, ns);
	CARVE(pv, MODEL_MAX_PARAM);
	CARVE(sd, ns);
	CARVE(sez, nc);
	CARVE(sb, ns);
	CARVE(bnz, ns);
	CARVE(vz, nc);
	CARVE(vez, nc);
	CARVE(vd, ns);
	CARVE(vdinv, ns);
	CARVE(vw, ns);
	CARVE(vh, ns);
	CARVE(hnz, ns);
	CARVE(vlam, 2 * ns);
	CARVE(lnz, 2 * ns);
	CARVE(jt, JT_CONN * nc + ns);
	CARVE(da, (size_t)LANES * n3 * n3);
	CARVE(db, (size_t)n3 * 6);
	CARVE(piv, (size_t)LANES * n3);
	CARVE(xd, ns);
	CARVE(xdinv, ns);
	CARVE(xw, ns);
	CARVE(xh, ns);
	CARVE(xz, nc);
	CARVE(xlam, 2 * ns + 1);
	CARVE(xs, ns);
	CARVE(xe, nc);
	CARVE(xb, ns);
#undef CARVE
	return off;
}

response_ws *
response_alloc(const model *m, int nfreq)
{
	response_ws *ws;
	void *arena;
	size_t size;

	if (m == NULL || nfreq < 0)
		return NULL;
	ws = calloc(1, sizeof *ws);
	if (ws == NULL)
		return NULL;
	ws->cap_seg = m->nseg > 0 ? m->nseg : 1;
	ws->cap_conn = m->nconn > 0 ? m->nconn : 1;
	size = ws_layout(ws, NULL);
	/* the lane kernels load whole cache lines */
	if (posix_memalign(&arena, 64, size) != 0) {
		free(ws);
		return NULL;
	}
	memset(arena, 0, size);
	ws->arena = arena;
	ws_layout(ws, ws->arena);
	return ws;
}

void
response_free(response_ws *ws)
{
	if (ws == NULL)
		return;
	free(ws->jc);
	free(ws->jc_nz);
	free(ws->jc_bad);
	free(ws->arena);
	free(ws);
}

void
response_set_engine(response_ws *ws, int engine)
{
	ws->engine = engine == RESPONSE_COUPLED ? RESPONSE_COUPLED :
	    RESPONSE_AUTO;
}

int
response_engine_used(const response_ws *ws)
{
	return ws->used;
}

/* ---------------------------------------------------------------- driver */

static int
check_args(const model *m, const double *freq, int nf, response_ws *ws)
{
	int k;

	if (m == NULL || ws == NULL || nf < 0 || (nf > 0 && freq == NULL))
		return BD_ERR_INVAL;
	if (m->nseg < 1 || m->nseg > ws->cap_seg || m->nconn > ws->cap_conn ||
	    m->np > MODEL_MAX_PARAM)
		return BD_ERR_INVAL;
	if (m->head < 0 || m->head >= m->nseg)
		return BD_ERR_INVAL;
	for (k = 0; k < m->nforce; k++)
		if (m->force[k] < 0 || m->force[k] >= m->nconn)
			return BD_ERR_INVAL;
	for (k = 0; k < nf; k++)
		if (!(freq[k] > 0.0) || !isfinite(freq[k]))
			return BD_ERR_INVAL;
	return BD_OK;
}

/* Makes room in ws for a Jacobian by columns of np parameters at nf
 * frequencies, and marks every column that may hold something other
 * than 0 in that layout.  Returns BD_OK or BD_ERR_NOMEM. */
static int
jc_reserve(response_ws *ws, int np, int nf)
{
	size_t need = (size_t)CH_COUNT * np * nf, nflag = CH_COUNT *
	    (size_t)MODEL_MAX_PARAM;

	if (ws->jc_nz == NULL) {
		ws->jc_nz = calloc(2 * nflag, 1);
		if (ws->jc_nz == NULL)
			return BD_ERR_NOMEM;
		ws->jc_wr = ws->jc_nz + nflag;
	}
	if (need > ws->jc_cap || ws->jc == NULL) {
		unsigned char *bad = calloc(nf > 0 ? nf : 1, 1);
		double *jc = calloc(need > 0 ? need : 1, sizeof *jc);

		if (jc == NULL || bad == NULL) {
			free(jc);
			free(bad);
			return BD_ERR_NOMEM;
		}
		free(ws->jc);
		free(ws->jc_bad);
		ws->jc = jc;
		ws->jc_bad = bad;
		ws->jc_cap = need;
		/* all zeros */
		memset(ws->jc_nz, 0, nflag);
		ws->jc_nkey = 0;
	} else if (np != ws->jc_np || nf != ws->jc_nf) {
		memset(ws->jc_nz, 1, (size_t)CH_COUNT * np);
		ws->jc_nkey = 0;
	}
	ws->jc_np = np;
	ws->jc_nf = nf;
	return BD_OK;
}

/* After an engine has filled a Jacobian by columns: the columns of the
 * channels asked for that held something before and were not written
 * now become 0 (unless bo->wr is NULL: the engine wrote the columns of
 * the last call), and the singular frequencies NAN in every column. */
static void
jc_finish(const batch_out *bo, response_ws *ws, int singular)
{
	int ch, i, k, np = bo->np, nf = bo->nf;

	for (ch = 0; ch < CH_COUNT && bo->wr != NULL; ch++) {
		unsigned char *nz = ws->jc_nz + ch * np, *wr = ws->jc_wr +
		    ch * np;

		if (!(bo->chmask >> ch & 1))
			continue;
		/* mostly the same columns as last time: look at 8 flags at
		 * once for one that held something and was not written */
		for (i = 0; i < np; i += 8) {
			uint64_t a = 0, b = 0;
			int n = np - i < 8 ? np - i : 8, j;

			memcpy(&a, nz + i, n);
			memcpy(&b, wr + i, n);
			for (j = 0; (a & ~b) && j < n; j++)
				if (nz[i + j] && !wr[i + j])
					memset(ws->jc + ((size_t)ch * np + i + j) *
					    nf, 0, (size_t)nf * sizeof *ws->jc);
		}
		memcpy(nz, wr, np);
		memset(wr, 0, np);
	}
	if (singular)
		ws->jc_nkey = 0;
	for (k = 0; k < nf && singular; k++) {
		if (!ws->jc_bad[k])
			continue;
		ws->jc_bad[k] = 0;
		for (ch = 0; ch < CH_COUNT; ch++)
			for (i = 0; i < np && (bo->chmask >> ch & 1); i++) {
				ws->jc[((size_t)ch * np + i) * nf + k] = NAN;
				ws->jc_nz[ch * np + i] = 1;
			}
	}
}

/* By columns: whether the call about to run writes other columns than
 * the last one on ws, and if so sets bo->wr so that the engine marks the
 * columns it writes.  Which columns an engine writes is decided by the
 * engine, the channels, the frequencies and the layout of m's
 * parameters (model_layout_key): a call with the same key as the last
 * writes the same columns, and the flags of which hold zeros stand. */
static void
jc_begin(const model *m, int engine, batch_out *bo, response_ws *ws)
{
	int key[JC_KEY_MAX], nkey;

	key[0] = engine;
	key[1] = (int)bo->chmask;
	key[2] = bo->nf;
	nkey = 3 + model_layout_key(m, key + 3);
	if (nkey != ws->jc_nkey ||
	    memcmp(key, ws->jc_key, nkey * sizeof *key) != 0) {
		bo->wr = ws->jc_wr;
		memcpy(ws->jc_key, key, nkey * sizeof *key);
		ws->jc_nkey = nkey;
	}
}

int
response_compute(const model *m, const double *p,
    const response_request *req, response_ws *ws)
{
	batch_out bo = { req->freq, req->nf, m ? m->np : 0,
	    req->channels & CH_ALL_MASK, req->out, req->jac, req->cs, req->ca,
	    req->by_columns, NULL, NULL, req->ph, req->jph,
	    req->phase_channels & CH_ALL_MASK };
	unsigned phmask = bo.phout;
	const double *v;
	int st, ch, axes, nf = req->nf;

	st = check_args(m, req->freq, nf, ws);
	if (st != BD_OK)
		return st;
	if (bo.bycol) {
		st = jc_reserve(ws, m->np, nf);
		if (st != BD_OK)
			return st;
		bo.jac = ws->jc;
		bo.badk = ws->jc_bad;
	}
	if (p == NULL) {
		model_get_values(m, ws->pv);
		v = ws->pv;
	} else
		v = p;
	resp_topo_prepare(ws, m);
	if (bo.jph == NULL || bo.ph == NULL || bo.jac == NULL)
		phmask = 0, bo.jph = NULL;
	/* a channel with phase rows gets its modulus rows too */
	bo.chmask = ws->chmask = bo.chmask | phmask;
	ws->phmask = phmask;
	axes = m->nrot == 0 && ws->engine == RESPONSE_AUTO &&
	    resp_axes_decoupled(m, v, ws);
	if (bo.bycol)
		jc_begin(m, axes ? RESPONSE_AXES : ws->tree && m->nrot == 0 ?
		    RESPONSE_TREE : RESPONSE_DENSE, &bo, ws);
	/* a channel's rows are one block: one memset is much cheaper than
	 * one a row */
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (bo.jac != NULL && !bo.bycol && (bo.chmask >> ch & 1))
			memset(bo.jac + (size_t)ch * nf * m->np, 0,
			    (size_t)nf * m->np * sizeof *bo.jac);
		if (phmask >> ch & 1)
			memset(bo.jph + (size_t)ch * nf * m->np, 0,
			    (size_t)nf * m->np * sizeof *bo.jph);
	}
	/* models with rotations: generalised coordinates (response_rot.c) */
	st = m->nrot > 0 ? resp_rot_run(m, v, &bo, ws) : axes ?
	    resp_axes_run(m, v, &bo, ws) : resp_full_run(m, v, &bo, ws);
	if (bo.bycol)
		jc_finish(&bo, ws, st == BD_ERR_SINGULAR);
	return st;
}

/* ------------------------------------------------------ public functions */

int
response_eval(const model *m, const double *p, const double *freq, int nf,
    double *out, response_ws *ws)
{
	response_request req = { .freq = freq, .nf = nf, .out = out };

	return response_compute(m, p, &req, ws);
}

int
response_jacobian(const model *m, const double *p, const double *freq,
    int nf, double *out, double *jac, response_ws *ws)
{
	response_request req = { .freq = freq, .nf = nf, .out = out,
	    .channels = CH_ALL_MASK, .jac = jac };

	return response_compute(m, p, &req, ws);
}

int
response_complex(const model *m, const double *p, const double *freq,
    int nf, double *stht, double *apms, response_ws *ws)
{
	response_request req = { .freq = freq, .nf = nf, .cs = stht,
	    .ca = apms };

	return response_compute(m, p, &req, ws);
}

int
response_jacobian_channels(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, double *out, double *jac,
    response_ws *ws)
{
	response_request req = { .freq = freq, .nf = nf, .out = out,
	    .channels = channels, .jac = jac };

	return response_compute(m, p, &req, ws);
}

int
response_phase(const model *m, const double *p, const double *freq,
    int nf, double *out, double *ph, response_ws *ws)
{
	response_request req = { .freq = freq, .nf = nf, .out = out,
	    .phase_channels = CH_ALL_MASK, .ph = ph };

	return response_compute(m, p, &req, ws);
}

int
response_jacobian_phase(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, unsigned phase_channels,
    double *out, double *jac, double *ph, double *jph, response_ws *ws)
{
	response_request req = { .freq = freq, .nf = nf, .out = out,
	    .channels = channels, .jac = jac,
	    .phase_channels = phase_channels, .ph = ph, .jph = jph };

	if (ph == NULL || (jac != NULL && phase_channels && jph == NULL))
		return BD_ERR_INVAL;
	return response_compute(m, p, &req, ws);
}

int
response_jacobian_cols(const model *m, const double *p, const double *freq,
    int nf, unsigned channels, double *out, const double **jac,
    response_ws *ws)
{
	return response_jacobian_cols_phase(m, p, freq, nf, channels, 0, out,
	    jac, NULL, NULL, ws);
}

int
response_jacobian_cols_phase(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, unsigned phase_channels,
    double *out, const double **jac, double *ph, double *jph,
    response_ws *ws)
{
	response_request req = { .freq = freq, .nf = nf, .out = out,
	    .channels = channels, .by_columns = 1,
	    .phase_channels = phase_channels, .ph = ph, .jph = jph };
	int st;

	if (jac == NULL || (phase_channels && (ph == NULL || jph == NULL)))
		return BD_ERR_INVAL;
	*jac = NULL;
	st = response_compute(m, p, &req, ws);
	if (st == BD_OK || st == BD_ERR_SINGULAR)
		*jac = ws->jc;
	return st;
}
