/* response_int.h - what the files of the response engine share: the
 * workspace, the lane types and the entry points of each solver.  Not for
 * use outside src/response*.c.
 *
 * Files:
 *   response.c       public functions, workspace, arguments, the driver
 *   response_batch.c what the engines share about a batch once its
 *                    complex responses are known: outputs, sensors,
 *                    phases, adjoint weights, rows, singular frequencies
 *   response_topo.c  the segment graph: edges, forest, elimination order
 *   response_full.c  the coupled engine: 3x3 blocks, outputs, adjoint
 *                    right-hand sides, the Jacobian rows
 *   response_tree.c  block elimination on a forest (lanes)
 *   response_dense.c dense complex LU, for graphs with cycles
 *   response_axes.c  the decoupled-axes engine: x, y and z as three
 *                    scalar problems when K and C are all diagonal
 *
 * Every solver works on LANES frequencies at once, stored side by side
 * ([entry][lane]) so that the innermost loops over lanes vectorise. */
#ifndef BIODYN_RESPONSE_INT_H
#define BIODYN_RESPONSE_INT_H

#include <complex.h>
#include <stddef.h>
#include <string.h>

#include "response.h"

/* The lane kernels are also built for x86-64-v4 (AVX-512) and x86-64-v3
 * (AVX2, FMA), chosen at run time, where the compiler and the loader
 * support it: the default build stays portable.  -DBIODYN_NO_CLONES
 * builds the plain version alone. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__ELF__) && defined(__linux__) && !defined(BIODYN_NO_CLONES)
#define LANE_CLONES __attribute__((target_clones("arch=x86-64-v4", \
    "arch=x86-64-v3", "default")))
#else
#define LANE_CLONES
#endif
/* Lane kernels are inlined into their callers, so each clone gets its
 * own copy. */
#ifdef __GNUC__
#define LANE_INLINE static inline __attribute__((always_inline))
#else
#define LANE_INLINE static inline
#endif

/* The engine's functions and data that its files share, and no other
 * file: prefixed resp_, and hidden from whatever a shared object built
 * of them would export, as Lua's LUAI_FUNC does.  Each file chooses its
 * floating-point contraction itself (the pragma at its top). */
#if defined(__GNUC__) && defined(__ELF__)
#define RESP_INTERNAL extern __attribute__((visibility("hidden")))
#else
#define RESP_INTERNAL extern
#endif

#define CH_STHT_MASK (1u << CH_STHT_X | 1u << CH_STHT_Y | 1u << CH_STHT_Z)
#define CH_APMS_MASK (1u << CH_APMS_X | 1u << CH_APMS_Y | 1u << CH_APMS_Z)
#define CH_ALL_MASK (CH_STHT_MASK | CH_APMS_MASK)

/* Frequencies per batch: one AVX-512 register of doubles. */
#define LANES 8

/* Jacobian entries of one connection in the coupled engine: K, C, eta. */
#define JT_CONN 19

/* LANES frequencies of one 3x3 complex block, row-major. */
typedef struct vblk {
	double re[9][LANES], im[9][LANES];
} vblk;

/* One complex number per axis and lane. */
typedef struct vc3 {
	double re[3][LANES], im[3][LANES];
} vc3;

/* The decoupled-axes engine has little work a segment, so it solves up
 * to AXB batches at once: its loops over segments and what it does once
 * a batch then serve more frequencies.  Five take Table 1's 40
 * frequencies in one go and still fit the level-1 cache of a 5-segment
 * model.  xc holds one complex number per axis and frequency of those
 * batches, the AXL frequencies of an axis side by side. */
#define AXB 5
#define AXL (AXB * LANES)
typedef struct xc {
	double re[3][AXL], im[3][AXL];
} xc;

/* What decides which columns of a Jacobian an engine writes: the
 * engine, the channels, the number of frequencies and the model's
 * layout (response.c, jc_begin). */
#define JC_KEY_MAX (3 + MODEL_LAYOUT_KEY_MAX)

/* Real parts summed over connections: K, eta K and C. */
typedef struct rsum {
	double k[9], ke[9], c[9];
} rsum;

