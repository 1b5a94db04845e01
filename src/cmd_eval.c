/* cmd_eval.c - placeholder. */
#include <stddef.h>
#include "cmd.h"
const cmd cmd_table_eval[] = { { NULL } };
