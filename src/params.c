/* params.c - placeholder until the module lands. */
#include "params.h"
int params_apply_words(model *m, int nw, char **w, bd_error *err) { return BD_ERR_UNSUPPORTED; }
int params_read(model *m, const char *path, bd_error *err) { return bd_fail(err, BD_ERR_UNSUPPORTED, "not yet"); }
int params_write(const model *m, const char *path, bd_error *err) { return BD_ERR_UNSUPPORTED; }
int params_import_table2(model *m, const char *path, bd_error *err) { return bd_fail(err, BD_ERR_UNSUPPORTED, "not yet"); }
