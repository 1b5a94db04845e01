/* cmd_joint.h - joint fits at the command line (cmd_joint.c). */
#ifndef BIODYN_CMD_JOINT_H
#define BIODYN_CMD_JOINT_H

#include "session.h"

/* ga, refine or fit (argv[0]) with a word sets=A,B,...|all among argv:
 * the current model fitted to those data sets at once, the entries that
 * 'per' marks per set.  Starts from the current values (and the stored
 * per-set ones); a GA when do_ga, then a refine when do_refine.
 * CMD_OK, or CMD_FAIL after an error with the models unchanged. */
int cmd_joint_stage(session *s, int argc, char **argv, int do_ga,
    int do_refine);

/* Whether argv holds a word sets=. */
int cmd_joint_wanted(int argc, char **argv);

#endif
