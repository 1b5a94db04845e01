/* results.h - one row per fit, refine, ga or diagnose in a table shared
 * by many runs (biodyn --results FILE), for population studies.
 *
 * The row says which script and data, the command and its seed, J of
 * each channel and their total, whether the model is stable and
 * passive, the verdict of a diagnose, and when.  Many biodyn processes
 * may append to the same file at once (GNU parallel, a Slurm job array):
 * each row is one write(2) on a descriptor opened with O_APPEND, under
 * an exclusive flock, and the header is written by whoever finds the
 * file empty while holding the lock.  A .csv name gets commas, any other
 * tabs (export.h). */
#ifndef BIODYN_RESULTS_H
#define BIODYN_RESULTS_H

#include "cmd.h"

/* After the command of words w[0..n-1], one flagged CMD_LOGS_RESULT
 * (fit, refine, ga, diagnose), ended with rc: when s->results is set,
 * data are loaded and the command succeeded, appends its row, with the
 * seed and verdict of out.  A failed write is reported as a warning; it
 * does not fail the command. */
void results_after(session *s, int n, char **w, const cmd_outcome *out,
    int rc);

/* The columns of a row, NULL-terminated (for the documentation and the
 * tests). */
extern const char *const results_columns[];

#endif
