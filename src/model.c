/* model.c - model topology and the flat parameter array. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

const char axis_letter[AX_COUNT] = { 'x', 'y', 'z' };
const char *const rot_axis_name[ROT_COUNT] = { "pitch", "roll" };

static const char *const channel_names[CH_COUNT] = {
	"stht_x", "stht_y", "stht_z", "apms_x", "apms_y", "apms_z"
};

/* eqs. 16-21 number STHT x, z, y as J1, J2, J3 and APMS x, z, y as J4-J6 */
static const int paper_j[CH_COUNT] = { 1, 3, 2, 4, 6, 5 };

const char *
channel_name(int ch)
{
	return ch >= 0 && ch < CH_COUNT ? channel_names[ch] : "?";
}

int
channel_find(const char *name)
{
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++)
		if (strcmp(name, channel_names[ch]) == 0)
			return ch;
	return -1;
}

int
channel_paper_j(int ch)
{
	return ch >= 0 && ch < CH_COUNT ? paper_j[ch] : 0;
}

int
model_name_ok(const char *s)
{
	size_t n = strlen(s);

	return n > 0 && n < MODEL_NAME_MAX && s[0] != '.' && s[0] != '-' &&
	    strspn(s, MODEL_NAME_CHARS) == n;
}

void
model_init(model *m, const char *name)
{
	int ch;

	memset(m, 0, sizeof *m);
	snprintf(m->name, sizeof m->name, "%s", name ? name : "model");
	m->head = -1;
	m->seatmass = -1;
	m->sensor_h = -1;
	for (ch = 0; ch < CH_COUNT; ch++)
		m->sensor[ch].f = m->sensor[ch].zeta = -1;
}

/* Appends one parameter; returns its index or -1 when full. */
static int
add_param(model *m, int kind, int owner, int row, int col, double value)
{
	model_param *p;

	if (m->np >= MODEL_MAX_PARAM)
		return -1;
	p = &m->par[m->np];
	p->value = value;
	p->lo = -HUGE_VAL;
	p->hi = HUGE_VAL;
	p->frozen = 0;
	p->kind = kind;
	p->owner = owner;
	p->row = row;
	p->col = col;
	return m->np++;
}

static int
valid_name(const char *s)
{
	size_t n = strlen(s);
	const char *p;

	if (n == 0 || n >= MODEL_NAME_MAX)
		return 0;
	if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || *s == '_'))
		return 0;
	for (p = s; *p; p++)
		if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
		    (*p >= '0' && *p <= '9') || *p == '_' || *p == '-'))
			return 0;
	return 1;
}

int
model_add_segment(model *m, const char *name, double mass, bd_error *err)
{
	int i, mp;

	if (!valid_name(name))
		return bd_fail(err, BD_ERR_INVAL, "bad segment name '%s'", name);
	if (strcmp(name, "seat") == 0 || strcmp(name, "backrest") == 0)
		return bd_fail(err, BD_ERR_INVAL,
		    "'%s' is the moving base, not a segment", name);
	for (i = 0; i < m->nseg; i++)
		if (strcmp(m->seg[i].name, name) == 0)
			return bd_fail(err, BD_ERR_INVAL,
			    "segment '%s' defined twice", name);
	if (!(mass > 0.0) || !isfinite(mass))
		return bd_fail(err, BD_ERR_RANGE,
		    "segment '%s': mass must be positive", name);
	if (m->nseg >= MODEL_MAX_SEG)
		return bd_fail(err, BD_ERR_RANGE, "more than %d segments",
		    MODEL_MAX_SEG);
	mp = add_param(m, PAR_MASS, m->nseg, 0, 0, mass);
	if (mp < 0)
		return bd_fail(err, BD_ERR_RANGE, "more than %d parameters",
		    MODEL_MAX_PARAM);
	/* Masses come from anatomy (eq. 24), not from the fit: frozen until
	 * thawed. */
	m->par[mp].lo = 0.0;
	m->par[mp].frozen = 1;
	snprintf(m->seg[m->nseg].name, MODEL_NAME_MAX, "%s", name);
	m->seg[m->nseg].mass = mp;
	m->seg[m->nseg].height = -1;
	return m->nseg++;
}

