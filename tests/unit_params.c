/* unit_params.c - parameter files and the Table 2 importer. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "params.h"
#include "tap.h"
#include "testdir.h"

static int
same_params(const model *a, const model *b)
{
	int i;

	if (a->np != b->np)
		return 0;
	for (i = 0; i < a->np; i++) {
		const model_param *p = &a->par[i], *q = &b->par[i];

		if (memcmp(&p->value, &q->value, sizeof p->value) != 0 ||
		    memcmp(&p->lo, &q->lo, sizeof p->lo) != 0 ||
		    memcmp(&p->hi, &q->hi, sizeof p->hi) != 0 ||
		    p->frozen != q->frozen)
			return 0;
	}
	return 1;
}

static void
round_trip(void)
{
	static model m, r;
	const char *path = testdir_path("all.params");
	bd_error err = { "" };
	int i;

	model_paper15(&m);
	model_add_loss_factor(&m, 2, NULL);
	model_add_sensor(&m, CH_APMS_Z, 9.5, 0.3, NULL);
	/* values that need all 17 digits, and extremes */
	for (i = 0; i < m.np; i++) {
		model_param *p = &m.par[i];

		if (p->kind == PAR_K || p->kind == PAR_C) {
			/* no bounds, so that any value may stand */
			p->lo = -HUGE_VAL;
			p->hi = HUGE_VAL;
			p->value = (i % 2 ? -1.0 : 1.0) * exp(0.37 * i - 20.0) /
			    3.0;
		}
		if (i % 7 == 0)
			p->frozen = 1;
	}
	m.par[m.conn[0].k].value = 5e-324;
	m.par[m.conn[0].k + 1].value = -1.7976931348623157e308;
	m.par[m.conn[1].k].value = -0.0;
	m.par[m.conn[1].c].lo = -2.5;	/* half-bounded */
	m.par[m.conn[1].c + 1].hi = 1.0 / 3.0;
	m.par[m.conn[1].c + 1].value = 0.0;
	m.par[m.conn[2].k + 4].lo = -1e6;
	m.par[m.conn[2].k + 4].hi = 1e6;
	m.par[m.conn[2].k + 4].value = 0.1;
	m.par[m.seg[0].mass].lo = 0.5;	/* a raised mass bound */
	m.par[m.seg[1].mass].hi = 50.0;

	model_paper15(&r);
	model_add_loss_factor(&r, 2, NULL);
	model_add_sensor(&r, CH_APMS_Z, 1.0, 0.1, NULL);
	tap_ok(params_write(&m, path, &err) == BD_OK, "params_write");
	if (params_read(&r, path, &err) != BD_OK)
		printf("# %s\n", err.msg);
	tap_ok(same_params(&m, &r),
	    "round trip: every value, flag and bound exact, bit for bit");
}

/* Expects the file content to be refused with status want, a message
 * "PATH:LINE: " containing frag, and the model unchanged. */
static void
refuse(const char *what, const char *content, int want, int line,
    const char *frag)
{
	static model m, before;
	char prefix[300];
	const char *path = testdir_put("bad.params", content, strlen(content));
	bd_error err = { "" };
	int st, ok;

	model_paper15(&m);
	model_add_loss_factor(&m, 0, NULL);
	m.par[m.conn[2].c + 5].value = 42.0;
	before = m;
	st = params_read(&m, path, &err);
	snprintf(prefix, sizeof prefix, "%s:%d: ", path, line);
	ok = st == want && strncmp(err.msg, prefix, strlen(prefix)) == 0 &&
	    strstr(err.msg, frag) != NULL;
	if (!ok)
		printf("# status %d (want %d), message '%s' (want '%s...%s')\n",
		    st, want, err.msg, prefix, frag);
	tap_ok(ok, "refuse %s", what);
	tap_ok(memcmp(&m, &before, sizeof m) == 0, "... model unchanged");
}

