/* extend.c - model extensions (see extend.h).
 *
 * Each extension edits a copy of the model and copies it back only when
 * every step succeeded, so that an error leaves the caller's model as it
 * was, byte for byte. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "extend.h"
#include "params.h"

static const struct {
	const char *name;
	const char *what;
} kinds[EXT_COUNT] = {
	{ "missing-segment",
	  "a body part the model lacks, as a mass on an isotropic spring" },
	{ "mass-mismatch",
	  "segment masses that differ from the measured body" },
	{ "sensor-resonance",
	  "a resonance of the sensor or its fixture on one channel" },
	{ "hysteretic-damping",
	  "damping proportional to stiffness, K (1 + i eta)" },
	{ "seat-cushion",
	  "a compliant cushion between the seat pan and the body" },
	{ "axis-coupling",
	  "coupling between axes through off-diagonal K and C entries" },
	{ "rotation",
	  "pitch or roll of a segment about its joint, an inverted pendulum" },
};

const char *
extend_kind_name(int kind)
{
	return kind >= 0 && kind < EXT_COUNT ? kinds[kind].name : "?";
}

int
extend_kind_find(const char *name)
{
	int k;

	for (k = 0; k < EXT_COUNT; k++)
		if (strcmp(name, kinds[k].name) == 0)
			return k;
	return -1;
}

const char *
extend_describe(int kind)
{
	return kind >= 0 && kind < EXT_COUNT ? kinds[kind].what : "?";
}

double
extend_segment_hz(double k, double mass)
{
	if (!(k >= 0.0) || !(mass > 0.0))
		return NAN;
	return sqrt(k / mass) / (2.0 * M_PI);
}

double
extend_segment_k(double f_hz, double mass)
{
	if (!(f_hz > 0.0) || !(mass > 0.0))
		return NAN;
	return mass * (2.0 * M_PI * f_hz) * (2.0 * M_PI * f_hz);
}

double
extend_segment_c(double zeta, double k, double mass)
{
	if (!(zeta > 0.0) || !(k > 0.0) || !(mass > 0.0))
		return NAN;
	return 2.0 * zeta * sqrt(k * mass);
}

/* The model being edited and the result being built. */
typedef struct draft {
	model m;
	extend_result r;
} draft;

/* Copies m into a new draft; NULL when out of memory. */
static draft *
draft_begin(const model *m, int kind, bd_error *err)
{
	draft *d = malloc(sizeof *d);

	if (!d) {
		bd_fail(err, BD_ERR_NOMEM, "out of memory");
		return NULL;
	}
	memcpy(&d->m, m, sizeof *m);
	d->r.kind = kind;
	d->r.npar = 0;
	d->r.segment = d->r.conn = -1;
	return d;
}

static int
cmp_int(const void *a, const void *b)
{
	int x = *(const int *)a, y = *(const int *)b;

	return (x > y) - (x < y);
}

/* On status BD_OK, checks every value of the draft (params_check), sorts
 * and deduplicates the parameter list, copies the draft to m and res;
 * always frees the draft.  Returns status, or the check's error. */
static int
draft_end(draft *d, int status, model *m, extend_result *res,
    bd_error *err)
{
	int i, n = 0;

	/* What an extension makes must be a model the rest of biodyn can
	 * hold and save (extend mass-mismatch 1e308 made every mass inf). */
	if (status == BD_OK)
		status = params_check_model(&d->m, err);
	if (status == BD_OK) {
		qsort(d->r.par, d->r.npar, sizeof *d->r.par, cmp_int);
		for (i = 0; i < d->r.npar; i++)
			if (n == 0 || d->r.par[i] != d->r.par[n - 1])
				d->r.par[n++] = d->r.par[i];
		d->r.npar = n;
		d->r.total_mass = model_total_mass(&d->m, NULL);
		memcpy(m, &d->m, sizeof *m);
		if (res)
			memcpy(res, &d->r, sizeof *res);
	}
	free(d);
	return status;
}

