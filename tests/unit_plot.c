/* unit_plot.c - the gnuplot driver: file formats, sizes, keep files,
 * quoting, refusals and failures that leave nothing behind. */
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "plot.h"
#include "plot_layout.h"
#include "tap.h"

#define NOT_FOUND "gnuplot not found (install the Debian package " \
	"gnuplot-nox, or set BIODYN_GNUPLOT)"

static char dir[] = "/tmp/biodyn-plot-XXXXXX";
static double f[40], meas[40], sd[40], fm[200], model[200];
static plot_series series[3];
static plot_panel panel;
static plot_figure fig;

/* A one-degree-of-freedom transmissibility, for data that look real. */
static double
trans(double hz)
{
	double r = hz / 5.0, z = 0.35;

	return sqrt((1 + 4 * z * z * r * r) /
	    ((1 - r * r) * (1 - r * r) + 4 * z * z * r * r));
}

static void
make_figure(void)
{
	int i;

	for (i = 0; i < 40; i++) {
		f[i] = 0.5 * (i + 1);
		meas[i] = trans(f[i]) * (1 + 0.04 * sin(3.0 * i));
		sd[i] = 0.1 * meas[i];
	}
	for (i = 0; i < 200; i++) {
		fm[i] = 0.5 + 19.5 * i / 199.0;
		model[i] = trans(fm[i]);
	}
	series[0] = (plot_series){ "Measured", PLOT_ERRORBARS, 40, f, meas,
	    sd };
	series[1] = (plot_series){ "Model", PLOT_LINES, 200, fm, model,
	    NULL };
	series[2] = (plot_series){ "Residual", PLOT_IMPULSES, 40, f, sd,
	    NULL };
	panel.title = "STHT z";
	panel.xlabel = "Frequency (Hz)";
	panel.ylabel = "STHT (-)";
	panel.series = series;
	panel.nseries = 3;
	fig = (plot_figure){ NULL, 1, 1, &panel, 1 };
}

static char *
in_dir(const char *name)
{
	static char buf[2][512];
	static int k;

	k = !k;
	snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
	return buf[k];
}

/* Number of entries in the test directory. */
static int
dir_entries(void)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int n = 0;

	while ((e = readdir(d)) != NULL)
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
			n++;
	closedir(d);
	return n;
}

/* Reads the first size bytes of path into buf; returns how many. */
static size_t
head(const char *path, unsigned char *buf, size_t size)
{
	FILE *fp = fopen(path, "rb");
	size_t n;

	if (fp == NULL)
		return 0;
	n = fread(buf, 1, size, fp);
	fclose(fp);
	return n;
}

static uint32_t
be32(const unsigned char *p)
{
	return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 |
	    (uint32_t)p[2] << 8 | p[3];
}

/* A PNG with the signature and an IHDR of w x h. */
static int
is_png(const char *path, uint32_t w, uint32_t h)
{
	static const unsigned char sig[8] = { 0x89, 'P', 'N', 'G', '\r',
	    '\n', 0x1a, '\n' };
	unsigned char b[24];

	return head(path, b, sizeof b) == sizeof b &&
	    memcmp(b, sig, 8) == 0 && memcmp(b + 12, "IHDR", 4) == 0 &&
	    be32(b + 16) == w && be32(b + 20) == h;
}

static int
file_has(const char *path, const char *needle)
{
	static unsigned char b[65536];
	size_t n = head(path, b, sizeof b - 1);

	b[n] = '\0';
	return n > 0 && strstr((char *)b, needle) != NULL;
}

static int
exists(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0;
}

/* gnuplot somewhere on PATH. */
static int
have_gnuplot(void)
{
	const char *path = getenv("PATH");
	char *copy, *p, *tok, buf[1024];
	int found = 0;

	if (path == NULL)
		return 0;
	copy = strdup(path);
	for (p = copy; (tok = strsep(&p, ":")) != NULL && !found;) {
		snprintf(buf, sizeof buf, "%s/gnuplot", *tok ? tok : ".");
		found = access(buf, X_OK) == 0;
	}
	free(copy);
	return found;
}

