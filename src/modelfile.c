/* modelfile.c - model files: topology keywords plus parameter lines.
 *
 * The file is read three times: the first pass builds the topology from
 * the keyword lines (name, segment, connection, loss, sensor, seatmass,
 * rotation, factor, head, force), the second applies every other line
 * but tie lines as a parameter line, so parameter lines may name
 * anything the topology defines, wherever they stand, and the third the
 * tie lines (tie TARGET = EXPR, ties.h). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "modelfile.h"
#include "params.h"
#include "ties.h"
#include "util.h"

#define MAX_WORDS (MODEL_MAX_CONN + 2)

static const char *const keywords[] = {
	"name", "segment", "connection", "loss", "sensor", "seatmass", "head",
	"force", "rotation", "factor"
};

static int
is_keyword(const char *w)
{
	size_t i;

	for (i = 0; i < sizeof keywords / sizeof keywords[0]; i++)
		if (strcmp(w, keywords[i]) == 0)
			return 1;
	return 0;
}

/* Checks that keyword w[0] has between lo and hi arguments. */
static int
nargs(int nw, char **w, int lo, int hi, const char *usage, bd_error *err)
{
	if (nw - 1 < lo || nw - 1 > hi)
		return bd_fail(err, BD_ERR_PARSE, "usage: %s %s", w[0], usage);
	return BD_OK;
}

static int
parse_number(const char *what, const char *s, double *v, bd_error *err)
{
	int st = util_parse_double(s, v);

	return st == BD_OK ? BD_OK : bd_fail(err, st, "bad %s '%s'", what, s);
}

/* A 1-based connection number of m. */
static int
parse_conn(const model *m, const char *s, int *c, bd_error *err)
{
	long n;
	int st = util_parse_long(s, 1, MODEL_MAX_CONN, &n);

	if (st == BD_ERR_PARSE)
		return bd_fail(err, st, "'%s' is not a connection number", s);
	if (st != BD_OK || n > m->nconn)
		return bd_fail(err, BD_ERR_RANGE,
		    "no connection %s (the model has %d so far)", s, m->nconn);
	*c = (int)n - 1;
	return BD_OK;
}

/* The axes a connection acts along: distinct letters of x, y, z ("z",
 * "xz"), into a mask of 1 << AX_X .... */
static int
parse_axes(const char *s, unsigned *axes, bd_error *err)
{
	const char *p, *q;

	*axes = 0;
	for (p = s; *p != '\0'; p++) {
		q = memchr(axis_letter, *p, AX_COUNT);
		if (q == NULL || (*axes >> (q - axis_letter) & 1u))
			return bd_fail(err, BD_ERR_PARSE, "connection: axes "
			    "'%s': distinct letters of x, y, z, like z or xz",
			    s);
		*axes |= 1u << (q - axis_letter);
	}
	return *axes ? BD_OK : bd_fail(err, BD_ERR_PARSE,
	    "connection: no axes given");
}

/* "force N [N...]": each connection once, each starting at the base. */
static int
set_force(model *m, int nw, char **w, bd_error *err)
{
	int k, j, c, st;

	if (m->nforce > 0)
		return bd_fail(err, BD_ERR_INVAL, "force given twice");
	for (k = 1; k < nw; k++) {
		if ((st = parse_conn(m, w[k], &c, err)) != BD_OK)
			return st;
		if (m->conn[c].from != MODEL_SEAT &&
		    m->conn[c].from != MODEL_BACKREST)
			return bd_fail(err, BD_ERR_INVAL, "force: connection "
			    "%d starts at %s, not at the seat or backrest",
			    c + 1, model_node_name(m, m->conn[c].from));
		for (j = 0; j < m->nforce; j++)
			if (m->force[j] == c)
				return bd_fail(err, BD_ERR_INVAL,
				    "force: connection %d listed twice", c + 1);
		m->force[m->nforce++] = c;
	}
	return BD_OK;
}

