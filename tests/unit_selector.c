/* unit_selector.c - choosing parameters by name. */
#include <stdio.h>
#include <string.h>

#include "selector.h"
#include "tap.h"

static model m;
static unsigned char mask[MODEL_MAX_PARAM];

/* Splits sel into words and matches them. */
static int
match(const char *sel, bd_error *err)
{
	char buf[256], *w[16];
	int nw = 0;
	char *p;

	snprintf(buf, sizeof buf, "%s", sel);
	for (p = strtok(buf, " "); p != NULL && nw < 16; p = strtok(NULL, " "))
		w[nw++] = p;
	return selector_match(&m, nw, w, mask, err);
}

/* Whether parameter i has this kind and a name that fits pat, where '?'
 * stands for any one character: an independent test from names alone. */
static int
fits_name(int i, const char *pat, int kind)
{
	char name[64];
	int k;

	model_param_name(&m, i, name, sizeof name);
	if (m.par[i].kind != kind || strlen(name) != strlen(pat))
		return 0;
	for (k = 0; pat[k]; k++)
		if (pat[k] != '?' && pat[k] != name[k])
			return 0;
	return 1;
}

/* The selection is exactly the parameters whose names fit pat. */
static void
selects(const char *sel, const char *pat, int kind, int want)
{
	bd_error err = { "" };
	int i, n, ok, nfit = 0;

	n = match(sel, &err);
	ok = n == want;
	for (i = 0; i < m.np; i++) {
		nfit += fits_name(i, pat, kind);
		if (fits_name(i, pat, kind) != mask[i])
			ok = 0;
	}
	if (!ok || nfit != want)
		printf("# %s: %d selected (%s)\n", sel, n, err.msg);
	tap_ok(ok && nfit == want, "%s selects %d", sel, want);
}

static void
counts(const char *sel, int want)
{
	bd_error err = { "" };
	int n = match(sel, &err);

	if (n != want)
		printf("# %s: %d (%s)\n", sel, n, err.msg);
	tap_ok(n == want, "%s selects %d", sel, want);
}

static void
refuses(const char *sel, int want, const char *msg)
{
	bd_error err = { "" };
	int st = match(sel, &err);

	if (st != want || strstr(err.msg, msg) == NULL)
		printf("# %s: status %d, '%s'\n", sel, st, err.msg);
	tap_ok(st == want && strstr(err.msg, msg) != NULL, "refuse %s", sel);
}

int
main(void)
{
	bd_error err = { "" };
	int i, diag;

	model_paper15(&m);
	selects("K2[x,z]", "K2[x,z]", PAR_K, 1);
	selects("C4[y,y]", "C4[y,y]", PAR_C, 1);
	selects("K3", "K3[?,?]", PAR_K, 9);
	selects("C3", "C3[?,?]", PAR_C, 9);
	selects("K*[x,z]", "K?[x,z]", PAR_K, 6);
	selects("C2[*,y]", "C2[?,y]", PAR_C, 3);
	selects("K*[*,*]", "K?[?,?]", PAR_K, 54);
	selects("K", "K?[?,?]", PAR_K, 54);
	selects("C*", "C?[?,?]", PAR_C, 54);
	selects("m.pelvis", "m.pelvis", PAR_MASS, 1);
	counts("m.*", 5);
	counts("masses", 5);
	counts("all", 5 + 108);
	counts("diag", 36);
	counts("offdiag", 72);
	counts("diag offdiag", 108);
	counts("K K3 K2[x,x]", 54);
	counts("K2[x,z] C4[y,y] m.head", 3);
	counts("free", 108);	/* masses start frozen */
	counts("frozen", 5);
	diag = 1;
	match("diag", &err);
	for (i = 0; i < m.np; i++)
		if (mask[i] != ((m.par[i].kind == PAR_K ||
		    m.par[i].kind == PAR_C) && m.par[i].row == m.par[i].col))
			diag = 0;
	tap_ok(diag, "diag is exactly the K and C entries with row == col");

	refuses("K7", BD_ERR_RANGE, "K7: no connection 7 (the model has 6)");
	refuses("K0[x,x]", BD_ERR_RANGE, "no connection 0");
	refuses("K2[x,w]", BD_ERR_RANGE, "K2[x,w]: axis must be x, y or z");
	refuses("C1[q,*]", BD_ERR_RANGE, "axis must be x, y or z");
	refuses("K2[x,z", BD_ERR_PARSE, "K2[x,z");
	refuses("K2[xy,z]", BD_ERR_PARSE, "K2[xy,z]");
	refuses("K2[x,z]y", BD_ERR_PARSE, "K2[x,z]y");
	refuses("Kx", BD_ERR_PARSE, "Kx");
	refuses("foo", BD_ERR_PARSE, "foo: not a selector");
	refuses("m.", BD_ERR_PARSE, "m.");
	refuses("m.neck", BD_ERR_NOMATCH, "no segment 'neck'");
	refuses("eta3", BD_ERR_NOMATCH, "connection 3 has no loss factor");
	refuses("eta*", BD_ERR_NOMATCH, "no connection has a loss factor");
	refuses("eta9", BD_ERR_RANGE, "no connection 9");
	refuses("sensor.stht_z.f", BD_ERR_NOMATCH, "sensor.stht_z.f");
	refuses("sensor.stht_q.f", BD_ERR_PARSE, "unknown channel");
	refuses("K2[x,z] K8", BD_ERR_RANGE, "K8: no connection 8");
	tap_ok(selector_match(&m, 0, NULL, mask, &err) == BD_ERR_PARSE,
	    "no words: refused");

	for (i = 0; i < m.np; i++)
		m.par[i].frozen = 0;
	refuses("frozen", BD_ERR_NOMATCH, "frozen: no parameter is frozen");
	m.par[model_param_find(&m, "K1[x,x]")].frozen = 1;
	m.par[model_param_find(&m, "m.head")].frozen = 1;
	model_add_loss_factor(&m, 2, NULL);
	model_add_sensor(&m, CH_APMS_X, 8.0, 0.1, NULL);
	counts("frozen", 2);
	counts("free", 114 - 2 + 2);
	selects("eta3", "eta3", PAR_ETA, 1);
	counts("eta*", 1);
	selects("sensor.apms_x.zeta", "sensor.apms_x.zeta", PAR_SENSOR_ZETA, 1);
	counts("sensor.*", 2);
	counts("sensor.apms_x", 2);
	counts("sensor.*.f", 1);
	counts("all", 116);
	refuses("sensor.stht_z.f", BD_ERR_NOMATCH, "no such sensor");
	return tap_done();
}
