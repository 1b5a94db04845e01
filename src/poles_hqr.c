/* poles_hqr.c - the eigenvalues alone of one small real matrix, without
 * BLAS calls on vectors of three (poles_hqr.h). */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "poles_hqr.h"

#define A_(i, j) a[((i) - 1) + (size_t)((j) - 1) * n]

/* Balances a by powers of 2 (EISPACK balanc): rows and columns scaled
 * so that their norms agree, which keeps the QR's digits. */
static void
hqr_balance(double *a, int n)
{
	int i, j, last = 0;
	double r, s;

	while (!last) {		/* balanc, radix 2 */
		last = 1;
		for (i = 1; i <= n; i++) {
			double c = 0.0, f = 1.0, g;

			r = 0.0;
			for (j = 1; j <= n; j++)
				if (j != i) {
					c += fabs(A_(j, i));
					r += fabs(A_(i, j));
				}
			if (c == 0.0 || r == 0.0)
				continue;
			g = r / 2.0;
			s = c + r;
			while (c < g) {
				f *= 2.0;
				c *= 4.0;
			}
			g = r * 2.0;
			while (c > g) {
				f /= 2.0;
				c /= 4.0;
			}
			if ((c + r) / f < 0.95 * s) {
				last = 0;
				g = 1.0 / f;
				for (j = 1; j <= n; j++)
					A_(i, j) *= g;
				for (j = 1; j <= n; j++)
					A_(j, i) *= f;
			}
		}
	}
}

/* Reduces a to upper Hessenberg form by stabilised elimination (EISPACK
 * elmhes); the multipliers are not kept. */
static void
hqr_elmhes(double *a, int n)
{
	int m, i, j;
	double x, y, t;

	for (m = 2; m < n; m++) {	/* elmhes */
		x = 0.0;
		i = m;
		for (j = m; j <= n; j++)
			if (fabs(A_(j, m - 1)) > fabs(x)) {
				x = A_(j, m - 1);
				i = j;
			}
		if (i != m) {
			for (j = m - 1; j <= n; j++) {
				t = A_(i, j);
				A_(i, j) = A_(m, j);
				A_(m, j) = t;
			}
			for (j = 1; j <= n; j++) {
				t = A_(j, i);
				A_(j, i) = A_(j, m);
				A_(j, m) = t;
			}
		}
		if (x != 0.0)
			for (i = m + 1; i <= n; i++) {
				y = A_(i, m - 1);
				if (y == 0.0)
					continue;
				y /= x;
				A_(i, m - 1) = 0.0;	/* the multiplier, not kept */
				for (j = m; j <= n; j++)
					A_(i, j) -= y * A_(m, j);
				for (j = 1; j <= n; j++)
					A_(j, m) += y * A_(j, i);
			}
	}
}