/* The base node's motion and adjoint, as lanes. */
RESP_INTERNAL const double resp_lane_one[LANES], resp_lane_zero[LANES];

struct response_ws {
	int cap_seg, cap_conn;
	char *arena;		/* every array below lives in this block */
	int engine;		/* enum response_engine: what may serve */
	int used;		/* what served the last call */

	/* topology (response_topo.c), rebuilt when the model's
	 * connections or outputs change */
	int topo_valid;
	int nseg, nconn;
	int *from, *to;		/* copy of the connections it was built for */
	int nedge;
	int *eu, *ev;		/* segments of each edge */
	int *conn_edge;		/* edge of a connection, -1 from the base */
	int tree;		/* the segment graph is a forest */
	int *order;		/* elimination order, children first */
	int *parent, *pedge;	/* tree parent and the edge to it, or -1 */
	unsigned char *mark;	/* scratch, two a segment */
	int head, nforce;	/* outputs it was built for */
	int *force;
	int *nfc;		/* times a connection is a force path */
	unsigned char *need;	/* H_j is read by the outputs (tree only) */

	/* per call */
	double *pv;		/* the model's own values when p is NULL */
	unsigned chmask;	/* channels whose Jacobian rows are wanted */
	unsigned phmask;	/* ... and whose phase rows (within chmask) */
	rsum *sd, *sez, *sb;	/* summed parts of D, the edges and B */
	unsigned char *bnz;	/* sb[j] is not zero */

	/* per batch, coupled engine */
	vblk *vz;		/* Z_i of the connections the outputs read */
	vblk *vez;		/* summed Z per edge */
	vblk *vd, *vdinv, *vw;	/* diagonal blocks, inverses, D^-1 Z_e */
	vblk *vh;		/* right-hand side B, then H_j */
	unsigned char *hnz;	/* vh[j] is not known to be zero */
	vblk *vlam;		/* adjoint blocks, two a segment */
	unsigned char *lnz;	/* vlam[j] is not known to be zero */
	double (*jt)[LANES];	/* a channel's Jacobian entries, by lanes */
	double complex *da;	/* dense fallback: LU of A, one a lane */
	double complex *db;	/* dense right-hand sides */
	int *piv;		/* pivots, one set a lane */

	/* the Jacobian by columns (response_jacobian_cols), allocated on
	 * first use; flags a column of a channel, [ch * jc_np + i] */
	double *jc;		/* CH_COUNT * jc_np * jc_nf */
	size_t jc_cap;		/* doubles jc holds */
	int jc_np, jc_nf;	/* the layout of what jc holds */
	unsigned char *jc_nz;	/* the column may hold something but 0 */
	unsigned char *jc_wr;	/* the engine wrote it in this call */
	unsigned char *jc_bad;	/* [k]: frequency k was singular */
	int jc_key[JC_KEY_MAX];	/* what decided the columns last written */
	int jc_nkey;		/* its length, 0 when not known */

	/* per batch, decoupled engine: the same, one complex an axis */
	xc *xd, *xdinv, *xw, *xh, *xz, *xlam;
	double (*xs)[3][3];	/* summed K, eta K, C diagonals per segment */
	double (*xe)[3][3];	/* ... per edge */
	double (*xb)[3][3];	/* ... per right-hand side */
};

/* f += z (u - v) on every lane: the force a connection passes on when
 * its ends move by u and v. */
LANE_INLINE void
lane_force(double *restrict fr, double *restrict fi, const double *zr,
    const double *zi, const double *ur, const double *ui, const double *vr,
    const double *vi)
{
	int l;

	for (l = 0; l < LANES; l++) {
		double dr = ur[l] - vr[l], di = ui[l] - vi[l];

		fr[l] += zr[l] * dr - zi[l] * di;
		fi[l] += zr[l] * di + zi[l] * dr;
	}
}

/* response_topo.c */
void resp_topo_prepare(response_ws *ws, const model *m);

