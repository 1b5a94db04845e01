/* cmd_io.c - load, save, import: files in and out (export is in
 * cmd_eval.c). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cmd_data.h"
#include "fitprob.h"
#include "modelfile.h"
#include "params.h"
#include "sessionfile.h"
#include "table.h"
#include "ties.h"

static const char *const load_words[] = { "data", "params", "model",
	"session", NULL };
static const char *const save_words[] = { "params", "model", "session",
	NULL };
static const char *const import_words[] = { "table2", NULL };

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
	model_keep_start(m);
	i = cmd_keep_model(s, m, NULL);
	free(m);
	if (i < 0)
		return CMD_FAIL;
	s->cur = i;
	if (!s->quiet)
		printf("model: %s: %d segments, %d connections, %d parameters\n",
		    S_MODEL(s)->name, S_MODEL(s)->nseg, S_MODEL(s)->nconn,
		    model_param_count(S_MODEL(s)));
	return CMD_OK;
}

static int
cmd_load(session *s, int argc, char **argv)
{
	bd_error err;

	if (argc != 3)
		return cmd_usage(s, cmd_find("load"));
	if (strcmp(argv[1], "data") == 0)
		return cmd_data_load(s, argv[2]);
	if (strcmp(argv[1], "model") == 0)
		return load_model(s, argv[2]);
	if (strcmp(argv[1], "params") == 0) {
		if (params_read(S_MODEL(s), argv[2], &err) == BD_OK)
			ties_refresh(S_MODEL(s));
		else
			return cmd_error(s, "%s", err.msg);
		return CMD_OK;
	}
	if (strcmp(argv[1], "session") == 0) {
		int lock = sessionfile_read_lock(argv[2]), rc;

		rc = cmd_source(s, argv[2]);	/* cli_report.c */
		sessionfile_read_unlock(lock);
		return rc;
	}
	return cmd_error(s, "load: '%s' is not data, params, model or session",
	    argv[1]);
}

static int
cmd_save(session *s, int argc, char **argv)
{
	bd_error err;
	int rc;

	if (argc != 3)
		return cmd_usage(s, cmd_find("save"));
	cmd_warn_replaces_data(s, argv[2]);
	if (strcmp(argv[1], "session") == 0)
		return sessionfile_save(s, argv[2]);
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
	const model *m = S_MODEL(s);
	char names[200], nm[64];
	int i, out = 0;
	size_t len = 0;

	if (argc != 3 || strcmp(argv[1], "table2") != 0)
		return cmd_usage(s, cmd_find("import"));
	if (params_import_table2(S_MODEL(s), argv[2], &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	ties_refresh(S_MODEL(s));
	/* Table 2 is loaded as printed, negative diagonal entries and all;
	 * a fit would start by moving them onto their bounds. */
	names[0] = '\0';
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		if (p->value >= p->lo && p->value <= p->hi)
			continue;
		if (out++ < 4 && len < sizeof names)
			len += (size_t)snprintf(names + len, sizeof names - len,
			    "%s%s %g (bounds [%g, %g])", out > 1 ? ", " : "",
			    model_param_name(m, i, nm, sizeof nm), p->value,
			    p->lo, p->hi);
	}
	if (out > 0)
		cmd_warn(s, "%d of the imported values lie outside their "
		    "bounds: %s%s; a fit moves them onto the bounds first "
		    "('show SEL' gives an entry's bounds)", out, names,
		    out > 4 ? ", ..." : "");
	return CMD_OK;
}

static const cmd_sub load_subs[] = {
	{ "model", CMD_MARKS_SAVED | CMD_REPLACES_MODEL },
	{ "session", CMD_MARKS_ALL_SAVED }, { NULL, 0 }
};

static const cmd_sub save_subs[] = {
	{ "model", CMD_MARKS_SAVED }, { "params", CMD_MARKS_SAVED },
	{ "session", CMD_MARKS_ALL_SAVED }, { NULL, 0 }
};

static const cmd_sub import_subs[] = {
	{ "table2", CMD_ARG1(ARG_FILE) }, { NULL, 0 }
};

const cmd cmd_table_io[] = {
	{ "load", "load data [NAME=]FILE|params|model|session FILE", "read a "
	  "data table, "
	  "parameters, a model, or a saved session",
	  "load data FILE replaces the current data set (and forgets its J_i*)\n"
	  "and names it after the file; load data NAME=FILE adds the set NAME\n"
	  "and makes it current (see 'help data');\n"
	  "load params sets the listed entries of the current model, all or\n"
	  "nothing; load model reads a model file and makes it current.\n"
	  "Model files: segment NAME MASS, connection FROM TO [AXES] (AXES:\n"
	  "the axes it acts along, like z; its other entries do not exist),\n"
	  "seatmass M (m.seat: a mass fixed to the seat, added to the APMS),\n"
	  "rotation N pitch|roll (connection N's end segment pitches or rolls\n"
	  "about a joint at its point: KrN[pitch] CrN[pitch] I.SEG[pitch]\n"
	  "h.SEG h.sensor), sensor height H (the head sensor's height above\n"
	  "its joint), sensor tilt on|off (count g theta of the tilted sensor),\n"
	  "head, force, loss, sensor and parameter lines.  Published models,\n"
	  "each with its citation, ship in share/models (see its README).\n"
	  "load session runs a script from 'save session' (as source does).",
	  cmd_load, load_words, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARG2(ARG_FILE), load_subs },
	{ "save", "save params|model|session FILE", "write the parameters, "
	  "the model, or a script that replays the session",
	  "Every file is written to a temporary file, synced and renamed: a\n"
	  "failed save leaves the old file as it was.  save session writes\n"
	  "FILE.NAME.GEN.model for each model (GEN grows with each save), then\n"
	  "FILE, a biodyn script, and removes the old model files; running the\n"
	  "script restores the models, parameters, flags, bounds, data, J_i*,\n"
	  "data sets with their masks and ranges, objective, constraint, seed,\n"
	  "threads and current model and data set.  Saved in the current\n"
	  "folder, it names the files there relative to it, so the folder can\n"
	  "move; elsewhere by absolute paths.  See FILES in biodyn(1).",
	  cmd_save, save_words, NULL, NULL, CMD_ARG2(ARG_FILE), save_subs },
	{ "import", "import table2 FILE", "read K and C in the paper's "
	  "Table 2 layout", "Rows k_{ij} VALUE c_{ij} VALUE; i is the "
	  "connection, j = 1..9 row-major\nover the paper's (x, z, y) order.",
	  cmd_import, import_words, NULL, NULL,
	  CMD_CHANGES_MODELS, import_subs },
	{ NULL }
};
