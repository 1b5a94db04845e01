/* table.c - placeholder until the module lands. */
#include "table.h"
#include <stdlib.h>
table *table_alloc(int n) { return NULL; }
int table_add_column(table *t, int ch, int with_sd) { return BD_ERR_UNSUPPORTED; }
table *table_copy(const table *t) { return NULL; }
void table_free(table *t) { }
int table_read(const char *path, table **out, bd_error *err) { return bd_fail(err, BD_ERR_UNSUPPORTED, "not yet"); }
int table_write(const char *path, const table *t, bd_error *err) { return BD_ERR_UNSUPPORTED; }
int table_count(const table *t, int ch) { return 0; }
