/* extend.h - model extensions as operations on the model data.
 *
 * Each extension stands for one likely cause of a misfit (a missing body
 * segment, wrong masses, a sensor's own resonance, hysteretic damping, a
 * compliant seat cushion, coupling between axes, pitch or roll of a
 * segment).  It edits the model and
 * says, in an extend_result, which parameters it added or thawed, so that
 * a refit can free just those, try several starts, and compare the fits.
 *
 * Every function returns BD_OK, or a status with a message in err and the
 * model left exactly as it was. */
#ifndef BIODYN_EXTEND_H
#define BIODYN_EXTEND_H

#include "model.h"

enum extend_kind {
	EXT_MISSING_SEGMENT,	/* "missing-segment" */
	EXT_MASS_MISMATCH,	/* "mass-mismatch" */
	EXT_SENSOR_RESONANCE,	/* "sensor-resonance" */
	EXT_HYSTERETIC_DAMPING,	/* "hysteretic-damping" */
	EXT_SEAT_CUSHION,	/* "seat-cushion" */
	EXT_AXIS_COUPLING,	/* "axis-coupling" */
	EXT_ROTATION,		/* "rotation" */
	EXT_COUNT
};

/* Bounds the extensions give their parameters. */
#define EXTEND_MASS_LO 0.3	/* times the starting mass */
#define EXTEND_MASS_HI 3.0
#define EXTEND_SENSOR_F_LO 1.0	/* Hz */
#define EXTEND_SENSOR_F_HI 100.0
#define EXTEND_SENSOR_ZETA_LO 0.01
#define EXTEND_SENSOR_ZETA_HI 1.0
#define EXTEND_ETA_HI 2.0	/* loss factor in [0, 2] */
#define EXTEND_CUSHION_MASS 1.0	/* kg */
#define EXTEND_ROT_H_HI 0.4	/* m, h.SEG and h.sensor in [0, this] */
#define EXTEND_ROT_ZETA 0.3	/* damping ratio of a rotation's start */
#define EXTEND_ROT_H0 0.2	/* m, a rotation's start: h.SEG ... */
#define EXTEND_ROT_SENSOR_H0 0.1	/* ... and the head's h.sensor */
#define EXTEND_ROT_HZ0 1.5	/* ... and its mode, Hz */

typedef struct extend_result {
	int kind;		/* enum extend_kind */
	int npar;		/* parameters added or thawed ... */
	int par[MODEL_MAX_PARAM];	/* ... their indices, ascending */
	int segment;		/* segment added, or -1 */
	int conn;		/* connection added, or -1 */
	double total_mass;	/* the model's total mass afterwards, kg */
} extend_result;

/* "missing-segment" and similar names; "?" for an unknown kind. */
const char *extend_kind_name(int kind);
/* The kind with this name, or -1. */
int extend_kind_find(const char *name);
/* One sentence saying what the extension models. */
const char *extend_describe(int kind);

/* Adds a segment of the given mass (kg) named name (NULL: "extraN")
 * joined to attach (a segment index, MODEL_SEAT or MODEL_BACKREST) by a
 * new connection with K = k I and C = c I.  Free: the mass (bounds 0.3 to
 * 3 times mass) and the diagonals of K and C (bounds [0, inf)); the
 * off-diagonal entries are frozen at 0.  A connection from the seat pan
 * is one more measured seat-force path.  res->par lists the mass and the
 * six diagonal entries. */
int extend_segment(model *m, int attach, double mass, double k, double c,
    const char *name, extend_result *res, bd_error *err);

/* Uncoupled resonance of a mass on a spring, the attachment held still:
 * f = sqrt(k / mass) / (2 pi), and the stiffness that gives f, k = mass
 * (2 pi f)^2.  f is 0 for k = 0 (a mass on no spring, as a segment
 * whose fit left its stiffness at 0 along the axis); NAN for a negative
 * k or a mass that is not positive. */
double extend_segment_hz(double k, double mass);
double extend_segment_k(double f_hz, double mass);
/* Damping that gives damping ratio zeta on that spring: 2 zeta sqrt(k m). */
double extend_segment_c(double zeta, double k, double mass);

/* "mass-mismatch": multiplies every segment mass, and its finite bounds,
 * by factor (> 0).  Adds no parameter (res->npar = 0). */