static void
note(draft *d, int p)
{
	if (d->r.npar < MODEL_MAX_PARAM)
		d->r.par[d->r.npar++] = p;
}

/* Adds a connection from -> to with K = k I, C = c I: diagonals free and
 * non-negative, off-diagonals frozen at 0.  Returns its index or a
 * negative status. */
static int
add_isotropic(draft *d, int from, int to, double k, double c, bd_error *err)
{
	model_conn *cn;
	int i, r, col, mat;

	i = model_add_connection(&d->m, from, to, err);
	if (i < 0)
		return i;
	cn = &d->m.conn[i];
	for (mat = 0; mat < 2; mat++)
		for (r = 0; r < 3; r++)
			for (col = 0; col < 3; col++) {
				int p = (mat ? cn->c : cn->k) + 3 * r + col;
				model_param *q = &d->m.par[p];
				if (r == col) {
					q->value = mat ? c : k;
					q->lo = 0.0;
					q->frozen = 0;
					note(d, p);
				} else {
					q->value = 0.0;
					q->frozen = 1;
				}
			}
	d->r.conn = i;
	return i;
}

static int
check_spring(double k, double c, bd_error *err)
{
	if (!(k >= 0.0) || !(c >= 0.0) || !isfinite(k) || !isfinite(c))
		return bd_fail(err, BD_ERR_RANGE,
		    "stiffness and damping must be finite and non-negative");
	return BD_OK;
}

int
extend_segment(model *m, int attach, double mass, double k, double c,
    const char *name, extend_result *res, bd_error *err)
{
	char auto_name[MODEL_NAME_MAX];
	draft *d;
	int s, st, i;

	if (!(attach == MODEL_SEAT || attach == MODEL_BACKREST ||
	    (attach >= 0 && attach < m->nseg)))
		return bd_fail(err, BD_ERR_RANGE,
		    "no node %d to attach a segment to", attach);
	if ((st = check_spring(k, c, err)) != BD_OK)
		return st;
	if (attach == MODEL_SEAT && m->nforce >= MODEL_MAX_CONN)
		return bd_fail(err, BD_ERR_RANGE, "more than %d force paths",
		    MODEL_MAX_CONN);
	if (!name) {
		for (i = m->nseg + 1; ; i++) {
			snprintf(auto_name, sizeof auto_name, "extra%d", i);
			if (model_find_node(m, auto_name) == -100)
				break;
		}
		name = auto_name;
	}
	if (!(d = draft_begin(m, EXT_MISSING_SEGMENT, err)))
		return BD_ERR_NOMEM;
	s = model_add_segment(&d->m, name, mass, err);
	if (s < 0)
		return draft_end(d, s, m, res, err);
	d->r.segment = s;
	i = d->m.seg[s].mass;
	d->m.par[i].lo = EXTEND_MASS_LO * mass;
	d->m.par[i].hi = EXTEND_MASS_HI * mass;
	d->m.par[i].frozen = 0;
	note(d, i);
	st = add_isotropic(d, attach, s, k, c, err);
	if (st < 0)
		return draft_end(d, st, m, res, err);
	if (attach == MODEL_SEAT)
		d->m.force[d->m.nforce++] = st;
	return draft_end(d, BD_OK, m, res, err);
}

int
extend_mass_scale(model *m, double factor, extend_result *res,
    bd_error *err)
{
	draft *d;
	int i;

	if (!(factor > 0.0) || !isfinite(factor))
		return bd_fail(err, BD_ERR_RANGE,
		    "mass factor must be positive");
	if (!(d = draft_begin(m, EXT_MASS_MISMATCH, err)))
		return BD_ERR_NOMEM;
	for (i = 0; i < d->m.nseg; i++) {
		model_param *q = &d->m.par[d->m.seg[i].mass];
		q->value *= factor;
		if (isfinite(q->lo))
			q->lo *= factor;
		if (isfinite(q->hi))
			q->hi *= factor;
	}
	return draft_end(d, BD_OK, m, res, err);
}

