/* tui_monitor.c - a live view of a long run: full screen or progress
 * lines. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <curses.h>

#include "tui_fmt.h"
#include "tui_monitor.h"
#include "tui_screen.h"
#include "util.h"

#define TRACE_MAX 2048	/* points of the convergence trace kept */

struct tui_monitor {
	int screen;		/* 1: full screen, 0: lines on stderr */
	int quiet;
	char what[32];
	long total;
	int next_quarter;	/* batch: next milestone, 0..4 */
	double last_print;	/* batch, unknown total: time of last line */
	double last_draw;	/* screen: time of the last redraw */
	monitor_state last;
	int have_last;
	long tstep[TRACE_MAX];	/* the trace: (step, best) */
	double tbest[TRACE_MAX];
	int ntrace, stride, skipped;
};

tui_monitor *
tui_monitor_open(session *s, const char *what, long total_steps)
{
	tui_monitor *mon = calloc(1, sizeof *mon);
	bd_error err;

	if (mon == NULL)
		return NULL;
	snprintf(mon->what, sizeof mon->what, "%s", what);
	mon->total = total_steps;
	mon->quiet = s->quiet;
	mon->stride = 1;
	mon->last_print = util_now();
	if (s->interactive && tui_screen_open(&err) == BD_OK)
		mon->screen = 1;
	return mon;
}

/* Keeps (step, best) on the trace; when full, keeps every other point
 * and takes new ones half as often. */
static void
trace_add(tui_monitor *mon, const monitor_state *st)
{
	int i;

	if (mon->ntrace > 0 && ++mon->skipped < mon->stride &&
	    st->best >= mon->tbest[mon->ntrace - 1])
		return;
	mon->skipped = 0;
	if (mon->ntrace == TRACE_MAX) {
		for (i = 0; i < TRACE_MAX / 2; i++) {
			mon->tstep[i] = mon->tstep[2 * i + 1];
			mon->tbest[i] = mon->tbest[2 * i + 1];
		}
		mon->ntrace = TRACE_MAX / 2;
		mon->stride *= 2;
	}
	mon->tstep[mon->ntrace] = st->step;
	mon->tbest[mon->ntrace] = st->best;
	mon->ntrace++;
}

static void
fmt_time(double sec, char *buf, size_t size)
{
	if (!isfinite(sec) || sec < 0)
		snprintf(buf, size, "?");
	else if (sec < 60)
		snprintf(buf, size, "%.0fs", sec);
	else if (sec < 3600)
		snprintf(buf, size, "%dm%02ds", (int)sec / 60, (int)sec % 60);
	else
		snprintf(buf, size, "%dh%02dm", (int)sec / 3600,
		    (int)sec % 3600 / 60);
}

/* Seconds left, from the pace so far; NAN when unknown. */
static double
time_left(const tui_monitor *mon, const monitor_state *st)
{
	if (mon->total <= 0 || st->step <= 0)
		return NAN;
	return st->elapsed * (double)(mon->total - st->step) / st->step;
}

static void
print_line(tui_monitor *mon, const monitor_state *st, const char *when)
{
	char best[32], el[16], left[16];

	fmt_time(st->elapsed, el, sizeof el);
	fmt_time(time_left(mon, st), left, sizeof left);
	fprintf(stderr, "%s: %s step %ld", mon->what, when, st->step);
	if (mon->total > 0)
		fprintf(stderr, "/%ld", mon->total);
	fprintf(stderr, " best %s elapsed %s", tui_eng(st->best, best,
	    sizeof best), el);
	if (mon->total > 0)
		fprintf(stderr, " left %s", left);
	fputc('\n', stderr);
}

/* Batch: a line at 0, 25, 50 and 75 %, or every 10 s when the total is
 * unknown. */
static void
batch_update(tui_monitor *mon, const monitor_state *st)
{
	char when[16];

	if (mon->total > 0) {
		if (mon->next_quarter > 3 ||
		    st->step * 4 < mon->next_quarter * mon->total)
			return;
		while (mon->next_quarter <= 3 &&
		    st->step * 4 >= (mon->next_quarter + 1) * mon->total)
			mon->next_quarter++;
		snprintf(when, sizeof when, "%3ld%%", st->step * 100 /
		    mon->total);
		mon->next_quarter++;
		print_line(mon, st, when);
	} else if (util_now() - mon->last_print >= 10.0 || !mon->have_last) {
		mon->last_print = util_now();
		print_line(mon, st, "");
	}
}

