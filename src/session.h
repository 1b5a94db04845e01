/* session.h - the state of one biodyn session, shared by every command. */
#ifndef BIODYN_SESSION_H
#define BIODYN_SESSION_H

#include <stdio.h>

#include "interrupt.h"
#include "model.h"
#include "table.h"

#define SESSION_MAX_MODELS 16
#define SESSION_MAX_DATA 32

struct dataset;

typedef struct session {
	/* Named models; cur is the one commands work on. */
	model *models[SESSION_MAX_MODELS];
	int nmodels;
	int cur;
	/* Named data sets (dataset.h); curset is the one commands work on,
	 * and data its view (what fits see: without the masked points and
	 * the rows outside its range), owned here, or NULL with no set. */
	struct dataset *sets[SESSION_MAX_DATA];
	int nsets;
	int curset;
	table *data;
	struct joint_state *joint;	/* per-set entries and values
					   (joint.h), NULL until one is marked */
	double jstar[CH_COUNT];	/* the current set's J_i* for eq. 22; <= 0
				   unknown */
	unsigned long seed;	/* default seed for ga/fit */
	int objective;		/* enum fit_objective, for ga/refine/fit;
				 * FIT_OBJ_AUTO by default */
	int constraint;		/* enum fit_constraint; FIT_FREE by default */
	double margin;		/* smallest damping ratio asked of fits, 0 none */
	int resolved;		/* fits keep every mode in the data's band at
				   least as wide as the data's spacing, and
				   every mode decaying: on by default */
	int threads;		/* 0 = OpenMP default */
	int interactive;	/* stdin and stdout are terminals (decided once) */
	int quiet;		/* --quiet: no progress lines */
	int keep_going;		/* --keep-going */
	const char *script;	/* name for messages: a file or "<stdin>" */
	long line;		/* line of the command being run */
	int quit;		/* set by the quit command */
	int interrupt_used;	/* the command's long run stopped on SIGINT */
	struct undo_state *undo;	/* undo.c: snapshots, modified models */
	struct fitlog *fits;	/* the log of fits (fitlog.h), never NULL */
	void (*undo_free)(struct session *);	/* frees undo, set with it */
	const char *results;	/* --results FILE, or NULL (results.h) */
	int results_cut;	/* a row of a run that SIGINT stopped was written */
	/* What the running command ran with, for results.h (cmd.h), or
	 * NULL outside the dispatcher. */
	struct cmd_outcome *outcome;
	/* Hooks the front end sets at start-up (main.c), the one place where
	 * control goes up the layers: run_script runs a script as batch mode
	 * does (source, load session); confirm asks a yes/no question at the
	 * terminal (1 yes, 0 no, -1 end of input).  NULL: source fails and
	 * every question is answered no. */
	int (*run_script)(struct session *s, FILE *fp);
	int (*confirm)(struct session *s, const char *question);
} session;

/* The model commands work on. */
#define S_MODEL(s) ((s)->models[(s)->cur])

/* Sets up a session with the paper's 15-DoF model and no data. Returns
 * BD_OK or BD_ERR_NOMEM. */
int session_init(session *s);
void session_free(session *s);

/* Finds a model by name; returns its index or -1. */
int session_find_model(const session *s, const char *name);

/* Stores a copy of m under its name (replacing a model of the same name);
 * returns the index or a negative status. */
int session_put_model(session *s, const model *m);

/* Finds a data set by name; returns its index or -1. */
int session_find_data(const session *s, const char *name);

/* The current data set's name, or NULL with none. */
const char *session_data_name(const session *s);

/* Puts the set d in slot i (s->nsets to add one, s->curset to replace
 * the current one, which is freed) and makes it current, with d's J_i*.
 * The session owns d from then on.  On failure (BD_ERR_RANGE: no slot
 * left, or dataset_view's) nothing changes and d stays the caller's. */
int session_put_data(session *s, int i, struct dataset *d, bd_error *err);

/* Makes set i current: the one before keeps its J_i*, set i brings its
 * own, and data becomes set i's view.  On failure nothing changes. */
int session_use_data(session *s, int i, bd_error *err);

/* session_put_data and session_drop_data forget the per-set values
 * (joint.h) of the sets they replace, drop or add. */

/* Drops set i.  When it is the current one, the set before it (or the
 * next) becomes current, or none is.  On failure (no memory for the new
 * current set's view) nothing changes. */
int session_drop_data(session *s, int i, bd_error *err);

/* Builds data again after the current set's mask or range changed, and
 * forgets the J_i* (they belong to the data they were fitted to).  On
 * failure (nothing left to fit) data and the J_i* stay as they were. */
int session_refresh_data(session *s, bd_error *err);

/* Called by a command whose long run (ga, refine, fit, jstar, diagnose)
 * stopped because of session_interrupted: the SIGINT is used up, so a
 * script goes on with its next command.  Clears session_interrupted. */
void session_use_interrupt(session *s);

#endif
