/* tui_monitor.h - a live view of a long run (ga, refine, fit).
 *
 * At a terminal it is a full screen: where the run is (start k of N and
 * the stage's step), the best objective so far in plain digits, each J
 * with its channel name, the time spent and an estimate of the time left
 * over the whole run, a trace of log10(best) against the step, and a bar
 * per channel.  In batch mode it prints a few progress lines to stderr
 * (at 0, 25, 50 and 75 % and at the end, or every 10 s for a run of
 * several stages); with --quiet nothing. */
#ifndef BIODYN_TUI_MONITOR_H
#define BIODYN_TUI_MONITOR_H

#include "model.h"
#include "session.h"

typedef struct monitor_state {
	long step;		/* steps done (of the stage) */
	double best;		/* best objective so far */
	double J[CH_COUNT];	/* its J_i (eqs. 16-21) */
	int have[CH_COUNT];	/* channel has data */
	double Jph[CH_COUNT];	/* its phase errors, rad^2 */
	int have_ph[CH_COUNT];	/* channel has phase data */
	double elapsed;		/* seconds since the start (of the run) */
	const char *stage;	/* "ga", "refine" ...; NULL: one stage */
	long total;		/* the stage's planned steps, with stage */
} monitor_state;

/* What a run of several stages will do, so that the monitor can say
 * "start k of N" and estimate the time left over the whole run: fit's
 * starts each run the GA for ga_steps generations and refine for
 * screen_steps iterations, then the best start is refined for up to
 * final_steps iterations.  A run of one stage has starts 1 and one of
 * the step counts.  An anytime fit (budget= alone) launches starts until
 * its budget is spent: their number is not known, each GA stage begins
 * a start, and a refinement right after the "starts" stage is the final
 * one.  The best shown is the best of the whole run, so it never rises. */
typedef struct monitor_plan {
	const char *what;	/* the command ("fit"), or NULL */
	int starts;		/* 0: no plan */
	long ga_steps, screen_steps, final_steps;
	int anytime;		/* starts launched until a budget is spent */
} monitor_plan;

typedef struct tui_monitor tui_monitor;

/* Starts a monitor for a run named `what` of total_steps steps (<= 0 when
 * unknown).  Returns NULL only when out of memory; callers may pass NULL
 * to the other calls, which then do nothing. */
tui_monitor *tui_monitor_open(session *s, const char *what,
    long total_steps);

/* The plan of a command: starts of ga_steps GA generations and
 * screen_steps refine iterations, then final_steps (screen_steps is cut
 * to final_steps as fit_run does); starts 0: an anytime fit. */
monitor_plan tui_monitor_plan_of(const char *what, int starts,
    long ga_steps, long screen_steps, long final_steps);

/* Gives mon the plan of its run (copied).  A stage begins whenever the
 * stage name of an update changes or its step goes back. */
void tui_monitor_set_plan(tui_monitor *mon, const monitor_plan *plan);

/* Shows the state of the run (cheap: the screen redraws at most ten
 * times a second, the batch printer at its milestones). */
void tui_monitor_update(tui_monitor *mon, const monitor_state *st);

/* Ends the monitor, gives the terminal back and, unless quiet, prints
 * final_line (if not NULL) on stderr.  Frees mon. */
void tui_monitor_close(tui_monitor *mon, const char *final_line);

#endif
