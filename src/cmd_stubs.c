/* cmd_stubs.c - command tables of modules that have not landed yet. */
#include <stddef.h>

#include "cmd.h"

const cmd cmd_table_plot[] = { { NULL } };
const cmd cmd_table_tui[] = { { NULL } };
