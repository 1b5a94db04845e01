/* poles_hqr.h - the eigenvalues alone of one small real matrix. */
#ifndef BIODYN_POLES_HQR_H
#define BIODYN_POLES_HQR_H

/* Eigenvalues only of the real n x n matrix a (column-major, destroyed)
 * into wr, wi: balancing, reduction to Hessenberg form by stabilised
 * elimination and the Francis double-shift QR (EISPACK balanc, elmhes
 * and hqr, as Numerical Recipes gives them), written out so that no
 * call goes to BLAS for vectors of three.  The coordinates are first
 * split into the blocks that no nonzero entry joins (a model whose axes
 * no off-diagonal entry couples has three), and each block is solved
 * alone: three blocks of 10 cost about a ninth of one of 30.  The
 * eigenvalues come block by block, in the order of each block's first
 * coordinate.  Returns 0, or -1 when the QR did not converge (the
 * caller then asks LAPACK). */
int poles_hqr(double *a, int n, double *wr, double *wi);

#endif
