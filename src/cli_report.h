/* cli_report.h - what the command modules share: the printers and
 * checks of eval, fit and report, the tables of report and compare,
 * selectors, scripts, and the words of objective and constrain.
 *
 * Below every cmd_*.c and above cmd.h's helpers (cli_report.c), so that
 * no command module calls another. */
#ifndef BIODYN_CLI_REPORT_H
#define BIODYN_CLI_REPORT_H

#include "cmd.h"

struct objective_result;
struct fit_uncertainty;
struct export_table;
struct table;
struct poles_report;

/* The channels t holds values of, one bit each (1u << ch). */
unsigned data_channels(const struct table *t);

/* The J lines of r: 'J CHANNEL' of each measured channel (eqs. 16-21),
 * 'J CHANNEL_phase' of each with phase (rad^2), 'J total' (the sum of
 * the J_i) and 'J global' (eq. 22) when known. */
void cmd_print_J(const struct objective_result *r);

/* Prints one line naming the coordinates of m that no connection reaches,
 * which r (poles.h) leaves out of its verdict: an axis when every
 * segment is free along it, SEGMENT.AXIS otherwise.  Prints nothing when
 * there are none. */
void cmd_print_unconstrained(const model *m, const struct poles_report *r);

/* After a fit: whether m is stable and passive (r from poles_compute),
 * its class and its slowest (or fastest-growing) mode, with a warning
 * when it is not stable.  A model with no growing mode that is not shown
 * stable is neutrally stable: its modes on the imaginary axis are named
 * (rigid-body at zero, undamped elsewhere), never "UNSTABLE". */
void cmd_print_verdict(session *s, const model *m,
    const struct poles_report *r);

/* Warns when the response of m at the data's frequencies is off by
 * more than a relative 1e-3 (where J's printed digits and the figures
 * feel it) from a long-double solve (response_check.h), naming the
 * worst frequency; 'eval check' reports smaller losses.  Returns 1 when it
 * warned, 0 otherwise (also without data). */
int cmd_check_accuracy(session *s, const model *m);
/* Warns when the model peaks between the data's measured frequencies
 * (response_peaks_check); returns 1 when it warned. */
int cmd_check_peaks(session *s, const model *m);

/* Tables for R and pandas that report and compare write with "to FILE"
 * (export.h has the format). */
/* report to FILE: quantity, unit, value, std_error: the fit's summary
 * (residuals, free variables, rank, condition, rss, aicc, bic), then one
 * row a variable (std_error empty where the data cannot determine it).
 * Prints "report: wrote FILE".  Returns CMD_OK or reports. */
int cmd_write_report(session *s, const struct fit_uncertainty *u,
    const char *path);
/* compare to FILE: opens the table and writes its header (model, J of
 * each measured channel of t, rss, aicc, bic, free). */
int cmd_compare_open(session *s, struct export_table *x, const char *path);
/* One model's row; r NULL for a model that cannot be evaluated (empty
 * numbers). */
void cmd_compare_row(struct export_table *x, const struct table *t,
    const char *name, const struct objective_result *r, double rss,
    double aicc, double bic, int nfree);
/* Commits the table and prints "compare: wrote FILE". */
int cmd_compare_commit(session *s, struct export_table *x, const char *path);

/* Resolves selector words into mask (m->np entries) for the current
 * model.  Reports the selector's error and returns -1, or returns the
 * number selected. */
int cmd_select(session *s, int nw, char **w, unsigned char *mask);

/* Runs the commands of the script at path in s through s->run_script,
 * as batch mode does.  Returns CMD_OK, or CMD_FAIL after the error that
 * stopped it. */
int cmd_source(session *s, const char *path);

/* Words of the objective and constrain commands, by enum value. */
extern const char *const cmd_objective_names[];
extern const char *const cmd_constraint_names[];

struct fit_options;
/* fit from=start (enum fit_from): puts every free entry of m at its
 * start value.  Returns whether the current values were another point
 * (a warm start under from=current). */
int cmd_fit_from(model *m, int from);
/* Whether the fit o asks for can hold on m and the session's data: a
 * stability penalty needs some damping (a C entry free or not zero), and
 * resolved two measured frequencies.  Says why not (an error) and
 * returns CMD_FAIL, instead of fitting a penalty that cannot reach 0. */
int cmd_check_constraint(session *s, const model *m,
    const struct fit_options *o);

#endif
