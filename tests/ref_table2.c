/* ref_table2.c - the paper's Table 2 against Table 1, computed here by an
 * independent dense solver, compared with what `biodyn` prints.
 *
 * This test shares no code with the engine: it parses both shipped files
 * itself, works in the paper's own coordinate order (x, z, y), assembles
 * the 15x15 complex system of eqs. 4-8 densely, solves it by Gaussian
 * elimination in long double, and builds the 30x30 state matrix for
 * LAPACK's dgeev.
 *
 * Table 2 mixes entries from 1e-2 to 1e14, so the system is badly
 * conditioned: any double precision solve, biodyn's included, is only good
 * to about cond * DBL_EPSILON.  The reference works in long double and
 * estimates cond from the ratio of its largest to smallest pivot; the
 * comparison allows exactly that much. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tap.h"

#define NS 5
#define N (3 * NS)

extern void dgeev_(char *, char *, int *, double *, int *, double *,
    double *, double *, int *, double *, int *, double *, int *, int *);

static double K[6][3][3], C[6][3][3];
static const double mass[NS] = { 13.416, 8.66, 19.971, 8.28, 5.237 };
/* connections: from (0 = seat/backrest, else segment 1..5) to segment */
static const int cfrom[6] = { 0, 1, 2, 3, 0, 3 };
static const int cto[6] = { 1, 2, 3, 4, 3, 5 };

static int
read_table2(const char *path)
{
	FILE *fp = fopen(path, "r");
	char line[256];
	int n = 0;

	if (fp == NULL)
		return -1;
	while (fgets(line, sizeof line, fp)) {
		int i, j, i2, j2;
		double kv, cv;
		char k, c;

		if (sscanf(line, "%c_{%1d%1d} %lf %c_{%1d%1d} %lf", &k, &i, &j,
		    &kv, &c, &i2, &j2, &cv) != 8)
			continue;
		/* j = 1..9 row-major over the paper's (x, z, y) */
		K[i - 1][(j - 1) / 3][(j - 1) % 3] = kv;
		C[i - 1][(j - 1) / 3][(j - 1) % 3] = cv;
		n++;
	}
	fclose(fp);
	return n;
}

static int nf;
static double freq[64], meas[64][3];	/* paper order x, z, y */

static int
read_table1(const char *path)
{
	FILE *fp = fopen(path, "r");
	char line[256];

	if (fp == NULL)
		return -1;
	nf = 0;
	while (fgets(line, sizeof line, fp) && nf < 64) {
		double f, x, y, z;

		/* the shipped file's columns: freq, stht_x, stht_y, stht_z */
		if (sscanf(line, "%lf %lf %lf %lf", &f, &x, &y, &z) != 4)
			continue;
		freq[nf] = f;
		meas[nf][0] = x;
		meas[nf][1] = z;
		meas[nf][2] = y;
		nf++;
	}
	fclose(fp);
	return nf;
}

typedef long double complex cplx;
static long double pivot_max, pivot_min;

/* Solves A x = b in place by Gaussian elimination with partial pivoting,
 * recording the pivot magnitudes. */
static int
solve(cplx A[N][N], cplx b[N])
{
	int i, j, k, p;

	for (k = 0; k < N; k++) {
		p = k;
		for (i = k + 1; i < N; i++)
			if (cabsl(A[i][k]) > cabsl(A[p][k]))
				p = i;
		if (cabsl(A[p][k]) == 0.0)
			return -1;
		if (cabsl(A[p][k]) > pivot_max)
			pivot_max = cabsl(A[p][k]);
		if (pivot_min == 0.0 || cabsl(A[p][k]) < pivot_min)
			pivot_min = cabsl(A[p][k]);
		if (p != k) {
			for (j = 0; j < N; j++) {
				cplx t = A[k][j];
				A[k][j] = A[p][j];
				A[p][j] = t;
			}
			cplx t = b[k];
			b[k] = b[p];
			b[p] = t;
		}
		for (i = k + 1; i < N; i++) {
			cplx f = A[i][k] / A[k][k];
			for (j = k; j < N; j++)
				A[i][j] -= f * A[k][j];
			b[i] -= f * b[k];
		}
	}
	for (i = N - 1; i >= 0; i--) {
		for (j = i + 1; j < N; j++)
			b[i] -= A[i][j] * b[j];
		b[i] /= A[i][i];
	}
	return 0;
}

/* STHT along paper axis a at f: |P5_a| with P0 = e_a (eqs. 4-12). */
static double
stht(double f, int a)
{
	cplx A[N][N], b[N], s = I * 2 * (long double)M_PI * f;
	int i, r, c;

	memset(A, 0, sizeof A);
	memset(b, 0, sizeof b);
	for (i = 0; i < NS; i++)
		for (r = 0; r < 3; r++)
			A[3 * i + r][3 * i + r] += mass[i] * s * s;
	for (i = 0; i < 6; i++) {
		int t = cto[i] - 1, u = cfrom[i] - 1;
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				cplx z = K[i][r][c] + s * C[i][r][c];
				A[3 * t + r][3 * t + c] += z;
				if (u >= 0) {
					A[3 * u + r][3 * u + c] += z;
					A[3 * t + r][3 * u + c] -= z;
					A[3 * u + r][3 * t + c] -= z;
				} else if (c == a)
					b[3 * t + r] += z;
			}
	}
	if (solve(A, b) != 0)
		return NAN;
	return (double)cabsl(b[3 * 4 + a]);
}

