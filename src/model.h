/* model.h - a biodynamic model as data (DESIGN.md section 2).
 *
 * A model is a set of segments (point masses with three translational
 * coordinates), connections between them or from the moving base (seat pan
 * or backrest) with a full 3x3 stiffness K and damping C each, and outputs:
 * the segment whose motion is the "head" of STHT and the connections whose
 * force is the measured seat force of APMS.
 *
 * Every number that can be fitted is a parameter in one flat array, so that
 * the fitting code sees a vector and the editor sees names.  Inside biodyn
 * the axes are always ordered x, y, z; K entries are stored row-major in
 * that order (K[r][c] at k + 3*r + c). */
#ifndef BIODYN_MODEL_H
#define BIODYN_MODEL_H

#include <stddef.h>

#include "status.h"

#define MODEL_NAME_MAX 32
#define MODEL_MAX_SEG 32
#define MODEL_MAX_CONN 32
#define MODEL_MAX_PARAM 1024

enum { AX_X, AX_Y, AX_Z, AX_COUNT };

/* Response channels.  The paper numbers its errors J1..J6 as STHT x, z, y,
 * APMS x, z, y (eqs. 16-21); channel_paper_j() gives that number. */
enum channel {
	CH_STHT_X, CH_STHT_Y, CH_STHT_Z,
	CH_APMS_X, CH_APMS_Y, CH_APMS_Z,
	CH_COUNT
};

/* Base nodes: both move with the input P0. */
enum { MODEL_SEAT = -1, MODEL_BACKREST = -2 };

enum param_kind {
	PAR_K,		/* stiffness entry, N/m */
	PAR_C,		/* damping entry, N s/m */
	PAR_ETA,	/* hysteretic loss factor of a connection: K (1 + i eta) */
	PAR_MASS,	/* segment mass, kg */
	PAR_SENSOR_F,	/* a channel's sensor or fixture resonance, Hz */
	PAR_SENSOR_ZETA,	/* its damping ratio */
	PAR_SEAT_MASS,	/* a mass fixed rigidly to the seat, kg (m.seat) */
	/* rotation (model_add_rotation): owner is the rotation, row its
	 * axis (enum rot_axis), except for the two heights */
	PAR_KR,		/* rotational stiffness at a joint, N m/rad (Kr6[pitch]) */
	PAR_CR,		/* rotational damping, N m s/rad (Cr6[pitch]) */
	PAR_INERTIA,	/* moment of inertia about the centre of mass,
			   kg m^2 (I.head[pitch]) */
	PAR_HEIGHT,	/* height of a segment's centre of mass above its
			   joint, m (h.head); owner is the segment */
	PAR_SENSOR_H,	/* height of the head accelerometer above the
			   head's joint, m (h.sensor) */
	PAR_FACTOR	/* a named factor that ties use, e.g. alpha of
			   Rayleigh damping C = alpha K (ties.h); owner
			   is its index in factor_name */
};

/* Rotation axes.  Pitch is about y: theta > 0 moves the centre of mass
 * along +x.  Roll is about x: theta > 0 moves it along +y. */
enum rot_axis { ROT_PITCH, ROT_ROLL, ROT_COUNT };
extern const char *const rot_axis_name[ROT_COUNT];	/* "pitch", "roll" */
/* The translational axis a rotation moves the centre of mass along. */
#define ROT_TRANS_AXIS(axis) ((axis) == ROT_PITCH ? AX_X : AX_Y)

#define MODEL_G 9.80665		/* m/s^2, standard gravity */

typedef struct model_param {
	double value;
	double lo, hi;	/* bounds for fitting; -HUGE_VAL / HUGE_VAL if none */
	int frozen;	/* excluded from fitting */
	int kind;	/* enum param_kind */
	int owner;	/* connection, segment or channel index */
	int row, col;	/* matrix entry for PAR_K and PAR_C */
	double start;	/* the value when the model was read (its file's, or
			   the built-in start): fit from=start begins here */
} model_param;

typedef struct model_segment {
	char name[MODEL_NAME_MAX];
	int mass;	/* parameter index */
	int height;	/* parameter index of h.NAME, or -1 (no rotation) */
} model_segment;

/* A rotational degree of freedom (DESIGN.md section 8): segment seg, the
 * `to` segment of connection conn, pitches or rolls by a small angle
 * theta about a joint at its translational point P_seg.  Its centre of
 * mass is at P_seg + h theta along ROT_TRANS_AXIS(axis), h = h.SEG.  At
 * the joint acts a rotational spring Kr and damper Cr, on theta less
 * the angle of the segment conn starts at when that one rotates about
 * the same axis (else on theta alone), and gravity, -m g h theta. */
typedef struct model_rot {
	int conn, seg, axis;
	int kr, cr, inertia;	/* parameter indices */
} model_rot;
#define MODEL_MAX_ROT (2 * MODEL_MAX_SEG)

/* A tie (ties.h): parameter target = c * source, or, when factor >= 0,
 * c * factor * source. */
