/* cmd_diag_report.h - what diagnose prints of the model as given (its
 * residuals and physical checks), of how sure its verdict is
 * (confidence=B) and of a base with more free entries than the data
 * determine.  The front end's side of diag_report, diag_confidence and
 * diag_base_flex (diagnose.h). */
#ifndef BIODYN_CMD_DIAG_REPORT_H
#define BIODYN_CMD_DIAG_REPORT_H

#include <stddef.h>

#include "cmd.h"
#include "diagnose.h"

/* The residuals of the model as given, per channel: noise, chi2/n, the
 * runs test, the autocorrelation, features, trend, low frequency. */
void diag_print_residuals(const diag_report *r);

/* The physical checks of m as given: poles, mass, bounds, the
 * unidentifiable directions. */
void diag_print_checks(const diag_report *r, const model *m);

/* The lines before the verdict: in how many resamples the same cause
 * won, the rival's share, and the 95 % interval of each key value.
 * Prints nothing when cf is NULL or asked for no resamples. */
void diag_conf_print(const diag_report *r, const diag_conf *cf);

/* The verdict line's part: " same_cause=S/N" and " KEY_ci=LO..HI" for
 * each key value.  Nothing when cf is NULL or asked for none. */
void diag_conf_verdict(const diag_conf *cf);

/* Puts the same into s's --results row (cmd_outcome's conf columns). */
void diag_conf_outcome(session *s, const diag_conf *cf);

/* On a flexible base (diag_base_flex): says so at the start ("N free
 * entries; M directions undetermined"), and writes into note the line
 * before the diagonal base's verdict that says it is the one to read. */
void diag_flex_print(const diag_flex *fx, char *note, size_t size);

/* The fitted candidates, one line each with its dAICc, dBIC, CV gain and
 * change of chi2 per channel, then what it found. */
void diag_print_candidates(const diag_report *r);

/* The verdict's lines, the last begun by vname (which may hold lines of
 * its own before it), with cf's confidence; the verdict's key values go
 * to the --results row too.  An interrupted diagnosis names the best
 * candidate it had and says it was cut. */
void diag_print_verdict(session *s, const diag_report *r, const model *base,
    int interrupted, const diag_conf *cf, const char *vname);

#endif
