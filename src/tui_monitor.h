/* tui_monitor.h - a live view of a long run (ga, refine, fit).
 *
 * At a terminal it is a full screen: the step, the best objective so far,
 * each J_i, the time spent and an estimate of the time left, a trace of
 * log10(best) against the step, and a bar per channel.  In batch mode it
 * prints a few progress lines to stderr (at 0, 25, 50 and 75 % and at the
 * end); with --quiet nothing. */
#ifndef BIODYN_TUI_MONITOR_H
#define BIODYN_TUI_MONITOR_H

#include "model.h"
#include "session.h"

typedef struct monitor_state {
	long step;		/* steps done */
	double best;		/* best objective so far */
	double J[CH_COUNT];	/* its J_i (eqs. 16-21) */
	int have[CH_COUNT];	/* channel has data */
	double elapsed;		/* seconds since the start */
} monitor_state;

typedef struct tui_monitor tui_monitor;

/* Starts a monitor for a run named `what` of total_steps steps (<= 0 when
 * unknown).  Returns NULL only when out of memory; callers may pass NULL
 * to the other calls, which then do nothing. */
tui_monitor *tui_monitor_open(session *s, const char *what,
    long total_steps);

/* Shows the state of the run (cheap: the screen redraws at most ten
 * times a second, the batch printer at its milestones). */
void tui_monitor_update(tui_monitor *mon, const monitor_state *st);

/* Ends the monitor, gives the terminal back and, unless quiet, prints
 * final_line (if not NULL) on stderr.  Frees mon. */
void tui_monitor_close(tui_monitor *mon, const char *final_line);

#endif
