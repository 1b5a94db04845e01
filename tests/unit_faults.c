/* unit_faults.c - I/O and memory fault injection, as SQLite tests do.
 *
 * This program defines write, fsync, rename, link, malloc, calloc and
 * realloc itself, so that biodyn's code linked into it (and the C
 * library's own calls to malloc) call these.  Each passes the call on,
 * except the Nth call of one kind while a fault is armed, which fails as
 * a full disk, a failing disk or an exhausted heap would.
 *
 * For N = 1, 2, ... up to the number of such calls one `save session`
 * of a two-model session makes, every kind in turn: the save either
 * succeeds with a session that replays to the same state, or fails with
 * a message that names the file, leaving every old file byte for byte
 * as it was, no temporary file, and the session as it was.  The readers
 * (tables, parameter files, model files, scripts) get the same treatment
 * for malloc: a failure is an error naming the file, never a short read
 * taken for the end of the file.
 *
 * Then the crash test of the same save: for N = 1, 2, ... each fsync,
 * rename and link in turn is taken as the moment a signal arrives
 * (SIGTERM, SIGHUP, SIGINT, SIGKILL), just before the call or just
 * after it, in a child process with biodyn's signal handling.  After
 * each, the session on disk replays, to the old state or the new one:
 * a file that a committed rename made reachable is never removed.
 *
 * The AddressSanitizer build brings its own allocator, whose free cannot
 * take memory from the C library's: there the malloc faults are skipped. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cmd.h"
#include "frontend.h"
#include "modelfile.h"
#include "params.h"
#include "table.h"
#include "tap.h"
#include "testdir.h"
#include "util.h"

#if defined(__SANITIZE_ADDRESS__)
#define NO_MALLOC_FAULTS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NO_MALLOC_FAULTS 1
#endif
#endif

/* ------------------------------------------------------------ the shim */

enum kind { F_WRITE, F_FSYNC, F_RENAME, F_LINK, F_MALLOC, F_NKIND };
static const char *const kind_name[F_NKIND] = {
	"write", "fsync", "rename", "link", "malloc"
};

static int armed_kind = -1;	/* the kind that fails, or -1 */
static long fail_at;		/* its call that fails */
static long calls;		/* its calls since armed */

/* Counts a call of kind k; returns whether it is the one to fail. */
static int
faulty(int k)
{
	return armed_kind == k && ++calls == fail_at;
}

static int armed_sig;		/* raise it at the armed call, not fail */
static int armed_after;		/* ... after the real call, not before */
static int raise_after;		/* the real call is under way */

/* Whether the call of kind k must fail.  With a signal armed, the armed
 * call raises it before the real call, or has done() raise it after. */
static int
fails(int k)
{
	if (!faulty(k))
		return 0;
	if (armed_sig == 0)
		return 1;
	if (armed_after)
		raise_after = 1;
	else
		raise(armed_sig);
	return 0;
}

/* The end of a real call: returns r, raising the signal fails() left. */
static int
done(int r)
{
	int e = errno;

	if (raise_after) {
		raise_after = 0;
		raise(armed_sig);
	}
	errno = e;
	return r;
}

static void
arm(int k, long n)
{
	calls = 0;
	fail_at = n;
	armed_kind = k;
}

/* Disarms; returns whether the armed call came. */
static int
disarm(void)
{
	armed_kind = -1;
	return calls >= fail_at;
}

ssize_t
write(int fd, const void *buf, size_t n)
{
	if (faulty(F_WRITE)) {
		errno = ENOSPC;
		return -1;
	}
	return syscall(SYS_write, fd, buf, n);
}

int
fsync(int fd)
{
	if (fails(F_FSYNC)) {
		errno = EIO;
		return -1;
	}
	return done((int)syscall(SYS_fsync, fd));
}

int
rename(const char *from, const char *to)
{
	if (fails(F_RENAME)) {
		errno = EIO;
		return -1;
	}
	return done((int)syscall(SYS_renameat, AT_FDCWD, from, AT_FDCWD,
	    to));
}

int
link(const char *from, const char *to)
{
	if (fails(F_LINK)) {
		errno = EIO;
		return -1;
	}
	return done((int)syscall(SYS_linkat, AT_FDCWD, from, AT_FDCWD, to,
	    0));
}

#ifndef NO_MALLOC_FAULTS
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);

void *
malloc(size_t n)
{
	if (faulty(F_MALLOC)) {
		errno = ENOMEM;
		return NULL;
	}
	return __libc_malloc(n);
}

