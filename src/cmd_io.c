/* cmd_io.c - placeholder. */
#include <stddef.h>
#include "cmd.h"
const cmd cmd_table_io[] = { { NULL } };
