/* unit_tui_edit.c - the matrix editor's state machine and number format. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "tap.h"
#include "tui_edit.h"
#include "tui_fmt.h"

static model m, orig;

static const char *
cursor_name(const tui_edit *e)
{
	static char buf[64];

	return model_param_name(e->m, tui_edit_param(e), buf, sizeof buf);
}

static void
keys(tui_edit *e, const char *s)
{
	for (; *s; s++)
		tui_edit_key(e, *s);
}

static int
eng_is(double v, const char *want)
{
	char buf[32];

	tui_eng(v, buf, sizeof buf);
	if (strcmp(buf, want) != 0)
		printf("# tui_eng(%g) = %s, want %s\n", v, buf, want);
	return strcmp(buf, want) == 0;
}

int
main(void)
{
	tui_edit e;
	char line[256];
	int i;

	model_paper15(&m);
	orig = m;
	tap_ok(tui_edit_init(&e, &m) == BD_OK, "init on the paper model");
	tap_ok(strcmp(cursor_name(&e), "K1[x,x]") == 0, "starts on K1[x,x]");
	keys(&e, "lj");
	tap_ok(strcmp(cursor_name(&e), "K1[y,y]") == 0, "l then j: K1[y,y]");
	tui_edit_key(&e, TK_RIGHT);
	tui_edit_key(&e, TK_RIGHT);
	tap_ok(strcmp(cursor_name(&e), "C1[y,x]") == 0,
	    "right past K's last column enters C");
	keys(&e, "llll");
	tap_ok(strcmp(cursor_name(&e), "C1[y,z]") == 0, "right stops at C's edge");
	keys(&e, "jj");
	tap_ok(strcmp(cursor_name(&e), "C2[x,z]") == 0,
	    "down past row z goes to the next connection");
	keys(&e, "kk");
	tap_ok(strcmp(cursor_name(&e), "C1[y,z]") == 0, "up comes back");
	keys(&e, "hhhhhhhhkkkk");
	tap_ok(strcmp(cursor_name(&e), "K1[x,x]") == 0, "stops at the corner");

	/* Type a value. */
	keys(&e, "lj");
	keys(&e, "12.5e3\n");
	i = model_param_find(&m, "K1[y,y]");
	/* no bounds yet, so that the editor's bounds prompt starts empty */
	m.par[i].lo = -HUGE_VAL;
	m.par[i].hi = HUGE_VAL;
	tap_ok(m.par[i].value == 12500.0 && e.mode == TUI_EDIT_BROWSE,
	    "typing 12.5e3 Enter sets K1[y,y]");
	tap_ok(strstr(e.status, "12.5k") != NULL, "status shows the value: %s",
	    e.status);
	tui_edit_key(&e, TK_ENTER);
	tap_ok(e.mode == TUI_EDIT_VALUE && strcmp(e.input, "12500") == 0,
	    "Enter opens the input with the current value");
	tui_edit_key(&e, TK_BACKSPACE);
	tui_edit_key(&e, TK_BACKSPACE);
	keys(&e, "\n");
	tap_ok(m.par[i].value == 125.0, "Backspace edits the input");

	/* A bad number leaves the value and the input. */
	keys(&e, "-1.2.3\n");
	tap_ok(m.par[i].value == 125.0 && e.mode == TUI_EDIT_VALUE &&
	    strstr(e.status, "bad number") != NULL,
	    "a bad number is refused with a message");
	tui_edit_key(&e, TK_ESC);
	tap_ok(m.par[i].value == 125.0 && e.mode == TUI_EDIT_BROWSE,
	    "Escape abandons the edit");
	keys(&e, "7");
	tui_edit_key(&e, TK_ESC);
	tap_ok(m.par[i].value == 125.0, "Escape after typing keeps the value");
	keys(&e, "1e999\n");
	tap_ok(m.par[i].value == 125.0 && e.mode == TUI_EDIT_VALUE,
	    "an overflowing number is refused");
	tui_edit_key(&e, TK_ESC);

	/* Freeze and bounds. */
	keys(&e, "f");
	tap_ok(m.par[i].frozen == 1, "f freezes");
	keys(&e, "f");
	tap_ok(m.par[i].frozen == 0, "f again thaws");
	keys(&e, "b");
	tap_ok(e.mode == TUI_EDIT_BOUNDS && e.len == 0,
	    "b asks for bounds (empty: none yet)");
	keys(&e, "-10 2e4\n");
	tap_ok(m.par[i].lo == -10.0 && m.par[i].hi == 2e4, "bounds set");
	keys(&e, "b");
	tui_edit_key(&e, TK_BACKSPACE);
	tap_ok(strcmp(e.input, "-10 2000") == 0,
	    "b shows the current bounds: %s", e.input);
	tui_edit_key(&e, TK_ESC);
	keys(&e, "b\025" "5 1\n");
	tap_ok(m.par[i].lo == -10.0 && e.mode == TUI_EDIT_BOUNDS &&
	    strstr(e.status, "above") != NULL, "min above max is refused");
	tui_edit_key(&e, TK_ESC);
	keys(&e, "b\025" "x 1\n");
	tap_ok(m.par[i].lo == -10.0 && strstr(e.status, "min max") != NULL,
	    "bad bounds are refused");
	tui_edit_key(&e, TK_ESC);
	keys(&e, "b\025" "none\n");
	tap_ok(isinf(m.par[i].lo) && isinf(m.par[i].hi), "none clears bounds");

	/* Undo everything. */
	keys(&e, "u");
	tap_ok(m.par[i].lo == -10.0, "u undoes the last change only");
	while (e.nundo > 0)
		keys(&e, "u");
	tap_ok(memcmp(m.par, orig.par, sizeof m.par) == 0,
	    "undoing every change gives the model back");
	keys(&e, "u");
	tap_ok(strstr(e.status, "nothing to undo") != NULL, "empty undo says so");

	/* The rules of set (rules.h): bounds, and the mirror under a
	 * symmetric constraint. */
	m.par[i].lo = 0;
	m.par[i].hi = 1e5;
	keys(&e, "\025" "2e5\n");
	tap_ok(m.par[i].value == orig.par[i].value && e.mode == TUI_EDIT_VALUE &&
	    strstr(e.status, "outside its bounds") != NULL,
	    "a value outside the bounds is refused, as set does: %s", e.status);
	tui_edit_key(&e, TK_ESC);
	m.par[i].lo = -HUGE_VAL;
	m.par[i].hi = HUGE_VAL;
	{
		int xz = model_param_find(&m, "K1[x,z]");
		int zx = model_param_find(&m, "K1[z,x]");
		int n0 = e.nundo;

		keys(&e, "kl");	/* K1[x,z] */
		tap_ok(strcmp(cursor_name(&e), "K1[x,z]") == 0, "on K1[x,z]");
		keys(&e, "500\n");
		tap_ok(m.par[xz].value == 500 && m.par[zx].value ==
		    orig.par[zx].value, "without a constraint K1[z,x] stays");
		e.symmetric = 1;
		keys(&e, "\n\025" "700\n");
		tap_ok(m.par[xz].value == 700 && m.par[zx].value == 700 &&
		    strstr(e.status, "K1[z,x]") != NULL,
		    "under a symmetric constraint K1[z,x] moves too: %s",
		    e.status);
		keys(&e, "u");
		tap_ok(m.par[xz].value == 500 && m.par[zx].value ==
		    orig.par[zx].value, "u undoes the pair at once");
		m.par[zx].lo = 0;
		m.par[zx].hi = 600;
		keys(&e, "\n\025" "700\n");
		tap_ok(m.par[xz].value == 500 && e.mode == TUI_EDIT_VALUE &&
		    strstr(e.status, "mirror") != NULL,
		    "the mirror's bounds count too: %s", e.status);
		tui_edit_key(&e, TK_ESC);
		m.par[zx].lo = -HUGE_VAL;
		m.par[zx].hi = HUGE_VAL;
		while (e.nundo > n0)
			keys(&e, "u");
		e.symmetric = 0;
		keys(&e, "hj");
	}

	/* Pages. */
	e.per_page = 2;
	tui_edit_key(&e, TK_PGDN);
	tap_ok(e.conn == 2, "PgDn shows connections 3 and 4");
	tui_edit_key(&e, TK_PGDN);
	tui_edit_key(&e, TK_PGDN);
	tap_ok(e.conn == 5, "PgDn stops at the last connection");
	tui_edit_key(&e, TK_PGUP);
	tap_ok(e.conn == 2, "PgUp goes back a page");

	keys(&e, "?");
	tap_ok(e.mode == TUI_EDIT_HELP, "? shows the keys");
	keys(&e, "q");
	tap_ok(e.mode == TUI_EDIT_BROWSE && !e.quit, "a key leaves the help");
	keys(&e, "q");
	tap_ok(e.quit, "q quits");
	tui_edit_free(&e);

	tui_edit_jline(&m, NULL, NULL, NULL, line, sizeof line);
	tap_ok(strcmp(line, "no data") == 0, "no data");

	tap_ok(eng_is(12345, "12.3k") && eng_is(-4.56e6, "-4.56M") &&
	    eng_is(0.789, "789m") && eng_is(0, "0") && eng_is(1, "1.00") &&
	    eng_is(-0.0456, "-45.6m"), "engineering notation");
	tap_ok(eng_is(999.6, "1.00k") && eng_is(999.4, "999"),
	    "rounding carries into the next suffix");
	tap_ok(eng_is(NAN, "nan") && eng_is(1e-20, "1.00e-20"),
	    "nan and values beyond the suffixes");
	return tap_done();
}