static void
refusals(void)
{
	static model m;
	bd_error err = { "" };
	const char *path = testdir_path("none.params");

	model_paper15(&m);
	tap_ok(params_read(&m, path, &err) == BD_ERR_IO &&
	    strncmp(err.msg, path, strlen(path)) == 0 &&
	    strstr(err.msg, "cannot open") != NULL, "missing file");
	refuse("unknown name", "K1[x,x] 1\nfoo 2\n", BD_ERR_PARSE, 2,
	    "unknown parameter 'foo'");
	refuse("connection out of range", "K7[x,x] 1\n", BD_ERR_RANGE, 1,
	    "K7[x,x]: no connection 7 (the model has 6)");
	refuse("axis out of range", "# c\nK2[x,w] 1\n", BD_ERR_RANGE, 2,
	    "K2[x,w]: axis must be x, y or z");
	refuse("a group is not a name", "K2 1\n", BD_ERR_PARSE, 1,
	    "selects 9 parameters");
	refuse("missing loss factor", "eta3 0.1\n", BD_ERR_RANGE, 1,
	    "eta3: connection 3 has no loss factor");
	refuse("unknown segment", "m.neck 3\n", BD_ERR_RANGE, 1,
	    "m.neck: no segment 'neck'");
	refuse("bad number", "K1[x,x] 1,5\n", BD_ERR_PARSE, 1,
	    "K1[x,x]: bad value '1,5'");
	refuse("overflowing number", "K1[x,x] 1e999\n", BD_ERR_RANGE, 1,
	    "bad value");
	refuse("inf as a value", "K1[x,x] inf\n", BD_ERR_PARSE, 1,
	    "bad value 'inf'");
	refuse("missing value", "K1[x,x]\n", BD_ERR_PARSE, 1, "missing value");
	refuse("bad bound", "K1[x,x] 1 free 0 lots\n", BD_ERR_PARSE, 1,
	    "bad bound 'lots'");
	refuse("MIN above MAX", "K1[x,x] 1 free 5 2\n", BD_ERR_RANGE, 1,
	    "MIN 5 is above MAX 2");
	refuse("two flags", "K1[x,x] 1 frozen free\n", BD_ERR_PARSE, 1,
	    "K1[x,x]: 'free' after 'frozen': one flag at most");
	refuse("value outside bounds", "K1[x,x] 10 0 5\n", BD_ERR_RANGE, 1,
	    "outside its bounds");
	refuse("value outside the bounds of its line", "m.head 1 frozen 2 "
	    "inf\n", BD_ERR_RANGE, 1, "outside its bounds");
	refuse("a negative mass", "m.head -1\n", BD_ERR_RANGE, 1,
	    "m.head: -1 is not a value it can hold: a mass must be positive");
	refuse("a zero mass", "m.head 0\n", BD_ERR_RANGE, 1,
	    "m.head: 0 is not a value it can hold: a mass must be positive");
	refuse("a subnormal mass", "m.head 1e-320\n", BD_ERR_RANGE, 1,
	    "a mass must be positive");
	refuse("a mass bound below 0", "m.head 5 frozen -100 100\n",
	    BD_ERR_RANGE, 1, "reach values it cannot hold");
	refuse("a negative loss factor", "eta1 -0.5\n", BD_ERR_RANGE, 1,
	    "a loss factor must be finite and not negative");
	refuse("one bound", "K1[x,x] 1 frozen 0\n", BD_ERR_PARSE, 1,
	    "needs a second bound");
	refuse("duplicate", "K2[x,z] 1\n\nK1[x,x] 3\nK2[x,z] 2\n",
	    BD_ERR_INVAL, 4, "K2[x,z] given twice (first at line 1)");
	refuse("unknown flag", "K1[x,x] 1 fre\n", BD_ERR_PARSE, 1,
	    "unknown flag 'fre'");
	refuse("extra words", "K1[x,x] 1 free 0 5 6\n", BD_ERR_PARSE, 1,
	    "extra words from '6'");
	refuse("too many words", "K1[x,x] 1 2 3 4 5 6 7 8\n", BD_ERR_PARSE, 1,
	    "too many words");
}

