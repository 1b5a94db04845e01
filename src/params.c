/* params.c - parameter files and the paper's Table 2 (DESIGN.md section 3).
 *
 * Every reader here works on a copy of the model and copies it back only
 * when the whole file was good, so a failed read changes nothing. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "params.h"
#include "selector.h"
#include "util.h"

/* Explains why name is not a parameter of m: an index out of range, a
 * missing loss factor or segment (from the selector's diagnosis), a
 * selector that names several parameters, or an unknown name. */
static int
unknown_name(const model *m, char *name, bd_error *err)
{
	unsigned char mask[MODEL_MAX_PARAM];
	bd_error why;
	int st;

	st = selector_match(m, 1, &name, mask, &why);
	if (st == BD_ERR_RANGE || st == BD_ERR_NOMATCH)
		return bd_fail(err, BD_ERR_RANGE, "%s", why.msg);
	if (st > 0)
		return bd_fail(err, BD_ERR_PARSE, "'%s' selects %d parameters; "
		    "a parameter line names one, like K2[x,z]", name, st);
	/* The first words of a model file's topology lines. */
	if (strcmp(name, "name") == 0 || strcmp(name, "segment") == 0 ||
	    strcmp(name, "connection") == 0 || strcmp(name, "head") == 0 ||
	    strcmp(name, "force") == 0 || strcmp(name, "loss") == 0 ||
	    strcmp(name, "sensor") == 0 || strcmp(name, "rotation") == 0)
		return bd_fail(err, BD_ERR_PARSE, "'%s' is a line of a model "
		    "file, not of a parameter file (use 'load model FILE')",
		    name);
	return bd_fail(err, BD_ERR_PARSE, "unknown parameter '%s'", name);
}

/* A bound: a finite number, or -inf / inf / +inf. */
static int
parse_bound(const char *s, double *v)
{
	if (strcasecmp(s, "inf") == 0 || strcasecmp(s, "+inf") == 0) {
		*v = HUGE_VAL;
		return BD_OK;
	}
	if (strcasecmp(s, "-inf") == 0) {
		*v = -HUGE_VAL;
		return BD_OK;
	}
	return util_parse_double(s, v);
}

/* Whether the kind's values must be positive (or, for loss factors, not
 * negative): then no bound may lie below zero. */
static int
positive_kind(int kind)
{
	return kind == PAR_MASS || kind == PAR_SENSOR_F ||
	    kind == PAR_SENSOR_ZETA || kind == PAR_ETA ||
	    kind == PAR_SEAT_MASS || kind == PAR_INERTIA ||
	    kind == PAR_HEIGHT || kind == PAR_SENSOR_H;
}

/* Whether the kind may hold 0 (so that a bound of [0, 0] is a range). */
static int
zero_ok_kind(int kind)
{
	return kind == PAR_ETA || kind == PAR_SEAT_MASS ||
	    kind == PAR_HEIGHT || kind == PAR_SENSOR_H;
}

int
params_check(const model *m, int i, double value, double lo, double hi,
    bd_error *err)
{
	const model_param *p = &m->par[i];
	char name[64];

	model_param_name(m, i, name, sizeof name);
	if (!model_value_ok(p->kind, value))
		return bd_fail(err, BD_ERR_RANGE, "%s: %g is not a value it can "
		    "hold: %s", name, value, model_value_rule(p->kind));
	if (isnan(lo) || isnan(hi) || lo > hi)
		return bd_fail(err, BD_ERR_RANGE, "%s: bounds [%g, %g] are not "
		    "a range", name, lo, hi);
	if (positive_kind(p->kind) && (lo < 0.0 ||
	    (!zero_ok_kind(p->kind) && !(hi > 0.0))))
		return bd_fail(err, BD_ERR_RANGE, "%s: bounds [%g, %g] reach "
		    "values it cannot hold: %s", name, lo, hi,
		    model_value_rule(p->kind));
	if (value < lo || value > hi)
		return bd_fail(err, BD_ERR_RANGE, "%s: %g is outside its bounds "
		    "[%g, %g]", name, value, lo, hi);
	return BD_OK;
}