int
model_add_connection(model *m, int from, int to, bd_error *err)
{
	model_conn *c;
	int i, r, k;

	if (to < 0 || to >= m->nseg)
		return bd_fail(err, BD_ERR_RANGE,
		    "a connection must end at a segment");
	if (!(from == MODEL_SEAT || from == MODEL_BACKREST ||
	    (from >= 0 && from < m->nseg)))
		return bd_fail(err, BD_ERR_RANGE, "unknown connection start");
	if (from == to)
		return bd_fail(err, BD_ERR_INVAL,
		    "a connection cannot join a segment to itself");
	if (m->nconn >= MODEL_MAX_CONN)
		return bd_fail(err, BD_ERR_RANGE, "more than %d connections",
		    MODEL_MAX_CONN);
	if (m->np + 18 > MODEL_MAX_PARAM)
		return bd_fail(err, BD_ERR_RANGE, "more than %d parameters",
		    MODEL_MAX_PARAM);
	i = m->nconn;
	c = &m->conn[i];
	c->from = from;
	c->to = to;
	c->eta = -1;
	for (k = 0; k < 2; k++)
		for (r = 0; r < 9; r++) {
			int p = add_param(m, k ? PAR_C : PAR_K, i, r / 3, r % 3,
			    0.0);
			double top = k ? MODEL_C_MAX : MODEL_K_MAX;

			/* A passive spring or damper cannot push the wrong
			 * way, and entries beyond these make the response
			 * solve lose its digits (see model.h). */
			m->par[p].lo = r % 4 == 0 ? 0.0 : -top;
			m->par[p].hi = top;
			if (r == 0)
				*(k ? &c->c : &c->k) = p;
		}
	return m->nconn++;
}

int
model_conn_set_axes(model *m, int conn, unsigned axes, bd_error *err)
{
	model_conn *c;
	int half, e;

	if (conn < 0 || conn >= m->nconn)
		return bd_fail(err, BD_ERR_RANGE, "no connection %d", conn + 1);
	if (axes == 0 || axes > 7u)
		return bd_fail(err, BD_ERR_RANGE,
		    "a connection acts along at least one of x, y, z");
	c = &m->conn[conn];
	c->off_axes = 7u & ~axes;
	for (half = 0; half < 2; half++)
		for (e = 0; e < 9; e++) {
			model_param *p = &m->par[(half ? c->c : c->k) + e];

			if (!model_param_absent(m, (half ? c->c : c->k) + e))
				continue;
			p->value = p->lo = p->hi = 0.0;
			p->frozen = 1;
		}
	return BD_OK;
}

int
model_param_absent(const model *m, int i)
{
	const model_param *p = &m->par[i];

	if (p->kind != PAR_K && p->kind != PAR_C)
		return 0;
	return (m->conn[p->owner].off_axes >> p->row & 1u) ||
	    (m->conn[p->owner].off_axes >> p->col & 1u);
}

int
model_param_count(const model *m)
{
	int i, n = 0;

	for (i = 0; i < m->np; i++)
		n += !model_param_absent(m, i);
	return n;
}

int
model_add_loss_factor(model *m, int conn, bd_error *err)
{
	int p;

	if (conn < 0 || conn >= m->nconn)
		return bd_fail(err, BD_ERR_RANGE, "no connection %d", conn + 1);
	if (m->conn[conn].eta >= 0)
		return bd_fail(err, BD_ERR_INVAL,
		    "connection %d already has a loss factor", conn + 1);
	p = add_param(m, PAR_ETA, conn, 0, 0, 0.0);
	if (p < 0)
		return bd_fail(err, BD_ERR_RANGE, "more than %d parameters",
		    MODEL_MAX_PARAM);
	m->par[p].lo = 0.0;
	m->conn[conn].eta = p;
	return BD_OK;
}