int extend_mass_scale(model *m, double factor, extend_result *res,
    bd_error *err);
/* "mass-mismatch" as a start from a fitted model: every segment mass
 * scaled as extend_mass_scale does, and every free K and C entry with
 * it, each within its bounds (frozen entries keep their values).  M, K
 * and C scaled together leave every STHT as it was and multiply every
 * APMS by the factor, so a base optimum becomes at once the best start
 * of a heavier body. */
int extend_mass_similar(model *m, double factor, extend_result *res,
    bd_error *err);
/* "mass-mismatch": thaws every segment mass with bounds 0.3 to 3 times its
 * present value; res->par lists the masses. */
int extend_free_masses(model *m, extend_result *res, bd_error *err);

/* "sensor-resonance": a second-order resonance of f_hz (in [1, 100]) and
 * damping ratio zeta (in [0.01, 1]) on channel ch, both free within those
 * bounds.  Refused when the channel has one already. */
int extend_sensor(model *m, int ch, double f_hz, double zeta,
    extend_result *res, bd_error *err);

/* "hysteretic-damping": K_i (1 + i eta_i) on the nconn connections conns
 * (0-based; conns NULL means every connection), eta starting at eta0 and
 * free in [0, 2].  Refused when one of them has a loss factor already. */
int extend_hysteretic(model *m, const int *conns, int nconn, double eta0,
    extend_result *res, bd_error *err);

/* "seat-cushion": inserts a 1 kg segment "cushion" (mass frozen) between
 * the seat pan and the segments its force connections reached.  Those
 * connections now start at the cushion and keep their numbers; a new
 * connection seat -> cushion, appended, has K = k I and C = c I with free
 * diagonals and frozen off-diagonals, and becomes the measured force path
 * in their place.  res->par lists its six diagonal entries. */
int extend_cushion(model *m, double k, double c, extend_result *res,
    bd_error *err);

/* "axis-coupling": thaws the off-diagonal entries of K and C of the given
 * connections (conns NULL means every connection), at their present
 * values.  For a base model fitted with diagonal matrices.  res->par lists
 * the 12 entries of each connection. */
int extend_coupling(model *m, const int *conns, int nconn,
    extend_result *res, bd_error *err);

/* "axis-coupling" of one axis pair a < b (AX_*) of connection conn
 * (0-based): K[a,b] = K[b,a] = frac sqrt(K[a,a] K[b,b]), and C likewise,
 * all four thawed, |frac| < 1, so that a positive diagonal base stays
 * positive definite.  Fit under FIT_SYMMETRIC (or FIT_PSD) the pair is
 * tied: two variables, K and C.  res->par lists the four entries.
 * Refused when the connection does not act along both axes. */
int extend_coupling_pair(model *m, int conn, int a, int b, double frac,
    extend_result *res, bd_error *err);

/* "rotation": lets the `to` segment of connection conn (0-based) pitch
 * or roll (axis, enum rot_axis) as model_add_rotation does, with its
 * centre of mass h m above the joint (h.SEG, in [0, EXTEND_ROT_H_HI]),
 * Kr for a mode of f_hz on a fixed joint (extend_rotation_hz) and Cr for
 * a damping ratio of EXTEND_ROT_ZETA.  Kr is bounded below by m g
 * EXTEND_ROT_H_HI, so that no h within its bounds makes the segment
 * statically unstable.  When the segment is the head, h.sensor gets the
 * value h_sensor and the same bounds, and tilt (0 or 1) says whether
 * the sensor's tilt is counted (m->tilt).  Free: Kr, Cr, h.SEG and, for
 * the head, h.sensor; res->par lists them.  With h = h_sensor = 0 the
 * segment's angle is not excited and the responses are the base's.
 * Refused when the segment rotates about that axis already. */
int extend_rotation(model *m, int conn, int axis, double f_hz, double h,
    double h_sensor, int tilt, extend_result *res, bd_error *err);

/* The frequency (Hz) of rotation r of m on a fixed joint:
 * sqrt((Kr - m g h) / (I + m h^2)) / (2 pi); NAN when Kr <= m g h. */
double extend_rotation_hz(const model *m, int r);

#endif
