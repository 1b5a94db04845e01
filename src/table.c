/* table.c - reading and writing measured data tables (DESIGN.md section 3).
 *
 * The reader is strict: anything it cannot read with certainty is refused
 * with "FILE:LINE:COLUMN: message", the column being the 1-based field
 * number.  Lines are read with util_readline, up to UTIL_LINE_MAX bytes,
 * and a read error is never taken for the end of the file; arrays grow
 * geometrically, so a million rows load in linear time. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "table.h"
#include "util.h"

/* What a column of the file holds: the kinds past COL_FREQ index
 * col_array. */
enum { COL_VAL, COL_SD, COL_PH, COL_PHSD, COL_KINDS, COL_FREQ = COL_KINDS };

/* Header suffixes of the kinds, longest first where one ends another. */
static const struct {
	const char *suffix;
	int kind;
} col_suffix[] = {
	{ "_phase_sd", COL_PHSD }, { "_phase", COL_PH }, { "_sd", COL_SD }
};

/* The header suffix of a kind: "" for a value. */
static const char *
kind_suffix(int kind)
{
	size_t q;

	for (q = 0; q < sizeof col_suffix / sizeof col_suffix[0]; q++)
		if (col_suffix[q].kind == kind)
			return col_suffix[q].suffix;
	return "";
}

typedef struct column {
	int kind;	/* COL_FREQ or one of the channel kinds */
	int ch;		/* channel, for the channel kinds */
	char *name;	/* as written in the header */
} column;

/* Reader state: the file, the current line and its fields. */
typedef struct reader {
	const char *path;
	FILE *fp;
	char *line;
	size_t cap;
	long lineno;
	int commas;		/* fields are separated by commas */
	char **field;		/* fields of the current line */
	int nfield, fcap;
	column *col;		/* from the header */
	int ncol;
	table *t;
	int rcap;		/* rows allocated in t */
	bd_error *err;
} reader;

static double *
nan_array(int n)
{
	double *a = malloc((size_t)(n > 0 ? n : 1) * sizeof *a);
	int i;

	if (a != NULL)
		for (i = 0; i < n; i++)
			a[i] = NAN;
	return a;
}

/* The array of t that holds the column of kind (COL_VAL ... COL_PHSD)
 * for channel ch. */
static double **
col_array(table *t, int kind, int ch)
{
	double **a[COL_KINDS] = { t->val, t->sd, t->ph, t->ph_sd };

	return &a[kind][ch];
}

table *
table_alloc(int n)
{
	table *t;

	if (n < 0)
		return NULL;
	t = calloc(1, sizeof *t);
	if (t == NULL)
		return NULL;
	t->n = n;
	t->freq = nan_array(n);
	if (t->freq == NULL) {
		free(t);
		return NULL;
	}
	return t;
}

/* Adds the column of kind for channel ch, and with with_sd the sd kind
 * that follows it, unless they are there already. */
static int
add_columns(table *t, int kind, int ch, int with_sd)
{
	int k;

	if (ch < 0 || ch >= CH_COUNT)
		return BD_ERR_RANGE;
	for (k = kind; k <= kind + (with_sd != 0); k++) {
		double **a = col_array(t, k, ch);

		if (*a == NULL && (*a = nan_array(t->n)) == NULL)
			return BD_ERR_NOMEM;
	}
	return BD_OK;
}

int
table_add_column(table *t, int ch, int with_sd)
{
	return add_columns(t, COL_VAL, ch, with_sd);
}

int
table_add_phase(table *t, int ch, int with_sd)
{
	return add_columns(t, COL_PH, ch, with_sd);
}

/* Returns a new array holding the first n doubles of a, or NULL. */
static double *
dup_array(const double *a, int n)
{
	double *b = malloc((size_t)(n > 0 ? n : 1) * sizeof *b);

	if (b != NULL && n > 0)
		memcpy(b, a, (size_t)n * sizeof *b);
	return b;
}