int
model_add_sensor(model *m, int ch, double f_hz, double zeta, bd_error *err)
{
	int pf, pz;

	if (ch < 0 || ch >= CH_COUNT)
		return bd_fail(err, BD_ERR_RANGE, "no channel %d", ch);
	if (m->sensor[ch].f >= 0)
		return bd_fail(err, BD_ERR_INVAL,
		    "%s already has a sensor resonance", channel_name(ch));
	if (!(f_hz > 0.0) || !(zeta > 0.0))
		return bd_fail(err, BD_ERR_RANGE,
		    "sensor frequency and damping must be positive");
	if (m->np + 2 > MODEL_MAX_PARAM)
		return bd_fail(err, BD_ERR_RANGE, "more than %d parameters",
		    MODEL_MAX_PARAM);
	pf = add_param(m, PAR_SENSOR_F, ch, 0, 0, f_hz);
	pz = add_param(m, PAR_SENSOR_ZETA, ch, 0, 0, zeta);
	m->par[pf].lo = 1e-3;
	m->par[pz].lo = 1e-4;
	m->sensor[ch].f = pf;
	m->sensor[ch].zeta = pz;
	return BD_OK;
}

int
model_add_seat_mass(model *m, double mass, bd_error *err)
{
	int p;

	if (m->seatmass >= 0)
		return bd_fail(err, BD_ERR_INVAL,
		    "the model already has a seat mass");
	if (!(mass >= 0.0) || !isfinite(mass))
		return bd_fail(err, BD_ERR_RANGE,
		    "a seat mass must be zero or positive");
	if ((p = add_param(m, PAR_SEAT_MASS, 0, 0, 0, mass)) < 0)
		return bd_fail(err, BD_ERR_RANGE, "more than %d parameters",
		    MODEL_MAX_PARAM);
	/* Free, unlike the segment masses: the part of the body that moves
	 * with the seat is found from the APMS, not from anatomy. */
	m->par[p].lo = 0.0;
	m->seatmass = p;
	return BD_OK;
}

int
rot_axis_find(const char *name)
{
	int a;

	for (a = 0; a < ROT_COUNT; a++)
		if (strcmp(name, rot_axis_name[a]) == 0)
			return a;
	return -1;
}

int
model_rot_find(const model *m, int seg, int axis)
{
	int r;

	for (r = 0; r < m->nrot; r++)
		if (m->rot[r].seg == seg && m->rot[r].axis == axis)
			return r;
	return -1;
}

