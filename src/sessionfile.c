/* sessionfile.c - save session: a script that replays the session and
 * a model file for each of its models, written all or nothing. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <time.h>
#include <unistd.h>

#include "cmd.h"
#include "fitprob.h"
#include "modelfile.h"
#include "options.h"
#include "sessionfile.h"
#include "util.h"

/* The steps of a save are in sessionfile.h.  The model files are
 * opened ATOMIC_NEW, so a save never writes over a file the old script
 * loads. */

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
		options_put_setting(fp, s, "objective", 17);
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
	options_put_settings(fp, s, early ? "objective" : NULL);
	fprintf(fp, "use %s\n", S_MODEL(s)->name);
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

int
sessionfile_save(session *s, const char *path)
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

