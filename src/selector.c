/* selector.c - placeholder until the module lands. */
#include "selector.h"
int selector_match(const model *m, int nw, char **words, unsigned char *mask, bd_error *err) { return bd_fail(err, BD_ERR_UNSUPPORTED, "not yet"); }
