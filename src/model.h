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
	PAR_SEAT_MASS	/* a mass fixed rigidly to the seat, kg (m.seat) */
};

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
} model_segment;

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

/* Segment index for name, MODEL_SEAT for "seat", MODEL_BACKREST for
 * "backrest", or a 1-based number "3"; -100 when unknown. */
int model_find_node(const model *m, const char *name);
const char *model_node_name(const model *m, int node);

/* Writes a parameter's name ("K2[x,z]", "C4[y,y]", "m.pelvis", "m.seat",
 * "eta3", "sensor.stht_z.f") into buf; returns buf. */
char *model_param_name(const model *m, int i, char *buf, size_t size);

/* Index of the parameter with this exact name, or -1. */
int model_param_find(const model *m, const char *name);

/* Whether a parameter of this kind (enum param_kind) can hold value:
 * every value finite; masses, sensor frequencies and damping ratios
 * positive (and not subnormal); loss factors not negative.  The same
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
	(4 + 3 * MODEL_MAX_CONN + MODEL_MAX_SEG + 2 * CH_COUNT)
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
