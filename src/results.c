/* results.c - the shared table of results (see results.h). */
#include <errno.h>
#include <fcntl.h>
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

const char *const results_columns[] = {
	"time", "script", "line", "command", "data", "model", "seed",
	"objective", "constraint", "stht_x", "stht_y", "stht_z", "apms_x",
	"apms_y", "apms_z", "J_total", "stable", "passive", "verdict", NULL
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
	export_text(&t, out->verdict);
	export_end_row(&t);
	free(pr);
	response_free(ws);
	if (fclose(fp) != 0) {
		free(buf);
		return NULL;
	}
	return buf;
}

void
results_after(session *s, int n, char **w, const cmd_outcome *out, int rc)
{
	char *row = NULL;
	size_t len = 0;
	struct stat st;
	ssize_t k = -1;
	int fd, e = 0;

	if (s->results == NULL || rc != CMD_OK || s->data == NULL)
		return;
	fd = open(s->results, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
	if (fd < 0) {
		cmd_warn(s, "--results %s: %s; no row written", s->results,
		    strerror(errno));
		return;
	}
	/* The lock makes "empty, so write the header" and the row one step
	 * for every process that shares the file. */
	while (flock(fd, LOCK_EX) != 0 && errno == EINTR)
		;
	if (fstat(fd, &st) == 0 && (row = make_row(s, n, w, out,
	    export_separator(s->results), st.st_size == 0, &len)) != NULL) {
		k = write(fd, row, len);
		e = errno;
	}
	flock(fd, LOCK_UN);
	if (close(fd) != 0 && k >= 0) {
		k = -1;
		e = errno;
	}
	if (row == NULL)
		cmd_warn(s, "--results %s: out of memory; no row written",
		    s->results);
	else if (k != (ssize_t)len)
		cmd_warn(s, "--results %s: %s", s->results, k < 0 ?
		    strerror(e) : "short write: the row is cut");
	free(row);
}
