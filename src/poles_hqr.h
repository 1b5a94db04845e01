/* poles_hqr.h - the eigenvalues alone of one small real matrix. */
#ifndef BIODYN_POLES_HQR_H
#define BIODYN_POLES_HQR_H

/* Eigenvalues only of the real n x n matrix a (column-major, destroyed)
 * into wr, wi: balancing, reduction to Hessenberg form by stabilised
 * elimination and the Francis double-shift QR (EISPACK balanc, elmhes
 * and hqr, as Numerical Recipes gives them), written out so that no
 * call goes to BLAS for vectors of three.  Returns 0, or -1 when the QR
 * did not converge (the caller then asks LAPACK). */
int poles_hqr(double *a, int n, double *wr, double *wi);

#endif