/* Where a call's results go, as the engines see them: a
 * response_request (below) with its masks settled.  jac is by rows or,
 * with bycol, by columns: then wr, unless NULL, gets a 1 for each column
 * written, and badk a 1 for each singular frequency, which
 * response_compute completes.  jph, the phase rows, is by rows either way. */
typedef struct batch_out {
	const double *freq;
	int nf, np;
	unsigned chmask;	/* channels whose Jacobian entries are wanted */
	double *out, *jac, *cs, *ca;
	int bycol;
	unsigned char *wr;	/* [ch * np + i], bycol only */
	unsigned char *badk;	/* [k], bycol only */
	double *ph, *jph;	/* phases (radians) and their rows */
	unsigned phout;		/* the channels whose phases ph gets */
} batch_out;

/* Where jac_put stores the first of its entries: d[l] by columns, d[l *
 * np] by rows; marks the column written. */
LANE_INLINE double *
jac_at(const batch_out *bo, int ch, int i, int k0)
{
	if (!bo->bycol)
		return bo->jac + (size_t)(ch * bo->nf + k0) * bo->np + i;
	if (bo->wr)
		bo->wr[ch * bo->np + i] = 1;
	return bo->jac + ((size_t)ch * bo->np + i) * bo->nf + k0;
}

/* Stores src[0 .. n), the derivatives of channel ch with respect to
 * parameter i at the n frequencies from k0: one stretch of a column by
 * columns, one entry of n rows by rows. */
LANE_INLINE void
jac_put(const batch_out *bo, int ch, int i, int k0, int n,
    const double *restrict src)
{
	double *d = jac_at(bo, ch, i, k0);
	size_t stride = bo->bycol ? 1 : (size_t)bo->np;
	int l;

	if (bo->bycol && n == LANES)
		memcpy(d, src, LANES * sizeof *d);
	else
		for (l = 0; l < n; l++)
			d[l * stride] = src[l];
}

/* As jac_put, for up to AXL frequencies: a whole batch of the decoupled
 * engine is a few vector moves (a memcpy of n bytes would be a call). */
LANE_INLINE void
jac_put_batch(const batch_out *bo, int ch, int i, int k0, int n,
    const double *restrict src)
{
	if (bo->bycol && n == AXL)
		memcpy(jac_at(bo, ch, i, k0), src, AXL * sizeof *src);
	else
		jac_put(bo, ch, i, k0, n, src);
}

/* Where an engine's row routine, run a second time, puts the phase rows
 * of bo: into jph, by rows, whatever the layout of jac. */
LANE_INLINE batch_out
batch_phase_out(const batch_out *bo)
{
	batch_out po = *bo;

	po.jac = bo->jph;
	po.bycol = 0;
	po.wr = po.badk = NULL;
	return po;
}

/* What the engines share about a batch once its complex responses are
 * known: angular frequencies, moduli, sensor gains and the adjoint
 * weights conj(y) / |y| times the gain.
 *
 * Phase rows.  The rows are Re(w dy/dp) with w folded into the adjoint
 * lambda, column by column (one channel each).  The phase phi = arg y
 * has dphi/dp = Im(conj(y) dy/dp) / |y|^2 = Re(w' dy/dp) with w' =
 * -i conj(y) / |y|^2 = -i w / |out|: the same adjoint scaled by -i / |out|
 * a channel.  resp_batch_phase_mode turns br into those weights (wF, and
 * dlf, dlz into the sensor's phase derivatives); each engine scales its
 * lambda by lane_rot and runs its row routine once more. */
typedef struct batch_res {
	double f[LANES], w[LANES], w2[LANES];	/* Hz, rad/s, (rad/s)^2 */
	double o[CH_COUNT][LANES];	/* the moduli */
	/* d ln gain / d fs, / d zeta, of the channels with a sensor; in
	 * phase mode d phase / d fs, / d zeta */
	double dlf[CH_COUNT][LANES], dlz[CH_COUNT][LANES];
	vc3 wS, wF;		/* adjoint weights of STHT and APMS */
	int phase;		/* the weights are the phase's */
	/* with phases asked for: 1 / |out| (0 where out is 0), and the
	 * sensor's d phase / d fs, / d zeta */
	double ps[CH_COUNT][LANES], pdf[CH_COUNT][LANES], pdz[CH_COUNT][LANES];
} batch_res;

