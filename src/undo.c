/* undo.c - snapshots of the models around commands, undo, modified
 * models (see undo.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "modelfile.h"
#include "undo.h"

/* Entries listed after a fit. */
#define MOVED_SHOWN 5

struct undo_state {
	undo_snap entry[UNDO_MAX];	/* oldest first */
	int n;
	/* Modified models, by name, with the command that last changed
	 * each. */
	char name[SESSION_MAX_MODELS][MODEL_NAME_MAX];
	char why[SESSION_MAX_MODELS][24];
	int dirty[SESSION_MAX_MODELS];
	int nnames;
};

/* The undo state of s, made on first use; NULL when out of memory. */
static struct undo_state *
state(session *s)
{
	if (s->undo == NULL)
		s->undo = calloc(1, sizeof *s->undo);
	return s->undo;
}

static void
snap_free(undo_snap *snap)
{
	free(snap->models);
	snap->models = NULL;
}

/* Whether a and b are the same model: topology, names and every
 * parameter with its bounds and flag. */
static int
model_same(const model *a, const model *b)
{
	int i;

	if (strcmp(a->name, b->name) != 0 || a->nseg != b->nseg ||
	    a->nconn != b->nconn || a->head != b->head ||
	    a->nforce != b->nforce || a->np != b->np ||
	    memcmp(a->sensor, b->sensor, sizeof a->sensor) != 0 ||
	    memcmp(a->force, b->force, (size_t)a->nforce * sizeof *a->force) ||
	    memcmp(a->conn, b->conn, (size_t)a->nconn * sizeof *a->conn))
		return 0;
	for (i = 0; i < a->nseg; i++)
		if (strcmp(a->seg[i].name, b->seg[i].name) != 0 ||
		    a->seg[i].mass != b->seg[i].mass)
			return 0;
	for (i = 0; i < a->np; i++) {
		const model_param *p = &a->par[i], *q = &b->par[i];

		if (p->value != q->value || p->lo != q->lo || p->hi != q->hi ||
		    p->frozen != q->frozen || p->kind != q->kind ||
		    p->owner != q->owner || p->row != q->row || p->col != q->col)
			return 0;
	}
	return 1;
}

/* The model of snap named name, or NULL. */
static const model *
snap_find(const undo_snap *snap, const char *name)
{
	int i;

	for (i = 0; snap->models != NULL && i < snap->nmodels; i++)
		if (strcmp(snap->models[i].name, name) == 0)
			return &snap->models[i];
	return NULL;
}

/* Index of name among the tracked names, or -1. */
static int
tracked(const struct undo_state *u, const char *name)
{
	int i;

	for (i = 0; i < u->nnames; i++)
		if (strcmp(u->name[i], name) == 0)
			return i;
	return -1;
}

/* Whether the session's model named name is modified. */
static int
is_dirty(session *s, const char *name)
{
	struct undo_state *u = state(s);
	int i = u != NULL ? tracked(u, name) : -1;

	return i >= 0 && u->dirty[i];
}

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
 * when the command is not to run. */
static int
guard_load_model(session *s, const char *path)
{
	model *m = malloc(sizeof *m);
	bd_error err;
	char copy[MODEL_NAME_MAX], q[256];
	int i, run = 1;

	if (m == NULL)
		return 1;
	model_init(m, NULL);
	if (modelfile_read(m, path, &err) != BD_OK ||
	    (i = session_find_model(s, m->name)) < 0 ||
	    !is_dirty(s, m->name) || model_same(m, s->models[i])) {
		free(m);	/* the command reports a bad file itself */
		return 1;
	}
	if (s->interactive && cmd_nesting() == 1) {
		snprintf(q, sizeof q, "model %s has changes not saved (last: "
		    "%s); replace it with %s? [y/N] ", m->name,
		    state(s)->why[tracked(state(s), m->name)], path);
		run = cmd_confirm(s, q) == 1;
		if (!run)
			printf("load model: kept %s as it is (clone it, or "
			    "save model FILE, to keep both)\n", m->name);
	} else {
		copy_name(s, m->name, copy, sizeof copy);
		cmd_warn(s, "model %s has changes not saved; they are kept "
		    "as model %s", m->name, copy);
		snprintf(s->models[i]->name, MODEL_NAME_MAX, "%s", copy);
		if ((i = tracked(state(s), m->name)) >= 0)
			snprintf(state(s)->name[i], MODEL_NAME_MAX, "%s", copy);
	}
	free(m);
	return run;
}

int
undo_before(session *s, undo_snap *snap, int n, char **w)
{
	int i, len = 0;

	memset(snap, 0, sizeof *snap);
	if (strcmp(w[0], "undo") == 0)
		return 1;
	snap->nmodels = s->nmodels;
	snap->cur = s->cur;
	snap->models = malloc((size_t)s->nmodels * sizeof *snap->models);
	for (i = 0; snap->models != NULL && i < s->nmodels; i++)
		memcpy(&snap->models[i], s->models[i], sizeof(model));
	for (i = 0; i < n && len < (int)sizeof snap->what - 1; i++)
		len += snprintf(snap->what + len, sizeof snap->what - len,
		    "%s%s", i ? " " : "", w[i]);
	if (n == 3 && strcmp(w[0], "load") == 0 && strcmp(w[1], "model") == 0 &&
	    !guard_load_model(s, w[2])) {
		snap_free(snap);
		snap->skipped = 1;
		return 0;
	}
	return 1;
}

/* Prints the entries of the current model that moved most from its
 * state in snap: the change of each against its old size plus the mean
 * size of its kind, so that an entry leaving zero counts too. */