int
params_check_model(const model *m, bd_error *err)
{
	int i, st;

	for (i = 0; i < m->np; i++)
		if ((st = params_check(m, i, m->par[i].value, m->par[i].lo,
		    m->par[i].hi, err)) != BD_OK)
			return st;
	return BD_OK;
}

/* The line NAME VALUE [free|frozen] [MIN MAX] [outside] sets the value,
 * and the flag and bounds when given; what the line does not say is kept.
 * `outside` lets the value lie outside the bounds, as an imported Table 2
 * leaves it (params_print writes it there), so that such a model reads
 * back as it was saved. */
int
params_apply_words(model *m, int nw, char **w, bd_error *err)
{
	model_param *p;
	double value, lo, hi;
	int i, k, st, frozen, outside = 0;

	if (nw > 2 && strcmp(w[nw - 1], "outside") == 0) {
		outside = 1;
		nw--;
	}
	if (nw < 1)
		return bd_fail(err, BD_ERR_PARSE, "empty parameter line");
	if ((i = model_param_find(m, w[0])) < 0 || model_param_absent(m, i))
		return unknown_name(m, w[0], err);
	p = &m->par[i];
	if (nw < 2)
		return bd_fail(err, BD_ERR_PARSE, "%s: missing value", w[0]);
	if ((st = util_parse_double(w[1], &value)) != BD_OK)
		return bd_fail(err, st, "%s: bad value '%s'", w[0], w[1]);
	frozen = p->frozen;
	lo = p->lo;
	hi = p->hi;
	k = 2;
	if (k < nw && parse_bound(w[k], &lo) == BD_ERR_PARSE) {
		if (strcmp(w[k], "free") == 0)
			frozen = 0;
		else if (strcmp(w[k], "frozen") == 0)
			frozen = 1;
		else
			return bd_fail(err, BD_ERR_PARSE,
			    "%s: unknown flag '%s' (free or frozen)", w[0],
			    w[k]);
		k++;
		lo = p->lo;
	}
	if (k < nw && k == 3 && (strcmp(w[k], "free") == 0 ||
	    strcmp(w[k], "frozen") == 0))
		return bd_fail(err, BD_ERR_PARSE, "%s: '%s' after '%s': one "
		    "flag at most (free or frozen)", w[0], w[k], w[k - 1]);
	if (nw - k == 1)
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: bound '%s' needs a second bound (MIN MAX)", w[0],
		    w[k]);
	if (nw - k > 2)
		return bd_fail(err, BD_ERR_PARSE, "%s: extra words from '%s'",
		    w[0], w[k + 2]);
	if (nw - k == 2) {
		if ((st = parse_bound(w[k], &lo)) != BD_OK)
			return bd_fail(err, st, "%s: bad bound '%s'", w[0],
			    w[k]);
		if ((st = parse_bound(w[k + 1], &hi)) != BD_OK)
			return bd_fail(err, st, "%s: bad bound '%s'", w[0],
			    w[k + 1]);
		if (lo > hi)
			return bd_fail(err, BD_ERR_RANGE,
			    "%s: MIN %s is above MAX %s", w[0], w[k],
			    w[k + 1]);
	}
	/* outside: the bounds and the value each as the rules want, the
	 * value alone may lie beyond the bounds */
	if ((st = params_check(m, i, outside ? (value < lo ? lo : value > hi ?
	    hi : value) : value, lo, hi, err)) != BD_OK)
		return st;
	if (outside && !model_value_ok(p->kind, value))
		return bd_fail(err, BD_ERR_RANGE, "%s: %g is not a value it can "
		    "hold: %s", w[0], value, model_value_rule(p->kind));
	p->value = value;
	p->frozen = frozen;
	p->lo = lo;
	p->hi = hi;
	return BD_OK;
}

