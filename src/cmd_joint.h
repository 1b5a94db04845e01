/* cmd_joint.h - joint fits at the command line (cmd_joint.c). */
#ifndef BIODYN_CMD_JOINT_H
#define BIODYN_CMD_JOINT_H

#include <stdio.h>

#include "session.h"

/* ga, refine or fit (argv[0]) with a word sets=A,B,...|all among argv:
 * the current model fitted to those data sets at once, the entries that
 * 'per' marks per set.  Starts from the current values (and the stored
 * per-set ones); a GA when do_ga, then a refine when do_refine.
 * CMD_OK, or CMD_FAIL after an error with the models unchanged. */
int cmd_joint_stage(session *s, int argc, char **argv, int do_ga,
    int do_refine);

/* report sets=A,B,...|all: the joint fit's criteria and each joint
 * variable with its standard error, at the current values. */
int cmd_joint_report(session *s, int argc, char **argv);

/* Whether argv holds a word sets=. */
int cmd_joint_wanted(int argc, char **argv);

/* set NAME@SET VALUE: stores data set SET's value of entry NAME of the
 * current model (and puts it in the model too when SET is the current
 * set and NAME is per set).  CMD_OK, or CMD_FAIL after an error naming
 * the word, nothing changed. */
int cmd_joint_set(session *s, const char *word, const char *value);

/* show NAME@SET: that value, or says there is none. */
int cmd_joint_show(session *s, const char *word);

/* save session: the 'per' marks and 'set NAME@SET VALUE' lines that
 * bring them back, after the models and data are loaded. */
void cmd_joint_put(session *s, FILE *fp);

#endif
