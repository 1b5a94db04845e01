/* util_atomic.c - the one write path (util.h): a temporary file, then a
 * rename, and nothing removes a file that a committed rename made
 * reachable. */
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "util.h"

/* Names removed by atomic_cleanup: fixed storage, so that a signal
 * handler can read it while the main thread changes it.  A slot is
 * filled before it is marked used and marked unused before it is reused. */
#define LIVE_MAX 64
static char live_name[LIVE_MAX][PATH_MAX];
/* A linked file's witness: the temporary file whose rename makes it
 * reachable; once that name is gone the file stays.  Empty for none. */
static char live_witness[LIVE_MAX][PATH_MAX];
static volatile sig_atomic_t live_used[LIVE_MAX];

/* Puts name on the list, with its witness (NULL for none); returns its
 * slot, or -1 when the list is full or a name too long. */
static int
live_add_witness(const char *name, const char *witness)
{
	size_t n = strlen(name), w = witness != NULL ? strlen(witness) : 0;
	int i;

	if (n >= PATH_MAX || w >= PATH_MAX)
		return -1;
	for (i = 0; i < LIVE_MAX; i++)
		if (!live_used[i]) {
			memcpy(live_name[i], name, n + 1);
			memcpy(live_witness[i], w ? witness : "", w + 1);
			atomic_signal_fence(memory_order_seq_cst);
			live_used[i] = 1;
			return i;
		}
	return -1;
}

static int
live_add(const char *name)
{
	return live_add_witness(name, NULL);
}

static void
live_drop(int slot)
{
	if (slot >= 0)
		live_used[slot] = 0;
}

void
atomic_cleanup(void)
{
	int i, e = errno;

	for (i = 0; i < LIVE_MAX; i++) {
		if (!live_used[i])
			continue;
		/* the rename that commits the group has happened */
		if (live_witness[i][0] != '\0' &&
		    access(live_witness[i], F_OK) != 0 && errno == ENOENT)
			continue;
		unlink(live_name[i]);
	}
	errno = e;
}

/* Frees what af holds and clears it; touches no file. */
static void
release(atomic_file *af)
{
	if (af->fp != NULL)
		fclose(af->fp);
	if (af->fd >= 0)
		close(af->fd);
	live_drop(af->slot);
	free(af->path);
	free(af->target);
	free(af->tmp);
	free(af->buf);
	memset(af, 0, sizeof *af);
	af->fd = af->stream_fd = af->slot = -1;
}

/* Follows the symbolic links of a path that does not resolve (a link
 * to a file not yet created): returns the name the last link points at,
 * malloc'd, or NULL with errno set. */
static char *
dangling_target(const char *path)
{
	char *cur = strdup(path), *next;
	struct stat st;
	int hops;

	for (hops = 0; cur != NULL && hops < 40; hops++) {
		char buf[PATH_MAX];
		ssize_t n;
		const char *slash;
		size_t dlen;

		if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
			return cur;
		if ((n = readlink(cur, buf, sizeof buf - 1)) < 0) {
			free(cur);
			return NULL;
		}
		buf[n] = '\0';
		slash = strrchr(cur, '/');
		dlen = buf[0] != '/' && slash != NULL ?
		    (size_t)(slash - cur) + 1 : 0;
		if ((next = malloc(dlen + (size_t)n + 1)) == NULL) {
			free(cur);
			return NULL;
		}
		memcpy(next, cur, dlen);
		memcpy(next + dlen, buf, (size_t)n + 1);
		free(cur);
		cur = next;
	}
	free(cur);
	if (hops >= 40)
		errno = ELOOP;
	return NULL;
}

/* Whether st is the file behind standard output or error: returns that
 * descriptor, or -1. */
static int
standard_stream(const struct stat *st)
{
	struct stat s;
	int fd;

	for (fd = 1; fd <= 2; fd++)
		if (fstat(fd, &s) == 0 && s.st_dev == st->st_dev &&
		    s.st_ino == st->st_ino)
			return fd;
	return -1;
}

