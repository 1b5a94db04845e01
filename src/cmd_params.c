/* cmd_params.c - placeholder. */
#include <stddef.h>
#include "cmd.h"
const cmd cmd_table_params[] = { { NULL } };
