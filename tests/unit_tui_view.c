/* unit_tui_view.c - text plots through gnuplot's dumb terminal. */
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tap.h"
#include "tui_view.h"

/* Runs tui_view_plot with standard output sent to path. */
static int
plot_to_stop(const char *path, const char *prog, const tui_view_panel *p,
    int np, volatile sig_atomic_t *stop, bd_error *err)
{
	int fd, saved, rc;

	fflush(stdout);
	saved = dup(1);
	fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
	dup2(fd, 1);
	close(fd);
	rc = tui_view_plot(prog, p, np, 80, 24, stop, err);
	fflush(stdout);
	dup2(saved, 1);
	close(saved);
	return rc;
}

static int
plot_to(const char *path, const char *prog, const tui_view_panel *p,
    int np, bd_error *err)
{
	return plot_to_stop(path, prog, p, np, NULL, err);
}

static char *
slurp(const char *path)
{
	FILE *fp = fopen(path, "r");
	char *buf = calloc(1, 1 << 16);

	if (fp != NULL && buf != NULL) {
		fread(buf, 1, (1 << 16) - 1, fp);
		fclose(fp);
	}
	return buf;
}

/* Counts lines holding c at least n times. */
static int
lines_with(const char *text, const char *c, int n)
{
	int k = 0, hits = 0;
	const char *q;

	for (; *text; text = q + 1) {
		int on = 0;

		q = strchr(text, '\n');
		if (q == NULL)
			q = text + strlen(text);
		for (const char *r = text; r < q; r++)
			on += strncmp(r, c, strlen(c)) == 0;
		hits += on >= n;
		if (*q == '\0')
			break;
		k++;
	}
	return hits;
}

int
main(void)
{
	const char *prog = getenv("BIODYN_GNUPLOT");
	char path[] = "/tmp/biodyn-view.XXXXXX", *out;
	double f[100], v[100], df[8], dv[8];
	tui_view_panel p[2];
	bd_error err;
	int i, fd, rc;

	if (prog == NULL || *prog == '\0')
		prog = "gnuplot";
	fd = mkstemp(path);
	close(fd);
	/* A one-degree-of-freedom transmissibility, 5 Hz, zeta 0.2. */
	for (i = 0; i < 100; i++) {
		double r = (0.5 + i * 0.2) / 5.0;

		f[i] = 0.5 + i * 0.2;
		v[i] = sqrt((1 + 0.16 * r * r) /
		    (pow(1 - r * r, 2) + 0.16 * r * r));
	}
	for (i = 0; i < 8; i++) {
		df[i] = 1.0 + 2.5 * i;
		dv[i] = i == 3 ? NAN : 1.0 + 0.1 * i;
	}
	memset(p, 0, sizeof p);
	p[0] = (tui_view_panel){ "STHT z", "|STHT|", f, v, 100, df, dv, 8 };
	rc = plot_to(path, prog, p, 1, &err);
	if (rc == BD_ERR_IO && strstr(err.msg, "127") != NULL) {
		unlink(path);
		printf("1..0 # SKIP %s cannot be run\n", prog);
		return 0;
	}
	tap_ok(rc == BD_OK, "one panel plots (%s)", rc ? err.msg : "ok");
	out = slurp(path);
	tap_ok(strstr(out, "STHT z") != NULL, "title shown");
	tap_ok(strstr(out, "model") != NULL && strstr(out, "measured") != NULL,
	    "legend names model and measured");
	tap_ok(lines_with(out, "+-----", 1) == 2, "a frame: top and bottom");
	tap_ok(lines_with(out, "|", 2) >= 10, "a frame: left and right sides");
	tap_ok(lines_with(out, "\n", 0) <= 24, "fits 24 lines");
	free(out);

	p[1] = (tui_view_panel){ "APMS \"z\" \\ kg", "kg", f, v, 100, NULL,
	    NULL, 0 };
	rc = plot_to(path, prog, p, 2, &err);
	out = slurp(path);
	tap_ok(rc == BD_OK && strstr(out, "APMS \"z\" \\ kg") != NULL,
	    "quotes and backslashes in a title come out as typed");
	tap_ok(lines_with(out, "+-----", 2) == 2, "two panels side by side");
	free(out);

	/* gnuplot 5.4 runs `...` even inside double quotes. */
	unlink("/tmp/biodyn-view-bq");
	p[1].title = "it's `touch /tmp/biodyn-view-bq` ''x' @y";
	rc = plot_to(path, prog, p, 2, &err);
	out = slurp(path);
	tap_ok(rc == BD_OK && access("/tmp/biodyn-view-bq", F_OK) != 0 &&
	    strstr(out, "it's `touch /tmp/biodyn-view-bq` ''x' @y") != NULL,
	    "a backquote in a title runs nothing and shows as typed");
	unlink("/tmp/biodyn-view-bq");
	free(out);

	p[1].title = "two\nlines";
	rc = plot_to(path, prog, p, 2, &err);
	tap_ok(rc == BD_ERR_INVAL, "a newline in a title is refused");
	p[1].title = "ok";

	p[0] = (tui_view_panel){ "empty", "", NULL, NULL, 0, NULL, NULL, 0 };
	rc = plot_to(path, prog, p, 1, &err);
	tap_ok(rc == BD_ERR_NODATA, "nothing to plot is an error");

	rc = plot_to(path, "/nonexistent/gnuplot", p, 1, &err);
	tap_ok(rc == BD_ERR_IO, "a missing program fails: %s", err.msg);

	/* Ctrl-C while gnuplot draws: the flag ends it (a gnuplot that
	 * would take a minute) and the call says so. */
	{
		static const char slow[] = "/tmp/biodyn-view-slow.sh";
		volatile sig_atomic_t stop = 1;
		FILE *fp = fopen(slow, "w");

		if (fp != NULL) {
			fputs("#!/bin/sh\nexec sleep 60\n", fp);
			fclose(fp);
		}
		chmod(slow, 0700);
		p[0] = (tui_view_panel){ "z", "", f, v, 100, NULL, NULL, 0 };
		rc = plot_to_stop(path, slow, p, 1, &stop, &err);
		tap_ok(rc == BD_ERR_INTERRUPTED && strstr(err.msg,
		    "interrupted") != NULL, "the stop flag ends gnuplot: %s",
		    err.msg);
		unlink(slow);
	}
	unlink(path);
	return tap_done();
}
