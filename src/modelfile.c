/* modelfile.c - placeholder until the module lands. */
#include "modelfile.h"
int modelfile_read(model *m, const char *path, bd_error *err) { return bd_fail(err, BD_ERR_UNSUPPORTED, "not yet"); }
int modelfile_write(const model *m, const char *path, bd_error *err) { return BD_ERR_UNSUPPORTED; }