int
params_apply_line(model *m, int nw, char **w, long line, long *seen,
    bd_error *err)
{
	int i, st;

	i = nw > 0 ? model_param_find(m, w[0]) : -1;
	if (i >= 0 && seen[i] > 0)
		return bd_fail(err, BD_ERR_INVAL,
		    "%s given twice (first at line %ld)", w[0], seen[i]);
	if ((st = params_apply_words(m, nw, w, err)) != BD_OK)
		return st;
	seen[i] = line;
	return BD_OK;
}

int
params_read(model *m, const char *path, bd_error *err)
{
	FILE *fp;
	model *copy;
	long *seen, lineno = 0;
	char *line = NULL, *w[8];
	size_t cap = 0;
	int st, nw;
	bd_error e;

	if ((fp = fopen(path, "r")) == NULL)
		return bd_fail(err, BD_ERR_IO, "%s: cannot open: %s", path,
		    strerror(errno));
	copy = malloc(sizeof *copy);
	seen = calloc((size_t)(m->np > 0 ? m->np : 1), sizeof *seen);
	if (copy == NULL || seen == NULL) {
		st = bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
		goto out;
	}
	*copy = *m;
	while ((st = util_getline(fp, path, &line, &cap, &lineno, err)) == 1) {
		nw = util_split(line, w, 8, 0);
		if (nw < 0) {
			st = bd_fail(err, BD_ERR_PARSE, "%s:%ld: too many "
			    "words (NAME VALUE [free|frozen] [MIN MAX] "
			    "[outside])",
			    path, lineno);
			break;
		}
		if (nw == 0)
			continue;
		if ((st = params_apply_line(copy, nw, w, lineno, seen, &e)) !=
		    BD_OK) {
			bd_fail(err, st, "%s:%ld: %s", path, lineno, e.msg);
			break;
		}
	}
	if (st == 0) {
		*m = *copy;
		st = BD_OK;
	}
out:
	fclose(fp);
	free(line);
	free(seen);
	free(copy);
	return st;
}


/* K and C entries start without bounds, so an unbounded entry needs none
 * written; other kinds start bounded (masses at 0, for instance), so
 * their bounds are always written and a round trip stays exact. */
void
params_print(const model *m, FILE *fp)
{
	char name[64], a[32], b[32], c[32];
	int i;

	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		if (model_param_absent(m, i))
			continue;
		/* Bounds always: a line without them keeps the bounds the
		 * model has, which are not infinite by default. */
		fprintf(fp, "%-10s %s %s %s %s%s\n", model_param_name(m, i,
		    name, sizeof name), util_format_exact(a, sizeof a,
		    p->value), p->frozen ? "frozen" : "free",
		    util_format_exact(b, sizeof b, p->lo), util_format_exact(c,
		    sizeof c, p->hi), p->value < p->lo || p->value > p->hi ?
		    " outside" : "");
	}
}

int
params_write(const model *m, const char *path, bd_error *err)
{
	atomic_file af;
	int st;

	if ((st = atomic_open(&af, path, err)) != BD_OK)
		return st;
	fprintf(af.fp, "# biodyn parameters of model %s\n"
	    "# NAME VALUE free|frozen [MIN MAX] [outside]\n", m->name);
	params_print(m, af.fp);
	return atomic_commit(&af, err);
}

/* ---------------------------------------------------------------- Table 2 */

/* The paper orders each point (x, z, y): its index 1..3 is our axis
 * p2a[index - 1]. */
static const int p2a[3] = { AX_X, AX_Z, AX_Y };

/* Parses "k_{ij}" or "k_ij" (letter either case) into i and j. */
static int
parse_t2_name(const char *w, int letter, int *i, int *j)
{
	const char *s = w;
	int brace;

	if (tolower((unsigned char)*s++) != letter || *s++ != '_')
		return -1;
	brace = *s == '{';
	if (brace)
		s++;
	if (!isdigit((unsigned char)s[0]) || !isdigit((unsigned char)s[1]))
		return -1;
	*i = s[0] - '0';
	*j = s[1] - '0';
	s += 2;
	if (brace && *s++ != '}')
		return -1;
	return *s == '\0' ? 0 : -1;
}

