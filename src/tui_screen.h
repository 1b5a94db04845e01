/* tui_screen.h - the full-screen (ncurses) side of biodyn.
 *
 * Only the cli calls these, and only when the session is interactive. */
#ifndef BIODYN_TUI_SCREEN_H
#define BIODYN_TUI_SCREEN_H

#include "session.h"
#include "status.h"

/* Takes over the terminal (ncurses on stdin/stdout, keys without echo,
 * arrow keys decoded, short Escape delay).  Returns BD_OK, or
 * BD_ERR_UNSUPPORTED with a message when the terminal cannot be used. */
int tui_screen_open(bd_error *err);

/* Gives the terminal back as it was. */
void tui_screen_close(void);

/* Waits for a key and returns it (ncurses codes), KEY_RESIZE after the
 * terminal changed size or for Ctrl-L (the next refresh then paints the
 * whole screen), or ERR when interrupted (Ctrl-C). */
int tui_screen_getch(void);

/* Resizes the screen to the terminal; returns 1 when the size changed,
 * and the next refresh then paints the whole screen. */
int tui_screen_check_size(void);

/* Runs the matrix editor on the current model until the user quits.
 * Changes stay in the model.  Returns BD_OK or a negative status. */
int tui_edit_run(session *s, bd_error *err);

#endif
