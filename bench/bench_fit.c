/* bench_fit.c - objective reached against time when fitting Table 1.
 *
 * Fits the paper's 15-DoF model (default start) to the shipped Table 1
 * STHT x, y, z: the GA from seed 1, then Ceres, both on one thread, with
 * the default options of the fit command.  Times are the process's CPU
 * seconds, which on an idle machine equal the wall time of this
 * single-threaded run and on a shared one are not inflated by other
 * load.  Prints `name value unit` lines: the trace `fit_trace T J` every
 * half second of the run, the GA's result, the total time and the J total
 * reached.  With a second argument
 * FILE, writes every progress point as `t_s J` lines to FILE, for the peer
 * comparison (bench/peer_scipy.py).
 *
 * usage: bench_fit SHAREDIR [TRACEFILE] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fit.h"
#include "model.h"
#include "table.h"
#include "util.h"

#define TRACE_STEP 0.5	/* seconds between fit_trace lines */

typedef struct trace {
	double next;	/* time of the next fit_trace line */
	FILE *all;	/* every point, or NULL */
} trace;

static double
cpu_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int
on_progress(const fit_progress *p, void *ctx)
{
	trace *tr = ctx;
	double t = cpu_s();

	if (tr->all)
		fprintf(tr->all, "%.4f %.10g\n", t, p->best);
	if (t >= tr->next) {
		printf("fit_trace %.2f %.6g\n", t, p->best);
		tr->next = t + TRACE_STEP;
	}
	return 0;
}

int
main(int argc, char **argv)
{
	static model m;
	char path[4096];
	table *t;
	bd_error err;
	fit_options o;
	fit_result r;
	trace tr = { 0.0, NULL };
	double wall;

	if (argc < 2 || argc > 3) {
		fprintf(stderr, "usage: bench_fit SHAREDIR [TRACEFILE]\n");
		return 2;
	}
	snprintf(path, sizeof path, "%s/data/mandapuram2012_table1.txt",
	    argv[1]);
	if (table_read(path, &t, &err) != BD_OK) {
		fprintf(stderr, "bench_fit: %s\n", err.msg);
		return 1;
	}
	if (argc == 3 && (tr.all = fopen(argv[2], "w")) == NULL) {
		perror(argv[2]);
		return 1;
	}
	model_paper15(&m);
	o = fit_default_options();
	o.ga.seed = 1;
	o.ga.threads = 1;
	o.refine.threads = 1;
	if (fit_ga(&m, t, NULL, &o, on_progress, &tr, NULL, &r, &err) !=
	    BD_OK) {
		fprintf(stderr, "bench_fit: ga: %s\n", err.msg);
		return 1;
	}
	printf("fit_ga_time_s %.2f s\n", cpu_s());
	printf("fit_ga_J %.6g -\n", r.final_value);
	wall = r.time_s;
	if (fit_refine(&m, t, NULL, &o, on_progress, &tr, NULL, &r, &err) !=
	    BD_OK) {
		fprintf(stderr, "bench_fit: refine: %s\n", err.msg);
		return 1;
	}
	printf("fit_trace %.2f %.6g\n", cpu_s(), r.final_value);
	if (tr.all)
		fprintf(tr.all, "%.4f %.10g\n", cpu_s(), r.final_value);
	printf("fit_refine_iterations %d -\n", r.steps);
	printf("fit_time_s %.2f s\n", cpu_s());
	printf("fit_wall_s %.2f s\n", wall + r.time_s);
	printf("fit_J_total %.6g -\n", r.final_value);
	if (tr.all)
		fclose(tr.all);
	table_free(t);
	return 0;
}
