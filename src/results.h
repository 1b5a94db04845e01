/* results.h - one row per fit, refine, ga or diagnose in a table shared
 * by many runs (biodyn --results FILE), for population studies.
 *
 * The row says which script and data, the command and the seed it ran
 * with, the objective and the value minimised (in its own units), J of
 * each channel and per quantity (J_stht, J_apms: never a sum across
 * units), AICc, whether the model is stable and passive, the verdict of
 * a diagnose with its key values (attach, freq_hz, ... cv_gain), and
 * when.  Many biodyn processes
 * may append to the same file at once (GNU parallel, a Slurm job array):
 * each row is appended under an exclusive flock, on a descriptor opened
 * with O_APPEND, and the header is written by whoever finds the file
 * empty while holding the lock.  A row is written whole or not at all:
 * a write that fails part way is cut back (ftruncate) to the size
 * before it, and the command fails.  A .csv name gets commas, any other
 * tabs (export.h). */
#ifndef BIODYN_RESULTS_H
#define BIODYN_RESULTS_H

#include "cmd.h"

/* After the command of words w[0..n-1], one flagged CMD_LOGS_RESULT
 * (fit, refine, ga, diagnose), ended with rc: when s->results is set,
 * data are loaded and the command succeeded, appends its row, with the
 * seed and verdict of out; the verdict of a run that SIGINT stopped is
 * "interrupted", and s->results_cut is set.  Returns CMD_OK, or CMD_FAIL after
 * reporting with cmd_error that no row was written (a lost row fails the
 * command, and so the run). */
int results_after(session *s, int n, char **w, const cmd_outcome *out,
    int rc);

/* Checks once, at start-up, that path can take rows: a name that is not
 * empty, a regular file (created when missing) with a write bit, not a
 * pipe, a device or a directory.  Returns BD_OK, or a negative status
 * with err filled. */
int results_check(const char *path, bd_error *err);

/* The name of column i of a row (0 first), NULL past the last. */
const char *results_column(int i);

#endif