/* The balanced Hessenberg QR of one block (poles_hqr without the split). */
static int
hqr_block(double *a, int n, double *wr, double *wi)
{
	int nn, m, l, k, j, its, i, mmin;
	double z, y, x, w, v, u, t, s, r = 0.0, q = 0.0, p = 0.0, anorm = 0.0;

	hqr_balance(a, n);
	hqr_elmhes(a, n);
	for (i = 1; i <= n; i++)	/* hqr */
		for (j = i > 1 ? i - 1 : 1; j <= n; j++)
			anorm += fabs(A_(i, j));
	nn = n;
	t = 0.0;
	while (nn >= 1) {
		its = 0;
		do {
			for (l = nn; l >= 2; l--) {
				s = fabs(A_(l - 1, l - 1)) + fabs(A_(l, l));
				if (s == 0.0)
					s = anorm;
				if (fabs(A_(l, l - 1)) + s == s) {
					A_(l, l - 1) = 0.0;
					break;
				}
			}
			x = A_(nn, nn);
			if (l == nn) {
				wr[nn - 1] = x + t;
				wi[nn - 1] = 0.0;
				nn--;
				continue;
			}
			y = A_(nn - 1, nn - 1);
			w = A_(nn, nn - 1) * A_(nn - 1, nn);
			if (l == nn - 1) {
				p = 0.5 * (y - x);
				q = p * p + w;
				z = sqrt(fabs(q));
				x += t;
				if (q >= 0.0) {
					z = p + copysign(z, p);
					wr[nn - 2] = wr[nn - 1] = x + z;
					if (z != 0.0)
						wr[nn - 1] = x - w / z;
					wi[nn - 2] = wi[nn - 1] = 0.0;
				} else {
					wr[nn - 2] = wr[nn - 1] = x + p;
					wi[nn - 2] = z;
					wi[nn - 1] = -z;
				}
				nn -= 2;
				continue;
			}
			if (its == 60)
				return -1;
			if (its == 10 || its == 20) {	/* exceptional shift */
				t += x;
				for (i = 1; i <= nn; i++)
					A_(i, i) -= x;
				s = fabs(A_(nn, nn - 1)) + fabs(A_(nn - 1, nn - 2));
				y = x = 0.75 * s;
				w = -0.4375 * s * s;
			}
			++its;
			for (m = nn - 2; m >= l; m--) {
				z = A_(m, m);
				r = x - z;
				s = y - z;
				p = (r * s - w) / A_(m + 1, m) + A_(m, m + 1);
				q = A_(m + 1, m + 1) - z - r - s;
				r = A_(m + 2, m + 1);
				s = fabs(p) + fabs(q) + fabs(r);
				p /= s;
				q /= s;
				r /= s;
				if (m == l)
					break;
				u = fabs(A_(m, m - 1)) * (fabs(q) + fabs(r));
				v = fabs(p) * (fabs(A_(m - 1, m - 1)) + fabs(z) +
				    fabs(A_(m + 1, m + 1)));
				if (u + v == v)
					break;
			}
			for (i = m + 2; i <= nn; i++) {
				A_(i, i - 2) = 0.0;
				if (i != m + 2)
					A_(i, i - 3) = 0.0;
			}
			for (k = m; k <= nn - 1; k++) {
				if (k != m) {
					p = A_(k, k - 1);
					q = A_(k + 1, k - 1);
					r = 0.0;
					if (k != nn - 1)
						r = A_(k + 2, k - 1);
					if ((x = fabs(p) + fabs(q) + fabs(r)) != 0.0) {
						p /= x;
						q /= x;
						r /= x;
					}
				}
				s = copysign(sqrt(p * p + q * q + r * r), p);
				if (s == 0.0)
					continue;
				if (k == m) {
					if (l != m)
						A_(k, k - 1) = -A_(k, k - 1);
				} else
					A_(k, k - 1) = -s * x;
				p += s;
				x = p / s;
				y = q / s;
				z = r / s;
				q /= p;
				r /= p;
				for (j = k; j <= nn; j++) {
					p = A_(k, j) + q * A_(k + 1, j);
					if (k != nn - 1) {
						p += r * A_(k + 2, j);
						A_(k + 2, j) -= p * z;
					}
					A_(k + 1, j) -= p * y;
					A_(k, j) -= p * x;
				}
				mmin = nn < k + 3 ? nn : k + 3;
				for (i = l; i <= mmin; i++) {
					p = x * A_(i, k) + y * A_(i, k + 1);
					if (k != nn - 1) {
						p += z * A_(i, k + 2);
						A_(i, k + 2) -= p * r;
					}
					A_(i, k + 1) -= p * q;
					A_(i, k) -= p;
				}
			}
		} while (l < nn - 1);
	}
	return 0;
}
#undef A_

/* The root of i's set in the forest up (path halving). */
static int
find_root(int *up, int i)
{
	while (up[i] != i) {
		up[i] = up[up[i]];
		i = up[i];
	}
	return i;
}

int
poles_hqr(double *a, int n, double *wr, double *wi)
{
	int *up, *idx, i, j, r, q, s, off, nblock = 0, rc = 0;
	double *b;

	if (n <= 2)
		return hqr_block(a, n, wr, wi);
	b = malloc(sizeof *b * (size_t)n * n + sizeof *up * 2 * (size_t)n);
	if (b == NULL)
		return hqr_block(a, n, wr, wi);
	up = (int *)(b + (size_t)n * n);
	idx = up + n;
	/* the coordinates that a nonzero entry joins, either way */
	for (i = 0; i < n; i++)
		up[i] = i;
	for (j = 0; j < n; j++)
		for (i = 0; i < j; i++)
			if (a[i + (size_t)j * n] != 0.0 ||
			    a[j + (size_t)i * n] != 0.0) {
				int ri = find_root(up, i), rj = find_root(up, j);

				if (ri != rj)
					up[ri > rj ? ri : rj] = ri < rj ? ri : rj;
			}
	/* each coordinate's root, once: up[i] == i marks a block's first */
	for (i = 0; i < n; i++) {
		up[i] = find_root(up, i);
		nblock += up[i] == i;
	}
	if (nblock == 1) {
		free(b);
		return hqr_block(a, n, wr, wi);
	}
	/* each block alone, in the order of its first coordinate: a
	 * permutation makes a block diagonal, whose eigenvalues are its
	 * blocks' */
	off = 0;
	for (r = 0; r < n && rc == 0; r++) {
		if (up[r] != r)
			continue;
		for (s = 0, i = r; i < n; i++)
			if (up[i] == r)
				idx[s++] = i;
		for (q = 0; q < s; q++)
			for (i = 0; i < s; i++)
				b[i + (size_t)q * s] = a[idx[i] +
				    (size_t)idx[q] * n];
		rc = hqr_block(b, s, wr + off, wi + off);
		off += s;
	}
	free(b);
	return rc;
}
