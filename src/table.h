/* table.h - measured data tables (DESIGN.md section 3).
 *
 * A header row names the columns: freq_hz, then any of stht_x ... apms_z,
 * and optionally <col>_sd for a standard deviation, <col>_phase for the
 * phase of the complex response H(j 2 pi f) in degrees (negative for a
 * lag; any finite value, unwrapped or not) and <col>_phase_sd for its
 * standard deviation in degrees (at most 180).  A phase needs its modulus
 * column, and a phase value its modulus in the same row.  Fields are
 * separated by tabs, commas or spaces; '#' starts a comment; "nan" or an
 * empty field is a missing value.  Frequencies are positive, at most
 * TABLE_FREQ_MAX and strictly increasing.  A phase is at most
 * TABLE_PHASE_MAX degrees from 0 (beyond, a double cannot wrap it).  An
 * sd beside a measured value is at least TABLE_SD_MIN (its weight 1/sd^2
 * must be finite); a missing one (nan) is allowed. */
#ifndef BIODYN_TABLE_H
#define BIODYN_TABLE_H

#include "model.h"

#define TABLE_FREQ_MAX 1e6	/* Hz */
#define TABLE_PHASE_MAX 1e6	/* degrees */
#define TABLE_SD_MIN 1e-100

typedef struct table {
	int n;			/* rows */
	double *freq;		/* Hz */
	double *val[CH_COUNT];	/* NULL when the column is absent; NAN missing */
	double *sd[CH_COUNT];	/* NULL when absent */
	double *ph[CH_COUNT];	/* phase, degrees; NULL when absent */
	double *ph_sd[CH_COUNT];	/* its sd, degrees; NULL when absent */
	char *path;		/* where it was read from, or NULL */
} table;

/* Allocates a table of n rows with no channel columns. */
table *table_alloc(int n);
/* Adds a value (and, if with_sd, an sd) column for channel ch, filled
 * with NAN. */
int table_add_column(table *t, int ch, int with_sd);
/* Adds a phase column (and, if with_sd, its sd) for channel ch, filled
 * with NAN. */
int table_add_phase(table *t, int ch, int with_sd);
table *table_copy(const table *t);
void table_free(table *t);

/* Reads a table.  On success *out owns a new table.  On failure returns a
 * negative status, leaves *out untouched and writes "FILE:LINE:COLUMN:
 * message" to err. */
int table_read(const char *path, table **out, bd_error *err);

/* Writes t atomically with a header row, tab-separated. */
int table_write(const char *path, const table *t, bd_error *err);

/* Number of non-missing values in channel ch (0 when absent). */
int table_count(const table *t, int ch);
/* Number of non-missing phase values of channel ch (0 when absent). */
int table_count_phase(const table *t, int ch);
/* Whether any channel of t has a phase value. */
int table_has_phase(const table *t);

#endif
