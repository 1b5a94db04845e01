/* cmd_data.h - data sets by name at the command line: what load, use,
 * show and fit ask of them (the data, mask, unmask and range commands
 * are in cmd_table_data, cmd.h). */
#ifndef BIODYN_CMD_DATA_H
#define BIODYN_CMD_DATA_H

#include "cmd.h"

/* load data [NAME=]FILE: reads FILE as the set NAME, added and made
 * current; without NAME, FILE replaces the current set (or is the first)
 * and names it after the file.  A bad name, a name taken, or a bad file
 * is reported and the session stays as it was.  A word before '=' that
 * holds a '/' is part of FILE. */
int cmd_data_load(session *s, const char *arg);

/* use data NAME: makes the set NAME current. */
int cmd_data_use(session *s, const char *name);

/* show data: the current set's table as read, each row with what the
 * mask and the range leave out of it. */
int cmd_data_show(session *s);

/* Takes a "range=LO:HI" word of argv[1..*argc) (fit, ga, refine) and
 * sets the current set's range as the range command does: what is
 * fitted is what report, compare and diagnose count afterwards.  Returns
 * argv when there is none, else a malloc'd copy of argv without it
 * (*argc one less; the caller frees it); or reports a bad range, missing
 * data or no memory and returns NULL with the range as it was. */
char **cmd_data_take_range(session *s, int *argc, char **argv);

#endif