/* Applies one topology line to m. */
static int
topology_line(model *m, int nw, char **w, int *named, bd_error *err)
{
	double a, b;
	int from, to, c, ch, st;

	if (strcmp(w[0], "name") == 0) {
		if ((st = nargs(nw, w, 1, 1, "NAME", err)) != BD_OK)
			return st;
		if (*named)
			return bd_fail(err, BD_ERR_INVAL, "name given twice");
		if (strlen(w[1]) >= MODEL_NAME_MAX)
			return bd_fail(err, BD_ERR_RANGE, "name longer than %d "
			    "characters", MODEL_NAME_MAX - 1);
		if (!model_name_ok(w[1]))
			return bd_fail(err, BD_ERR_INVAL, "name '%s': 1 to %d "
			    "letters, digits and _ - + . (not starting with . "
			    "or -)", w[1], MODEL_NAME_MAX - 1);
		snprintf(m->name, sizeof m->name, "%s", w[1]);
		*named = 1;
		return BD_OK;
	}
	if (strcmp(w[0], "segment") == 0) {
		if ((st = nargs(nw, w, 2, 2, "NAME MASS", err)) != BD_OK ||
		    (st = parse_number("mass", w[2], &a, err)) != BD_OK)
			return st;
		/* The rule of params_check, a subnormal mass included. */
		if (!model_value_ok(PAR_MASS, a))
			return bd_fail(err, BD_ERR_RANGE, "segment '%s': mass "
			    "must be positive and finite", w[1]);
		st = model_add_segment(m, w[1], a, err);
		return st < 0 ? st : BD_OK;
	}
	if (strcmp(w[0], "connection") == 0) {
		unsigned axes = 7u;

		if ((st = nargs(nw, w, 2, 3, "FROM TO [AXES]", err)) != BD_OK ||
		    (nw == 4 && (st = parse_axes(w[3], &axes, err)) != BD_OK))
			return st;
		from = model_find_node(m, w[1]);
		to = model_find_node(m, w[2]);
		if (from == -100 || to == -100)
			return bd_fail(err, BD_ERR_INVAL, "connection: unknown "
			    "node '%s' (seat, backrest or a segment defined "
			    "above)", from == -100 ? w[1] : w[2]);
		if (to < 0)
			return bd_fail(err, BD_ERR_INVAL, "connection: '%s' is "
			    "the base; a connection ends at a segment", w[2]);
		if ((st = model_add_connection(m, from, to, err)) < 0)
			return st;
		return axes == 7u ? BD_OK : model_conn_set_axes(m, st, axes, err);
	}
	if (strcmp(w[0], "loss") == 0) {
		if ((st = nargs(nw, w, 1, 1, "CONNECTION", err)) != BD_OK ||
		    (st = parse_conn(m, w[1], &c, err)) != BD_OK)
			return st;
		return model_add_loss_factor(m, c, err);
	}
	if (strcmp(w[0], "factor") == 0) {
		if ((st = nargs(nw, w, 1, 1, "NAME", err)) != BD_OK)
			return st;
		st = model_add_factor(m, w[1], 1.0, err);
		return st < 0 ? st : BD_OK;
	}
	if (strcmp(w[0], "rotation") == 0) {
		int axis;

		if ((st = nargs(nw, w, 2, 2, "CONNECTION pitch|roll", err)) !=
		    BD_OK || (st = parse_conn(m, w[1], &c, err)) != BD_OK)
			return st;
		if ((axis = rot_axis_find(w[2])) < 0)
			return bd_fail(err, BD_ERR_PARSE, "rotation: '%s': "
			    "pitch or roll", w[2]);
		st = model_add_rotation(m, c, axis, err);
		return st < 0 ? st : BD_OK;
	}
	if (strcmp(w[0], "sensor") == 0 && nw == 3 &&
	    strcmp(w[1], "height") == 0) {
		if ((st = parse_number("sensor height", w[2], &a, err)) != BD_OK)
			return st;
		return model_set_sensor_height(m, a, err);
	}
	if (strcmp(w[0], "sensor") == 0 && nw == 3 &&
	    strcmp(w[1], "tilt") == 0) {
		if (strcmp(w[2], "on") != 0 && strcmp(w[2], "off") != 0)
			return bd_fail(err, BD_ERR_PARSE, "usage: sensor tilt "
			    "on|off");
		m->tilt = strcmp(w[2], "on") == 0;
		return BD_OK;
	}
	if (strcmp(w[0], "sensor") == 0) {
		st = nargs(nw, w, 3, 3, "CHANNEL F_HZ ZETA | height H | "
		    "tilt on|off", err);
		if (st != BD_OK)
			return st;
		if ((ch = channel_find(w[1])) < 0)
			return bd_fail(err, BD_ERR_INVAL, "sensor: unknown "
			    "channel '%s'", w[1]);
		if ((st = parse_number("frequency", w[2], &a, err)) != BD_OK ||
		    (st = parse_number("damping ratio", w[3], &b, err)) !=
		    BD_OK)
			return st;
		if (!model_value_ok(PAR_SENSOR_F, a) ||
		    !model_value_ok(PAR_SENSOR_ZETA, b))
			return bd_fail(err, BD_ERR_RANGE, "sensor %s: %s",
			    w[1], model_value_rule(model_value_ok(PAR_SENSOR_F,
			    a) ? PAR_SENSOR_ZETA : PAR_SENSOR_F));
		return model_add_sensor(m, ch, a, b, err);
	}
	if (strcmp(w[0], "seatmass") == 0) {
		if ((st = nargs(nw, w, 1, 1, "MASS", err)) != BD_OK ||
		    (st = parse_number("seat mass", w[1], &a, err)) != BD_OK)
			return st;
		return model_add_seat_mass(m, a, err);
	}
	if (strcmp(w[0], "head") == 0) {
		if ((st = nargs(nw, w, 1, 1, "SEGMENT", err)) != BD_OK)
			return st;
		if (m->head >= 0)
			return bd_fail(err, BD_ERR_INVAL, "head given twice");
		if ((m->head = model_find_node(m, w[1])) < 0) {
			m->head = -1;
			return bd_fail(err, BD_ERR_INVAL, "head: no segment "
			    "'%s' defined above", w[1]);
		}
		return BD_OK;
	}
	if ((st = nargs(nw, w, 1, MODEL_MAX_CONN, "CONNECTION...", err)) !=
	    BD_OK)
		return st;
	return set_force(m, nw, w, err);
}

