/* unit_tui_monitor.c - the batch progress lines of the run monitor. */
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "session.h"
#include "tap.h"
#include "tui_monitor.h"

static char path[] = "/tmp/biodyn-mon.XXXXXX";

/* Sends stderr to the file at path until capture_end, which returns
 * what was written there. */
static int capture_fd, capture_saved;

static void
capture_begin(void)
{
	fflush(stderr);
	capture_saved = dup(2);
	capture_fd = open(path, O_RDWR | O_TRUNC);
	dup2(capture_fd, 2);
}

static char *
capture_end(void)
{
	static char buf[8192];
	ssize_t n;

	fflush(stderr);
	dup2(capture_saved, 2);
	close(capture_saved);
	lseek(capture_fd, 0, SEEK_SET);
	n = read(capture_fd, buf, sizeof buf - 1);
	buf[n > 0 ? n : 0] = '\0';
	close(capture_fd);
	return buf;
}

/* Runs a monitor over steps 0..total with best = 1 / (1 + step) and
 * 0.1 s a step, stderr sent to the file; returns what was printed. */
static char *
run(int quiet, long total, long steps)
{
	session s;
	tui_monitor *mon;
	monitor_state st;
	long i;

	memset(&s, 0, sizeof s);
	s.quiet = quiet;
	capture_begin();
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
	return capture_end();
}

static int
count_lines(const char *s)
{
	int n = 0;

	for (; *s; s++)
		n += *s == '\n';
	return n;
}

/* A fit of 3 starts (GA 10 generations, refine 10 iterations each) and a
 * final refinement of up to 20: 1 s a generation, 0.5 s an iteration.
 * Returns what the batch monitor printed. */
static char *
run_plan(void)
{
	monitor_plan plan = tui_monitor_plan_of("fit", 3, 10, 10, 20);
	session s;
	tui_monitor *mon;
	monitor_state st;
	double t = 0;
	int k, i;

	memset(&s, 0, sizeof s);
	capture_begin();
	mon = tui_monitor_open(&s, "run", 0);
	tui_monitor_set_plan(mon, &plan);
	memset(&st, 0, sizeof st);
	st.best = 10;
	for (k = 0; k < 3; k++) {
		for (i = 0; i <= 10; i++, t += 1) {	/* ga */
			st.stage = "ga";
			st.total = 10;
			st.step = i;
			st.elapsed = t;
			tui_monitor_update(mon, &st);
		}
		for (i = 0; i <= 10; i++, t += 0.5) {	/* refine */
			st.stage = "refine";
			st.total = 10;
			st.step = i;
			st.best = 1.0 / (k + 2);
			st.elapsed = t;
			tui_monitor_update(mon, &st);
		}
	}
	for (i = 0; i <= 8; i++, t += 0.5) {
		st.step = i;
		st.total = 20;
		st.elapsed = t;
		tui_monitor_update(mon, &st);
	}
	tui_monitor_close(mon, NULL);
	return capture_end();
}

/* Feeds mon the steps 0..last of a stage of total steps (0: unknown),
 * at best, one a second from *t on. */
static void
feed(tui_monitor *mon, const char *stage, long total, long last,
    double best, double *t)
{
	monitor_state st;
	long i;

	memset(&st, 0, sizeof st);
	st.stage = stage;
	st.total = total;
	st.best = best;
	for (i = 0; i <= last; i++, *t += 1) {
		st.step = total > 0 ? i : last;
		st.elapsed = *t;
		tui_monitor_update(mon, &st);
	}
}

/* An anytime fit (budget= alone): two starts whose second GA begins
 * worse than the first start's best, then the final refinement, which
 * comes right after the "starts" stage.  A line every 10 s (1 s a
 * step).  Returns what the batch monitor printed. */
