/* sessionfile.c - save session: a script that replays the session and
 * a model file for each of its models, written all or nothing. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cmd.h"
#include "cmd_joint.h"
#include "dataset.h"
#include "fitlog.h"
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
	int here;		/* dir is the current folder */
	long gen;		/* generation of the old script, 0 if none */
	char *old[SESSION_MAX_MODELS * 4];	/* its model files */
	int nold;
	int lock;		/* descriptor holding the folder's lock, or -1 */
} saver;

/* How long a save waits for another one in the same folder. */
#define LOCK_WAIT_MS 5000

/* Takes the lock on the folder open on fd (how: LOCK_EX), waiting at
 * most LOCK_WAIT_MS.  Returns 0, or -1 after that: the caller goes on
 * without it (a save stays consistent without the lock, it only may
 * leave the other save's model files behind). */
static int
lock_wait(int fd, int how)
{
	struct timespec ts = { 0, 10 * 1000 * 1000 };
	int waited;

	for (waited = 0; flock(fd, how | LOCK_NB) != 0; waited += 10)
		if (errno != EWOULDBLOCK || waited >= LOCK_WAIT_MS)
			return -1;
		else
			nanosleep(&ts, NULL);
	return 0;
}

/* The folders this process reads a session from (sessionfile_read_lock),
 * by descriptor; -1 in a free slot. */
#define READERS_MAX 16
static int readers[READERS_MAX] = { -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,
	-1, -1, -1, -1, -1, -1 };

/* A save in a folder this process reads a session from would wait on its
 * own shared lock: the reader's lock goes (this process is the writer
 * now, and what it replays next is its own doing). */
static void
drop_own_readers(int dirfd)
{
	struct stat a, b;
	int i;

	if (fstat(dirfd, &a) != 0)
		return;
	for (i = 0; i < READERS_MAX; i++)
		if (readers[i] >= 0 && fstat(readers[i], &b) == 0 &&
		    a.st_dev == b.st_dev && a.st_ino == b.st_ino)
			flock(readers[i], LOCK_UN);
}

/* Takes the folder's lock for a save. */
static void
lock_dir(saver *v)
{
	if ((v->lock = open(v->dir, O_RDONLY | O_DIRECTORY)) < 0)
		return;
	drop_own_readers(v->lock);
	if (lock_wait(v->lock, LOCK_EX) != 0) {
		close(v->lock);
		v->lock = -1;
	}
}

int
sessionfile_read_lock(const char *path)
{
	char *copy = strdup(path), *dir;
	int fd = -1, i;

	if (copy == NULL)
		return -1;
	dir = dirname(copy);
	for (i = 0; i < READERS_MAX && readers[i] >= 0; i++)
		;
	/* Blocking, not polled: a save that follows another at once holds
	 * the lock nearly all the time, and only a waiter queued on it is
	 * sure to get it between two.  A save is short; Ctrl-C ends the
	 * wait (EINTR: no SA_RESTART), and the load goes on without it. */
	if (i < READERS_MAX &&
	    (fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC)) >= 0 &&
	    flock(fd, LOCK_SH) != 0) {
		close(fd);
		fd = -1;
	}
	free(copy);
	if (fd >= 0)
		readers[i] = fd;
	return fd;
}

void
sessionfile_read_unlock(int fd)
{
	int i;

	if (fd < 0)
		return;
	for (i = 0; i < READERS_MAX; i++)
		if (readers[i] == fd)
			readers[i] = -1;
	close(fd);
}

/* The path in a line 'load model "PATH"' as save_session writes it, if it
 * is a model file of this session (DIR/BASE.*.model, or BASE.*.model
 * relative to DIR); malloc'd and absolute, or NULL. */
static char *
old_model_path(const saver *v, const char *line)
{
	static const char lead[] = "load model \"";
	size_t dn = strlen(v->dir), bn = strlen(v->base), n;
	const char *p, *name;
	char *path, *q;

	if (strncmp(line, lead, sizeof lead - 1) != 0)
		return NULL;
	if ((path = q = malloc(strlen(line) + dn + 2)) == NULL)
		return NULL;
	p = line + sizeof lead - 1;
	if (*p != '/')	/* relative to the script's folder */
		q += sprintf(q, "%s/", v->dir);
	for (; *p && *p != '"'; p++) {
		if (*p == '\\' && p[1])
			p++;
		*q++ = *p;
	}
	*q = '\0';
	n = strlen(path);
	name = path + dn + 1;
	if (*p != '"' || n < dn + bn + 8 || strncmp(path, v->dir, dn) != 0 ||
	    path[dn] != '/' || strncmp(name, v->base, bn) != 0 ||
	    name[bn] != '.' || strchr(name, '/') != NULL ||
	    strcmp(path + n - 6, ".model") != 0) {
		free(path);
		return NULL;
	}
	return path;
}

