/* response.h - frequency responses of a model (eqs. 4-15) and their
 * analytic derivatives.
 *
 * For each excitation axis a the base moves as P0 = e_a; the segments
 * answer with P = A(s)^-1 B(s) e_a, s = j 2 pi f.  The system matrix A is
 * shared by the three axes and made of 3x3 blocks on the segment graph, so
 * one block elimination per frequency serves all three (eqs. 4-8).
 *
 *   STHT_a(f) = |P_head,a / P0_a|                     (eqs. 10-12)
 *   APMS_a(f) = |F_a| / |s^2 P0_a|, F = sum over force connections of
 *               Z_i (P0 - P_to), Z_i = K_i (1 + i eta_i) + s C_i  (eqs. 13-15)
 *               plus m.seat s^2 P0 when the model has a seat mass
 *
 * A channel with a sensor resonance is multiplied by its modulus.  All
 * functions are re-entrant: each thread uses its own workspace.
 *
 * When every off-diagonal K and C entry of every connection is 0 in the
 * values given, x, y and z do not interact: the responses are then
 * computed as three scalar problems on the segment tree, which is several
 * times cheaper and gives the same results (and the same derivatives:
 * those with respect to off-diagonal entries are exactly 0 there).  This
 * is decided from the values on each call; callers do nothing. */
#ifndef BIODYN_RESPONSE_H
#define BIODYN_RESPONSE_H

#include "model.h"

typedef struct response_ws response_ws;

/* Workspace for models of m's size (segments, connections, parameters)
 * and up to nfreq frequencies.  Returns NULL when out of memory.  The
 * workspace may be reused for any model no larger than m. */
response_ws *response_alloc(const model *m, int nfreq);
void response_free(response_ws *ws);

/* Evaluates all six channel moduli at nf frequencies (Hz, positive).
 * p holds the values of all m->np parameters, or is NULL for the model's
 * own.  out[ch * nf + k] is channel ch at freq[k].  Returns BD_OK, or
 * BD_ERR_SINGULAR when the system cannot be solved at some frequency (the
 * entries there are then NAN), or BD_ERR_INVAL. */
int response_eval(const model *m, const double *p, const double *freq,
    int nf, double *out, response_ws *ws);

/* As response_eval, and also the derivatives of every output with respect
 * to every parameter (frozen or not):
 * jac[(ch * nf + k) * m->np + i] = d out[ch * nf + k] / d p_i.
 * jac may be NULL. */
int response_jacobian(const model *m, const double *p, const double *freq,
    int nf, double *out, double *jac, response_ws *ws);

/* As response_jacobian, but fills only the Jacobian rows of the channels
 * whose bit (1u << ch) is set in channels; the other rows of jac are left
 * as they were.  out is filled whole.  Fits whose data lack some channels
 * skip their adjoint solves this way. */
int response_jacobian_channels(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, double *out, double *jac,
    response_ws *ws);

/* As response_jacobian_channels, but the derivatives go by columns into
 * memory that ws owns, and *jac is set to it:
 *   (*jac)[(ch * m->np + i) * nf + k] = d out[ch * nf + k] / d p_i
 * for the channels asked for; the other channels' entries mean nothing.
 * The memory is allocated on the first call and stays valid, and read
 * only, until the next call on ws or response_free.  The workspace knows
 * which of its columns hold zeros and does not write them again: a
 * diagonal model's Jacobian, mostly zeros, costs about what its other
 * entries cost.  Returns as response_jacobian (with *jac set also on
 * BD_ERR_SINGULAR), or BD_ERR_NOMEM, or BD_ERR_INVAL (*jac NULL). */
int response_jacobian_cols(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, double *out,
    const double **jac, response_ws *ws);
/* As response_eval, and the phases of all six channels: ph[ch * nf + k]
 * = arg H_ch(j 2 pi freq[k]) in radians, wrapped to (-pi, pi], H being
 * P_head,a / P0_a for STHT and F_a / (s^2 P0_a) for APMS, each times
 * its sensor resonance 1 / (1 - r^2 + 2 i zeta r) when it has one (whose
 * modulus response_eval applies).  out may be NULL. */
int response_phase(const model *m, const double *p, const double *freq,
    int nf, double *out, double *ph, response_ws *ws);

/* As response_jacobian_channels, and the phases (as response_phase) of
 * the channels of phase_channels into ph, with their rows:
 * jph[(ch * nf + k) * m->np + i] = d ph[ch * nf + k] / d p_i (the
 * derivative of the phase itself, which the wrap does not change).  A
 * channel of phase_channels gets its modulus rows too.  ph must not be
 * NULL; jac may be, for the values alone (then jph is not read); jph
 * must not be NULL when jac is not and phase_channels is not 0.  The
 * other rows of ph, jac and jph are left as they were, except at a
 * singular frequency, where every row of ph and jph is NAN, and the
 * rows of jac of the channels of channels and phase_channels. */
int response_jacobian_phase(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, unsigned phase_channels,
    double *out, double *jac, double *ph, double *jph, response_ws *ws);

/* As response_jacobian_cols, and the phases of the channels of
 * phase_channels into ph with their rows into jph, both as
 * response_jacobian_phase (the phase rows by rows, in the caller's
 * memory; the modulus columns of those channels are written too).  ph
 * and jph may be NULL only when phase_channels is 0. */
int response_jacobian_cols_phase(const model *m, const double *p,
    const double *freq, int nf, unsigned channels, unsigned phase_channels,
    double *out, const double **jac, double *ph, double *jph,
    response_ws *ws);

/* Complex head and seat-force responses, for phase plots and checks:
 * stht[(a * nf + k) * 2 + {0,1}] = re, im of P_head,a / P0_a, and likewise
 * apms for F_a / (s^2 P0_a), without sensor resonances.  Either may be NULL. */
int response_complex(const model *m, const double *p, const double *freq,
    int nf, double *stht, double *apms, response_ws *ws);

/* Which engine serves the calls on a workspace.  RESPONSE_AUTO, the
 * default, takes the decoupled-axes engine whenever the values allow it;
 * RESPONSE_COUPLED always solves the coupled 3x3-block system (for tests
 * and benchmarks that compare the two; a model with rotations then
 * solves one LU of every coordinate, not its independent blocks). */
enum response_engine {
	RESPONSE_AUTO,
	RESPONSE_COUPLED,
	/* what response_engine_used reports */
	RESPONSE_AXES,		/* three scalar problems on a forest */
	RESPONSE_TREE,		/* 3x3 block elimination on a forest */
	RESPONSE_DENSE		/* dense LU: the segment graph has a cycle */
};
void response_set_engine(response_ws *ws, int engine);

/* The engine that served the last call on ws whose arguments were valid
 * (RESPONSE_AXES, RESPONSE_TREE or RESPONSE_DENSE), or RESPONSE_AUTO
 * before any such call. */
int response_engine_used(const response_ws *ws);

#endif
