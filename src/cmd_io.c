/* cmd_io.c - load, save, import, export: files in and out. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "modelfile.h"
#include "params.h"
#include "response.h"
#include "table.h"
#include "util.h"

static const char *const load_words[] = { "data", "params", "model", NULL };
static const char *const save_words[] = { "params", "model", "session",
	NULL };
static const char *const import_words[] = { "table2", NULL };
static const char *const export_words[] = { "model", NULL };

static void
describe_table(const table *t, char *buf, size_t size)
{
	int ch;

	buf[0] = '\0';
	for (ch = 0; ch < CH_COUNT; ch++)
		if (t->val[ch] != NULL) {
			strncat(buf, " ", size - strlen(buf) - 1);
			strncat(buf, channel_name(ch), size - strlen(buf) - 1);
			if (t->sd[ch] != NULL)
				strncat(buf, "(+sd)", size - strlen(buf) - 1);
		}
}

static int
load_data(session *s, const char *path)
{
	table *t = NULL;
	bd_error err;
	char chans[128];
	int ch;

	if (table_read(path, &t, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	table_free(s->data);
	s->data = t;
	/* J_i* belong to the data they were fitted to. */
	for (ch = 0; ch < CH_COUNT; ch++)
		s->jstar[ch] = 0.0;
	describe_table(t, chans, sizeof chans);
	if (!s->quiet)
		printf("data: %s: %d frequencies, %g to %g Hz;%s\n", path, t->n,
		    t->freq[0], t->freq[t->n - 1], chans);
	return CMD_OK;
}

static int
load_model(session *s, const char *path)
{
	model *m = malloc(sizeof *m);
	bd_error err;
	int i;

	if (m == NULL)
		return cmd_error(s, "out of memory");
	model_init(m, NULL);
	if (modelfile_read(m, path, &err) != BD_OK) {
		free(m);
		return cmd_error(s, "%s", err.msg);
	}
	i = cmd_keep_model(s, m, NULL);
	free(m);
	if (i < 0)
		return CMD_FAIL;
	s->cur = i;
	if (!s->quiet)
		printf("model: %s: %d segments, %d connections, %d parameters\n",
		    S_MODEL(s)->name, S_MODEL(s)->nseg, S_MODEL(s)->nconn,
		    S_MODEL(s)->np);
	return CMD_OK;
}

static int
cmd_load(session *s, int argc, char **argv)
{
	bd_error err;

	if (argc != 3)
		return cmd_usage(s, cmd_find("load"));
	if (strcmp(argv[1], "data") == 0)
		return load_data(s, argv[2]);
	if (strcmp(argv[1], "model") == 0)
		return load_model(s, argv[2]);
	if (strcmp(argv[1], "params") == 0) {
		if (params_read(S_MODEL(s), argv[2], &err) != BD_OK)
			return cmd_error(s, "%s", err.msg);
		return CMD_OK;
	}
	return cmd_error(s, "load: '%s' is not data, params or model", argv[1]);
}

/* Writes a script that replays the session: each model to a file beside
 * it (PATH.NAME.model), then the data, J_i*, settings and the current
 * model.  Paths are absolute so the script runs from anywhere. */
