/* export.h - machine-readable tables for R, pandas and spreadsheets.
 *
 * A table is a header row of column names, then rows of fields, and
 * nothing else: no comment lines, so that R's read.csv and read.delim
 * and pandas' read_csv read it without options.  The file's extension
 * picks the separator: ".csv" commas, anything else (".tsv", ".txt")
 * tabs.  A missing number is an empty field, which R reads as NA,
 * pandas as NaN and biodyn's data reader as a missing value.  Text
 * fields with the separator, a quote, a tab or line end, or leading or
 * trailing space are quoted the CSV way ("a ""b""").  The file is written to a
 * temporary file and renamed into place on commit (util.h). */
#ifndef BIODYN_EXPORT_H
#define BIODYN_EXPORT_H

#include <stdio.h>

#include "status.h"
#include "util.h"

typedef struct export_table {
	atomic_file af;
	char sep;		/* ',' or '\t' */
	int field;		/* fields written in the current row */
} export_table;

/* The separator a file name asks for: ',' for .csv, else '\t'. */
char export_separator(const char *path);

/* Opens path for a table.  Returns BD_OK or fills err (naming path). */
int export_open(export_table *t, const char *path, bd_error *err);

/* Sets t up to write rows to fp (which the caller closes) with sep;
 * export_commit and export_abort are not for such a table. */
void export_open_stream(export_table *t, FILE *fp, char sep);

/* Appends a text field (NULL or "" for an empty one) to the row. */
void export_text(export_table *t, const char *s);

/* Appends a number with ten significant digits; NaN and infinities give
 * an empty field. */
void export_num(export_table *t, double v);

/* Ends the row. */
void export_end_row(export_table *t);

/* Writes the header: n names, then ends the row. */
void export_header(export_table *t, const char *const *names, int n);

/* Commits the file (returns BD_OK, or BD_ERR_IO naming it) or discards
 * it.  Either frees the handle. */
int export_commit(export_table *t, bd_error *err);
void export_abort(export_table *t);

#endif
