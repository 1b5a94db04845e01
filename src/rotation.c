/* rotation.c - the terms of a model's system with rotations
 * (rotation.h). */
#include "rotation.h"

int
rot_ncoord(const model *m)
{
	return 3 * m->nseg + m->nrot;
}

int
rot_max_terms(const model *m)
{
	return 36 * m->nconn + 3 * m->nseg + 7 * m->nrot;
}

/* Appends a term. */
static int
put(rot_term *t, int n, int row, int col, double mm, double c, double k,
    double ke)
{
	t[n].row = row;
	t[n].col = col;
	t[n].m = mm;
	t[n].c = c;
	t[n].k = k;
	t[n].ke = ke;
	return n + 1;
}

/* The angle coordinate of the rotation rotation r acts relative to, or
 * -1 (relative to the vertical). */
static int
parent_coord(const model *m, int r)
{
	int from = m->conn[m->rot[r].conn].from, p;

	if (from < 0)
		return -1;
	p = model_rot_find(m, from, m->rot[r].axis);
	return p < 0 ? -1 : 3 * m->nseg + p;
}

/* The terms of a rotational joint of stiffness k and damping c between
 * angle coordinates a and b (b < 0: the vertical): +[a][a], -[a][b],
 * +[b][b], -[b][a]. */
static int
joint(rot_term *t, int n, int a, int b, double c, double k)
{
	n = put(t, n, a, a, 0.0, c, k, 0.0);
	if (b < 0)
		return n;
	n = put(t, n, a, b, 0.0, -c, -k, 0.0);
	n = put(t, n, b, b, 0.0, c, k, 0.0);
	return put(t, n, b, a, 0.0, -c, -k, 0.0);
}

/* The terms of connection entry (r, c) of connection i scaled by c, k,
 * ke. */
static int
conn_entry(const model *m, int i, int r, int c, rot_term *t, int n,
    double dc, double dk, double dke)
{
	const model_conn *cn = &m->conn[i];
	int b = cn->to, u = cn->from, nc = rot_ncoord(m);

	n = put(t, n, 3 * b + r, 3 * b + c, 0.0, dc, dk, dke);
	if (u < 0)
		return put(t, n, 3 * b + r, nc + c, 0.0, -dc, -dk, -dke);
	n = put(t, n, 3 * b + r, 3 * u + c, 0.0, -dc, -dk, -dke);
	n = put(t, n, 3 * u + r, 3 * u + c, 0.0, dc, dk, dke);
	return put(t, n, 3 * u + r, 3 * b + c, 0.0, -dc, -dk, -dke);
}

/* The terms of rotation r that its segment's mass m and height h make:
 * m h s^2 at [x][t] and [t][x], m h^2 s^2 - g m h at [t][t], given as
 * dmh = m h, dmh2 = m h^2 and dgh = m h, or as their derivatives. */
static int
rot_mass(const model *m, int r, double dmh, double dmh2, double dgh,
    rot_term *t, int n)
{
	const model_rot *ro = &m->rot[r];
	int tq = 3 * m->nseg + r, xq = 3 * ro->seg + ROT_TRANS_AXIS(ro->axis);

	n = put(t, n, xq, tq, dmh, 0.0, 0.0, 0.0);
	n = put(t, n, tq, xq, dmh, 0.0, 0.0, 0.0);
	return put(t, n, tq, tq, dmh2, 0.0, -MODEL_G * dgh, 0.0);
}

int
rot_system_terms(const model *m, const double *v, rot_term *t)
{
	int n = 0, i, e, j, a, r;

	for (i = 0; i < m->nconn; i++) {
		const model_conn *cn = &m->conn[i];
		double eta = cn->eta >= 0 ? v[cn->eta] : 0.0;

		for (e = 0; e < 9; e++)
			if (v[cn->k + e] != 0.0 || v[cn->c + e] != 0.0)
				n = conn_entry(m, i, e / 3, e % 3, t, n,
				    v[cn->c + e], v[cn->k + e],
				    eta * v[cn->k + e]);
	}
	for (j = 0; j < m->nseg; j++)
		for (a = 0; a < 3; a++)
			n = put(t, n, 3 * j + a, 3 * j + a, v[m->seg[j].mass],
			    0.0, 0.0, 0.0);
	for (r = 0; r < m->nrot; r++) {
		const model_rot *ro = &m->rot[r];
		double ms = v[m->seg[ro->seg].mass];
		double h = v[m->seg[ro->seg].height];
		int tq = 3 * m->nseg + r;

		n = rot_mass(m, r, ms * h, ms * h * h, ms * h, t, n);
		n = put(t, n, tq, tq, v[ro->inertia], 0.0, 0.0, 0.0);
		n = joint(t, n, tq, parent_coord(m, r), v[ro->cr], v[ro->kr]);
	}
	return n;
}

int
rot_param_terms(const model *m, const double *v, int j, rot_term *t)
{
	const model_param *p = &m->par[j];
	int n = 0, a, r, e;
	double eta, ms, h;

	switch (p->kind) {
	case PAR_K:
	case PAR_C:
		eta = m->conn[p->owner].eta >= 0 ? v[m->conn[p->owner].eta] :
		    0.0;
		return p->kind == PAR_K ? conn_entry(m, p->owner, p->row, p->col,
		    t, 0, 0.0, 1.0, eta) : conn_entry(m, p->owner, p->row,
		    p->col, t, 0, 1.0, 0.0, 0.0);
	case PAR_ETA:
		for (e = 0; e < 9; e++)
			if (v[m->conn[p->owner].k + e] != 0.0)
				n = conn_entry(m, p->owner, e / 3, e % 3, t, n,
				    0.0, 0.0, v[m->conn[p->owner].k + e]);
		return n;
	case PAR_MASS:
		for (a = 0; a < 3; a++)
			n = put(t, n, 3 * p->owner + a, 3 * p->owner + a, 1.0,
			    0.0, 0.0, 0.0);
		for (r = 0; r < m->nrot; r++)
			if (m->rot[r].seg == p->owner) {
				h = v[m->seg[p->owner].height];
				n = rot_mass(m, r, h, h * h, h, t, n);
			}
		return n;
	case PAR_HEIGHT:
		for (r = 0; r < m->nrot; r++)
			if (m->rot[r].seg == p->owner) {
				ms = v[m->seg[p->owner].mass];
				h = v[j];
				n = rot_mass(m, r, ms, 2.0 * ms * h, ms, t, n);
			}
		return n;
	case PAR_INERTIA:
		r = p->owner;
		return put(t, 0, 3 * m->nseg + r, 3 * m->nseg + r, 1.0, 0.0,
		    0.0, 0.0);
	case PAR_KR:
	case PAR_CR:
		r = p->owner;
		return joint(t, 0, 3 * m->nseg + r, parent_coord(m, r),
		    p->kind == PAR_CR, p->kind == PAR_KR);
	}
	return 0;
}

int
rot_head_coord(const model *m, int a)
{
	int r;

	if (a == AX_Z || m->head < 0)
		return -1;
	r = model_rot_find(m, m->head, a == AX_X ? ROT_PITCH : ROT_ROLL);
	return r < 0 ? -1 : 3 * m->nseg + r;
}

double
rot_sensor_gain(const model *m, const double *v, double w)
{
	double h = m->sensor_h >= 0 ? v[m->sensor_h] : 0.0;

	return m->tilt ? h - MODEL_G / (w * w) : h;
}
