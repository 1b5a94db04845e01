/* response.c - placeholder until the module lands. */
#include "response.h"
struct response_ws { int unused; };
response_ws *response_alloc(const model *m, int nfreq) { static response_ws w; return &w; }
void response_free(response_ws *ws) { }
int response_eval(const model *m, const double *p, const double *freq, int nf, double *out, response_ws *ws) { return BD_ERR_UNSUPPORTED; }
int response_jacobian(const model *m, const double *p, const double *freq, int nf, double *out, double *jac, response_ws *ws) { return BD_ERR_UNSUPPORTED; }
int response_complex(const model *m, const double *p, const double *freq, int nf, double *stht, double *apms, response_ws *ws) { return BD_ERR_UNSUPPORTED; }
