/* rotation.h - the equations of a model with rotations (DESIGN.md
 * section 8), as sparse terms that the response engine, its long-double
 * check and the poles all assemble.
 *
 * Coordinates.  q[3 j + a] is segment j's point along axis a (its joint
 * point when it rotates), q[3 nseg + r] the angle of rotation r
 * (model.h, model_rot); n = 3 nseg + nrot.  The base, which moves as a
 * whole, is three more columns n + a of the system: A(s) q~ = 0 with q~
 * = (q, P0), so the right-hand side of excitation along a is minus
 * column n + a.
 *
 * A term adds m s^2 + c s + k + i ke to A[row][col].  The system of a
 * model is the sum of its terms:
 *   connections as eqs. 4-8 (K + i eta K + s C in four blocks, the base
 *     block in a base column);
 *   each segment's mass m s^2 on its three coordinates;
 *   each rotation r of a segment of mass m, centre of mass h above its
 *     joint, moment of inertia I, axis a = ROT_TRANS_AXIS:
 *     A[3 j + a][t] = A[t][3 j + a] = m h s^2 (t = 3 nseg + r),
 *     A[t][t] = (I + m h^2) s^2 + Cr s + Kr - m g h,
 *     and, when the segment the rotation's connection starts at rotates
 *     about the same axis (angle u), -(Kr + Cr s) at [t][u] and [u][t]
 *     and Kr + Cr s at [u][u]: the joint acts on the relative angle.
 * These are the Lagrange equations of small motions about the upright
 * position: the gravity term is the second-order part of m g h cos
 * theta. */
#ifndef BIODYN_ROTATION_H
#define BIODYN_ROTATION_H

#include "model.h"

typedef struct rot_term {
	int row, col;		/* col >= n: base column col - n */
	double m, c, k, ke;	/* the coefficients of s^2, s, 1 and i */
} rot_term;

/* The number of coordinates, 3 nseg + nrot. */
int rot_ncoord(const model *m);
#define ROT_MAX_COORD (3 * MODEL_MAX_SEG + MODEL_MAX_ROT)

/* Room that rot_system_terms needs for m. */
int rot_max_terms(const model *m);

/* The terms of m's system with values v into t (rot_max_terms of room);
 * returns their number.  Terms may repeat a place: they add up. */
int rot_system_terms(const model *m, const double *v, rot_term *t);

/* The terms of d A / d v[j] into t (ROT_MAX_PTERMS of room); returns
 * their number, 0 for a parameter A does not read (sensors, the seat
 * mass, h.sensor). */
#define ROT_MAX_PTERMS 36
int rot_param_terms(const model *m, const double *v, int j, rot_term *t);

/* The coordinate of the head's angle that STHT along axis a reads (its
 * pitch for x, its roll for y), or -1. */
int rot_head_coord(const model *m, int a);

/* What the head sensor's reading along axis a gains per radian of that
 * angle, over the seat's acceleration s^2 at w rad/s: h.sensor, less g
 * / w^2 with the tilt counted.  STHT_a = q[3 head + a] + this times
 * q[rot_head_coord(m, a)]. */
double rot_sensor_gain(const model *m, const double *v, double w);

#endif
