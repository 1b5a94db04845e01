/* selector.c - choosing parameters by name (DESIGN.md section 5).
 *
 * Each word is parsed into a pattern (kinds, connection, matrix entry,
 * segment, channel, and filters for diagonal and frozen entries); a
 * parameter is selected when it fits the pattern of any word. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "selector.h"
#include "util.h"

#define KIND_BIT(k) (1u << (k))
#define KINDS_KC (KIND_BIT(PAR_K) | KIND_BIT(PAR_C))
#define KINDS_SENSOR (KIND_BIT(PAR_SENSOR_F) | KIND_BIT(PAR_SENSOR_ZETA))
#define KINDS_MASS (KIND_BIT(PAR_MASS) | KIND_BIT(PAR_SEAT_MASS))
#define KINDS_HEIGHT (KIND_BIT(PAR_HEIGHT) | KIND_BIT(PAR_SENSOR_H))
#define KINDS_ROT (KIND_BIT(PAR_KR) | KIND_BIT(PAR_CR) | \
	KIND_BIT(PAR_INERTIA) | KINDS_HEIGHT)

enum { DIAG_ANY, DIAG_ONLY, DIAG_OFF };

typedef struct pattern {
	unsigned kinds;		/* KIND_BIT of each kind selected */
	int owner;		/* connection, segment or channel; -1 any */
	int row, col;		/* matrix entry; -1 any */
	int rseg;		/* the rotating segment of I.SEG; -1 any */
	int diag;		/* DIAG_ANY, DIAG_ONLY, DIAG_OFF */
	int frozen;		/* -1 any, 0 free only, 1 frozen only */
} pattern;

static pattern
pattern_any(unsigned kinds)
{
	pattern p = { kinds, -1, -1, -1, -1, DIAG_ANY, -1 };

	return p;
}

static int
pattern_fits(const model *m, const pattern *p, const model_param *q)
{
	if (!(p->kinds & KIND_BIT(q->kind)))
		return 0;
	if (q->kind == PAR_KR || q->kind == PAR_CR || q->kind == PAR_INERTIA) {
		const model_rot *r = &m->rot[q->owner];

		return (p->owner < 0 || r->conn == p->owner) &&
		    (p->rseg < 0 || r->seg == p->rseg) &&
		    (p->row < 0 || q->row == p->row) &&
		    (p->frozen < 0 || (q->frozen != 0) == p->frozen);
	}
	if (p->owner >= 0 && q->owner != p->owner)
		return 0;
	if (q->kind == PAR_K || q->kind == PAR_C) {
		if ((p->row >= 0 && q->row != p->row) ||
		    (p->col >= 0 && q->col != p->col))
			return 0;
		if ((p->diag == DIAG_ONLY && q->row != q->col) ||
		    (p->diag == DIAG_OFF && q->row == q->col))
			return 0;
	}
	if (p->frozen >= 0 && (q->frozen != 0) != p->frozen)
		return 0;
	return 1;
}

/* Parses a connection number ("3") or "*" at s, up to end; stores the
 * 0-based index or -1 in *conn. */
static int
parse_conn(const model *m, const char *word, const char *s, size_t len,
    int *conn, bd_error *err)
{
	char num[16];
	long n;

	if (len == 1 && *s == '*') {
		*conn = -1;
		return BD_OK;
	}
	if (len == 0 || len >= sizeof num || strspn(s, "0123456789") < len)
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: not a selector (expected a connection number or *)",
		    word);
	memcpy(num, s, len);
	num[len] = '\0';
	if (util_parse_long(num, 0, 1000000, &n) != BD_OK || n < 1 ||
	    n > m->nconn)
		return bd_fail(err, BD_ERR_RANGE,
		    "%s: no connection %s (the model has %d)", word, num,
		    m->nconn);
	*conn = (int)n - 1;
	return BD_OK;
}

/* One axis letter (x, y, z) or "*". */
static int
parse_axis(const char *word, const char *s, size_t len, int *ax,
    bd_error *err)
{
	const char *p;

	if (len != 1)
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: not a selector (expected an entry like K2[x,z])",
		    word);
	if (*s == '*') {
		*ax = -1;
		return BD_OK;
	}
	p = memchr(axis_letter, *s, AX_COUNT);
	if (p == NULL)
		return bd_fail(err, BD_ERR_RANGE,
		    "%s: axis must be x, y or z", word);
	*ax = (int)(p - axis_letter);
	return BD_OK;
}

