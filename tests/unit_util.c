/* unit_util.c - strict number parsing, word splitting, atomic writes. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tap.h"
#include "util.h"

int
main(void)
{
	double v = 0;
	long n = 0;
	char line[] = "  K2[x,z]  1.5e3\tfree # comment";
	char *w[8];
	atomic_file af;
	bd_error err;
	char path[] = "/tmp/biodyn-unit-XXXXXX";
	int fd;
	FILE *fp;
	char buf[64] = "";

	tap_ok(util_parse_double("1.5e3", &v) == BD_OK && v == 1500.0,
	    "parse 1.5e3");
	tap_ok(util_parse_double("-0.25", &v) == BD_OK && v == -0.25,
	    "parse -0.25");
	tap_ok(util_parse_double("1e999", &v) == BD_ERR_RANGE, "refuse 1e999");
	tap_ok(util_parse_double("nan", &v) == BD_ERR_PARSE, "refuse nan");
	tap_ok(util_parse_double("inf", &v) == BD_ERR_PARSE, "refuse inf");
	tap_ok(util_parse_double("0x10", &v) == BD_ERR_PARSE, "refuse 0x10");
	tap_ok(util_parse_double("", &v) == BD_ERR_PARSE, "refuse empty");
	tap_ok(util_parse_double("3abc", &v) == BD_ERR_PARSE, "refuse 3abc");
	tap_ok(util_parse_long("42", 0, 100, &n) == BD_OK && n == 42,
	    "parse 42");
	tap_ok(util_parse_long("420", 0, 100, &n) == BD_ERR_RANGE,
	    "refuse 420 outside [0,100]");

	tap_ok(util_split(line, w, 8, 0) == 3 && strcmp(w[0], "K2[x,z]") == 0
	    && strcmp(w[2], "free") == 0, "split stops at a comment");

	fd = mkstemp(path);
	write(fd, "old\n", 4);
	close(fd);
	tap_ok(atomic_open(&af, path, &err) == BD_OK, "atomic_open");
	fputs("new\n", af.fp);
	atomic_abort(&af);
	fp = fopen(path, "r");
	fgets(buf, sizeof buf, fp);
	fclose(fp);
	tap_ok(strcmp(buf, "old\n") == 0, "abort leaves the old file");
	tap_ok(atomic_open(&af, path, &err) == BD_OK, "atomic_open again");
	fputs("new\n", af.fp);
	tap_ok(atomic_commit(&af, &err) == BD_OK, "atomic_commit");
	fp = fopen(path, "r");
	fgets(buf, sizeof buf, fp);
	fclose(fp);
	tap_ok(strcmp(buf, "new\n") == 0, "commit replaces the file");
	unlink(path);
	tap_ok(atomic_open(&af, "/nonexistent-dir/x", &err) == BD_ERR_IO &&
	    strstr(err.msg, "/nonexistent-dir/x") != NULL,
	    "unwritable directory is an error naming the path");

	/* The read path: lines without their end, the last one without a
	 * newline, NUL bytes counted, and a cap that is an error. */
	{
		static const char text[] = "a\r\n\nb\0c\nlast";
		char *ln = NULL, *q = NULL, *big;
		size_t cap = 0, len;
		int st;

		fp = fmemopen((void *)text, sizeof text - 1, "r");
		len = 0;
		st = util_readline(fp, &ln, &cap, &len);
		tap_ok(st == 1 && len == 2 && strcmp(ln, "a\r") == 0,
		    "readline: a line without its newline");
		len = 0;
		st = util_readline(fp, &ln, &cap, &len);
		tap_ok(st == 1 && len == 0 && *ln == '\0', "readline: an empty line");
		len = 0;
		st = util_readline(fp, &ln, &cap, &len);
		tap_ok(st == 1 && len == 3 && memcmp(ln, "b\0c", 3) == 0,
		    "readline: a NUL byte is counted, not taken for the end");
		len = 0;
		st = util_readline(fp, &ln, &cap, &len);
		tap_ok(st == 1 && strcmp(ln, "last") == 0,
		    "readline: a last line without a newline");
		len = 0;
		tap_ok(util_readline(fp, &ln, &cap, &len) == 0 && len == 0,
		    "readline: then the end");
		fclose(fp);
		n = UTIL_LINE_MAX + 10;
		big = malloc((size_t)n + 1);
		memset(big, 'x', (size_t)n);
		big[UTIL_LINE_MAX] = '\n';
		fp = fmemopen(big, (size_t)n, "r");
		len = 0;
		st = util_readline(fp, &ln, &cap, &len);
		tap_ok(st == 1 && len == (size_t)UTIL_LINE_MAX,
		    "readline: a line of UTIL_LINE_MAX bytes is read");
		fclose(fp);
		big[UTIL_LINE_MAX] = 'x';
		fp = fmemopen(big, (size_t)n, "r");
		len = 0;
		st = util_readline(fp, &ln, &cap, &len);
		tap_ok(st == BD_ERR_RANGE && cap <= (size_t)UTIL_LINE_MAX + 2,
		    "readline: one byte more is an error, and the buffer stops "
		    "growing");
		tap_ok(util_read_fail(&err, st, "f.txt", 1) == BD_ERR_RANGE &&
		    strstr(err.msg, "f.txt:1: line longer than") != NULL,
		    "readline: the message names file and line: %s", err.msg);
		fclose(fp);
		free(big);
		free(ln);

		st = util_script_quote("/a b/\"x\"\\y", &q);
		tap_ok(st == BD_OK && strcmp(q, "\"/a b/\\\"x\\\"\\\\y\"") == 0,
		    "script_quote escapes \" and \\: %s", q);
		free(q);
		tap_ok(util_script_quote("a\nb", &q) == BD_ERR_INVAL,
		    "script_quote refuses a newline");
		tap_ok(util_script_quote("a\tb", &q) == BD_ERR_INVAL,
		    "script_quote refuses a tab");
	}
	return tap_done();
}
