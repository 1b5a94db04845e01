/* session.c - session state. */
#include <stdlib.h>
#include <string.h>

#include "dataset.h"
#include "fitlog.h"
#include "fitprob.h"
#include "joint.h"
#include "session.h"

int
session_init(session *s)
{
	memset(s, 0, sizeof *s);
	s->models[0] = malloc(sizeof(model));
	if (s->models[0] == NULL)
		return BD_ERR_NOMEM;
	model_paper15(s->models[0]);
	if ((s->fits = fitlog_alloc()) == NULL) {
		free(s->models[0]);
		return BD_ERR_NOMEM;
	}
	s->nmodels = 1;
	s->cur = 0;
	s->seed = 1;
	s->objective = FIT_OBJ_AUTO;
	s->resolved = 1;	/* physical by default: constrain none resolved */
	s->script = "<stdin>";
	return BD_OK;
}

void
session_free(session *s)
{
	int i;

	for (i = 0; i < s->nmodels; i++)
		free(s->models[i]);
	for (i = 0; i < s->nsets; i++)
		dataset_free(s->sets[i]);
	table_free(s->data);
	joint_state_free(s->joint);
	fitlog_free(s->fits);
	if (s->undo_free != NULL)
		s->undo_free(s);
	memset(s, 0, sizeof *s);
}

int
session_find_model(const session *s, const char *name)
{
	int i;

	for (i = 0; i < s->nmodels; i++)
		if (strcmp(s->models[i]->name, name) == 0)
			return i;
	return -1;
}

int
session_put_model(session *s, const model *m)
{
	int i = session_find_model(s, m->name);

	if (i < 0) {
		if (s->nmodels >= SESSION_MAX_MODELS)
			return BD_ERR_RANGE;
		s->models[s->nmodels] = malloc(sizeof(model));
		if (s->models[s->nmodels] == NULL)
			return BD_ERR_NOMEM;
		i = s->nmodels++;
	}
	if (s->models[i] != m)
		memcpy(s->models[i], m, sizeof *m);
	return i;
}

void
session_use_interrupt(session *s)
{
	s->interrupt_used = 1;
	session_interrupted = 0;
}

int
session_find_data(const session *s, const char *name)
{
	int i;

	for (i = 0; i < s->nsets; i++)
		if (strcmp(s->sets[i]->name, name) == 0)
			return i;
	return -1;
}

const char *
session_data_name(const session *s)
{
	return s->nsets > 0 ? s->sets[s->curset]->name : NULL;
}

/* Makes set i current with view v. */
static void
make_current(session *s, int i, table *v)
{
	if (s->nsets > 0 && s->curset != i)
		memcpy(s->sets[s->curset]->jstar, s->jstar, sizeof s->jstar);
	table_free(s->data);
	s->data = v;
	s->curset = i;
	memcpy(s->jstar, s->sets[i]->jstar, sizeof s->jstar);
}

int
session_put_data(session *s, int i, dataset *d, bd_error *err)
{
	table *v;
	int rc;

	if (i >= SESSION_MAX_DATA || (i != s->nsets && i != s->curset))
		return bd_fail(err, BD_ERR_RANGE, "at most %d data sets",
		    SESSION_MAX_DATA);
	if ((rc = dataset_view(d, &v, err)) != BD_OK)
		return rc;
	/* new data bring no per-set values (joint.h) */
	joint_state_forget_set(s->joint, d->name);
	if (i == s->nsets)
		s->sets[s->nsets++] = d;
	else {
		joint_state_forget_set(s->joint, s->sets[i]->name);
		dataset_free(s->sets[i]);
		s->sets[i] = d;
	}
	make_current(s, i, v);
	return BD_OK;
}

int
session_use_data(session *s, int i, bd_error *err)
{
	table *v;
	int rc = dataset_view(s->sets[i], &v, err);

	if (rc == BD_OK)
		make_current(s, i, v);
	return rc;
}

int
session_drop_data(session *s, int i, bd_error *err)
{
	int next = i != s->curset ? s->curset : i > 0 ? i - 1 : 1, rc;
	table *v = NULL;

	if (i == s->curset && next < s->nsets &&
	    (rc = dataset_view(s->sets[next], &v, err)) != BD_OK)
		return rc;
	if (i == s->curset) {
		table_free(s->data);
		s->data = v;
		if (v != NULL)
			memcpy(s->jstar, s->sets[next]->jstar, sizeof s->jstar);
		else
			memset(s->jstar, 0, sizeof s->jstar);
	}
	joint_state_forget_set(s->joint, s->sets[i]->name);
	dataset_free(s->sets[i]);
	memmove(&s->sets[i], &s->sets[i + 1],
	    (size_t)(s->nsets - i - 1) * sizeof s->sets[0]);
	s->nsets--;
	s->curset = s->nsets == 0 ? 0 : next > i ? next - 1 : next;
	return BD_OK;
}

int
session_refresh_data(session *s, bd_error *err)
{
	table *v;
	int rc = dataset_view(s->sets[s->curset], &v, err), ch;

	if (rc != BD_OK)
		return rc;
	table_free(s->data);
	s->data = v;
	for (ch = 0; ch < CH_COUNT; ch++)
		s->jstar[ch] = s->sets[s->curset]->jstar[ch] = 0.0;
	return BD_OK;
}
