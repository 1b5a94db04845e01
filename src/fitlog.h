/* fitlog.h - the log of the fits of a session, as lmfit keeps a result
 * object for each fit.
 *
 * Every ga, refine and fit that ends with a usable model adds an entry,
 * numbered from 1 in the order of the session: the model's name, its J
 * per channel, the value the fit minimised (chi2, lmfit's chisqr), the
 * constraint, seed and starts it ran with, whether its refine converged,
 * the time it took, the class of the model it gave, and a copy of that
 * model, so that two fits can be compared entry by entry later.  A model
 * that was not fitted here (an imported parameter set, diagnose's chosen
 * extension) can be logged with its J on the data.  A joint fit of
 * several data sets logs each set's J and chi2, and the values its
 * per-set entries took in each set.
 *
 * The log never prints; fitlog_write_script writes it to a file for
 * save session, as lines that `fits record` reads back. */
#ifndef BIODYN_FITLOG_H
#define BIODYN_FITLOG_H

#include <stdio.h>

#include "fit.h"
#include "joint.h"
#include "model.h"
#include "status.h"
#include "table.h"

#define FITLOG_KIND_MAX 12

/* One data set of a joint fit: its name, J total (eqs. 16-21) and its
 * part of chi2. */
typedef struct fitlog_set {
	char name[32];
	double J, chi2;
} fitlog_set;

typedef struct fitlog_entry {
	int num;		/* 1, 2, ... in the order of the session */
	char kind[FITLOG_KIND_MAX];	/* "fit", "ga", "refine", "diagnose",
				   "eval" (fits add) */
	char model[MODEL_NAME_MAX];	/* the model's name at the time */
	int have[CH_COUNT];	/* channel has data */
	double J[CH_COUNT];	/* eqs. 16-21; 0 where !have */
	double J_total;		/* their sum */
	double chi2;		/* the value minimised; NAN for no fit */
	int constraint;		/* enum fit_constraint; -1 for no fit */
	double margin;		/* constrain margin=, 0 none */
	int resolved;		/* constrain ... resolved */
	long long seed;		/* the GA's seed; -1 for a refine or no fit */
	int starts;		/* starts run (fit); 0 for ga, refine */
	int converged;		/* 1 the refine ended at a stationary point,
				   0 it did not, -1 no refine (ga, eval) */
	double time_s;		/* wall time of the fit; 0 for no fit */
	int cls;		/* enum poles_class of the model; -1 unknown */
	model *m;		/* a copy of the model after the fit, owned by
				   the log; NULL when read from a session
				   file */
	int nsets;		/* data sets of a joint fit; 0 for one set,
				   whose J and chi2 are then the sums */
	fitlog_set sets[JOINT_MAX_SETS];
	int nper;		/* per-set values of a joint fit */
	joint_entry *per;	/* nper of them, set by set, in the model's
				   order within a set; owned by the log */
} fitlog_entry;

typedef struct fitlog fitlog;

/* An empty log, or NULL when out of memory.  fitlog_free(NULL) is a
 * no-op. */
fitlog *fitlog_alloc(void);
void fitlog_free(fitlog *log);

/* How many entries the log holds; entry k (0 <= k < count) in the order
 * they were added, and the entry numbered num, or NULL. */
int fitlog_count(const fitlog *log);
const fitlog_entry *fitlog_at(const fitlog *log, int k);
const fitlog_entry *fitlog_find(const fitlog *log, int num);

/* Adds the result of a fit: kind "ga", "refine" or "fit"; m the model
 * after it (copied, and its class computed); o what it ran with; nstarts
 * the starts a fit ran.  The entry gets the next number.  Returns BD_OK,
 * or BD_ERR_NOMEM with err filled and the log as it was. */
int fitlog_add_fit(fitlog *log, const char *kind, const model *m,
    const fit_options *o, const fit_result *res, int nstarts,
    bd_error *err);

/* Adds the result of a joint fit (joint.h): kind as for fitlog_add_fit,
 * m the current model after it, j the joint problem (its sets' models
 * fitted), names[s] the name of set s, per[p] != 0 for the entries of m
 * fitted per set.  J per channel and J total are the sums over the sets
 * (with no J*), chi2 res->final_value.  Returns BD_OK, or BD_ERR_NOMEM
 * or BD_ERR_SINGULAR with err filled and the log as it was. */
int fitlog_add_joint(fitlog *log, const char *kind, const model *m,
    const fit_options *o, const joint *j, const char *const *names,
    const unsigned char *per, const joint_result *res, int nstarts,
    bd_error *err);

/* Adds m, named name, as a model not fitted here (kind "eval" or
 * "diagnose"), with its J on t (jstar as objective_eval takes it, may be
 * NULL).  Returns BD_OK, or BD_ERR_NOMEM, BD_ERR_SINGULAR or
 * BD_ERR_NODATA (t NULL) with err filled and the log as it was. */
int fitlog_add_model(fitlog *log, const char *kind, const char *name,
    const model *m, const table *t, const double *jstar, bd_error *err);

/* Adds a copy of e as it is (its per values copied), with a copy of m
 * (NULL: without a model, and e's class kept): what `fits record` reads back from a session
 * file.  It keeps its number when that is above every number in the
 * log, else gets the next one (a session loaded into one that has fits
 * already).  Returns BD_OK or BD_ERR_NOMEM with err filled. */
int fitlog_add_entry(fitlog *log, const fitlog_entry *e, const model *m,
    bd_error *err);

/* Writes one `fits record` line an entry to fp, with every number to
 * 17 digits, so that a session script replays the log: with params=,
 * the value, bounds and frozen mark of each parameter of its model,
 * value/lo/hi/frozen, separated by commas, in the model's order; a
 * joint fit's sets as sets=NAME:J:chi2,... and its per-set values as
 * per=ENTRY@SET:VALUE;... */
void fitlog_write_script(const fitlog *log, FILE *fp);

#endif
