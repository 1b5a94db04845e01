/* plot_run.c - running gnuplot: which program, and a script fed to it
 * on a pipe, with its output collected or left on biodyn's own streams
 * (plot.h).  The program is started with posix_spawnp, never through a
 * shell.  Used by plot_render and by the text plots of tui_view.c. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "plot.h"
#include "plot_int.h"

extern char **environ;

/* gnuplot's output kept for the error message, in bytes. */
#define ERRTEXT_MAX 8192

const char *
plot_gnuplot_program(void)
{
	const char *p = getenv("BIODYN_GNUPLOT");

	return p != NULL && *p != '\0' ? p : "gnuplot";
}

/* pipe() with both ends closed on exec, so that gnuplot inherits only
 * the ends dup'ed onto its standard streams. */
static int
cloexec_pipe(int fd[2])
{
	if (pipe(fd) != 0)
		return -1;
	fcntl(fd[0], F_SETFD, FD_CLOEXEC);
	fcntl(fd[1], F_SETFD, FD_CLOEXEC);
	return 0;
}

/* Ends pid, and its process group when group is set (SIGTERM, then
 * SIGKILL after a second), and waits for it. */
static void
end_child(pid_t pid, int group, int *status)
{
	struct timespec tick = { 0, 20000000 };
	int i;

	kill(group ? -pid : pid, SIGTERM);
	for (i = 0; i < 50; i++) {
		pid_t w = waitpid(pid, status, WNOHANG);

		if (w == pid || (w < 0 && errno != EINTR))
			return;
		nanosleep(&tick, NULL);
	}
	kill(group ? -pid : pid, SIGKILL);
	while (waitpid(pid, status, 0) < 0 && errno == EINTR)
		;
}

/* Waits for pid; with stop not NULL, polls *stop meanwhile and ends pid
 * (and its group when group is set) once it is set.  Returns whether it
 * was stopped. */
static int
wait_child(pid_t pid, int group, int *status, volatile sig_atomic_t *stop)
{
	struct timespec tick = { 0, 20000000 };
	pid_t w;

	for (;;) {
		if (stop != NULL && *stop) {
			end_child(pid, group, status);
			return 1;
		}
		w = waitpid(pid, status, stop != NULL ? WNOHANG : 0);
		if (w == pid)
			return 0;
		if (w < 0 && errno != EINTR) {
			*status = -1;
			return 0;
		}
		if (w == 0)
			nanosleep(&tick, NULL);
	}
}

int
plot_run_script(const char *prog, const char *script, size_t len, char **text,
    int *status, bd_error *err)
{
	return plot_run_script_stop(prog, script, len, text, status, NULL, err);
}