static void
skip(const char *what)
{
	tap_n++;
	printf("ok %d - %s # SKIP gnuplot not installed\n", tap_n, what);
}

/* Writes an executable shell script standing in for gnuplot. */
static void
fake_gnuplot(const char *path, const char *body)
{
	FILE *fp = fopen(path, "w");

	fprintf(fp, "#!/bin/sh\n%s\n", body);
	fclose(fp);
	chmod(path, 0755);
}

/* Tests that need no gnuplot: refusals before anything runs. */
static void
refusals(void)
{
	plot_options o = plot_default_options();
	bd_error err;
	int n0 = dir_entries();

	tap_ok(plot_render(&fig, &o, in_dir("fig.jpg"), &err) ==
	    BD_ERR_INVAL && strstr(err.msg, "'.jpg'") != NULL,
	    "unknown extension refused, naming it: %s", err.msg);
	tap_ok(plot_render(&fig, &o, in_dir("fig"), &err) == BD_ERR_INVAL,
	    "no extension refused");
	panel.title = "two\nlines";
	tap_ok(plot_render(&fig, &o, in_dir("nl.png"), &err) ==
	    BD_ERR_INVAL && strstr(err.msg, "newline") != NULL,
	    "a title with a newline is refused: %s", err.msg);
	panel.title = "tab\there";
	tap_ok(plot_render(&fig, &o, in_dir("tab.png"), &err) ==
	    BD_ERR_INVAL, "a title with a control character is refused");
	panel.title = "STHT z";
	tap_ok(plot_render(&fig, &o, in_dir("a\nb.png"), &err) ==
	    BD_ERR_INVAL, "a file name with a newline is refused");
	o.font = "Evil', system('id";
	tap_ok(plot_render(&fig, &o, in_dir("font.png"), &err) ==
	    BD_ERR_INVAL, "a font name with a quote is refused");
	/* the front end says "plot: " before the library's message */
	tap_ok(strncmp(err.msg, "plot:", 5) != 0, "the message does not "
	    "name the command itself: %s", err.msg);
	o = plot_default_options();
	tap_ok(plot_render(&fig, &o, NULL, &err) == BD_ERR_INVAL &&
	    strncmp(err.msg, "plot:", 5) != 0, "no output file refused, "
	    "without the command's name: %s", err.msg);
	tap_ok(dir_entries() == n0, "refusals leave no file");
}

/* Missing or failing gnuplot: a clean error and nothing left behind. */
static void
failures(void)
{
	plot_options o = plot_default_options();
	bd_error err;
	char *path = getenv("PATH") ? strdup(getenv("PATH")) : NULL;
	static double big_x[100000], big_y[100000];
	plot_series big = { "big", PLOT_LINES, 100000, big_x, big_y, NULL };
	plot_panel bp = panel;
	plot_figure bf = { NULL, 1, 1, &bp, 1 };
	int n0, rc, i;

	setenv("BIODYN_GNUPLOT", "/nonexistent", 1);
	n0 = dir_entries();
	rc = plot_render(&fig, &o, in_dir("missing.png"), &err);
	tap_ok(rc == BD_ERR_UNSUPPORTED && strstr(err.msg, NOT_FOUND) != NULL,
	    "BIODYN_GNUPLOT=/nonexistent: %s", err.msg);
	tap_ok(dir_entries() == n0, "... leaves no file");
	unsetenv("BIODYN_GNUPLOT");
	setenv("PATH", "", 1);
	rc = plot_render(&fig, &o, in_dir("missing.png"), &err);
	tap_ok(rc == BD_ERR_UNSUPPORTED && strstr(err.msg, NOT_FOUND) != NULL,
	    "empty PATH: %s", err.msg);
	tap_ok(dir_entries() == n0, "... leaves no file");
	if (path != NULL)
		setenv("PATH", path, 1);
	free(path);

	fake_gnuplot(in_dir("nocairo"), "cat >/dev/null\n"
	    "echo \"line 0: unknown or ambiguous terminal type; type just "
	    "'set terminal' for a list\" >&2\nexit 1");
	fake_gnuplot(in_dir("early"), "echo 'early death' >&2\nexit 3");
	setenv("BIODYN_GNUPLOT", in_dir("nocairo"), 1);
	n0 = dir_entries();
	rc = plot_render(&fig, &o, in_dir("nocairo.pdf"), &err);
	tap_ok(rc == BD_ERR_UNSUPPORTED && strstr(err.msg, "gnuplot-nox") &&
	    strstr(err.msg, "cairo"), "gnuplot without cairo: %s", err.msg);
	tap_ok(dir_entries() == n0, "... leaves no file");

	/* Dies at once without reading: our writes hit a closed pipe. */
	for (i = 0; i < 100000; i++) {
		big_x[i] = 0.5 + i * 1e-4;
		big_y[i] = 1;
	}
	bp.series = &big;
	bp.nseries = 1;
	setenv("BIODYN_GNUPLOT", in_dir("early"), 1);
	rc = plot_render(&bf, &o, in_dir("early.png"), &err);
	tap_ok(rc == BD_ERR_IO && strstr(err.msg, "exit 3") &&
	    strstr(err.msg, "early death") && strstr(err.msg, "early.png"),
	    "gnuplot dying early: no SIGPIPE, its message: %s", err.msg);
	tap_ok(dir_entries() == n0, "... leaves no file");
	unsetenv("BIODYN_GNUPLOT");
	unlink(in_dir("nocairo"));
	unlink(in_dir("early"));
}

