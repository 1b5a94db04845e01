/* results.c - the shared table of results (see results.h). */
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli_report.h"
#include "export.h"
#include "objective.h"
#include "poles.h"
#include "residual.h"
#include "fitprob.h"
#include "options.h"
#include "results.h"
#include "util.h"

/* What a row is made from: the command, its outcome, and the model's
 * J, criteria and poles against the session's data. */
typedef struct row_ctx {
	session *s;
	const cmd_outcome *out;
	char cmdline[512], when[40];
	objective_result r;
	int have_j;
	residual_ic ic;
	int have_ic;
	poles_report *pr;
	int have_poles;
	int objective;		/* the objective minimised, auto resolved */
} row_ctx;

typedef void put_fn(export_table *t, const row_ctx *c, const char *name);

static void
put_time(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, c->when);
}

static void
put_script(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, c->s->script);
}

static void
put_line(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_num(t, (double)c->s->line);
}

static void
put_command(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, c->cmdline);
}

static void
put_data(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, c->s->data->path);
}

static void
put_model(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, S_MODEL(c->s)->name);
}

/* The seed the command ran with (fit, ga, diagnose); empty for refine. */
static void
put_seed(export_table *t, const row_ctx *c, const char *name)
{
	char seed[32];

	(void)name;
	snprintf(seed, sizeof seed, "%lu", c->out->seed);
	export_text(t, c->out->seeded ? seed : NULL);
}

static void
put_objective(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, cmd_objective_names[c->objective]);
}

/* The value minimised, in the objective's own units: chi2 in noise
 * units under noise and weighted, eq. 22 under global, the plain sum
 * of the J_i under sum. */
static void
put_objective_value(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	if (c->objective == FIT_OBJ_GLOBAL)
		export_num(t, c->have_j ? c->r.global : NAN);
	else if (c->objective == FIT_OBJ_SUM)
		export_num(t, c->have_j ? c->r.total : NAN);
	else
		export_num(t, c->have_ic ? c->ic.chi2 : NAN);
}

static void
put_constraint(export_table *t, const row_ctx *c, const char *name)
{
	char constraint[32];

	(void)name;
	options_text(options_find(options_session, "constrain"), c->s, 17,
	    constraint, sizeof constraint);
	export_text(t, constraint);
}

/* J of the channel the column names. */
static void
put_channel(export_table *t, const row_ctx *c, const char *name)
{
	int ch = 0;

	while (ch < CH_COUNT - 1 && strcmp(channel_name(ch), name) != 0)
		ch++;
	export_num(t, c->have_j && c->r.have[ch] ? c->r.J[ch] : NAN);
}

/* The sum of J over the channels of one quantity (J_stht, J_apms),
 * which share a unit; empty when the data have none of them. */
static void
put_quantity(export_table *t, const row_ctx *c, const char *name)
{
	double sum = 0.0;
	int ch, any = 0;

	for (ch = 0; ch < CH_COUNT && c->have_j; ch++)
		if (c->r.have[ch] && strncmp(channel_name(ch), name + 2, 4) == 0) {
			sum += c->r.J[ch];
			any = 1;
		}
	export_num(t, any ? sum : NAN);
}

static void
put_aicc(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_num(t, c->have_ic ? c->ic.aicc : NAN);
}

static void
put_stable(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, !c->have_poles ? NULL : c->pr->stable ? "yes" : "no");
}

static void
put_passive(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, !c->have_poles ? NULL : c->pr->passive ? "yes" : "no");
}

/* A run stopped by SIGINT is not a finished result: its row says so
 * where a diagnose's verdict goes. */
static void
put_verdict(export_table *t, const row_ctx *c, const char *name)
{
	(void)name;
	export_text(t, c->s->interrupt_used ? "interrupted" :
	    c->out->verdict);
}

/* The value the command recorded under the column's name
 * (cmd_outcome_key), or an empty field. */
static void
put_key(export_table *t, const row_ctx *c, const char *name)
{
	export_text(t, c->s->interrupt_used ? NULL :
	    cmd_outcome_get(c->out, name));
}

/* The columns, in order.  Adding one is a line here: a value a command
 * records with cmd_outcome_key takes put_key. */