/* Whether the seat or the backrest moves segment seg, through any chain
 * of connections. */
static int
reached_from_base(const model *m, int seg)
{
	unsigned char in[MODEL_MAX_SEG] = { 0 };
	int i, grew = 1;

	while (grew) {
		grew = 0;
		for (i = 0; i < m->nconn; i++) {
			const model_conn *c = &m->conn[i];
			int a = c->from < 0 || in[c->from], b = in[c->to];

			if (a && !b) {
				in[c->to] = 1;
				grew = 1;
			} else if (b && c->from >= 0 && !in[c->from]) {
				in[c->from] = 1;
				grew = 1;
			}
		}
	}
	return in[seg];
}

/* What a complete model needs: a segment, a head that the base moves, and
 * force connections (all connections from the seat when the file has no
 * force line). */
static int
finish(model *m, bd_error *err)
{
	int i;

	if (m->nseg == 0)
		return bd_fail(err, BD_ERR_INVAL, "no segment defined");
	if (m->head < 0)
		return bd_fail(err, BD_ERR_INVAL, "no head line (which "
		    "segment does STHT measure?)");

	if (m->nforce == 0) {
		for (i = 0; i < m->nconn; i++)
			if (m->conn[i].from == MODEL_SEAT)
				m->force[m->nforce++] = i;
		if (m->nforce == 0)
			return bd_fail(err, BD_ERR_INVAL, "no connection from "
			    "the seat: give a force line");
	}
	/* Its STHT would be 0 at every frequency (W7). */
	if (!reached_from_base(m, m->head))
		return bd_fail(err, BD_ERR_INVAL, "head: segment '%s' is not "
		    "connected to the seat or the backrest, through any "
		    "connection", m->seg[m->head].name);
	return BD_OK;
}

