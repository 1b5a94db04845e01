/* cmd_io.c - load, save, import: files in and out (export is in
 * cmd_eval.c). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <time.h>
#include <unistd.h>

#include "cli_report.h"
#include "fitprob.h"
#include "modelfile.h"
#include "params.h"
#include "response.h"
#include "table.h"
#include "util.h"

static const char *const load_words[] = { "data", "params", "model",
	"session", NULL };
static const char *const save_words[] = { "params", "model", "session",
	NULL };
static const char *const import_words[] = { "table2", NULL };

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
			if (t->ph[ch] != NULL)
				strncat(buf, t->ph_sd[ch] != NULL ?
				    "(+phase+sd)" : "(+phase)",
				    size - strlen(buf) - 1);
		}
}

static int
load_data(session *s, const char *path)
{
	table *t = NULL;
	bd_error err;
	char chans[256];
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
		return load_data(s, argv[2]);
	if (strcmp(argv[1], "model") == 0)
		return load_model(s, argv[2]);
	if (strcmp(argv[1], "params") == 0) {
		if (params_read(S_MODEL(s), argv[2], &err) != BD_OK)
			return cmd_error(s, "%s", err.msg);
		return CMD_OK;
	}
	if (strcmp(argv[1], "session") == 0)
		return cmd_source(s, argv[2]);	/* cmd_core.c */
	return cmd_error(s, "load: '%s' is not data, params, model or session",
	    argv[1]);
}

/* ---------------------------------------------------------------- sessions
 *
 * A session is a script FILE with a model file for each model beside it,
 * FILE.NAME.GEN.model.  The generation GEN grows with each save, so the
 * new model files never replace the ones the old script loads: they are
 * created first (ATOMIC_NEW), then the script is renamed over the old one,
 * which is the one moment the old session becomes the new, and only then
 * are the model files of the old script removed.  A failure at any point
 * before leaves the old script and its model files as they were, byte for
 * byte (D1); of two biodyn saving one session at once, the script renamed
 * last wins and loads its own model files (D2).  A lock on the folder
 * keeps two saves from removing each other's files. */

/* The state of one save session. */
typedef struct saver {
	char *dir;		/* absolute folder of the script */
	char *base;		/* the script's file name */
	long gen;		/* generation of the old script, 0 if none */
	char *old[SESSION_MAX_MODELS * 4];	/* its model files */
	int nold;
	int lock;		/* descriptor holding the folder's lock, or -1 */
} saver;

/* How long a save waits for another one in the same folder. */
#define LOCK_WAIT_MS 5000

/* Takes the folder's lock, waiting at most LOCK_WAIT_MS; goes on without
 * it after that (a save stays consistent without the lock, it only may
 * leave the other save's model files behind). */
static void
lock_dir(saver *v)
{
	struct timespec ts = { 0, 10 * 1000 * 1000 };
	int waited;

	if ((v->lock = open(v->dir, O_RDONLY | O_DIRECTORY)) < 0)
		return;
	for (waited = 0; flock(v->lock, LOCK_EX | LOCK_NB) != 0; waited += 10)
		if (errno != EWOULDBLOCK || waited >= LOCK_WAIT_MS) {
			close(v->lock);
			v->lock = -1;
			return;
		}
		else
			nanosleep(&ts, NULL);
}

/* The path in a line 'load model "PATH"' as save_session writes it, if it
 * is a model file of this session (DIR/BASE.*.model); malloc'd, or NULL. */
static char *
old_model_path(const saver *v, const char *line)
{
	static const char lead[] = "load model \"";
	size_t dn = strlen(v->dir), bn = strlen(v->base), n;
	const char *p;
	char *path, *q;

	if (strncmp(line, lead, sizeof lead - 1) != 0)
		return NULL;
	if ((path = q = malloc(strlen(line))) == NULL)
		return NULL;
	for (p = line + sizeof lead - 1; *p && *p != '"'; p++) {
		if (*p == '\\' && p[1])
			p++;
		*q++ = *p;
	}
	*q = '\0';
	n = strlen(path);
	if (*p != '"' || n < dn + bn + 8 || strncmp(path, v->dir, dn) != 0 ||
	    path[dn] != '/' || strncmp(path + dn + 1, v->base, bn) != 0 ||
	    path[dn + 1 + bn] != '.' || strchr(path + dn + 1, '/') != NULL ||
	    strcmp(path + n - 6, ".model") != 0) {
		free(path);
		return NULL;
	}
	return path;
}

/* Reads the old script at target, if there is one: its generation and
 * its model files. */
