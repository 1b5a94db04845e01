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
	double last_print;	/* batch, unknown total: elapsed at the last
				 * line */
	double last_draw;	/* screen: time of the last redraw */
	monitor_state last;
	int have_last;
	long tstep[TRACE_MAX];	/* the trace: (step, best) */
	double tbest[TRACE_MAX];
	int ntrace, stride, skipped;
	/* A run of several stages (monitor_plan). */
	monitor_plan plan;
	int nstage;		/* stages begun */
	char stage[32];		/* the current one */
	long stage_total, stage_step;
	double stage_t0;	/* elapsed when it began */
	double spent[2];	/* seconds in finished ga [0], refine [1] */
	long steps[2];		/* their steps */
	long offset;		/* steps of earlier stages, for the trace */
	int nga;		/* anytime: GA stages begun (the starts) */
	int final;		/* anytime: in the final refinement */
	double run_best;	/* planned: the best of the run so far */
	int have_best;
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
	if (s->interactive && tui_screen_open(&err) == BD_OK)
		mon->screen = 1;
	return mon;
}

monitor_plan
tui_monitor_plan_of(const char *what, int starts, long ga_steps,
    long screen_steps, long final_steps)
{
	monitor_plan p;

	p.what = what;
	p.starts = starts > 0 ? starts : 1;
	p.anytime = starts <= 0;
	p.ga_steps = ga_steps;
	p.screen_steps = final_steps > 0 && screen_steps > final_steps ?
	    final_steps : screen_steps;
	p.final_steps = final_steps;
	return p;
}

void
tui_monitor_set_plan(tui_monitor *mon, const monitor_plan *plan)
{
	if (mon == NULL || plan == NULL)
		return;
	mon->plan = *plan;
	mon->plan.what = NULL;
	if (plan->what != NULL)
		snprintf(mon->what, sizeof mon->what, "%s", plan->what);
}

/* 0 for a GA stage, 1 for a refinement (and anything else). */
static int
stage_kind(const char *stage)
{
	return strcmp(stage, "ga") == 0 ? 0 : 1;
}

/* Follows the stages: a new name, or a step that goes back, begins one.
 * The finished stage's time and steps give the pace of its kind. */
static void
stage_follow(tui_monitor *mon, const monitor_state *st)
{
	if (st->stage == NULL)
		return;
	if (mon->nstage == 0 || strcmp(st->stage, mon->stage) != 0 ||
	    st->step < mon->stage_step) {
		if (mon->nstage > 0) {
			int k = stage_kind(mon->stage);

			mon->spent[k] += mon->last.elapsed - mon->stage_t0;
			mon->steps[k] += mon->stage_step;
			mon->offset += mon->stage_step;
		}
		mon->nstage++;
		if (strcmp(st->stage, "ga") == 0)
			mon->nga++;
		mon->final = strcmp(st->stage, "refine") == 0 &&
		    strcmp(mon->stage, "starts") == 0 ? 1 : mon->final;
		snprintf(mon->stage, sizeof mon->stage, "%s", st->stage);
		mon->stage_t0 = mon->have_last ? mon->last.elapsed : 0;
	}
	mon->stage_total = st->total;
	mon->stage_step = st->step;
}

/* Seconds a step of kind k takes, from the finished stages and the
 * current one; NAN when unknown. */
static double
pace(const tui_monitor *mon, const monitor_state *st, int k)
{
	double t = mon->spent[k];
	long n = mon->steps[k];

	if (mon->nstage > 0 && stage_kind(mon->stage) == k) {
		t += st->elapsed - mon->stage_t0;
		n += st->step;
	}
	return n > 0 ? t / n : NAN;
}

/* Where a planned run is: the start (1-based) of the current stage, or
 * 0 in the final refinement. */
static int
current_start(const tui_monitor *mon)
{
	const monitor_plan *p = &mon->plan;
	int per = (p->ga_steps > 0) + (p->screen_steps > 0);

	if (p->anytime)
		return mon->final ? 0 : mon->nga > 0 ? mon->nga : 1;
	if (per == 0 || mon->nstage == 0)
		return 1;
	if (mon->nstage > p->starts * per)
		return 0;
	return (mon->nstage - 1) / per + 1;
}

