/* tui_edit.c - the matrix editor's state machine (no drawing here). */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "objective.h"
#include "rules.h"
#include "tui_edit.h"
#include "tui_fmt.h"
#include "util.h"

const char *const tui_edit_keys_help[] = {
	"arrows, h j k l   move",
	"PgUp, PgDn        previous, next page of connections",
	"Enter, 0-9 - + .  type a new value (Enter accepts, Esc abandons,",
	"                  Backspace deletes, Ctrl-U clears)",
	"f                 freeze or thaw the entry",
	"b                 set bounds: \"min max\", or \"none\"",
	"u                 undo the last change",
	"q                 quit, keeping the changes",
	"?                 this list (any key returns)",
	NULL
};

int
tui_edit_init(tui_edit *e, model *m)
{
	memset(e, 0, sizeof *e);
	if (m == NULL || m->nconn < 1)
		return BD_ERR_INVAL;
	e->m = m;
	e->per_page = 1;
	/* the cursor starts on an entry the first connection has */
	while (model_param_absent(m, tui_edit_param(e)) && e->row < 2)
		if (++e->col == 3) {
			e->col = 0;
			e->row++;
		}
	while (model_param_absent(m, tui_edit_param(e)) && e->col < 2)
		e->col++;
	return BD_OK;
}

void
tui_edit_free(tui_edit *e)
{
	free(e->input);
	free(e->undo);
	memset(e, 0, sizeof *e);
}

int
tui_edit_param(const tui_edit *e)
{
	const model_conn *c = &e->m->conn[e->conn];

	return (e->col < 3 ? c->k : c->c) + 3 * e->row + e->col % 3;
}

/* Sets the status line. */
static void __attribute__((format(printf, 2, 3)))
say(tui_edit *e, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(e->status, sizeof e->status, fmt, ap);
	va_end(ap);
}

/* Makes room for n characters and a NUL; returns 0 when out of memory. */
static int
input_reserve(tui_edit *e, size_t n)
{
	char *g;

	if (n + 1 <= e->cap)
		return 1;
	if ((g = realloc(e->input, n + 16)) == NULL)
		return 0;
	e->input = g;
	e->cap = n + 16;
	return 1;
}

static int
input_set(tui_edit *e, const char *text)
{
	size_t n = strlen(text);

	if (!input_reserve(e, n))
		return 0;
	memcpy(e->input, text, n + 1);
	e->len = n;
	return 1;
}

static void
input_add(tui_edit *e, int ch)
{
	if (!input_reserve(e, e->len + 1))
		return;
	e->input[e->len++] = (char)ch;
	e->input[e->len] = '\0';
}

/* Saves parameter i on the undo stack before it changes. */
static int
push_undo(tui_edit *e, int i)
{
	if (e->nundo == e->capundo) {
		int cap = e->capundo * 2 + 16;
		tui_edit_change *g = realloc(e->undo, (size_t)cap * sizeof *g);

		if (g == NULL) {
			say(e, "out of memory");
			return 0;
		}
		e->undo = g;
		e->capundo = cap;
	}
	e->undo[e->nundo].param = i;
	e->undo[e->nundo].before = e->m->par[i];
	e->undo[e->nundo].with_next = 0;
	e->nundo++;
	e->changed = 1;
	return 1;
}

/* Whether the entry under the cursor is one its connection lacks (it
 * acts along other axes); says so on the status line. */
static int
absent(tui_edit *e)
{
	const model_conn *c = &e->m->conn[e->conn];
	char name[64], ax[AX_COUNT + 1];
	int a, n = 0;

	if (!model_param_absent(e->m, tui_edit_param(e)))
		return 0;
	for (a = 0; a < AX_COUNT; a++)
		if (!(c->off_axes >> a & 1u))
			ax[n++] = axis_letter[a];
	ax[n] = '\0';
	model_param_name(e->m, tui_edit_param(e), name, sizeof name);
	say(e, "%s: connection %d acts along %s alone; this entry is not "
	    "in the model", name, e->conn + 1, ax);
	return 1;
}