void *
calloc(size_t n, size_t size)
{
	if (faulty(F_MALLOC)) {
		errno = ENOMEM;
		return NULL;
	}
	return __libc_calloc(n, size);
}

void *
realloc(void *p, size_t n)
{
	if (faulty(F_MALLOC)) {
		errno = ENOMEM;
		return NULL;
	}
	return __libc_realloc(p, n);
}
#endif

/* ------------------------------------------------------------ helpers */

/* The files of the test folder, names and contents, as one string. */
static char *
snapshot(void)
{
	struct dirent **ent;
	char *out = NULL;
	size_t len = 0;
	FILE *o = open_memstream(&out, &len);
	int n, i;

	n = scandir(testdir, &ent, NULL, alphasort);
	for (i = 0; i < n; i++) {
		FILE *f;
		int c;

		if (ent[i]->d_name[0] != '.') {
			fprintf(o, "== %s\n", ent[i]->d_name);
			if ((f = fopen(testdir_path(ent[i]->d_name), "rb"))) {
				while ((c = getc(f)) != EOF)
					putc(c, o);
				fclose(f);
			}
		}
		free(ent[i]);
	}
	free(ent);
	fclose(o);
	return out;
}

/* Every parameter of every model of s, as text. */
static char *
state(const session *s)
{
	char *out = NULL;
	size_t len = 0;
	FILE *o = open_memstream(&out, &len);
	int i;

	for (i = 0; i < s->nmodels; i++) {
		fprintf(o, "model %s%s\n", s->models[i]->name,
		    i == s->cur ? " (current)" : "");
		params_print(s->models[i], o);
	}
	fprintf(o, "data %d\n", s->data != NULL ? s->data->n : -1);
	fclose(o);
	return out;
}

/* Runs cmd with standard error going to a file; returns the command's
 * status and stores what it printed in msg. */
static int
run_capture(session *s, int argc, char **argv, char *msg, size_t size)
{
	const char *errpath = "/tmp/biodyn-faults-err";
	int fd = open(errpath, O_RDWR | O_CREAT | O_TRUNC, 0600);
	int saved = dup(2), rc;
	ssize_t k;

	fflush(stderr);
	dup2(fd, 2);
	rc = cmd_find(argv[0])->fn(s, argc, argv);
	fflush(stderr);
	dup2(saved, 2);
	close(saved);
	k = pread(fd, msg, size - 1, 0);
	msg[k > 0 ? k : 0] = '\0';
	close(fd);
	unlink(errpath);
	return rc;
}

/* Replays the script at path in a new session; returns its state, or
 * NULL when the replay fails. */
static char *
replay(const char *path)
{
	session r;
	FILE *fp = fopen(path, "r");
	char *st = NULL;

	if (fp == NULL || session_init(&r) != BD_OK)
		return NULL;
	r.quiet = 1;
	r.script = path;
	if (frontend_batch(&r, fp) == 0)
		st = state(&r);
	fclose(fp);
	session_free(&r);
	return st;
}

/* ------------------------------------------------------------ save session */

