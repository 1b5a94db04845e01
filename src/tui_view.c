/* tui_view.c - text plots through gnuplot's dumb terminal. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "plot.h"
#include "tui_view.h"

int
tui_view_quote(FILE *fp, const char *s)
{
	if (strpbrk(s, "\r\n") != NULL)
		return BD_ERR_INVAL;
	plot_quote(fp, s);
	return BD_OK;
}

/* Writes one inline data block "$NAME << EOD ... EOD" of the finite
 * points; returns their number. */
static int
write_block(FILE *fp, const char *name, const double *x, const double *y,
    int n)
{
	int i, k = 0;

	fprintf(fp, "$%s << EOD\n", name);
	for (i = 0; x != NULL && y != NULL && i < n; i++)
		if (isfinite(x[i]) && isfinite(y[i])) {
			fprintf(fp, "%.9g %.9g\n", x[i], y[i]);
			k++;
		}
	fprintf(fp, "EOD\n");
	return k;
}

/* Writes the whole script; returns the number of points plotted, or
 * BD_ERR_INVAL for a title with a newline. */
static int
write_script(FILE *fp, const tui_view_panel *p, int np, int cols, int lines)
{
	int i, total = 0, nm, nd, rows = np > 3 ? 2 : 1;
	char name[16];

	fprintf(fp, "set terminal dumb size %d,%d\n",
	    cols, lines);
	fprintf(fp, "set key top right\nset xlabel \"f (Hz)\"\n");
	if (np > 1)
		fprintf(fp, "set multiplot layout %d,%d\n", rows,
		    (np + rows - 1) / rows);
	for (i = 0; i < np; i++) {
		snprintf(name, sizeof name, "m%d", i);
		nm = write_block(fp, name, p[i].mf, p[i].mv, p[i].mn);
		snprintf(name, sizeof name, "d%d", i);
		nd = write_block(fp, name, p[i].df, p[i].dv, p[i].dn);
		total += nm + nd;
		fprintf(fp, "set title ");
		if (tui_view_quote(fp, p[i].title ? p[i].title : "") != BD_OK)
			return BD_ERR_INVAL;
		fprintf(fp, "\nset ylabel ");
		if (tui_view_quote(fp, p[i].ylabel ? p[i].ylabel : "") !=
		    BD_OK)
			return BD_ERR_INVAL;
		fprintf(fp, "\n");
		if (nm + nd == 0) {
			/* An empty panel still keeps the layout. */
			fprintf(fp, "set xrange [0.5:20]\nset yrange [0:1]\n"
			    "plot NaN notitle\nset autoscale\n");
			continue;
		}
		fprintf(fp, "plot ");
		if (nm > 0)
			fprintf(fp, "$m%d with lines title \"model\"%s", i,
			    nd > 0 ? ", " : "");
		if (nd > 0)
			fprintf(fp, "$d%d with points pt \"o\" "
			    "title \"measured\"", i);
		fprintf(fp, "\n");
	}
	if (np > 1)
		fprintf(fp, "unset multiplot\n");
	return total;
}

int
tui_view_plot(const char *program, const tui_view_panel *p, int np,
    int cols, int lines, bd_error *err)
{
	struct sigaction ign, old;
	int fd[2], status, n, e;
	pid_t pid;
	FILE *fp;

	if (pipe(fd) != 0)
		return bd_fail(err, BD_ERR_IO, "pipe: %s", strerror(errno));
	fflush(stdout);
	pid = fork();
	if (pid < 0) {
		e = errno;
		close(fd[0]);
		close(fd[1]);
		return bd_fail(err, BD_ERR_IO, "fork: %s", strerror(e));
	}
	if (pid == 0) {
		char *argv[2];

		argv[0] = (char *)program;
		argv[1] = NULL;
		dup2(fd[0], 0);
		close(fd[0]);
		close(fd[1]);
		execvp(program, argv);
		fprintf(stderr, "%s: %s\n", program, strerror(errno));
		_exit(127);
	}
	close(fd[0]);
	/* A gnuplot that dies early must not take biodyn with it. */
	memset(&ign, 0, sizeof ign);
	ign.sa_handler = SIG_IGN;
	sigaction(SIGPIPE, &ign, &old);
	fp = fdopen(fd[1], "w");
	if (fp == NULL) {
		close(fd[1]);
		n = BD_ERR_NOMEM;
	} else {
		n = write_script(fp, p, np, cols, lines);
		fclose(fp);
	}
	sigaction(SIGPIPE, &old, NULL);
	while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
		;
	if (n == BD_ERR_INVAL)
		return bd_fail(err, BD_ERR_INVAL, "a title holds a newline");
	if (n < 0)
		return bd_fail(err, n, "out of memory");
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
		return bd_fail(err, BD_ERR_IO, "%s failed (exit status %d)",
		    program, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
	if (n == 0)
		return bd_fail(err, BD_ERR_NODATA, "nothing to plot");
	return BD_OK;
}