/* Formats, sizes, keep files and quoting, with the real gnuplot. */
static void
rendering(void)
{
	plot_options o = plot_default_options();
	bd_error err = { "" };
	char cmd[1024], cwd[1024];
	struct stat st;
	int rc, n0;

	o.width = 800;
	o.height = 600;
	rc = plot_render(&fig, &o, in_dir("fig.png"), &err);
	tap_ok(rc == BD_OK, "PNG renders: %s", rc ? err.msg : "");
	tap_ok(is_png(in_dir("fig.png"), 800, 600),
	    "PNG signature and IHDR 800 x 600");
	tap_ok(stat(in_dir("fig.png"), &st) == 0 &&
	    (st.st_mode & 0777) == 0644, "PNG has mode 0644 under umask 022");
	tap_ok(!exists(in_dir("fig.gp")), "no keep files without keep");

	o = plot_default_options();
	rc = plot_render(&fig, &o, in_dir("fig.pdf"), &err);
	tap_ok(rc == BD_OK && file_has(in_dir("fig.pdf"), "%PDF-"),
	    "PDF starts with %%PDF-");
	o.unit = PLOT_CM;
	o.width = 12;
	o.height = 8;
	rc = plot_render(&fig, &o, in_dir("fig.svg"), &err);
	tap_ok(rc == BD_OK && file_has(in_dir("fig.svg"), "<svg") &&
	    file_has(in_dir("fig.svg"), "viewBox=\"0 0 340 227\""),
	    "SVG 12 x 8 cm is 340 x 227 units of 1/72 in");
	tap_ok(file_has(in_dir("fig.svg"), "width=\"12cm\" height=\"8cm\""),
	    "... and says 12 x 8 cm, so 96-dpi tools draw it that size");

	o = plot_default_options();
	rc = plot_render(&fig, &o, in_dir("col.png"), &err);
	tap_ok(rc == BD_OK && is_png(in_dir("col.png"), 1050, 780),
	    "default PNG is one column: 1050 x 780");

	o.keep = 1;
	o.width = 640;
	o.height = 480;
	rc = plot_render(&fig, &o, in_dir("kept.png"), &err);
	tap_ok(rc == BD_OK && exists(in_dir("kept.gp")) &&
	    file_has(in_dir("kept.dat"), "# index 0: panel 1, series 1 "
	    "'Measured': x y sd"), "keep writes FIGURE.gp and FIGURE.dat");
	unlink(in_dir("kept.png"));
	snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot kept.gp 2>/dev/null",
	    dir);
	tap_ok(system(cmd) == 0 && is_png(in_dir("kept.png"), 640, 480),
	    "gnuplot FIGURE.gp in its directory reproduces the figure");

	o = plot_default_options();
	panel.title = "'It's \"quoted\", ''doubled'' `touch bq` @x $y {^_}'";
	series[1].title = "Model's fit";
	panel.xlabel = "'";
	panel.ylabel = "''";
	rc = plot_render(&fig, &o, in_dir("quotes.png"), &err);
	tap_ok(rc == BD_OK && is_png(in_dir("quotes.png"), 1050, 780),
	    "titles with quotes and apostrophes render: %s",
	    rc ? err.msg : "");
	panel.title = "STHT z";
	series[1].title = "Model";
	panel.xlabel = "Frequency (Hz)";
	panel.ylabel = "STHT (-)";

	/* Names that would run a command if pasted into the script.  The
	 * commands would run in the test directory. */
	if (getcwd(cwd, sizeof cwd) == NULL || chdir(dir) != 0)
		return;
	rc = plot_render(&fig, &o, "a'; system(\"touch pwned\") #.png", &err);
	tap_ok(rc == BD_OK && is_png("a'; system(\"touch pwned\") #.png",
	    1050, 780), "an injected file name is just a name");
	rc = plot_render(&fig, &o, "|touch pwned2.png", &err);
	tap_ok(rc == BD_OK && is_png("|touch pwned2.png", 1050, 780),
	    "a name starting with | is a file, not a pipe");
	o.keep = 1;
	rc = plot_render(&fig, &o, "<touch pwned3 ''x'.png", &err);
	tap_ok(rc == BD_OK && exists("<touch pwned3 ''x'.dat") &&
	    system("gnuplot \"<touch pwned3 ''x'.gp\" 2>/dev/null") == 0 &&
	    is_png("<touch pwned3 ''x'.png", 1050, 780),
	    "a name starting with < is a file in the keep script too");
	tap_ok(!exists("pwned") && !exists("pwned2.png") &&
	    !exists("pwned3.dat") && !exists("pwned3.png") &&
	    !exists("bq"), "nothing was run");
	if (chdir(cwd) != 0)
		return;

	o = plot_default_options();
	n0 = dir_entries();
	rc = plot_render(&fig, &o, "/nonexistent-dir/fig.png", &err);
	tap_ok(rc == BD_ERR_IO && strstr(err.msg, "/nonexistent-dir/fig.png"),
	    "missing directory: %s", err.msg);
	rc = plot_render(&fig, &o, in_dir("fig.png/sub.png"), &err);
	tap_ok(rc == BD_ERR_IO && strstr(err.msg, "fig.png/sub.png"),
	    "a file as the directory: %s", err.msg);
	tap_ok(dir_entries() == n0, "... leaves no partial or temp file");

	/* A gnuplot that writes the figure, then fails. */
	fake_gnuplot(in_dir("fails"), "gnuplot \"$@\"; cat /dev/null; "
	    "echo 'line 3: bad thing' >&2; exit 1");
	setenv("BIODYN_GNUPLOT", in_dir("fails"), 1);
	n0 = dir_entries();
	rc = plot_render(&fig, &o, in_dir("late.png"), &err);
	tap_ok(rc == BD_ERR_IO && strstr(err.msg, "bad thing") &&
	    dir_entries() == n0, "gnuplot failing after writing: no file "
	    "left: %s", err.msg);
	unsetenv("BIODYN_GNUPLOT");
	unlink(in_dir("fails"));
}

