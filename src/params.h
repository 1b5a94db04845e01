/* params.h - parameter files and the paper's Table 2 (DESIGN.md section 3).
 *
 * A parameter file has one entry a line: NAME VALUE [free|frozen] [MIN MAX],
 * with names as model_param_name() writes them.  Reading is all or
 * nothing: on any error the model is left as it was. */
#ifndef BIODYN_PARAMS_H
#define BIODYN_PARAMS_H

#include <stdio.h>

#include "model.h"

/* The one check of a value every way in uses (set, bound, load params,
 * model files, extensions, fits): whether parameter i of m may hold value
 * with bounds [lo, hi].  The value must obey model_value_ok; the bounds
 * must be a range, and for a kind whose values are positive (masses,
 * sensor frequencies and damping ratios, loss factors) reach no negative
 * value (0 is allowed as a bound, for the files written so far); the value
 * must lie within them.  Returns BD_OK or BD_ERR_RANGE with
 * "NAME: message" in err. */
int params_check(const model *m, int i, double value, double lo, double hi,
    bd_error *err);

/* params_check of every parameter of m as it stands. */
int params_check_model(const model *m, bd_error *err);

/* Applies one parameter line (already split into words) to m.  Returns
 * BD_OK or a negative status with a message (without file and line). */
int params_apply_words(model *m, int nw, char **w, bd_error *err);

/* As params_apply_words, for one line of a file: seen holds m->np line
 * numbers (0 = not yet given) and refuses a name given twice. */
int params_apply_line(model *m, int nw, char **w, long line, long *seen,
    bd_error *err);

/* Writes one line per parameter of m (not the absent entries of a
 * connection that acts along some axes alone) to fp (no header): NAME VALUE
 * free|frozen, then MIN MAX where the bounds say something.  Values use
 * the fewest digits that read back exactly (util_format_exact). */
void params_print(const model *m, FILE *fp);

/* Reads a parameter file into m.  Errors say "FILE:LINE: message". */
int params_read(model *m, const char *path, bd_error *err);

/* Writes every parameter of m, atomically. */
int params_write(const model *m, const char *path, bd_error *err);

/* Imports the paper's Table 2: rows like "k_{11}\t-10.8539\tc_{11}\t10.0065"
 * (k or K, c or C), connection i, entry j = 1..9 row-major over the paper's
 * (x, z, y) order.  Sets the K and C entries of connections 1..6 of m.
 * All or nothing. */
int params_import_table2(model *m, const char *path, bd_error *err);

#endif