static char *
run_anytime(void)
{
	monitor_plan plan = tui_monitor_plan_of("fit", 0, 10, 10, 20);
	session s;
	tui_monitor *mon;
	double t = 0;

	memset(&s, 0, sizeof s);
	capture_begin();
	mon = tui_monitor_open(&s, "run", 0);
	tui_monitor_set_plan(mon, &plan);
	feed(mon, "ga", 10, 10, 10, &t);
	feed(mon, "refine", 10, 10, 0.5, &t);
	feed(mon, "starts", 0, 0, 0.5, &t);
	feed(mon, "ga", 10, 10, 8, &t);
	feed(mon, "refine", 10, 10, 0.4, &t);
	feed(mon, "starts", 0, 0, 0.4, &t);
	feed(mon, "refine", 20, 15, 0.3, &t);
	tui_monitor_close(mon, NULL);
	return capture_end();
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
	tap_ok(strstr(out, "ga:  50% step 50/100 best 0.0196078 elapsed 5s "
	    "left 5s\n") != NULL, "50 %% line: step, best in plain digits, "
	    "elapsed, left");
	tap_ok(strstr(out, "ga: done step 100/100 best 0.00990099") != NULL,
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
	tap_ok(strstr(out, "step 50 best 0.0196078") != NULL,
	    "done names the step");
	/* A planned fit: where it is and the time left over the whole
	 * run.  A line comes every 10 s of the run.  At 20.5 s the run is in
	 * start 2's GA at step 4: 6 generations (6 s) and 10 iterations
	 * (5 s) of start 2 and all of start 3 (15 s) are left, 26 s, with
	 * at most 20 iterations (10 s) of final refinement after them. */
	out = run_plan();
	tap_ok(strstr(out, "fit: start 1 of 3, ga step 0/10 best 10 elapsed "
	    "0s left ?\n") != NULL, "the first line: start 1 of 3, time left "
	    "unknown yet");
	tap_ok(strstr(out, "fit: start 1 of 3, ga step 10/10 best 10 elapsed "
	    "10s left >= 20s + final refinement <= ?\n") != NULL,
	    "before a refinement has run, the GA's pace gives a lower bound");
	{
		const char *l = strstr(out, "fit: start 2 of 3, ga step 4/10 "
		    "best 0.5 elapsed 20s left ~");
		int left = 0, final = 0, ok;

		ok = l != NULL && sscanf(strchr(l, '~'), "~%ds + final "
		    "refinement <= %ds", &left, &final) == 2;
		tap_ok(ok && left >= 24 && left <= 31 && final >= 9 &&
		    final <= 13,
		    "start 2 of 3, its stage and step, and the time left over "
		    "the whole run: ~%ds (26 s) + <= %ds (10 s)", left, final);
	}
	tap_ok(strstr(out, "fit: start 3 of 3, ga step") != NULL,
	    "start 3 of 3");
	tap_ok(strstr(out, "fit: done final refinement, step 8/20 best "
	    "0.25 elapsed 54s left <= ") != NULL,
	    "the final refinement and what it may still take");
	if (tap_failed > 0)
		printf("# %s", out);

	/* Under budget= each stage is labelled, and best never rises. */
	out = run_anytime();
	tap_ok(strstr(out, "fit: start 1 (as many as the budget allows), ga "
	    "step 0/10 best 10 ") != NULL, "anytime: start 1, in its ga");
	tap_ok(strstr(out, "fit: start 2 (as many as the budget allows), ga "
	    "step") != NULL, "anytime: start 2, in its ga");
	tap_ok(strstr(out, "fit: start 2 (as many as the budget allows), ga "
	    "step 7/10 best 0.5 ") != NULL && strstr(out, "best 8") == NULL,
	    "... with the best of the run (0.5), not its own (8)");
	tap_ok(strstr(out, "fit: final refinement, step") != NULL &&
	    strstr(out, "final refinement, step") > strstr(out, "start 2 ("),
	    "the final refinement only after the starts");
	tap_ok(strstr(out, "left until the budget is spent + final "
	    "refinement") != NULL, "the time left: the budget, then the "
	    "final refinement");
	if (tap_failed > 0)
		printf("# %s", out);
	unlink(path);
	return tap_done();
}