static void
save_faults(void)
{
	session s;
	char script[300], msg[4096];
	char *argv[] = { "save", "session", script, NULL };
	char *old, *now, *want, *got;
	int k, rc, bad, fired, total = 0, iter = 100;
	long n;
	static const char data[] = "freq_hz stht_z apms_z\n1 1.1 50\n"
	    "2 1.4 52\n4 2.1 40\n8 0.6 20\n";

	snprintf(script, sizeof script, "%s", testdir_path("s.bd"));
	testdir_put("data.tbl", data, sizeof data - 1);
	session_init(&s);
	s.quiet = 1;
	s.script = "faults";
	snprintf(msg, sizeof msg, "load data %s", testdir_path("data.tbl"));
	tap_ok(cmd_run_line(&s, msg) == CMD_OK &&
	    cmd_run_line(&s, "clone other") == CMD_OK &&
	    cmd_run_line(&s, "set K1[z,z] 5e4") == CMD_OK &&
	    run_capture(&s, 3, argv, msg, sizeof msg) == CMD_OK &&
	    s.nmodels == 2, "a two-model session is saved: %s", msg);
	cmd_run_line(&s, "set K2[x,x] 3e4");
	cmd_run_line(&s, "use paper15");
	for (k = 0; k < F_NKIND; k++) {
#ifdef NO_MALLOC_FAULTS
		if (k == F_MALLOC) {
			tap_ok(1, "malloc faults # SKIP the AddressSanitizer "
			    "build has its own allocator");
			continue;
		}
#endif
		bad = 0;
		for (n = 1; n < 100000; n++) {
			/* What this save writes differs from what is on disk,
			 * in both models. */
			snprintf(msg, sizeof msg, "set C3[y,y] %d", ++iter);
			cmd_run_line(&s, msg);
			cmd_run_line(&s, "use other");
			cmd_run_line(&s, msg);
			cmd_run_line(&s, "use paper15");
			want = state(&s);
			old = snapshot();
			arm(k, n);
			rc = run_capture(&s, 3, argv, msg, sizeof msg);
			fired = disarm();
			now = snapshot();
			got = state(&s);
			if (getenv("FAULTS_VERBOSE") != NULL)
				printf("# %s %ld: status %d, %s: %s", kind_name[k],
				    n, rc, fired ? "fired" : "not reached",
				    *msg ? msg : "no message\n");
			if (strcmp(got, want) != 0) {
				tap_ok(0, "%s %ld: the session changed",
				    kind_name[k], n);
				bad = 1;
			} else if (rc != CMD_OK && strcmp(old, now) != 0) {
				tap_ok(0, "%s %ld fails the save (%s) but the "
				    "files changed", kind_name[k], n, msg);
				bad = 1;
			} else if (rc != CMD_OK && strstr(msg, testdir) ==
			    NULL) {
				tap_ok(0, "%s %ld: the message names no file: "
				    "%s", kind_name[k], n, msg);
				bad = 1;
			} else if (rc == CMD_OK) {
				char *r = replay(script);

				if (r == NULL || strcmp(r, want) != 0 ||
				    strstr(now, ".tmp") != NULL) {
					tap_ok(0, "%s %ld: the save succeeded "
					    "but does not replay: %s",
					    kind_name[k], n, msg);
					bad = 1;
				}
				free(r);
			}
			free(old);
			free(now);
			free(got);
			free(want);
			if (bad || !fired)
				break;
		}
		total += (int)n - 1;
		if (!bad)
			tap_ok(n > 1, "each of the %ld %s calls of save session "
			    "fails cleanly", n - 1, kind_name[k]);
	}
	tap_ok(total > 0, "%d faults injected in all", total);
	session_free(&s);
}

/* ------------------------------------------------------------ crashes */

/* Replays the script at path in a new session, then runs set (when not
 * NULL) in each of its two models; returns the state, or NULL when the
 * replay fails.  With run, saves the session under the armed signal
 * instead and ends the process: status 3 when the armed call never
 * came, else 0 for a save that succeeded and 1 for one that failed. */
static char *
replay_set(const char *path, const char *set, int run)
{
	session r;
	FILE *fp = fopen(path, "r");
	char line[400];
	char *st = NULL;
	int ok, rc;

	if (fp == NULL || session_init(&r) != BD_OK)
		return NULL;
	r.quiet = 1;
	r.script = path;
	ok = frontend_batch(&r, fp) == 0;
	fclose(fp);
	if (ok && set != NULL)
		ok = cmd_run_line(&r, set) == CMD_OK &&
		    cmd_run_line(&r, "use other") == CMD_OK &&
		    cmd_run_line(&r, set) == CMD_OK &&
		    cmd_run_line(&r, "use paper15") == CMD_OK;
	if (run) {
		frontend_signals(&r);
		snprintf(line, sizeof line, "save session %s", path);
		rc = ok ? cmd_run_line(&r, line) : CMD_FAIL;
		_exit(!disarm() ? 3 : rc == CMD_OK ? 0 : 1);
	}
	if (ok)
		st = state(&r);
	session_free(&r);
	return st;
}

/* Removes the temporary files a SIGKILL leaves (documented). */
static void
remove_tmp(void)
{
	struct dirent **ent;
	int n, i;

	n = scandir(testdir, &ent, NULL, alphasort);
	for (i = 0; i < n; i++) {
		if (strstr(ent[i]->d_name, ".tmp") != NULL)
			unlink(testdir_path(ent[i]->d_name));
		free(ent[i]);
	}
	free(ent);
}

/* One crash: the save of the session at script, with set run in both
 * models, under sig at call n of kind k.  Returns 0 when the call never
 * came, 1 when the session on disk is then old or new and replays, -1
 * (with a failed test) when it is neither. */