/* One pass over the file: topology lines when pass is 0, parameter lines
 * when it is 1, tie lines when it is 2. */
static int
read_pass(model *m, FILE *fp, const char *path, int pass, long *seen,
    long *lineno, bd_error *err)
{
	char *line = NULL, *w[MAX_WORDS];
	size_t cap = 0;
	int st, nw, named = 0;
	bd_error e;

	*lineno = 0;
	while ((st = util_getline(fp, path, &line, &cap, lineno, err)) == 1) {
		nw = util_split(line, w, MAX_WORDS, 0);
		if (nw == 0)
			continue;
		if (nw < 0) {
			st = bd_fail(err, BD_ERR_PARSE,
			    "%s:%ld: too many words", path, *lineno);
			break;
		}
		/* ties last, so that no parameter line thaws a target */
		if ((is_keyword(w[0]) ? 0 : strcmp(w[0], "tie") == 0 ? 2 :
		    1) != pass)
			continue;
		st = pass == 0 ? topology_line(m, nw, w, &named, &e) :
		    pass == 1 ? params_apply_line(m, nw, w, *lineno, seen, &e) :
		    ties_parse(m, nw - 1, w + 1, &e);
		if (st > 0)
			st = BD_OK;
		if (st != BD_OK) {
			bd_fail(err, st, "%s:%ld: %s", path, *lineno, e.msg);
			break;
		}
	}
	free(line);
	return st;
}

/* Starts nm named after the file (its base name without extension), for
 * files without a name line. */
static void
default_name(model *nm, const char *path)
{
	const char *base = strrchr(path, '/'), *dot;
	char name[MODEL_NAME_MAX];
	size_t n;

	base = base != NULL ? base + 1 : path;
	dot = strrchr(base, '.');
	n = dot != NULL && dot != base ? (size_t)(dot - base) : strlen(base);
	if (n >= sizeof name)
		n = sizeof name - 1;
	memcpy(name, base, n);
	name[n] = '\0';
	/* Other characters become '_', so the name stays a valid one. */
	for (n = 0; name[n] != '\0'; n++)
		if (strchr(MODEL_NAME_CHARS, name[n]) == NULL)
			name[n] = '_';
	model_init(nm, model_name_ok(name) ? name : "model");
}

int
modelfile_read(model *m, const char *path, bd_error *err)
{
	FILE *fp;
	model *nm;
	long *seen = NULL, lineno;
	int st, fin = BD_OK;
	bd_error e;

	if ((fp = fopen(path, "r")) == NULL)
		return bd_fail(err, BD_ERR_IO, "%s: cannot open: %s", path,
		    strerror(errno));
	if ((nm = malloc(sizeof *nm)) == NULL) {
		fclose(fp);
		return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	}
	default_name(nm, path);
	st = read_pass(nm, fp, path, 0, NULL, &lineno, err);
	if (st == 0)
		fin = finish(nm, &e);
	if (st == 0 && (seen = calloc((size_t)nm->np + 1, sizeof *seen)) ==
	    NULL)
		st = bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	/* The parameter lines are read even when the topology is incomplete,
	 * so that an unknown word is reported at its line first. */
	if (st == 0) {
		rewind(fp);
		st = read_pass(nm, fp, path, 1, seen, &lineno, err);
	}
	if (st == 0 && fin == BD_OK) {
		rewind(fp);
		st = read_pass(nm, fp, path, 2, NULL, &lineno, err);
	}
	if (st == 0 && fin != BD_OK)
		st = bd_fail(err, fin, "%s:%ld: %s", path,
		    lineno > 0 ? lineno : 1, e.msg);
	if (st == 0)
		*m = *nm;
	fclose(fp);
	free(seen);
	free(nm);
	return st == 0 ? BD_OK : st;
}

