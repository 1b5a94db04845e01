/* objective.c - placeholder until the module lands. */
#include "objective.h"
int objective_eval(const model *m, const double *p, const table *t, const double *jstar, objective_result *r, response_ws *ws) { return BD_ERR_UNSUPPORTED; }
double objective_global(const int *have, const double *J, const double *jstar) { return 0; }