int
params_import_table2(model *m, const char *path, bd_error *err)
{
	FILE *fp;
	model *copy;
	long seen[6][9], lineno = 0;
	char *line = NULL, *w[5];
	size_t cap = 0;
	int st, nw, i, j, ci, cj, left = 54;
	double kv, cv;

	if ((fp = fopen(path, "r")) == NULL)
		return bd_fail(err, BD_ERR_IO, "%s: cannot open: %s", path,
		    strerror(errno));
	if ((copy = malloc(sizeof *copy)) == NULL) {
		fclose(fp);
		return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	}
	*copy = *m;
	memset(seen, 0, sizeof seen);
	while ((st = util_getline(fp, path, &line, &cap, &lineno, err)) == 1) {
		nw = util_split(line, w, 5, 0);
		if (nw == 0)
			continue;
		if (nw != 4 || parse_t2_name(w[0], 'k', &i, &j) != 0 ||
		    parse_t2_name(w[2], 'c', &ci, &cj) != 0) {
			st = bd_fail(err, BD_ERR_PARSE, "%s:%ld: expected "
			    "k_{ij} VALUE c_{ij} VALUE", path, lineno);
			break;
		}
		if (ci != i || cj != j) {
			st = bd_fail(err, BD_ERR_PARSE, "%s:%ld: %s with %s: "
			    "the indices must match", path, lineno, w[0], w[2]);
			break;
		}
		if (i < 1 || i > 6 || j < 1 || j > 9) {
			st = bd_fail(err, BD_ERR_RANGE, "%s:%ld: %s: Table 2 "
			    "has connections 1..6 and entries 1..9", path,
			    lineno, w[0]);
			break;
		}
		if (i > copy->nconn) {
			st = bd_fail(err, BD_ERR_RANGE, "%s:%ld: %s: no "
			    "connection %d (the model has %d)", path, lineno,
			    w[0], i, copy->nconn);
			break;
		}
		if (seen[i - 1][j - 1]) {
			st = bd_fail(err, BD_ERR_INVAL, "%s:%ld: %s given "
			    "twice (first at line %ld)", path, lineno, w[0],
			    seen[i - 1][j - 1]);
			break;
		}
		if ((st = util_parse_double(w[1], &kv)) != BD_OK ||
		    (st = util_parse_double(w[3], &cv)) != BD_OK) {
			bd_fail(err, st, "%s:%ld: bad number in '%s %s'", path,
			    lineno, w[1], w[3]);
			break;
		}
		seen[i - 1][j - 1] = lineno;
		left--;
		/* entry j, row-major over (x, z, y) */
		copy->par[copy->conn[i - 1].k + 3 * p2a[(j - 1) / 3] +
		    p2a[(j - 1) % 3]].value = kv;
		copy->par[copy->conn[i - 1].c + 3 * p2a[(j - 1) / 3] +
		    p2a[(j - 1) % 3]].value = cv;
	}
	if (st == 0 && left == 54) {
		st = bd_fail(err, BD_ERR_NODATA, "%s: no Table 2 rows "
		    "(expected 54)", path);
	} else if (st == 0 && left > 0) {
		for (i = 0; seen[i / 9][i % 9]; i++)
			;
		st = bd_fail(err, BD_ERR_NODATA, "%s:%ld: k_{%d%d} missing "
		    "(Table 2 has 54 rows; %d missing)", path, lineno,
		    i / 9 + 1, i % 9 + 1, left);
	} else if (st == 0) {
		*m = *copy;
		st = BD_OK;
	}
	fclose(fp);
	free(line);
	free(copy);
	return st;
}