/* The error of a file that cannot be made in the folder of path: a
 * missing folder and a file where a folder should be are named so. */
static int
folder_fail(const char *path, int e, bd_error *err)
{
	const char *slash = strrchr(path, '/');
	int n = slash == NULL ? 1 : slash == path ? 1 : (int)(slash - path);
	const char *dir = slash == NULL ? "." : path;

	if (e == ENOENT)
		return bd_fail(err, BD_ERR_IO, "%s: the folder '%.*s' does not "
		    "exist", path, n, dir);
	if (e == ENOTDIR)
		return bd_fail(err, BD_ERR_IO, "%s: '%.*s' is not a folder",
		    path, n, dir);
	return bd_fail(err, BD_ERR_IO, "%s: cannot create a temporary file "
	    "beside it: %s", path, strerror(e));
}

/* Finds what af->path names: sets af->target, af->in_place and
 * af->stream_fd, and *old (st_nlink 0 for a new file).  Checks that the
 * file may be replaced. */
static int
resolve(atomic_file *af, struct stat *old, bd_error *err)
{
	const char *path = af->path;
	struct stat lst;
	int e;

	memset(old, 0, sizeof *old);
	if (*path == '\0')
		return bd_fail(err, BD_ERR_INVAL, "no file name (\"\" is "
		    "empty)");
	if (stat(path, old) != 0) {
		e = errno;
		if (e == ENOTDIR)
			return folder_fail(path, e, err);
		if (e != ENOENT)
			return bd_fail(err, BD_ERR_IO, "%s: cannot write: %s",
			    path, strerror(e));
		memset(old, 0, sizeof *old);
		/* A file that must be new is created where its name is, never
		 * where a dangling link points (outside the folder). */
		if ((af->flags & ATOMIC_NEW) && lstat(path, &lst) == 0)
			return bd_fail(err, BD_ERR_INVAL, "%s: exists already "
			    "(a link to a missing file)", path);
		if ((af->target = dangling_target(path)) == NULL)
			return bd_fail(err, errno == ENOMEM ? BD_ERR_NOMEM :
			    BD_ERR_IO, "%s: cannot write: %s", path,
			    strerror(errno));
		return BD_OK;
	}
	if (af->flags & ATOMIC_NEW)
		return bd_fail(err, BD_ERR_INVAL, "%s: exists already", path);
	if (S_ISDIR(old->st_mode))
		return bd_fail(err, BD_ERR_IO, "%s: cannot write: %s", path,
		    strerror(EISDIR));
	if (S_ISSOCK(old->st_mode))
		return bd_fail(err, BD_ERR_IO, "%s: cannot write: a socket",
		    path);
	/* Through a link (/dev/stdout, /proc/self/fd/1), a regular file that
	 * is standard output means the stream; by its own name it is a file
	 * to replace like any other. */
	af->stream_fd = S_ISREG(old->st_mode) && lstat(path, &lst) == 0 &&
	    S_ISLNK(lst.st_mode) ? standard_stream(old) : -1;
	af->in_place = !S_ISREG(old->st_mode) || af->stream_fd >= 0;
	if (af->in_place && (af->flags & ATOMIC_REGULAR))
		return bd_fail(err, BD_ERR_INVAL, "%s: not a regular file (a "
		    "device, a pipe or a standard stream)", path);
	if (af->in_place) {
		if ((af->target = strdup(path)) == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory",
			    path);
		return BD_OK;
	}
	if ((af->target = realpath(path, NULL)) == NULL)
		return bd_fail(err, errno == ENOMEM ? BD_ERR_NOMEM : BD_ERR_IO,
		    "%s: cannot resolve: %s", path, strerror(errno));
	if ((old->st_mode & 0222) == 0)
		return bd_fail(err, BD_ERR_IO, "%s: read-only (mode %04o): not "
		    "replaced", path, (unsigned)(old->st_mode & 07777));
	if (access(af->target, W_OK) != 0)
		return bd_fail(err, BD_ERR_IO, "%s: cannot write: %s", path,
		    strerror(errno));
	if (old->st_nlink > 1)
		return bd_fail(err, BD_ERR_IO, "%s: has %lu hard links; "
		    "replacing it would split them (write to another name)",
		    path, (unsigned long)old->st_nlink);
	return BD_OK;
}