int
plot_run_script_stop(const char *prog, const char *script, size_t len,
    char **text, int *status, volatile sig_atomic_t *stop, bd_error *err)
{
	int in[2] = { -1, -1 }, out[2] = { -1, -1 };
	posix_spawn_file_actions_t fa;
	posix_spawnattr_t attr;
	sigset_t pipeset, oldset, empty, pending;
	char *argv[2];
	char *buf;
	size_t nbuf = 0, done = 0;
	pid_t pid;
	int rc, had_pipe, stopped = 0;

	if (text != NULL) {
		*text = NULL;
		if ((buf = malloc(ERRTEXT_MAX + 1)) == NULL)
			return bd_fail(err, BD_ERR_NOMEM, "plot: out of memory");
	} else
		buf = NULL;
	if (cloexec_pipe(in) != 0 || (text != NULL && cloexec_pipe(out) != 0)) {
		rc = errno;
		if (in[0] >= 0) {
			close(in[0]);
			close(in[1]);
		}
		free(buf);
		return bd_fail(err, BD_ERR_IO, "plot: cannot make a pipe: %s",
		    strerror(rc));
	}
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_adddup2(&fa, in[0], 0);
	if (text != NULL) {
		posix_spawn_file_actions_adddup2(&fa, out[1], 1);
		posix_spawn_file_actions_adddup2(&fa, out[1], 2);
	}
	/* gnuplot starts with default SIGPIPE and no blocked signals. */
	sigemptyset(&empty);
	sigemptyset(&pipeset);
	sigaddset(&pipeset, SIGPIPE);
	posix_spawnattr_init(&attr);
	posix_spawnattr_setsigmask(&attr, &empty);
	posix_spawnattr_setsigdefault(&attr, &pipeset);
	/* With its output collected, gnuplot never needs the terminal: in a
	 * group of its own, the terminal's Ctrl-C reaches biodyn alone,
	 * which ends gnuplot itself (P3). */
	posix_spawnattr_setpgroup(&attr, 0);
	posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK |
	    POSIX_SPAWN_SETSIGDEF | (text != NULL ? POSIX_SPAWN_SETPGROUP : 0));
	argv[0] = (char *)prog;
	argv[1] = NULL;
	rc = posix_spawnp(&pid, prog, &fa, &attr, argv, environ);
	posix_spawn_file_actions_destroy(&fa);
	posix_spawnattr_destroy(&attr);
	close(in[0]);
	if (out[1] >= 0)
		close(out[1]);
	if (rc != 0) {
		close(in[1]);
		if (out[0] >= 0)
			close(out[0]);
		free(buf);
		if (rc == ENOENT || rc == ENOTDIR)
			return bd_fail(err, BD_ERR_UNSUPPORTED, "%s: "
			    NOT_FOUND_HINT, prog);
		return bd_fail(err, BD_ERR_UNSUPPORTED, "%s: cannot run "
		    "gnuplot: %s (install the Debian package gnuplot-nox, or "
		    "set BIODYN_GNUPLOT)", prog, strerror(rc));
	}
	fcntl(in[1], F_SETFL, fcntl(in[1], F_GETFL) | O_NONBLOCK);

	pthread_sigmask(SIG_BLOCK, &pipeset, &oldset);
	sigpending(&pending);
	had_pipe = sigismember(&pending, SIGPIPE);
	/* Until gnuplot closes its output, or with no output to collect
	 * until the script is written. */
	while (text != NULL ? out[0] >= 0 : in[1] >= 0) {
		struct pollfd pfd[2];
		int np = 0, ip = -1, op = -1;
		ssize_t k;
		char junk[4096];

		if (stop != NULL && *stop) {
			stopped = 1;
			break;
		}
		if (in[1] >= 0) {
			pfd[np].fd = in[1];
			pfd[np].events = POLLOUT;
			ip = np++;
		}
		if (out[0] >= 0) {
			pfd[np].fd = out[0];
			pfd[np].events = POLLIN;
			op = np++;
		}
		/* A SIGINT may land on another thread: poll *stop often. */
		if (poll(pfd, np, stop != NULL ? 100 : -1) < 0) {
			if (errno == EINTR)
				continue;
			break;
		}
		if (ip >= 0 && pfd[ip].revents) {
			k = write(in[1], script + done, len - done);
			if (k > 0)
				done += (size_t)k;
			if ((k < 0 && errno != EAGAIN && errno != EINTR) ||
			    done == len) {
				close(in[1]);	/* EOF: gnuplot finishes */
				in[1] = -1;
			}
		}
		if (op >= 0 && pfd[op].revents) {
			if (nbuf < ERRTEXT_MAX)
				k = read(out[0], buf + nbuf, ERRTEXT_MAX - nbuf);
			else
				k = read(out[0], junk, sizeof junk);
			if (k > 0 && nbuf < ERRTEXT_MAX)
				nbuf += (size_t)k;
			if (k == 0 || (k < 0 && errno != EINTR &&
			    errno != EAGAIN)) {
				close(out[0]);
				out[0] = -1;
			}
		}
	}
	if (in[1] >= 0)
		close(in[1]);
	if (out[0] >= 0)
		close(out[0]);
	/* Take back a SIGPIPE our writes raised, then unblock. */
	sigpending(&pending);
	if (!had_pipe && sigismember(&pending, SIGPIPE)) {
		struct timespec zero = { 0, 0 };

		sigtimedwait(&pipeset, NULL, &zero);
	}
	pthread_sigmask(SIG_SETMASK, &oldset, NULL);

	if (stopped)
		end_child(pid, text != NULL, status);
	else
		stopped = wait_child(pid, text != NULL, status, stop);
	if (stopped) {
		free(buf);
		return bd_fail(err, BD_ERR_INTERRUPTED, "interrupted");
	}
	if (text != NULL) {
		buf[nbuf] = '\0';
		*text = buf;
	}
	return BD_OK;
}
