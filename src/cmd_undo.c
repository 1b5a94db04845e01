/* cmd_undo.c - undo at the command line: the undo command, the
 * snapshots around each command as its flags ask, "moved most" after a
 * fit, and the questions before load model replaces a modified model
 * and before quitting with one (see cmd_undo.h; the state is undo.c's). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_undo.h"
#include "modelfile.h"

/* Entries listed after a fit. */
#define MOVED_SHOWN 5

/* A free name for a copy of name: name.1, name.2 ... cut to fit. */
static void
copy_name(const session *s, const char *name, char *buf, size_t size)
{
	int k;

	for (k = 1; k < 1000; k++) {
		char suffix[8];
		int room;

		snprintf(suffix, sizeof suffix, ".%d", k);
		room = (int)(size - 1 - strlen(suffix));
		snprintf(buf, size, "%.*s%s", room, name, suffix);
		if (session_find_model(s, buf) < 0)
			return;
	}
}

/* "load model FILE" over a modified model of the same name: asks at a
 * terminal, else keeps the modified one under a new name.  Returns 0
 * when the command is not to run, -1 when it fails (reported), 1 to run
 * it. */
static int
guard_load_model(session *s, const char *path)
{
	model *m = malloc(sizeof *m);
	bd_error err;
	const char *why;
	char copy[MODEL_NAME_MAX], q[256];
	int i, run = 1;

	if (m == NULL)
		return 1;
	model_init(m, NULL);
	if (modelfile_read(m, path, &err) != BD_OK ||
	    (i = session_find_model(s, m->name)) < 0 ||
	    !undo_is_modified(s, m->name, &why) ||
	    undo_model_same(m, s->models[i])) {
		free(m);	/* the command reports a bad file itself */
		return 1;
	}
	if (s->interactive && cmd_nesting() == 1) {
		snprintf(q, sizeof q, "model %s has changes not saved (last: "
		    "%s); replace it with %s? [y/N] ", m->name, why, path);
		run = s->confirm != NULL && s->confirm(s, q) == 1;
		if (!run)
			printf("load model: kept %s as it is (clone it, or "
			    "save model FILE, to keep both)\n", m->name);
	} else if (s->nmodels >= SESSION_MAX_MODELS) {
		/* no room for the new model beside the kept one: refuse
		 * before anything is renamed */
		cmd_error(s, "model %s has changes not saved, and the session "
		    "has no room (%d models) to keep them under a new name; "
		    "save or drop a model first", m->name, SESSION_MAX_MODELS);
		run = -1;
	} else {
		copy_name(s, m->name, copy, sizeof copy);
		cmd_warn(s, "model %s has changes not saved; they are kept "
		    "as model %s", m->name, copy);
		snprintf(s->models[i]->name, MODEL_NAME_MAX, "%s", copy);
		undo_renamed(s, m->name, copy);
	}
	free(m);
	return run;
}

int
cmd_undo_may_quit(session *s, int at_eof)
{
	static int asked;
	char names[256], q[400];
	int n;

	if (!s->interactive || asked || s->confirm == NULL ||
	    cmd_nesting() > 1 || (n = undo_modified(s, names, sizeof names)) == 0)
		return 1;
	asked = 1;
	if (at_eof)
		putchar('\n');
	snprintf(q, sizeof q, "%s %s changes not saved ('save session FILE' "
	    "keeps them). Quit anyway? [y/N] ", names, n == 1 ? "has" : "have");
	return s->confirm(s, q) != 0;
}

int
cmd_undo_before(session *s, undo_snap *snap, unsigned flags, int n, char **w)
{
	undo_before(s, snap, (flags & CMD_CHANGES_MODELS) != 0, n, w);
	int run = n == 3 && (flags & CMD_REPLACES_MODEL) ?
	    guard_load_model(s, w[2]) : 1;

	if (run <= 0) {
		undo_snap_free(snap);
		snap->skipped = 1;
	}
	return run;
}

/* Prints the entries of the current model that moved most from its
 * state in snap: the change of each against its old size plus the mean
 * size of its kind, so that an entry leaving zero counts too. */
static void
print_moved(session *s, const undo_snap *snap)
{
	const model *m = S_MODEL(s), *o = undo_snap_find(snap, m->name);
	double scale[8] = { 0 }, score[MOVED_SHOWN];
	int count[8] = { 0 }, best[MOVED_SHOWN], nb = 0, i, j;
	char name[64];

	if (o == NULL || o->np != m->np)
		return;
	for (i = 0; i < m->np; i++) {
		int k = o->par[i].kind & 7;

		scale[k] += fabs(o->par[i].value);
		count[k]++;
	}
	for (i = 0; i < 8; i++)
		scale[i] = count[i] > 0 ? scale[i] / count[i] : 0;
	for (i = 0; i < m->np; i++) {
		double a = o->par[i].value, b = m->par[i].value;
		double v = fabs(b - a) / (fabs(a) + scale[o->par[i].kind & 7] +
		    1e-300);

		if (!(v > 1e-9))
			continue;
		/* Into best[], largest first, MOVED_SHOWN at most. */
		if (nb < MOVED_SHOWN)
			nb++;
		else if (v <= score[nb - 1])
			continue;
		for (j = nb - 1; j > 0 && score[j - 1] < v; j--) {
			score[j] = score[j - 1];
			best[j] = best[j - 1];
		}
		score[j] = v;
		best[j] = i;
	}
	if (nb == 0) {
		printf("moved: nothing\n");
		return;
	}
	printf("moved most:");
	for (j = 0; j < nb; j++)
		printf("%s %s %.4g -> %.4g", j ? "," : "",
		    model_param_name(m, best[j], name, sizeof name),
		    o->par[best[j]].value, m->par[best[j]].value);
	printf(" ('undo' goes back)\n");
}

void
cmd_undo_after(session *s, undo_snap *snap, unsigned flags, const char *why,
    int rc)
{
	unsigned saved = (flags & CMD_MARKS_SAVED ? UNDO_SAVED_CURRENT : 0) |
	    (flags & CMD_MARKS_ALL_SAVED ? UNDO_SAVED_ALL : 0);
	int changed;

	if (snap->skipped)
		return;
	changed = undo_after(s, snap, why, saved, rc);
	if (changed && rc == CMD_OK && (flags & CMD_SHOWS_MOVED))
		print_moved(s, snap);
	/* The commands of a sourced script are undone with it. */
	if (changed && cmd_nesting() == 1)
		undo_keep(s, snap);
	else
		undo_snap_free(snap);
}

int
cmd_undo(session *s, int argc, char **argv)
{
	char what[sizeof ((undo_snap *)0)->what];
	int left, rc;

	if (argc != 1)
		return cmd_usage(s, cmd_find("undo"));
	rc = undo_pop(s, what, sizeof what, &left);
	if (rc == BD_ERR_RANGE)
		return cmd_error(s, "undo: nothing to undo (no command has "
		    "changed a model, or every change is undone)");
	if (rc != BD_OK)
		return cmd_error(s, "out of memory");
	printf("undo: the models as before '%s' (current %s; %d more to "
	    "undo)\n", what, S_MODEL(s)->name, left);
	return CMD_OK;
}