static int
save_session(session *s, const char *path)
{
	atomic_file af;
	bd_error err;
	char *dir, *abs_dir, *base, *slash, *mpath;
	size_t n;
	int i, ch;

	dir = strdup(path);
	if (dir == NULL)
		return cmd_error(s, "out of memory");
	slash = strrchr(dir, '/');
	base = slash ? slash + 1 : dir;
	if (slash)
		*slash = '\0';
	abs_dir = realpath(slash ? (dir[0] ? dir : "/") : ".", NULL);
	if (abs_dir == NULL || strchr(abs_dir, '"') || strchr(base, '"')) {
		free(dir);
		free(abs_dir);
		return cmd_error(s, "%s: cannot resolve its directory", path);
	}
	n = strlen(abs_dir) + strlen(base) + MODEL_NAME_MAX + 16;
	mpath = malloc(n);
	if (mpath == NULL || atomic_open(&af, path, &err) != BD_OK) {
		free(dir);
		free(abs_dir);
		free(mpath);
		return mpath ? cmd_error(s, "%s", err.msg) :
		    cmd_error(s, "out of memory");
	}
	fprintf(af.fp, "# biodyn session: replay with 'biodyn %s'\n", base);
	for (i = 0; i < s->nmodels; i++) {
		snprintf(mpath, n, "%s/%s.%s.model", abs_dir, base,
		    s->models[i]->name);
		if (modelfile_write(s->models[i], mpath, &err) != BD_OK) {
			atomic_abort(&af);
			free(dir);
			free(abs_dir);
			free(mpath);
			return cmd_error(s, "%s", err.msg);
		}
		fprintf(af.fp, "load model \"%s\"\n", mpath);
	}
	if (s->data != NULL && s->data->path != NULL) {
		char *dp = realpath(s->data->path, NULL);

		if (dp != NULL && strchr(dp, '"') == NULL)
			fprintf(af.fp, "load data \"%s\"\n", dp);
		else
			cmd_warn(s, "%s: data path not saved", s->data->path);
		free(dp);
	}
	for (ch = 0; ch < CH_COUNT; ch++)
		if (s->jstar[ch] > 0.0)
			fprintf(af.fp, "jstar %s %.17g\n", channel_name(ch),
			    s->jstar[ch]);
	fprintf(af.fp, "objective %s\n", cmd_objective_names[s->objective]);
	if (s->margin > 0.0)
		fprintf(af.fp, "constrain %s margin=%.17g\n",
		    cmd_constraint_names[s->constraint], s->margin);
	else
		fprintf(af.fp, "constrain %s\n",
		    cmd_constraint_names[s->constraint]);
	fprintf(af.fp, "seed %lu\nuse %s\n", s->seed, S_MODEL(s)->name);
	free(dir);
	free(abs_dir);
	free(mpath);
	if (atomic_commit(&af, &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	return CMD_OK;
}

static int
cmd_save(session *s, int argc, char **argv)
{
	bd_error err;
	int rc;

	if (argc != 3)
		return cmd_usage(s, cmd_find("save"));
	if (strcmp(argv[1], "session") == 0)
		return save_session(s, argv[2]);
	if (strcmp(argv[1], "params") == 0)
		rc = params_write(S_MODEL(s), argv[2], &err);
	else if (strcmp(argv[1], "model") == 0)
		rc = modelfile_write(S_MODEL(s), argv[2], &err);
	else
		return cmd_error(s, "save: '%s' is not params, model or session",
		    argv[1]);
	if (rc != BD_OK)
		return cmd_error(s, "%s", err.msg);
	return CMD_OK;
}

static int
cmd_import(session *s, int argc, char **argv)
{
	bd_error err;

	if (argc != 3 || strcmp(argv[1], "table2") != 0)
		return cmd_usage(s, cmd_find("import"));
	if (params_import_table2(S_MODEL(s), argv[2], &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	return CMD_OK;
}

static int
cmd_export(session *s, int argc, char **argv)
{
	const model *m = S_MODEL(s);
	response_ws *ws;
	table *t;
	double *out;
	bd_error err;
	int ch, k, rc;

	if (argc != 3 || strcmp(argv[1], "model") != 0)
		return cmd_usage(s, cmd_find("export"));
	if (s->data == NULL)
		return cmd_error(s, "export model: no data loaded (the model is "
		    "written at the data's frequencies)");
	t = table_alloc(s->data->n);
	ws = response_alloc(m, s->data->n);
	out = malloc(sizeof *out * CH_COUNT * (size_t)s->data->n);
	if (t == NULL || ws == NULL || out == NULL) {
		table_free(t);
		response_free(ws);
		free(out);
		return cmd_error(s, "out of memory");
	}
	memcpy(t->freq, s->data->freq, sizeof *t->freq * (size_t)t->n);
	rc = response_eval(m, NULL, t->freq, t->n, out, ws);
	if (rc == BD_OK || rc == BD_ERR_SINGULAR) {
		for (ch = 0; ch < CH_COUNT && rc != BD_ERR_NOMEM; ch++)
			if (table_add_column(t, ch, 0) != BD_OK)
				rc = BD_ERR_NOMEM;
			else
				for (k = 0; k < t->n; k++)
					t->val[ch][k] = out[ch * t->n + k];
	}
	if (rc == BD_ERR_SINGULAR)
		cmd_warn(s, "the system is singular at some frequencies; "
		    "those rows are nan");
	if (rc == BD_OK || rc == BD_ERR_SINGULAR)
		rc = table_write(argv[2], t, &err) == BD_OK ? CMD_OK :
		    cmd_error(s, "%s", err.msg);
	else
		rc = cmd_error(s, "export model: %s", bd_strerror(rc));
	table_free(t);
	response_free(ws);
	free(out);
	return rc;
}

const cmd cmd_table_io[] = {
	{ "load", "load data|params|model FILE", "read a data table, "
	  "parameters or a model",
	  "load data replaces the measured data (and forgets the J_i*);\n"
	  "load params sets the listed entries of the current model, all or\n"
	  "nothing; load model reads a model file and makes it current.",
	  cmd_load, load_words },
	{ "save", "save params|model|session FILE", "write the parameters, "
	  "the model, or a script that replays the session",
	  "Every file is written to a temporary file and renamed.  save session\n"
	  "writes FILE, a biodyn script, and FILE.NAME.model for each model;\n"
	  "running the script restores the models, parameters, flags, bounds,\n"
	  "data, J_i*, objective, constraint, seed and current model.",
	  cmd_save, save_words },
	{ "import", "import table2 FILE", "read K and C in the paper's "
	  "Table 2 layout", "Rows k_{ij} VALUE c_{ij} VALUE; i is the "
	  "connection, j = 1..9 row-major\nover the paper's (x, z, y) order.",
	  cmd_import, import_words },
	{ "export", "export model FILE", "write the model's responses at the "
	  "data frequencies", NULL, cmd_export, export_words },
	{ NULL }
};