/* Stability of [0 I; -M^-1 K, -M^-1 C] with the base fixed. */
static int
stable(void)
{
	static double S[2 * N][2 * N], Kt[N][N], Ct[N][N];
	double wr[2 * N], wi[2 * N], work[8 * N], dummy;
	int i, r, c, n = 2 * N, lwork = 8 * N, one = 1, info;
	char no = 'N';
	double *col = malloc(sizeof(double) * 4 * N * N);

	memset(Kt, 0, sizeof Kt);
	memset(Ct, 0, sizeof Ct);
	for (i = 0; i < 6; i++) {
		int t = cto[i] - 1, u = cfrom[i] - 1;
		for (r = 0; r < 3; r++)
			for (c = 0; c < 3; c++) {
				Kt[3 * t + r][3 * t + c] += K[i][r][c];
				Ct[3 * t + r][3 * t + c] += C[i][r][c];
				if (u >= 0) {
					Kt[3 * u + r][3 * u + c] += K[i][r][c];
					Kt[3 * t + r][3 * u + c] -= K[i][r][c];
					Kt[3 * u + r][3 * t + c] -= K[i][r][c];
					Ct[3 * u + r][3 * u + c] += C[i][r][c];
					Ct[3 * t + r][3 * u + c] -= C[i][r][c];
					Ct[3 * u + r][3 * t + c] -= C[i][r][c];
				}
			}
	}
	memset(S, 0, sizeof S);
	for (r = 0; r < N; r++) {
		S[r][N + r] = 1.0;
		for (c = 0; c < N; c++) {
			S[N + r][c] = -Kt[r][c] / mass[r / 3];
			S[N + r][N + c] = -Ct[r][c] / mass[r / 3];
		}
	}
	for (r = 0; r < n; r++)		/* column-major for LAPACK */
		for (c = 0; c < n; c++)
			col[c * n + r] = S[r][c];
	dgeev_(&no, &no, &n, col, &n, wr, wi, &dummy, &one, &dummy, &one,
	    work, &lwork, &info);
	free(col);
	if (info != 0)
		return -1;
	for (i = 0; i < n; i++)
		if (wr[i] >= 0.0)
			return 0;
	return 1;
}

int
main(void)
{
	const char *share = getenv("BIODYN_SHARE"), *bin = getenv("BIODYN");
	char path1[1024], path2[1024], cmd[4096], line[256];
	double J[3] = { 0, 0, 0 }, got[3] = { NAN, NAN, NAN }, tol;
	int k, a, ref_stable, verdict = -1;
	static const char *const names[3] = { "stht_x", "stht_z", "stht_y" };
	FILE *p;

	if (share == NULL || bin == NULL) {
		printf("1..0 # SKIP BIODYN and BIODYN_SHARE not set\n");
		return 0;
	}
	snprintf(path1, sizeof path1, "%s/data/mandapuram2012_table1.txt", share);
	snprintf(path2, sizeof path2, "%s/params/table2.txt", share);
	tap_ok(read_table1(path1) == 40, "Table 1 has 40 frequencies");
	tap_ok(read_table2(path2) == 54, "Table 2 has 54 rows");
	for (k = 0; k < nf; k++)
		for (a = 0; a < 3; a++) {
			double d = meas[k][a] - stht(freq[k], a);
			J[a] += d * d;	/* eqs. 16-18 */
		}
	ref_stable = stable();

	snprintf(cmd, sizeof cmd, "printf 'load data %%s\\nimport table2 %%s\\n"
	    "eval\\npoles\\n' '%s' '%s' | '%s'", path1, path2, bin);
	p = popen(cmd, "r");
	while (p && fgets(line, sizeof line, p)) {
		char name[32];
		double v;

		if (sscanf(line, "J %31s %lf", name, &v) == 2)
			for (a = 0; a < 3; a++)
				if (strcmp(name, names[a]) == 0)
					got[a] = v;
		if (strncmp(line, "stable: yes", 11) == 0)
			verdict = 1;
		if (strncmp(line, "stable: no", 10) == 0)
			verdict = 0;
	}
	tap_ok(p != NULL && pclose(p) == 0, "biodyn ran the script");
	/* biodyn prints ten significant digits; a double solve is good to
	 * about cond * DBL_EPSILON */
	tol = (double)(pivot_max / pivot_min) * DBL_EPSILON;
	if (tol < 1e-9)
		tol = 1e-9;
	printf("# conditioning: pivot ratio %.3g, relative tolerance %.3g\n",
	    (double)(pivot_max / pivot_min), tol);
	for (a = 0; a < 3; a++) {
		char what[64];
		snprintf(what, sizeof what, "J %s matches the dense reference",
		    names[a]);
		tap_close(got[a], J[a], tol, what);
	}
	tap_ok(ref_stable >= 0 && verdict == ref_stable,
	    "stability verdict matches the reference (%s)",
	    ref_stable == 1 ? "stable" : "unstable");
	return tap_done();
}