int
extend_mass_similar(model *m, double factor, extend_result *res,
    bd_error *err)
{
	int rc = extend_mass_scale(m, factor, res, err), i;

	for (i = 0; rc == BD_OK && i < m->np; i++) {
		model_param *p = &m->par[i];

		if ((p->kind == PAR_K || p->kind == PAR_C) && !p->frozen)
			p->value = fmin(fmax(p->value * factor, p->lo), p->hi);
	}
	return rc;
}

int
extend_free_masses(model *m, extend_result *res, bd_error *err)
{
	draft *d;
	int i;

	if (m->nseg == 0)
		return bd_fail(err, BD_ERR_INVAL, "the model has no segments");
	if (!(d = draft_begin(m, EXT_MASS_MISMATCH, err)))
		return BD_ERR_NOMEM;
	for (i = 0; i < d->m.nseg; i++) {
		int p = d->m.seg[i].mass;
		model_param *q = &d->m.par[p];
		q->frozen = 0;
		q->lo = EXTEND_MASS_LO * q->value;
		q->hi = EXTEND_MASS_HI * q->value;
		note(d, p);
	}
	return draft_end(d, BD_OK, m, res, err);
}

int
extend_sensor(model *m, int ch, double f_hz, double zeta,
    extend_result *res, bd_error *err)
{
	draft *d;
	int st;
	model_param *pf, *pz;

	if (!(f_hz >= EXTEND_SENSOR_F_LO && f_hz <= EXTEND_SENSOR_F_HI))
		return bd_fail(err, BD_ERR_RANGE, "sensor frequency must lie "
		    "in [%g, %g] Hz", EXTEND_SENSOR_F_LO, EXTEND_SENSOR_F_HI);
	if (!(zeta >= EXTEND_SENSOR_ZETA_LO && zeta <= EXTEND_SENSOR_ZETA_HI))
		return bd_fail(err, BD_ERR_RANGE, "sensor damping ratio must "
		    "lie in [%g, %g]", EXTEND_SENSOR_ZETA_LO,
		    EXTEND_SENSOR_ZETA_HI);
	if (!(d = draft_begin(m, EXT_SENSOR_RESONANCE, err)))
		return BD_ERR_NOMEM;
	st = model_add_sensor(&d->m, ch, f_hz, zeta, err);
	if (st != BD_OK)
		return draft_end(d, st, m, res, err);
	pf = &d->m.par[d->m.sensor[ch].f];
	pz = &d->m.par[d->m.sensor[ch].zeta];
	pf->lo = EXTEND_SENSOR_F_LO;
	pf->hi = EXTEND_SENSOR_F_HI;
	pz->lo = EXTEND_SENSOR_ZETA_LO;
	pz->hi = EXTEND_SENSOR_ZETA_HI;
	note(d, d->m.sensor[ch].f);
	note(d, d->m.sensor[ch].zeta);
	return draft_end(d, BD_OK, m, res, err);
}

/* Checks a list of connection indices (NULL: all of them) and returns how
 * many it has, or a negative status. */
static int
check_conns(const model *m, const int *conns, int nconn, bd_error *err)
{
	int i;

	if (!conns)
		return m->nconn;
	if (nconn < 1)
		return bd_fail(err, BD_ERR_INVAL, "no connection given");
	for (i = 0; i < nconn; i++)
		if (conns[i] < 0 || conns[i] >= m->nconn)
			return bd_fail(err, BD_ERR_RANGE, "no connection %d",
			    conns[i] + 1);
	return nconn;
}

int
extend_hysteretic(model *m, const int *conns, int nconn, double eta0,
    extend_result *res, bd_error *err)
{
	draft *d;
	int n, i, st;

	if ((n = check_conns(m, conns, nconn, err)) < 0)
		return n;
	if (!(eta0 >= 0.0 && eta0 <= EXTEND_ETA_HI))
		return bd_fail(err, BD_ERR_RANGE,
		    "loss factor must lie in [0, %g]", EXTEND_ETA_HI);
	if (!(d = draft_begin(m, EXT_HYSTERETIC_DAMPING, err)))
		return BD_ERR_NOMEM;
	for (i = 0; i < n; i++) {
		int c = conns ? conns[i] : i, p;
		st = model_add_loss_factor(&d->m, c, err);
		if (st != BD_OK)
			return draft_end(d, st, m, res, err);
		p = d->m.conn[c].eta;
		d->m.par[p].value = eta0;
		d->m.par[p].lo = 0.0;
		d->m.par[p].hi = EXTEND_ETA_HI;
		d->m.par[p].frozen = 0;
		note(d, p);
	}
	return draft_end(d, BD_OK, m, res, err);
}

