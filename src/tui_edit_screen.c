/* tui_edit_screen.c - drawing the matrix editor and reading its keys.
 * The editing itself is tui_edit.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <curses.h>

#include "fitprob.h"
#include "tui_edit.h"
#include "tui_fmt.h"
#include "tui_screen.h"

#define BLOCK_LINES 6	/* title, axis header, three rows, blank */
#define CELL 10		/* columns of one matrix entry */
#define C_LEFT 40	/* where the C grid starts */
#define MIN_COLS (C_LEFT + 2 + 3 * CELL)	/* K and C side by side */
#define MIN_LINES (5 + BLOCK_LINES)	/* header, one block, 3 lines */

/* Maps an ncurses key to the editor's key codes; -1 for none. */
static int
map_key(int ch)
{
	switch (ch) {
	case KEY_UP: return TK_UP;
	case KEY_DOWN: return TK_DOWN;
	case KEY_LEFT: return TK_LEFT;
	case KEY_RIGHT: return TK_RIGHT;
	case KEY_PPAGE: return TK_PGUP;
	case KEY_NPAGE: return TK_PGDN;
	case KEY_ENTER: case '\r': case '\n': return TK_ENTER;
	case KEY_BACKSPACE: case 8: case 127: return TK_BACKSPACE;
	case KEY_RESIZE: return -1;
	default: return ch >= 0 && ch < 256 ? ch : -1;
	}
}

/* One 3x3 grid of connection i at line y, column x. */
static void
draw_grid(const tui_edit *e, int i, int kind, int y, int x)
{
	const model *m = e->m;
	const model_conn *c = &m->conn[i];
	int first = kind == PAR_K ? c->k : c->c, r, col;
	char num[32];

	attron(A_BOLD);
	mvprintw(y, x, "%c%d %s->%s", kind == PAR_K ? 'K' : 'C', i + 1,
	    model_node_name(m, c->from), model_node_name(m, c->to));
	attroff(A_BOLD);
	for (col = 0; col < 3; col++)
		mvprintw(y + 1, x + 2 + col * CELL + CELL - 3, "%c",
		    axis_letter[col]);
	for (r = 0; r < 3; r++) {
		mvprintw(y + 2 + r, x, "%c", axis_letter[r]);
		for (col = 0; col < 3; col++) {
			const model_param *p = &m->par[first + 3 * r + col];
			int here = e->conn == i && e->row == r &&
			    e->col == col + (kind == PAR_K ? 0 : 3);
			attr_t a = (here ? A_REVERSE : 0) |
			    (p->frozen ? A_DIM : 0);

			/* an entry of an axis the connection lacks: "-" */
			if (model_param_absent(m, first + 3 * r + col))
				a = (here ? A_REVERSE : 0) | A_DIM;
			attron(a);
			if (model_param_absent(m, first + 3 * r + col))
				mvprintw(y + 2 + r, x + 2 + col * CELL, "%*s ",
				    CELL - 2, "-");
			else
				mvprintw(y + 2 + r, x + 2 + col * CELL,
				    "%*s%c", CELL - 2, tui_eng(p->value, num,
				    sizeof num), p->frozen ? '*' : ' ');
			attroff(a);
		}
	}
}

static void
draw_help(void)
{
	int i, w = 70, n = 0, y0, x0;

	while (tui_edit_keys_help[n] != NULL)
		n++;
	y0 = (LINES - n - 2) / 2;
	x0 = (COLS - w) / 2;
	if (y0 < 0)
		y0 = 0;
	if (x0 < 0)
		x0 = 0;
	for (i = -1; i <= n; i++)
		mvprintw(y0 + i + 1, x0, "%-*s", w, "");
	attron(A_BOLD);
	mvprintw(y0, x0 + 1, "keys of the matrix editor");
	attroff(A_BOLD);
	for (i = 0; i < n; i++)
		mvprintw(y0 + i + 1, x0 + 2, "%s", tui_edit_keys_help[i]);
}

/* The whole screen: a title, the grids of the page holding the cursor,
 * the J line, the status line and the input line. */
