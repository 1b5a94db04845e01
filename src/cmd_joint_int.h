/* cmd_joint_int.h - the pieces of cmd_joint.c that cmd_differ.c
 * shares: a joint fit's sets and one run of it. */
#ifndef BIODYN_CMD_JOINT_INT_H
#define BIODYN_CMD_JOINT_INT_H

#include "cmd.h"
#include "diagnose.h"
#include "fit.h"
#include "joint.h"

/* The sets of a joint fit, their views and their models. */
typedef struct jsetup {
	int n;
	int idx[JOINT_MAX_SETS];
	table *view[JOINT_MAX_SETS];
	model *m[JOINT_MAX_SETS];
} jsetup;

/* Frees j's views and models; j->n becomes 0. */
void jcmd_setup_free(jsetup *j);

/* The sets v names ("all" or NAME,NAME,...), each with its view and a
 * copy of the current model holding the values stored for that set of
 * its per-set entries.  CMD_OK, or CMD_FAIL after a message, j empty. */
int jcmd_setup_open(session *s, const char *v, jsetup *j);

/* per[p] = 1 for each entry of the current model marked per set.
 * Returns how many are. */
int jcmd_per_mask(session *s, unsigned char *per);

/* The objective of joint fits: noise units (auto becomes noise; noise
 * or weighted).  CMD_OK, or CMD_FAIL after a message for another. */
int jcmd_objective(session *s, fit_options *o);

/* Runs one joint fit of j's models under per and o; fills ic and, when
 * interrupted is not NULL, sets it when SIGINT stopped the fit (its best
 * point kept).  Without interrupted an interrupt is an error (differ). */
int jcmd_run(session *s, jsetup *j, const unsigned char *per,
    const fit_options *o, int do_ga, int do_refine, joint *jp,
    joint_result *res, residual_ic *ic, int *interrupted);

/* Prints ic's chi2, n, k, AICc and BIC on one line. */
void jcmd_print_ic(const residual_ic *ic);

#endif