/* A 2 x 3 grid with an empty panel and log axes. */
static void
grid(void)
{
	plot_options o = plot_default_options();
	plot_panel p[6];
	plot_figure g = { "Figure 7", 2, 3, p, 6 };
	bd_error err = { "" };
	int i, rc;

	for (i = 0; i < 6; i++) {
		p[i] = panel;
		p[i].xlog = i % 2;
		p[i].ylog = i == 4;
		p[i].key = i == 0 ? PLOT_KEY_TOP_RIGHT : PLOT_KEY_NONE;
	}
	p[2].nseries = 0;
	p[2].note = "no measured data";
	p[3].has_yrange = 1;
	p[3].ymin = 0;
	p[3].ymax = 3;
	rc = plot_render(&g, &o, in_dir("grid.png"), &err);
	tap_ok(rc == BD_OK && is_png(in_dir("grid.png"), 2100, 1120),
	    "2 x 3 grid renders at full page width: %s", rc ? err.msg : "");
	rc = plot_render(&g, &o, in_dir("grid.pdf"), &err);
	tap_ok(rc == BD_OK, "2 x 3 grid as PDF");
	g.npanels = 7;
	tap_ok(plot_render(&g, &o, in_dir("bad.png"), &err) == BD_ERR_INVAL,
	    "more panels than the grid holds is refused");
}