static const struct column {
	const char *name;
	put_fn *put;
} columns[] = {
	{ "time", put_time },
	{ "script", put_script },
	{ "line", put_line },
	{ "command", put_command },
	{ "data", put_data },
	{ "model", put_model },
	{ "seed", put_seed },
	{ "objective", put_objective },
	{ "objective_value", put_objective_value },
	{ "constraint", put_constraint },
	{ "stht_x", put_channel },
	{ "stht_y", put_channel },
	{ "stht_z", put_channel },
	{ "apms_x", put_channel },
	{ "apms_y", put_channel },
	{ "apms_z", put_channel },
	{ "J_stht", put_quantity },
	{ "J_apms", put_quantity },
	{ "aicc", put_aicc },
	{ "stable", put_stable },
	{ "passive", put_passive },
	{ "verdict", put_verdict },
	/* the verdict's key values (cmd_diag.c) */
	{ "attach", put_key },
	{ "freq_hz", put_key },
	{ "axis", put_key },
	{ "mass_kg", put_key },
	{ "channel", put_key },
	{ "conn", put_key },
	{ "axes", put_key },
	{ "delta_aicc", put_key },
	{ "delta_bic", put_key },
	{ "cv_gain", put_key },
	/* a rotation's (cmd_diag.c) */
	{ "segment", put_key },
	{ "tilt", put_key },
	/* diagnose confidence=B (cmd_diag_report.c) */
	{ "same_cause", put_key },
	{ "freq_hz_ci", put_key },
	{ "mass_kg_ci", put_key },
	{ "mass_factor_ci", put_key },
};
#define NCOLUMNS ((int)(sizeof columns / sizeof *columns))

const char *
results_column(int i)
{
	return i >= 0 && i < NCOLUMNS ? columns[i].name : NULL;
}

/* Fills c for the command of words w[0..n-1] and its outcome; returns
 * 0, or -1 out of memory. */
static int
row_init(row_ctx *c, session *s, int n, char **w, const cmd_outcome *out)
{
	const model *m = S_MODEL(s);
	response_ws *ws = response_alloc(m, s->data->n);
	time_t now = time(NULL);
	bd_error err;
	int i, k = 0;

	memset(c, 0, sizeof *c);
	c->s = s;
	c->out = out;
	if (ws == NULL || (c->pr = malloc(sizeof *c->pr)) == NULL) {
		response_free(ws);
		return -1;
	}
	c->have_j = objective_eval(m, NULL, s->data, s->jstar, &c->r,
	    ws) == BD_OK;
	response_free(ws);
	c->have_poles = poles_compute(m, NULL, c->pr, NULL) == BD_OK;
	c->objective = s->objective == FIT_OBJ_AUTO ?
	    fitprob_objective_auto(s->data) : s->objective;
	c->have_ic = residual_criteria(m, s->data, s->constraint,
	    s->objective, 0, &c->ic, &err) == BD_OK;
	strftime(c->when, sizeof c->when, "%Y-%m-%dT%H:%M:%S%z",
	    localtime(&now));
	for (i = 0; i < n && k < (int)sizeof c->cmdline - 1; i++)
		k += snprintf(c->cmdline + k, sizeof c->cmdline - k, "%s%s",
		    i ? " " : "", w[i]);
	if (k >= (int)sizeof c->cmdline - 1)	/* cut: say so */
		memcpy(c->cmdline + sizeof c->cmdline - 4, "...", 4);
	return 0;
}

/* Writes the row (and the header first when head) into a malloc'd
 * buffer; returns it with its length in *len, or NULL. */
static char *
make_row(session *s, int n, char **w, const cmd_outcome *out, char sep,
    int head, size_t *len)
{
	const char *names[NCOLUMNS];
	export_table t;
	row_ctx c;
	char *buf = NULL;
	FILE *fp;
	int i;

	if (row_init(&c, s, n, w, out) != 0) {
		free(c.pr);
		return NULL;
	}
	if ((fp = open_memstream(&buf, len)) == NULL) {
		free(c.pr);
		return NULL;
	}
	export_open_stream(&t, fp, sep);
	for (i = 0; i < NCOLUMNS; i++)
		names[i] = columns[i].name;
	if (head)
		export_header(&t, names, NCOLUMNS);
	for (i = 0; i < NCOLUMNS; i++)
		columns[i].put(&t, &c, columns[i].name);
	export_end_row(&t);
	free(c.pr);
	if (fclose(fp) != 0) {
		free(buf);
		return NULL;
	}
	return buf;
}

/* Opens the table at path for one append.  O_NONBLOCK makes a pipe with
 * no reader fail at once (ENXIO), not wait.  Only a regular file with a
 * write bit is taken: a pipe, a device or a directory would lose the
 * rows, and a read-only table is refused even for root, as every other
 * write of biodyn refuses one (util.h).  A missing file is created when
 * create is set.  Returns the descriptor, or -1 with err filled. */