/* The trace of log10(best) in a box at (y, x) of h x w cells. */
static void
draw_trace(const tui_monitor *mon, int y, int x, int h, int w)
{
	double lo = HUGE_VAL, hi = -HUGE_VAL, v;
	long smax = 1;
	int i, r, c;

	if (h < 3 || w < 10 || mon->ntrace == 0)
		return;
	for (i = 0; i < mon->ntrace; i++) {
		if (mon->tbest[i] > 0 && isfinite(mon->tbest[i])) {
			v = log10(mon->tbest[i]);
			lo = v < lo ? v : lo;
			hi = v > hi ? v : hi;
		}
		if (mon->tstep[i] > smax)
			smax = mon->tstep[i];
	}
	if (mon->total > smax)
		smax = mon->total;
	if (lo > hi)
		return;
	if (hi - lo < 1e-9) {
		lo -= 0.5;
		hi += 0.5;
	}
	mvprintw(y, x, "log10(best) %+.2f", hi);
	mvprintw(y + h - 1, x, "%+.2f", lo);
	for (r = 1; r < h - 1; r++)
		mvaddch(y + r, x + 7, ACS_VLINE);
	mvaddch(y + h - 1, x + 7, ACS_LLCORNER);
	for (c = 8; c < w; c++)
		mvaddch(y + h - 1, x + c, ACS_HLINE);
	for (i = 0; i < mon->ntrace; i++) {
		if (!(mon->tbest[i] > 0) || !isfinite(mon->tbest[i]))
			continue;
		v = log10(mon->tbest[i]);
		c = 8 + (int)((double)mon->tstep[i] / smax * (w - 9));
		r = (int)((hi - v) / (hi - lo) * (h - 3) + 0.5);
		mvaddch(y + 1 + r, x + c, '*');
	}
}

static void
screen_draw(const tui_monitor *mon, const monitor_state *st)
{
	char b[32], el[16], left[16];
	double sum = 0;
	int ch, row = 3, w;

	tui_screen_check_size();
	erase();
	fmt_time(st->elapsed, el, sizeof el);
	fmt_time(time_left(mon, st), left, sizeof left);
	attron(A_BOLD);
	mvprintw(0, 0, "%s", mon->what);
	attroff(A_BOLD);
	printw("  step %ld", st->step);
	if (mon->total > 0)
		printw("/%ld (%ld%%)", mon->total, st->step * 100 / mon->total);
	printw("  elapsed %s  left %s", el, left);
	mvprintw(1, 0, "best %s   (Ctrl-C stops and keeps the best)",
	    tui_eng(st->best, b, sizeof b));
	for (ch = 0; ch < CH_COUNT; ch++)
		if (st->have[ch] && isfinite(st->J[ch]))
			sum += st->J[ch];
	w = COLS - 24;
	for (ch = 0; ch < CH_COUNT; ch++) {
		int n, k;

		if (!st->have[ch])
			continue;
		mvprintw(row, 0, "J%d %-7s %9s ", channel_paper_j(ch),
		    channel_name(ch), tui_eng(st->J[ch], b, sizeof b));
		/* the channel's share of the sum */
		n = sum > 0 && isfinite(st->J[ch]) ?
		    (int)(st->J[ch] / sum * w + 0.5) : 0;
		for (k = 0; k < n && k < w; k++)
			addch(ACS_CKBOARD);
		row++;
	}
	draw_trace(mon, row + 1, 0, LINES - row - 1, COLS);
	refresh();
}

void
tui_monitor_update(tui_monitor *mon, const monitor_state *st)
{
	double t;

	if (mon == NULL)
		return;
	trace_add(mon, st);
	if (mon->screen) {
		t = util_now();
		if (t - mon->last_draw >= 0.1 || !mon->have_last) {
			mon->last_draw = t;
			screen_draw(mon, st);
		}
	} else if (!mon->quiet)
		batch_update(mon, st);
	mon->last = *st;
	mon->have_last = 1;
}

void
tui_monitor_close(tui_monitor *mon, const char *final_line)
{
	if (mon == NULL)
		return;
	if (mon->screen)
		tui_screen_close();
	if (!mon->quiet) {
		if (mon->have_last && !mon->screen)
			print_line(mon, &mon->last, "done");
		if (final_line != NULL)
			fprintf(stderr, "%s\n", final_line);
	}
	free(mon);
}
