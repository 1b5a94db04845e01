/* session.h - the state of one biodyn session, shared by every command. */
#ifndef BIODYN_SESSION_H
#define BIODYN_SESSION_H

#include <stdio.h>

#include "interrupt.h"
#include "model.h"
#include "table.h"

#define SESSION_MAX_MODELS 16

typedef struct session {
	/* Named models; cur is the one commands work on. */
	model *models[SESSION_MAX_MODELS];
	int nmodels;
	int cur;
	table *data;		/* measured data, or NULL */
	double jstar[CH_COUNT];	/* J_i* for eq. 22; <= 0 unknown */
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

/* Called by a command whose long run (ga, refine, fit, jstar, diagnose)
 * stopped because of session_interrupted: the SIGINT is used up, so a
 * script goes on with its next command.  Clears session_interrupted. */
void session_use_interrupt(session *s);

#endif