static void
move(tui_edit *e, int drow, int dcol)
{
	e->col += dcol;
	if (e->col < 0)
		e->col = 0;
	if (e->col > 5)
		e->col = 5;
	e->row += drow;
	if (e->row < 0) {
		if (e->conn > 0) {
			e->conn--;
			e->row = 2;
		} else
			e->row = 0;
	}
	if (e->row > 2) {
		if (e->conn < e->m->nconn - 1) {
			e->conn++;
			e->row = 0;
		} else
			e->row = 2;
	}
}

static void
page(tui_edit *e, int dir)
{
	int per = e->per_page > 0 ? e->per_page : 1;

	e->conn = (e->conn / per + dir) * per;
	if (e->conn < 0)
		e->conn = 0;
	if (e->conn > e->m->nconn - 1)
		e->conn = e->m->nconn - 1;
}

/* Takes the typed value: a refused one (rules.h) leaves the input open
 * with the reason, as a bad number does. */
static void
accept_value(tui_edit *e)
{
	int i = tui_edit_param(e), j = rules_mirror(e->m, i, e->symmetric);
	char name[64], mirror[64], num[32];
	bd_error err;
	double v;

	if (util_parse_double(e->input, &v) != BD_OK) {
		say(e, "bad number '%s'", e->input);
		return;
	}
	if (rules_check(e->m, i, v, e->symmetric, &err) != BD_OK) {
		say(e, "%s", err.msg);
		return;
	}
	if (j >= 0 && !push_undo(e, j))
		return;
	if (j >= 0)
		e->undo[e->nundo - 1].with_next = 1;
	if (!push_undo(e, i))
		return;
	rules_set(e->m, i, v, e->symmetric, &err);
	e->mode = TUI_EDIT_BROWSE;
	model_param_name(e->m, i, name, sizeof name);
	say(e, "%s = %s", name, tui_eng(v, num, sizeof num));
	if (j >= 0)
		snprintf(e->status + strlen(e->status), sizeof e->status -
		    strlen(e->status), ", and %s (symmetric)",
		    model_param_name(e->m, j, mirror, sizeof mirror));
}

static void
accept_bounds(tui_edit *e)
{
	int i = tui_edit_param(e);
	model_param *p = &e->m->par[i];
	char *copy, *w[3], name[64];
	double lo, hi;
	int n;

	if ((copy = strdup(e->input)) == NULL)
		return;
	n = util_split(copy, w, 3, 0);
	if (n == 1 && strcmp(w[0], "none") == 0) {
		lo = -HUGE_VAL;
		hi = HUGE_VAL;
	} else if (n != 2 || util_parse_double(w[0], &lo) != BD_OK ||
	    util_parse_double(w[1], &hi) != BD_OK) {
		say(e, "bounds: want \"min max\" or \"none\", not '%s'",
		    e->input);
		free(copy);
		return;
	} else if (lo > hi) {
		say(e, "bounds: min %s is above max %s", w[0], w[1]);
		free(copy);
		return;
	}
	free(copy);
	model_param_name(e->m, i, name, sizeof name);
	/* As the bound command does. */
	if ((p->kind == PAR_MASS || p->kind == PAR_ETA ||
	    p->kind == PAR_SENSOR_F || p->kind == PAR_SENSOR_ZETA) && hi <= 0) {
		say(e, "%s: must stay positive", name);
		return;
	}
	if (!push_undo(e, i))
		return;
	p->lo = lo;
	p->hi = hi;
	e->mode = TUI_EDIT_BROWSE;
	say(e, "%s: %s", name, isinf(lo) && isinf(hi) ? "no bounds" :
	    "bounds set");
	if (p->value < lo || p->value > hi) {
		p->value = p->value < lo ? lo : hi;
		strncat(e->status, "; the value moved into them",
		    sizeof e->status - strlen(e->status) - 1);
	}
}

static void
start_input(tui_edit *e, int mode, const char *text)
{
	if (!input_set(e, text))
		return;
	e->mode = mode;
	e->status[0] = '\0';
}