int
extend_cushion(model *m, double k, double c, extend_result *res,
    bd_error *err)
{
	draft *d;
	int i, s, nc, st, nf = 0, placed = 0;

	if ((st = check_spring(k, c, err)) != BD_OK)
		return st;
	for (i = 0; i < m->nforce; i++)
		if (m->conn[m->force[i]].from == MODEL_SEAT)
			break;
	if (i == m->nforce)
		return bd_fail(err, BD_ERR_INVAL,
		    "no seat-pan force connection to put a cushion under");
	if (!(d = draft_begin(m, EXT_SEAT_CUSHION, err)))
		return BD_ERR_NOMEM;
	s = model_add_segment(&d->m, "cushion", EXTEND_CUSHION_MASS, err);
	if (s < 0)
		return draft_end(d, s, m, res, err);
	d->r.segment = s;
	d->m.par[d->m.seg[s].mass].frozen = 1;
	nc = add_isotropic(d, MODEL_SEAT, s, k, c, err);
	if (nc < 0)
		return draft_end(d, nc, m, res, err);
	/* the seat-pan force paths now start at the cushion; the new
	 * connection carries the seat force in their place */
	for (i = 0; i < d->m.nforce; i++) {
		int f = d->m.force[i];
		if (d->m.conn[f].from != MODEL_SEAT) {
			d->m.force[nf++] = f;
			continue;
		}
		d->m.conn[f].from = s;
		if (!placed)
			d->m.force[nf++] = nc;
		placed = 1;
	}
	d->m.nforce = nf;
	return draft_end(d, BD_OK, m, res, err);
}

int
extend_coupling(model *m, const int *conns, int nconn, extend_result *res,
    bd_error *err)
{
	draft *d;
	int n, i, mat, e;

	if ((n = check_conns(m, conns, nconn, err)) < 0)
		return n;
	if (n == 0)
		return bd_fail(err, BD_ERR_INVAL, "the model has no connections");
	if (!(d = draft_begin(m, EXT_AXIS_COUPLING, err)))
		return BD_ERR_NOMEM;
	for (i = 0; i < n; i++) {
		const model_conn *cn = &d->m.conn[conns ? conns[i] : i];
		for (mat = 0; mat < 2; mat++)
			for (e = 0; e < 9; e++) {
				int p = (mat ? cn->c : cn->k) + e;
				if (e % 4 == 0 || model_param_absent(&d->m, p))
					continue;	/* diagonal, or absent */
				d->m.par[p].frozen = 0;
				note(d, p);
			}
	}
	return draft_end(d, BD_OK, m, res, err);
}

int
extend_coupling_pair(model *m, int conn, int a, int b, double frac,
    extend_result *res, bd_error *err)
{
	const model_conn *cn;
	draft *d;
	int mat, rc;

	if ((rc = check_conns(m, &conn, 1, err)) < 0)
		return rc;
	if (a < 0 || b >= AX_COUNT || a >= b)
		return bd_fail(err, BD_ERR_INVAL, "axis pair %d,%d: give two "
		    "axes, the lower first", a, b);
	if (!(frac > -1.0 && frac < 1.0))
		return bd_fail(err, BD_ERR_INVAL, "coupling fraction %g "
		    "outside (-1, 1)", frac);
	cn = &m->conn[conn];
	if (model_param_absent(m, cn->k + a * 3 + b))
		return bd_fail(err, BD_ERR_INVAL, "connection %d does not "
		    "act along both axes", conn + 1);
	if (!(d = draft_begin(m, EXT_AXIS_COUPLING, err)))
		return BD_ERR_NOMEM;
	for (mat = 0; mat < 2; mat++) {
		int p0 = mat ? cn->c : cn->k;
		model_param *pab = &d->m.par[p0 + a * 3 + b];
		model_param *pba = &d->m.par[p0 + b * 3 + a];
		double g = sqrt(fabs(d->m.par[p0 + a * 4].value *
		    d->m.par[p0 + b * 4].value));

		pab->value = pba->value = frac * g;
		pab->frozen = pba->frozen = 0;
		note(d, p0 + a * 3 + b);
		note(d, p0 + b * 3 + a);
	}
	return draft_end(d, BD_OK, m, res, err);
}

