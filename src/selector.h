/* selector.h - choosing parameters by name (DESIGN.md section 5).
 *
 * A selector is one entry "K2[x,z]", "C4[y,y]", "m.pelvis", "m.seat" (the
 * seat mass), "eta3"; a whole matrix "K3"; a wildcard "K*[x,z]",
 * "C2[*,y]", "m.*" (the segment masses and the seat mass); or a group:
 * "K", "C", "diag", "offdiag", "all", "masses" (as m.*), "free", "frozen".
 * Rotations: "Kr6[pitch]", "Cr6[roll]", "Kr6" (both axes), "Kr*[pitch]",
 * "Kr" and "Cr" (all), "I.head[pitch]", "I.head", "I.*", "h.head",
 * "h.sensor", "h.*" (every height), and the group "rotation" (all of
 * these).  A factor of ties (ties.h) by its name: "alpha".
 * Several words select the union.  The absent entries of a connection
 * that acts along some axes alone are never selected. */
#ifndef BIODYN_SELECTOR_H
#define BIODYN_SELECTOR_H

#include "model.h"

/* Sets mask[i] = 1 for every parameter the words select (mask has m->np
 * entries, cleared first).  Returns the number selected, or a negative
 * status: BD_ERR_PARSE for a malformed word, BD_ERR_RANGE for an index
 * outside the model (K7, K2[x,w]), BD_ERR_NOMATCH when a word selects
 * nothing.  err names the word. */
int selector_match(const model *m, int nw, char **words, unsigned char *mask,
    bd_error *err);

#endif