/* (re, im) times -i s on every lane: the adjoint of a modulus row
 * turned into that of its phase row (s = batch_res.ps). */
LANE_INLINE void
lane_rot(double *restrict re, double *restrict im, const double *restrict s)
{
	int l;

	for (l = 0; l < LANES; l++) {
		double t = re[l];

		re[l] = im[l] * s[l];
		im[l] = -t * s[l];
	}
}

/* What one call asks of the engine (response.c, response_compute): the
 * frequencies, and where each result goes.  Every pointer but freq may
 * be NULL for a result not wanted.  The public functions of response.h
 * are fills of it.
 *   out[ch * nf + k]               moduli
 *   jac[(ch * nf + k) * np + i]    their derivatives by rows, of the
 *                                  channels of channels; or with
 *                                  by_columns into ws->jc, by columns
 *                                  (response_jacobian_cols), jac unread
 *   cs, ca [(a * nf + k) * 2 + re/im]  complex STHT and APMS
 *   ph[ch * nf + k]                phases of the channels of
 *                                  phase_channels
 *   jph[(ch * nf + k) * np + i]    their rows, by rows either way; read
 *                                  only with ph and a Jacobian
 * A channel of phase_channels gets its modulus rows too. */
typedef struct response_request {
	const double *freq;
	int nf;
	double *out;
	unsigned channels;	/* channels whose Jacobian rows are wanted */
	double *jac;
	int by_columns;
	double *cs, *ca;
	unsigned phase_channels;
	double *ph, *jph;
} response_request;

/* response.c: the one entry behind the public functions.  Checks the
 * arguments, chooses the engine and runs it on what req asks for.
 * Returns BD_OK, BD_ERR_SINGULAR (NAN at the singular frequencies),
 * BD_ERR_INVAL or BD_ERR_NOMEM (by columns). */
RESP_INTERNAL int response_compute(const model *m, const double *p,
    const response_request *req, response_ws *ws);

/* response_batch.c: shared by the engines */
RESP_INTERNAL void resp_batch_omega(const double *freq, int k0, int nl,
    double *w);
RESP_INTERNAL unsigned resp_batch_outputs(const model *m, const double *v,
    const batch_out *bo, int k0, int nl, unsigned bad, const vc3 *ys,
    const vc3 *yf, batch_res *br);
RESP_INTERNAL void resp_batch_rows(const batch_out *bo, int ch, int k0,
    int nl, double **row);
RESP_INTERNAL void resp_batch_sensor_rows(const model *m,
    const batch_res *br, const batch_out *bo, int ch, int k0, int nl);
RESP_INTERNAL void resp_batch_phase_mode(const response_ws *ws,
    batch_res *br);
RESP_INTERNAL int resp_batch_nan(const model *m, const batch_out *bo,
    int k0, int nl, unsigned ok);

/* response_full.c: the coupled engine on frequencies [0, nf) */
RESP_INTERNAL int resp_full_run(const model *m, const double *v,
    const batch_out *bo, response_ws *ws);

/* response_tree.c: on the lanes of the current batch */
RESP_INTERNAL unsigned resp_tree_solve(response_ws *ws, int full);
RESP_INTERNAL void resp_tree_solve_adjoint(response_ws *ws);

/* response_dense.c: on lane l of the current batch */
RESP_INTERNAL int resp_dense_solve(const model *m, response_ws *ws, int l);
RESP_INTERNAL void resp_dense_solve_adjoint(response_ws *ws, int l);

/* response_rot.c: the engine of models with rotations (rotation.h) */
RESP_INTERNAL int resp_rot_run(const model *m, const double *v,
    const batch_out *bo, response_ws *ws);

/* response_axes.c: whether the decoupled engine can serve v, and the
 * engine itself */
RESP_INTERNAL int resp_axes_decoupled(const model *m, const double *v,
    const response_ws *ws);
RESP_INTERNAL int resp_axes_run(const model *m, const double *v,
    const batch_out *bo, response_ws *ws);

#endif
