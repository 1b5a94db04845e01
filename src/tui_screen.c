/* tui_screen.c - taking over the terminal with ncurses and giving it back. */
#include <stdio.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <curses.h>

#include "interrupt.h"
#include "tui_screen.h"

static SCREEN *screen;

#define REDRAW_KEY 12	/* Ctrl-L */

int
tui_screen_open(bd_error *err)
{
	if (screen != NULL)
		return BD_OK;
	fflush(stdout);
	fflush(stderr);
	screen = newterm(NULL, stdout, stdin);
	if (screen == NULL)
		return bd_fail(err, BD_ERR_UNSUPPORTED,
		    "cannot use this terminal for a screen (is TERM set?)");
	set_term(screen);
	cbreak();
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	set_escdelay(25);
	curs_set(0);
	return BD_OK;
}

void
tui_screen_close(void)
{
	if (screen == NULL)
		return;
	curs_set(1);
	endwin();
	delscreen(screen);
	screen = NULL;
	fflush(stdout);
}

/* Resizes the screen when the terminal's size changed.  SIGWINCH may not
 * reach ncurses (readline may own the handler), so the size is asked
 * for directly.  Returns 1 when it changed. */
int
tui_screen_check_size(void)
{
	struct winsize ws;

	if (ioctl(1, TIOCGWINSZ, &ws) != 0 || ws.ws_row == 0 ||
	    ws.ws_col == 0)
		return 0;
	if (!is_term_resized(ws.ws_row, ws.ws_col))
		return 0;
	resize_term(ws.ws_row, ws.ws_col);
	/* The terminal has cut or moved what it showed; ncurses' picture
	 * of it is wrong, so the next refresh paints every cell, not only
	 * the changes (which drew stale signs and digits). */
	clearok(curscr, TRUE);
	return 1;
}

int
tui_screen_getch(void)
{
	int ch;

	for (;;) {
		if (tui_screen_check_size())
			return KEY_RESIZE;
		timeout(250);
		ch = getch();
		if (ch == REDRAW_KEY) {	/* Ctrl-L: paint the screen again */
			clearok(curscr, TRUE);
			return KEY_RESIZE;
		}
		if (ch != ERR || session_interrupted)
			return ch;
	}
}