static void
print_moved(session *s, const undo_snap *snap)
{
	const model *m = S_MODEL(s), *o = snap_find(snap, m->name);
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

/* Brings the modified flags up to date after a command that left the
 * models as they are in s, from snap before it. */
static void
track(session *s, const undo_snap *snap, int n, char **w, int rc)
{
	struct undo_state *u = state(s), old;
	int i, k;

	if (u == NULL)
		return;
	old = *u;
	u->nnames = s->nmodels;
	for (i = 0; i < s->nmodels; i++) {
		const model *m = s->models[i], *o = snap_find(snap, m->name);

		snprintf(u->name[i], MODEL_NAME_MAX, "%s", m->name);
		k = tracked(&old, m->name);
		u->dirty[i] = k >= 0 && old.dirty[k];
		snprintf(u->why[i], sizeof u->why[i], "%s", k >= 0 ?
		    old.why[k] : "");
		if ((o == NULL && snap->models != NULL) ||
		    (o != NULL && !model_same(o, m))) {
			u->dirty[i] = 1;
			snprintf(u->why[i], sizeof u->why[i], "%s", w[0]);
		}
	}
	if (rc != CMD_OK || n < 2)
		return;
	if ((strcmp(w[0], "load") == 0 && strcmp(w[1], "model") == 0) ||
	    (strcmp(w[0], "save") == 0 && (strcmp(w[1], "model") == 0 ||
	    strcmp(w[1], "params") == 0)))
		u->dirty[s->cur] = 0;
	if (strcmp(w[0], "save") == 0 && strcmp(w[1], "session") == 0)
		for (i = 0; i < u->nnames; i++)
			u->dirty[i] = 0;
}

void
undo_after(session *s, undo_snap *snap, int n, char **w, int rc)
{
	struct undo_state *u = state(s);
	int i, changed;

	if (snap->skipped)
		return;
	if (strcmp(w[0], "undo") == 0 || snap->models == NULL) {
		if (strcmp(w[0], "undo") != 0)
			track(s, snap, n, w, rc);
		snap_free(snap);
		return;
	}
	changed = snap->nmodels != s->nmodels || snap->cur != s->cur;
	for (i = 0; i < s->nmodels && !changed; i++)
		changed = !model_same(&snap->models[i], s->models[i]);
	track(s, snap, n, w, rc);
	if (changed && rc == CMD_OK && (strcmp(w[0], "fit") == 0 ||
	    strcmp(w[0], "refine") == 0 || strcmp(w[0], "ga") == 0))
		print_moved(s, snap);
	/* The commands of a sourced script are undone with it. */
	if (!changed || u == NULL || cmd_nesting() > 1) {
		snap_free(snap);
		return;
	}
	if (u->n == UNDO_MAX) {
		snap_free(&u->entry[0]);
		memmove(u->entry, u->entry + 1, (UNDO_MAX - 1) * sizeof *u->entry);
		u->n--;
	}
	u->entry[u->n++] = *snap;
	snap->models = NULL;
}

int
undo_modified(const session *s, char *buf, size_t size)
{
	const struct undo_state *u = s->undo;
	int i, n = 0;
	size_t len = 0;

	if (size > 0)
		buf[0] = '\0';
	for (i = 0; u != NULL && i < u->nnames; i++)
		if (u->dirty[i] && session_find_model(s, u->name[i]) >= 0) {
			if (len < size)
				len += snprintf(buf + len, size - len, "%s%s",
				    n ? ", " : "", u->name[i]);
			n++;
		}
	return n;
}

void
undo_free(session *s)
{
	struct undo_state *u = s->undo;
	int i;

	if (u == NULL)
		return;
	for (i = 0; i < u->n; i++)
		snap_free(&u->entry[i]);
	free(u);
	s->undo = NULL;
}

int
cmd_undo(session *s, int argc, char **argv)
{
	struct undo_state *u = state(s);
	undo_snap *e;
	int i, touched[SESSION_MAX_MODELS];

	if (argc != 1)
		return cmd_usage(s, cmd_find("undo"));
	if (u == NULL || u->n == 0)
		return cmd_error(s, "undo: nothing to undo (no command has "
		    "changed a model, or every change is undone)");
	e = &u->entry[u->n - 1];
	/* A model that undo changes is modified afterwards. */
	for (i = 0; i < e->nmodels; i++) {
		int j = session_find_model(s, e->models[i].name);

		touched[i] = j < 0 || !model_same(&e->models[i], s->models[j]);
	}
	/* The snapshot's models take the place of the session's. */
	for (i = e->nmodels; i < s->nmodels; i++) {
		free(s->models[i]);
		s->models[i] = NULL;
	}
	for (i = 0; i < e->nmodels; i++) {
		if (i >= s->nmodels &&
		    (s->models[i] = malloc(sizeof(model))) == NULL) {
			s->nmodels = i;
			return cmd_error(s, "out of memory");
		}
		memcpy(s->models[i], &e->models[i], sizeof(model));
	}
	s->nmodels = e->nmodels;
	s->cur = e->cur;
	printf("undo: the models as before '%s' (current %s; %d more to "
	    "undo)\n", e->what, S_MODEL(s)->name, u->n - 1);
	snap_free(e);
	u->n--;
	for (i = 0; i < s->nmodels; i++) {
		int k = tracked(u, s->models[i]->name);

		if (!touched[i])
			continue;
		if (k < 0 && u->nnames < SESSION_MAX_MODELS) {
			k = u->nnames++;
			snprintf(u->name[k], MODEL_NAME_MAX, "%s",
			    s->models[i]->name);
		}
		if (k >= 0) {
			u->dirty[k] = 1;
			snprintf(u->why[k], sizeof u->why[k], "undo");
		}
	}
	return CMD_OK;
}