/* Creates the temporary file of af: beside the target, or in $TMPDIR for
 * a program's output that goes in place.  Gives it the old file's mode
 * (and owner, where allowed), or the usual mode of a new file. */
static int
make_tmp(atomic_file *af, const struct stat *old, const char *ext,
    bd_error *err)
{
	const char *dir = getenv("TMPDIR");
	size_t n, elen = ext != NULL ? strlen(ext) : 0;
	mode_t mask;
	int e;

	if (dir == NULL || *dir == '\0')
		dir = "/tmp";
	n = strlen(af->in_place ? dir : af->target) + elen + 24;
	if ((af->tmp = malloc(n)) == NULL)
		return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory",
		    af->path);
	if (af->in_place)
		snprintf(af->tmp, n, "%s/biodyn-XXXXXX%s", dir, elen ? ext : "");
	else
		snprintf(af->tmp, n, "%s.tmpXXXXXX%s", af->target,
		    elen ? ext : "");
	if (strlen(af->tmp) >= PATH_MAX)
		return bd_fail(err, BD_ERR_IO, "%s: cannot write: %s",
		    af->path, strerror(ENAMETOOLONG));
	if ((af->fd = mkstemps(af->tmp, (int)elen)) < 0) {
		e = errno;
		free(af->tmp);
		af->tmp = NULL;
		return af->in_place ? bd_fail(err, BD_ERR_IO, "%s: cannot "
		    "create a temporary file in %s: %s", af->path, dir,
		    strerror(e)) : folder_fail(af->path, e, err);
	}
	if ((af->slot = live_add(af->tmp)) < 0)
		return bd_fail(err, BD_ERR_IO, "%s: too many files open for "
		    "writing", af->path);
	if (old->st_nlink > 0 && !af->in_place) {
		if (old->st_uid != geteuid() || old->st_gid != getegid())
			(void)!fchown(af->fd, old->st_uid, old->st_gid);
		fchmod(af->fd, old->st_mode & 07777);
	} else {
		mask = umask(0);
		umask(mask);
		fchmod(af->fd, 0666 & ~mask);
	}
	return BD_OK;
}

int
atomic_open_flags(atomic_file *af, const char *path, int flags,
    const char *ext, bd_error *err)
{
	struct stat old;
	int rc;

	memset(af, 0, sizeof *af);
	af->fd = af->stream_fd = af->slot = -1;
	af->flags = flags;
	if ((af->path = strdup(path)) == NULL)
		rc = bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	else if ((rc = resolve(af, &old, err)) == BD_OK &&
	    (!af->in_place || (flags & ATOMIC_EXTERNAL)))
		rc = make_tmp(af, &old, ext, err);
	if (rc == BD_OK && (flags & ATOMIC_EXTERNAL)) {
		close(af->fd);
		af->fd = -1;
	} else if (rc == BD_OK &&
	    (af->fp = open_memstream(&af->buf, &af->len)) == NULL)
		rc = bd_fail(err, BD_ERR_NOMEM, "%s: out of memory", path);
	if (rc != BD_OK)
		atomic_abort(af);
	return rc;
}

int
atomic_open(atomic_file *af, const char *path, bd_error *err)
{
	return atomic_open_flags(af, path, 0, NULL, err);
}

