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
#include "fitprob.h"
#include "options.h"
#include "results.h"
#include "util.h"

const char *const results_columns[] = {
	"time", "script", "line", "command", "data", "model", "seed",
	"objective", "constraint", "stht_x", "stht_y", "stht_z", "apms_x",
	"apms_y", "apms_z", "J_total", "stable", "passive", "same_cause",
	"freq_hz_ci", "mass_kg_ci", "mass_factor_ci", "verdict", NULL
};

/* Writes the row (and the header first when head) into a malloc'd
 * buffer; returns it with its length in *len, or NULL. */
static char *
make_row(session *s, int n, char **w, const cmd_outcome *out, char sep,
    int head, size_t *len)
{
	const model *m = S_MODEL(s);
	objective_result r;
	poles_report *pr = malloc(sizeof *pr);
	response_ws *ws = response_alloc(m, s->data->n);
	export_table t;
	char *buf = NULL, cmdline[512], seed[32], when[40], constraint[32];
	FILE *fp = open_memstream(&buf, len);
	time_t now = time(NULL);
	int ch, i, k = 0, have_poles, have_j;

	if (fp == NULL || pr == NULL || ws == NULL) {
		if (fp != NULL)
			fclose(fp);
		free(buf);
		free(pr);
		response_free(ws);
		return NULL;
	}
	have_j = objective_eval(m, NULL, s->data, s->jstar, &r, ws) == BD_OK;
	have_poles = poles_compute(m, NULL, pr, NULL) == BD_OK;
	strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S%z", localtime(&now));
	for (i = 0; i < n && k < (int)sizeof cmdline - 1; i++)
		k += snprintf(cmdline + k, sizeof cmdline - k, "%s%s",
		    i ? " " : "", w[i]);
	if (k >= (int)sizeof cmdline - 1)	/* cut: say so */
		memcpy(cmdline + sizeof cmdline - 4, "...", 4);
	seed[0] = '\0';
	if (out->seeded)
		snprintf(seed, sizeof seed, "%lu", out->seed);
	export_open_stream(&t, fp, sep);
	if (head)
		export_header(&t, results_columns,
		    (int)(sizeof results_columns / sizeof *results_columns) - 1);
	export_text(&t, when);
	export_text(&t, s->script);
	export_num(&t, (double)s->line);
	export_text(&t, cmdline);
	export_text(&t, s->data->path);
	export_text(&t, m->name);
	export_text(&t, seed);
	/* the objective minimised: auto as resolved for these data */
	export_text(&t, cmd_objective_names[s->objective == FIT_OBJ_AUTO &&
	    s->data != NULL ? fitprob_objective_auto(s->data) :
	    s->objective]);
	options_text(options_find(options_session, "constrain"), s, 17,
	    constraint, sizeof constraint);
	export_text(&t, constraint);
	for (ch = 0; ch < CH_COUNT; ch++)
		export_num(&t, have_j && r.have[ch] ? r.J[ch] : NAN);
	export_num(&t, have_j ? r.total : NAN);
	export_text(&t, !have_poles ? NULL : pr->stable ? "yes" : "no");
	export_text(&t, !have_poles ? NULL : pr->passive ? "yes" : "no");
	/* diagnose confidence=B: its share and intervals, else empty */
	export_num(&t, out->conf ? out->same_cause : NAN);
	for (i = 0; i < CMD_OUTCOME_CI; i++)
		export_text(&t, out->ci[i][0] != '\0' ? out->ci[i] : NULL);
	/* A run stopped by SIGINT is not a finished result: its row says
	 * so where a diagnose's verdict goes. */
	export_text(&t, s->interrupt_used ? "interrupted" : out->verdict);
	export_end_row(&t);
	free(pr);
	response_free(ws);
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
