/* session.c - session state. */
#include <stdlib.h>
#include <string.h>

#include "fitlog.h"
#include "fitprob.h"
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
	table_free(s->data);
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