/* Seconds left of a planned run: the rest of the starts in *starts, the
 * final refinement at most in *final (NAN where the pace is unknown).
 * Sets *partial when a stage of unknown pace is left out of *starts. */
static void
plan_left(const tui_monitor *mon, const monitor_state *st, double *starts,
    double *final, int *partial)
{
	const monitor_plan *p = &mon->plan;
	int per = (p->ga_steps > 0) + (p->screen_steps > 0), k, i;
	int done = mon->nstage;	/* stages begun, the current one too */
	double g = pace(mon, st, 0), r = pace(mon, st, 1), left = 0;

	*partial = isnan(g) || isnan(r);
	if (isnan(g) && isnan(r)) {
		*starts = *final = NAN;
		return;
	}
	g = isnan(g) ? 0 : g;
	r = isnan(r) ? 0 : r;
	*starts = 0;
	*final = p->final_steps > 0 && *partial == 0 ? p->final_steps * r :
	    p->final_steps > 0 ? NAN : 0;
	if (current_start(mon) == 0) {	/* in the final refinement */
		*final = (p->final_steps - st->step) * r;
		*partial = 0;
		return;
	}
	k = mon->nstage > 0 ? stage_kind(mon->stage) : 0;
	if (mon->nstage > 0 && mon->stage_total > st->step)
		left += (mon->stage_total - st->step) * (k ? r : g);
	for (i = done; i < p->starts * per; i++) {
		int gk = per == 2 ? i % 2 : p->ga_steps > 0 ? 0 : 1;

		left += gk ? p->screen_steps * r : p->ga_steps * g;
	}
	*starts = left;
}

/* Keeps (step, best) on the trace; when full, keeps every other point
 * and takes new ones half as often.  The steps of a run of several
 * stages run on from stage to stage. */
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
		/* improvements pass the stride, so a long run can fill the
		 * trace again and again: the stride stops growing */
		if (mon->stride < (1 << 20))
			mon->stride *= 2;
	}
	mon->tstep[mon->ntrace] = mon->offset + st->step;
	mon->tbest[mon->ntrace] = st->best;
	mon->ntrace++;
}