/* "K", "K3", "K*", "K2[x,z]", "C*[*,y]" ... */
static int
parse_matrix(const model *m, const char *word, pattern *p, bd_error *err)
{
	const char *s = word + 1, *br = strchr(word, '['), *comma, *close;
	size_t len;
	int st;

	*p = pattern_any(KIND_BIT(word[0] == 'K' ? PAR_K : PAR_C));
	if (*s == '\0')
		return BD_OK;
	len = br != NULL ? (size_t)(br - s) : strlen(s);
	if ((st = parse_conn(m, word, s, len, &p->owner, err)) != BD_OK)
		return st;
	if (br == NULL)
		return BD_OK;
	comma = strchr(br, ',');
	close = strchr(br, ']');
	if (comma == NULL || close == NULL || close < comma || close[1] != '\0')
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: not a selector (expected an entry like K2[x,z])",
		    word);
	if ((st = parse_axis(word, br + 1, (size_t)(comma - br - 1), &p->row,
	    err)) != BD_OK)
		return st;
	return parse_axis(word, comma + 1, (size_t)(close - comma - 1),
	    &p->col, err);
}

/* The segment named by the len characters at name, into *seg. */
static int
find_segment(const model *m, const char *word, const char *name, size_t len,
    int *seg, bd_error *err)
{
	int i;

	for (i = 0; i < m->nseg; i++)
		if (strlen(m->seg[i].name) == len &&
		    strncmp(m->seg[i].name, name, len) == 0) {
			*seg = i;
			return BD_OK;
		}
	return bd_fail(err, BD_ERR_NOMATCH, "%s: no segment '%.*s'", word,
	    (int)len, name);
}

/* "m.NAME", "m.seat" (the seat mass) or "m.*" (all of them). */
static int
parse_mass(const model *m, const char *word, pattern *p, bd_error *err)
{
	const char *name = word + 2;

	*p = pattern_any(KINDS_MASS);
	if (*name == '\0')
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: not a selector (expected m.SEGMENT or m.*)", word);
	if (strcmp(name, "*") == 0)
		return BD_OK;
	if (strcmp(name, "seat") == 0) {
		p->kinds = KIND_BIT(PAR_SEAT_MASS);
		return m->seatmass >= 0 ? BD_OK : bd_fail(err, BD_ERR_NOMATCH,
		    "%s: the model has no seat mass (a model file gives it "
		    "with 'seatmass M')", word);
	}
	p->kinds = KIND_BIT(PAR_MASS);
	return find_segment(m, word, name, strlen(name), &p->owner, err);
}

/* "eta3" or "eta*". */
static int
parse_eta(const model *m, const char *word, pattern *p, bd_error *err)
{
	int st;

	*p = pattern_any(KIND_BIT(PAR_ETA));
	if ((st = parse_conn(m, word, word + 3, strlen(word + 3), &p->owner,
	    err)) != BD_OK)
		return st;
	if (p->owner >= 0 && m->conn[p->owner].eta < 0)
		return bd_fail(err, BD_ERR_NOMATCH,
		    "%s: connection %d has no loss factor", word,
		    p->owner + 1);
	return BD_OK;
}

/* "sensor.CH.f", "sensor.CH.zeta", "sensor.CH" with CH a channel or "*",
 * and "sensor.*.f" ... */
static int
parse_sensor(const char *word, pattern *p, bd_error *err)
{
	char ch[16];
	const char *s = word + 7, *dot = strchr(s, '.');
	size_t len = dot != NULL ? (size_t)(dot - s) : strlen(s);

	*p = pattern_any(KINDS_SENSOR);
	if (len == 0 || len >= sizeof ch)
		return bd_fail(err, BD_ERR_PARSE, "%s: not a selector", word);
	memcpy(ch, s, len);
	ch[len] = '\0';
	if (strcmp(ch, "*") != 0 && (p->owner = channel_find(ch)) < 0)
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: unknown channel '%s'", word, ch);
	if (dot == NULL || strcmp(dot, ".*") == 0)
		return BD_OK;
	if (strcmp(dot, ".f") == 0)
		p->kinds = KIND_BIT(PAR_SENSOR_F);
	else if (strcmp(dot, ".zeta") == 0)
		p->kinds = KIND_BIT(PAR_SENSOR_ZETA);
	else
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: not a selector (a sensor has f and zeta)", word);
	return BD_OK;
}

