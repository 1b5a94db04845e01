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

/* The range and J_i* of the current set before a range= (below). */
typedef struct cmd_data_saved {
	int set;		/* 0: range= was not given */
	double lo, hi;
	double jstar[CH_COUNT];
} cmd_data_saved;

/* Takes a "range=LO:HI" word of argv[1..*argc) (fit, ga, refine) and
 * sets the current set's range as the range command does: what is
 * fitted is what report, compare and diagnose count afterwards.  What it
 * was goes into *was.  Returns argv when there is none, else a malloc'd
 * copy of argv without it (*argc one less; the caller frees it); or
 * reports a bad range, missing data or no memory and returns NULL with
 * the range as it was. */
char **cmd_data_take_range(session *s, int *argc, char **argv,
    cmd_data_saved *was);

/* Puts back what cmd_data_take_range changed, for a command that failed
 * (nothing when it changed nothing). */
void cmd_data_restore(session *s, const cmd_data_saved *was);

#endif