static void
draw(tui_edit *e, const char *jline)
{
	const model *m = e->m;
	const model_param *p = &m->par[tui_edit_param(e)];
	char name[64], lo[32], hi[32];
	int first, i, y;

	if (COLS < MIN_COLS || LINES < MIN_LINES) {
		/* the grids would wrap and overwrite each other */
		erase();
		mvprintw(0, 0, "window too small for the editor:");
		mvprintw(1, 0, "needs %dx%d, is %dx%d; enlarge it (q quits)",
		    MIN_COLS, MIN_LINES, COLS, LINES);
		curs_set(0);
		refresh();
		return;
	}
	e->per_page = (LINES - 5) / BLOCK_LINES;
	if (e->per_page < 1)
		e->per_page = 1;
	first = e->conn - e->conn % e->per_page;
	erase();
	model_param_name(m, tui_edit_param(e), name, sizeof name);
	mvprintw(0, 0, "edit %s  %s = %.6g%s", m->name, name, p->value,
	    p->frozen ? " frozen" : "");
	if (!isinf(p->lo) || !isinf(p->hi))
		printw("  bounds [%s, %s]", tui_eng(p->lo, lo, sizeof lo),
		    tui_eng(p->hi, hi, sizeof hi));
	mvprintw(0, COLS > 16 ? COLS - 16 : 0, "conn %d-%d of %d", first + 1,
	    first + e->per_page < m->nconn ? first + e->per_page : m->nconn,
	    m->nconn);
	for (i = first, y = 2; i < m->nconn && i < first + e->per_page;
	    i++, y += BLOCK_LINES) {
		draw_grid(e, i, PAR_K, y, 0);
		draw_grid(e, i, PAR_C, y, C_LEFT);
	}
	mvprintw(LINES - 3, 0, "%.*s", COLS, jline);
	mvprintw(LINES - 2, 0, "%.*s", COLS, e->status);
	if (e->mode == TUI_EDIT_VALUE || e->mode == TUI_EDIT_BOUNDS) {
		mvprintw(LINES - 1, 0, "%s %s: %s",
		    e->mode == TUI_EDIT_VALUE ? "value of" : "min max of",
		    name, e->input);
		curs_set(1);
	} else {
		attron(A_DIM);
		mvprintw(LINES - 1, 0, "? keys  f freeze  b bounds  "
		    "u undo  q quit   (* frozen)");
		attroff(A_DIM);
		curs_set(0);
	}
	if (e->mode == TUI_EDIT_HELP)
		draw_help();
	refresh();
}

int
tui_edit_run(session *s, bd_error *err)
{
	response_ws *ws = NULL;
	tui_edit e;
	char jline[512];
	int rc, key;

	rc = tui_edit_init(&e, S_MODEL(s));
	if (rc != BD_OK)
		return bd_fail(err, rc, "the model has no connections");
	/* as set does: constrain stable keeps K and C full */
	e.symmetric = s->constraint == FIT_SYMMETRIC ||
	    s->constraint == FIT_PSD;
	if (s->data != NULL &&
	    (ws = response_alloc(S_MODEL(s), s->data->n)) == NULL) {
		tui_edit_free(&e);
		return bd_fail(err, BD_ERR_NOMEM, "out of memory");
	}
	if ((rc = tui_screen_open(err)) != BD_OK) {
		response_free(ws);
		tui_edit_free(&e);
		return rc;
	}
	e.changed = 1;
	while (!e.quit) {
		if (e.changed) {
			tui_edit_jline(S_MODEL(s), s->data, s->jstar, ws,
			    jline, sizeof jline);
			e.changed = 0;
		}
		draw(&e, jline);
		key = tui_screen_getch();
		if (key == ERR) {
			if (session_interrupted)
				break;
			continue;
		}
		if ((key = map_key(key)) >= 0)
			tui_edit_key(&e, key);
	}
	tui_screen_close();
	response_free(ws);
	tui_edit_free(&e);
	return BD_OK;
}