int
util_write_all(int fd, const char *buf, size_t len)
{
	while (len > 0) {
		ssize_t k = write(fd, buf, len);

		if (k < 0 && errno == EINTR)
			continue;
		if (k <= 0) {
			if (k == 0)
				errno = EIO;
			return -1;
		}
		buf += k;
		len -= (size_t)k;
	}
	return 0;
}

/* Reads the file a program wrote at af->tmp into af->buf, for a target
 * written in place. */
static int
slurp_tmp(atomic_file *af, bd_error *err)
{
	FILE *in;
	char chunk[65536];
	size_t k;
	int bad;

	if ((in = fopen(af->tmp, "rb")) == NULL)
		return bd_fail(err, BD_ERR_IO, "%s: cannot read: %s", af->tmp,
		    strerror(errno));
	if ((af->fp = open_memstream(&af->buf, &af->len)) == NULL) {
		fclose(in);
		return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory",
		    af->path);
	}
	while ((k = fread(chunk, 1, sizeof chunk, in)) > 0)
		fwrite(chunk, 1, k, af->fp);
	bad = ferror(in);
	fclose(in);
	if (bad)
		return bd_fail(err, BD_ERR_IO, "%s: cannot read: %s", af->tmp,
		    strerror(errno));
	return BD_OK;
}

/* Stage one of a commit: the text is complete in memory, then in the
 * synced temporary file.  After it only the rename remains. */
static int
write_tmp(atomic_file *af, bd_error *err)
{
	int e;

	if ((af->flags & ATOMIC_EXTERNAL) && af->in_place &&
	    slurp_tmp(af, err) != BD_OK)
		return BD_ERR_IO;
	if (af->fp != NULL) {
		e = fflush(af->fp) != 0 || ferror(af->fp);
		if (fclose(af->fp) != 0)
			e = 1;
		af->fp = NULL;
		if (e)
			return bd_fail(err, BD_ERR_NOMEM, "%s: out of memory",
			    af->path);
	}
	if (af->in_place) {
		af->written = 1;
		return BD_OK;
	}
	if (af->fd < 0 && (af->fd = open(af->tmp, O_RDONLY)) < 0)
		return bd_fail(err, BD_ERR_IO, "%s: write failed: %s",
		    af->path, strerror(errno));
	if (util_write_all(af->fd, af->buf, af->len) != 0 ||
	    fsync(af->fd) != 0) {
		e = errno;
		return bd_fail(err, BD_ERR_IO, "%s: write failed: %s",
		    af->path, strerror(e));
	}
	e = close(af->fd);
	af->fd = -1;
	if (e != 0)
		return bd_fail(err, BD_ERR_IO, "%s: write failed: %s",
		    af->path, strerror(errno));
	af->written = 1;
	return BD_OK;
}

/* Writes the text to a device, a pipe or a standard stream.  A pipe is
 * opened without blocking, so that one nobody reads is an error. */
static int
write_in_place(atomic_file *af, bd_error *err)
{
	int fd = af->stream_fd, flags, e = 0;

	fflush(stdout);
	fflush(stderr);
	if (fd < 0 && (fd = open(af->target, O_WRONLY | O_NOCTTY |
	    O_NONBLOCK)) < 0) {
		e = errno;
		if (e == ENXIO)
			return bd_fail(err, BD_ERR_IO, "%s: cannot write: no "
			    "process reads this pipe", af->path);
		return bd_fail(err, BD_ERR_IO, "%s: cannot write: %s",
		    af->path, strerror(e));
	}
	if ((flags = fcntl(fd, F_GETFL)) >= 0)
		fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
	if (util_write_all(fd, af->buf, af->len) != 0)
		e = errno;
	if (af->stream_fd < 0 && close(fd) != 0 && e == 0)
		e = errno;
	if (e != 0)
		return bd_fail(err, BD_ERR_IO, "%s: write failed: %s",
		    af->path, strerror(e));
	if (af->tmp != NULL)
		unlink(af->tmp);
	return BD_OK;
}