/* Whether boxes a and b overlap by more than a hair (tol inches). */
static int
boxes_overlap(plot_box a, plot_box b, double tol)
{
	return a.x0 < b.x1 - tol && b.x0 < a.x1 - tol && a.y0 < b.y1 - tol &&
	    b.y0 < a.y1 - tol;
}

/* Checks every text box of l: inside the canvas and none on another.
 * Returns the number of faults, printing them as TAP comments. */
static int
layout_faults(const plot_layout *l)
{
	const plot_text *t[512];
	plot_box b[512];
	int n = 0, i, j, bad = 0;

	for (j = 0; j < l->ntext && n < 512; j++)
		t[n++] = &l->text[j];
	for (i = 0; i < l->npanels; i++)
		for (j = 0; j < l->panel[i].ntext && n < 512; j++)
			t[n++] = &l->panel[i].text[j];
	for (i = 0; i < n; i++) {
		b[i] = plot_text_box(t[i]);
		if (b[i].x0 < -1e-9 || b[i].y0 < -1e-9 ||
		    b[i].x1 > l->win + 1e-9 || b[i].y1 > l->hin + 1e-9) {
			printf("# '%s' reaches outside the canvas\n", t[i]->s);
			bad++;
		}
	}
	for (i = 0; i < n; i++)
		for (j = i + 1; j < n; j++)
			if (boxes_overlap(b[i], b[j], 1e-4)) {
				printf("# '%s' overlaps '%s'\n", t[i]->s,
				    t[j]->s);
				bad++;
			}
	return bad;
}

/* The layout on its own: margins from the tick labels, no text on
 * another, legends inside their frame, spikes cut and marked. */
