/* poles_int.h - what poles.c and poles_sens.c share: the state matrices.
 * Not for other modules; poles.h is the interface. */
#ifndef BIODYN_POLES_INT_H
#define BIODYN_POLES_INT_H

#include "model.h"

#define POLES_INTERNAL __attribute__((visibility("hidden")))

/* Fills a (column-major, n = 2 n3, zeroed by the caller) with the state
 * matrix [0 I; -M^-1 K, -M^-1 C] of m at p on the n3 coordinates that
 * idx numbers (idx[q] < 0: left out).  Returns 0 when an entry is not
 * finite, else 1.  The masses must be positive. */
POLES_INTERNAL int poles_state_matrix(const model *m, const double *p,
    const int *idx, int n3, double *a);
/* The same for a model with rotations (rotation.h). */
POLES_INTERNAL int poles_rot_state_matrix(const model *m, const double *p,
    const int *idx, int n3, double *a);
/* The total M, C and K of a model with rotations on the nq coordinates
 * that idx numbers, into mm, cc, kk (nq x nq, row-major).  Returns 0,
 * or -1 out of memory. */
POLES_INTERNAL int poles_rot_totals(const model *m, const double *p,
    const int *idx, int nq, double *mm, double *cc, double *kk);
/* Solves the real n x n system a x = b (row-major; b n x nr, overwritten
 * by x) by LU with partial pivoting; a is overwritten.  Returns 0, or
 * -1 when a is singular. */
POLES_INTERNAL int poles_real_solve(double *a, double *b, int n, int nr);

#endif
