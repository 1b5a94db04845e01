/* main.c - biodyn: start-up, options, and the choice of batch or REPL. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "config.h"
#include "cmd.h"
#include "frontend.h"
#include "results.h"

static void
usage(FILE *fp)
{
	fputs(
"Usage: biodyn [OPTIONS] [SCRIPT]\n"
"Fit biodynamic models of the seated human body to measured whole-body\n"
"vibration data (seat-to-head transmissibility and apparent mass).\n"
"\n"
"Commands are read from SCRIPT, or from standard input.  At a terminal\n"
"biodyn starts an interactive session; otherwise it runs in batch mode.\n"
"\n"
"Options:\n"
"  -k, --keep-going   in batch mode, go on after a failing command\n"
"                     (the exit status is still non-zero)\n"
"  -q, --quiet        no progress lines from long runs\n"
"  -e, --execute CMD  run CMD before the script (may be repeated)\n"
"  -r, --results FILE append a row to FILE after each fit, refine, ga and\n"
"                     diagnose (safe for many biodyn runs at once)\n"
"  -h, --help         show this help and exit\n"
"  -V, --version      show the version and exit\n"
"\n"
"Commands (type 'help COMMAND' inside biodyn for more):\n", fp);
	cmd_print_table(fp);
	fputs(
"\n"
"Files:\n"
"  " BIODYN_DATADIR "/models\n"
"                     published models (one-mass allometric, DRI spine),\n"
"                     each with its citation; see README there\n"
"  " BIODYN_DATADIR "/data\n"
"                     the paper's Table 1 and the ISO 5982 STHT curve\n"
"\n"
"Environment:\n"
"  BIODYN_GNUPLOT     the gnuplot program to run (default: gnuplot on PATH)\n"
"  BIODYN_HISTORY     the REPL history file; empty to keep no history\n"
"\n"
"Exit status: 0 when every command succeeded, 1 after a failing command,\n"
"2 for bad options.  See biodyn(1).\n", fp);
}

int
main(int argc, char **argv)
{
	static const struct option longopts[] = {
		{ "keep-going", no_argument, NULL, 'k' },
		{ "quiet", no_argument, NULL, 'q' },
		{ "execute", required_argument, NULL, 'e' },
		{ "results", required_argument, NULL, 'r' },
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	session s;
	char **pre = NULL;
	int npre = 0, opt, status = 0;
	FILE *fp = stdin;

	if (session_init(&s) != BD_OK) {
		fprintf(stderr, "biodyn: out of memory\n");
		return 1;
	}
	/* What the commands borrow from the front end (session.h). */
	cmd_init();
	s.run_script = frontend_batch;
	s.confirm = frontend_confirm;
	pre = calloc((size_t)argc, sizeof *pre);
	while ((opt = getopt_long(argc, argv, "kqe:r:hV", longopts, NULL)) !=
	    -1) {
		switch (opt) {
		case 'k':
			s.keep_going = 1;
			break;
		case 'q':
			s.quiet = 1;
			break;
		case 'e':
			if (pre != NULL)
				pre[npre++] = optarg;
			break;
		case 'r':
			s.results = optarg;	/* results.h */
			break;
		case 'h':
			usage(stdout);
			goto done;
		case 'V':
			printf("biodyn %s\n", PACKAGE_VERSION);
			goto done;
		default:
			fprintf(stderr, "Try 'biodyn --help' for more.\n");
			status = 2;
			goto done;
		}
	}
	if (optind + 1 < argc) {
		fprintf(stderr, "biodyn: one script at most "
		    "(try 'biodyn --help')\n");
		status = 2;
		goto done;
	}
	if (s.results != NULL) {
		bd_error err;

		/* Refused here, before any fit runs: rows that could never
		 * be written would only be lost later. */
		if (results_check(s.results, &err) != BD_OK) {
			fprintf(stderr, "biodyn: %s\n", err.msg);
			status = 1;
			goto done;
		}
	}
	if (optind < argc && strcmp(argv[optind], "-") != 0) {
		struct stat st;

		fp = fopen(argv[optind], "r");
		if (fp != NULL && fstat(fileno(fp), &st) == 0 &&
		    S_ISDIR(st.st_mode)) {
			fclose(fp);
			fp = NULL;
			errno = EISDIR;
		}
		if (fp == NULL) {
			perror(argv[optind]);
			fp = stdin;
			status = 2;
			goto done;
		}
		s.script = argv[optind];
	}
	/* Batch or interactive: decided once, here. */
	s.interactive = fp == stdin && isatty(0) && isatty(1);
	frontend_signals(&s);
	s.script = "-e";
	if ((status = frontend_lines(&s, pre, npre)) == FRONTEND_INTERRUPTED)
		goto done;
	if (fp != stdin)
		s.script = argv[optind];
	else
		s.script = "<stdin>";
	if (!s.quit && (status == 0 || s.keep_going || s.interactive)) {
		if (s.interactive)
			status |= frontend_repl(&s);
		else {
			int rc = frontend_batch(&s, fp);

			status = rc == FRONTEND_INTERRUPTED ? rc : status | rc;
		}
	}
	/* A table that holds the row of an interrupted run is not the
	 * study's finished result: the run says so (results.h). */
	if (s.results_cut && status == 0 && !s.interactive)
		status = FRONTEND_INTERRUPTED;
done:
	if (fp != stdin)
		fclose(fp);
	free(pre);
	session_free(&s);
	errno = 0;
	if (fflush(stdout) != 0 || ferror(stdout)) {
		/* After an earlier failed write, fflush may have nothing
		 * left to say. */
		fprintf(stderr, "biodyn: standard output: %s\n",
		    errno ? strerror(errno) : "write error");
		status = 1;
	}
	return status;
}
