/* tui_edit.h - the matrix editor's state machine, apart from drawing.
 *
 * The editor shows connection i's K and C as two 3x3 grids side by side.
 * The cursor is (conn, col, row) with col 0-2 in K and 3-5 in C.  Keys
 * come in as plain ints (characters, or the TK_ codes below), so the
 * same machine runs under ncurses and in the unit tests.  Every change
 * is applied to the model at once and pushed on an undo stack.  A value
 * obeys the rules of the set command (rules.h): within its bounds, and
 * under a symmetric constraint the mirrored entry moves with it. */
#ifndef BIODYN_TUI_EDIT_H
#define BIODYN_TUI_EDIT_H

#include <stddef.h>

#include "model.h"
#include "response.h"
#include "table.h"

enum tui_key {
	TK_UP = 0x1000, TK_DOWN, TK_LEFT, TK_RIGHT, TK_PGUP, TK_PGDN,
	TK_ENTER = '\n', TK_ESC = 27, TK_BACKSPACE = 127, TK_KILL = 21
};

enum tui_edit_mode {
	TUI_EDIT_BROWSE,	/* moving around */
	TUI_EDIT_VALUE,		/* typing a new value */
	TUI_EDIT_BOUNDS,	/* typing "min max" */
	TUI_EDIT_HELP		/* the key list is shown */
};

typedef struct tui_edit_change {
	int param;		/* index in the model */
	model_param before;	/* the whole entry before the change */
	int with_next;		/* undone together with the change after it */
} tui_edit_change;

typedef struct tui_edit {
	model *m;
	int conn, row, col;	/* cursor */
	int per_page;		/* connections a page shows (set by the screen) */
	int mode;		/* enum tui_edit_mode */
	char *input;		/* the line being typed (mode VALUE/BOUNDS) */
	size_t len, cap;
	char status[160];	/* message for the status line, or "" */
	tui_edit_change *undo;
	int nundo, capundo;
	int changed;		/* set on every change; the screen clears it */
	int quit;
	int symmetric;		/* K[r,c] moves K[c,r] (constrain symmetric or
				 * psd); values follow rules.h as set does */
} tui_edit;

/* Starts an editor on m (which must have at least one connection) with
 * the cursor on K1[x,x].  Returns BD_OK or BD_ERR_INVAL. */
int tui_edit_init(tui_edit *e, model *m);
void tui_edit_free(tui_edit *e);

/* The parameter under the cursor. */
int tui_edit_param(const tui_edit *e);

/* Feeds one key.  Browse keys: arrows or hjkl move, PgUp/PgDn page,
 * Enter or a digit, sign or '.' starts typing a value, f toggles freeze,
 * b asks for bounds, u undoes, q quits, ? shows the keys.  While typing:
 * Enter accepts (a bad number leaves the input open with a message),
 * Escape abandons this edit only, Backspace deletes, Ctrl-U clears. */
void tui_edit_key(tui_edit *e, int key);

/* Writes "J stht_x 1.23 ... global 4.5" for m against t (or "no data"
 * when t is NULL) into buf.  ws must be sized for t's frequencies. */
void tui_edit_jline(const model *m, const table *t, const double *jstar,
    response_ws *ws, char *buf, size_t size);

/* The key list shown by '?', NULL-terminated. */
extern const char *const tui_edit_keys_help[];

#endif