/* The "[pitch]" of a rotation's name at s, "[*]" or nothing (any axis),
 * into *axis. */
static int
parse_rot_axis(const char *word, const char *s, int *axis, bd_error *err)
{
	char name[16];
	size_t len = strlen(s);

	*axis = -1;
	if (len == 0)
		return BD_OK;
	if (s[0] != '[' || s[len - 1] != ']' || len - 2 >= sizeof name)
		return bd_fail(err, BD_ERR_PARSE, "%s: not a selector "
		    "(expected an entry like Kr6[pitch])", word);
	memcpy(name, s + 1, len - 2);
	name[len - 2] = '\0';
	if (strcmp(name, "*") == 0)
		return BD_OK;
	if ((*axis = rot_axis_find(name)) < 0)
		return bd_fail(err, BD_ERR_RANGE, "%s: a rotation is pitch or "
		    "roll", word);
	return BD_OK;
}

/* "Kr", "Kr6", "Kr*", "Kr6[pitch]", "Cr*[roll]" ... */
static int
parse_rot_matrix(const model *m, const char *word, pattern *p, bd_error *err)
{
	const char *s = word + 2, *br = strchr(word, '[');
	size_t len = br != NULL ? (size_t)(br - s) : strlen(s);
	int st;

	*p = pattern_any(KIND_BIT(word[0] == 'K' ? PAR_KR : PAR_CR));
	if (len > 0 && (st = parse_conn(m, word, s, len, &p->owner, err)) !=
	    BD_OK)
		return st;
	return parse_rot_axis(word, s + len, &p->row, err);
}

/* "I.SEG[pitch]", "I.SEG", "I.*", "I.*[roll]". */
static int
parse_inertia(const model *m, const char *word, pattern *p, bd_error *err)
{
	const char *s = word + 2, *br = strchr(word, '[');
	size_t len = br != NULL ? (size_t)(br - s) : strlen(s);
	int st;

	*p = pattern_any(KIND_BIT(PAR_INERTIA));
	if (len == 0)
		return bd_fail(err, BD_ERR_PARSE,
		    "%s: not a selector (expected I.SEGMENT[pitch])", word);
	if (!(len == 1 && *s == '*') &&
	    (st = find_segment(m, word, s, len, &p->rseg, err)) != BD_OK)
		return st;
	return parse_rot_axis(word, s + len, &p->row, err);
}

/* "h.SEG", "h.sensor" or "h.*" (all the heights). */
static int
parse_height(const model *m, const char *word, pattern *p, bd_error *err)
{
	const char *name = word + 2;

	*p = pattern_any(KINDS_HEIGHT);
	if (strcmp(name, "*") == 0)
		return BD_OK;
	if (strcmp(name, "sensor") == 0) {
		p->kinds = KIND_BIT(PAR_SENSOR_H);
		return BD_OK;
	}
	p->kinds = KIND_BIT(PAR_HEIGHT);
	return find_segment(m, word, name, strlen(name), &p->owner, err);
}

