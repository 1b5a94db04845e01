/* rules.h - one set of rules for changing a parameter's value, shared by
 * set and the matrix editor, so that neither allows what the other
 * refuses.
 *
 * A value must lie within the entry's bounds; masses, sensor frequencies
 * and sensor damping ratios must be positive.  Under a constraint that
 * makes K and C symmetric (constrain symmetric or psd), an off-diagonal
 * entry has a mirror, K[c,r] for K[r,c], which takes the same value. */
#ifndef BIODYN_RULES_H
#define BIODYN_RULES_H

#include "model.h"

/* The mirror of parameter i when symmetric is non-zero: the transposed
 * entry of the same K or C, or -1 (a diagonal entry, another kind, or
 * symmetric zero). */
int rules_mirror(const model *m, int i, int symmetric);

/* Checks value v for parameter i (and for its mirror).  Returns BD_OK,
 * or BD_ERR_RANGE with "NAME: reason" in err. */
int rules_check(const model *m, int i, double v, int symmetric,
    bd_error *err);

/* Sets parameter i and its mirror to v, after rules_check.  Returns its
 * status; on an error nothing changes. */
int rules_set(model *m, int i, double v, int symmetric, bd_error *err);

#endif