static int
read_old(saver *v, const char *target, const char *path, bd_error *err)
{
	FILE *fp = fopen(target, "r");
	char *line = NULL, *mp;
	size_t cap = 0;
	long lineno = 0;
	int st;

	if (fp == NULL)
		return BD_OK;
	while ((st = util_getline(fp, path, &line, &cap, &lineno, err)) == 1) {
		if (lineno == 1 && sscanf(line, "# biodyn session, generation "
		    "%ld", &v->gen) != 1)
			v->gen = 0;
		if ((mp = old_model_path(v, line)) != NULL &&
		    v->nold < (int)(sizeof v->old / sizeof v->old[0]))
			v->old[v->nold++] = mp;
		else
			free(mp);
	}
	free(line);
	fclose(fp);
	if (v->gen < 0 || v->gen > 1000000000L)
		v->gen = 0;
	return st < 0 ? st : BD_OK;
}

/* The name of model m in generation gen, malloc'd. */
static char *
model_path(const saver *v, const model *m, long gen)
{
	size_t n = strlen(v->dir) + strlen(v->base) + strlen(m->name) + 32;
	char *p = malloc(n);

	if (p != NULL)
		snprintf(p, n, "%s/%s.%s.%ld.model", v->dir, v->base, m->name,
		    gen);
	return p;
}

/* The first generation after the old one whose model files do not
 * exist yet. */
static long
free_generation(const session *s, const saver *v)
{
	long gen;
	int i, taken;

	for (gen = v->gen + 1;; gen++) {
		for (i = 0, taken = 0; i < s->nmodels && !taken; i++) {
			char *p = model_path(v, s->models[i], gen);

			taken = p == NULL || access(p, F_OK) == 0;
			free(p);
		}
		if (!taken || gen > v->gen + 1000)
			return gen;
	}
}

/* Writes 'load KIND PATH' with PATH quoted; refuses a path a script
 * cannot hold. */
static int
put_load(session *s, FILE *fp, const char *kind, const char *path)
{
	char *q;
	int st = util_script_quote(path, &q);

	if (st == BD_ERR_INVAL)
		return cmd_error(s, "save session: %s: a control character in "
		    "the path; a script cannot hold it", path);
	if (st != BD_OK)
		return cmd_error(s, "save session: %s: out of memory", path);
	fprintf(fp, "load %s %s\n", kind, q);
	free(q);
	return CMD_OK;
}

/* Writes the script's text after its load model lines. */
static int
put_settings(session *s, FILE *fp)
{
	int ch, rc = CMD_OK, early;

	/* objective weighted refuses data without sd, so a session that
	 * chose it before loading such data names it before the data. */
	early = s->objective == FIT_OBJ_WEIGHTED && s->data != NULL &&
	    fitprob_weighted_check(s->data, NULL) != BD_OK;
	if (early)
		fprintf(fp, "objective %s\n", cmd_objective_names[s->objective]);
	if (s->data != NULL && s->data->path != NULL) {
		char *dp = realpath(s->data->path, NULL);

		/* Data whose file has gone since it was loaded cannot be
		 * replayed; anything else stops the save. */
		if (dp != NULL)
			rc = put_load(s, fp, "data", dp);
		else if (errno == ENOENT)
			cmd_warn(s, "%s: data path not saved: %s", s->data->path,
			    strerror(errno));
		else
			rc = cmd_error(s, "save session: %s: %s", s->data->path,
			    strerror(errno));
		free(dp);
	}
	for (ch = 0; ch < CH_COUNT; ch++)
		if (s->jstar[ch] > 0.0)
			fprintf(fp, "jstar %s %.17g\n", channel_name(ch),
			    s->jstar[ch]);
	if (!early)
		fprintf(fp, "objective %s\n",
		    cmd_objective_names[s->objective]);
	fprintf(fp, "constrain %s", cmd_constraint_names[s->constraint]);
	if (s->margin > 0.0)
		fprintf(fp, " margin=%.17g", s->margin);
	fprintf(fp, "%s\n", s->resolved ? " resolved" : "");
	fprintf(fp, "seed %lu\nuse %s\n", s->seed, S_MODEL(s)->name);
	return rc;
}

/* Finds the folder and name of the script af is about to write. */
static int
saver_init(saver *v, const atomic_file *af)
{
	const char *slash = strrchr(af->target, '/');
	char *d;

	memset(v, 0, sizeof *v);
	v->lock = -1;
	d = slash == NULL ? strdup(".") : slash == af->target ? strdup("/") :
	    strndup(af->target, (size_t)(slash - af->target));
	v->base = strdup(slash != NULL ? slash + 1 : af->target);
	v->dir = d != NULL ? realpath(d, NULL) : NULL;
	free(d);
	return v->dir != NULL && v->base != NULL ? BD_OK : BD_ERR_IO;
}

static void
saver_free(saver *v)
{
	int i;

	for (i = 0; i < v->nold; i++)
		free(v->old[i]);
	if (v->lock >= 0)
		close(v->lock);
	free(v->dir);
	free(v->base);
}

/* Writes a script that replays the session, and its model files (see
 * above).  Paths are absolute so the script runs from anywhere. */