/* Writes the segment line of node (a segment index) unless done. */
static void
write_segment(const model *m, int node, unsigned char *done, FILE *fp)
{
	char a[32];

	if (node < 0 || done[node])
		return;
	done[node] = 1;
	fprintf(fp, "segment %s %s\n", m->seg[node].name,
	    util_format_exact(a, sizeof a, m->par[m->seg[node].mass].value));
}

/* " xz" for a connection that acts along x and z alone, "" for one that
 * acts along all three. */
static const char *
conn_axes(const model_conn *c, char *buf, size_t size)
{
	size_t n = 0;
	int a;

	buf[0] = '\0';
	if (c->off_axes == 0 || size < AX_COUNT + 2)
		return buf;
	buf[n++] = ' ';
	for (a = 0; a < AX_COUNT; a++)
		if (!(c->off_axes >> a & 1u))
			buf[n++] = axis_letter[a];
	buf[n] = '\0';
	return buf;
}

/* The topology is written in parameter order (each segment, connection,
 * loss factor, sensor, seat mass, sensor height and rotation where its
 * first parameter stands), so that reading the file back builds the
 * parameters in the same order (a rotation's h.SEG and h.sensor come
 * just before its Kr when it made them).  A
 * segment added after a connection that now reaches it (a seat cushion)
 * is written just before that connection instead. */
void
modelfile_print(const model *m, FILE *fp)
{
	unsigned char done[MODEL_MAX_SEG] = { 0 };
	char a[32], b[32], ax[8];
	int i;

	fprintf(fp, "# biodyn model\nname %s\n", m->name);
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];
		const model_conn *c = &m->conn[p->kind == PAR_K ? p->owner : 0];

		if (p->kind == PAR_MASS)
			write_segment(m, p->owner, done, fp);
		else if (p->kind == PAR_K && i == c->k) {
			write_segment(m, c->from, done, fp);
			write_segment(m, c->to, done, fp);
			fprintf(fp, "connection %s %s%s\t# %d\n",
			    model_node_name(m, c->from),
			    model_node_name(m, c->to),
			    conn_axes(c, ax, sizeof ax), p->owner + 1);
		} else if (p->kind == PAR_ETA)
			fprintf(fp, "loss %d\n", p->owner + 1);
		else if (p->kind == PAR_SEAT_MASS)
			fprintf(fp, "seatmass %s\n",
			    util_format_exact(a, sizeof a, p->value));
		else if (p->kind == PAR_SENSOR_F)
			fprintf(fp, "sensor %s %s %s\n",
			    channel_name(p->owner),
			    util_format_exact(a, sizeof a, p->value),
			    util_format_exact(b, sizeof b,
			    m->par[m->sensor[p->owner].zeta].value));
		else if (p->kind == PAR_SENSOR_H)
			fprintf(fp, "sensor height %s\n",
			    util_format_exact(a, sizeof a, p->value));
		else if (p->kind == PAR_FACTOR)
			fprintf(fp, "factor %s\n", m->factor_name[p->owner]);
		else if (p->kind == PAR_KR)
			fprintf(fp, "rotation %d %s\n",
			    m->rot[p->owner].conn + 1,
			    rot_axis_name[m->rot[p->owner].axis]);
	}
	if (m->tilt)
		fputs("sensor tilt on\n", fp);
	if (m->head >= 0)
		fprintf(fp, "head %s\n", model_node_name(m, m->head));
	if (m->nforce > 0) {
		fputs("force", fp);
		for (i = 0; i < m->nforce; i++)
			fprintf(fp, " %d", m->force[i] + 1);
		fputc('\n', fp);
	}
	params_print(m, fp);
	for (i = 0; i < m->ntie; i++) {
		char t[64], e[160];

		fprintf(fp, "tie %s = %s\n", model_param_name(m,
		    m->tie[i].target, t, sizeof t), ties_expr(m, i, e,
		    sizeof e));
	}
}

int
modelfile_write(const model *m, const char *path, bd_error *err)
{
	atomic_file af;
	int st;

	if ((st = atomic_open(&af, path, err)) != BD_OK)
		return st;
	modelfile_print(m, af.fp);
	return atomic_commit(&af, err);
}
