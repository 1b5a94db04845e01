/* poles.c - placeholder until the module lands. */
#include "poles.h"
int poles_compute(const model *m, const double *p, poles_report *r, bd_error *err) { return BD_ERR_UNSUPPORTED; }