static int
crash_one(const char *script, int k, long n, int sig, int after,
    const char *set)
{
	char *old = replay_set(script, NULL, 0);
	char *want = replay_set(script, set, 0);
	char *got;
	pid_t pid;
	int status, r = 1;

	fflush(stdout);
	fflush(stderr);
	if ((pid = fork()) == 0) {
		armed_sig = sig;
		armed_after = after;
		arm(k, n);
		replay_set(script, set, 1);
	}
	waitpid(pid, &status, 0);
	if (WIFEXITED(status) && WEXITSTATUS(status) == 3)
		r = 0;
	remove_tmp();
	got = replay_set(script, NULL, 0);
	if (r && (old == NULL || want == NULL || got == NULL ||
	    (strcmp(got, old) != 0 && strcmp(got, want) != 0))) {
		tap_ok(0, "%s %s %s %ld: the session on disk %s",
		    strsignal(sig), after ? "after" : "before", kind_name[k],
		    n, got == NULL ? "does not replay" :
		    "is neither the old one nor the new one");
		r = -1;
	}
	free(old);
	free(want);
	free(got);
	return r;
}

/* Saves a new two-model session at script; returns whether it could. */
static int
crash_session(const char *script)
{
	char line[400];
	session s;
	int ok;

	session_init(&s);
	s.quiet = 1;
	s.script = "crashes";
	snprintf(line, sizeof line, "load data %s", testdir_path("data.tbl"));
	ok = cmd_run_line(&s, line) == CMD_OK &&
	    cmd_run_line(&s, "clone other") == CMD_OK;
	snprintf(line, sizeof line, "save session %s", script);
	ok = ok && cmd_run_line(&s, line) == CMD_OK;
	session_free(&s);
	return ok;
}

static void
crash_faults(void)
{
	static const int sigs[] = { SIGTERM, SIGHUP, SIGINT, SIGKILL };
	static const int kinds[] = { F_FSYNC, F_RENAME, F_LINK };
	char script[300], set[64];
	int a, g, k, r = 1, iter = 100, total = 0;
	long n;

	snprintf(script, sizeof script, "%s", testdir_path("c.bd"));
	tap_ok(crash_session(script), "a session to crash");
	for (g = 0; g < 4; g++)
		for (a = 0; a < 2; a++)
			for (k = 0; k < 3; k++) {
				for (n = 1, r = 1; r > 0; n++) {
					snprintf(set, sizeof set,
					    "set C3[y,y] %d", ++iter);
					r = crash_one(script, kinds[k], n,
					    sigs[g], a, set);
				}
				total += (int)n - 2;
				/* a broken session breaks every later case */
				if (r < 0 && !crash_session(script))
					return;
				if (r == 0)
					tap_ok(n > 2, "%s %s each of the %ld "
					    "%s calls of save session: old or "
					    "new", strsignal(sigs[g]), a ?
					    "after" : "before", n - 2,
					    kind_name[kinds[k]]);
			}
	tap_ok(total > 0, "%d crashes in all", total);
}

/* ------------------------------------------------------------ readers */

#ifndef NO_MALLOC_FAULTS
/* A line longer than any buffer starts out: its reader must grow one. */
static char *
long_comment(const char *head, const char *rows)
{
	size_t n = 20000, h = strlen(head);
	char *s = malloc(h + n + strlen(rows) + 8);

	memcpy(s, head, h);
	s[h] = '#';
	memset(s + h + 1, 'c', n);
	strcpy(s + h + 1 + n, "\n");
	strcat(s, rows);
	return s;
}

/* Reads path with the reader w under each malloc fault in turn. */
static void
read_faults(const char *what, const char *path,
    int (*w)(const char *, char *, bd_error *), const char *want)
{
	char got[256];
	bd_error err;
	long n;
	int rc, fired;

	for (n = 1; n < 100000; n++) {
		err.msg[0] = got[0] = '\0';
		arm(F_MALLOC, n);
		rc = w(path, got, &err);
		fired = disarm();
		if (rc == BD_OK && strcmp(got, want) != 0) {
			tap_ok(0, "%s: malloc %ld: read '%s', not '%s', and "
			    "called it a success", what, n, got, want);
			return;
		}
		if (rc != BD_OK && strstr(err.msg, path) == NULL) {
			tap_ok(0, "%s: malloc %ld: the message names no file: "
			    "%s", what, n, err.msg);
			return;
		}
		if (!fired)
			break;
	}
	tap_ok(n > 1, "%s: each of %ld mallocs fails as an error or not at "
	    "all, never as a short read", what, n - 1);
}