table *
table_copy(const table *t)
{
	table *c;
	int ch, k;

	c = calloc(1, sizeof *c);
	if (c == NULL)
		return NULL;
	c->n = t->n;
	if ((c->freq = dup_array(t->freq, t->n)) == NULL)
		goto fail;
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; k < COL_KINDS; k++) {
			double *a = *col_array((table *)t, k, ch);

			if (a != NULL && (*col_array(c, k, ch) =
			    dup_array(a, t->n)) == NULL)
				goto fail;
		}
	if (t->path != NULL && (c->path = strdup(t->path)) == NULL)
		goto fail;
	return c;
fail:
	table_free(c);
	return NULL;
}

void
table_free(table *t)
{
	int ch, k;

	if (t == NULL)
		return;
	free(t->freq);
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; k < COL_KINDS; k++)
			free(*col_array(t, k, ch));
	free(t->path);
	free(t);
}

/* Non-missing values of a (n entries, NULL counts 0). */
static int
count_values(const double *a, int n)
{
	int i, c = 0;

	for (i = 0; a != NULL && i < n; i++)
		c += !isnan(a[i]);
	return c;
}

int
table_count(const table *t, int ch)
{
	if (t == NULL || ch < 0 || ch >= CH_COUNT)
		return 0;
	return count_values(t->val[ch], t->n);
}

int
table_count_phase(const table *t, int ch)
{
	if (t == NULL || ch < 0 || ch >= CH_COUNT)
		return 0;
	return count_values(t->ph[ch], t->n);
}

int
table_has_phase(const table *t)
{
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (table_count_phase(t, ch) > 0)
			return 1;
	return 0;
}

/* ---------------------------------------------------------------- reading */

/* "FILE:LINE:COLUMN: column N (NAME): message" for field j (0-based) of
 * the current line. */
static int
field_fail(reader *r, int status, int j, const char *msg)
{
	if (r->col != NULL && j < r->ncol)
		return bd_fail(r->err, status, "%s:%ld:%d: column %d (%s): %s",
		    r->path, r->lineno, j + 1, j + 1, r->col[j].name, msg);
	return bd_fail(r->err, status, "%s:%ld:%d: column %d: %s", r->path,
	    r->lineno, j + 1, j + 1, msg);
}

/* Length of a valid UTF-8 sequence starting at p (at most n bytes), or 0
 * when the bytes are not UTF-8 text. */
