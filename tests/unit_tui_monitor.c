/* unit_tui_monitor.c - the batch progress lines of the run monitor. */
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "session.h"
#include "tap.h"
#include "tui_monitor.h"

static char path[] = "/tmp/biodyn-mon.XXXXXX";

/* Runs a monitor over steps 0..total with best = 1 / (1 + step) and
 * 0.1 s a step, stderr sent to the file; returns what was printed. */
static char *
run(int quiet, long total, long steps)
{
	static char buf[4096];
	session s;
	tui_monitor *mon;
	monitor_state st;
	int fd, saved;
	long i;
	ssize_t n;

	memset(&s, 0, sizeof s);
	s.quiet = quiet;
	fflush(stderr);
	saved = dup(2);
	fd = open(path, O_RDWR | O_TRUNC);
	dup2(fd, 2);
	mon = tui_monitor_open(&s, "ga", total);
	memset(&st, 0, sizeof st);
	st.have[CH_STHT_Z] = 1;
	for (i = 0; i <= steps; i++) {
		st.step = i;
		st.best = 1.0 / (1.0 + i);
		st.J[CH_STHT_Z] = st.best;
		st.elapsed = 0.1 * i;
		tui_monitor_update(mon, &st);
	}
	tui_monitor_close(mon, "ga: finished");
	fflush(stderr);
	dup2(saved, 2);
	close(saved);
	lseek(fd, 0, SEEK_SET);
	n = read(fd, buf, sizeof buf - 1);
	buf[n > 0 ? n : 0] = '\0';
	close(fd);
	return buf;
}

static int
count_lines(const char *s)
{
	int n = 0;

	for (; *s; s++)
		n += *s == '\n';
	return n;
}

int
main(void)
{
	char *out;
	int fd = mkstemp(path);

	close(fd);
	out = run(0, 100, 100);
	tap_ok(count_lines(out) == 6, "batch: 0, 25, 50, 75 %%, done and the "
	    "final line (%d lines)", count_lines(out));
	tap_ok(strstr(out, "ga:   0% step 0/100") != NULL, "0 %% line");
	/* step 50: best 1/51 = 0.0196, 5 s spent, 5 s left at that pace */
	tap_ok(strstr(out, "ga:  50% step 50/100 best 19.6m elapsed 5s "
	    "left 5s\n") != NULL, "50 %% line: step, best, elapsed, left");
	tap_ok(strstr(out, "ga: done step 100/100 best 9.90m") != NULL,
	    "done line with the last best");
	tap_ok(strstr(out, "ga: finished\n") != NULL, "final line");
	if (!tap_ok(strstr(out, "ga:  75%") != NULL, "75 %% line"))
		printf("# %s", out);

	out = run(1, 100, 100);
	tap_ok(out[0] == '\0', "--quiet prints nothing");

	out = run(0, 8, 8);
	tap_ok(count_lines(out) == 6, "short runs still give one line a "
	    "quarter (%d)", count_lines(out));

	out = run(0, 0, 50);
	tap_ok(count_lines(out) == 3 && strstr(out, "left") == NULL,
	    "unknown total: a first line, done, final; no time left");
	tap_ok(strstr(out, "step 50 best 19.6m") != NULL, "done names the step");
	unlink(path);
	return tap_done();
}