static int
read_table(const char *path, char *got, bd_error *err)
{
	table *t = NULL;
	int rc = table_read(path, &t, err);

	if (rc == BD_OK)
		sprintf(got, "%d rows", t->n);
	table_free(t);
	return rc;
}

/* Reads a parameter file (into the paper's model) or a model file, and
 * describes what it read in got. */
static int
read_into_model(const char *path, char *got, bd_error *err, int modelfile)
{
	model *m = malloc(sizeof *m);
	int rc;

	if (m == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "%s: (test) out of memory",
		    path);
	if (modelfile) {
		model_init(m, NULL);
		rc = modelfile_read(m, path, err);
	} else {
		model_paper15(m);
		rc = params_read(m, path, err);
	}
	if (rc == BD_OK && modelfile)
		sprintf(got, "%d segments %g", m->nseg,
		    m->par[model_param_find(m, "K1[z,z]")].value);
	else if (rc == BD_OK)
		sprintf(got, "%g %g", m->par[model_param_find(m,
		    "K1[x,x]")].value, m->par[model_param_find(m,
		    "C6[z,z]")].value);
	free(m);
	return rc;
}

static int
read_params(const char *path, char *got, bd_error *err)
{
	return read_into_model(path, got, err, 0);
}

static int
read_model(const char *path, char *got, bd_error *err)
{
	return read_into_model(path, got, err, 1);
}

/* A script under malloc faults: a failure stops it with status 1 and a
 * message, or every line ran (the last one sets a value). */
static void
script_faults(void)
{
	char *text = long_comment("set K1[x,x] 1\n", "set K1[x,x] 2\n"
	    "set K1[x,x] 3\n");
	const char *path = testdir_put("s.bd", text, strlen(text));
	char msg[4096];
	long n;
	int rc, fired;

	free(text);
	for (n = 1; n < 100000; n++) {
		session s;
		FILE *fp = fopen(path, "r");
		double v;
		ssize_t k;
		int saved = dup(2), fd;

		session_init(&s);
		s.script = path;
		fd = open("/tmp/biodyn-faults-err", O_RDWR | O_CREAT | O_TRUNC,
		    0600);
		fflush(stderr);
		dup2(fd, 2);
		arm(F_MALLOC, n);
		rc = frontend_batch(&s, fp);
		fired = disarm();
		fflush(stderr);
		dup2(saved, 2);
		close(saved);
		k = pread(fd, msg, sizeof msg - 1, 0);
		msg[k > 0 ? k : 0] = '\0';
		close(fd);
		unlink("/tmp/biodyn-faults-err");
		v = S_MODEL(&s)->par[model_param_find(S_MODEL(&s),
		    "K1[x,x]")].value;
		session_free(&s);
		fclose(fp);
		if (rc == 0 && v != 3.0) {
			tap_ok(0, "script: malloc %ld: stopped at K1[x,x] = %g "
			    "with status 0", n, v);
			return;
		}
		if (rc != 0 && strstr(msg, path) == NULL) {
			tap_ok(0, "script: malloc %ld: status %d, message: %s",
			    n, rc, msg);
			return;
		}
		if (!fired)
			break;
	}
	tap_ok(n > 1, "script: each of %ld mallocs stops it with a message or "
	    "not at all, never silently", n - 1);
}

static void
reader_faults(void)
{
	char *text;
	const char *path;

	text = long_comment("freq_hz stht_z\n", "1 1.5\n2 1.6\n3 1.7\n4 1.8\n"
	    "5 1.9\n");
	path = testdir_put("long.tbl", text, strlen(text));
	read_faults("table", path, read_table, "5 rows");
	free(text);
	text = long_comment("K1[x,x] 11\n", "K1[y,y] 12\nC6[z,z] 13\n");
	path = testdir_put("long.params", text, strlen(text));
	read_faults("parameter file", path, read_params, "11 13");
	free(text);
	text = long_comment("segment a 2\n", "connection seat a\nhead a\n"
	    "K1[z,z] 7\n");
	path = testdir_put("long.model", text, strlen(text));
	read_faults("model file", path, read_model, "1 segments 7");
	free(text);
	script_faults();
}
#endif

int
main(void)
{
	(void)tap_close;
	testdir_make();
	save_faults();
	crash_faults();
#ifndef NO_MALLOC_FAULTS
	reader_faults();
#else
	tap_ok(1, "reader malloc faults # SKIP the AddressSanitizer build "
	    "has its own allocator");
#endif
	testdir_remove();
	return tap_done();
}