static size_t
utf8_len(const unsigned char *p, size_t n)
{
	size_t len, i;
	unsigned long cp;

	if (p[0] < 0x80)
		return 1;
	if (p[0] >= 0xc2 && p[0] <= 0xdf)
		len = 2, cp = p[0] & 0x1f;
	else if (p[0] >= 0xe0 && p[0] <= 0xef)
		len = 3, cp = p[0] & 0x0f;
	else if (p[0] >= 0xf0 && p[0] <= 0xf4)
		len = 4, cp = p[0] & 0x07;
	else
		return 0;
	if (len > n)
		return 0;
	for (i = 1; i < len; i++) {
		if ((p[i] & 0xc0) != 0x80)
			return 0;
		cp = cp << 6 | (p[i] & 0x3f);
	}
	/* overlong forms, surrogates and values past U+10FFFF */
	if ((len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) ||
	    (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff)
		return 0;
	return len;
}

/* 1-based field number of byte offset off in line, for messages. */
static int
field_number_at(const char *line, size_t off, int commas)
{
	int n = 0, in_word = 0;
	size_t i;

	if (commas) {
		for (i = 0, n = 1; i < off; i++)
			if (line[i] == ',')
				n++;
		return n;
	}
	for (i = 0; i <= off; i++) {
		int sep = line[i] == ' ' || line[i] == '\t';

		if (!sep && !in_word)
			n++;
		in_word = !sep;
	}
	return n > 0 ? n : 1;
}

/* Refuses NUL bytes, control characters and bytes that are not UTF-8 in
 * the current line (len bytes as util_readline read them). */
static int
check_bytes(reader *r, size_t len)
{
	const unsigned char *p = (const unsigned char *)r->line;
	int commas = r->col != NULL ? r->commas : strchr(r->line, ',') != NULL;
	size_t i = 0, k;

	while (i < len) {
		const char *what = NULL;

		if (p[i] == '\0')
			what = "NUL byte: this is not a text table";
		else if ((p[i] < 0x20 && p[i] != '\t' && !(p[i] == '\r' &&
		    i + 1 == len)) || p[i] == 0x7f)
			what = "control character: this is not a text table";
		else if ((k = utf8_len(p + i, len - i)) == 0)
			what = "invalid byte (not UTF-8 text)";
		if (what != NULL) {
			int j = field_number_at(r->line, i, commas);

			return bd_fail(r->err, BD_ERR_PARSE,
			    "%s:%ld:%d: column %d: %s (byte 0x%02x)", r->path,
			    r->lineno, j, j, what, p[i]);
		}
		i += k;
	}
	return BD_OK;
}

/* Appends a field pointer, growing the array. */
static int
push_field(reader *r, char *f)
{
	if (r->nfield == r->fcap) {
		int ncap = r->fcap ? 2 * r->fcap : 16;
		char **nf = realloc(r->field, (size_t)ncap * sizeof *nf);

		if (nf == NULL)
			return BD_ERR_NOMEM;
		r->field = nf;
		r->fcap = ncap;
	}
	r->field[r->nfield++] = f;
	return BD_OK;
}

/* Cuts the current line into fields in place.  A '#' ends the line.  With
 * commas, each comma ends a field (which may be empty) and blanks around
 * fields are dropped; otherwise runs of blanks separate fields.  A line
 * with nothing but blanks has no fields. */
static int
split_fields(reader *r)
{
	char *p, *hash;

	r->nfield = 0;
	if ((hash = strchr(r->line, '#')) != NULL)
		*hash = '\0';
	util_chomp(r->line);
	p = r->line;
	while (*p == ' ' || *p == '\t')
		p++;
	if (*p == '\0')
		return BD_OK;
	if (r->commas) {
		for (;;) {
			char *end = strchr(p, ','), *q;

			if (end != NULL)
				*end = '\0';
			while (*p == ' ' || *p == '\t')
				p++;
			q = p + strlen(p);
			while (q > p && (q[-1] == ' ' || q[-1] == '\t'))
				*--q = '\0';
			if (push_field(r, p) != BD_OK)
				return BD_ERR_NOMEM;
			if (end == NULL)
				break;
			p = end + 1;
		}
		return BD_OK;
	}
	while (*p != '\0') {
		if (push_field(r, p) != BD_OK)
			return BD_ERR_NOMEM;
		while (*p != '\0' && *p != ' ' && *p != '\t')
			p++;
		if (*p != '\0')
			*p++ = '\0';
		while (*p == ' ' || *p == '\t')
			p++;
	}
	return BD_OK;
}

/* Reads the next line that has fields.  Returns 1 with the fields in r,
 * 0 at the end of the file, or a negative status. */
static int
next_line(reader *r)
{
	size_t len;
	int st;

	for (;;) {
		len = 0;
		st = util_readline(r->fp, &r->line, &r->cap, &len);
		if (st == 0)
			return 0;
		if (st < 0)
			return util_read_fail(r->err, st, r->path, r->lineno + 1);
		r->lineno++;
		if (r->lineno == 1 && len >= 3 &&
		    memcmp(r->line, "\xef\xbb\xbf", 3) == 0) {
			memmove(r->line, r->line + 3, len - 2);
			len -= 3;
		}
		if ((st = check_bytes(r, len)) != BD_OK)
			return st;
		if (r->col == NULL)
			r->commas = strchr(r->line, ',') != NULL;
		if ((st = split_fields(r)) != BD_OK)
			return bd_fail(r->err, st, "%s:%ld: out of memory",
			    r->path, r->lineno);
		if (r->nfield > 0)
			return 1;
	}
}

/* Reads the header row: freq_hz first, then channels and their _sd
 * columns, each once, every _sd after or before its value column. */
static int
read_header(reader *r)
{
	int j, k, st;

	st = next_line(r);
	if (st < 0)
		return st;
	if (st == 0)
		return bd_fail(r->err, BD_ERR_NODATA,
		    "%s:%ld:1: empty file: no header row", r->path,
		    r->lineno > 0 ? r->lineno : 1);
	r->col = calloc((size_t)r->nfield, sizeof *r->col);
	if (r->col == NULL)
		return bd_fail(r->err, BD_ERR_NOMEM, "%s: out of memory",
		    r->path);
	r->ncol = r->nfield;
	for (j = 0; j < r->ncol; j++) {
		const char *name = r->field[j];
		size_t n = strlen(name), q;
		char base[16];
		column *c = &r->col[j];

		if ((c->name = strdup(name)) == NULL)
			return bd_fail(r->err, BD_ERR_NOMEM,
			    "%s: out of memory", r->path);
		if (strcasecmp(name, "freq_hz") == 0) {
			c->kind = COL_FREQ;
			c->ch = -1;
			if (j != 0)
				return field_fail(r, BD_ERR_PARSE, j,
				    "freq_hz must be the first column");
			continue;
		}
		if (j == 0)
			return field_fail(r, BD_ERR_PARSE, j,
			    "the first column must be freq_hz");
		c->kind = COL_VAL;
		for (q = 0; q < sizeof col_suffix / sizeof col_suffix[0];
		    q++) {
			size_t ns = strlen(col_suffix[q].suffix);

			if (n > ns && n < sizeof base + ns &&
			    strcasecmp(name + n - ns, col_suffix[q].suffix) ==
			    0) {
				c->kind = col_suffix[q].kind;
				n -= ns;
				break;
			}
		}
		if (n >= sizeof base)
			n = sizeof base - 1;
		memcpy(base, name, n);
		base[n] = '\0';
		for (k = 0; base[k]; k++)
			if (base[k] >= 'A' && base[k] <= 'Z')
				base[k] += 'a' - 'A';
		c->ch = channel_find(base);
		if (c->ch < 0)
			return field_fail(r, BD_ERR_PARSE, j, "unknown column "
			    "(expected stht_x, stht_y, stht_z, apms_x, apms_y, "
			    "apms_z, or one of them with _sd, _phase or "
			    "_phase_sd)");
		for (k = 1; k < j; k++)
			if (r->col[k].kind == c->kind &&
			    r->col[k].ch == c->ch) {
				char msg[64];

				snprintf(msg, sizeof msg,
				    "duplicate column (first is column %d)",
				    k + 1);
				return field_fail(r, BD_ERR_PARSE, j, msg);
			}
	}
	/* an sd needs the column it is the sd of, a phase its modulus */
	for (j = 1; j < r->ncol; j++) {
		static const char *const why[COL_KINDS] = { NULL,
		    "a standard deviation without its value column",
		    "a phase without its modulus column",
		    "a phase standard deviation without its phase column" };
		int need = r->col[j].kind == COL_PHSD ? COL_PH : COL_VAL;

		if (r->col[j].kind == COL_VAL)
			continue;
		for (k = 1; k < r->ncol; k++)
			if (r->col[k].kind == need &&
			    r->col[k].ch == r->col[j].ch)
				break;
		if (k == r->ncol)
			return field_fail(r, BD_ERR_PARSE, j,
			    why[r->col[j].kind]);
	}
	for (j = 1; j < r->ncol; j++)
		if (add_columns(r->t, r->col[j].kind, r->col[j].ch, 0) !=
		    BD_OK)
			return bd_fail(r->err, BD_ERR_NOMEM,
			    "%s: out of memory", r->path);
	return BD_OK;
}

/* Makes room for one more row, doubling the arrays when full. */
static int
grow_rows(reader *r)
{
	table *t = r->t;
	int ncap, ch, k;
	double **arr[1 + COL_KINDS * CH_COUNT];

	if (t->n < r->rcap)
		return BD_OK;
	if (r->rcap > (1 << 29))
		return BD_ERR_NOMEM;
	ncap = r->rcap ? 2 * r->rcap : 64;
	arr[0] = &t->freq;
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; k < COL_KINDS; k++)
			arr[1 + k * CH_COUNT + ch] = col_array(t, k, ch);
	for (k = 0; k < 1 + COL_KINDS * CH_COUNT; k++) {
		double *a;

		if (*arr[k] == NULL && k > 0)
			continue;
		a = realloc(*arr[k], (size_t)ncap * sizeof *a);
		if (a == NULL)
			return BD_ERR_NOMEM;
		*arr[k] = a;
	}
	r->rcap = ncap;
	return BD_OK;
}