/* The parts of rotation r's pendulum: m g h and I + m h^2. */
static void
pendulum(const model *m, int r, double *gravity, double *inertia)
{
	const model_rot *rt = &m->rot[r];
	double mass = m->par[m->seg[rt->seg].mass].value;
	double h = m->par[m->seg[rt->seg].height].value;

	*gravity = mass * MODEL_G * h;
	*inertia = m->par[rt->inertia].value + mass * h * h;
}

double
extend_rotation_hz(const model *m, int r)
{
	double g, in, k;

	if (r < 0 || r >= m->nrot)
		return NAN;
	pendulum(m, r, &g, &in);
	k = m->par[m->rot[r].kr].value - g;
	if (!(k > 0.0) || !(in > 0.0))
		return NAN;
	return sqrt(k / in) / (2.0 * M_PI);
}

int
extend_rotation(model *m, int conn, int axis, double f_hz, double h,
    double h_sensor, int tilt, extend_result *res, bd_error *err)
{
	double g, in, w = 2.0 * M_PI * f_hz, kr, lo;
	model_param *ph, *pk;
	draft *d;
	int r, seg;

	if (conn < 0 || conn >= m->nconn)
		return bd_fail(err, BD_ERR_RANGE, "no connection %d", conn + 1);
	if (!(f_hz > 0.0) || !isfinite(f_hz))
		return bd_fail(err, BD_ERR_RANGE, "rotation frequency must be "
		    "positive and finite");
	if (!(h >= 0.0 && h <= EXTEND_ROT_H_HI) ||
	    !(h_sensor >= 0.0 && h_sensor <= EXTEND_ROT_H_HI))
		return bd_fail(err, BD_ERR_RANGE, "heights must lie in "
		    "[0, %g] m", EXTEND_ROT_H_HI);
	if (!(d = draft_begin(m, EXT_ROTATION, err)))
		return BD_ERR_NOMEM;
	r = model_add_rotation(&d->m, conn, axis, err);
	if (r < 0)
		return draft_end(d, r, m, res, err);
	seg = d->m.rot[r].seg;
	ph = &d->m.par[d->m.seg[seg].height];
	ph->value = h;
	ph->lo = 0.0;
	ph->hi = EXTEND_ROT_H_HI;
	ph->frozen = 0;
	note(d, d->m.seg[seg].height);
	pendulum(&d->m, r, &g, &in);
	lo = d->m.par[d->m.seg[seg].mass].value * MODEL_G * EXTEND_ROT_H_HI;
	kr = fmax(g + in * w * w, lo);
	pk = &d->m.par[d->m.rot[r].kr];
	pk->value = kr;
	pk->lo = lo;
	note(d, d->m.rot[r].kr);
	d->m.par[d->m.rot[r].cr].value = 2.0 * EXTEND_ROT_ZETA *
	    sqrt((kr - g) * in);
	note(d, d->m.rot[r].cr);
	if (seg == d->m.head) {
		model_param *ps = &d->m.par[d->m.sensor_h];

		ps->value = h_sensor;
		ps->lo = 0.0;
		ps->hi = EXTEND_ROT_H_HI;
		ps->frozen = 0;
		note(d, d->m.sensor_h);
		d->m.tilt = tilt != 0;
	}
	return draft_end(d, BD_OK, m, res, err);
}