/* The best objective in plain digits ("0.114089", not "114m"). */
static char *
fmt_best(double v, char *buf, size_t size)
{
	snprintf(buf, size, "%.6g", v);
	return buf;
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

/* Where a planned run is: "start 2 of 4, ga step 50/100" or "final
 * refinement, step 300/20000". */
static void
fmt_where(const tui_monitor *mon, const monitor_state *st, char *buf,
    size_t size)
{
	int k = current_start(mon);
	size_t n;

	if (k == 0)
		n = (size_t)snprintf(buf, size, "final refinement, step %ld",
		    st->step);
	else if (mon->plan.anytime)
		n = (size_t)snprintf(buf, size, "start %d (as many as the budget "
		    "allows), %s step %ld", k, mon->nstage > 0 ? mon->stage :
		    "ga", st->step);
	else if (mon->plan.starts > 1)
		n = (size_t)snprintf(buf, size, "start %d of %d, %s step %ld", k,
		    mon->plan.starts, mon->nstage > 0 ? mon->stage : "ga",
		    st->step);
	else
		n = (size_t)snprintf(buf, size, "%s step %ld", mon->nstage > 0 ?
		    mon->stage : "", st->step);
	if (mon->stage_total > 0 && n < size)
		snprintf(buf + n, size - n, "/%ld", mon->stage_total);
}

/* The time left of a planned run: "~30s + final refinement <= 2m", or
 * "~30s", or "?". */
static void
fmt_plan_left(const tui_monitor *mon, const monitor_state *st, char *buf,
    size_t size)
{
	double starts, final;
	char a[16], b[16];
	int partial;

	plan_left(mon, st, &starts, &final, &partial);
	fmt_time(starts, a, sizeof a);
	fmt_time(final, b, sizeof b);
	/* Before a stage of each kind has run, the GA's (or refine's) pace
	 * alone gives a lower bound. */
	if (mon->plan.anytime && current_start(mon) != 0)
		snprintf(buf, size, "until the budget is spent + final "
		    "refinement");
	else if (isnan(starts) && current_start(mon) != 0)
		snprintf(buf, size, "?");
	else if (current_start(mon) == 0)
		snprintf(buf, size, "<= %s", b);
	else if (mon->plan.final_steps > 0)
		snprintf(buf, size, "%s%s + final refinement <= %s", partial ?
		    ">= " : "~", a, b);
	else
		snprintf(buf, size, "%s%s", partial ? ">= " : "~", a);
}

static void
print_line(tui_monitor *mon, const monitor_state *st, const char *when)
{
	char best[32], el[16], left[64], where[96];

	fmt_time(st->elapsed, el, sizeof el);
	if (mon->plan.starts > 0) {
		fmt_where(mon, st, where, sizeof where);
		fmt_plan_left(mon, st, left, sizeof left);
		fprintf(stderr, "%s: %s%s%s best %s elapsed %s left %s\n",
		    mon->what, when, *when ? " " : "", where,
		    fmt_best(mon->run_best, best, sizeof best), el, left);
		return;
	}
	fmt_time(time_left(mon, st), left, sizeof left);
	fprintf(stderr, "%s: %s step %ld", mon->what, when, st->step);
	if (mon->total > 0)
		fprintf(stderr, "/%ld", mon->total);
	fprintf(stderr, " best %s elapsed %s", fmt_best(st->best, best,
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
	} else if (st->elapsed - mon->last_print >= 10.0 || !mon->have_last) {
		mon->last_print = st->elapsed;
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
	int ch, row = 3, w, nw = 7;

	tui_screen_check_size();
	erase();
	fmt_time(st->elapsed, el, sizeof el);
	attron(A_BOLD);
	mvprintw(0, 0, "%s", mon->what);
	attroff(A_BOLD);
	if (mon->plan.starts > 0) {
		char where[96], pl[64];

		fmt_where(mon, st, where, sizeof where);
		fmt_plan_left(mon, st, pl, sizeof pl);
		printw("  %s  elapsed %s  left %s", where, el, pl);
	} else {
		fmt_time(time_left(mon, st), left, sizeof left);
		printw("  step %ld", st->step);
		if (mon->total > 0)
			printw("/%ld (%ld%%)", mon->total,
			    st->step * 100 / mon->total);
		printw("  elapsed %s  left %s", el, left);
	}
	mvprintw(1, 0, "best %s   (Ctrl-C stops and keeps the best)",
	    fmt_best(mon->plan.starts > 0 ? mon->run_best : st->best, b,
	    sizeof b));
	for (ch = 0; ch < CH_COUNT; ch++)
		if (st->have[ch] && isfinite(st->J[ch]))
			sum += st->J[ch];
	for (ch = 0; ch < CH_COUNT; ch++)
		nw = st->have_ph[ch] ? 13 : nw;
	w = COLS - 16 - nw;
	for (ch = 0; ch < CH_COUNT; ch++) {
		int n, k;

		if (!st->have[ch])
			continue;
		mvprintw(row, 0, "J %-*s %12.6g ", nw, channel_name(ch),
		    st->J[ch]);
		/* the channel's share of the sum */
		n = sum > 0 && isfinite(st->J[ch]) ?
		    (int)(st->J[ch] / sum * w + 0.5) : 0;
		for (k = 0; k < n && k < w; k++)
			addch(ACS_CKBOARD);
		row++;
	}
	/* the phase errors (rad^2, another unit: no share of the sum) */
	for (ch = 0; ch < CH_COUNT; ch++) {
		char name[24];

		if (!st->have_ph[ch])
			continue;
		snprintf(name, sizeof name, "%s_phase", channel_name(ch));
		mvprintw(row++, 0, "J %-*s %12.6g ", nw, name, st->Jph[ch]);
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
	stage_follow(mon, st);
	if (!mon->have_best || st->best < mon->run_best)
		mon->run_best = st->best;
	mon->have_best = 1;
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