/* Parses field j of a data row into *v: a number, or NAN for "nan" or an
 * empty field. */
static int
parse_value(reader *r, int j, double *v)
{
	const char *s = r->field[j];
	char msg[96];
	int st;

	if (*s == '\0' || strcasecmp(s, "nan") == 0) {
		*v = NAN;
		return BD_OK;
	}
	st = util_parse_double(s, v);
	if (st == BD_OK)
		return BD_OK;
	snprintf(msg, sizeof msg, "%s '%.40s%s'", st == BD_ERR_RANGE ?
	    "number out of range" : "not a number", s,
	    strlen(s) > 40 ? "..." : "");
	return field_fail(r, st == BD_ERR_RANGE ? BD_ERR_RANGE : BD_ERR_PARSE,
	    j, msg);
}

/* Reads one data row already split into fields. */
static int
read_row(reader *r)
{
	table *t = r->t;
	int j, row, st;
	double v;

	if (r->nfield > r->ncol) {
		char msg[64];

		snprintf(msg, sizeof msg, "too many fields (the header names "
		    "%d)", r->ncol);
		return field_fail(r, BD_ERR_PARSE, r->ncol, msg);
	}
	if (r->nfield < r->ncol)
		return field_fail(r, BD_ERR_PARSE, r->nfield, "missing field "
		    "(too few fields; write nan for a missing value)");
	if (grow_rows(r) != BD_OK)
		return bd_fail(r->err, BD_ERR_NOMEM, "%s:%ld: out of memory",
		    r->path, r->lineno);
	row = t->n;
	for (j = 0; j < r->ncol; j++) {
		const column *c = &r->col[j];

		if ((st = parse_value(r, j, &v)) != BD_OK)
			return st;
		if (c->kind == COL_FREQ) {
			char msg[96];

			if (isnan(v))
				return field_fail(r, BD_ERR_PARSE, j,
				    "missing frequency");
			if (!(v > 0.0))
				return field_fail(r, BD_ERR_RANGE, j,
				    "frequency must be positive");
			if (v > TABLE_FREQ_MAX)
				return field_fail(r, BD_ERR_RANGE, j,
				    "frequency above 1e6 Hz");
			if (row > 0 && !(v > t->freq[row - 1])) {
				snprintf(msg, sizeof msg, "frequencies must "
				    "increase strictly (%g after %g)", v,
				    t->freq[row - 1]);
				return field_fail(r, BD_ERR_RANGE, j, msg);
			}
			t->freq[row] = v;
		} else {
			if (v < 0.0 && c->kind == COL_VAL)
				return field_fail(r, BD_ERR_RANGE, j,
				    "a modulus cannot be negative");
			if (v < 0.0 && c->kind != COL_PH)
				return field_fail(r, BD_ERR_RANGE, j,
				    "a standard deviation cannot be negative");
			if (fabs(v) > TABLE_PHASE_MAX && c->kind == COL_PH)
				return field_fail(r, BD_ERR_RANGE, j,
				    "a phase beyond 1e6 degrees (an unwrapped "
				    "phase never gets there)");
			if (v > 180.0 && c->kind == COL_PHSD)
				return field_fail(r, BD_ERR_RANGE, j,
				    "a phase standard deviation is in degrees "
				    "and at most 180");
			(*col_array(t, c->kind, c->ch))[row] = v;
		}
	}
	/* The weight of a measured value is 1/sd: a zero or subnormal sd
	 * would make it infinite, and the weighted objective would drop the
	 * row without a word (W4); one below TABLE_SD_MIN overflows 1/sd^2.
	 * Beside a missing value it weighs nothing. */
	for (j = 1; j < r->ncol; j++) {
		const column *c = &r->col[j];

		const double *val = c->kind == COL_PHSD ? t->ph[c->ch] :
		    t->val[c->ch];
		const double *sd = c->kind == COL_PHSD ? t->ph_sd[c->ch] :
		    t->sd[c->ch];
		char msg[96];

		if ((c->kind == COL_SD || c->kind == COL_PHSD) &&
		    !isnan(val[row]) && !isnan(sd[row]) &&
		    !(sd[row] >= DBL_MIN))
			return field_fail(r, BD_ERR_RANGE, j, "a standard "
			    "deviation must be positive (it weighs the value "
			    "by 1/sd)");
		if ((c->kind == COL_SD || c->kind == COL_PHSD) &&
		    !isnan(val[row]) && sd[row] < TABLE_SD_MIN)
			return field_fail(r, BD_ERR_RANGE, j, "a standard "
			    "deviation below 1e-100 (its weight 1/sd^2 would "
			    "overflow)");

		/* the phase's weight and its wrap need the modulus */
		if (c->kind == COL_PH && !isnan(t->ph[c->ch][row]) &&
		    isnan(t->val[c->ch][row])) {
			snprintf(msg, sizeof msg, "a phase needs its modulus "
			    "in the same row (%s is missing)",
			    channel_name(c->ch));
			return field_fail(r, BD_ERR_RANGE, j, msg);
		}
	}
	t->n++;
	return BD_OK;
}