/* Syncs the directory of path, so that a rename survives a crash.  File
 * systems that cannot sync a directory are left as they are. */
static void
sync_dir(const char *path)
{
	const char *slash = strrchr(path, '/');
	char *dir;
	int fd;

	if (slash == NULL)
		dir = strdup(".");
	else if (slash == path)
		dir = strdup("/");
	else
		dir = strndup(path, (size_t)(slash - path));
	if (dir == NULL)
		return;
	if ((fd = open(dir, O_RDONLY | O_DIRECTORY)) >= 0) {
		fsync(fd);
		close(fd);
	}
	free(dir);
}

/* Stage two: the temporary file becomes the target.  ATOMIC_NEW links
 * it, so that a file that appeared meanwhile is never replaced; the new
 * name then stays on the cleanup list until a later rename of the group
 * makes it reachable (see keep_reachable).  The folder is synced by the
 * caller. */
static int
finish(atomic_file *af, const char *witness, bd_error *err)
{
	int e;

	if (af->in_place)
		return write_in_place(af, err);
	if (af->flags & ATOMIC_NEW) {
		if (link(af->tmp, af->target) != 0) {
			e = errno;
			/* A file system without hard links: a rename, while
			 * the name is still free. */
			if ((e == EPERM || e == ENOSYS || e == EOPNOTSUPP) &&
			    access(af->target, F_OK) != 0)
				e = rename(af->tmp, af->target) == 0 ? 0 : errno;
			if (e != 0)
				return bd_fail(err, BD_ERR_IO, "%s: cannot "
				    "create: %s", af->path, strerror(e));
		}
		af->linked = 1;
		live_drop(af->slot);
		af->slot = live_add_witness(af->target, witness);
		unlink(af->tmp);
	} else if (rename(af->tmp, af->target) != 0)
		return bd_fail(err, BD_ERR_IO, "%s: cannot replace: %s",
		    af->path, strerror(errno));
	return BD_OK;
}

/* A rename of the group has succeeded: the files linked before it may be
 * what the renamed file names (a session's script loads its model
 * files), so from now on nothing removes them, neither a signal nor a
 * later failure.  Between the rename and this call atomic_cleanup keeps
 * them too, as their witness is gone. */
static void
keep_reachable(atomic_file *af, int upto)
{
	int j;

	for (j = 0; j <= upto; j++)
		if (af[j].linked) {
			live_drop(af[j].slot);
			af[j].slot = -1;
			af[j].linked = 0;
			free(af[j].tmp);
			af[j].tmp = NULL;
		}
}

int
atomic_commit_all(atomic_file *af, int n, bd_error *err)
{
	int i, j, rc = BD_OK;

	for (i = 0; i < n && rc == BD_OK; i++)
		rc = write_tmp(&af[i], err);
	for (i = 0; i < n && rc == BD_OK; i++) {
		/* a linked file's witness: the next file renamed */
		for (j = i + 1; j < n && (af[j].in_place ||
		    (af[j].flags & ATOMIC_NEW)); j++)
			;
		if ((rc = finish(&af[i], j < n ? af[j].tmp : NULL, err)) !=
		    BD_OK)
			break;
		if (!af[i].in_place && !(af[i].flags & ATOMIC_NEW))
			keep_reachable(af, i);
		if (!af[i].in_place)
			sync_dir(af[i].target);
	}
	for (i = 0; i < n; i++) {
		if (rc != BD_OK && af[i].linked)
			unlink(af[i].target);
		else if (rc == BD_OK)
			free(af[i].tmp), af[i].tmp = NULL;
		atomic_abort(&af[i]);
	}
	return rc;
}

int
atomic_commit(atomic_file *af, bd_error *err)
{
	return atomic_commit_all(af, 1, err);
}

void
atomic_abort(atomic_file *af)
{
	if (af->tmp != NULL && !af->linked)
		unlink(af->tmp);
	release(af);
}