typedef struct model_tie {
	int target, source, factor;	/* parameter indices; factor -1 */
	double c;
} model_tie;
#define MODEL_MAX_TIE 256
#define MODEL_MAX_FACTOR 16

typedef struct model_conn {
	int from;	/* segment index, MODEL_SEAT or MODEL_BACKREST */
	int to;		/* segment index */
	int k, c;	/* parameter index of K[x,x] and C[x,x]; 9 each */
	int eta;	/* parameter index of the loss factor, or -1 */
	unsigned off_axes;	/* bit a: the connection does not act along
				   axis a (model_conn_set_axes); 0 for all */
} model_conn;

/* A second-order sensor or fixture resonance multiplying one channel:
 * |H| = 1 / |1 - (f/fs)^2 + 2 i zeta f/fs|. */
typedef struct model_sensor {
	int f, zeta;	/* parameter indices, or -1 when absent */
} model_sensor;

typedef struct model {
	char name[MODEL_NAME_MAX];
	int nseg;
	model_segment seg[MODEL_MAX_SEG];
	int nconn;
	model_conn conn[MODEL_MAX_CONN];
	int head;		/* segment measured by STHT, -1 if unset */
	int nforce;		/* connections carrying the measured force */
	int force[MODEL_MAX_CONN];
	model_sensor sensor[CH_COUNT];
	int seatmass;		/* parameter index of m.seat, or -1 */
	int nrot;		/* rotations, in the order they were added */
	model_rot rot[MODEL_MAX_ROT];
	int sensor_h;		/* parameter index of h.sensor, or -1 */
	int tilt;		/* the head sensor's tilt is counted */
	int ntie;		/* ties, in the order they were made */
	model_tie tie[MODEL_MAX_TIE];
	int nfactor;		/* PAR_FACTOR parameters, by name */
	char factor_name[MODEL_MAX_FACTOR][MODEL_NAME_MAX];
	int np;
	model_param par[MODEL_MAX_PARAM];
} model;

/* Whether s can name a model: 1 to MODEL_NAME_MAX - 1 letters, digits
 * and _ - + . , not starting with . or -.  Model names become parts of
 * file names (save session) and words of scripts. */
int model_name_ok(const char *s);
#define MODEL_NAME_CHARS \
	"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-+."

/* Empties m and names it. */
void model_init(model *m, const char *name);

/* Builds the paper's 15-DoF model (eq. 24 masses, connections 1-6 of
 * DESIGN.md section 1, head = segment 5, force = connection 1) with a
 * neutral start: diagonal K = MODEL_START_K and C = MODEL_START_C, zero
 * off-diagonal entries.  The shipped share/models/paper15.model says the
 * same. */
#define MODEL_START_K 2e4	/* N/m */
#define MODEL_START_C 200.0	/* N s/m */
void model_paper15(model *m);

/* Makes every parameter's value its start (model_param.start): done by
 * model_paper15 and by load model once the file is read. */
void model_keep_start(model *m);

/* Adds a segment; returns its index or a negative status (duplicate or
 * reserved name, too many segments). */
int model_add_segment(model *m, const char *name, double mass, bd_error *err);

/* Default bounds of a connection's entries: the diagonal of K and C in
 * [0, MAX], the off-diagonal entries in [-MAX, MAX].  A passive spring or
 * damper cannot push the wrong way, and a body segment is not stiffer
 * than 1e8 N/m: past that the 15x15 solve at 0.5 Hz loses most of its
 * digits and a fit would only tune round-off. */
#define MODEL_K_MAX 1e8		/* N/m */
#define MODEL_C_MAX 1e6		/* N s/m */

/* Adds a connection from a segment or base node to a segment, with 18 zero
 * K and C parameters under the default bounds above; returns its index or
 * a negative status. */
int model_add_connection(model *m, int from, int to, bd_error *err);

/* Makes connection conn act along the axes whose bits (1 << AX_X ...) are
 * set in axes, and along no other: a vertical connection of a published
 * model has axes = 1 << AX_Z.  The K and C entries in a row or column of
 * another axis are absent: zero, frozen, bounded to [0, 0], and no
 * selector, parameter line or listing shows them.  Returns BD_OK or a
 * negative status (no such connection, axes empty or out of range). */
int model_conn_set_axes(model *m, int conn, unsigned axes, bd_error *err);

/* Whether parameter i is an entry its connection does not have. */
int model_param_absent(const model *m, int i);

/* The number of parameters m has: m->np less the absent entries. */
int model_param_count(const model *m);

/* Gives connection i a loss factor parameter (initially zero). */
int model_add_loss_factor(model *m, int conn, bd_error *err);

/* Gives a channel a sensor resonance at f_hz with damping ratio zeta. */
int model_add_sensor(model *m, int channel, double f_hz, double zeta,
    bd_error *err);

/* Gives m a mass fixed rigidly to the seat, the parameter m.seat (kg,
 * free, bounded below by 0).  It moves with the base, so it adds itself
 * to the seat force along every axis, F_a += m.seat s^2 P0_a: APMS_a
 * becomes |F_a / s^2 P0_a + m.seat|.  STHT and the poles do not change.
 * Returns BD_OK or a negative status (already present, negative mass). */