static int
save_session(session *s, const char *path)
{
	atomic_file af[SESSION_MAX_MODELS + 1];
	atomic_file *script = &af[s->nmodels];
	char *mp[SESSION_MAX_MODELS] = { NULL };
	saver v;
	bd_error err;
	int i, k, n = 0, rc = CMD_FAIL;

	if (atomic_open_flags(script, path, ATOMIC_REGULAR, NULL, &err) !=
	    BD_OK)
		return cmd_error(s, "%s", err.msg);
	if (saver_init(&v, script) != BD_OK) {
		cmd_error(s, "%s: cannot resolve its folder: %s", path,
		    strerror(errno));
		goto out;
	}
	lock_dir(&v);
	if (read_old(&v, script->target, path, &err) != BD_OK) {
		cmd_error(s, "%s", err.msg);
		goto out;
	}
	v.gen = free_generation(s, &v);
	fprintf(script->fp, "# biodyn session, generation %ld: replay with "
	    "'biodyn %s'\n", v.gen, v.base);
	for (n = 0; n < s->nmodels; n++) {
		if ((mp[n] = model_path(&v, s->models[n], v.gen)) == NULL) {
			cmd_error(s, "%s: out of memory", path);
			goto out;
		}
		if (atomic_open_flags(&af[n], mp[n], ATOMIC_NEW, NULL, &err) !=
		    BD_OK) {
			cmd_error(s, "%s", err.msg);
			goto out;
		}
		modelfile_print(s->models[n], af[n].fp);
		if (put_load(s, script->fp, "model", mp[n]) != CMD_OK) {
			n++;
			goto out;
		}
	}
	if (put_settings(s, script->fp) != CMD_OK)
		goto out;
	n = -1;
	if (atomic_commit_all(af, s->nmodels + 1, &err) != BD_OK) {
		cmd_error(s, "%s", err.msg);
		goto out;
	}
	/* The new session is in place: the old model files go. */
	for (i = 0; i < v.nold; i++) {
		for (k = 0; k < s->nmodels && strcmp(v.old[i], mp[k]) != 0; k++)
			;
		if (k == s->nmodels && unlink(v.old[i]) != 0 && errno != ENOENT)
			cmd_warn(s, "%s: old model file not removed: %s",
			    v.old[i], strerror(errno));
	}
	rc = CMD_OK;
out:
	if (n >= 0) {
		for (i = 0; i < n; i++)
			atomic_abort(&af[i]);
		atomic_abort(script);
	}
	for (i = 0; i < s->nmodels; i++)
		free(mp[i]);
	saver_free(&v);
	return rc;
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
	const model *m = S_MODEL(s);
	int i, out = 0;

	if (argc != 3 || strcmp(argv[1], "table2") != 0)
		return cmd_usage(s, cmd_find("import"));
	if (params_import_table2(S_MODEL(s), argv[2], &err) != BD_OK)
		return cmd_error(s, "%s", err.msg);
	/* Table 2 is loaded as printed, negative diagonal entries and all;
	 * a fit would start by moving them onto their bounds. */
	for (i = 0; i < m->np; i++)
		out += m->par[i].value < m->par[i].lo ||
		    m->par[i].value > m->par[i].hi;
	if (out > 0)
		cmd_warn(s, "%d of the imported values lie outside their "
		    "bounds (see 'show params'); a fit moves them onto the "
		    "bounds first", out);
	return CMD_OK;
}

static const cmd_sub load_subs[] = {
	{ "model", CMD_MARKS_SAVED | CMD_REPLACES_MODEL }, { NULL, 0 }
};

static const cmd_sub save_subs[] = {
	{ "model", CMD_MARKS_SAVED }, { "params", CMD_MARKS_SAVED },
	{ "session", CMD_MARKS_ALL_SAVED }, { NULL, 0 }
};

static const cmd_sub import_subs[] = {
	{ "table2", CMD_ARG1(ARG_FILE) }, { NULL, 0 }
};

const cmd cmd_table_io[] = {
	{ "load", "load data|params|model|session FILE", "read a data table, "
	  "parameters, a model, or a saved session",
	  "load data replaces the measured data (and forgets the J_i*);\n"
	  "load params sets the listed entries of the current model, all or\n"
	  "nothing; load model reads a model file and makes it current.\n"
	  "Model files: segment NAME MASS, connection FROM TO [AXES] (AXES:\n"
	  "the axes it acts along, like z; its other entries do not exist),\n"
	  "seatmass M (m.seat: a mass fixed to the seat, added to the APMS),\n"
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
	  "objective, constraint, seed and current model.  See FILES in\n"
	  "biodyn(1).",
	  cmd_save, save_words, NULL, NULL, CMD_ARG2(ARG_FILE), save_subs },
	{ "import", "import table2 FILE", "read K and C in the paper's "
	  "Table 2 layout", "Rows k_{ij} VALUE c_{ij} VALUE; i is the "
	  "connection, j = 1..9 row-major\nover the paper's (x, z, y) order.",
	  cmd_import, import_words, NULL, NULL,
	  CMD_CHANGES_MODELS, import_subs },
	{ NULL }
};
