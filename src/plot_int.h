/* plot_int.h - what the files of the plot module (plot_gnuplot.c,
 * plot_check.c, plot_run.c) share and plot.h does not publish. */
#ifndef BIODYN_PLOT_INT_H
#define BIODYN_PLOT_INT_H

#include <stdio.h>

#include "plot.h"
#include "status.h"

#define NOT_FOUND_HINT "gnuplot not found (install the Debian package " \
	"gnuplot-nox, or set BIODYN_GNUPLOT)"

/* Checks a whole figure: layout, strings, series, ranges.  Returns
 * BD_OK or BD_ERR_INVAL with a message. */
int plot_check_figure(const plot_figure *fig, bd_error *err);

/* Checks the options.  Returns BD_OK or BD_ERR_INVAL with a message. */
int plot_check_options(const plot_options *o, bd_error *err);

/* Writes a file name as a quoted string that gnuplot opens as a plain
 * file: a relative name gets "./" in front, so that gnuplot never reads
 * it as a pipe ("<cmd", "|cmd") or a pseudo-file ("-", "+"). */
void plot_quote_path(FILE *f, const char *path);

#endif