static void
accepted(void)
{
	static model m;
	const char *path;
	bd_error err = { "" };
	int k11, k12, mh;
	const char *text = "\xef\xbb\xbf# header\r\n"
	    "K1[x,x]   -2.5e3  frozen  -inf 0   # half-bounded\r\n"
	    "K1[x,z] 0.5\n"
	    "  m.head 6 free 1 +inf\n";

	model_paper15(&m);
	k11 = model_param_find(&m, "K1[x,x]");
	k12 = model_param_find(&m, "K1[x,z]");
	mh = model_param_find(&m, "m.head");
	m.par[k12].frozen = 1;
	m.par[k12].lo = -1.0;
	m.par[k12].hi = 1.0;
	path = testdir_put("ok.params", text, strlen(text));
	if (params_read(&m, path, &err) != BD_OK)
		printf("# %s\n", err.msg);
	tap_ok(m.par[k11].value == -2500.0 && m.par[k11].frozen &&
	    m.par[k11].lo == -HUGE_VAL && m.par[k11].hi == 0.0,
	    "value, flag and -inf bound (BOM, CRLF, comments)");
	tap_ok(m.par[k12].value == 0.5 && m.par[k12].frozen &&
	    m.par[k12].lo == -1.0 && m.par[k12].hi == 1.0,
	    "a line without flag and bounds keeps them");
	tap_ok(m.par[mh].value == 6.0 && !m.par[mh].frozen &&
	    m.par[mh].lo == 1.0 && m.par[mh].hi == HUGE_VAL, "+inf bound");
}

/* A Table 2 file with k_ij = 10 i + j and c_ij = -(10 i + j), leaving
 * out row skip (11..69, or 0 for none) and appending extra. */
static const char *
table2_file(int skip, const char *extra)
{
	static char buf[4096];
	char *p = buf;
	int i, j;

	p += sprintf(p, "# synthetic Table 2\n");
	for (i = 1; i <= 6; i++)
		for (j = 1; j <= 9; j++)
			if (10 * i + j != skip)
				p += sprintf(p, "%c_{%d%d}\t%d\t%c_{%d%d}\t%d\n",
				    j % 2 ? 'k' : 'K', i, j, 10 * i + j,
				    j % 3 ? 'c' : 'C', i, j, -(10 * i + j));
	p += sprintf(p, "%s", extra);
	return testdir_put("t2.txt", buf, strlen(buf));
}

/* Name of paper entry j (1..9) of connection i in our axis letters: the
 * paper orders each point (x, z, y), row-major. */
static const char *
paper_name(int kc, int i, int j)
{
	static char name[32];
	const char order[] = "xzy";

	snprintf(name, sizeof name, "%c%d[%c,%c]", kc, i,
	    order[(j - 1) / 3], order[(j - 1) % 3]);
	return name;
}

static double
value_of(const model *m, const char *name)
{
	int i = model_param_find(m, name);

	return i >= 0 ? m->par[i].value : NAN;
}

static void
t2_refuse(const char *what, const char *path, int want, const char *frag)
{
	static model m, before;
	bd_error err = { "" };
	int st, ok;

	model_paper15(&m);
	m.par[m.conn[3].k].value = 7.0;
	before = m;
	st = params_import_table2(&m, path, &err);
	ok = st == want && strncmp(err.msg, path, strlen(path)) == 0 &&
	    strstr(err.msg, frag) != NULL;
	if (!ok)
		printf("# status %d (want %d), message '%s' (want '%s')\n", st,
		    want, err.msg, frag);
	tap_ok(ok && memcmp(&m, &before, sizeof m) == 0,
	    "table2: refuse %s, model unchanged", what);
}