static void
typing_key(tui_edit *e, int key)
{
	if (key == TK_ESC) {
		e->mode = TUI_EDIT_BROWSE;
		say(e, "edit abandoned");
	} else if (key == TK_ENTER || key == '\r') {
		if (e->mode == TUI_EDIT_VALUE)
			accept_value(e);
		else
			accept_bounds(e);
	} else if (key == TK_KILL) {
		e->len = 0;
		e->input[0] = '\0';
	} else if (key == TK_BACKSPACE || key == '\b') {
		if (e->len > 0)
			e->input[--e->len] = '\0';
	} else if (key >= ' ' && key < 127)
		input_add(e, key);
}

static void
browse_key(tui_edit *e, int key)
{
	int i = tui_edit_param(e);
	model_param *p = &e->m->par[i];
	char name[64], num[64];

	e->status[0] = '\0';
	model_param_name(e->m, i, name, sizeof name);
	switch (key) {
	case TK_UP: case 'k': move(e, -1, 0); break;
	case TK_DOWN: case 'j': move(e, 1, 0); break;
	case TK_LEFT: case 'h': move(e, 0, -1); break;
	case TK_RIGHT: case 'l': move(e, 0, 1); break;
	case TK_PGUP: page(e, -1); break;
	case TK_PGDN: page(e, 1); break;
	case TK_ENTER: case '\r':
		if (absent(e))
			break;
		snprintf(num, sizeof num, "%.17g", p->value);
		start_input(e, TUI_EDIT_VALUE, num);
		break;
	case 'f':
		if (!absent(e) && push_undo(e, i)) {
			p->frozen = !p->frozen;
			say(e, "%s %s", name, p->frozen ? "frozen" : "free");
		}
		break;
	case 'b':
		if (absent(e))
			break;
		if (isinf(p->lo) && isinf(p->hi))
			num[0] = '\0';
		else
			snprintf(num, sizeof num, "%.17g %.17g", p->lo, p->hi);
		start_input(e, TUI_EDIT_BOUNDS, num);
		break;
	case 'u':
		if (e->nundo == 0) {
			say(e, "nothing to undo");
			break;
		}
		do {	/* a change and the mirror that moved with it */
			e->nundo--;
			i = e->undo[e->nundo].param;
			e->m->par[i] = e->undo[e->nundo].before;
		} while (e->nundo > 0 && e->undo[e->nundo - 1].with_next);
		e->changed = 1;
		say(e, "undid the change to %s",
		    model_param_name(e->m, i, name, sizeof name));
		break;
	case 'q': e->quit = 1; break;
	case '?': e->mode = TUI_EDIT_HELP; break;
	default:
		if ((isdigit(key) || key == '-' || key == '+' || key == '.') &&
		    !absent(e)) {
			num[0] = (char)key;
			num[1] = '\0';
			start_input(e, TUI_EDIT_VALUE, num);
		}
	}
}

void
tui_edit_key(tui_edit *e, int key)
{
	switch (e->mode) {
	case TUI_EDIT_HELP:
		e->mode = TUI_EDIT_BROWSE;
		break;
	case TUI_EDIT_VALUE:
	case TUI_EDIT_BOUNDS:
		typing_key(e, key);
		break;
	default:
		browse_key(e, key);
	}
}

void
tui_edit_jline(const model *m, const table *t, const double *jstar,
    response_ws *ws, char *buf, size_t size)
{
	objective_result r;
	size_t n;
	char num[32];
	int ch, rc;

	if (t == NULL) {
		snprintf(buf, size, "no data");
		return;
	}
	rc = objective_eval(m, NULL, t, jstar, &r, ws);
	if (rc != BD_OK && rc != BD_ERR_SINGULAR) {
		snprintf(buf, size, "J: %s", bd_strerror(rc));
		return;
	}
	snprintf(buf, size, "J");
	for (ch = 0; ch < CH_COUNT; ch++) {
		if (!r.have[ch])
			continue;
		n = strlen(buf);
		snprintf(buf + n, size - n, " %s %s", channel_name(ch),
		    tui_eng(r.J[ch], num, sizeof num));
	}
	n = strlen(buf);
	if (isnan(r.global))
		snprintf(buf + n, size - n, "  total %s",
		    tui_eng(r.total, num, sizeof num));
	else
		snprintf(buf + n, size - n, "  global %s",
		    tui_eng(r.global, num, sizeof num));
}