static int
open_table(const char *path, int create, bd_error *err)
{
	struct stat st;
	int fd, e;

	if (path[0] == '\0') {
		bd_fail(err, BD_ERR_INVAL, "--results: the file name is empty");
		return -1;
	}
	fd = open(path, O_RDWR | O_APPEND | O_NONBLOCK | O_CLOEXEC |
	    (create ? O_CREAT : 0), 0666);
	if (fd < 0) {
		e = errno;
		bd_fail(err, BD_ERR_IO, "--results %s: %s", path, e == ENXIO ?
		    "a pipe that no process reads" : strerror(e));
		return -1;
	}
	if (fstat(fd, &st) != 0)
		bd_fail(err, BD_ERR_IO, "--results %s: %s", path,
		    strerror(errno));
	else if (!S_ISREG(st.st_mode))
		bd_fail(err, BD_ERR_INVAL, "--results %s: not a regular file "
		    "(a directory, a device or a pipe)", path);
	else if ((st.st_mode & 0222) == 0)
		bd_fail(err, BD_ERR_IO, "--results %s: read-only (mode %04o): "
		    "not appended to", path, (unsigned)(st.st_mode & 07777));
	else
		return fd;
	close(fd);
	return -1;
}

int
results_check(const char *path, bd_error *err)
{
	char *dir;
	size_t n;
	int fd = open_table(path, 0, err), ok;

	if (fd >= 0) {
		close(fd);
		return BD_OK;
	}
	if (path[0] == '\0')
		return BD_ERR_INVAL;
	if (errno == ENOENT) {
		/* Created at the first row: its folder must take it.  (Not
		 * created now, so a run with no row leaves no file.) */
		if ((dir = strdup(path)) == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "out of memory");
		ok = access(dirname(dir), W_OK | X_OK) == 0 ? 0 : errno;
		free(dir);
		if (ok == 0)
			return BD_OK;
		bd_fail(err, BD_ERR_IO, "--results %s: %s", path,
		    strerror(ok));
	}
	/* The words the recipes in share/examples look for. */
	n = strlen(err->msg);
	snprintf(err->msg + n, sizeof err->msg - n, "; no row written");
	return BD_ERR_IO;
}

/* Appends row (len bytes) to the table open on fd, whole or not at all:
 * under the lock, a table whose last byte is not a newline (a row cut
 * by a process killed while writing it) gets one first, so that the row
 * starts a line; a failed write is cut back to the size before it.
 * Returns 0, or -1 with errno set. */
static int
append_row(int fd, const char *row, size_t len, off_t size)
{
	char last = '\n';
	int e;

	if (size > 0 && pread(fd, &last, 1, size - 1) != 1)
		last = '\n';
	if ((last == '\n' || util_write_all(fd, "\n", 1) == 0) &&
	    util_write_all(fd, row, len) == 0)
		return 0;
	e = errno;
	while (ftruncate(fd, size) != 0 && errno == EINTR)
		;
	errno = e;
	return -1;
}

int
results_after(session *s, int n, char **w, const cmd_outcome *out, int rc)
{
	char *row = NULL;
	size_t len = 0;
	struct stat st;
	bd_error err;
	int fd, k = -1, e = 0;

	if (s->results == NULL || rc != CMD_OK || s->data == NULL)
		return CMD_OK;
	if ((fd = open_table(s->results, 1, &err)) < 0)
		return cmd_error(s, "%s; no row written", err.msg);
	/* The lock makes "empty, so write the header" and the row one step
	 * for every process that shares the file. */
	while (flock(fd, LOCK_EX) != 0 && errno == EINTR)
		;
	if (fstat(fd, &st) != 0)
		e = errno;
	else if ((row = make_row(s, n, w, out, export_separator(s->results),
	    st.st_size == 0, &len)) == NULL)
		e = ENOMEM;
	else if ((k = append_row(fd, row, len, st.st_size)) != 0)
		e = errno;
	/* close() reports a write that failed late (NFS): the row may be
	 * lost, and the command says so. */
	if (close(fd) != 0 && k == 0) {
		k = -1;
		e = errno;
	}
	free(row);
	if (k != 0)
		return cmd_error(s, "--results %s: %s; no row written",
		    s->results, strerror(e));
	s->results_cut |= s->interrupt_used;
	return CMD_OK;
}