/* How the script names the file at the absolute path p: relative to its
 * folder when that is the current folder at the save and p lies in it
 * (so that the folder can move, or be shared, and be replayed from
 * there), else p itself. */
static const char *
script_path(const saver *v, const char *p)
{
	size_t dn = strlen(v->dir);

	if (v->here && dn > 1 && strncmp(p, v->dir, dn) == 0 && p[dn] == '/' &&
	    p[dn + 1] != '\0')
		return p + dn + 1;
	return p;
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
	if (st < 0) {
		/* "PATH:LINE: why" reads like a failed load: this is a save
		 * that refuses to replace the file */
		char why[BD_ERROR_MAX], *w = NULL;
		size_t n = strlen(path);

		if (strncmp(err->msg, path, n) == 0 && err->msg[n] == ':')
			lineno = strtol(err->msg + n + 1, &w, 10);
		snprintf(why, sizeof why, "%s", w != NULL && w[0] == ':' &&
		    w[1] == ' ' ? w + 2 : err->msg);
		return bd_fail(err, st, "save session %s: the file there is "
		    "not a session script (%s, line %ld); not replaced", path,
		    why, lineno);
	}
	return BD_OK;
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

			struct stat st;

			/* lstat: a link, even a dangling one, takes the name */
			taken = p == NULL || lstat(p, &st) == 0 ||
			    errno != ENOENT;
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

/* Writes set i's mask, range and J_i* (after its load: a mask or a range
 * forgets the J_i*). */
static void
put_trim(session *s, FILE *fp, int i)
{
	const dataset *d = s->sets[i];
	const double *js = i == s->curset ? s->jstar : d->jstar;
	int ch, k;

	for (k = 0; k < d->raw->n; k++)
		for (ch = 0; ch < CH_COUNT; ch++)
			if (dataset_masked(d, k, ch))
				fprintf(fp, "mask %.17g %s\n", d->raw->freq[k],
				    channel_name(ch));
	if (d->lo > 0.0 || d->hi < INFINITY)
		fprintf(fp, "range %.17g:%.17g\n", d->lo, d->hi);
	for (ch = 0; ch < CH_COUNT; ch++)
		if (js[ch] > 0.0)
			fprintf(fp, "jstar %s %.17g\n", channel_name(ch), js[ch]);
}

/* Writes the data sets: a lone one named after its file as 'load data
 * PATH' (which replaces the data of the session that replays it), more
 * as 'load data NAME=PATH' after 'data drop all', then the current one.
 * A set whose file has gone since it was loaded is left out with a
 * warning; anything else stops the save. */
static int
put_data(session *s, const saver *v, FILE *fp)
{
	char name[DATASET_NAME_MAX], *dp = NULL, *arg;
	int i, rc = CMD_OK, named = 0, cur = 0;

	for (i = 0; i < s->nsets && !named; i++) {
		const char *path = s->sets[i]->raw->path;

		dataset_name_from_path(path ? path : "", name, sizeof name);
		named = s->nsets > 1 || strcmp(name, s->sets[i]->name) != 0;
	}
	if (named)
		fprintf(fp, "data drop all\n");
	for (i = 0; i < s->nsets && rc == CMD_OK; i++, free(dp)) {
		const char *path = s->sets[i]->raw->path;

		if ((dp = path != NULL ? realpath(path, NULL) : NULL) == NULL) {
			if (path == NULL || errno == ENOENT)
				cmd_warn(s, "%s: data path not saved: %s", path ?
				    path : s->sets[i]->name, strerror(ENOENT));
			else
				rc = cmd_error(s, "save session: %s: %s", path,
				    strerror(errno));
			continue;
		}
		if (named && (arg = malloc(strlen(dp) + DATASET_NAME_MAX + 2)))
			sprintf(arg, "%s=%s", s->sets[i]->name,
			    script_path(v, dp));
		else
			arg = named ? NULL : (char *)script_path(v, dp);
		rc = arg == NULL ? cmd_error(s, "save session: out of memory") :
		    put_load(s, fp, "data", arg);
		if (named)
			free(arg);
		if (rc == CMD_OK)
			put_trim(s, fp, i);
		cur += i == s->curset;
	}
	if (rc == CMD_OK && cur && s->nsets > 1)
		fprintf(fp, "use data %s\n", s->sets[s->curset]->name);
	return rc;
}

/* Writes the script's text after its load model lines. */
static int
put_settings(session *s, const saver *v, FILE *fp)
{
	int rc, early;

	/* objective weighted refuses data without sd, so a session that
	 * chose it before loading such data names it before the data. */
	early = s->objective == FIT_OBJ_WEIGHTED && s->data != NULL &&
	    fitprob_weighted_check(s->data, NULL) != BD_OK;
	if (early)
		options_put_setting(fp, s, "objective", 17);
	rc = put_data(s, v, fp);
	options_put_settings(fp, s, early ? "objective" : NULL);
	fprintf(fp, "use %s\n", S_MODEL(s)->name);
	cmd_joint_put(s, fp);	/* per marks and per-set values */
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
	if (v->dir != NULL && (d = realpath(".", NULL)) != NULL) {
		v->here = strcmp(d, v->dir) == 0;
		free(d);
	}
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

/* Removes the model file at p unless the new script loads it (one of
 * mp[0..n-1]). */
static void
remove_unloaded(session *s, const char *p, char **mp, int n)
{
	int k;

	for (k = 0; k < n && strcmp(p, mp[k]) != 0; k++)
		;
	if (k == n && unlink(p) != 0 && errno != ENOENT)
		cmd_warn(s, "%s: old model file not removed: %s", p,
		    strerror(errno));
}

/* Whether name is BASE.NAME.GEN.model of this session with GEN at most
 * gen.  NAME must hold no '.': the files of a session whose script is
 * BASE.x (BASE.x.NAME.GEN.model) then never match. */
static int
orphan_name(const saver *v, const char *name, long gen)
{
	size_t bn = strlen(v->base), n = strlen(name);
	const char *mid = name + bn + 1, *dot;
	char *end;
	long g;

	if (n < bn + 10 || strncmp(name, v->base, bn) != 0 ||
	    name[bn] != '.' || strcmp(name + n - 6, ".model") != 0)
		return 0;
	dot = strchr(mid, '.');
	if (dot == NULL || dot == mid || dot[1] < '0' || dot[1] > '9')
		return 0;
	g = strtol(dot + 1, &end, 10);
	return end == name + n - 6 && g <= gen;
}

/* Removes this session's model files of generations up to v->gen that
 * the new script does not load (mp[0..n-1]): those a save killed before
 * its rename left behind (SIGKILL, a power cut).  Only under the
 * folder's lock, so that no other save is under way. */
static void
remove_orphans(session *s, const saver *v, char **mp, int n)
{
	DIR *dp;
	struct dirent *e;
	char *p;
	size_t len;

	if (v->lock < 0 || (dp = opendir(v->dir)) == NULL)
		return;
	while ((e = readdir(dp)) != NULL) {
		if (!orphan_name(v, e->d_name, v->gen))
			continue;
		len = strlen(v->dir) + strlen(e->d_name) + 2;
		if ((p = malloc(len)) == NULL)
			break;
		snprintf(p, len, "%s/%s", v->dir, e->d_name);
		remove_unloaded(s, p, mp, n);
		free(p);
	}
	closedir(dp);
}

int
sessionfile_save(session *s, const char *path)
{
	atomic_file af[SESSION_MAX_MODELS + 1];
	atomic_file *script = &af[s->nmodels];
	char *mp[SESSION_MAX_MODELS] = { NULL };
	saver v;
	bd_error err;
	int i, n = 0, rc = CMD_FAIL;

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
	    "'load session %s'%s\n", v.gen, v.base, v.here ? " from this "
	    "folder (its paths are relative to it)" : "");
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
		if (put_load(s, script->fp, "model", script_path(&v, mp[n])) !=
		    CMD_OK) {
			n++;
			goto out;
		}
	}
	if (put_settings(s, &v, script->fp) != CMD_OK)
		goto out;
	fitlog_write_script(s->fits, script->fp);
	n = -1;
	if (atomic_commit_all(af, s->nmodels + 1, &err) != BD_OK) {
		cmd_error(s, "%s", err.msg);
		goto out;
	}
	/* The new session is in place: the old model files go. */
	for (i = 0; i < v.nold; i++)
		remove_unloaded(s, v.old[i], mp, s->nmodels);
	remove_orphans(s, &v, mp, s->nmodels);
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