int model_add_seat_mass(model *m, double mass, bd_error *err);

/* Lets the `to` segment of connection conn rotate about axis (enum
 * rot_axis) about a joint at its translational point, with the
 * parameters Kr<conn>[axis] and Cr<conn>[axis] (free, in [0,
 * MODEL_KR_MAX] and [0, MODEL_CR_MAX]) and I.SEG[axis] (frozen, positive),
 * and, with the first rotation of the segment, h.SEG (frozen, >= 0), and
 * with the first rotation of the model h.sensor (frozen, >= 0, value 0).
 * Starts, not data: h = MODEL_START_H, I = m (MODEL_START_H)^2, Kr = 2 m
 * g h (twice the gravity term), Cr for a damping ratio of 0.3.  Returns
 * the rotation's index or a negative status (no such connection, the
 * segment already rotates about that axis, a segment named "sensor",
 * whose h would be the sensor's, too many parameters). */
#define MODEL_KR_MAX 1e6	/* N m/rad: K_MAX times a lever of 0.1 m */
#define MODEL_CR_MAX 1e4	/* N m s/rad: C_MAX times 0.01 m^2 */
#define MODEL_START_H 0.1	/* m */
int model_add_rotation(model *m, int conn, int axis, bd_error *err);

/* Gives m the parameter h.sensor (frozen, >= 0) with value h, or sets its
 * value when it has it.  STHT along x (y) reads the head's point plus
 * h.sensor times its pitch (roll) angle; with m->tilt, also g theta over
 * s^2: the gravity a tilted accelerometer sees.  Returns BD_OK or a
 * negative status (a negative or non-finite height, no room). */
int model_set_sensor_height(model *m, double h, bd_error *err);

/* Whether s can name a factor (PAR_FACTOR): a small letter, then
 * letters, digits and _, and no selector's group name nor eta... */
int model_factor_name_ok(const char *s);

/* Adds the factor name (a free parameter, no bounds) with value; ties
 * use it (ties.h).  Returns its parameter index or a negative status. */
int model_add_factor(model *m, const char *name, double value,
    bd_error *err);

/* The rotation of segment seg about axis, or -1. */
int model_rot_find(const model *m, int seg, int axis);

/* Rotation axis for "pitch" or "roll", or -1. */
int rot_axis_find(const char *name);

/* Segment index for name, MODEL_SEAT for "seat", MODEL_BACKREST for
 * "backrest", or a 1-based number "3"; -100 when unknown. */
int model_find_node(const model *m, const char *name);
const char *model_node_name(const model *m, int node);

/* Writes a parameter's name ("K2[x,z]", "C4[y,y]", "m.pelvis", "m.seat",
 * "eta3", "sensor.stht_z.f", "Kr6[pitch]", "Cr6[roll]", "I.head[pitch]",
 * "h.head", "h.sensor", a factor's name) into buf; returns buf. */
char *model_param_name(const model *m, int i, char *buf, size_t size);

/* Index of the parameter with this exact name, or -1. */
int model_param_find(const model *m, const char *name);

/* Whether a parameter of this kind (enum param_kind) can hold value:
 * every value finite; masses, sensor frequencies and damping ratios and
 * moments of inertia positive (and not subnormal); loss factors and
 * heights not negative.  The same
 * rule for every way a value comes in (params_check). */
int model_value_ok(int kind, double value);
/* That rule in words: "a mass must be positive and finite". */
const char *model_value_rule(int kind);

/* Copies the values of all parameters into p (m->np doubles) or back. */
void model_get_values(const model *m, double *p);
void model_set_values(model *m, const double *p);

/* 1 when every off-diagonal K and C entry of m is zero and frozen, so
 * that x, y and z never couple, whatever a fit does. */
int model_is_diagonal(const model *m);

/* Where m keeps the parameters its responses read: the index of each
 * connection's K, C and loss factor, of each segment's mass, of each
 * channel's sensor and of the seat mass, and how many of each and of
 * all parameters there are.  Two models with the same key have their
 * derivatives in the same columns of a Jacobian, and only then: the
 * response engine keys the Jacobian columns it keeps on it.  Fills key
 * (at most MODEL_LAYOUT_KEY_MAX ints) and returns its length. */
#define MODEL_LAYOUT_KEY_MAX \
	(4 + 3 * MODEL_MAX_CONN + MODEL_MAX_SEG + 2 * CH_COUNT + \
	3 + 5 * MODEL_MAX_ROT + MODEL_MAX_SEG)
int model_layout_key(const model *m, int *key);

/* Sum of the segment masses and the seat mass (the mass the seat carries),
 * with values from p (or the model if NULL). */
double model_total_mass(const model *m, const double *p);

/* Channel helpers. */
const char *channel_name(int ch);	/* "stht_x" ... "apms_z" */
int channel_find(const char *name);	/* index, or -1 */
int channel_paper_j(int ch);		/* 1..6 as in eqs. 16-21 */
extern const char axis_letter[AX_COUNT];	/* 'x', 'y', 'z' */

#endif