/* Parses one word into p. */
static int
parse_word(const model *m, const char *w, pattern *p, bd_error *err)
{
	static const struct {
		const char *name;
		unsigned kinds;
		int diag, frozen;
	} groups[] = {
		{ "all", ~0u, DIAG_ANY, -1 },
		{ "diag", KINDS_KC, DIAG_ONLY, -1 },
		{ "offdiag", KINDS_KC, DIAG_OFF, -1 },
		{ "masses", KINDS_MASS, DIAG_ANY, -1 },
		{ "rotation", KINDS_ROT, DIAG_ANY, -1 },
		{ "free", ~0u, DIAG_ANY, 0 },
		{ "frozen", ~0u, DIAG_ANY, 1 },
	};
	size_t i;

	for (i = 0; i < sizeof groups / sizeof groups[0]; i++)
		if (strcmp(w, groups[i].name) == 0) {
			*p = pattern_any(groups[i].kinds);
			p->diag = groups[i].diag;
			p->frozen = groups[i].frozen;
			return BD_OK;
		}
	if (strncmp(w, "Kr", 2) == 0 || strncmp(w, "Cr", 2) == 0)
		return parse_rot_matrix(m, w, p, err);
	if (w[0] == 'K' || w[0] == 'C')
		return parse_matrix(m, w, p, err);
	if (strncmp(w, "I.", 2) == 0)
		return parse_inertia(m, w, p, err);
	if (strncmp(w, "h.", 2) == 0)
		return parse_height(m, w, p, err);
	if (strncmp(w, "m.", 2) == 0)
		return parse_mass(m, w, p, err);
	if (strncmp(w, "eta", 3) == 0)
		return parse_eta(m, w, p, err);
	if (strncmp(w, "sensor.", 7) == 0)
		return parse_sensor(w, p, err);
	for (i = 0; i < (size_t)m->nfactor; i++)
		if (strcmp(w, m->factor_name[i]) == 0) {
			*p = pattern_any(KIND_BIT(PAR_FACTOR));
			p->owner = (int)i;
			return BD_OK;
		}
	return bd_fail(err, BD_ERR_PARSE, "%s: not a selector (try K2[x,z], "
	    "K3, K*[x,z], m.pelvis, eta3, Kr6[pitch], I.head[pitch], h.head, "
	    "K, C, diag, offdiag, masses, rotation, free, frozen or all)", w);
}

/* Says why a well-formed word selects nothing. */
static int
nomatch(const model *m, const char *w, const pattern *p, bd_error *err)
{
	if (p->frozen == 1)
		return bd_fail(err, BD_ERR_NOMATCH,
		    "%s: no parameter is frozen", w);
	if (p->frozen == 0)
		return bd_fail(err, BD_ERR_NOMATCH,
		    "%s: no parameter is free", w);
	if ((p->kinds & KINDS_KC) == p->kinds && m->nconn == 0)
		return bd_fail(err, BD_ERR_NOMATCH,
		    "%s: the model has no connections", w);
	if ((p->kinds & KINDS_KC) == p->kinds && p->owner >= 0 &&
	    m->conn[p->owner].off_axes != 0) {
		char ax[AX_COUNT + 1];
		int a, n = 0;

		for (a = 0; a < AX_COUNT; a++)
			if (!(m->conn[p->owner].off_axes >> a & 1u))
				ax[n++] = axis_letter[a];
		ax[n] = '\0';
		return bd_fail(err, BD_ERR_NOMATCH, "%s: connection %d acts "
		    "along %s alone", w, p->owner + 1, ax);
	}
	if (p->kinds == KIND_BIT(PAR_ETA))
		return bd_fail(err, BD_ERR_NOMATCH,
		    "%s: no connection has a loss factor", w);
	if ((p->kinds & KINDS_ROT) == p->kinds)
		return bd_fail(err, BD_ERR_NOMATCH, "%s: no such rotation in "
		    "the model (a model file gives one with 'rotation "
		    "CONNECTION pitch|roll')", w);
	if ((p->kinds & KINDS_SENSOR) == p->kinds)
		return bd_fail(err, BD_ERR_NOMATCH, "%s: no such sensor "
		    "resonance in the model", w);
	return bd_fail(err, BD_ERR_NOMATCH, "%s: selects no parameter", w);
}

int
selector_match(const model *m, int nw, char **words, unsigned char *mask,
    bd_error *err)
{
	int i, k, n, total = 0, st;
	pattern p;

	if (m->np > 0)
		memset(mask, 0, (size_t)m->np);
	if (nw <= 0)
		return bd_fail(err, BD_ERR_PARSE, "no selector given");
	for (k = 0; k < nw; k++) {
		if ((st = parse_word(m, words[k], &p, err)) != BD_OK)
			return st;
		for (i = n = 0; i < m->np; i++)
			if (pattern_fits(m, &p, &m->par[i]) &&
			    !model_param_absent(m, i)) {
				n++;
				if (!mask[i])
					total++;
				mask[i] = 1;
			}
		if (n == 0)
			return nomatch(m, words[k], &p, err);
	}
	return total;
}