static void
table2(void)
{
	static model m;
	const char *share = getenv("BIODYN_SHARE");
	char path[1024], *line = NULL;
	size_t cap = 0;
	bd_error err = { "" };
	int i, j, ok = 1, rows = 0;
	FILE *fp;

	model_paper15(&m);
	tap_ok(params_import_table2(&m, table2_file(0, ""), &err) == BD_OK,
	    "synthetic Table 2 imports");
	for (i = 1; i <= 6; i++)
		for (j = 1; j <= 9; j++) {
			ok &= value_of(&m, paper_name('K', i, j)) == 10 * i + j;
			ok &= value_of(&m, paper_name('C', i, j)) ==
			    -(10 * i + j);
		}
	tap_ok(ok, "every k_ij and c_ij lands on its axis-named entry");
	tap_ok(value_of(&m, "K3[z,y]") == 36 && value_of(&m, "K3[y,z]") == 38
	    && value_of(&m, "C5[y,x]") == -57 && value_of(&m, "K6[z,z]") == 65,
	    "k_36 = K3[z,y], k_38 = K3[y,z], c_57 = C5[y,x], k_65 = K6[z,z]");

	t2_refuse("a missing row", table2_file(34, ""), BD_ERR_NODATA,
	    "k_{34} missing");
	t2_refuse("a duplicate row", table2_file(0, "k_{25} 1 c_{25} 2\n"),
	    BD_ERR_INVAL, "k_{25} given twice");
	t2_refuse("mismatched indices", table2_file(12, "k_{12} 1 c_{13} 2\n"),
	    BD_ERR_PARSE, "must match");
	t2_refuse("connection 7", table2_file(12, "k_{71} 1 c_{71} 2\n"),
	    BD_ERR_RANGE, "k_{71}");
	t2_refuse("entry 0", table2_file(12, "k_{10} 1 c_{10} 2\n"),
	    BD_ERR_RANGE, "k_{10}");
	t2_refuse("a malformed row", table2_file(12, "k_{12} 1 c_{12}\n"),
	    BD_ERR_PARSE, "expected k_{ij}");
	t2_refuse("a bad number", table2_file(12, "k_{12} 1 c_{12} x\n"),
	    BD_ERR_PARSE, "bad number");
	t2_refuse("a missing file", testdir_path("none.txt"), BD_ERR_IO,
	    "cannot open");
	model_paper15(&m);
	m.nconn = 2;	/* a smaller model */
	tap_ok(params_import_table2(&m, table2_file(0, ""), &err) ==
	    BD_ERR_RANGE && strstr(err.msg, "no connection 3 (the model has "
	    "2)") != NULL, "table2: refuse connections outside the model");

	if (share == NULL) {
		tap_ok(1, "# SKIP BIODYN_SHARE is not set");
		return;
	}
	snprintf(path, sizeof path, "%s/params/table2.txt", share);
	model_paper15(&m);
	if (params_import_table2(&m, path, &err) != BD_OK)
		printf("# %s\n", err.msg);
	tap_ok(value_of(&m, "K1[x,x]") == -10.8539 &&
	    value_of(&m, "K1[x,z]") == 29.1279 &&
	    value_of(&m, "K1[x,y]") == 1.3058 &&
	    value_of(&m, "K1[z,x]") == -128.6360 &&
	    value_of(&m, "C2[z,y]") == -1.2892e+10,
	    "shipped Table 2: K1[x,x], K1[x,z], K1[x,y], K1[z,x], C2[z,y]");
	/* every row of the shipped file, read here with sscanf */
	ok = (fp = fopen(path, "r")) != NULL;
	while (fp != NULL && getline(&line, &cap, fp) > 0) {
		double k, c;
		char kc, cc;

		if (sscanf(line, "%c_{%1d%1d} %lf %c_{%*d} %lf", &kc, &i, &j, &k,
		    &cc, &c) != 6)
			continue;
		rows++;
		ok &= value_of(&m, paper_name('K', i, j)) == k;
		ok &= value_of(&m, paper_name('C', i, j)) == c;
	}
	if (fp != NULL)
		fclose(fp);
	free(line);
	tap_ok(ok && rows == 54, "shipped Table 2: all 108 entries (%d rows)",
	    rows);
}

int
main(void)
{
	testdir_make();
	round_trip();
	refusals();
	accepted();
	table2();
	testdir_remove();
	return tap_done();
}
