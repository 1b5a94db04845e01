/* ties.h - parameters that follow others, as lmfit's expr does.
 *
 * A tie makes a parameter, its target, follow another, its source:
 *
 *     target = c * source               tie K2[x,y] = 0.5*K3[x,y]
 *     target = c * factor * source      tie C1 = alpha*K1
 *
 * where c is a number and factor a fitted parameter of its own
 * (PAR_FACTOR, model_add_factor), as alpha is in Rayleigh damping
 * C = alpha K.  A tied target is frozen: no fit takes it as a variable.
 * A fit sets it from its source at every point, and the target's column
 * of the Jacobian goes to the source's and the factor's (ties_fold), so
 * the derivatives stay analytic.  There are no chains: a source or factor
 * is never itself tied, and a target is never a source. */
#ifndef BIODYN_TIES_H
#define BIODYN_TIES_H

#include <stddef.h>

#include "model.h"

/* The tie whose target is parameter i, or -1. */
int ties_find(const model *m, int i);

/* Ties target to source (factor -1 for none) with the number c, or
 * replaces target's tie.  The target becomes frozen and takes its new
 * value.  Returns BD_OK or BD_ERR_INVAL with the reason (a chain, a tie
 * to itself, a factor as target, a factor that is not PAR_FACTOR, an
 * absent entry, too many ties), or BD_ERR_RANGE when the value it gives
 * is not one the target can hold. */
int ties_add(model *m, int target, int source, int factor, double c,
    bd_error *err);

/* Removes tie t (an index into m->tie); the target stays frozen at its
 * value. */
void ties_remove(model *m, int t);

/* Sets each target's entry of the parameter vector p (m->np doubles)
 * from its source and factor in p. */
void ties_apply(const model *m, double *p);

/* ties_apply on the model's own values; every target frozen again (a
 * parameter file may thaw one). */
void ties_refresh(model *m);

/* For a row over the parameters, entry i at row[i * stride], at the point
 * p (ties applied): adds each target's entry to its source's (times
 * c * factor) and its factor's (times c * source), then zeroes it, so
 * that the row is one over the parameters that are not tied. */
void ties_fold(const model *m, const double *p, double *row, size_t stride);

/* The right-hand side of tie t, "0.5*K3[x,y]", "alpha*K1[z,z]",
 * "K3[x,y]", into buf; returns buf. */
char *ties_expr(const model *m, int t, char *buf, size_t size);

/* Whether a tie's value fits the target's rules and bounds: BD_OK, or
 * BD_ERR_RANGE with "NAME: reason" in err. */
int ties_check(const model *m, int t, bd_error *err);

/* Whether every entry tied to parameter i can hold what it would follow
 * to were i set to v: BD_OK, or BD_ERR_RANGE with the target's reason. */
int ties_check_set(const model *m, int i, double v, bd_error *err);

/* The words of "tie TARGET... = RHS" after "tie" (words[0] .. up to and
 * past "="; a right-hand side may be split into several words around
 * '*'): ties each target the selector words pick to the matching entry
 * of the source selector (the k-th of each, when both pick as many) or
 * to the one source entry.  A right-hand side is SOURCE, NUMBER*SOURCE,
 * SOURCE*NUMBER, FACTOR*SOURCE or NUMBER*FACTOR*SOURCE; a FACTOR name the
 * model does not have yet is made (model_add_factor) with the mean of
 * target / (c source) over the pairs as its value.  Checks everything
 * before changing anything.  Returns the number of ties made, or a
 * negative status with err naming the word. */
int ties_parse(model *m, int nw, char **words, bd_error *err);

#endif