static void
reader_close(reader *r)
{
	int j;

	if (r->fp != NULL)
		fclose(r->fp);
	free(r->line);
	free(r->field);
	if (r->col != NULL)
		for (j = 0; j < r->ncol; j++)
			free(r->col[j].name);
	free(r->col);
}

int
table_read(const char *path, table **out, bd_error *err)
{
	reader r;
	int st;

	memset(&r, 0, sizeof r);
	r.path = path;
	r.err = err;
	r.fp = fopen(path, "r");
	if (r.fp == NULL)
		return bd_fail(err, BD_ERR_IO, "%s: cannot open: %s", path,
		    strerror(errno));
	r.t = table_alloc(0);
	if (r.t == NULL) {
		reader_close(&r);
		return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	}
	st = read_header(&r);
	while (st == BD_OK) {
		st = next_line(&r);
		if (st == 1)
			st = read_row(&r);
		else if (st == 0) {
			if (r.t->n == 0)
				st = bd_fail(err, BD_ERR_NODATA,
				    "%s:%ld:1: no data rows after the header",
				    path, r.lineno);
			break;
		}
	}
	if (st == BD_OK && (r.t->path = strdup(path)) == NULL)
		st = bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	reader_close(&r);
	if (st != BD_OK) {
		table_free(r.t);
		return st;
	}
	*out = r.t;
	return BD_OK;
}