static void
layout(void)
{
	plot_options o = plot_default_options();
	static double spike[200], wide[200];
	plot_series sr[6][4];
	plot_panel p[6];
	plot_figure g = { "A figure", 2, 3, p, 6 };
	plot_layout l;
	bd_error err = { "" };
	double x0_wide = 0, top, peak = 0;
	int i, j, rc, marks = 0;

	for (i = 0; i < 200; i++) {
		spike[i] = model[i] * (fabs(fm[i] - 10) < 0.06 ? 40 : 1);
		wide[i] = 2e5 * model[i];
		if (spike[i] > peak)
			peak = spike[i];
	}
	for (i = 0; i < 6; i++) {
		p[i] = panel;
		p[i].title = i < 3 ? "STHT x (J = 0.0123)" : "APMS z";
		p[i].ylabel = i < 3 ? "STHT (-)" : "Apparent mass (kg)";
		p[i].series = sr[i];
		sr[i][0] = series[0];
		sr[i][1] = (plot_series){ "a_rather_long_model_name (J = 0.0123)",
		    PLOT_LINES, 200, fm, spike, NULL };
		sr[i][2] = (plot_series){ "another-long.model+name (J = 12.3)",
		    PLOT_LINES, 200, fm, model, NULL };
		p[i].nseries = 3;
	}
	/* APMS: no data, wide values, a note. */
	for (i = 3; i < 6; i++) {
		sr[i][0] = (plot_series){ "Model", PLOT_LINES, 200, fm, wide,
		    NULL };
		p[i].nseries = 1;
		p[i].note = "no measured data";
	}
	rc = plot_layout_make(&g, &o, 7, 4.6, &l, &err);
	tap_ok(rc == BD_OK, "a 2 x 3 layout: %s", rc ? err.msg : "");
	tap_ok(rc == BD_OK && layout_faults(&l) == 0,
	    "no text reaches outside the canvas or sits on another");
	if (rc == BD_OK) {
		for (i = 0; i < 6; i++)
			for (j = 0; j < l.panel[i].ntext; j++) {
				const plot_text *t = &l.panel[i].text[j];
				plot_box b = plot_text_box(t);

				if (strstr(t->s, "model") != NULL ||
				    strstr(t->s, "no measured") != NULL)
					marks += b.x0 >= l.panel[i].x0 &&
					    b.x1 <= l.panel[i].x1 &&
					    b.y0 >= l.panel[i].y0 &&
					    b.y1 <= l.panel[i].y1;
			}
		tap_ok(marks == 3 * 2 + 3, "every legend entry and note lies "
		    "inside its frame (%d of 9)", marks);
		x0_wide = l.panel[3].x0;
		tap_ok(l.panel[3].x0 == l.panel[0].x0 &&
		    l.panel[4].x0 == l.panel[1].x0,
		    "plot areas of a column line up");
		tap_ok(x0_wide > 6 * 0.636 * 9 / 72.0,
		    "the left margin holds six-digit tick labels (%.2f in)",
		    x0_wide);
		top = l.panel[0].axis[1].hi;
		tap_ok(top < 10 && top >= 1.75,
		    "a spike of 40x is cut: y range of STHT ends at %g", top);
		for (i = 0, marks = 0; i < l.panel[0].ndrawn; i++)
			if (l.panel[0].drawn[i].markers)
				marks += l.panel[0].drawn[i].n;
		tap_ok(marks == 1, "... and marked once off scale (%d)", marks);
		tap_ok(l.panel[0].nclipped == 1 && l.pt == o.fontsize,
		    "... counted, at the font size asked for");
	}
	plot_layout_free(&l);

	/* The same figure with everything in range. */
	for (i = 0; i < 6; i++)
		p[i].yfit_all = 1;
	rc = plot_layout_make(&g, &o, 7, 4.6, &l, &err);
	tap_ok(rc == BD_OK && l.panel[0].axis[1].hi >= peak &&
	    l.panel[0].nclipped == 0, "yfit_all: the spike (%.3g) is in "
	    "range", peak);
	plot_layout_free(&l);

	/* Without the wide labels the left margin is narrower. */
	for (i = 0; i < 6; i++) {
		p[i].yfit_all = 0;
		if (i >= 3)
			sr[i][0].y = model;
	}
	rc = plot_layout_make(&g, &o, 7, 4.6, &l, &err);
	tap_ok(rc == BD_OK && l.panel[3].x0 < x0_wide - 3 * 0.636 * 9 / 72.0,
	    "narrow tick labels give a narrower margin (%.2f < %.2f in)",
	    rc == BD_OK ? l.panel[3].x0 : 0, x0_wide);
	plot_layout_free(&l);

	/* A small canvas: smaller text, still apart; a tiny one: refused. */
	rc = plot_layout_make(&g, &o, 4, 3, &l, &err);
	tap_ok(rc == BD_OK && l.pt < o.fontsize && layout_faults(&l) == 0,
	    "4 x 3 in: text shrunk to %.2g pt, still apart",
	    rc == BD_OK ? l.pt : 0);
	plot_layout_free(&l);
	rc = plot_layout_make(&g, &o, 1.5, 1, &l, &err);
	tap_ok(rc == BD_ERR_INVAL && strstr(err.msg, "too small"),
	    "1.5 x 1 in for six panels is refused: %s", err.msg);
	plot_layout_free(&l);
}

int
main(void)
{
	char cmd[600];

	umask(022);
	make_figure();
	if (mkdtemp(dir) == NULL)
		return 1;
	refusals();
	failures();
	layout();
	if (have_gnuplot()) {
		rendering();
		grid();
	} else {
		skip("rendering with gnuplot");
		skip("2 x 3 grid with gnuplot");
	}
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		printf("# could not remove %s\n", dir);
	return tap_done();
}