int
model_factor_name_ok(const char *s)
{
	static const char *const taken[] = { "all", "diag", "offdiag",
	    "masses", "rotation", "free", "frozen", "start", "current" };
	size_t i, n = strlen(s);

	if (n == 0 || n >= MODEL_NAME_MAX || s[0] < 'a' || s[0] > 'z' ||
	    strncmp(s, "eta", 3) == 0 || strspn(s, "abcdefghijklmnopqrstuvwxyz"
	    "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != n)
		return 0;
	for (i = 0; i < sizeof taken / sizeof taken[0]; i++)
		if (strcmp(s, taken[i]) == 0)
			return 0;
	return 1;
}

int
model_add_factor(model *m, const char *name, double value, bd_error *err)
{
	int i, p;

	if (!model_factor_name_ok(name))
		return bd_fail(err, BD_ERR_INVAL, "factor '%s': a factor's name "
		    "starts with a small letter and has letters, digits and _ "
		    "(not a group's name, nor eta...)", name);
	for (i = 0; i < m->nfactor; i++)
		if (strcmp(m->factor_name[i], name) == 0)
			return bd_fail(err, BD_ERR_INVAL, "factor '%s' exists "
			    "already", name);
	if (!isfinite(value))
		return bd_fail(err, BD_ERR_RANGE, "factor '%s': the value "
		    "must be finite", name);
	if (m->nfactor >= MODEL_MAX_FACTOR ||
	    (p = add_param(m, PAR_FACTOR, m->nfactor, -1, -1, value)) < 0)
		return bd_fail(err, BD_ERR_RANGE, "factor '%s': too many "
		    "factors or parameters", name);
	snprintf(m->factor_name[m->nfactor++], MODEL_NAME_MAX, "%s", name);
	m->par[p].start = value;
	return p;
}

/* A new parameter of kind with value, bounds [lo, hi] and frozen flag;
 * the caller has checked there is room. */
static int
add_bounded(model *m, int kind, int owner, int row, double value, double lo,
    double hi, int frozen)
{
	int p = add_param(m, kind, owner, row, 0, value);

	m->par[p].lo = lo;
	m->par[p].hi = hi;
	m->par[p].frozen = frozen;
	return p;
}

int
model_set_sensor_height(model *m, double h, bd_error *err)
{
	if (!model_value_ok(PAR_SENSOR_H, h))
		return bd_fail(err, BD_ERR_RANGE, "sensor height: %s",
		    model_value_rule(PAR_SENSOR_H));
	if (m->sensor_h >= 0) {
		m->par[m->sensor_h].value = h;
		return BD_OK;
	}
	if (m->np >= MODEL_MAX_PARAM)
		return bd_fail(err, BD_ERR_RANGE, "more than %d parameters",
		    MODEL_MAX_PARAM);
	/* Frozen, as the masses: where the sensor sits is measured. */
	m->sensor_h = add_bounded(m, PAR_SENSOR_H, 0, 0, h, 0.0, HUGE_VAL, 1);
	return BD_OK;
}

int
model_add_rotation(model *m, int conn, int axis, bd_error *err)
{
	model_rot *r;
	int seg, st;
	double mass, h, in, kr, k;

	if (conn < 0 || conn >= m->nconn)
		return bd_fail(err, BD_ERR_RANGE, "no connection %d", conn + 1);
	if (axis < 0 || axis >= ROT_COUNT)
		return bd_fail(err, BD_ERR_RANGE, "no rotation axis %d", axis);
	seg = m->conn[conn].to;
	if (model_rot_find(m, seg, axis) >= 0)
		return bd_fail(err, BD_ERR_INVAL, "segment '%s' already has "
		    "a %s", m->seg[seg].name, rot_axis_name[axis]);
	if (strcmp(m->seg[seg].name, "sensor") == 0)
		return bd_fail(err, BD_ERR_INVAL, "a segment named 'sensor' "
		    "cannot rotate: h.sensor is the accelerometer's height");
	if (m->nrot >= MODEL_MAX_ROT)
		return bd_fail(err, BD_ERR_RANGE, "more than %d rotations",
		    MODEL_MAX_ROT);
	if (m->np + 5 > MODEL_MAX_PARAM)
		return bd_fail(err, BD_ERR_RANGE, "more than %d parameters",
		    MODEL_MAX_PARAM);
	if (m->sensor_h < 0 &&
	    (st = model_set_sensor_height(m, 0.0, err)) != BD_OK)
		return st;
	if (m->seg[seg].height < 0)
		m->seg[seg].height = add_bounded(m, PAR_HEIGHT, seg, 0,
		    MODEL_START_H, 0.0, HUGE_VAL, 1);
	/* A start that is statically stable and well damped. */
	mass = m->par[m->seg[seg].mass].value;
	h = m->par[m->seg[seg].height].value;
	in = mass * MODEL_START_H * MODEL_START_H;
	kr = 2.0 * mass * MODEL_G * h;
	k = kr - mass * MODEL_G * h;
	r = &m->rot[m->nrot];
	r->conn = conn;
	r->seg = seg;
	r->axis = axis;
	r->kr = add_bounded(m, PAR_KR, m->nrot, axis, kr, 0.0, MODEL_KR_MAX, 0);
	r->cr = add_bounded(m, PAR_CR, m->nrot, axis, 0.6 * sqrt(k * (in +
	    mass * h * h)), 0.0, MODEL_CR_MAX, 0);
	r->inertia = add_bounded(m, PAR_INERTIA, m->nrot, axis, in, 0.0,
	    HUGE_VAL, 1);
	return m->nrot++;
}

void
model_paper15(model *m)
{
	/* eq. 24 masses; connections as DESIGN.md section 1 */
	static const char *const names[5] = {
		"thigh", "pelvis", "spine", "abdomen", "head"
	};
	static const double mass[5] = { 13.416, 8.66, 19.971, 8.28, 5.237 };
	static const int from[6] = { MODEL_SEAT, 0, 1, 2, MODEL_BACKREST, 2 };
	static const int to[6] = { 0, 1, 2, 3, 2, 4 };
	int i;

	model_init(m, "paper15");
	for (i = 0; i < 5; i++)
		model_add_segment(m, names[i], mass[i], NULL);
	for (i = 0; i < 6; i++)
		model_add_connection(m, from[i], to[i], NULL);
	m->head = 4;
	m->nforce = 1;
	m->force[0] = 0;
	/* A neutral start for fitting: diagonal, isotropic, passive. */
	for (i = 0; i < 6; i++) {
		int a;

		for (a = 0; a < 3; a++) {
			m->par[m->conn[i].k + 4 * a].value = MODEL_START_K;
			m->par[m->conn[i].c + 4 * a].value = MODEL_START_C;
		}
	}
	model_keep_start(m);
}

int
model_find_node(const model *m, const char *name)
{
	int i;
	char *end;
	long n;

	if (strcmp(name, "seat") == 0)
		return MODEL_SEAT;
	if (strcmp(name, "backrest") == 0)
		return MODEL_BACKREST;
	for (i = 0; i < m->nseg; i++)
		if (strcmp(m->seg[i].name, name) == 0)
			return i;
	n = strtol(name, &end, 10);
	if (end != name && *end == '\0' && n >= 1 && n <= m->nseg)
		return (int)n - 1;
	return -100;
}

const char *
model_node_name(const model *m, int node)
{
	if (node == MODEL_SEAT)
		return "seat";
	if (node == MODEL_BACKREST)
		return "backrest";
	if (node >= 0 && node < m->nseg)
		return m->seg[node].name;
	return "?";
}

char *
model_param_name(const model *m, int i, char *buf, size_t size)
{
	const model_param *p;

	if (i < 0 || i >= m->np) {
		snprintf(buf, size, "?");
		return buf;
	}
	p = &m->par[i];
	switch (p->kind) {
	case PAR_K:
	case PAR_C:
		snprintf(buf, size, "%c%d[%c,%c]", p->kind == PAR_K ? 'K' : 'C',
		    p->owner + 1, axis_letter[p->row], axis_letter[p->col]);
		break;
	case PAR_ETA:
		snprintf(buf, size, "eta%d", p->owner + 1);
		break;
	case PAR_MASS:
		snprintf(buf, size, "m.%s", m->seg[p->owner].name);
		break;
	case PAR_SENSOR_F:
		snprintf(buf, size, "sensor.%s.f", channel_name(p->owner));
		break;
	case PAR_SENSOR_ZETA:
		snprintf(buf, size, "sensor.%s.zeta", channel_name(p->owner));
		break;
	case PAR_SEAT_MASS:
		snprintf(buf, size, "m.seat");
		break;
	case PAR_KR:
	case PAR_CR:
		snprintf(buf, size, "%s%d[%s]", p->kind == PAR_KR ? "Kr" : "Cr",
		    m->rot[p->owner].conn + 1, rot_axis_name[p->row]);
		break;
	case PAR_INERTIA:
		snprintf(buf, size, "I.%s[%s]", m->seg[m->rot[p->owner].seg].name,
		    rot_axis_name[p->row]);
		break;
	case PAR_HEIGHT:
		snprintf(buf, size, "h.%s", m->seg[p->owner].name);
		break;
	case PAR_SENSOR_H:
		snprintf(buf, size, "h.sensor");
		break;
	case PAR_FACTOR:
		snprintf(buf, size, "%s", m->factor_name[p->owner]);
		break;
	default:
		snprintf(buf, size, "?");
	}
	return buf;
}

int
model_param_find(const model *m, const char *name)
{
	char buf[64];
	int i;

	for (i = 0; i < m->np; i++)
		if (strcmp(model_param_name(m, i, buf, sizeof buf), name) == 0)
			return i;
	return -1;
}

void
model_get_values(const model *m, double *p)
{
	int i;

	for (i = 0; i < m->np; i++)
		p[i] = m->par[i].value;
}

void
model_set_values(model *m, const double *p)
{
	int i;

	for (i = 0; i < m->np; i++)
		m->par[i].value = p[i];
}

double
model_total_mass(const model *m, const double *p)
{
	double sum = 0.0;
	int i;

	for (i = 0; i < m->nseg; i++)
		sum += p ? p[m->seg[i].mass] : m->par[m->seg[i].mass].value;
	if (m->seatmass >= 0)
		sum += p ? p[m->seatmass] : m->par[m->seatmass].value;
	return sum;
}

int
model_value_ok(int kind, double value)
{
	if (!isfinite(value))
		return 0;
	switch (kind) {
	case PAR_MASS:
	case PAR_SENSOR_F:
	case PAR_SENSOR_ZETA:
	case PAR_INERTIA:
		return value >= DBL_MIN;	/* positive, not subnormal */
	case PAR_ETA:
	case PAR_SEAT_MASS:
	case PAR_HEIGHT:
	case PAR_SENSOR_H:
		return value >= 0.0;
	}
	return 1;
}

const char *
model_value_rule(int kind)
{
	switch (kind) {
	case PAR_MASS:
		return "a mass must be positive and finite";
	case PAR_SENSOR_F:
		return "a sensor frequency must be positive and finite";
	case PAR_SENSOR_ZETA:
		return "a damping ratio must be positive and finite";
	case PAR_ETA:
		return "a loss factor must be finite and not negative";
	case PAR_SEAT_MASS:
		return "a seat mass must be finite and not negative";
	case PAR_INERTIA:
		return "a moment of inertia must be positive and finite";
	case PAR_HEIGHT:
	case PAR_SENSOR_H:
		return "a height must be finite and not negative";
	}
	return "a value must be finite";
}

int
model_is_diagonal(const model *m)
{
	int i;

	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		if ((p->kind == PAR_K || p->kind == PAR_C) && p->row != p->col &&
		    (!p->frozen || p->value != 0.0))
			return 0;
	}
	return 1;
}

int
model_layout_key(const model *m, int *key)
{
	int n = 0, i, ch;

	key[n++] = m->np;
	key[n++] = m->nseg;
	key[n++] = m->nconn;
	key[n++] = m->seatmass;
	for (i = 0; i < m->nconn; i++) {
		key[n++] = m->conn[i].k;
		key[n++] = m->conn[i].c;
		key[n++] = m->conn[i].eta;
	}
	for (i = 0; i < m->nseg; i++)
		key[n++] = m->seg[i].mass;
	for (ch = 0; ch < CH_COUNT; ch++) {
		key[n++] = m->sensor[ch].f;
		key[n++] = m->sensor[ch].zeta;
	}
	if (m->nrot == 0)
		return n;
	key[n++] = m->nrot;
	key[n++] = m->sensor_h;
	key[n++] = m->tilt;
	for (i = 0; i < m->nrot; i++) {
		key[n++] = m->rot[i].conn;
		key[n++] = m->rot[i].axis;
		key[n++] = m->rot[i].kr;
		key[n++] = m->rot[i].cr;
		key[n++] = m->rot[i].inertia;
	}
	for (i = 0; i < m->nseg; i++)
		key[n++] = m->seg[i].height;
	return n;
}

void
model_keep_start(model *m)
{
	int i;

	for (i = 0; i < m->np; i++)
		m->par[i].start = m->par[i].value;
}