/* ---------------------------------------------------------------- writing */

static void
put_number(FILE *fp, double v)
{
	if (isnan(v))
		fputs("\tnan", fp);
	else
		fprintf(fp, "\t%.10g", v);
}

int
table_write(const char *path, const table *t, bd_error *err)
{
	atomic_file af;
	int st, ch, i, k;

	if ((st = atomic_open(&af, path, err)) != BD_OK)
		return st;
	fputs("freq_hz", af.fp);
	for (ch = 0; ch < CH_COUNT; ch++)
		for (k = 0; k < COL_KINDS && t->val[ch] != NULL; k++)
			if (*col_array((table *)t, k, ch) != NULL)
				fprintf(af.fp, "\t%s%s", channel_name(ch),
				    kind_suffix(k));
	fputc('\n', af.fp);
	for (i = 0; i < t->n; i++) {
		fprintf(af.fp, "%.10g", t->freq[i]);
		for (ch = 0; ch < CH_COUNT; ch++)
			for (k = 0; k < COL_KINDS && t->val[ch] != NULL; k++) {
				const double *a = *col_array((table *)t, k, ch);

				if (a != NULL)
					put_number(af.fp, a[i]);
			}
		fputc('\n', af.fp);
	}
	return atomic_commit(&af, err);
}
