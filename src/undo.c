/* undo.c - snapshots of the models around commands, undo, modified
 * models (see undo.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "joint.h"
#include "undo.h"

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

static void free_state(session *s);

/* The undo state of s, made on first use; NULL when out of memory. */
static struct undo_state *
state(session *s)
{
	if (s->undo == NULL && (s->undo = calloc(1, sizeof *s->undo)) != NULL)
		s->undo_free = free_state;
	return s->undo;
}

void
undo_snap_free(undo_snap *snap)
{
	free(snap->models);
	snap->models = NULL;
	joint_state_free(snap->joint);
	snap->joint = NULL;
}

int
undo_model_same(const model *a, const model *b)
{
	int i;

	if (strcmp(a->name, b->name) != 0 || a->nseg != b->nseg ||
	    a->nconn != b->nconn || a->head != b->head ||
	    a->nforce != b->nforce || a->np != b->np || a->tilt != b->tilt ||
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

const model *
undo_snap_find(const undo_snap *snap, const char *name)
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

int
undo_is_modified(session *s, const char *name, const char **why)
{
	struct undo_state *u = state(s);
	int i = u != NULL ? tracked(u, name) : -1;

	if (why != NULL)
		*why = i >= 0 ? u->why[i] : "";
	return i >= 0 && u->dirty[i];
}

void
undo_renamed(session *s, const char *from, const char *to)
{
	struct undo_state *u = state(s);
	int i = u != NULL ? tracked(u, from) : -1;

	if (i >= 0)
		snprintf(u->name[i], MODEL_NAME_MAX, "%s", to);
}

void
undo_before(session *s, undo_snap *snap, int take, int n, char **w)
{
	int i, len = 0, failed;

	memset(snap, 0, sizeof *snap);
	if (!take)
		return;
	snap->nmodels = s->nmodels;
	snap->cur = s->cur;
	snap->models = malloc((size_t)s->nmodels * sizeof *snap->models);
	for (i = 0; snap->models != NULL && i < s->nmodels; i++)
		memcpy(&snap->models[i], s->models[i], sizeof(model));
	snap->joint = joint_state_copy(s->joint, &failed);
	if (failed)
		undo_snap_free(snap);	/* no snapshot rather than half a one */
	for (i = 0; i < n && len < (int)sizeof snap->what - 1; i++)
		len += snprintf(snap->what + len, sizeof snap->what - len,
		    "%s%s", i ? " " : "", w[i]);
}

/* Brings the modified flags up to date after a command that left the
 * models as they are in s, from snap before it. */
static void
track(session *s, const undo_snap *snap, const char *why, unsigned saved,
    int rc)
{
	struct undo_state *u = state(s), old;
	int i, k;

	if (u == NULL)
		return;
	old = *u;
	u->nnames = s->nmodels;
	for (i = 0; i < s->nmodels; i++) {
		const model *m = s->models[i], *o = undo_snap_find(snap, m->name);

		snprintf(u->name[i], MODEL_NAME_MAX, "%s", m->name);
		k = tracked(&old, m->name);
		u->dirty[i] = k >= 0 && old.dirty[k];
		snprintf(u->why[i], sizeof u->why[i], "%s", k >= 0 ?
		    old.why[k] : "");
		if ((o == NULL && snap->models != NULL) ||
		    (o != NULL && !undo_model_same(o, m))) {
			u->dirty[i] = 1;
			snprintf(u->why[i], sizeof u->why[i], "%s", why);
		}
	}
	if (rc != 0)
		return;
	if (saved & UNDO_SAVED_CURRENT)
		u->dirty[s->cur] = 0;
	if (saved & UNDO_SAVED_ALL)
		for (i = 0; i < u->nnames; i++)
			u->dirty[i] = 0;
}

int
undo_after(session *s, undo_snap *snap, const char *why, unsigned saved,
    int rc)
{
	int i, changed;

	if (snap->models == NULL) {
		track(s, snap, why, saved, rc);
		return 0;
	}
	changed = snap->nmodels != s->nmodels || snap->cur != s->cur;
	for (i = 0; i < s->nmodels && !changed; i++)
		changed = !undo_model_same(&snap->models[i], s->models[i]);
	if (!changed)
		changed = !joint_state_same(snap->joint, s->joint);
	track(s, snap, why, saved, rc);
	return changed;
}

void
undo_keep(session *s, undo_snap *snap)
{
	struct undo_state *u = state(s);

	if (snap->models == NULL || u == NULL) {
		undo_snap_free(snap);
		return;
	}
	if (u->n == UNDO_MAX) {
		undo_snap_free(&u->entry[0]);
		memmove(u->entry, u->entry + 1, (UNDO_MAX - 1) * sizeof *u->entry);
		u->n--;
	}
	u->entry[u->n++] = *snap;
	snap->models = NULL;
	snap->joint = NULL;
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

static void
free_state(session *s)
{
	struct undo_state *u = s->undo;
	int i;

	if (u == NULL)
		return;
	for (i = 0; i < u->n; i++)
		undo_snap_free(&u->entry[i]);
	free(u);
	s->undo = NULL;
}

int
undo_pop(session *s, char *what, size_t size, int *left)
{
	struct undo_state *u = state(s);
	undo_snap *e;
	int i, touched[SESSION_MAX_MODELS];

	if (u == NULL || u->n == 0)
		return BD_ERR_RANGE;
	e = &u->entry[u->n - 1];
	/* A model that undo changes is modified afterwards. */
	for (i = 0; i < e->nmodels; i++) {
		int j = session_find_model(s, e->models[i].name);

		touched[i] = j < 0 || !undo_model_same(&e->models[i], s->models[j]);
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
			return BD_ERR_NOMEM;
		}
		memcpy(s->models[i], &e->models[i], sizeof(model));
	}
	s->nmodels = e->nmodels;
	s->cur = e->cur;
	joint_state_free(s->joint);
	s->joint = e->joint;
	e->joint = NULL;
	snprintf(what, size, "%s", e->what);
	undo_snap_free(e);
	u->n--;
	*left = u->n;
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
	return BD_OK;
}
